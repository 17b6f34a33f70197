#pragma once
// Multiresolution warm start of the cone solve (paper §6.3; design, choices and measurements
// in doc/multires.md).
//
// The input mesh is coarsened into a hierarchy (mesh_hierarchy.hpp). The Moreau–Yosida
// continuation starts on the coarsest mesh, where its strongly regularised early steps are
// cheap; each level runs a piece of the γ schedule (γ scaled with the level's vertex count) and
// hands its pre-dual φ to the next finer level by P1 interpolation (μ = prox(φ/γ) is then
// recomputed there). The input mesh runs the schedule from γ = handoff_gamma on, then Stage II:
// an ordinary solve_cones() from that warm start,
// with the same Stage II, certificate, extraction, merging and re-optimisation: the problem is
// convex, so the result is the same certified optimum as the direct solve and only the cost
// differs. If the warm-started solve does not converge, the direct solve is run instead.
#include <string>
#include <vector>

#include "problems/cones/cone_solver.hpp"
#include "problems/cones/mesh_hierarchy.hpp"

namespace madcones::problems {

struct MultiresOptions {
    HierarchyOptions hierarchy;  // hierarchy.levels: meshes including the input (1: direct solve)
    // The finest level starts the schedule at its first γ ≤ handoff_gamma. Below about 1e-4
    // the regularised cones are one or two vertices wide and the coarse solution's O(h²) error
    // in φ, amplified by 1/γ in μ = prox(φ/γ), puts them on the wrong fine vertices: the fine
    // Newton iteration then crawls (doc/multires.md has the measurements).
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
    Transfer transfer = Transfer::recompute_mu;
    bool fallback = true;        // finest warm-started solve not converged: solve directly
};

struct MultiresLevelReport {
    int vertices = 0, triangles = 0;
    std::vector<double> gammas;   // the part of the schedule run on this level
    bool stage2 = false;
    int linear_solves = 0;        // convex solve only (re-optimisation not included)
    double mesh_seconds = 0;      // decimation, validation and transfer operators
    double solve_seconds = 0;     // the level's convex solve
    double postprocess_seconds = 0;  // finest: extraction, merging, re-optimisation
    double transfer_seconds = 0;  // problem set-up and carrying the solution to the next level
    bool converged = false;
    double objective = 0;         // of this level's problem (the finest: the answer)
    double gap = 0;
};

struct MultiresReport {
    int levels_requested = 0;
    std::vector<MultiresLevelReport> levels;  // coarsest first; back() is the input mesh
    std::vector<std::string> notes;           // fewer levels than asked, non-converged levels, …
    bool fell_back = false;                   // the finest level was solved directly
    int direct_linear_solves = 0;             // of that direct solve, if it ran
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
