#pragma once
// The kernel mode of a singular state operator (closed surfaces, conventions.md §3).
//
// If A z = Aᵀz = 0 then φ ↦ φ + c z leaves the state u and the equations' linear parts
// unchanged, and zᵀ of the state equation reads zᵀμ = zᵀf (for cones: total angle = 2πχ,
// Gauss–Bonnet). In Stage I, μ = prox_{R/γ}(φ/γ) depends on c monotonically, so the c that
// satisfies this balance is the exact maximiser of the regularised pre-dual along z. Newton
// alone cannot find it while no index is free (its matrix is singular there), so the engine
// solves this one-dimensional monotone equation explicitly after each Stage I step.
#include "control/control_problem.hpp"

namespace madcones::control {

// Shifts φ by c z so that zᵀμ(φ) = zᵀf with μ = prox_{R/γ}(φ/γ), and updates μ accordingly.
// Where the balance holds on a whole interval of c (e.g. χ = 0 and no cone), the midpoint of
// the interval is taken, which keeps φ furthest from the bounds. Throws std::runtime_error if
// no shift can balance (the regularizer's bounds cannot absorb zᵀf: an infeasible problem).
void balance_kernel_mode(const ControlProblem& problem, Vector& phi, Vector& mu, double gamma);

}  // namespace madcones::control
