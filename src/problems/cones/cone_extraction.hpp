#pragma once
// From the optimal measure to cone candidates (paper §6.1).
//
// Raw cones are the vertices where |μ| exceeds a tolerance (the optimum is stratified: cone
// angles or round-off). Edge-connected groups of raw cones are covered by *tiny clusters*:
// groups whose members lie within `radius` (shortest edge path through members, unit-area
// mesh) of a centre, the heaviest member not yet covered. A cluster's merge candidate is one
// cone carrying the cluster's summed angle at its discrete Fréchet mean: the member c
// minimising Σ_j |φ_j| d(c, v_j)² (restricting the paper's Fréchet mean to members keeps it a
// mesh vertex; the |φ|-weighting lets a dominant cone win). Whether a cluster is merged is
// decided by the energy it costs (cone_merging.hpp), not here.
#include <numbers>
#include <string>
#include <vector>

#include "fem/geometry.hpp"

namespace madcones::problems {

struct Cone {
    int vertex;
    double angle;  // angle defect φ of the flattening at the vertex, radians
};

struct ConeCluster {
    std::vector<int> members;    // raw cone vertices, ascending
    std::vector<double> angles;  // their angles, parallel to members
    Cone merged;                 // summed angle at the Fréchet mean
    double radius = 0;           // largest path distance from merged.vertex to a member
    bool merge = true;           // false: the members stay separate cones (cone_merging.hpp)
    std::string kept_apart;      // why a cluster of several cones was not merged
};

// A cluster's radius is at most this, on the unit-area mesh, unless told otherwise: small
// against the surface (the paper's clusters are a few vertices wide on fine meshes), large
// against the edge length of every mesh the tests use (elephant's clusters: radius ≤ 0.011).
constexpr double kDefaultClusterRadius = 0.1;

std::vector<Cone> extract_cones(const fem::Vector& mu_per_vertex, double tolerance);

// All that clustering needs of the mesh: paths run only through cone vertices, so the cone
// vertices' positions and the edges among them decide every cluster. (A distributed mesh
// gathers just this from the ranks that own the cones.)
struct ConeGraph {
    std::vector<int> vertex;             // the cone vertices, ascending
    fem::Positions positions;            // their positions, rows parallel to `vertex`
    std::vector<std::vector<int>> ring;  // for each, the entries of `vertex` it shares an edge with
};
ConeGraph cone_graph(const std::vector<Cone>& cones, const fem::MeshGeometry& geometry);
std::vector<ConeCluster> cluster_cones(const std::vector<Cone>& cones, const ConeGraph& graph, double radius = kDefaultClusterRadius);
std::vector<ConeCluster> cluster_cones(const std::vector<Cone>& cones, const fem::MeshGeometry& geometry,
                                       double radius = kDefaultClusterRadius);
// The cones after merging: one per merged cluster, every member of the others.
std::vector<Cone> merged_cones(const std::vector<ConeCluster>& clusters);

double absolute_angle(const std::vector<Cone>& cones);  // Σ|φ|, the measure norm
double signed_angle(const std::vector<Cone>& cones);    // Σφ, which Gauss–Bonnet fixes on closed surfaces

// Whether a cone of angle defect φ keeps a cone angle 2π − φ > 0 (a flattening can realise it).
inline bool has_cone_angle(double defect) { return defect < 2 * std::numbers::pi; }
// Cones whose angle defect is ≥ 2π: a cone angle 2π − φ ≤ 0, which no flattening realises.
std::vector<Cone> unusable_cones(const std::vector<Cone>& cones);

// Clusters of several raw cones, and how many of them were merged into one.
struct ClusterCount {
    int several = 0, merged = 0;
};
ClusterCount count_clusters(const std::vector<ConeCluster>& clusters);

}  // namespace madcones::problems
