#pragma once
// The state for a given control: u with A u = f − Bμ, and, if A has the kernel z, the
// component along z chosen optimally (zᵀW(u − y_d) = 0), as at every optimum. Used to
// evaluate controls that did not come out of an optimisation (e.g. merged cones), often
// many of them for one problem: StateSolver factorises A once and solves for each.
#include "control/control_problem.hpp"
#include "control/state_operator.hpp"

#include <optional>

namespace madcones::control {

class StateSolver {
public:
    // Factorises (grounded) A once (StateOperator: CHOLMOD's Cholesky if A is symmetric
    // positive definite, else a sparse LU). Throws std::runtime_error if A is singular beyond
    // its declared kernel.
    explicit StateSolver(const ControlProblem& problem);
    // Borrows a factorisation of the problem's A (which must outlive the solver).
    StateSolver(const ControlProblem& problem, const StateOperator& op);
    // Not copied or moved: operator_ may point into own_.
    StateSolver(const StateSolver&) = delete;
    StateSolver& operator=(const StateSolver&) = delete;
    // Throws std::invalid_argument if zᵀ(f − Bμ) ≠ 0 beyond round-off (no state exists).
    Vector solve(const Vector& mu) const;

    const StateOperator& state_operator() const { return *operator_; }

private:
    const ControlProblem& problem_;
    std::optional<StateOperator> own_;
    const StateOperator* operator_;
};

// One state, with a factorisation of its own.
Vector solve_state(const ControlProblem& problem, const Vector& mu);

// ½(u − y_d)ᵀW(u − y_d) of that state.
double tracking_energy(const ControlProblem& problem, const Vector& u);

}  // namespace madcones::control
