#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "fem/geometry.hpp"
#include "fem/partition.hpp"
#include "small_meshes.hpp"
#include "triplet_assembly.hpp"

using namespace madcones;

TEST_CASE("cotan Laplacian: symmetric, constants in the kernel, exact on linear functions", "[fem][geometry]") {
    auto m = test::grid(6, 5, 0.25);
    fem::Topology top(m.triangles, m.num_vertices());
    fem::MeshGeometry geo(m, top);
    const auto& L = geo.cotan_laplacian();
    CHECK((fem::SparseMatrix(L.transpose()) - L).norm() < 1e-14);
    CHECK((L * fem::Vector::Ones(m.num_vertices())).cwiseAbs().maxCoeff() < 1e-13);
    // P1 reproduces linear functions: (L x)_i = 0 at interior vertices of a flat mesh.
    fem::Vector x = m.positions.col(0), lx = L * x;
    for (int v = 0; v < m.num_vertices(); ++v)
        if (!top.is_boundary_vertex(v)) CHECK(std::abs(lx[v]) < 1e-13);
    // Dirichlet energy of x on the unit square is area · |∇x|² = 1.
    CHECK(x.dot(L * x) == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("masses and angles of a regular tetrahedron", "[fem][geometry]") {
    auto m = test::tetrahedron();
    fem::Topology top(m.triangles, m.num_vertices());
    fem::MeshGeometry geo(m, top);
    const double side = std::sqrt(8.0), face = std::sqrt(3.0) / 4 * side * side;
    CHECK(geo.total_area() == Approx(4 * face));
    CHECK(geo.lumped_mass().sum() == Approx(4 * face));
    CHECK(geo.consistent_mass().sum() == Approx(4 * face));
    CHECK(geo.corner_angles().maxCoeff() == Approx(std::numbers::pi / 3));
    CHECK(geo.corner_cotangents().minCoeff() == Approx(1 / std::sqrt(3.0)));
    // Every vertex carries angle defect 2π − 3·π/3 = π; Gauss–Bonnet gives 4π = 2πχ.
    for (int v = 0; v < 4; ++v) CHECK(geo.angle_defect()[v] == Approx(std::numbers::pi));
    CHECK(geo.geodesic_curvature().cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("Gauss–Bonnet with boundary on a jittered grid", "[fem][geometry]") {
    auto m = test::grid(5, 4, 0.3);
    fem::Topology top(m.triangles, m.num_vertices());
    fem::MeshGeometry geo(m, top);
    CHECK(geo.angle_defect().sum() + geo.geodesic_curvature().sum() == Approx(2 * std::numbers::pi).epsilon(1e-13));
    // A flat mesh has no interior curvature; the four corners carry π/2 each.
    CHECK(geo.angle_defect().cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("unit-area normalisation", "[fem][geometry]") {
    auto m = test::tetrahedron();
    const double s = fem::normalize_to_unit_area(m);
    fem::Topology top(m.triangles, m.num_vertices());
    fem::MeshGeometry geo(m, top);
    CHECK(geo.total_area() == Approx(1.0).epsilon(1e-14));
    CHECK(s == Approx(1.0 / std::sqrt(8 * std::sqrt(3.0))));
    CHECK(m.positions.colwise().mean().norm() < 1e-15);
}

TEST_CASE("interior/boundary partition and blocks", "[fem][partition]") {
    auto m = test::grid(4, 3, 0.2);
    fem::Topology top(m.triangles, m.num_vertices());
    fem::MeshGeometry geo(m, top);
    fem::VertexPartition part(top);
    CHECK(part.num_interior() == 3 * 2);
    CHECK(part.num_boundary() == m.num_vertices() - 6);
    auto blk = part.blocks(geo.cotan_laplacian());
    CHECK(blk.II.rows() == 6);
    CHECK(blk.IB.cols() == part.num_boundary());
    CHECK((fem::SparseMatrix(blk.IB.transpose()) - blk.BI).norm() < 1e-15);
    // Blocks reassemble the matrix: L x = [L_II x_I + L_IB x_B ; L_BI x_I + L_BB x_B].
    fem::Vector x = m.positions.col(0) + 2 * m.positions.col(1).cwiseAbs2();
    fem::Vector xi = part.restrict_interior(x), xb = part.restrict_boundary(x);
    fem::Vector lx = part.assemble(blk.II * xi + blk.IB * xb, blk.BI * xi + blk.BB * xb);
    CHECK((lx - geo.cotan_laplacian() * x).norm() < 1e-13);
    CHECK((part.assemble(xi, xb) - x).norm() == 0.0);
}

TEST_CASE("L and M on a grid with right angles equal the triplet assembly bit for bit (signed zeros included)", "[fem][geometry]") {
    // Edges opposite right angles only have cot = +0, so their entries are −0.0 in the
    // triplet sum; an accumulator started at +0.0 would store +0.0 instead.
    const fem::SurfaceMesh mesh = test::grid(6, 5);
    const fem::Topology top(mesh.triangles, mesh.num_vertices());
    const fem::MeshGeometry geo(mesh, top);
    const fem::SparseMatrix reference = test::triplet_laplacian(mesh, geo);
    int negative_zeros = 0;
    for (int k = 0; k < reference.nonZeros(); ++k) negative_zeros += reference.valuePtr()[k] == 0.0 && std::signbit(reference.valuePtr()[k]);
    CHECK(negative_zeros > 0);  // the case this test is about occurs
    CHECK(test::identical(geo.cotan_laplacian(), reference));
    CHECK(test::identical(geo.consistent_mass(), test::triplet_mass(mesh, geo)));
    const fem::SurfaceMesh jittered = test::grid(6, 5, 0.2);
    const fem::Topology top_j(jittered.triangles, jittered.num_vertices());
    const fem::MeshGeometry geo_j(jittered, top_j);
    CHECK(test::identical(geo_j.cotan_laplacian(), test::triplet_laplacian(jittered, geo_j)));
}
