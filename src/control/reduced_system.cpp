#include "control/reduced_system.hpp"

#include <stdexcept>

namespace madcones::control {

ReducedSystem::ReducedSystem(const ControlProblem& problem) : problem_(problem) {
    if (problem.has_control_operator())
        throw std::invalid_argument("a control operator B ≠ I needs the unreduced backend (--backend eigen)");
    if (problem.has_zero_weights())
        throw std::invalid_argument(
            "zero tracking weights (a distortion mask) need the unreduced backend (--backend eigen): the reduced "
            "system A W⁻¹ Aᵀ does not exist");
    W_inv_ = problem.W.cwiseInverse();
}

const SparseMatrix& ReducedSystem::pattern() const {
    if (K_.rows() == problem_.size() && problem_.size() > 0) return K_;
    const SparseMatrix At = problem_.A.transpose();
    K_ = (problem_.A * W_inv_.asDiagonal() * At).pruned(0.0, 0.0);
    // Every diagonal entry must exist structurally (fixed rows become identity rows).
    SparseMatrix I(K_.rows(), K_.cols());
    I.setIdentity();
    K_ = K_ + 0.0 * I;
    K_.makeCompressed();
    diagonal_position_.assign(K_.cols(), -1);
    for (int c = 0; c < K_.outerSize(); ++c)
        for (int p = K_.outerIndexPtr()[c]; p < K_.outerIndexPtr()[c + 1]; ++p)
            if (K_.innerIndexPtr()[p] == c) diagonal_position_[c] = p;
    return K_;
}

Vector ReducedSystem::apply_K(const Vector& v) const {
    return problem_.A * (W_inv_.asDiagonal() * (problem_.A.transpose() * v)).eval();
}

ReducedSystem::Split ReducedSystem::split(const NewtonSystem& s) const {
    const int n = problem_.size();
    const Vector t = -s.r_state - problem_.A * (W_inv_.asDiagonal() * s.r_adjoint);
    Split out{Vector::Zero(n), Vector::Zero(n), Vector::Zero(n), Mask(n, 0)};
    for (int i = 0; i < n; ++i)
        if (s.a[i] == 0.0) {
            if (!(s.b[i] > 0.0)) throw std::logic_error("reduced system: fixed index needs b > 0");
            out.fixed[i] = 1;
            out.fixed_value[i] = s.r_control[i] / s.b[i];
        } else {
            out.rhs[i] = t[i] + s.r_control[i] / s.a[i];
            out.D[i] = s.b[i] / s.a[i];
        }
    return out;
}

ReducedSystem::Reduced ReducedSystem::reduce(const NewtonSystem& s) const {
    const int n = problem_.size();
    const Split parts = split(s);
    const Mask& fixed = parts.fixed;
    Reduced out{pattern(), Vector(n)};
    const Vector coupling = apply_K(parts.fixed_value);  // moves the known δφ to the right-hand side
    for (int i = 0; i < n; ++i) out.rhs[i] = fixed[i] ? parts.fixed_value[i] : parts.rhs[i] - coupling[i];
    double* val = out.matrix.valuePtr();
    for (int c = 0; c < n; ++c)
        for (int p = out.matrix.outerIndexPtr()[c]; p < out.matrix.outerIndexPtr()[c + 1]; ++p) {
            const int r = out.matrix.innerIndexPtr()[p];
            if (fixed[r] || fixed[c]) val[p] = (r == c) ? 1.0 : 0.0;
        }
    for (int i = 0; i < n; ++i)
        if (!fixed[i]) val[diagonal_position_[i]] += parts.D[i];
    return out;
}

NewtonStep ReducedSystem::recover(const NewtonSystem& s, const Vector& dphi) const {
    const int n = problem_.size();
    NewtonStep step;
    step.dphi = dphi;
    const Vector t = -s.r_state - problem_.A * (W_inv_.asDiagonal() * s.r_adjoint);
    const Vector At_dphi = problem_.A.transpose() * dphi;
    const Vector Kd = problem_.A * (W_inv_.asDiagonal() * At_dphi).eval();  // K δφ, K not formed
    step.dmu.resize(n);
    for (int i = 0; i < n; ++i)
        step.dmu[i] = s.a[i] == 0.0 ? t[i] - Kd[i] : (s.b[i] * dphi[i] - s.r_control[i]) / s.a[i];
    step.du = W_inv_.asDiagonal() * (At_dphi + s.r_adjoint);
    return step;
}

}  // namespace madcones::control
