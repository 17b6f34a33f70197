#pragma once
// The textbook per-corner triplet assembly of L and M that fem::MeshGeometry's edge-wise one
// replaced, and a bit-for-bit comparison: the tests require the two to agree exactly.
#include <cstring>
#include <vector>

#include "fem/geometry.hpp"

namespace madcones::test {

// Per-corner triplets, summed by Eigen in triangle order.
inline fem::SparseMatrix triplet_laplacian(const fem::SurfaceMesh& mesh, const fem::MeshGeometry& geo) {
    std::vector<Eigen::Triplet<double>> trip;
    for (int t = 0; t < mesh.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c) {
            const int i = mesh.triangles(t, (c + 1) % 3), j = mesh.triangles(t, (c + 2) % 3);
            const double w = 0.5 * geo.corner_cotangents()(t, c);
            trip.emplace_back(i, j, -w);
            trip.emplace_back(j, i, -w);
            trip.emplace_back(i, i, w);
            trip.emplace_back(j, j, w);
        }
    fem::SparseMatrix L(mesh.num_vertices(), mesh.num_vertices());
    L.setFromTriplets(trip.begin(), trip.end());
    return L;
}

inline fem::SparseMatrix triplet_mass(const fem::SurfaceMesh& mesh, const fem::MeshGeometry& geo) {
    std::vector<Eigen::Triplet<double>> trip;
    for (int t = 0; t < mesh.num_triangles(); ++t)
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                trip.emplace_back(mesh.triangles(t, r), mesh.triangles(t, c), geo.triangle_areas()[t] * (r == c ? 2.0 : 1.0) / 12.0);
    fem::SparseMatrix M(mesh.num_vertices(), mesh.num_vertices());
    M.setFromTriplets(trip.begin(), trip.end());
    return M;
}

// Same pattern and the same bits (−0.0 and +0.0 differ: they compare equal as doubles).
inline bool identical(const fem::SparseMatrix& a, const fem::SparseMatrix& b) {
    if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros()) return false;
    for (int k = 0; k <= a.outerSize(); ++k)
        if (a.outerIndexPtr()[k] != b.outerIndexPtr()[k]) return false;
    for (int k = 0; k < a.nonZeros(); ++k)
        if (a.innerIndexPtr()[k] != b.innerIndexPtr()[k] || std::memcmp(a.valuePtr() + k, b.valuePtr() + k, sizeof(double)) != 0)
            return false;
    return true;
}

}  // namespace madcones::test
