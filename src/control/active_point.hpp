#pragma once
// A primal–dual active-point method (accelerated conditional gradient in spaces of measures:
// Bredies & Pikkarainen 2013; Pieper & Walter 2021) for the engine's problem
// (control_problem.hpp) — the same optimum as the semismooth Newton solver, at the cost of
// one factorisation of A and a few solves per atom of the optimum (doc/engine.md,
// "Active-point solver"):
//   1. the state and adjoint of the current support S and weights μ_S: one solve each;
//   2. stop when the certificate's relative duality gap and the prox residual are small;
//   3. insert the indices where the optimality condition φ ∈ ∂R(μ) fails most: every local
//      maximum of the violation over A's sparsity graph (so several separated atoms at once);
//   4. solve the finite-dimensional problem on S exactly: min ½xᵀHx − bᵀx + Σ r_i(x_i) (with
//      zᵀx = zᵀf if A has the kernel z), H the Gram matrix of the atoms' state responses in
//      W's inner product (two solves per new atom give its row), by a primal–dual active-set
//      iteration on the small dense system;
//   5. drop the atoms that came out zero; repeat.
// Requirements: no control operator (B = I), W > 0, and a regularizer of the
// WeightedL1WithBounds family (measure norms with weights, masks, free sites and bounds);
// anything else is refused with std::invalid_argument.
#include "control/control_problem.hpp"
#include "control/solver_options.hpp"

namespace madcones::control {

struct ActivePointOptions {
    int max_iterations = 200;         // outer iterations
    double gap_tolerance = 1e-12;     // relative duality gap
    double tolerance = 1e-12;         // prox residual, relative to the data scale ‖f − A y_d‖∞
    // When nothing is left to insert and defect correction cannot reach the tolerances above
    // (round-off of an ill-conditioned mesh), the solve still counts as converged if the
    // relative gap and the prox residual are within this.
    double accept_gap = 1e-9;
    int max_inner_iterations = 500;   // active-set iterations of one support problem (at least 4 per atom)
    // Atoms inserted per iteration: at most max(min_insertions, |S|) of the violation's local
    // maxima, so the support at most doubles. 1 was measured best: 16 inserted a dozen
    // short-lived atoms into supports that end with 0–3 (torus levels: 12/14/40/40 right-hand
    // sides against 10/10/10/10; armadillo 54 against 44) and saved at most two iterations.
    int min_insertions = 1;
    // Memory for the Gram matrix among the atoms met (atom_responses.hpp); beyond it, atoms
    // outside the support are forgotten and solved again if they return.
    double gram_memory_bytes = 2e9;
    // Stop (stopped_early, a note) once the support holds more than this fraction of the
    // controls (and more than min_atoms_to_stop atoms): the optimum is then not sparse —
    // cheese.off, genus 133, wants negative cones on 70 % of its vertices — and the dense
    // support problem costs more than a Newton method over all controls (solve_cones hands
    // over to SSN). 0: never. The floor was 1 000 until a --cones search's deep candidate on
    // torus.obj (960 atoms on 2 304 vertices) took 3.1 s, mostly pivoted QR of a singular
    // Gram block in every active-set step.
    double max_support_fraction = 0.25;
    int min_atoms_to_stop = 200;
    std::function<void(const IterationRecord&)> monitor;
};

// Whether solve_active_point accepts the problem; if not, why.
std::string active_point_unsupported(const ControlProblem& problem);

class ActivePointSession;

// `session` (active_point_session.hpp), if given, supplies the factorisation of A and the Gram
// cache, and keeps what this solve adds for the next one; it must serve `problem` (else
// std::invalid_argument). The counts in the result (factorizations, rhs_solves) are this
// solve's own.
SolveResult solve_active_point(const ControlProblem& problem, const ActivePointOptions& options = {},
                               const InitialGuess& initial = {}, ActivePointSession* session = nullptr);

}  // namespace madcones::control
