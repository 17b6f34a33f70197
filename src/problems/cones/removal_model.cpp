#include "problems/cones/removal_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "problems/cones/cone_extraction.hpp"
#include "problems/cones/rms_log_scale.hpp"

namespace madcones::problems {

namespace {

const control::WeightedL1WithBounds* bounded_l1(const ConeProblem& p) {
    return dynamic_cast<const control::WeightedL1WithBounds*>(p.control_problem().regularizer.get());
}

bool unbounded(double lo, double hi) { return std::isinf(lo) && lo < 0 && std::isinf(hi) && hi > 0; }

// Fixes the variable in row k at 0 in the KKT inverse `inv` and its solution `x` (rank-one
// downdate; row and column k become zero); returns the energy's rise. Needs inv(k, k) > 0.
double downdate(Eigen::MatrixXd& inv, fem::Vector& x, int k) {
    const double pkk = inv(k, k);
    const fem::Vector col = inv.col(k);
    const double rise = x[k] * x[k] / (2 * pkk);
    x -= col * (x[k] / pkk);
    inv -= col * col.transpose() / pkk;
    x[k] = 0;
    inv.row(k).setZero();
    inv.col(k).setZero();
    return rise;
}

}  // namespace

// Green's function columns G e_j by site, kept across moves (the screened sites of consecutive
// moves are mostly the same places: armadillo, most of the greedy's time was these solves) and
// shared by copies of the model; forgotten all at once when the cap is reached.
struct RemovalModel::GreenCache {
    std::unordered_map<int, fem::Vector> columns;
    size_t max_columns = 0;
};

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

RemovalModel::RemovalModel(const ConeProblem& p, const std::vector<int>& cone_vertices, size_t green_cache_columns)
    : problem_(&p) {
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
    int kept = 0;
    pos_.assign(n, -1);
    for (int i = 0; i < n; ++i)
        if (i != ground) pos_[i] = kept++;
    std::vector<Eigen::Triplet<double>> t;
    for (int c = 0; c < cp.A.outerSize(); ++c)
        for (control::SparseMatrix::InnerIterator it(cp.A, c); it; ++it)
            if (pos_[it.row()] >= 0 && pos_[it.col()] >= 0) t.emplace_back(pos_[it.row()], pos_[it.col()], it.value());
    control::SparseMatrix Ag(kept, kept);
    Ag.setFromTriplets(t.begin(), t.end());
    auto factor = std::make_shared<Factor>(Ag);
    if (factor->info() != Eigen::Success) throw std::runtime_error("RemovalModel: factorisation failed");
    factor_ = factor;
    green_ = std::make_shared<GreenCache>();
    green_->max_columns = green_cache_columns > 0 ? green_cache_columns : std::max<size_t>(64, static_cast<size_t>(3e7 / n));

    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(kept, m + 1);
    for (int j = 0; j < m; ++j) rhs(pos_[site_[j]], j) = 1.0;
    for (int i = 0; i < n; ++i)
        if (pos_[i] >= 0) rhs(pos_[i], m) = cp.f[i];
    const Eigen::MatrixXd sol = factor_->solve(rhs);
    Z_ = Eigen::MatrixXd::Zero(n, m);
    uf_ = fem::Vector::Zero(n);
    for (int i = 0; i < n; ++i)
        if (pos_[i] >= 0) {
            Z_.row(i) = sol.row(pos_[i]).head(m);
            uf_[i] = sol(pos_[i], m);
        }

    offset_ = cp.kernel ? 1 : 0;
    alive_.assign(m, 1);
    refit();
    const fem::Vector& mass = p.geometry().lumped_mass();
    area_ = mass.sum();
    const auto& w = p.settings().distortion_weight;
    unit_weights_ = (w.size() == 0 || (w.array() == 1.0).all()) && p.settings().no_distortion.empty();
}

void RemovalModel::refit() {
    const auto& cp = problem_->control_problem();
    const int n = cp.size();
    const int m = static_cast<int>(site_.size());
    Eigen::MatrixXd WZ(n, m);
    for (int j = 0; j < m; ++j) WZ.col(j) = weighted(Z_.col(j));
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m + offset_, m + offset_);
    K.bottomRightCorner(m, m) = Z_.transpose() * WZ;
    fem::Vector b(m + offset_);
    b.tail(m) = WZ.transpose() * uf_;  // energy ½|uf − Zμ|²_W̃: gradient −b + Hμ
    if (cp.kernel) {
        for (int j = 0; j < m; ++j) K(0, row(j)) = K(row(j), 0) = (*cp.kernel)[site_[j]];
        b[0] = cp.kernel->dot(cp.f);
    }
    kkt_inv_ = K.partialPivLu().inverse();
    x_ = kkt_inv_ * b;
    energy_ = energy();
}

