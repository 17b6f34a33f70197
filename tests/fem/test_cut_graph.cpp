// The cut graph of a cone flattening (fem/cut_graph.hpp) on real libcgal-demo meshes of
// genus 0–3 and with 0, 1, 3 and 7 boundary loops: the cut mesh must be one topological disc
// with every required vertex on its boundary, and nothing dangling may be left uncut-able.
#include <catch2/catch.hpp>
#include <filesystem>

#include "fem/cut_graph.hpp"
#include "io/read_mesh.hpp"

using namespace madcones;
namespace fs = std::filesystem;

namespace {

fem::SurfaceMesh cgal_mesh(const std::string& name) {
    const fs::path dir(MADCONES_CGAL_MESHES);
    if (std::string(MADCONES_CGAL_MESHES).empty() || !fs::is_directory(dir))
        FAIL("libcgal-demo meshes not configured: run scripts/setup.sh (MADCONES_CGAL_MESHES)");
    io::MeshReadReport report;
    return io::read_mesh(dir / name, &report);
}

// Vertices spread over the index range (the required vertices of a test).
std::vector<int> spread(int n, int count) {
    std::vector<int> v;
    for (int k = 0; k < count; ++k) v.push_back(static_cast<int>((static_cast<long>(2 * k + 1) * n) / (2 * count)));
    return v;
}

void check_disc(const fem::SurfaceMesh& mesh, const fem::Topology& topology, const std::vector<int>& required) {
    const fem::CutGraph cut = fem::make_cut_graph(mesh, topology, required);
    const fem::Topology disc(cut.cut_triangles(), cut.num_wedges());
    CHECK(disc.is_manifold());
    CHECK(disc.num_components() == 1);
    CHECK(disc.euler_characteristic() == 1);
    CHECK(disc.boundary_loops().size() == 1);
    CHECK(disc.num_edges() == topology.num_edges() + cut.num_cut_edges);
    for (int w = 0; w < cut.num_wedges(); ++w) REQUIRE(cut.wedge_vertex[w] >= 0);
    // Every required vertex is on the disc's boundary (some wedge of it is).
    std::vector<char> on_boundary(mesh.num_vertices(), 0);
    for (int w = 0; w < cut.num_wedges(); ++w)
        if (disc.is_boundary_vertex(w)) on_boundary[cut.wedge_vertex[w]] = 1;
    for (int v : required) CHECK(on_boundary[v]);
    // Pruned: a vertex with a single cut-or-boundary edge is a required one.
    std::vector<int> degree(mesh.num_vertices(), 0);
    for (int e = 0; e < topology.num_edges(); ++e)
        if (cut.cut[e] || topology.edge_triangles(e).size() == 1)
            ++degree[topology.edges()[e].v0], ++degree[topology.edges()[e].v1];
    std::vector<char> is_required(mesh.num_vertices(), 0);
    for (int v : required) is_required[v] = 1;
    for (int v = 0; v < mesh.num_vertices(); ++v)
        if (degree[v] == 1) CHECK(is_required[v]);
    // A cut edge is never a boundary edge.
    for (int e = 0; e < topology.num_edges(); ++e)
        if (cut.cut[e]) CHECK(topology.edge_triangles(e).size() == 2);
}

}  // namespace

TEST_CASE("cut graphs open real meshes of genus 0-3 and several boundary loops into one disc", "[fem][cut]") {
    struct Case {
        const char* name;
        int genus, loops;
    };
    for (const Case c : {Case{"cow.off", 0, 0}, Case{"bull.off", 0, 0}, Case{"knot1.off", 1, 0}, Case{"eight.off", 2, 0},
                         Case{"elephant.off", 3, 0}, Case{"lion-head.off", 0, 1}, Case{"mushroom.off", 0, 1},
                         Case{"head.off", 0, 3}, Case{"pig.off", 0, 7}}) {
        INFO(c.name);
        const fem::SurfaceMesh mesh = cgal_mesh(c.name);
        const fem::Topology topology(mesh.triangles, mesh.num_vertices());
        REQUIRE(topology.genus() == c.genus);
        REQUIRE(static_cast<int>(topology.boundary_loops().size()) == c.loops);
        for (int count : {2, 5, 17}) {
            INFO(count << " required vertices");
            check_disc(mesh, topology, spread(mesh.num_vertices(), count));
        }
        // Without cones, only surfaces that are not spheres can be opened (a sphere needs a cone).
        if (c.genus > 0 || c.loops > 0) check_disc(mesh, topology, {});
    }
}

TEST_CASE("a disc needs no cut, and a sphere's cut joins its cones by a tree of shortest paths", "[fem][cut]") {
    SECTION("disc without cones") {
        const fem::SurfaceMesh mesh = cgal_mesh("mushroom.off");
        const fem::Topology topology(mesh.triangles, mesh.num_vertices());
        REQUIRE(topology.boundary_loops().size() == 1);
        const fem::CutGraph cut = fem::make_cut_graph(mesh, topology, {});
        CHECK(cut.num_cut_edges == 0);
        CHECK(cut.num_wedges() == mesh.num_vertices());
    }
    SECTION("sphere with two cones: one path, whose interior vertices split in two wedges") {
        const fem::SurfaceMesh mesh = cgal_mesh("cow.off");
        const fem::Topology topology(mesh.triangles, mesh.num_vertices());
        const std::vector<int> cones = spread(mesh.num_vertices(), 2);
        const fem::CutGraph cut = fem::make_cut_graph(mesh, topology, cones);
        REQUIRE(cut.num_cut_edges > 0);
        // A simple path of k edges: k − 1 interior vertices with two wedges, the ends with one.
        CHECK(cut.num_wedges() == mesh.num_vertices() + cut.num_cut_edges - 1);
    }
}

TEST_CASE("cut graphs refuse what they cannot open", "[fem][cut]") {
    const fem::SurfaceMesh mesh = cgal_mesh("cow.off");
    const fem::Topology topology(mesh.triangles, mesh.num_vertices());
    CHECK_THROWS_AS(fem::make_cut_graph(mesh, topology, {mesh.num_vertices()}), std::invalid_argument);
    CHECK_THROWS_AS(fem::make_cut_graph(mesh, topology, {-1}), std::invalid_argument);
}
