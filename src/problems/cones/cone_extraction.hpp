#pragma once
// From the optimal measure to a usable cone list (paper §6.1).
//
// Raw cones are the vertices where |μ| exceeds a tolerance (the optimum is stratified: cone
// angles or round-off). Edge-connected groups of raw cones are clusters; each cluster is
// replaced by one cone carrying the cluster's summed angle, placed at the cluster's discrete
// Fréchet mean: the cluster vertex c minimising Σ_j |φ_j| d(c, v_j)², with d the shortest
// edge-path length inside the cluster (the paper places it at the Fréchet mean; restricting
// to cluster vertices keeps it a mesh vertex, and the |φ|-weighting lets a dominant cone win).
// Clusters of more than 256 cones use the member nearest the |φ|-weighted centroid instead.
#include <vector>

#include "fem/geometry.hpp"

namespace madcones::problems {

struct Cone {
    int vertex;
    double angle;  // angle defect φ of the flattening at the vertex, radians
};

struct ConeCluster {
    std::vector<int> members;  // raw cone vertices, ascending
    Cone merged;               // summed angle at the Fréchet mean
};

std::vector<Cone> extract_cones(const fem::Vector& mu_per_vertex, double tolerance);
std::vector<ConeCluster> cluster_cones(const std::vector<Cone>& cones, const fem::MeshGeometry& geometry);
std::vector<Cone> merged_cones(const std::vector<ConeCluster>& clusters);

double total_angle(const std::vector<Cone>& cones);  // Σ|φ|

}  // namespace madcones::problems
