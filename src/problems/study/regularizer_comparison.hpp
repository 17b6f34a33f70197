#pragma once
// The paper's Fig. 8: one closed surface in two tessellations, solved with the measure norm
// (nodal Dirac masses, variant "closed") and with the naive L¹ norm of a function piecewise
// constant on triangles (problems::NaiveL1FunctionCones, variant "l1-foil"). What the figure
// shows is measured per (tessellation, regularizer) — how many vertices carry curvature, how
// concentrated it is, in how many clusters and over what radius — and the measure-norm cones
// are matched across the tessellations by nearest point.
#include <array>
#include <functional>
#include <string>

#include "problems/study/level_hierarchy.hpp"
#include "problems/study/solve_mesh.hpp"

namespace madcones::problems::study {

enum class ComparedRegularizer { measure_norm = 0, l1_function = 1 };
inline constexpr std::array<ComparedRegularizer, 2> kComparedRegularizers{ComparedRegularizer::measure_norm,
                                                                          ComparedRegularizer::l1_function};
std::string regularizer_key(ComparedRegularizer r);      // "measure_norm", "l1_function" (HDF5 group names)
std::string regularizer_variant(ComparedRegularizer r);  // "closed", "l1-foil"

// Where the curvature μ (per vertex) of one optimum sits. μ is the raw convex optimum's
// vertex measure: for the L¹ function that is B q, the triangle masses spread to corners.
struct SupportSummary {
    int support = 0;          // vertices with |μ_i| > cone tolerance
    int clusters = 0;         // edge-connected groups of them
    double absolute_angle = 0;   // Σ|μ_i|
    // top_fraction[k − 1]: share of Σ|μ_i| carried by the k largest |μ_i| (k = 1 … support).
    std::vector<double> top_fraction;
    // Largest distance of a support vertex from its cluster's merged cone, over all clusters,
    // on the unit-area mesh: 0 for isolated vertices, the size of the smeared regions otherwise.
    double max_cluster_radius = 0;
};

// Share of Σ|μ| in the k largest entries (1 if k ≥ support, NaN if there is no support).
double top_fraction(const SupportSummary& s, int k);

struct RegularizerRun {
    ComparedRegularizer regularizer = ComparedRegularizer::measure_norm;
    SolveRecord record;  // record.matches: final cones against the same regularizer's on tessellation 0
    SupportSummary support;
    // Tessellation 1 only (empty on 0): each raw cone (support vertex) against the raw cones of the
    // same regularizer on tessellation 0, and its angle minus the matched one's (NaN without one).
    std::vector<ConeMatch> raw_matches;
    std::vector<double> angle_differences;
};

struct RegularizerComparison {
    std::vector<StudyLevel> tessellations;          // exactly two
    std::vector<std::array<RegularizerRun, 2>> runs;  // runs[t][r], r indexed like kComparedRegularizers
    // k of the headline concentration: the measure norm's cluster count on tessellation 0 (the
    // number of cones the surface "wants"), at least 1.
    int concentration_k = 1;
};

SupportSummary summarize_support(const SolveRecord& record);

// Called before each solve (record == nullptr) and after it.
using ComparisonProgress = std::function<void(int tessellation, ComparedRegularizer r, const SolveRecord* record)>;

// `tessellations`: two meshes of one closed surface. options.variant is ignored (the two
// regularizers fix it); options.backend applies to the measure norm, the L¹ function always
// takes the unreduced backend it needs ("auto"). Throws std::invalid_argument for anything
// but two closed tessellations.
RegularizerComparison run_regularizer_comparison(std::vector<StudyLevel> tessellations,
                                                 const StudySolverOptions& options,
                                                 const ComparisonProgress& progress = {});

// The options a run of regularizer r uses.
StudySolverOptions options_for(ComparedRegularizer r, const StudySolverOptions& options);

}  // namespace madcones::problems::study
