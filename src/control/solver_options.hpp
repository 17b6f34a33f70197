#pragma once
// Options, per-iteration records and results of a Moreau–Yosida + semismooth Newton solve.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "control/certificate.hpp"

namespace madcones::control {

// One Newton iteration, as recorded in the history table of every solve.
struct IterationRecord {
    int stage = 1;            // 1: Moreau–Yosida regularised, 2: exact
    double gamma = 0;         // regularisation parameter (0 in Stage II)
    int iteration = 0;        // within this stage/γ
    double r_state = 0, r_adjoint = 0, r_control = 0;  // ∞-norms of the residual blocks
    int num_positive = 0, num_negative = 0;            // |A⁺|, |A⁻|
    int changes = 0;          // indices whose active-set state changed since the last iterate
    double step_norm = 0;     // ‖δφ‖∞ of the step taken from this iterate (0 if converged)
    double step_length = 0;   // line-search factor applied to that step
    double solve_seconds = 0; // time in the linear-solver backend for that step
    double elapsed = 0;       // seconds since the solve started
    bool left_early = false;  // Stage I: this γ was left here on the inexact-continuation test
};

struct SolverOptions {
    // Stage I schedule; default 10⁰, 10⁻¹, …, 10⁻¹⁰ (paper, N = 10).
    std::vector<double> gammas = geometric_schedule(10);
    bool stage2 = true;            // run the exact Stage II after the schedule
    int max_iterations = 100;      // per stage and γ
    // Adaptive schedule: a γ whose Newton iteration needed gamma_attempt_iterations damped
    // (line-search-shortened) steps is rejected (the solve returns to the previous γ's solution)
    // and the geometric midpoint is tried first, halving the step down to min_gamma_step decades
    // (then uncapped). Full steps are never held against an attempt. 0: the plain schedule.
    int gamma_attempt_iterations = 8;
    double min_gamma_step = 0.125;
    // Stage II safeguard: an attempt capped at stage2_attempt_iterations that does not converge
    // sends the solve back to the schedule's last iterate, one more γ (÷10) is run, and Stage II
    // is tried again — at most max_schedule_extensions times (0: plain Stage II).
    int stage2_attempt_iterations = 8;
    int max_schedule_extensions = 6;
    double tolerance = 1e-13;      // on residual ∞-norms, relative to the data scale ‖f‖∞
    // Inexact continuation: a γ of the schedule other than the last is only a starting point for
    // the next one (paper §6.3), so its Newton iteration stops once the residual is below this
    // fraction of the residual the next decade's shift of γ creates, ≈ γ‖K(sμ)‖∞ (see
    // NewtonLoop::run). 0: solve every γ to `tolerance` (the paper's Algorithm 1).
    double intermediate_tolerance = 1e-3;
    bool line_search = true;       // Stage I: Armijo backtracking on the regularised pre-dual Θ_γ
    std::function<void(const IterationRecord&)> monitor;  // called for every iteration

    static std::vector<double> geometric_schedule(int steps);
};

struct SolveResult {
    Vector u, phi, mu;
    // Which solver family ran, and counts comparable across them: outer iterations (Newton
    // iterations of every stage for "ssn", support updates for "pdap"), numeric factorisations
    // of any matrix (A, K or the unreduced Newton matrix), and right-hand sides solved with a
    // factorisation, a block of k columns counting k (−1: not counted, e.g. an iterative
    // PETSc preconditioner).
    std::string solver = "ssn";
    int outer_iterations = 0;
    int factorizations = -1, rhs_solves = -1;
    std::vector<IterationRecord> history;
    Certificate certificate;
    int linear_solves = 0;
    int schedule_extensions = 0;  // γ added after the schedule by the Stage II safeguard
    int rejected_gammas = 0;      // γ attempts abandoned by the adaptive schedule (their steps count)
    int inexact_gammas = 0;       // γ left on the inexact-continuation test (intermediate_tolerance)
    double seconds = 0;
    double solve_seconds = 0;  // part of `seconds` spent in the backend
    bool converged = false;
    std::string backend;
    std::vector<std::pair<std::string, double>> backend_counters;  // LinearSolverBackend::counters()
    // Why the solver stopped early on purpose, or what a caller did about it (e.g. the
    // active-point solver's support outgrew a sparse problem and SSN finished); "" if nothing.
    std::string note;
    bool stopped_early = false;  // not converged because the solver chose to stop (see `note`)
};

// Warm start (e.g. from a coarser level); empty vectors mean zero.
struct InitialGuess {
    Vector u, phi, mu;
};

}  // namespace madcones::control