fem::Vector RemovalModel::grounded_solve(const fem::Vector& rhs) const {
    fem::Vector r(factor_->rows());
    for (size_t i = 0; i < pos_.size(); ++i)
        if (pos_[i] >= 0) r[pos_[i]] = rhs[i];
    const fem::Vector s = factor_->solve(r);
    fem::Vector out = fem::Vector::Zero(static_cast<int>(pos_.size()));
    for (size_t i = 0; i < pos_.size(); ++i)
        if (pos_[i] >= 0) out[i] = s[pos_[i]];
    return out;
}

// W̃ x = W x − (Wz)(zᵀWx)/(zᵀWz): the energy at the optimal constant along the kernel.
fem::Vector RemovalModel::weighted(const fem::Vector& u) const {
    const auto& cp = problem_->control_problem();
    fem::Vector y = cp.W.cwiseProduct(u);
    if (cp.kernel) {
        const fem::Vector wz = cp.W.cwiseProduct(*cp.kernel);
        y -= wz * (wz.dot(u) / wz.dot(*cp.kernel));
    }
    return y;
}

std::vector<int> RemovalModel::cone_vertices() const {
    std::vector<int> v;
    for (int s : cone_slot_) v.push_back(problem_->site_vertex(site_[s]));
    return v;
}

int RemovalModel::cheapest() const {
    const std::vector<int> c = cheapest_removals(1);
    return c.empty() ? -1 : c[0];
}

std::vector<int> RemovalModel::cheapest_removals(int count) const {
    std::vector<double> rise(cone_slot_.size());
    std::vector<int> order;
    for (size_t i = 0; i < cone_slot_.size(); ++i) {
        const int k = row(cone_slot_[i]);
        const double pii = kkt_inv_(k, k);
        if (!(pii > 0)) continue;  // the cone Gauss–Bonnet requires
        rise[i] = x_[k] * x_[k] / (2 * pii);
        order.push_back(static_cast<int>(i));
    }
    std::sort(order.begin(), order.end(), [&](int a, int b) { return rise[a] < rise[b]; });
    // A removal whose re-optimised angles leave some other cone without a cone angle is no
    // removal a flattening can use (elephant --cones 8 once ended with a defect of 6.33 > 2π).
    std::vector<int> out;
    for (int i : order) {
        if (static_cast<int>(out.size()) >= count) break;
        const int k = row(cone_slot_[i]);
        const double step = x_[k] / kkt_inv_(k, k);
        bool usable = true;
        for (int c : cone_slot_)
            if (row(c) != k && !keeps_cone_angle(x_[row(c)] - kkt_inv_(row(c), k) * step, x_[row(c)])) usable = false;
        if (usable) out.push_back(i);
    }
    return out;
}

bool RemovalModel::keeps_cone_angle(double angle, double before) { return has_cone_angle(angle) || !has_cone_angle(before); }

