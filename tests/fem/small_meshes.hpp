#pragma once
// Hand-made meshes with known topology for the FEM unit tests.
#include <cmath>
#include <numbers>

#include "fem/surface_mesh.hpp"

namespace madcones::test {

inline fem::SurfaceMesh make_mesh(std::initializer_list<std::array<double, 3>> v,
                                  std::initializer_list<std::array<int, 3>> f) {
    fem::SurfaceMesh m;
    m.positions.resize(static_cast<int>(v.size()), 3);
    m.triangles.resize(static_cast<int>(f.size()), 3);
    int i = 0;
    for (auto& p : v) m.positions.row(i++) << p[0], p[1], p[2];
    i = 0;
    for (auto& t : f) m.triangles.row(i++) << t[0], t[1], t[2];
    return m;
}

// Regular tetrahedron, outward oriented: closed, χ = 2.
inline fem::SurfaceMesh tetrahedron() {
    return make_mesh({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}},
                     {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}});
}

// Flat (nx+1)×(ny+1) grid on [0,1]², each square split along a diagonal, +z oriented.
inline fem::SurfaceMesh grid(int nx, int ny, double jitter = 0.0) {
    fem::SurfaceMesh m;
    m.positions.resize((nx + 1) * (ny + 1), 3);
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
            // Deterministic interior jitter so that the cotan weights are not all equal.
            const bool interior = i > 0 && j > 0 && i < nx && j < ny;
            const double dx = interior ? jitter * std::sin(12.9898 * i + 78.233 * j) / nx : 0.0;
            const double dy = interior ? jitter * std::cos(39.3468 * i + 11.135 * j) / ny : 0.0;
            m.positions.row(j * (nx + 1) + i) << double(i) / nx + dx, double(j) / ny + dy, 0.0;
        }
    m.triangles.resize(2 * nx * ny, 3);
    int t = 0;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
            m.triangles.row(t++) << a, b, d;
            m.triangles.row(t++) << a, d, c;
        }
    return m;
}

// Möbius strip made of a band of 2·n triangles with a half twist: non-orientable.
inline fem::SurfaceMesh moebius(int n = 8) {
    fem::SurfaceMesh m;
    m.positions.resize(2 * n, 3);
    for (int i = 0; i < n; ++i) {
        const double t = 2 * std::numbers::pi * i / n;
        for (int s = 0; s < 2; ++s) {
            const double w = s ? 0.3 : -0.3;
            m.positions.row(2 * i + s) << (1 + w * std::cos(t / 2)) * std::cos(t),
                (1 + w * std::cos(t / 2)) * std::sin(t), w * std::sin(t / 2);
        }
    }
    m.triangles.resize(2 * n, 3);
    for (int i = 0; i < n; ++i) {
        const int a = 2 * i, b = 2 * i + 1;
        // The last quad closes the strip with the two sides swapped: the half twist.
        const int c = i + 1 < n ? 2 * (i + 1) : 1, d = i + 1 < n ? 2 * (i + 1) + 1 : 0;
        m.triangles.row(2 * i) << a, c, b;
        m.triangles.row(2 * i + 1) << b, c, d;
    }
    return m;
}

}  // namespace madcones::test
