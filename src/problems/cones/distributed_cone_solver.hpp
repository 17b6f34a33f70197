#pragma once
// solve_cones (cone_solver.hpp) for a cone problem on a distributed mesh
// (distributed_cones.hpp): the convex optimum by the distributed active-point solver, then
// the same post-processing — raw cones, clusters, merge decisions by energy, re-optimised
// angles on the merged support — with every n-vector held as each rank's entries and one
// factorisation of A shared by every solve. Collective; every rank returns the same cones,
// clusters, energies and certificate.
//
// Cone vertices are indices of the whole mesh given to fem::distribute_mesh (its input
// numbering). The clusters come from the cone vertices' positions and the edges among them,
// gathered from the ranks that own them (ConeGraph), so they are the serial clusters.
#include <string>
#include <vector>

#include "problems/cones/cone_merging.hpp"
#include "problems/cones/cone_solver.hpp"
#include "problems/cones/distributed_cones.hpp"

namespace madcones::problems {

struct DistributedConeResult {
    std::string variant;
    double lambda = 0;
    control::DistributedSolveResult solve;  // the convex optimum (its u, φ, μ: this rank's controls)
    std::vector<Cone> raw, merged, final_cones;
    double raw_energy = 0, merged_energy = 0, final_energy = 0;
    std::vector<ConeCluster> clusters;
    bool reoptimized = false;
    std::string reoptimization_note;
    int reoptimization_rhs_solves = 0;
    fem::Vector final_u;  // the final configuration's state on this rank's controls
    const std::vector<Cone>& final_configuration() const { return reoptimized ? final_cones : merged; }
};

// Uses options.cone_tolerance, merge, reoptimize and solver.monitor (rank 0 calls it).
DistributedConeResult solve_cones_distributed(const DistributedConeProblem& problem, const fem::DistributedMesh& mesh,
                                              const ConeSolveOptions& options);

}  // namespace madcones::problems