void RemovalModel::remove(int index) {
    const int s = cone_slot_.at(index);
    const int k = row(s);
    if (!(kkt_inv_(k, k) > 0)) throw std::runtime_error("RemovalModel: cone cannot be removed (Gauss–Bonnet)");
    energy_ += downdate(kkt_inv_, x_, k);
    alive_[s] = 0;
    cone_slot_.erase(cone_slot_.begin() + index);
    // Each downdate touches the whole stored inverse, dead rows included: shrink it once a fifth
    // is dead (thinning 1 344 raw cones to 8 on the torus: 53 % of a --cones run in remove()).
    const auto live = std::count(alive_.begin(), alive_.end(), 1);
    if (5 * live < 4 * static_cast<long>(site_.size())) drop_removed();
}

double RemovalModel::rms_u_after(int index, bool exact) const {
    const int k = row(cone_slot_.at(index));
    const double pss = kkt_inv_(k, k);
    if (!(pss > 0)) return std::numeric_limits<double>::infinity();
    if (!exact && unit_weights_) return std::sqrt(std::max(0.0, 2 * (energy_ + x_[k] * x_[k] / (2 * pss)) / area_));
    fem::Vector x = x_ - kkt_inv_.col(k) * (x_[k] / pss);
    x[k] = 0;
    const fem::Vector mu = x.tail(site_.size());
    const fem::Vector u = state(mu);
    return rms_log_scale(*problem_, problem_->fields(u, fem::Vector::Zero(u.size()), engine_mu(mu)));
}

int RemovalModel::exchange_pass(const SiteScreening& screening) {
    // A fresh inverse of the live support: the downdates from a large raw support (nearly
    // dependent Green's functions of neighbouring sites) leave too little accuracy for the
    // bordering (measured: hand_lowres, 298 → 32 cones, moves that raised the true energy).
    drop_removed();
    refit();
    int moved = 0;
    for (int i = 0; i < cones(); ++i) moved += exchange(i, screening);
    return moved;
}

// The best site to add a cone to the optimum (inv, x) of the model: with c = (ζ_j, Zᵀ W̃ y_j),
// y_j = G e_j, ζ_j the kernel's entry, v = K⁻¹c and s = y_jᵀW̃y_j − cᵀv (a bordering of the KKT
// matrix), the new angle is g_j / s and the energy falls by g_j²/(2s), where g_j = y_jᵀW̃u − ζ_j ν
// is the adjoint (G W̃ u)_j less the balance's multiplier — one solve gives it for every site,
// and only the screened sites pay for their y_j. Sites of live cones other than
// `free_slot` (a cone being moved) are not candidates.
RemovalModel::Addition RemovalModel::best_addition(const Eigen::MatrixXd& inv, const fem::Vector& x, int free_slot,
                                                   const SiteScreening& screening) const {
    const auto& cp = problem_->control_problem();
    const fem::Vector mu = x.tail(site_.size());
    const fem::Vector u = uf_ - Z_ * mu;  // W̃ ignores the constant
    fem::Vector gain = grounded_solve(weighted(u));
    if (cp.kernel) gain -= *cp.kernel * x[0];
    std::vector<char> taken(gain.size(), 0);
    for (int c : cone_slot_)
        if (c != free_slot) taken[site_[c]] = 1;
    std::vector<int> order;
    for (int j = 0; j < problem_->num_sites(); ++j)
        if (problem_->site_kind(j) == SiteKind::cone && !taken[j] && pos_[j] >= 0) order.push_back(j);
    // Screened: the largest |g_j| (a cluster around the strongest peak) and the largest local
    // maxima of |g| over the matrix graph (one site per peak: distinct places). Either alone
    // was worse somewhere (doc/cone-budgets.md, "Exchange moves").
    const auto by_gain = [&](int a, int b) { return std::abs(gain[a]) > std::abs(gain[b]); };
    std::vector<int> local_maxima;
    if (screening.peaks > 0) {
        for (int j : order) {
            bool peak = true;
            for (control::SparseMatrix::InnerIterator it(cp.A, j); it && peak; ++it)
                if (it.row() != j && std::abs(gain[it.row()]) > std::abs(gain[j])) peak = false;
            if (peak) local_maxima.push_back(j);
        }
        const int tp = std::min<int>(screening.peaks, static_cast<int>(local_maxima.size()));
        std::partial_sort(local_maxima.begin(), local_maxima.begin() + tp, local_maxima.end(), by_gain);
        local_maxima.resize(tp);
    }
    const int top = std::min<int>(std::max(screening.top, 0), static_cast<int>(order.size()));
    std::partial_sort(order.begin(), order.begin() + top, order.end(), by_gain);
    order.resize(top);
    for (int j : local_maxima)
        if (std::find(order.begin(), order.end(), j) == order.end()) order.push_back(j);
    const std::vector<fem::Vector> columns = green_columns(order);
    Addition best;
    for (size_t c = 0; c < order.size(); ++c) {
        const int j = order[c];
        const fem::Vector& z = columns[c];
        const fem::Vector wz = weighted(z);
        fem::Vector cj(x.size());
        if (cp.kernel) cj[0] = (*cp.kernel)[j];
        cj.tail(site_.size()) = Z_.transpose() * wz;
        const fem::Vector v = inv * cj;
        const double sj = z.dot(wz) - cj.dot(v);
        if (!(sj > 1e-12 * z.dot(wz))) continue;
        const double drop = gain[j] * gain[j] / (2 * sj), angle = gain[j] / sj;
        if (!(drop > best.drop)) continue;
        // No cone may lose its cone angle (defect ≥ 2π) by the addition, the new one included.
        bool usable = keeps_cone_angle(angle, 0.0);
        for (int c : cone_slot_)
            if (c != free_slot && !keeps_cone_angle(x[row(c)] - v[row(c)] * angle, x_[row(c)])) usable = false;
        if (usable) best = Addition{j, drop, angle, sj, z, v};
    }
    return best;
}

