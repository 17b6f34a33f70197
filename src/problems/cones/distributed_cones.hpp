#pragma once
// The cone problem of a mesh distributed over the MPI ranks (fem::DistributedMesh), as the
// distributed engine's data (control::DistributedControlProblem): each rank builds its rows
// from its local mesh, and nothing of the whole mesh is needed (doc/distributed.md).
//
// Variants: "closed" (a closed surface: A = L, kernel 1, f the angle defect, as
// ClosedSurfaceCones), "dirichlet" (u = 0 on the boundary: A = L_II, f the interior angle
// defect, as DirichletCones with zero boundary values), and the free-boundary ones,
// "neumann", "optimal-dirichlet", "polygonal" and "convex" (A = L, kernel 1, f = Ω + k, the
// boundary vertices' controls the flattened boundary's curvature with the variant's term, as
// FreeBoundaryConeProblem). Settings: λ, the angle bounds, allow_cones and boundary_lambda;
// per-vertex weights, masks and free cones are refused (unsupported_distributed() says why),
// as is l1-foil. The mesh must already be on unit area
// (fem::normalize_to_unit_area before distributing), as the serial problems are posed.
#include <string>
#include <vector>

#include "control/distributed_active_point.hpp"
#include "fem/mesh_distribution.hpp"
#include "problems/cones/cone_settings.hpp"

namespace madcones::problems {

struct DistributedConeProblem {
    std::string variant;
    control::DistributedControlProblem control;
    std::vector<int> vertex_of_control;  // local vertex (in the DistributedMesh) of each owned control
    std::vector<char> boundary_site;     // per owned control: the boundary's curvature, not a cone site

    // A per-control vector (the solver's u, φ, μ) on this rank's `owned` vertices: 0 at a
    // vertex without a control (a Dirichlet boundary).
    fem::Vector on_owned_vertices(const fem::Vector& per_control, int owned) const {
        fem::Vector v = fem::Vector::Zero(owned);
        for (size_t c = 0; c < vertex_of_control.size(); ++c) v[vertex_of_control[c]] = per_control[static_cast<Eigen::Index>(c)];
        return v;
    }
};

// Empty if the distributed solver can run `variant` with `settings`, else the one-line reason.
std::string unsupported_distributed(const std::string& variant, const ConeSettings& settings);

// Collective. `geometry` is the local mesh's (every owned row complete, see
// mesh_distribution.hpp). `variant` is "closed", "dirichlet" or "auto" (closed if no rank
// has a boundary vertex). Throws std::invalid_argument on every rank alike for what
// unsupported_distributed() refuses or a mesh that does not suit the variant.
DistributedConeProblem make_distributed_cone_problem(const std::string& variant, const fem::DistributedMesh& mesh,
                                                     const fem::MeshGeometry& geometry, const ConeSettings& settings);

}  // namespace madcones::problems
