#pragma once
// One linearised optimality system, in the full variables (u, φ, μ), as every backend sees it:
//
//      A δu            + B δμ   = −r_state        (state equation    A u − f + B μ = 0)
//     −W δu + Aᵀ δφ             = −r_adjoint      (adjoint equation  Aᵀφ − W(u − y_d) = 0)
//           − b∘Bᵀδφ   + a∘δμ   = −r_control      (linearised control condition)
//
// (B = I unless the problem has a control operator.) With ψ = Bᵀφ:
// Stage I (Moreau–Yosida, μ = prox_{R/γ}(ψ/γ)):  a = 1, b = slope/γ.
// Stage II (exact, μ = prox_R(μ + ψ)):           a = 1 − slope, b = slope.
// An index with a = 0 has its (Bᵀδφ) fixed (= r_control/b); that is also how the engine
// grounds the kernel mode of a singular A (a = 0, b = 1, r_control = 0 at one index).
#include <string>
#include <utility>
#include <vector>

#include "control/control_problem.hpp"

namespace madcones::control {

struct NewtonSystem {
    Vector a, b;
    Vector r_state, r_adjoint, r_control;
    bool regularized_stage = false;  // a ≡ 1: backends may eliminate δμ (2n instead of 3n)
};

struct NewtonStep {
    Vector du, dphi, dmu;
};

// A linear-solver backend: one symbolic set-up per problem, then one solve per Newton step.
class LinearSolverBackend {
public:
    virtual ~LinearSolverBackend() = default;
    virtual std::string name() const = 0;
    virtual void setup(const ControlProblem& problem) = 0;
    virtual NewtonStep solve(const NewtonSystem& system) = 0;
    // What the backend did since its last setup(), as named counts (steps by path, columns,
    // refinement rounds …) for benchmarks and the results file; empty if it has nothing to say.
    virtual std::vector<std::pair<std::string, double>> counters() const { return {}; }
    // The two counts every solver reports (solver_options.hpp: SolveResult), since setup():
    // numeric factorisations of any matrix, and right-hand sides solved with a factorisation
    // (a block of k columns counts k). −1: the backend cannot say (an iterative solver).
    struct SolveCounts {
        int factorizations = -1, rhs_solves = -1;
    };
    virtual SolveCounts solve_counts() const { return {}; }
};

}  // namespace madcones::control
