#include "fem/geometry.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace madcones::fem {

namespace {
using Vec3 = Eigen::Vector3d;
inline Vec3 pos(const SurfaceMesh& m, int v) { return m.positions.row(v).transpose(); }
inline double triangle_area(const SurfaceMesh& m, int t) {
    const Vec3 p0 = pos(m, m.triangles(t, 0));
    return 0.5 * (pos(m, m.triangles(t, 1)) - p0).cross(pos(m, m.triangles(t, 2)) - p0).norm();
}

// Calls f(t, c, u, w) with the two edge vectors leaving corner c of triangle t.
template <class F>
void for_each_corner(const SurfaceMesh& m, F&& f) {
    for (int t = 0; t < m.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c) {
            const Vec3 p = pos(m, m.triangles(t, c));
            f(t, c, pos(m, m.triangles(t, (c + 1) % 3)) - p, pos(m, m.triangles(t, (c + 2) % 3)) - p);
        }
}

// A symmetric matrix whose pattern is the mesh's edges plus the diagonal of every referenced
// vertex, written in compressed column order straight from the topology's edge list. This
// is what setFromTriplets of per-corner contributions gave (same pattern, and the same
// values bit for bit when callers sum each entry's contributions in triangle order, as
// the triplets were; the sums start from −0.0, the exact additive identity, as Eigen's start
// from the first value: +0.0 would turn a −0.0 entry, an edge opposite right angles only,
// into +0.0), without the 9–12 triplets per triangle it had to store and sort:
// at 4M triangles 0.6 GB and most of the assembly time.
SparseMatrix edge_pattern_matrix(const Topology& topology, const std::vector<double>& edge_value, const Vector& diagonal) {
    const int n = topology.num_vertices();
    const auto& edges = topology.edges();
    // Column j holds its rows < j (edges (i, j)), its diagonal, then its rows > j (edges
    // (j, i)); the edges are sorted by (v0, v1), so each part fills in increasing row order.
    std::vector<int> below(n, 0), above(n, 0);
    for (const Edge& e : edges) {
        if (e.v0 == e.v1) throw std::invalid_argument("cotan/mass assembly: a triangle repeats vertex " + std::to_string(e.v0));
        ++below[e.v1];
        ++above[e.v0];
    }
    // A vertex is referenced exactly when it has an edge (a triangle's three vertices differ).
    std::vector<char> on_diagonal(n, 0);
    for (int j = 0; j < n; ++j) on_diagonal[j] = below[j] + above[j] > 0;
    SparseMatrix A(n, n);
    std::vector<int> start(static_cast<size_t>(n) + 1, 0);
    for (int j = 0; j < n; ++j) start[j + 1] = start[j] + below[j] + on_diagonal[j] + above[j];
    A.resizeNonZeros(start[n]);
    std::copy(start.begin(), start.end(), A.outerIndexPtr());
    std::vector<int> next_below(start.begin(), start.end() - 1), next_above(n);
    for (int j = 0; j < n; ++j) {
        next_above[j] = start[j] + below[j] + on_diagonal[j];
        if (on_diagonal[j]) {
            A.innerIndexPtr()[start[j] + below[j]] = j;
            A.valuePtr()[start[j] + below[j]] = diagonal[j];
        }
    }
    for (int e = 0; e < static_cast<int>(edges.size()); ++e) {
        const int i = edges[e].v0, j = edges[e].v1;
        const int in_j = next_below[j]++, in_i = next_above[i]++;
        A.innerIndexPtr()[in_j] = i;
        A.valuePtr()[in_j] = edge_value[e];
        A.innerIndexPtr()[in_i] = j;
        A.valuePtr()[in_i] = edge_value[e];
    }
    return A;
}
}  // namespace

const Vector& MeshGeometry::triangle_areas() const {
    if (!areas_) {
        Vector a(mesh_.num_triangles());
        for (int t = 0; t < mesh_.num_triangles(); ++t) a[t] = triangle_area(mesh_, t);
        areas_ = std::move(a);
    }
    return *areas_;
}

const CornerAngles& MeshGeometry::corner_angles() const {
    if (!angles_) {
        CornerAngles a(mesh_.num_triangles(), 3);
        for_each_corner(mesh_, [&](int t, int c, const Vec3& u, const Vec3& w) {
            a(t, c) = std::atan2(u.cross(w).norm(), u.dot(w));
        });
        angles_ = std::move(a);
    }
    return *angles_;
}

const CornerAngles& MeshGeometry::corner_cotangents() const {
    if (!cotangents_) {
        CornerAngles a(mesh_.num_triangles(), 3);
        for_each_corner(mesh_, [&](int t, int c, const Vec3& u, const Vec3& w) {
            a(t, c) = u.dot(w) / u.cross(w).norm();
        });
        cotangents_ = std::move(a);
    }
    return *cotangents_;
}

