#pragma once
// Uniform 1→4 midpoint refinement for mesh-independence studies, with the P1 transfer
// (prolongation) operator between the levels.
#include <functional>

#include "fem/geometry.hpp"

namespace madcones::fem {

// Maps a new edge midpoint onto the exact surface it approximates. `on_boundary` says whether
// the edge is a boundary edge, so that a curved boundary can be projected onto its curve while
// interior points stay on a flat domain. Identity if empty.
using SurfaceProjection = std::function<Eigen::Vector3d(const Eigen::Vector3d& midpoint, bool on_boundary)>;

struct RefinedMesh {
    SurfaceMesh mesh;
    // Fine-by-coarse P1 interpolation: fine vertex values = prolongation * coarse values.
    // Old vertices keep their index; vertex n + e is the midpoint of coarse edge e.
    SparseMatrix prolongation;
};

RefinedMesh refine_uniformly(const SurfaceMesh& mesh, const Topology& topology,
                             const SurfaceProjection& project = {});

// Projection onto the sphere of given centre and radius.
SurfaceProjection sphere_projection(const Eigen::Vector3d& centre, double radius);
// Flat disc centred at the origin in the plane z = 0: boundary midpoints go onto the circle.
SurfaceProjection disk_boundary_projection(double radius);

}  // namespace madcones::fem
