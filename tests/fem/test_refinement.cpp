#include <catch2/catch.hpp>
#include <numbers>

#include "fem/refinement.hpp"
#include "small_meshes.hpp"

using namespace madcones;

TEST_CASE("uniform refinement: counts, topology, transfer operator", "[fem][refinement]") {
    auto m = test::tetrahedron();
    fem::Topology top(m.triangles, m.num_vertices());
    auto fine = fem::refine_uniformly(m, top);
    CHECK(fine.mesh.num_vertices() == 4 + 6);
    CHECK(fine.mesh.num_triangles() == 16);
    fem::Topology ftop(fine.mesh.triangles, fine.mesh.num_vertices());
    CHECK(ftop.euler_characteristic() == 2);
    CHECK(ftop.inconsistently_oriented_edges().empty());
    CHECK(ftop.is_manifold());
    // Prolongation reproduces the positions of a flat refinement (linear interpolation).
    fem::Vector x = m.positions.col(0);
    CHECK((fine.prolongation * x - fine.mesh.positions.col(0)).norm() < 1e-14);
    fem::Vector ones = fine.prolongation * fem::Vector::Ones(4);
    CHECK((ones.array() - 1.0).abs().maxCoeff() < 1e-15);
    // Area is preserved by flat midpoint subdivision.
    fem::MeshGeometry g0(m, top), g1(fine.mesh, ftop);
    CHECK(g1.total_area() == Approx(g0.total_area()).epsilon(1e-13));
}

TEST_CASE("refinement with sphere projection converges to the sphere's area", "[fem][refinement]") {
    auto m = test::tetrahedron();
    auto project = fem::sphere_projection(Eigen::Vector3d::Zero(), std::sqrt(3.0));
    double prev_err = 1e9;
    for (int level = 0; level < 5; ++level) {
        fem::Topology top(m.triangles, m.num_vertices());
        m = fem::refine_uniformly(m, top, project).mesh;
        fem::Topology ftop(m.triangles, m.num_vertices());
        fem::MeshGeometry g(m, ftop);
        const double err = std::abs(g.total_area() - 4 * std::numbers::pi * 3.0);
        // O(h²): the error quarters every level once the coarse tetrahedron is left behind.
        if (level >= 2) CHECK(err < prev_err / 3.5);
        prev_err = err;
    }
}
