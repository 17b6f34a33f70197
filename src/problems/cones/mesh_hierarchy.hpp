#pragma once
// A coarse-to-fine hierarchy of meshes for the multiresolution warm start (paper §6.3,
// doc/multires.md): the input mesh and successively coarser versions of it made by
// quadric-error edge collapses (OpenMesh's multiple-choice decimater, McDecimaterT, with
// ModQuadric and a quality module of our own), each validated, with the P1 prolongation from
// every level to the next finer one.
//
// Levels are ordered coarsest first; the last level is the input mesh itself. Every level's
// mesh is on unit area (λ is posed there, conventions.md §1): coarse levels are rescaled about their
// centroid after the transfer operators were built from the unscaled positions.
#include <memory>
#include <string>
#include <vector>

#include "fem/geometry.hpp"

namespace madcones::problems {

struct HierarchyOptions {
    int levels = 4;               // meshes in the hierarchy, the input included (1: input only)
    // Target ratio of vertices between consecutive levels. ½ (the paper's s = 2) rather than
    // ¼: the finest level's warm start then comes from a mesh only √2 coarser, which saves
    // fine Newton steps on every mesh measured (doc/multires.md).
    double reduction = 0.5;
    int min_vertices = 200;       // no level is made coarser than this
    double max_normal_deviation_degrees = 60.0;  // a collapse turns no triangle's normal more
    double max_boundary_turn_degrees = 20.0;     // boundary vertices removed only where it turns less
    // A collapse may not create a corner angle below min(this, the smallest angle it removes).
    double min_angle_degrees = 10.0;
    // A level reaching more than this fraction of its finer level's vertices ends the hierarchy
    // (decimation blocked by the quality constraints is no useful coarsening).
    double max_reached_ratio = 0.6;
    std::vector<int> locked_vertices;  // input vertices kept on every level (e.g. free cones)
};

struct MeshLevel {
    fem::SurfaceMesh mesh;  // unit area
    std::unique_ptr<fem::Topology> topology;
    std::unique_ptr<fem::MeshGeometry> geometry;  // refers to mesh and topology above
    // To the next finer level (empty on the finest): fine-by-this P1 interpolation, so that
    // fine values = prolongation * values here. Rows are barycentric coordinates of the fine
    // vertex's closest point on this mesh (boundary vertices: on this mesh's boundary).
    fem::SparseMatrix prolongation;
    // For each vertex here, the nearest vertex of the next finer level (empty on the finest).
    std::vector<int> nearest_finer;
    // For each vertex of the next finer level, the nearest vertex here (empty on the finest).
    std::vector<int> nearest_coarser_of_finer;
    double seconds = 0;  // decimation + validation + transfer operators of this level
};

struct MeshHierarchy {
    std::vector<std::unique_ptr<MeshLevel>> levels;  // coarsest first; back() is the input
    std::vector<std::string> notes;                  // e.g. why there are fewer levels than asked
    double seconds = 0;
    int num_levels() const { return static_cast<int>(levels.size()); }
    const MeshLevel& finest() const { return *levels.back(); }
};

// `unit_mesh` must be a valid manifold mesh (as io::read_mesh returns), scaled to unit area.
// Never throws for a mesh that cannot be coarsened: it returns fewer levels and says why.
MeshHierarchy build_mesh_hierarchy(const fem::SurfaceMesh& unit_mesh, const HierarchyOptions& options = {});

// One decimation step: `mesh` coarsened towards `target_vertices` (unscaled positions).
// `original_index` receives, for every coarse vertex, its index in `mesh` (edge collapses
// keep the surviving vertex's position). Locked vertices are never removed.
fem::SurfaceMesh decimate(const fem::SurfaceMesh& mesh, int target_vertices, const HierarchyOptions& options,
                          const std::vector<int>& locked, std::vector<int>* original_index = nullptr);

// Empty if `coarse` is an acceptable coarsening of a mesh with topology `reference`: manifold,
// consistently oriented, same number of components, same Euler characteristic and number of
// boundary loops, no unreferenced vertex and no degenerate triangle. Else the first problem.
std::string validate_coarse_mesh(const fem::SurfaceMesh& coarse, const fem::Topology& reference);

// P1 prolongation fine × coarse from the closest points: interior fine vertices onto the
// coarse triangles (preferring triangles facing the same way as the fine vertex normal, so
// thin sheets do not swap sides), boundary fine vertices onto the coarse boundary edges.
// Uniform-grid search: O(n) on average. Rows are convex weights summing to 1.
fem::SparseMatrix closest_point_prolongation(const fem::SurfaceMesh& fine, const fem::Topology& fine_topology,
                                             const fem::SurfaceMesh& coarse, const fem::Topology& coarse_topology);

// For every row of `queries`, the index of the nearest row of `points` (uniform grid).
std::vector<int> nearest_points(const fem::Positions& queries, const fem::Positions& points);

}  // namespace madcones::problems
