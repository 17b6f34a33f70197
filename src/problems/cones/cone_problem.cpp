#include "problems/cones/cone_problem.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace madcones::problems {

ConeProblem::ConeProblem(const fem::MeshGeometry& geometry, ConeSettings settings)
    : geometry_(geometry), settings_(std::move(settings)) {
    const int n = geometry.mesh().num_vertices();
    auto check_length = [n](const auto& v, const char* what) {
        if (v.size() != 0 && static_cast<int>(v.size()) != n)
            throw std::invalid_argument(std::string(what) + " has " + std::to_string(v.size()) + " entries but the mesh has " +
                                        std::to_string(n) + " vertices");
    };
    check_length(settings_.distortion_weight, "distortion weight");
    check_length(settings_.cone_weight, "cone weight");
    check_length(settings_.no_cone, "no-cone mask");
    check_length(settings_.no_distortion, "no-distortion mask");
    if (settings_.distortion_weight.size() && !(settings_.distortion_weight.array() >= 0).all())
        throw std::invalid_argument("distortion weights must be non-negative");
    if (settings_.cone_weight.size() && !(settings_.cone_weight.array() >= 0).all())
        throw std::invalid_argument("cone weights must be non-negative");
    if (!(distortion_weight().array() > 0).any())
        throw std::invalid_argument("the distortion is measured nowhere (every distortion weight is zero or masked)");
    for (int v : settings_.free_cones)
        if (v < 0 || v >= n) throw std::invalid_argument("free cone vertex " + std::to_string(v) + " is out of range");
    if (!(settings_.lambda > 0) || !std::isfinite(settings_.lambda)) throw std::invalid_argument("λ must be positive and finite");
    if (!(settings_.angle_lower <= 0 && settings_.angle_upper >= 0))
        throw std::invalid_argument("cone angle bounds must contain 0 (no cone is always allowed)");
}

fem::Vector ConeProblem::distortion_weight() const {
    fem::Vector w = settings_.distortion_weight.size() ? settings_.distortion_weight
                                                       : fem::Vector::Ones(geometry_.mesh().num_vertices());
    for (size_t v = 0; v < settings_.no_distortion.size(); ++v)
        if (settings_.no_distortion[v]) w[static_cast<int>(v)] = 0.0;
    return w;
}

fem::Vector ConeProblem::cone_weight() const {
    fem::Vector w = settings_.cone_weight.size() ? settings_.cone_weight : fem::Vector::Ones(geometry_.mesh().num_vertices());
    for (int v : settings_.free_cones) w[v] = 0.0;
    return w;
}

ConeFields ConeProblem::fields_on_all_vertices(const fem::Vector& u, const fem::Vector& phi, const fem::Vector& mu) const {
    ConeFields out;
    out.u = u;
    out.log_scale = -u;
    out.phi = phi;
    out.mu = mu;
    out.boundary_curvature = fem::Vector::Zero(u.size());
    out.energy = 0.5 * u.dot(problem_.W.cwiseProduct(u));
    return out;
}

void ConeProblem::set_sites(std::vector<int> vertices, std::vector<SiteKind> kinds) {
    site_vertex_ = std::move(vertices);
    site_kind_ = std::move(kinds);
    vertex_site_.assign(geometry_.mesh().num_vertices(), -1);
    for (int k = 0; k < num_sites(); ++k) vertex_site_[site_vertex_[k]] = k;
}

std::shared_ptr<const control::Regularizer> ConeProblem::site_regularizer(const std::vector<Term>& boundary_terms) const {
    const int k = num_sites();
    const fem::Vector w = cone_weight();
    fem::Vector cost(k), lo(k), hi(k);
    size_t next_boundary = 0;
    for (int j = 0; j < k; ++j) {
        Term t;
        if (site_kind_[j] == SiteKind::cone) {
            const int v = site_vertex_[j];
            const bool banned = !settings_.allow_cones || (!settings_.no_cone.empty() && settings_.no_cone[v]);
            t = banned ? Term{0.0, 0.0, 0.0} : Term{settings_.lambda * w[v], settings_.angle_lower, settings_.angle_upper};
        } else {
            if (next_boundary >= boundary_terms.size()) throw std::logic_error("site_regularizer: missing boundary terms");
            t = boundary_terms[next_boundary++];
        }
        cost[j] = t.cost;
        lo[j] = t.lower;
        hi[j] = t.upper;
    }
    return std::make_shared<control::WeightedL1WithBounds>(cost, lo, hi, "cone measure norm");
}

void ConeProblem::check_gauss_bonnet_feasible() const {
    const auto [lo, hi] = problem_.kernel_balance_range();
    const double total = problem_.kernel->dot(problem_.f);
    const double tol = 1e-9 * (1 + std::abs(total));
    if (total >= lo - tol && total <= hi + tol) return;
    const int chi = geometry_.topology().euler_characteristic();
    auto fmt = [](double x) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.4gπ", x / std::numbers::pi);
        return std::string(buf);
    };
    throw std::invalid_argument("infeasible: Gauss–Bonnet needs the cones" +
                                std::string(geometry_.topology().is_closed() ? "" : " and the boundary turning") + " to total 2πχ = " +
                                fmt(total) + " (χ = " + std::to_string(chi) + "), but the angle bounds and masks allow only [" +
                                fmt(lo) + ", " + fmt(hi) + "]");
}

control::ControlProblem ConeProblem::restricted_to_support(const std::vector<int>& cone_vertices, const std::vector<int>& capped,
                                                          double cap) const {
    const auto* base = dynamic_cast<const control::WeightedL1WithBounds*>(problem_.regularizer.get());
    if (!base) throw std::logic_error("restricted_to_support: unexpected regularizer type");
    fem::Vector cost = base->cost(), lo = base->lower(), hi = base->upper();
    std::vector<char> keep(num_sites(), 0);
    for (int v : cone_vertices) {
        const int k = site_of_vertex(v);
        if (k < 0 || site_kind_[k] != SiteKind::cone) throw std::invalid_argument("restricted_to_support: vertex is no cone site");
        keep[k] = 1;
    }
    for (int k = 0; k < num_sites(); ++k) {
        if (site_kind_[k] != SiteKind::cone) continue;
        if (keep[k]) {
            cost[k] = 0.0;  // lower/upper bounds stay as posed
        } else {
            cost[k] = 0.0;
            lo[k] = hi[k] = 0.0;
        }
    }
    for (int v : capped) {
        const int k = site_of_vertex(v);
        if (k < 0 || !keep[k]) throw std::invalid_argument("restricted_to_support: a capped vertex is not in the support");
        hi[k] = std::min(hi[k], cap);
        lo[k] = std::min(lo[k], hi[k]);
    }
    control::ControlProblem p = problem_;
    p.regularizer = std::make_shared<control::WeightedL1WithBounds>(cost, lo, hi, "cones on a fixed support");
    return p;
}

}  // namespace madcones::problems
