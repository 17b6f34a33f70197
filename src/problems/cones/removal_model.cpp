#include "problems/cones/removal_model.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "problems/cones/cone_extraction.hpp"
#include "problems/cones/rms_log_scale.hpp"

namespace madcones::problems {

namespace {

const control::WeightedL1WithBounds* bounded_l1(const ConeProblem& p) {
    return dynamic_cast<const control::WeightedL1WithBounds*>(p.control_problem().regularizer.get());
}

bool unbounded(double lo, double hi) { return std::isinf(lo) && lo < 0 && std::isinf(hi) && hi > 0; }

control::ActivePointSession& session_for(const ConeProblem& p, control::ActivePointSession* given,
                                         std::shared_ptr<control::ActivePointSession>& own) {
    if (!RemovalModel::applicable(p)) throw std::logic_error("RemovalModel: problem not applicable");
    if (given) return *given;
    own = std::make_shared<control::ActivePointSession>(p.control_problem());
    return *own;
}

// The cone vertices as removable atoms, the free boundary-data sites as fixed ones.
std::vector<int> cone_sites(const ConeProblem& p, const std::vector<int>& vertices) {
    std::vector<int> sites;
    for (int v : vertices) sites.push_back(p.site_of_vertex(v));
    return sites;
}

std::vector<int> free_boundary_sites(const ConeProblem& p) {
    const auto* r = bounded_l1(p);
    std::vector<int> sites;
    for (int k = 0; k < p.num_sites(); ++k)
        if (p.site_kind(k) == SiteKind::boundary_data && !(r->lower()[k] == 0 && r->upper()[k] == 0)) sites.push_back(k);
    return sites;
}

std::vector<char> cone_site_mask(const ConeProblem& p) {
    std::vector<char> mask(p.control_problem().size(), 0);
    for (int k = 0; k < p.num_sites(); ++k) mask[k] = p.site_kind(k) == SiteKind::cone;
    return mask;
}

// A removal or move may not take a cone's angle defect to 2π or beyond (a cone angle ≤ 0) unless
// it was there already (elephant --cones 8 once ended with a defect of 6.33 > 2π).
bool keeps_cone_angle(double angle, double before) { return has_cone_angle(angle) || !has_cone_angle(before); }

}  // namespace

bool RemovalModel::applicable(const ConeProblem& p) {
    const auto& cp = p.control_problem();
    const auto* r = bounded_l1(p);
    if (!r || cp.has_control_operator() || cp.has_zero_weights() || cp.y_target.size()) return false;
    for (int k = 0; k < p.num_sites(); ++k) {
        const double lo = r->lower()[k], hi = r->upper()[k];
        if (p.site_kind(k) == SiteKind::cone) {
            if (!(lo == 0 && hi == 0) && !unbounded(lo, hi)) return false;  // angle bounds
        } else if (!(lo == 0 && hi == 0) && !(unbounded(lo, hi) && r->cost()[k] == 0)) {
            return false;  // priced or one-sided boundary data (polygonal, convex)
        }
    }
    return true;
}

RemovalModel::RemovalModel(const ConeProblem& p, const std::vector<int>& cone_vertices, control::ActivePointSession* session)
    : problem_(&p),
      model_(session_for(p, session, own_session_), p.control_problem(), cone_sites(p, cone_vertices), free_boundary_sites(p),
             cone_site_mask(p), keeps_cone_angle) {
    area_ = p.geometry().lumped_mass().sum();
    const auto& w = p.settings().distortion_weight;
    unit_weights_ = (w.size() == 0 || (w.array() == 1.0).all()) && p.settings().no_distortion.empty();
}

std::vector<int> RemovalModel::cone_vertices() const {
    std::vector<int> v;
    for (int s : model_.removable_atoms()) v.push_back(problem_->site_vertex(s));
    return v;
}

double RemovalModel::rms_of(const fem::Vector& mu) const {
    const fem::Vector u = model_.state_of(mu);
    return rms_log_scale(*problem_, problem_->fields(u, fem::Vector::Zero(u.size()), mu));
}

double RemovalModel::rms_u_after(int index, bool exact) const {
    const double e = model_.energy_after(index);
    if (!std::isfinite(e)) return std::numeric_limits<double>::infinity();
    if (!exact && unit_weights_) return std::sqrt(std::max(0.0, 2 * e / area_));
    return rms_of(model_.controls_after(index));
}

double RemovalModel::rms_u() const { return rms_of(model_.controls()); }

}  // namespace madcones::problems
