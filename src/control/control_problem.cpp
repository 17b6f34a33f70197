#include "control/control_problem.hpp"

#include <stdexcept>

namespace madcones::control {

void ControlProblem::check() const {
    const int n = size();
    if (A.rows() != n || A.cols() != n) throw std::invalid_argument("control problem: A must be n×n with n = |f|");
    if (W.size() != n) throw std::invalid_argument("control problem: W has the wrong length");
    if (!(W.array() >= 0.0).all() || !(W.array() > 0.0).any())
        throw std::invalid_argument("control problem: W must be non-negative and not all zero");
    if (y_target.size() && y_target.size() != n) throw std::invalid_argument("control problem: y_d has the wrong length");
    if (has_control_operator() && B.rows() != n) throw std::invalid_argument("control problem: B must have n rows");
    if (!regularizer || regularizer->size() != num_controls())
        throw std::invalid_argument("control problem: regularizer missing or of the wrong size");
    if (regularization_weight.size() &&
        (regularization_weight.size() != num_controls() || !(regularization_weight.array() > 0.0).all() ||
         !regularization_weight.allFinite()))
        throw std::invalid_argument("control problem: regularization weights must be positive, one per control");
    if (!f.allFinite() || !W.allFinite()) throw std::invalid_argument("control problem: non-finite data");
    if (kernel) {
        if (kernel->size() != n || !(kernel->array() > 0.0).all())
            throw std::invalid_argument("control problem: kernel vector must be positive");
        const double scale = A.cwiseAbs().sum() / n + 1e-300;
        if ((A * *kernel).cwiseAbs().maxCoeff() > 1e-9 * scale * kernel->cwiseAbs().maxCoeff())
            throw std::invalid_argument("control problem: A z ≠ 0 for the declared kernel vector");
        const auto [lo, hi] = kernel_balance_range();
        // zᵀf is a sum of terms of both signs that may cancel (Gauss–Bonnet on a torus: 2πχ = 0
        // to round-off), so the tolerance is relative to the terms, not to the sum.
        const double target = kernel->dot(f), tol = 1e-10 * kernel->cwiseAbs().dot(f.cwiseAbs());
        if (target < lo - tol || target > hi + tol)
            throw std::invalid_argument("control problem is infeasible: zᵀμ must equal zᵀf = " + std::to_string(target) +
                                        " but the regularizer allows only [" + std::to_string(lo) + ", " +
                                        std::to_string(hi) + "]");
    }
}

Vector ControlProblem::W_pseudo_inverse() const {
    Vector w(W.size());
    for (int i = 0; i < W.size(); ++i) w[i] = W[i] > 0 ? 1.0 / W[i] : 0.0;
    return w;
}

Vector ControlProblem::state_from_adjoint(const Vector& phi, const Vector& u) const {
    const Vector Atphi = A.transpose() * phi, yd = target();
    Vector out(size());
    for (int i = 0; i < size(); ++i) out[i] = W[i] > 0 ? yd[i] + Atphi[i] / W[i] : (u.size() ? u[i] : yd[i]);
    return out;
}

std::pair<double, double> ControlProblem::kernel_balance_range() const {
    // zᵀBμ = Σ_j (Bᵀz)_j μ_j; every (Bᵀz)_j ≥ 0 for the operators used here (z > 0, B ≥ 0).
    const Vector Btz = apply_Bt(*kernel);
    double lo = 0.0, hi = 0.0;
    for (int j = 0; j < num_controls(); ++j) {
        const auto [a, b] = regularizer->domain(j);
        if (Btz[j] == 0.0) continue;
        lo += Btz[j] * a;
        hi += Btz[j] * b;
    }
    return {lo, hi};
}

}  // namespace madcones::control
