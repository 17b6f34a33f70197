// The cut graph of a cone flattening (fem/cut_graph.hpp) on real libcgal-demo meshes of
// genus 0–3 and with 0, 1, 3 and 7 boundary loops: the cut mesh must be one topological disc
// with every required vertex on its boundary, and nothing dangling may be left uncut-able.
#include <catch2/catch.hpp>
#include <algorithm>
#include <filesystem>
#include <numbers>

#include "fem/geometry.hpp"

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

// The cut mesh is one disc with every required vertex on its boundary.
void check_is_disc(const fem::Topology& topology, const fem::CutGraph& cut, const std::vector<int>& required) {
    const fem::Topology disc(cut.cut_triangles(), cut.num_wedges());
    CHECK(disc.is_manifold());
    CHECK(disc.num_components() == 1);
    CHECK(disc.euler_characteristic() == 1);
    CHECK(disc.boundary_loops().size() == 1);
    CHECK(disc.num_edges() == topology.num_edges() + cut.num_cut_edges);
    for (int w = 0; w < cut.num_wedges(); ++w) REQUIRE(cut.wedge_vertex[w] >= 0);
    // Every required vertex is on the disc's boundary (some wedge of it is).
    std::vector<char> on_boundary(topology.num_vertices(), 0);
    for (int w = 0; w < cut.num_wedges(); ++w)
        if (disc.is_boundary_vertex(w)) on_boundary[cut.wedge_vertex[w]] = 1;
    for (int v : required) CHECK(on_boundary[v]);
    // A cut edge is never a boundary edge.
    for (int e = 0; e < topology.num_edges(); ++e)
        if (cut.cut[e]) CHECK(topology.edge_triangles(e).size() == 2);
}

void check_disc(const fem::SurfaceMesh& mesh, const fem::Topology& topology, const std::vector<int>& required) {
    const fem::CutGraph cut = fem::make_cut_graph(mesh, topology, required);
    check_is_disc(topology, cut, required);
    // Pruned: a vertex with a single cut-or-boundary edge is a required one.
    std::vector<int> degree(mesh.num_vertices(), 0);
    for (int e = 0; e < topology.num_edges(); ++e)
        if (cut.cut[e] || topology.edge_triangles(e).size() == 1)
            ++degree[topology.edges()[e].v0], ++degree[topology.edges()[e].v1];
    std::vector<char> is_required(mesh.num_vertices(), 0);
    for (int v : required) is_required[v] = 1;
    for (int v = 0; v < mesh.num_vertices(); ++v)
        if (degree[v] == 1) CHECK(is_required[v]);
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

TEST_CASE("a wedge limit splits strong cones' wide wedges by slits or rerouted cuts, and the disc stays a disc", "[fem][cut]") {
    // Corner angles as a layout would prescribe them: the input's, but at the required
    // vertices 2.6 times their mean (about 16 rad around each, two and a half turns, 2.7 rad
    // per corner at valence 6).
    for (const char* name : {"cow.off", "knot1.off", "elephant.off", "head.off", "pig.off"}) {
        INFO(name);
        const fem::SurfaceMesh mesh = cgal_mesh(name);
        const fem::Topology topology(mesh.triangles, mesh.num_vertices());
        const fem::MeshGeometry geometry(mesh, topology);
        std::vector<int> valence(mesh.num_vertices(), 0);
        for (int k = 0; k < 3 * mesh.num_triangles(); ++k) ++valence[mesh.triangles(k / 3, k % 3)];
        // Interior vertices of valence 6 or more (2.6 times the mean corner stays below π).
        std::vector<int> required;
        for (int v : spread(mesh.num_vertices(), 12))
            if (!topology.is_boundary_vertex(v) && valence[v] >= 6) required.push_back(v);
        std::vector<char> is_required(mesh.num_vertices(), 0);
        for (int v : required) is_required[v] = 1;
        fem::WedgeLimit limit;
        limit.max_angle = 2 * std::numbers::pi;
        limit.max_mean_corner_angle = 0.75 * std::numbers::pi;
        for (int t = 0; t < mesh.num_triangles(); ++t)
            for (int c = 0; c < 3; ++c) {
                const int v = mesh.triangles(t, c);
                limit.corner_angle.push_back(is_required[v] ? 2.6 * geometry.angle_sums()[v] / valence[v] : geometry.corner_angles()(t, c));
            }
        // Required vertices with a wedge wider than the limit (per_corner: a wedge of several
        // corners above the mean-corner limit).
        auto too_wide = [&](const fem::CutGraph& cut, bool per_corner) {
            std::vector<double> angle(cut.num_wedges(), 0.0);
            std::vector<int> corners(cut.num_wedges(), 0);
            for (int k = 0; k < 3 * mesh.num_triangles(); ++k) angle[cut.corner_wedge[k]] += limit.corner_angle[k], ++corners[cut.corner_wedge[k]];
            std::vector<char> wide(mesh.num_vertices(), 0);
            for (int w = 0; w < cut.num_wedges(); ++w) {
                const bool over = per_corner ? corners[w] > 1 && angle[w] > limit.max_mean_corner_angle * corners[w] : angle[w] > limit.max_angle;
                if (is_required[cut.wedge_vertex[w]] && over) wide[cut.wedge_vertex[w]] = 1;
            }
            return static_cast<int>(std::count(wide.begin(), wide.end(), 1));
        };
        const fem::CutGraph plain = fem::make_cut_graph(mesh, topology, required);
        const fem::CutGraph limited = fem::make_cut_graph(mesh, topology, required, &limit);
        check_is_disc(topology, limited, required);
        // Without the limit, every one of them has a wedge winding past a full turn.
        CHECK(too_wide(plain, false) == static_cast<int>(required.size()));
        CHECK(limited.num_cut_edges > plain.num_cut_edges);
        // With it, none on the closed meshes. With boundary loops, a vertex whose neighbours all
        // lie on the cut or the boundary may have no edge that can be cut without breaking the
        // limit elsewhere (pig, coarse between seven holes: 2 of its 8): at most a quarter.
        const int left = too_wide(limited, false);
        INFO(left << " of " << required.size() << " vertices keep a wedge wider than 2π");
        if (topology.is_closed())
            CHECK(left == 0);
        else
            CHECK(4 * left <= static_cast<int>(required.size()));
        // The mean-corner limit is met as far as edges can be cut: measured, cow 6 → 0 vertices
        // above it, knot1 10 → 1, elephant 8 → 0, head 9 → 0; pig, coarse between its seven
        // holes, 6 → 4.
        const int before = too_wide(plain, true), after = too_wide(limited, true);
        INFO(before << " vertices above the mean-corner limit without the limit, " << after << " with it");
        CHECK(before > 0);
        if (topology.is_closed())
            CHECK(2 * after <= before);
        else
            CHECK(after < before);
    }
}

TEST_CASE("cut graphs refuse what they cannot open", "[fem][cut]") {
    const fem::SurfaceMesh mesh = cgal_mesh("cow.off");
    const fem::Topology topology(mesh.triangles, mesh.num_vertices());
    CHECK_THROWS_AS(fem::make_cut_graph(mesh, topology, {mesh.num_vertices()}), std::invalid_argument);
    CHECK_THROWS_AS(fem::make_cut_graph(mesh, topology, {-1}), std::invalid_argument);
}
