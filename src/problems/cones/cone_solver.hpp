#pragma once
// The whole cone computation for one problem instance: the certified convex solve, cone
// extraction, cluster merging with the energy change it causes, and (optionally) the
// re-optimisation of the angles on the merged support. Every configuration is reported with
// its energy, so a user sees what merging cost and what re-optimising recovered.
#include <memory>
#include <numbers>
#include <optional>

#include "control/active_point_session.hpp"
#include "control/newton_system.hpp"
#include "problems/cones/cone_extraction.hpp"
#include "problems/cones/cone_merging.hpp"
#include "problems/cones/cone_problem.hpp"

namespace madcones::problems {

struct ConeSolveOptions {
    // The convex solve: "ssn", the paper's semismooth Newton with Moreau–Yosida continuation
    // (control/semismooth_newton.hpp, configured by `solver`), or "pdap", the active-point
    // method (control/active_point.hpp: one factorisation of A, a few solves per atom).
    std::string method = "ssn";
    control::SolverOptions solver;
    double cone_tolerance = 1e-12;  // |μ| above this is a cone (§6.1)
    bool reoptimize = true;         // re-optimise the angles on the merged support
    MergeOptions merge;             // which clusters become one cone (cone_merging.hpp)
    control::InitialGuess initial;  // warm start of the convex solve (e.g. multires.hpp); empty: zero
    // pdap: the factorisation and Gram cache to solve with and to extend (a λ path, budgets);
    // empty (or made for another problem): solve_cones makes its own for this solve.
    std::shared_ptr<control::ActivePointSession> session;
    // pdap: who factorises A for the sessions made here (`petsc`: MUMPS over the MPI ranks,
    // doc/distributed.md).
    control::StateFactorization factorization = control::StateFactorization::cholmod;
};

// A cone set with the fields and energy it produces (every other control at its optimum).
struct ConeConfiguration {
    std::vector<Cone> cones;
    ConeFields fields;
    double energy = 0;
    double absolute_angle = 0;  // Σ|φ|, the measure norm
    double signed_angle = 0;    // Σφ (2πχ less the boundary's turning, by Gauss–Bonnet)
};

struct ConeResult {
    std::string variant;
    double lambda = 0;
    control::SolveResult solve;  // the convex problem: certificate, history, timings
    ConeConfiguration raw;       // the convex optimum's cones
    std::vector<ConeCluster> clusters;         // tiny clusters of raw cones, each merged or kept apart
    ConeConfiguration merged;                  // one cone per merged cluster, state re-solved
    std::optional<ConeConfiguration> reoptimized;  // best angles on the merged support
    std::string reoptimization_note;           // why it was skipped, if it was
    int reoptimization_linear_solves = 0;
    // Engine vectors of the re-optimised configuration (empty if none): lets later steps
    // (cone_budget.hpp's greedy removal) start their re-optimisation from it.
    control::InitialGuess reoptimized_state;
    double objective() const { return solve.certificate.primal; }
    // The configuration the user should use: re-optimised if available, else merged.
    const ConeConfiguration& final_configuration() const { return reoptimized ? *reoptimized : merged; }
};

// The best angles at exactly `support` (bounds and boundary treatment kept), by Stage II of
// the restricted problem from `start`; throws std::runtime_error if it does not converge.
// A cone whose angle defect would reach 2π (no cone angle) though it starts below is held at
// kUsableAngleCap instead.
inline constexpr double kUsableAngleCap = 2 * std::numbers::pi * (1 - 1e-3);  // a cone angle of 0.1 % of 2π

struct Reoptimized {
    ConeConfiguration configuration;
    control::SolveResult solve;
};
// With `session` the restricted problem is solved by the active-point method on that
// factorisation (the Gram rows of the support are usually cached already), else by SSN.
Reoptimized reoptimize_on_support(const ConeProblem& problem, control::LinearSolverBackend& backend,
                                  const std::vector<int>& support, const control::InitialGuess& start,
                                  const control::SolverOptions& solver, control::ActivePointSession* session = nullptr);

ConeResult solve_cones(const ConeProblem& problem, control::LinearSolverBackend& backend,
                       const ConeSolveOptions& options = {});

}  // namespace madcones::problems
