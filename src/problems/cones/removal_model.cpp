#include "problems/cones/removal_model.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "problems/cones/rms_log_scale.hpp"

namespace madcones::problems {

namespace {

const control::WeightedL1WithBounds* bounded_l1(const ConeProblem& p) {
    return dynamic_cast<const control::WeightedL1WithBounds*>(p.control_problem().regularizer.get());
}

bool unbounded(double lo, double hi) { return std::isinf(lo) && lo < 0 && std::isinf(hi) && hi > 0; }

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

RemovalModel::RemovalModel(const ConeProblem& p, const std::vector<int>& cone_vertices) : problem_(p) {
    if (!applicable(p)) throw std::logic_error("RemovalModel: problem not applicable");
    const auto& cp = p.control_problem();
    const auto* r = bounded_l1(p);
    const int n = cp.size();
    for (int v : cone_vertices) {
        cone_slot_.push_back(static_cast<int>(site_.size()));
        site_.push_back(p.site_of_vertex(v));
    }
    for (int k = 0; k < p.num_sites(); ++k)
        if (p.site_kind(k) == SiteKind::boundary_data && !(r->lower()[k] == 0 && r->upper()[k] == 0)) site_.push_back(k);
    const int m = static_cast<int>(site_.size());

    // Ground one index outside F when A is singular: for a balanced right-hand side the
    // dropped equation holds automatically (zᵀ(Au − b) = 0 and z > 0).
    std::vector<char> in_f(n, 0);
    for (int k : site_) in_f[k] = 1;
    int ground = -1;
    if (cp.kernel) {
        for (int i = 0; i < n && ground < 0; ++i)
            if (!in_f[i]) ground = i;
        if (ground < 0) throw std::invalid_argument("RemovalModel: every index is a free site");
    }
    std::vector<int> keep;
    std::vector<int> pos(n, -1);
    for (int i = 0; i < n; ++i)
        if (i != ground) pos[i] = static_cast<int>(keep.size()), keep.push_back(i);
    std::vector<Eigen::Triplet<double>> t;
    for (int c = 0; c < cp.A.outerSize(); ++c)
        for (control::SparseMatrix::InnerIterator it(cp.A, c); it; ++it)
            if (pos[it.row()] >= 0 && pos[it.col()] >= 0) t.emplace_back(pos[it.row()], pos[it.col()], it.value());
    control::SparseMatrix Ag(static_cast<int>(keep.size()), static_cast<int>(keep.size()));
    Ag.setFromTriplets(t.begin(), t.end());
    Eigen::SimplicialLDLT<control::SparseMatrix> ldlt(Ag);
    if (ldlt.info() != Eigen::Success) throw std::runtime_error("RemovalModel: factorisation failed");

    const int ng = static_cast<int>(keep.size());
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(ng, m + 1);
    for (int j = 0; j < m; ++j) rhs(pos[site_[j]], j) = 1.0;
    for (int i = 0; i < n; ++i)
        if (pos[i] >= 0) rhs(pos[i], m) = cp.f[i];
    const Eigen::MatrixXd sol = ldlt.solve(rhs);
    Z_ = Eigen::MatrixXd::Zero(n, m);
    uf_ = fem::Vector::Zero(n);
    for (int i = 0; i < n; ++i)
        if (pos[i] >= 0) {
            Z_.row(i) = sol.row(pos[i]).head(m);
            uf_[i] = sol(pos[i], m);
        }

    // W̃ x = W x − (Wz)(zᵀWx)/(zᵀWz): the energy at the optimal constant along the kernel.
    auto wt = [&](const Eigen::MatrixXd& X) {
        Eigen::MatrixXd Y = cp.W.asDiagonal() * X;
        if (cp.kernel) {
            const fem::Vector wz = cp.W.cwiseProduct(*cp.kernel);
            Y -= wz * (wz.transpose() * X) / wz.dot(*cp.kernel);
        }
        return Y;
    };
    const Eigen::MatrixXd WZ = wt(Z_);
    const Eigen::MatrixXd H = Z_.transpose() * WZ;
    const fem::Vector c = WZ.transpose() * uf_;  // energy ½|uf − Zμ|²: gradient −c + Hμ
    const int extra = cp.kernel ? 1 : 0;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m + extra, m + extra);
    K.topLeftCorner(m, m) = H;
    fem::Vector b(m + extra);
    b.head(m) = c;
    if (cp.kernel) {
        for (int j = 0; j < m; ++j) K(m, j) = K(j, m) = (*cp.kernel)[site_[j]];
        b[m] = cp.kernel->dot(cp.f);
    }
    const Eigen::MatrixXd Kinv = K.partialPivLu().inverse();
    P_ = Kinv.topLeftCorner(m, m);
    mu_ = (Kinv * b).head(m);
    alive_.assign(m, 1);
    energy_ = energy();
    const fem::Vector& mass = p.geometry().lumped_mass();
    area_ = mass.sum();
    const auto& w = p.settings().distortion_weight;
    unit_weights_ = (w.size() == 0 || (w.array() == 1.0).all()) && p.settings().no_distortion.empty();
}

std::vector<int> RemovalModel::cone_vertices() const {
    std::vector<int> v;
    for (int s : cone_slot_) v.push_back(problem_.site_vertex(site_[s]));
    return v;
}

int RemovalModel::cheapest() const {
    int best = -1;
    double d = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < cone_slot_.size(); ++i) {
        const int s = cone_slot_[i];
        const double pii = P_(s, s);
        const double di = pii > 0 ? mu_[s] * mu_[s] / (2 * pii) : std::numeric_limits<double>::infinity();
        if (di < d) d = di, best = static_cast<int>(i);
    }
    return best;
}

