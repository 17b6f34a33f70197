#pragma once
// The state for a given control: u with A u = f − μ, and, if A has the kernel z, the
// component along z chosen optimally (zᵀW(u − y_d) = 0), as at every optimum. Used to
// evaluate a control that did not come out of an optimisation (e.g. merged cones).
#include "control/control_problem.hpp"

namespace madcones::control {

// Throws std::invalid_argument if zᵀ(f − μ) ≠ 0 beyond round-off (no state exists).
Vector solve_state(const ControlProblem& problem, const Vector& mu);

// ½(u − y_d)ᵀW(u − y_d) of that state.
double tracking_energy(const ControlProblem& problem, const Vector& u);

}  // namespace madcones::control
