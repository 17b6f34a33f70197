// Trivially repairable defects are repaired, never silently.
#include <catch2/catch.hpp>

#include <iostream>
#include <sstream>

#include "corpus.hpp"
#include "fem/topology.hpp"
#include "io/read_mesh.hpp"

using namespace madcones::io;
using namespace madcones::io::test;

namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

void require_valid_tetrahedron(const madcones::fem::SurfaceMesh& mesh) {
    REQUIRE(mesh.num_vertices() == 4);
    REQUIRE(mesh.num_triangles() == 4);
    const madcones::fem::Topology topo(mesh.triangles, mesh.num_vertices());
    CHECK(topo.is_manifold());
    CHECK(topo.is_closed());
    CHECK(topo.euler_characteristic() == 2);
    CHECK(topo.inconsistently_oriented_edges().empty());
}

}  // namespace

TEST_CASE("unreferenced vertices are removed with a warning", "[io]") {
    TempDir dir;
    Soup s = tetrahedron();
    s.vertices.insert(s.vertices.begin() + 2, {7, 7, 7});  // becomes vertex 2; shift faces
    for (auto& f : s.faces)
        for (int& v : f)
            if (v >= 2) ++v;
    s.vertices.push_back({8, 8, 8});
    for (Format f : {Format::off, Format::obj, Format::ply_binary}) {
        const auto path = dir / (std::string("unused") + extension_of(f));
        write_bytes(path, encode(s, f));
        MeshReadReport report;
        const auto mesh = read_mesh(path, &report);
        require_valid_tetrahedron(mesh);
        REQUIRE(report.warnings.size() == 1);
        INFO(report.warnings[0]);
        CHECK(contains(report.warnings[0], path.string() + ": removed 2 unreferenced vertices"));
        CHECK(contains(report.warnings[0], f == Format::obj ? "vertex 3, vertex 6" : "vertex 2, vertex 5"));
        // The remaining vertices keep their order and positions.
        CHECK(mesh.positions(2, 0) == 0.0);
        CHECK(mesh.positions(2, 1) == 1.0);
        // The numbering back to the file: file vertices 2 and 5 are gone, the others shift.
        CHECK(report.input_vertex == std::vector<int>{0, 1, 3, 4});
        CHECK(report.solved_vertex == std::vector<int>{0, 1, -1, 2, 3, -1});
        CHECK(report.renumbered());
    }
}

TEST_CASE("inconsistently oriented faces of an orientable surface are flipped with a warning", "[io]") {
    TempDir dir;
    Soup s = tetrahedron();
    std::swap(s.faces[2][1], s.faces[2][2]);  // face 2 now disagrees with its three neighbours
    for (Format f : {Format::off, Format::obj, Format::ply_ascii, Format::ply_binary, Format::msh}) {
        INFO(name_of(f));
        const auto path = dir / (std::string("flipped") + extension_of(f));
        write_bytes(path, encode(s, f));
        MeshReadReport report;
        const auto mesh = read_mesh(path, &report);
        require_valid_tetrahedron(mesh);
        REQUIRE(report.warnings.size() == 1);
        INFO(report.warnings[0]);
        CHECK(contains(report.warnings[0], path.string() + ": re-oriented 1 of 4 faces consistently"));
        // The majority orientation is kept: only face 2 is reversed; order and indices stay.
        const Soup expected = tetrahedron();
        for (int t = 0; t < 4; ++t)
            for (int c = 0; c < 3; ++c) CHECK(mesh.triangles(t, c) == expected.faces[t][c]);
        CHECK(report.input_vertex == std::vector<int>{0, 1, 2, 3});
    }
    // Two faces that disagree: the first one's orientation wins the tie.
    const Soup square_flipped{square().vertices, {{0, 1, 2}, {2, 0, 3}}};
    write_bytes(dir / "square.off", encode(square_flipped, Format::off));
    MeshReadReport report;
    const auto mesh = read_mesh(dir / "square.off", &report);
    REQUIRE(report.warnings.size() == 1);
    CHECK(contains(report.warnings[0], "re-oriented 1 of 2 faces"));
    CHECK(mesh.triangles(0, 1) == 1);
    CHECK(mesh.triangles(1, 0) == 2);
    CHECK(mesh.triangles(1, 1) == 3);
    CHECK(mesh.triangles(1, 2) == 0);
}