const SparseMatrix& MeshGeometry::cotan_laplacian() const {
    if (!laplacian_) {
        // L_ij = −½ Σ cot of the corners opposite edge ij, L_ii = −Σ_j L_ij, each sum taken
        // over the triangles in order.
        const CornerAngles& cot = corner_cotangents();
        std::vector<double> off_diagonal(topology_.num_edges(), -0.0);
        Vector diagonal = Vector::Constant(mesh_.num_vertices(), -0.0);
        for (int t = 0; t < mesh_.num_triangles(); ++t)
            for (int c = 0; c < 3; ++c) {
                const int i = mesh_.triangles(t, (c + 1) % 3), j = mesh_.triangles(t, (c + 2) % 3);
                const double w = 0.5 * cot(t, c);
                off_diagonal[topology_.triangle_edge(t, c)] += -w;
                diagonal[i] += w;
                diagonal[j] += w;
            }
        laplacian_ = edge_pattern_matrix(topology_, off_diagonal, diagonal);
    }
    return *laplacian_;
}

const Vector& MeshGeometry::lumped_mass() const {
    if (!lumped_mass_) {
        Vector m = Vector::Zero(mesh_.num_vertices());
        const Vector& a = triangle_areas();
        for (int t = 0; t < mesh_.num_triangles(); ++t)
            for (int c = 0; c < 3; ++c) m[mesh_.triangles(t, c)] += a[t] / 3.0;
        lumped_mass_ = std::move(m);
    }
    return *lumped_mass_;
}

const SparseMatrix& MeshGeometry::consistent_mass() const {
    if (!consistent_mass_) {
        // P1 mass: area/12 per edge and triangle, 2·area/12 on the diagonal.
        const Vector& a = triangle_areas();
        std::vector<double> off_diagonal(topology_.num_edges(), -0.0);
        Vector diagonal = Vector::Constant(mesh_.num_vertices(), -0.0);
        for (int t = 0; t < mesh_.num_triangles(); ++t)
            for (int c = 0; c < 3; ++c) {
                off_diagonal[topology_.triangle_edge(t, c)] += a[t] * 1.0 / 12.0;
                diagonal[mesh_.triangles(t, c)] += a[t] * 2.0 / 12.0;
            }
        consistent_mass_ = edge_pattern_matrix(topology_, off_diagonal, diagonal);
    }
    return *consistent_mass_;
}

const Vector& MeshGeometry::angle_sums() const {
    if (!angle_sums_) {
        Vector s = Vector::Zero(mesh_.num_vertices());
        const CornerAngles& a = corner_angles();
        for (int t = 0; t < mesh_.num_triangles(); ++t)
            for (int c = 0; c < 3; ++c) s[mesh_.triangles(t, c)] += a(t, c);
        angle_sums_ = std::move(s);
    }
    return *angle_sums_;
}

const Vector& MeshGeometry::angle_defect() const {
    if (!angle_defect_) {
        const Vector& s = angle_sums();
        Vector d = Vector::Zero(s.size());
        for (int v = 0; v < s.size(); ++v)
            if (!topology_.is_boundary_vertex(v)) d[v] = 2.0 * std::numbers::pi - s[v];
        angle_defect_ = std::move(d);
    }
    return *angle_defect_;
}

const Vector& MeshGeometry::geodesic_curvature() const {
    if (!geodesic_curvature_) {
        const Vector& s = angle_sums();
        Vector k = Vector::Zero(s.size());
        for (int v = 0; v < s.size(); ++v)
            if (topology_.is_boundary_vertex(v)) k[v] = std::numbers::pi - s[v];
        geodesic_curvature_ = std::move(k);
    }
    return *geodesic_curvature_;
}

double MeshGeometry::mean_edge_length() const {
    double sum = 0.0;
    for (const Edge& e : topology_.edges()) sum += (pos(mesh_, e.v0) - pos(mesh_, e.v1)).norm();
    return topology_.num_edges() ? sum / topology_.num_edges() : 0.0;
}

double normalize_to_unit_area(SurfaceMesh& mesh) {
    double area = 0.0;
    for (int t = 0; t < mesh.num_triangles(); ++t) area += triangle_area(mesh, t);
    const double s = 1.0 / std::sqrt(area);
    const Eigen::RowVector3d centroid = mesh.positions.colwise().mean();
    mesh.positions = ((mesh.positions.rowwise() - centroid) * s).eval();
    return s;
}

}  // namespace madcones::fem
