#pragma once
// Moreau–Yosida continuation with a semismooth Newton method (paper §5, Fig. 12), generic
// over the problem (control_problem.hpp), the regularizer and the linear-solver backend:
//   Stage I   for γ in the schedule: Newton on  A u = f − μ, Aᵀφ = W(u − y_d), μ = prox_{R/γ}(φ/γ)
//   Stage II  Newton on the exact system with μ = prox_R(μ + φ) (a primal–dual active-set method)
// each warm-started from the previous. Either stage can be run alone (an empty schedule runs
// Stage II from the initial guess), to measure what the continuation buys (§5.2).
#include "control/active_set.hpp"
#include "control/newton_system.hpp"
#include "control/solver_options.hpp"

namespace madcones::control {

SolveResult solve(const ControlProblem& problem, LinearSolverBackend& backend, const SolverOptions& options = {},
                  const InitialGuess& initial = {});

}  // namespace madcones::control
