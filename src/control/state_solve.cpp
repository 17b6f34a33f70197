#include "control/state_solve.hpp"

#include <cmath>
#include <stdexcept>

namespace madcones::control {

StateSolver::StateSolver(const ControlProblem& p) : problem_(p), own_(std::in_place, p.A, p.kernel), operator_(&*own_) {}

StateSolver::StateSolver(const ControlProblem& p, const StateOperator& op) : problem_(p), operator_(&op) {}

Vector StateSolver::solve(const Vector& mu) const {
    const ControlProblem& p = problem_;
    const Vector rhs = p.f - p.apply_B(mu);
    if (p.kernel) {
        const Vector& z = *p.kernel;
        // Relative to the data, not to f − μ itself, which vanishes where the control cancels
        // f (a cube: cones exactly at its corners, f − μ ≈ 0 everywhere).
        const double imbalance = z.dot(rhs),
                     scale = z.cwiseAbs().dot(p.f.cwiseAbs() + p.apply_B(mu).cwiseAbs()) + 1e-300;
        if (std::abs(imbalance) > 1e-9 * scale)
            throw std::invalid_argument("solve_state: the control does not balance the kernel (zᵀ(f − μ) = " +
                                        std::to_string(imbalance) + ", relative " + std::to_string(imbalance / scale) + ")");
    }
    Vector u = operator_->solve(rhs);
    if (p.kernel) {
        const Vector& z = *p.kernel;
        const Vector Wz = p.W.cwiseProduct(z);
        u -= (Wz.dot(u - p.target()) / Wz.dot(z)) * z;
    }
    return u;
}

Vector solve_state(const ControlProblem& problem, const Vector& mu) { return StateSolver(problem).solve(mu); }

double tracking_energy(const ControlProblem& p, const Vector& u) {
    const Vector e = u - p.target();
    return 0.5 * e.dot(p.W.cwiseProduct(e));
}

}  // namespace madcones::control
