#include "control/atom_responses.hpp"

#include <algorithm>
#include <cmath>

namespace madcones::control {

AtomResponses::AtomResponses(const ControlProblem& p, const StateOperator& op, double memory_cap_bytes,
                             double column_memory_bytes)
    : p_(p), op_(op), y_(p.target()), slot_(p.size(), -1) {
    max_columns_ = static_cast<size_t>(std::max(0.0, column_memory_bytes) / (sizeof(double) * std::max(1, p.size())));
    // f − μ = (f − βq) − Σ μ_i (e_i − z_i q) with zᵀq = 1 makes every piece balanced.
    if (op.has_kernel()) {
        const Vector& z = op.kernel();
        q_ = Vector::Zero(p.size());
        q_[op.ground()] = 1.0 / z[op.ground()];
        Wz_ = p.W.cwiseProduct(z);
        zWz_ = Wz_.dot(z);
    }
    max_slots_ = std::max(64, static_cast<int>(std::sqrt(memory_cap_bytes / sizeof(double))));
}

Vector AtomResponses::project(Vector v) const {
    if (op_.has_kernel()) v -= (Wz_.dot(v) / zWz_) * op_.kernel();
    return v;
}

Vector AtomResponses::balanced_dual(Vector phi) const {
    if (op_.has_kernel()) phi -= q_.dot(phi) * op_.kernel();
    return phi;
}

Vector AtomResponses::state(const Vector& mu) const { return y_ + project(op_.solve(p_.f - mu) - y_); }

Vector AtomResponses::adjoint_gradient(const Vector& u) const {
    return balanced_dual(op_.solve_transposed(p_.W.cwiseProduct(u - y_)));
}

const Vector& AtomResponses::data_gradient() const {
    if (b_.size()) return b_;
    Vector rhs = p_.f;
    if (op_.has_kernel()) rhs -= op_.kernel().dot(p_.f) * q_;
    const Vector r0 = project(op_.solve(rhs) - y_);
    b_ = balanced_dual(op_.solve_transposed(p_.W.cwiseProduct(r0)));
    return b_;
}

Vector AtomResponses::adjoint_of(const std::vector<int>& atoms, const Vector& x) const {
    auto missing = [&] {
        std::vector<int> m;
        for (size_t a = 0; a < atoms.size(); ++a)
            if (x[static_cast<Eigen::Index>(a)] != 0.0 && !column_of_.count(atoms[a])) m.push_back(atoms[a]);
        return m;
    };
    // A missing column costs two solves, like the direct way: solve one (or two, as a block)
    // and keep it, so the support's columns come back after the cap pushed them out.
    if (const auto m = missing(); !m.empty() && m.size() <= 2) responses_of(m);
    if (!missing().empty()) {  // many missing, or the cap is smaller than the support
        Vector mu = Vector::Zero(p_.size());
        for (size_t a = 0; a < atoms.size(); ++a) mu[atoms[a]] += x[static_cast<Eigen::Index>(a)];
        return adjoint_gradient(state(mu));
    }
    Vector phi = data_gradient();
    for (size_t a = 0; a < atoms.size(); ++a) {
        if (x[static_cast<Eigen::Index>(a)] == 0.0) continue;
        const auto it = column_of_.at(atoms[a]);
        phi -= x[static_cast<Eigen::Index>(a)] * it->second;
        columns_.splice(columns_.end(), columns_, it);  // most recently used
    }
    return phi;
}

const Vector* AtomResponses::kept_column(int atom) const {
    const auto it = column_of_.find(atom);
    if (it == column_of_.end()) return nullptr;
    columns_.splice(columns_.end(), columns_, it->second);
    return &it->second->second;
}

void AtomResponses::require_diagonal(const std::vector<int>& atoms) {
    std::vector<int> fresh;
    for (int j : atoms)
        if (slot_[j] < 0 && !diagonal_.count(j)) fresh.push_back(j);
    if (fresh.empty()) return;
    const Eigen::MatrixXd X = state_responses(fresh);
    for (size_t c = 0; c < fresh.size(); ++c)
        diagonal_[fresh[c]] = X.col(static_cast<Eigen::Index>(c)).dot(p_.W.cwiseProduct(X.col(static_cast<Eigen::Index>(c))));
}

double AtomResponses::diagonal(int atom) const {
    if (slot_[atom] >= 0) return G_(slot_[atom], slot_[atom]);
    return diagonal_.at(atom);
}

void AtomResponses::require(const std::vector<int>& atoms) {
    std::vector<int> fresh;
    for (int i : atoms)
        if (slot_[i] < 0) fresh.push_back(i);
    if (fresh.empty()) return;
    if (met() + static_cast<int>(fresh.size()) > max_slots_) forget_all_but(atoms);
    const int needed = met() + static_cast<int>(fresh.size());
    if (needed > G_.rows()) {
        const int capacity = std::min(std::max(needed, 2 * static_cast<int>(G_.rows())), std::max(needed, max_slots_));
        Eigen::MatrixXd grown(capacity, capacity);
        grown.topLeftCorner(met(), met()) = G_.topLeftCorner(met(), met());
        G_.swap(grown);
    }
    // Blocks of right-hand sides: a few hundred MB of n-vectors at a time.
    const int n = p_.size();
    const int block = std::clamp(static_cast<int>(2.5e8 / (2.0 * sizeof(double) * n)), 1, 128);
    for (size_t start = 0; start < fresh.size(); start += block)
        solve_new(std::vector<int>(fresh.begin() + start, fresh.begin() + std::min(fresh.size(), start + block)));
}

Eigen::MatrixXd AtomResponses::state_responses(const std::vector<int>& atoms) const {
    const int n = p_.size(), k = static_cast<int>(atoms.size());
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, k);
    for (int c = 0; c < k; ++c) {
        E(atoms[c], c) = 1.0;
        if (op_.has_kernel()) E.col(c) -= op_.kernel()[atoms[c]] * q_;
    }
    Eigen::MatrixXd X = op_.solve_block(std::move(E));
    for (int c = 0; c < k; ++c) X.col(c) = project(X.col(c));
    return X;
}

