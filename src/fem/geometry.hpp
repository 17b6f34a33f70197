#pragma once
// Intrinsic and extrinsic geometric quantities of a triangle mesh, computed lazily and
// cached (in the spirit of geometry-central): ask for what you need, pay for it once.
//
// Conventions (see doc/fem.md):
//   L  positive semidefinite cotan Laplacian, L_ij = -1/2 Σ cot θ over the (one or two)
//      corners opposite edge ij, rows sum to zero.
//   M  lumped (barycentric) mass, M_ii = 1/3 Σ areas of triangles at i; consistent mass is
//      the Galerkin P1 mass matrix.
//   Ω  angle defect 2π - Σθ at interior vertices (0 on the boundary);
//   k  geodesic curvature π - Σθ at boundary vertices (0 inside).
//   Gauss–Bonnet: ΣΩ + Σk = 2πχ exactly up to round-off.
#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <optional>

#include "fem/surface_mesh.hpp"
#include "fem/topology.hpp"

namespace madcones::fem {

using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major, int indices
using Vector = Eigen::VectorXd;
using CornerAngles = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

class MeshGeometry {
public:
    // The mesh and topology must outlive this object (it keeps references).
    MeshGeometry(const SurfaceMesh& mesh, const Topology& topology) : mesh_(mesh), topology_(topology) {}

    const SurfaceMesh& mesh() const { return mesh_; }
    const Topology& topology() const { return topology_; }

    const Vector& triangle_areas() const;
    double total_area() const { return triangle_areas().sum(); }
    // Interior angle at corner (t, c), computed as atan2(|cross|, dot) (accurate near 0 and π).
    const CornerAngles& corner_angles() const;
    // Cotangent of the corner angle as dot/|cross|: no trig, no cancellation.
    const CornerAngles& corner_cotangents() const;

    const SparseMatrix& cotan_laplacian() const;
    const Vector& lumped_mass() const;           // diagonal of the lumped mass
    const SparseMatrix& consistent_mass() const;
    const Vector& angle_sums() const;            // Σθ at each vertex
    const Vector& angle_defect() const;          // Ω (interior), 0 on the boundary
    const Vector& geodesic_curvature() const;    // k (boundary), 0 inside
    double min_corner_angle() const { return corner_angles().minCoeff(); }
    // Mean edge length, the usual proxy for h in convergence studies.
    double mean_edge_length() const;

private:
    const SurfaceMesh& mesh_;
    const Topology& topology_;
    mutable std::optional<Vector> areas_, lumped_mass_, angle_sums_, angle_defect_, geodesic_curvature_;
    mutable std::optional<CornerAngles> angles_, cotangents_;
    mutable std::optional<SparseMatrix> laplacian_, consistent_mass_;
};

// Rescales positions about the centroid so that the total area is 1 (λ is posed on the
// unit-area mesh, conventions.md §1). Returns the length scale s applied (area scales by s²).
double normalize_to_unit_area(SurfaceMesh& mesh);

}  // namespace madcones::fem