void RemovalModel::remove(int index) {
    const int s = cone_slot_.at(index);
    const double pss = P_(s, s);
    if (!(pss > 0)) throw std::runtime_error("RemovalModel: cone cannot be removed (Gauss–Bonnet)");
    const fem::Vector col = P_.col(s);
    energy_ += mu_[s] * mu_[s] / (2 * pss);
    mu_ -= col * (mu_[s] / pss);
    P_ -= col * col.transpose() / pss;
    mu_[s] = 0;
    P_.row(s).setZero();
    P_.col(s).setZero();
    alive_[s] = 0;
    cone_slot_.erase(cone_slot_.begin() + index);
}

double RemovalModel::rms_u_after(int index, bool exact) const {
    const int s = cone_slot_.at(index);
    const double pss = P_(s, s);
    if (!(pss > 0)) return std::numeric_limits<double>::infinity();
    if (!exact && unit_weights_) return std::sqrt(std::max(0.0, 2 * (energy_ + mu_[s] * mu_[s] / (2 * pss)) / area_));
    fem::Vector mu = mu_ - P_.col(s) * (mu_[s] / pss);
    mu[s] = 0;
    const fem::Vector u = state(mu);
    return rms_log_scale(problem_, problem_.fields(u, fem::Vector::Zero(u.size()), engine_mu(mu)));
}

fem::Vector RemovalModel::state(const fem::Vector& mu) const {
    fem::Vector u = uf_ - Z_ * mu;
    const auto& cp = problem_.control_problem();
    if (cp.kernel) {  // the optimal constant: zᵀWu = 0
        const fem::Vector wz = cp.W.cwiseProduct(*cp.kernel);
        u -= *cp.kernel * (wz.dot(u) / wz.dot(*cp.kernel));
    }
    return u;
}

double RemovalModel::energy() const {
    const fem::Vector u = state();
    return 0.5 * u.dot(problem_.control_problem().W.cwiseProduct(u));
}

fem::Vector RemovalModel::engine_u() const { return state(); }

fem::Vector RemovalModel::engine_mu() const { return engine_mu(mu_); }

fem::Vector RemovalModel::engine_mu(const fem::Vector& m) const {
    fem::Vector mu = fem::Vector::Zero(problem_.control_problem().size());
    for (size_t j = 0; j < site_.size(); ++j) mu[site_[j]] = m[j];
    return mu;
}

double RemovalModel::rms_u() const {
    const fem::Vector u = state();
    return rms_log_scale(problem_, problem_.fields(u, fem::Vector::Zero(u.size()), engine_mu()));
}

}  // namespace madcones::problems