std::vector<fem::Vector> RemovalModel::green_columns(const std::vector<int>& sites) const {
    std::vector<fem::Vector> out(sites.size());
    std::vector<int> missing;  // indices into sites
    for (size_t c = 0; c < sites.size(); ++c) {
        const auto it = green_->columns.find(sites[c]);
        if (it != green_->columns.end()) out[c] = it->second;
        else missing.push_back(static_cast<int>(c));
    }
    if (missing.empty()) return out;
    // One multi-column solve (supernodal triangular solves on a block).
    Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(factor_->rows(), static_cast<int>(missing.size()));
    for (size_t k = 0; k < missing.size(); ++k) unit(pos_[sites[missing[k]]], static_cast<int>(k)) = 1.0;
    const Eigen::MatrixXd solved = factor_->solve(unit);
    if (green_->columns.size() + missing.size() > green_->max_columns) green_->columns.clear();
    for (size_t k = 0; k < missing.size(); ++k) {
        fem::Vector z = fem::Vector::Zero(static_cast<int>(pos_.size()));
        for (size_t i = 0; i < pos_.size(); ++i)
            if (pos_[i] >= 0) z[i] = solved(pos_[i], static_cast<int>(k));
        out[missing[k]] = z;
        green_->columns[sites[missing[k]]] = std::move(z);
    }
    return out;
}

// Applies `a` to (inv, x) if the true energy of the result is below `below` (the bordering's
// prediction is only as accurate as the inverse); the new variable's slot is returned (−1: not applied).
int RemovalModel::apply_addition(Eigen::MatrixXd inv, fem::Vector x, const Addition& a, double below) {
    const auto& cp = problem_->control_problem();
    if (a.site < 0) return -1;
    const int m = static_cast<int>(site_.size());
    x -= a.v * a.angle;
    const fem::Vector u_new = with_optimal_constant(uf_ - Z_ * x.tail(m) - a.z * a.angle);
    const double true_energy = 0.5 * u_new.dot(cp.W.cwiseProduct(u_new));
    if (!(true_energy < below)) return -1;
    Eigen::MatrixXd grown(inv.rows() + 1, inv.cols() + 1);
    grown.topLeftCorner(inv.rows(), inv.cols()) = inv + a.v * a.v.transpose() / a.s;
    grown.topRightCorner(inv.rows(), 1) = -a.v / a.s;
    grown.bottomLeftCorner(1, inv.cols()) = -a.v.transpose() / a.s;
    grown(inv.rows(), inv.cols()) = 1 / a.s;
    kkt_inv_ = std::move(grown);
    x_.resize(x.size() + 1);
    x_ << x, a.angle;
    Z_.conservativeResize(Eigen::NoChange, m + 1);
    Z_.col(m) = a.z;
    site_.push_back(a.site);
    alive_.push_back(1);
    energy_ = true_energy;
    return m;
}

