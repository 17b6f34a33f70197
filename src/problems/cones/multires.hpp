#pragma once
// Multiresolution warm start of the cone solve (paper §6.3; design, choices and measurements
// in doc/multires.md).
//
// The input mesh is coarsened into a hierarchy (mesh_hierarchy.hpp). The Moreau–Yosida
// continuation starts on the coarsest mesh, where its strongly regularised early steps are
// cheap, and the pre-dual φ is carried to each finer mesh by P1 interpolation (γ scaled with
// the level's vertex count). Two ways down the hierarchy (MultiresOptions::Strategy): the
// paper's late hand-off (each finer level only runs the last γ and Stage II from the coarser
// optimum), tried first and abandoned after a few Newton steps if it does not converge, and a
// safe path handing over at γ = 1e-4. The input mesh ends with the same Stage II, certificate,
// extraction, merging and re-optimisation as solve_cones(): the problem is convex, so the
// result is the same certified optimum as the direct solve and only the cost differs. If the
// warm-started solve does not converge, the direct solve is run instead.
#include <string>
#include <vector>

#include "problems/cones/cone_solver.hpp"
#include "problems/cones/mesh_hierarchy.hpp"

namespace madcones::problems {

struct MultiresOptions {
    HierarchyOptions hierarchy;  // hierarchy.levels: meshes including the input (1: direct solve)

    enum class Strategy {
        // Safe path only: the coarser levels share the schedule down to handoff_gamma, every
        // finer level repeats its coarser level's last γ and continues; the input mesh runs
        // the schedule from handoff_gamma on, then Stage II.
        safe,
        // First try the late hand-off the paper describes: the coarsest level solves the whole
        // problem, every finer level starts from the coarser exact optimum at the schedule's
        // last γ (≤ late_handoff_gamma) with a few Newton steps per γ (late_max_iterations…).
        // It succeeds where the cones sit on the same (surviving) vertices at every resolution
        // and then needs a handful of steps per level; where they move (many cones on a closed
        // surface) the first attempt, made on the second-coarsest level, fails within the cap
        // and the safe path takes over from the coarsest level's saved state.
        adaptive,
    };
    Strategy strategy = Strategy::adaptive;

    // Safe path: the input mesh starts the schedule at its first γ ≤ handoff_gamma. Below
    // about 1e-4 the regularised cones are one or two vertices wide and the coarse solution's
    // O(h²) error in φ, amplified by 1/γ in μ = prox(φ/γ), can put them on the wrong fine
    // vertices: the fine Newton iteration then crawls (doc/multires.md has the measurements).
    double handoff_gamma = 1e-4;
    enum class Schedule {
        // The coarser levels share the schedule down to the hand-off, the coarsest taking the
        // largest γ (the paper's "use each mesh roughly the same number of times").
        split,
        // For comparison: the coarsest level runs the whole schedule (+ Stage II if
        // coarse_stage2), every finer level the part from the hand-off on.
        tail,
    };
    Schedule schedule = Schedule::split;
    bool overlap = true;         // a finer level first repeats the last γ of the coarser one
    bool coarse_stage2 = false;  // tail: coarser levels end with Stage II (their exact optimum)
    // Solve coarse levels at γ·(n_level / n_finest): the discrete Moreau–Yosida term
    // (γ/2)Σμ_i² is about (γ/2n)∫ρ² for a cone density ρ on n vertices of a unit-area mesh, so
    // this makes every level's regularised problem approximate the same continuous one.
    bool scale_gamma = true;
    enum class Transfer {
        recompute_mu,  // carry φ only; μ = prox(φ/γ) on the finer level
        keep_mu,       // carry φ − γμ ∈ ∂R(μ) and inject μ onto the same vertices
    };
    Transfer transfer = Transfer::recompute_mu;  // safe path (the late path always keeps μ)

    // Adaptive: the late path's first γ and its Newton-step caps per γ (and Stage II), on the
    // coarse levels (cheap; the first hand-off, from the coarsest, is the roughest) and on the
    // input mesh (where a failed attempt costs full-size solves).
    double late_handoff_gamma = 1e-9;
    int late_max_iterations = 12;
    int late_max_iterations_finest = 6;

    bool fallback = true;  // finest warm-started solve not converged: solve directly
};

// One solve on one level.
struct MultiresPhase {
    std::string name;            // "safe", "exact" (coarsest, to its optimum), "late", "direct"
    std::vector<double> gammas;  // as run (scaled on coarse levels)
    bool stage2 = false;
    int linear_solves = 0;
    double seconds = 0;
    bool converged = false;
};

struct MultiresLevelReport {
    int vertices = 0, triangles = 0;
    std::vector<MultiresPhase> phases;  // in the order they ran; failed attempts included
    int linear_solves = 0;        // over all phases (convex solves; re-optimisation not included)
    double mesh_seconds = 0;      // decimation, validation and transfer operators
    double solve_seconds = 0;     // convex solves over all phases
    double postprocess_seconds = 0;  // finest: extraction, merging, re-optimisation
    bool converged = false;       // of the last phase
    double objective = 0;         // of the last phase (the finest: the answer)
    double gap = 0;
};

struct MultiresReport {
    int levels_requested = 0;
    std::string path;                         // "late", "safe", "late → safe", "direct"
    std::vector<MultiresLevelReport> levels;  // coarsest first; back() is the input mesh
    std::vector<std::string> notes;           // fewer levels than asked, failed attempts, …
    bool fell_back = false;                   // the finest level was finally solved directly
    double hierarchy_seconds = 0;
    double total_seconds = 0;
    int total_linear_solves() const;
    std::string summary() const;  // a few human-readable lines
};

// `fine` must be posed on a unit-area mesh (as solve_cones requires anyway). Settings are
// carried to the coarse levels by nearest vertex; free cones are kept on every level.
ConeResult solve_cones_multires(const ConeProblem& fine, control::LinearSolverBackend& backend,
                                const ConeSolveOptions& options, const MultiresOptions& multires,
                                MultiresReport* report = nullptr);

ConeResult solve_cones_multires(const ConeProblem& fine, control::LinearSolverBackend& backend,
                                const ConeSolveOptions& options, int levels, MultiresReport* report = nullptr);

// Convenience: poses `variant` (variant_factory.hpp) on `unit_mesh` itself.
ConeResult solve_cones_multires(const std::string& variant, const fem::SurfaceMesh& unit_mesh,
                                const ConeSettings& settings, control::LinearSolverBackend& backend,
                                const ConeSolveOptions& options, int levels, MultiresReport* report = nullptr);

// Settings of a coarser level from those of the next finer one (nearest vertex).
ConeSettings coarsen_settings(const ConeSettings& finer, const MeshLevel& coarse_level);

}  // namespace madcones::problems
