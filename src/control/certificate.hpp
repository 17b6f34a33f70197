#pragma once
// Optimality certificate of a solve: primal value, pre-dual value at a dual-feasible point,
// and the duality gap in the stable form of conventions.md §2,
//     gap = Σ_i [r_i(μ_i) + r_i*(φ_i) − μ_i φ_i]  +  r_stateᵀ φ  +  ½ r_adjointᵀ W⁻¹ r_adjoint,
// which equals primal − dual identically (derivation in doc/engine.md) but sums small
// non-negative terms instead of subtracting two large numbers. A gap of zero proves global
// optimality of (u, μ) for the convex problem.
#include "control/control_problem.hpp"

namespace madcones::control {

struct Certificate {
    double primal = 0;          // ½(u − y_d)ᵀW(u − y_d) + R(μ)
    double dual = 0;            // gᵀφ − ½φᵀKφ − R*(φ) at φ projected onto dom R*
    double gap = 0;             // stable form above (≥ 0 up to round-off)
    double gap_naive = 0;       // primal − dual, for comparison
    double fenchel_young = 0;   // the complementarity part of the gap
    double state_residual = 0;  // ‖A u − f + μ‖∞
    double adjoint_residual = 0;  // ‖Aᵀφ − W(u − y_d)‖∞
    double control_residual = 0;  // ‖μ − prox_R(μ + φ)‖∞
    double kkt_residual() const;  // max of the three residuals
    double relative_gap() const;  // gap / max(|primal|, tiny)
};

Certificate certify(const ControlProblem& problem, const Vector& u, const Vector& phi, const Vector& mu);

}  // namespace madcones::control
