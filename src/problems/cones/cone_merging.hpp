#pragma once
// Which clusters of raw cones become one cone (paper §6.1, App. C).
//
// The paper merges "tiny clusters" because its stability result (Theorem C.5) says that
// rounding them changes the area distortion imperceptibly. That is a statement about tiny
// clusters of a smooth optimum, not about every edge-connected set of cones: on a cube the
// eight corner cones are mutually adjacent (merging them gives one cone of 4π and energy 1.5
// instead of 0); on a sphere the optimum is a cone at every vertex. So a merge is made only
// when it is what the theorem covers, measured rather than assumed:
//   * the cluster is tiny (cone_extraction.hpp covers wide groups by clusters of bounded radius);
//   * the merged cone is usable: its angle defect stays below 2π (a cone angle > 0), unless a
//     member already had one ≥ 2π;
//   * the energy rise it causes, with every other control as at the optimum (one state solve
//     per cluster, one factorisation for all), is within the tolerance below; and the rise of
//     all accepted merges together too (the costliest is undone until it is).
// So the merged configuration's energy is at most E_raw (1 + energy_tolerance) + energy_floor,
// and re-optimising its angles (cone_solver.hpp) can only lower it.
#include <functional>
#include <vector>

#include "problems/cones/cone_extraction.hpp"
#include "control/state_operator.hpp"
#include "problems/cones/cone_problem.hpp"

namespace madcones::problems {

struct MergeOptions {
    double radius = kDefaultClusterRadius;  // largest cluster radius on the unit-area mesh
    double energy_tolerance = 1e-2;         // allowed rise, relative to the convex optimum's energy
    double energy_floor = 1e-6;             // allowed rise in absolute terms (optima of energy ≈ 0)
};

struct MergedState {
    std::vector<Cone> cones;  // merged_cones(clusters) after the decisions
    fem::Vector mu, u;        // engine control and state of that configuration
};

// Decides `clusters[k].merge` (and `kept_apart`) for the convex optimum `raw_mu` (engine
// vector, boundary-data sites kept as they are) of energy `raw_energy`; returns the merged state.
// `state_operator`, if given, is a factorisation of the problem's A to solve with (else one is made).
MergedState decide_merges(const ConeProblem& problem, const fem::Vector& raw_mu, double raw_energy,
                          std::vector<ConeCluster>& clusters, const MergeOptions& options = {},
                          const control::StateOperator* state_operator = nullptr);

// Engine control vector for a cone set, keeping the boundary-data sites of `reference`.
// The same decisions for any way of evaluating a configuration: energy_of(cones, μ, u) returns
// the energy of the cones' state and, if asked, the control and state (a distributed solve
// passes this rank's entries).
using ConfigurationEnergy = std::function<double(const std::vector<Cone>&, fem::Vector* mu, fem::Vector* u)>;
MergedState decide_merges(const ConfigurationEnergy& energy_of, double raw_energy, std::vector<ConeCluster>& clusters,
                          const MergeOptions& options = {});

fem::Vector control_with_cones(const ConeProblem& problem, const std::vector<Cone>& cones, const fem::Vector& reference);

}  // namespace madcones::problems
