#include "fem/geometry.hpp"

#include <cmath>
#include <numbers>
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
        const CornerAngles& cot = corner_cotangents();
        const int n = mesh_.num_vertices();
        std::vector<Eigen::Triplet<double>> trip;
        trip.reserve(12 * static_cast<size_t>(mesh_.num_triangles()));
        for (int t = 0; t < mesh_.num_triangles(); ++t)
            for (int c = 0; c < 3; ++c) {
                const int i = mesh_.triangles(t, (c + 1) % 3), j = mesh_.triangles(t, (c + 2) % 3);
                const double w = 0.5 * cot(t, c);
                trip.emplace_back(i, j, -w);
                trip.emplace_back(j, i, -w);
                trip.emplace_back(i, i, w);
                trip.emplace_back(j, j, w);
            }
        SparseMatrix L(n, n);
        L.setFromTriplets(trip.begin(), trip.end());
        laplacian_ = std::move(L);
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
        const Vector& a = triangle_areas();
        std::vector<Eigen::Triplet<double>> trip;
        trip.reserve(9 * static_cast<size_t>(mesh_.num_triangles()));
        for (int t = 0; t < mesh_.num_triangles(); ++t)
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c)
                    trip.emplace_back(mesh_.triangles(t, r), mesh_.triangles(t, c), a[t] * (r == c ? 2.0 : 1.0) / 12.0);
        SparseMatrix M(mesh_.num_vertices(), mesh_.num_vertices());
        M.setFromTriplets(trip.begin(), trip.end());
        consistent_mass_ = std::move(M);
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