// Cone `index` removed (downdate, as in remove()) and a cone added at the best site, if that
// lowers the energy.
bool RemovalModel::exchange(int index, const SiteScreening& screening) {
    const int s = cone_slot_.at(index);
    const int k = row(s);
    if (!(kkt_inv_(k, k) > 0)) return false;  // the cone Gauss–Bonnet requires
    Eigen::MatrixXd inv = kkt_inv_;
    fem::Vector x = x_;
    const double energy = energy_ + downdate(inv, x, k);
    const Addition a = best_addition(inv, x, s, screening);
    if (a.site < 0 || !(energy - a.drop < energy_ * (1 - 1e-10))) return false;
    const int slot = apply_addition(std::move(inv), std::move(x), a, energy_ * (1 - 1e-10));
    if (slot < 0) return false;
    alive_[s] = 0;
    cone_slot_[index] = slot;
    return true;
}

bool RemovalModel::add_cone(const SiteScreening& screening) {
    drop_removed();
    refit();
    const Addition a = best_addition(kkt_inv_, x_, -1, screening);
    const int slot = apply_addition(kkt_inv_, x_, a, energy_ * (1 - 1e-10));
    if (slot < 0) return false;
    cone_slot_.push_back(slot);
    return true;
}

void RemovalModel::drop_removed() {
    std::vector<int> keep, slot_of(site_.size(), -1), rows;
    for (int r = 0; r < offset_; ++r) rows.push_back(r);
    for (size_t j = 0; j < site_.size(); ++j)
        if (alive_[j]) slot_of[j] = static_cast<int>(keep.size()), keep.push_back(static_cast<int>(j)), rows.push_back(row(j));
    if (keep.size() == site_.size()) return;
    Z_ = Eigen::MatrixXd(Z_(Eigen::all, keep));
    kkt_inv_ = Eigen::MatrixXd(kkt_inv_(rows, rows));
    x_ = fem::Vector(x_(rows));
    std::vector<int> sites;
    for (int j : keep) sites.push_back(site_[j]);
    site_ = std::move(sites);
    alive_.assign(site_.size(), 1);
    for (int& c : cone_slot_) c = slot_of[c];
}

fem::Vector RemovalModel::state(const fem::Vector& mu) const { return with_optimal_constant(uf_ - Z_ * mu); }

fem::Vector RemovalModel::with_optimal_constant(fem::Vector u) const {
    const auto& cp = problem_->control_problem();
    if (cp.kernel) {  // zᵀWu = 0
        const fem::Vector wz = cp.W.cwiseProduct(*cp.kernel);
        u -= *cp.kernel * (wz.dot(u) / wz.dot(*cp.kernel));
    }
    return u;
}

double RemovalModel::energy() const {
    const fem::Vector u = state();
    return 0.5 * u.dot(problem_->control_problem().W.cwiseProduct(u));
}

fem::Vector RemovalModel::engine_u() const { return state(); }

fem::Vector RemovalModel::engine_mu() const { return engine_mu(mu()); }

fem::Vector RemovalModel::engine_mu(const fem::Vector& m) const {
    fem::Vector mu = fem::Vector::Zero(problem_->control_problem().size());
    for (size_t j = 0; j < site_.size(); ++j) mu[site_[j]] = m[j];
    return mu;
}

double RemovalModel::rms_u() const {
    const fem::Vector u = state();
    return rms_log_scale(*problem_, problem_->fields(u, fem::Vector::Zero(u.size()), engine_mu()));
}

}  // namespace madcones::problems
