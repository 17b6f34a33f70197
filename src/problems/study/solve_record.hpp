#pragma once
// What a study keeps of one solve_cones run: the mesh it ran on, iteration counts, the
// certificate's numbers, energies and the cone sets with their positions.
#include <vector>

#include "control/solver_options.hpp"
#include "problems/cones/cone_solver.hpp"
#include "problems/study/cone_matching.hpp"

namespace madcones::problems::study {

// Newton steps (= linear solves) of one γ attempt of Stage I, or of one Stage II attempt.
struct GammaIterations {
    int stage = 1;
    double gamma = 0;  // 0 in Stage II
    int newton_steps = 0;
};

// Consecutive history rows of one stage and γ form one attempt (a γ rejected by the adaptive
// schedule and retried later gives two entries); a row took a Newton step iff its step
// length is positive (the converged iterate closing an attempt has none).
std::vector<GammaIterations> newton_steps_per_gamma(const std::vector<control::IterationRecord>& history);

struct LocatedCone {
    int vertex = 0;
    double angle = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  // on the unit-area mesh
};

struct SolveRecord {
    fem::SurfaceMesh unit_mesh;  // centred and scaled to unit area: the mesh the problem was posed on
    double length_scale = 1;     // unit_mesh = (mesh − centroid) · length_scale
    double h_mean = 0;           // mean edge length of unit_mesh
    double target_h = 0;         // the level's Gmsh target size (input units), 0 if none
    double lambda = 0;
    std::string variant, backend;

    std::vector<GammaIterations> per_gamma;
    int stage2_iterations = 0;     // Newton steps of Stage II, over all its attempts
    int max_newton_per_gamma = 0;  // over the Stage I attempts
    int linear_solves = 0;         // convex solve (on this mesh)
    int reoptimization_linear_solves = 0;
    int rejected_gammas = 0, schedule_extensions = 0;
    // Counts comparable across the convex solvers (control::SolveResult): the solver that ran,
    // its outer iterations, factorisations and right-hand sides solved (−1: not counted).
    std::string solver;
    int outer_iterations = 0, factorizations = -1, rhs_solves = -1;

    double objective = 0, energy_raw = 0, energy_final = 0;
    double absolute_angle_raw = 0, absolute_angle_final = 0;  // Σ|φ|
    double duality_gap = 0, relative_gap = 0, kkt_residual = 0;
    bool converged = false;
    double seconds = 0;  // problem set-up, solve and post-processing

    std::vector<LocatedCone> raw_cones, final_cones;
    // final_cones[i] against the previous record's final cones (empty for the first one).
    std::vector<ConeMatch> matches;
};

Points cone_positions(const std::vector<LocatedCone>& cones);

// Fills everything but `matches` and `target_h`.
SolveRecord make_solve_record(fem::SurfaceMesh unit_mesh, double length_scale, const ConeResult& result,
                              double seconds);

// Sets records[k].matches against records[k − 1] for k ≥ 1.
void match_consecutive(std::vector<SolveRecord>& records);

}  // namespace madcones::problems::study