TEST_CASE("vertices at identical positions are merged with a warning", "[io]") {
    TempDir dir;
    Soup s = tetrahedron();
    s.vertices.push_back(s.vertices[3]);  // vertex 4 = copy of vertex 3
    s.faces[3] = {1, 2, 4};               // one face uses the copy: unmerged, the mesh is open
    for (Format f : {Format::off, Format::obj, Format::ply_ascii, Format::msh}) {
        const auto path = dir / (std::string("split") + extension_of(f));
        write_bytes(path, encode(s, f));
        MeshReadReport report;
        const auto mesh = read_mesh(path, &report);
        require_valid_tetrahedron(mesh);
        REQUIRE(report.warnings.size() == 1);
        INFO(report.warnings[0]);
        CHECK(contains(report.warnings[0], ": merged 1 vertex at the same position as another vertex"));
        // File vertex 4 became vertex 3, whose place in the file is 3 (the first of the two).
        CHECK(report.input_vertex == std::vector<int>{0, 1, 2, 3});
        CHECK(report.solved_vertex == std::vector<int>{0, 1, 2, 3, 3});
        CHECK(report.renumbered());
    }
}

TEST_CASE("a triangle soup (every face with its own vertices) is merged into one surface", "[io]") {
    TempDir dir;
    const Soup t = tetrahedron();
    Soup soup;
    for (const auto& f : t.faces) {
        std::vector<int> face;
        for (int v : f) {
            face.push_back(static_cast<int>(soup.vertices.size()));
            soup.vertices.push_back(t.vertices[v]);
        }
        soup.faces.push_back(face);
    }
    write_bytes(dir / "soup.obj", encode(soup, Format::obj));
    MeshReadReport report;
    require_valid_tetrahedron(read_mesh(dir / "soup.obj", &report));
    REQUIRE(report.warnings.size() == 1);
    CHECK(contains(report.warnings[0], "merged 8 vertices"));
}

TEST_CASE("merging is refused when it would create a defect", "[io]") {
    TempDir dir;
    // Two triangles touching at one point through distinct vertices: unmerged it is two
    // components, merged a non-manifold vertex -- the merged defect is the one reported.
    const Soup touching{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {3, 4, 5}}};
    write_bytes(dir / "touching.off", encode(touching, Format::off));
    const std::string message = read_error(dir / "touching.off");
    INFO(message);
    CHECK(contains(message, "non-manifold vertex"));
    CHECK(contains(message, "after merging 1 vertex at the same position"));

    // A wall around a unit square, cut open along one vertical seam whose bottom corners
    // coincide (vertices 0 and 4) but top corners do not. Unmerged it is a valid strip;
    // merged, the bottom corner would pinch the strip into a non-manifold vertex.
    Soup wall;
    const double bottom[5][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};
    for (auto& p : bottom) wall.vertices.push_back({p[0], p[1], 0});
    for (auto& p : bottom) wall.vertices.push_back({p[0], p[1], 1});
    wall.vertices[9] = {0, 0.2, 1};
    for (int i = 0; i < 4; ++i) {
        wall.faces.push_back({i, i + 1, 6 + i});
        wall.faces.push_back({i, 6 + i, 5 + i});
    }
    write_bytes(dir / "wall.off", encode(wall, Format::off));
    MeshReadReport report;
    const auto mesh = read_mesh(dir / "wall.off", &report);
    CHECK(mesh.num_vertices() == 10);
    REQUIRE(report.warnings.size() == 1);
    INFO(report.warnings[0]);
    CHECK(contains(report.warnings[0], "kept 1 vertex at the same position as another vertex (e.g. vertex 4 and vertex 0) unmerged"));
    CHECK(contains(report.warnings[0], "non-manifold vertex"));
}

TEST_CASE("without a report, repairs are printed to std::cerr", "[io]") {
    TempDir dir;
    Soup s = tetrahedron();
    s.vertices.push_back({8, 8, 8});
    write_bytes(dir / "extra.off", encode(s, Format::off));
    std::ostringstream captured;
    std::streambuf* saved = std::cerr.rdbuf(captured.rdbuf());
    const auto mesh = read_mesh(dir / "extra.off");
    std::cerr.rdbuf(saved);
    require_valid_tetrahedron(mesh);
    CHECK(contains(captured.str(), "warning: " + (dir / "extra.off").string() + ": removed 1 unreferenced vertex"));
}

TEST_CASE("a valid mesh reads without warnings or output", "[io]") {
    TempDir dir;
    for (Format f : {Format::off, Format::obj, Format::ply_ascii, Format::ply_binary, Format::stl_ascii, Format::stl_binary, Format::msh}) {
        const auto path = dir / ("tet-" + stem_of(f) + extension_of(f));
        write_bytes(path, encode(tetrahedron(), f));
        MeshReadReport report;
        INFO(name_of(f));
        require_valid_tetrahedron(read_mesh(path, &report));
        CHECK(report.warnings.empty());
    }
}
