#pragma once
// Optimal source placement (Clason & Kunisch 2012, "A measure space approach to optimal
// source placement"), the non-cone instance of the generic engine (doc/source-placement.md):
//
//     minimise  ½‖y − y_d‖²_{L²(Ω)} + α‖s‖_{M(Ω)}   subject to  −Δy = s in Ω,  y = 0 on ∂Ω,
//
// on a planar triangle mesh in the plane z = 0, discretised by P1 with lumped mass and nodal
// Dirac measures s = Σ_i s_i δ_{x_i} at the interior vertices (variational discretisation):
//
//     A = L_II (cotan Laplacian = P1 stiffness, interior block),  W = M_II (lumped mass),
//     f = 0,  R(μ) = α Σ_i |μ_i|  (control::WeightedMeasureNorm with unit weights).
//
// Sign convention: the engine's state equation is A u = f − μ, so with f = 0 the engine's
// control μ is MINUS the physical source s (L_II y = s = −μ). Everything this class returns
// (sources(), recovered_sources(), the static helpers) uses the physical sign s; only
// control::SolveResult::mu carries the engine's sign.
//
// The engine's objective omits the constant ½ Σ_{i∈B} M_ii y_d,i² of boundary vertices
// (y = 0 there); it is zero for the targets built by target_from_sources().
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "control/control_problem.hpp"
#include "control/solver_options.hpp"
#include "fem/partition.hpp"

namespace madcones::problems {

// A point source of the physical problem: −Δy = weight · δ_position.
struct PointSource {
    Eigen::Vector2d position;
    double weight = 0;
};

// A point source moved onto a mesh vertex (what the discrete problem can represent exactly).
struct SnappedSource {
    int vertex = -1;            // interior vertex nearest to the requested position
    Eigen::Vector2d position;   // that vertex's position
    double weight = 0;
    double snap_distance = 0;   // |vertex position − requested position|
};

// One recovered source: a peak of |s| with the support vertices clustered around it (see
// SourcePlacement::recovered_sources).
struct RecoveredSource {
    int vertex = -1;            // the peak: the cluster's vertex of largest |s_i|
    Eigen::Vector2d position;   // centroid of the cluster weighted by |s_i|
    double weight = 0;          // cluster mass Σ s_i (physical sign)
    double peak_weight = 0;     // s at `vertex`
    std::vector<int> vertices;  // the cluster's support vertices (mesh indices, ascending)
};

// Newton steps (= linear solves) of one stage/γ of a solve, from SolveResult::history: each
// stage records one row per iterate, the last one being the converged (or abandoned) iterate
// that takes no step. (A general utility of the engine's history; kept here because this
// instance is what the mesh-independence study of doc/source-placement.md runs on.)
struct StageSteps {
    int stage = 1;
    double gamma = 0;
    int steps = 0;
};
std::vector<StageSteps> newton_steps_per_stage(const control::SolveResult& result);

class SourcePlacement {
public:
    // `target` is y_d at every mesh vertex (values at boundary vertices are ignored);
    // α > 0 is the price of a unit of source mass. The geometry must outlive this object.
    SourcePlacement(const fem::MeshGeometry& geometry, const fem::Vector& target, double alpha);

    const control::ControlProblem& control_problem() const { return problem_; }
    const fem::MeshGeometry& geometry() const { return geometry_; }
    const fem::VertexPartition& partition() const { return partition_; }
    double alpha() const { return alpha_; }
    const fem::Vector& target() const { return target_; }  // y_d at every vertex (0 on ∂Ω)

    // --- the solution, mapped back to mesh vertices (zero on the boundary) ---------------
    fem::Vector state(const control::SolveResult& result) const;    // y
    fem::Vector sources(const control::SolveResult& result) const;  // s = −μ (physical sign)
    // φ, the adjoint state: −Δφ = y − y_d, φ = 0 on ∂Ω (L_II φ = M_II(y − y_d)); optimality
    // makes |φ| ≤ α everywhere and φ = −α·sign(s) (= α·sign(μ)) on the support of s.
    fem::Vector adjoint(const control::SolveResult& result) const;
    // ½‖y − y_d‖²_{M} over the interior vertices (the tracking part of the objective).
    double tracking_error(const control::SolveResult& result) const;
    // ‖s‖_M = Σ_i |s_i| (the total variation of the discrete measure).
    double total_variation(const control::SolveResult& result) const;
    // Peak finding on the support {i : s_i ≠ 0, |s_i| > relative_threshold · max|s|}, over
    // the edge graph, opposite signs never together. Each local maximum of |s| starts a
    // cluster and every support vertex joins the cluster of its highest neighbour (steepest
    // ascent); two clusters that touch are merged when the vertex joining them (the saddle)
    // is at least saddle_ratio times the lower cluster's peak (0: plain connected components;
    // > 1: never merge). So a source smeared over a few vertices, even with a secondary bump,
    // is one cluster, while two sources joined by a chain of small weights (the discrete
    // optimum often has such chains) stay two. Sorted by decreasing |weight|.
    std::vector<RecoveredSource> recovered_sources(const control::SolveResult& result, double relative_threshold = 0.0,
                                                   double saddle_ratio = 0.1) const;

    // --- building targets from a known source configuration -----------------------------
    // Each source moved to the nearest interior vertex (throws if the mesh has none);
    // sources that land on the same vertex are kept separate (their FE states add up).
    static std::vector<SnappedSource> snap(const fem::MeshGeometry& geometry, const std::vector<PointSource>& sources);
    // The P1 state of −Δy = Σ_k w_k δ_{v_k}, y = 0 on ∂Ω (L_II y_I = s_I), at every vertex.
    static fem::Vector state_of(const fem::MeshGeometry& geometry, const std::vector<SnappedSource>& sources);
    // y_d = state_of(snap(sources)), plus, if noise_level > 0, independent Gaussian noise of
    // standard deviation noise_level · max|y| at the interior vertices (deterministic for a
    // given seed: std::mt19937_64 and Box–Muller).
    static fem::Vector target_from_sources(const fem::MeshGeometry& geometry, const std::vector<PointSource>& sources,
                                           double noise_level = 0.0, std::uint64_t seed = 1);

private:
    const fem::MeshGeometry& geometry_;
    fem::VertexPartition partition_;
    fem::Vector target_;
    double alpha_;
    control::ControlProblem problem_;
};

}  // namespace madcones::problems
