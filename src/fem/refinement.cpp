#include "fem/refinement.hpp"

#include <cmath>
#include <vector>

namespace madcones::fem {

RefinedMesh refine_uniformly(const SurfaceMesh& mesh, const Topology& topology, const SurfaceProjection& project) {
    const int n = mesh.num_vertices(), m = mesh.num_triangles(), ne = topology.num_edges();
    RefinedMesh out;
    out.mesh.positions.resize(n + ne, 3);
    out.mesh.positions.topRows(n) = mesh.positions;
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(n + 2 * static_cast<size_t>(ne));
    for (int v = 0; v < n; ++v) trip.emplace_back(v, v, 1.0);
    for (int e = 0; e < ne; ++e) {
        const Edge& ed = topology.edges()[e];
        Eigen::Vector3d mid = 0.5 * (mesh.positions.row(ed.v0) + mesh.positions.row(ed.v1)).transpose();
        if (project) mid = project(mid, topology.edge_triangles(e).size() == 1);
        out.mesh.positions.row(n + e) = mid.transpose();
        trip.emplace_back(n + e, ed.v0, 0.5);
        trip.emplace_back(n + e, ed.v1, 0.5);
    }
    out.mesh.triangles.resize(4 * m, 3);
    for (int t = 0; t < m; ++t) {
        const int a = mesh.triangles(t, 0), b = mesh.triangles(t, 1), c = mesh.triangles(t, 2);
        // Midpoint opposite corner k is the midpoint of edge triangle_edge(t, k).
        const int bc = n + topology.triangle_edge(t, 0), ca = n + topology.triangle_edge(t, 1),
                  ab = n + topology.triangle_edge(t, 2);
        out.mesh.triangles.row(4 * t + 0) << a, ab, ca;
        out.mesh.triangles.row(4 * t + 1) << ab, b, bc;
        out.mesh.triangles.row(4 * t + 2) << ca, bc, c;
        out.mesh.triangles.row(4 * t + 3) << ab, bc, ca;
    }
    out.prolongation.resize(n + ne, n);
    out.prolongation.setFromTriplets(trip.begin(), trip.end());
    return out;
}

SurfaceProjection sphere_projection(const Eigen::Vector3d& centre, double radius) {
    return [centre, radius](const Eigen::Vector3d& p, bool) -> Eigen::Vector3d {
        return centre + radius * (p - centre).normalized();
    };
}

SurfaceProjection disk_boundary_projection(double radius) {
    return [radius](const Eigen::Vector3d& p, bool on_boundary) -> Eigen::Vector3d {
        if (!on_boundary) return p;
        const double r = std::hypot(p.x(), p.y());
        return {p.x() * radius / r, p.y() * radius / r, p.z()};
    };
}

}  // namespace madcones::fem
