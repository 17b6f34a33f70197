#include "control/distributed_responses.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/distributed_active_point.hpp"  // CollectiveFailure

namespace madcones::control {

namespace {
using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
}  // namespace

DistributedResponses::DistributedResponses(const DistributedLayout& layout, const RowMatrix& A, const Vector& W, const Vector& f,
                                           const std::optional<Vector>& kernel)
    : layout_(layout), ghosts_(layout, A), W_(W), f_(f), z_(kernel) {
    if (z_) {
        int local = -1;
        double best = -1;
        for (int i = 0; i < layout.owned(); ++i)
            if (std::abs((*z_)[i]) > best) best = std::abs((*z_)[i]), local = layout.first() + i;
        ground_ = layout.max_location(best, local).second;
        Wz_ = W.cwiseProduct(*z_);
        zWz_ = layout.sum(Wz_.dot(*z_));
        zz_ = layout.sum(z_->squaredNorm());
    }
    // Grounded as PETSc receives the rows (row and column ground_ the identity).
    try {
        factor_ = std::make_unique<PetscStateFactor>(A, true, ground_);
    } catch (const PetscStateFactorFailure&) {
        try {
            factor_ = std::make_unique<PetscStateFactor>(A, false, ground_);
        } catch (const PetscStateFactorFailure&) {
            throw CollectiveFailure("the state operator is singular beyond its declared kernel");
        }
    }
}

void DistributedResponses::balance(Eigen::MatrixXd& R) const {
    if (!z_) return;
    Eigen::MatrixXd zR = z_->transpose() * R;
    layout_.sum_in_place(zR);
    R -= *z_ * (zR / zz_);
    if (layout_.owns(ground_)) R.row(ground_ - layout_.first()).setZero();
}

Eigen::MatrixXd DistributedResponses::solve(Eigen::MatrixXd R) const {
    balance(R);
    rhs_solves_ += static_cast<int>(R.cols());
    Eigen::MatrixXd X = factor_->solve_owned(R, false);
    if (z_ && layout_.owns(ground_)) X.row(ground_ - layout_.first()).setZero();
    return X;
}

Vector DistributedResponses::project(Vector v) const {
    if (z_) v -= (layout_.sum(Wz_.dot(v)) / zWz_) * *z_;
    return v;
}

Vector DistributedResponses::balanced_dual(Vector phi) const {
    // qᵀφ = φ_ground / z_ground: the ground's owner knows it.
    if (z_) phi -= layout_.sum(layout_.owns(ground_) ? phi[ground_ - layout_.first()] / (*z_)[ground_ - layout_.first()] : 0.0) * *z_;
    return phi;
}

Vector DistributedResponses::state(const Vector& mu) const { return project(solve(Eigen::MatrixXd(f_ - mu)).col(0)); }

Vector DistributedResponses::adjoint_gradient(const Vector& u) const {
    return balanced_dual(solve(Eigen::MatrixXd(W_.cwiseProduct(u))).col(0));
}

const Vector& DistributedResponses::data_gradient() const {
    if (have_b_) return b_;
    Vector rhs = f_;
    if (z_) {
        const double beta = layout_.sum(z_->dot(f_));
        if (layout_.owns(ground_)) rhs[ground_ - layout_.first()] -= beta / (*z_)[ground_ - layout_.first()];
    }
    const Vector r0 = project(solve(Eigen::MatrixXd(rhs)).col(0));
    b_ = balanced_dual(solve(Eigen::MatrixXd(W_.cwiseProduct(r0))).col(0));
    have_b_ = true;
    return b_;
}

void DistributedResponses::require(const std::vector<int>& atoms) {
    std::vector<int> fresh;
    std::unordered_map<int, char> seen;
    for (int i : atoms)
        if (!slot_.count(i) && seen.emplace(i, 1).second) fresh.push_back(i);
    if (fresh.empty()) return;
    // Blocks of right-hand sides, a few hundred MB of the largest rank's rows at a time (as
    // AtomResponses); the same size on every rank, from the layout.
    int largest = 1;
    for (int r = 0; r < layout_.ranks(); ++r) largest = std::max(largest, layout_.offsets[r + 1] - layout_.offsets[r]);
    const int block = std::clamp(static_cast<int>(2.5e8 / (2.0 * sizeof(double) * largest)), 1, 128);
    for (size_t start = 0; start < fresh.size(); start += block)
        solve_new(std::vector<int>(fresh.begin() + static_cast<long>(start),
                                   fresh.begin() + static_cast<long>(std::min(fresh.size(), start + block))));
}

void DistributedResponses::solve_new(const std::vector<int>& fresh) {
    const int k = static_cast<int>(fresh.size()), first = met(), owned = layout_.owned();
    // The balanced unit controls ê_a = e_a − z_a q, their state responses Π A⁻¹ ê_a, and the
    // responses' adjoints R_a (the Gram matrix's columns over every control).
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(owned, k);
    const Vector z_fresh = z_ ? layout_.values_at(fresh, *z_) : Vector();
    for (int c = 0; c < k; ++c) {
        if (layout_.owns(fresh[c])) E(fresh[c] - layout_.first(), c) = 1.0;
        if (z_ && layout_.owns(ground_)) E(ground_ - layout_.first(), c) -= z_fresh[c] / (*z_)[ground_ - layout_.first()];
    }
    Eigen::MatrixXd X = solve(std::move(E));
    for (int c = 0; c < k; ++c) X.col(c) = project(X.col(c));
    for (int c = 0; c < k; ++c) X.col(c) = W_.cwiseProduct(X.col(c));
    Eigen::MatrixXd R = solve(std::move(X));
    for (int c = 0; c < k; ++c) R.col(c) = balanced_dual(R.col(c));
    for (int c = 0; c < k; ++c) {
        slot_[fresh[c]] = first + c;
        atom_of_slot_.push_back(fresh[c]);
    }
    // Rows of the new atoms against every atom met: the owners' entries, summed.
    const int all = met();
    Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(all, k);
    for (int c = 0; c < k; ++c)
        for (int j = 0; j < all; ++j)
            if (layout_.owns(atom_of_slot_[j])) rows(j, c) = R(atom_of_slot_[j] - layout_.first(), c);
    layout_.sum_in_place(rows);
    if (all > G_.rows()) {
        Eigen::MatrixXd grown = Eigen::MatrixXd::Zero(std::max(all, 2 * static_cast<int>(G_.rows())), std::max(all, 2 * static_cast<int>(G_.rows())));
        grown.topLeftCorner(first, first) = G_.topLeftCorner(first, first);
        G_.swap(grown);
    }
    for (int c = 0; c < k; ++c) {
        const int sc = first + c;
        for (int j = 0; j < first; ++j) G_(sc, j) = G_(j, sc) = rows(j, c);
        for (int d = 0; d <= c; ++d) G_(sc, first + d) = G_(first + d, sc) = 0.5 * (rows(first + d, c) + rows(sc, d));
    }
}

Eigen::MatrixXd DistributedResponses::gram(const std::vector<int>& atoms) const {
    const int s = static_cast<int>(atoms.size());
    Eigen::MatrixXd H(s, s);
    for (int b = 0; b < s; ++b)
        for (int a = 0; a < s; ++a) H(a, b) = G_(slot_.at(atoms[a]), slot_.at(atoms[b]));
    return H;
}

}  // namespace madcones::control
