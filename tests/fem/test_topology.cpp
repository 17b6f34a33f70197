#include <catch2/catch.hpp>

#include "fem/topology.hpp"
#include "small_meshes.hpp"

using namespace madcones;

TEST_CASE("tetrahedron is a closed orientable genus-0 manifold", "[fem][topology]") {
    auto m = test::tetrahedron();
    fem::Topology top(m.triangles, m.num_vertices());
    CHECK(top.num_edges() == 6);
    CHECK(top.euler_characteristic() == 2);
    CHECK(top.is_closed());
    CHECK(top.is_manifold());
    CHECK(top.is_orientable());
    CHECK(top.inconsistently_oriented_edges().empty());
    CHECK(top.num_components() == 1);
    CHECK(top.genus() == 0);
    for (int e = 0; e < top.num_edges(); ++e) CHECK(top.edge_triangles(e).size() == 2);
}

TEST_CASE("grid is a disc with one boundary loop ordered with the surface on its left", "[fem][topology]") {
    auto m = test::grid(3, 2);
    fem::Topology top(m.triangles, m.num_vertices());
    REQUIRE(top.boundary_loops().size() == 1);
    const auto& loop = top.boundary_loops()[0];
    CHECK(loop.size() == 10);
    CHECK(top.euler_characteristic() == 1);
    CHECK(top.genus() == 0);
    // Surface on the left of a counter-clockwise (+z) traversal: signed area of the loop > 0.
    double signed_area = 0;
    for (size_t i = 0; i < loop.size(); ++i) {
        auto p = m.positions.row(loop[i]), q = m.positions.row(loop[(i + 1) % loop.size()]);
        signed_area += 0.5 * (p.x() * q.y() - q.x() * p.y());
    }
    CHECK(signed_area == Approx(1.0));
    // Consecutive loop vertices share an edge.
    auto nbrs = top.vertex_neighbours();
    for (size_t i = 0; i < loop.size(); ++i)
        CHECK(std::binary_search(nbrs[loop[i]].begin(), nbrs[loop[i]].end(), loop[(i + 1) % loop.size()]));
    // Interior vertices of a 3×2 grid: (1,1) and (2,1).
    int interior = 0;
    for (int v = 0; v < m.num_vertices(); ++v) interior += !top.is_boundary_vertex(v);
    CHECK(interior == 2);
}

TEST_CASE("Möbius strip is detected as non-orientable", "[fem][topology]") {
    auto m = test::moebius();
    fem::Topology top(m.triangles, m.num_vertices());
    CHECK(top.is_manifold());
    CHECK_FALSE(top.is_orientable());
    CHECK_FALSE(top.inconsistently_oriented_edges().empty());
}

TEST_CASE("one flipped triangle is inconsistently oriented but orientable", "[fem][topology]") {
    auto m = test::tetrahedron();
    std::swap(m.triangles(3, 1), m.triangles(3, 2));
    fem::Topology top(m.triangles, m.num_vertices());
    CHECK(top.inconsistently_oriented_edges().size() == 3);
    CHECK(top.is_orientable());
}

TEST_CASE("non-manifold edges and vertices are reported", "[fem][topology]") {
    SECTION("three triangles on one edge") {
        auto m = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}},
                                 {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
        fem::Topology top(m.triangles, m.num_vertices());
        auto bad = top.non_manifold_edges();
        REQUIRE(bad.size() == 1);
        CHECK(top.edges()[bad[0]].v0 == 0);
        CHECK(top.edges()[bad[0]].v1 == 1);
        CHECK_FALSE(top.is_manifold());
    }
    SECTION("bow-tie: two triangles sharing only a vertex") {
        auto m = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}},
                                 {{0, 1, 2}, {0, 3, 4}});
        fem::Topology top(m.triangles, m.num_vertices());
        CHECK(top.non_manifold_edges().empty());
        CHECK(top.non_manifold_vertices() == std::vector<int>{0});
        CHECK(top.num_components() == 2);
    }
}

TEST_CASE("components and unreferenced vertices", "[fem][topology]") {
    auto m = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}, {9, 9, 9}},
                             {{0, 1, 2}, {3, 4, 5}});
    fem::Topology top(m.triangles, m.num_vertices());
    CHECK(top.num_components() == 2);
    CHECK(top.unreferenced_vertices() == std::vector<int>{6});
    CHECK(top.boundary_loops().size() == 2);
    CHECK_THROWS(top.genus());
}