Eigen::MatrixXd AtomResponses::responses_of(const std::vector<int>& atoms) const {
    const int k = static_cast<int>(atoms.size());
    Eigen::MatrixXd X = state_responses(atoms);
    for (int c = 0; c < k; ++c) X.col(c) = p_.W.cwiseProduct(X.col(c));
    Eigen::MatrixXd R = op_.solve_transposed_block(std::move(X));
    for (int c = 0; c < k; ++c) R.col(c) = balanced_dual(R.col(c));
    for (int c = 0; c < k && max_columns_ > 0; ++c) {
        if (column_of_.count(atoms[c])) continue;  // solved again after the Gram cap forgot it
        if (columns_.size() >= max_columns_) {
            column_of_.erase(columns_.front().first);
            columns_.pop_front();
        }
        columns_.emplace_back(atoms[c], R.col(c));
        column_of_[atoms[c]] = std::prev(columns_.end());
    }
    return R;
}

void AtomResponses::solve_new(const std::vector<int>& fresh) {
    const int k = static_cast<int>(fresh.size());
    const Eigen::MatrixXd R = responses_of(fresh);
    // Slots for the block, then its rows against every atom met (itself included).
    const int first = met();
    for (int c = 0; c < k; ++c) {
        slot_[fresh[c]] = first + c;
        atom_of_slot_.push_back(fresh[c]);
    }
    for (int c = 0; c < k; ++c) {
        const int sc = first + c;
        for (int j = 0; j < first; ++j) G_(sc, j) = G_(j, sc) = R(atom_of_slot_[j], c);
        // Within the block both H_ab and H_ba were computed; their mean is exactly symmetric.
        for (int d = 0; d <= c; ++d) G_(sc, first + d) = G_(first + d, sc) = 0.5 * (R(fresh[d], c) + R(fresh[c], d));
    }
}

void AtomResponses::forget_all_but(const std::vector<int>& keep) {
    std::vector<char> kept(p_.size(), 0);
    for (int i : keep) kept[i] = 1;
    std::vector<int> slots;
    for (int s = 0; s < met(); ++s)
        if (kept[atom_of_slot_[s]]) slots.push_back(s);
        else slot_[atom_of_slot_[s]] = -1, ++forgotten_;
    // Compact in place: slots only move down, so reading (slots[a], slots[b]) is never
    // overwritten before it is read when a and b increase.
    const int m = static_cast<int>(slots.size());
    for (int b = 0; b < m; ++b)
        for (int a = 0; a < m; ++a) G_(a, b) = G_(slots[a], slots[b]);
    std::vector<int> atoms(m);
    for (int a = 0; a < m; ++a) atoms[a] = atom_of_slot_[slots[a]], slot_[atoms[a]] = a;
    atom_of_slot_ = std::move(atoms);
}

Eigen::MatrixXd AtomResponses::gram(const std::vector<int>& atoms) const {
    const int s = static_cast<int>(atoms.size());
    Eigen::MatrixXd H(s, s);
    for (int b = 0; b < s; ++b)
        for (int a = 0; a < s; ++a) H(a, b) = G_(slot_[atoms[a]], slot_[atoms[b]]);
    return H;
}

}  // namespace madcones::control
