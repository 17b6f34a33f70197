// A corpus of broken inputs, generated here in every format that can express the defect,
// each of which must be rejected with a one-line MeshInputError that names the file and
// the specific problem.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "corpus.hpp"
#include "io/read_mesh.hpp"

using namespace madcones::io;
using namespace madcones::io::test;

namespace {

constexpr Format all_formats[] = {Format::off,        Format::obj,        Format::ply_ascii, Format::ply_binary,
                                  Format::stl_ascii,  Format::stl_binary, Format::msh};
constexpr Format indexed_formats[] = {Format::off, Format::obj, Format::ply_ascii, Format::ply_binary, Format::msh};

void require_error(const std::filesystem::path& path, const std::vector<std::string>& parts) {
    const std::string message = read_error(path);
    INFO("file: " << path.filename().string() << "\nmessage: " << message);
    REQUIRE_FALSE(message.empty());
    CHECK(message.find("unexpected exception") == std::string::npos);
    CHECK(message.find(path.filename().string()) != std::string::npos);
    CHECK(message.find('\n') == std::string::npos);
    for (const auto& part : parts) CHECK(message.find(part) != std::string::npos);
}

// Writes soup in each format and requires the error; `parts` may depend on the format.
template <class Formats, class Parts>
void require_error_in(const TempDir& dir, const std::string& stem, const Soup& soup, const Formats& formats, Parts parts) {
    for (Format f : formats) {
        const auto path = dir / (stem + "-" + stem_of(f) + extension_of(f));
        write_bytes(path, encode(soup, f));
        SECTION(stem + " " + name_of(f)) { require_error(path, parts(f)); }
    }
}

std::vector<std::string> same(const std::string& s, Format) { return {s}; }

Soup with_face(Soup s, std::vector<int> face) {
    s.faces.push_back(std::move(face));
    return s;
}

}  // namespace

TEST_CASE("non-manifold edge is named by its vertices and triangle count", "[io]") {
    TempDir dir;
    const Soup fin{{{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}};
    require_error_in(dir, "fin", fin, all_formats, [](Format f) -> std::vector<std::string> {
        const std::string pair = f == Format::obj ? "(1, 2)" : f == Format::msh ? "(7, 17)" : "(0, 1)";
        return {"non-manifold edge " + pair + " shared by 3 triangles"};
    });
}

TEST_CASE("non-manifold vertex is named", "[io]") {
    TempDir dir;
    const Soup bowtie{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}}};
    require_error_in(dir, "bowtie", bowtie, all_formats, [](Format f) -> std::vector<std::string> {
        return {std::string("non-manifold vertex: ") + (f == Format::obj ? "vertex 1" : f == Format::msh ? "node 7" : "vertex 0")};
    });
}

TEST_CASE("several connected components are counted", "[io]") {
    TempDir dir;
    const Soup two{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}}, {{0, 1, 2}, {3, 4, 5}}};
    require_error_in(dir, "two", two, all_formats, [](Format f) { return same("2 connected components", f); });
}

TEST_CASE("non-orientable surface (Moebius strip) is recognised", "[io]") {
    TempDir dir;
    Soup mobius;
    for (int i = 0; i < 5; ++i) {
        const double a = 2 * std::numbers::pi * i / 5;
        mobius.vertices.push_back({std::cos(a), std::sin(a), i % 2 ? 0.3 : -0.3});
        mobius.faces.push_back({i, (i + 1) % 5, (i + 2) % 5});
    }
    require_error_in(dir, "mobius", mobius, all_formats, [](Format f) { return same("non-orientable surface", f); });
}

TEST_CASE("zero-area triangle is named", "[io]") {
    TempDir dir;
    const Soup sliver{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0, 0}}, {{0, 4, 3}, {4, 2, 3}, {4, 1, 2}, {4, 0, 1}}};
    require_error_in(dir, "sliver", sliver, all_formats, [](Format f) -> std::vector<std::string> {
        return {"degenerate (zero-area) triangle", f == Format::obj ? "face on line" : f == Format::msh ? "element 4" : "face 3"};
    });
}

TEST_CASE("duplicate triangles are reported", "[io]") {
    TempDir dir;
    const Soup doubled = with_face(tetrahedron(), {0, 1, 2});
    require_error_in(dir, "doubled", doubled, all_formats, [](Format f) { return same("duplicate triangles", f); });
}

TEST_CASE("repeated vertex index in a face", "[io]") {
    TempDir dir;
    const Soup repeated = with_face(tetrahedron(), {0, 0, 1});
    // STL stores positions, so the repeat shows up as a corner position used twice.
    require_error_in(dir, "repeated", repeated, all_formats, [](Format f) -> std::vector<std::string> {
        if (f == Format::stl_ascii || f == Format::stl_binary) return {"repeated vertex: 1 of the file's 5 facets have two identical corners"};
        return {"repeated vertex index"};
    });
}

TEST_CASE("out-of-range face index", "[io]") {
    TempDir dir;
    const Soup dangling = with_face(tetrahedron(), {0, 1, 9});
    require_error_in(dir, "dangling", dangling, indexed_formats, [](Format f) -> std::vector<std::string> {
        if (f == Format::msh) return {"Gmsh: ", "node index 97"};
        return {"out of range", f == Format::obj ? "vertex 10" : "vertex 9"};
    });
}

TEST_CASE("NaN and infinite coordinates", "[io]") {
    TempDir dir;
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::infinity()}) {
        Soup s = tetrahedron();
        s.vertices[1][2] = bad;
        const std::string stem = std::isnan(bad) ? "nan" : "inf";
        const Format formats[] = {Format::off, Format::obj, Format::ply_binary, Format::stl_binary, Format::msh};
        require_error_in(dir, stem, s, formats, [](Format f) { return same("non-finite coordinate", f); });
    }
}

TEST_CASE("empty files and empty meshes", "[io]") {
    TempDir dir;
    for (const char* ext : {".off", ".obj", ".ply", ".stl", ".msh"}) {
        const auto path = dir / (std::string("empty") + ext);
        write_bytes(path, "");
        require_error(path, {"empty file"});
    }
    write_bytes(dir / "novertices.off", "OFF\n0 0 0\n");
    require_error(dir / "novertices.off", {"no vertices"});
    write_bytes(dir / "nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
    require_error(dir / "nofaces.off", {"no triangles"});
    write_bytes(dir / "comments.obj", "# only a comment\n");
    require_error(dir / "comments.obj", {"no vertices"});
    Soup points = tetrahedron();
    points.faces.clear();
    write_bytes(dir / "points.ply", encode(points, Format::ply_binary));
    require_error(dir / "points.ply", {"no triangles"});
}

TEST_CASE("truncated files", "[io]") {
    TempDir dir;
    const Soup t = tetrahedron();
    auto cut = [](std::string bytes, size_t drop) { return bytes.substr(0, bytes.size() - drop); };

    write_bytes(dir / "cut.off", cut(encode(t, Format::off), 8));  // last face line "3 1 2 3" gone
    require_error(dir / "cut.off", {"truncated file: the header declares 4 vertices and 4 faces", "after 4 vertices and 3 faces"});
    write_bytes(dir / "cutline.off", cut(encode(t, Format::off), 4));  // ... cut inside it
    require_error(dir / "cutline.off", {"line 10: face 3 declares 3 vertices but lists 1 (garbled or truncated file)"});
    write_bytes(dir / "cutheader.off", "OFF\n");
    require_error(dir / "cutheader.off", {"truncated file"});
    write_bytes(dir / "cut_binary.ply", cut(encode(t, Format::ply_binary), 7));
    require_error(dir / "cut_binary.ply", {"truncated"});
    write_bytes(dir / "cut_ascii.ply", cut(encode(t, Format::ply_ascii), 8));  // the last face line
    require_error(dir / "cut_ascii.ply", {"truncated or garbled ASCII PLY", "the file ends before face 3 (the header declares 4 face elements)"});
    write_bytes(dir / "cut_ascii2.ply", cut(encode(t, Format::ply_ascii), 30));
    require_error(dir / "cut_ascii2.ply", {"truncated or garbled ASCII PLY"});
    write_bytes(dir / "cut_binary.stl", cut(encode(t, Format::stl_binary), 20));
    require_error(dir / "cut_binary.stl", {"truncated or corrupt binary STL", "declares 4 triangles"});
    write_bytes(dir / "cut_ascii.stl", cut(encode(t, Format::stl_ascii), 30));
    require_error(dir / "cut_ascii.stl", {"truncated ASCII STL"});
    const std::string msh = encode(t, Format::msh);
    write_bytes(dir / "cut.msh", msh.substr(0, msh.find("$Elements") + 14));
    require_error(dir / "cut.msh", {"Gmsh: "});
}

TEST_CASE("damaged ASCII PLY is refused before OpenMesh reads it (it could hang there)", "[io]") {
    // The mutation fuzz of issue 17 hung OpenMesh's ASCII reader (about one run in four) on
    // files like these: a vertex line short of a value, a face list starting early, numbers
    // where indices belong. The structural check names the line instead.
    TempDir dir;
    const std::string good = encode(tetrahedron(), Format::ply_ascii);
    const auto body = good.find("end_header\n") + 11;
    struct Case {
        const char* name;
        std::string bytes;
        const char* message;
    };
    std::string short_vertex = good, early_face = good, fractional = good, extra = good, nan_value = good, huge = good;
    const auto first_line_end = good.find('\n', body);
    short_vertex.replace(body, first_line_end - body, "0.006940 -01");  // one value short
    early_face.insert(body + (first_line_end - body) + 1, "3 0 1 2\n");   // a face among the vertices
    const auto faces = good.find("\n3 ", body);
    fractional.replace(faces + 1, 2, "3 0.5 ");                             // an index that is not an integer
    extra.replace(faces + 1, 2, "4 ");                                       // the list claims 4 entries
    nan_value.replace(body, first_line_end - body, "0 0 nan");             // OpenMesh's stream fails on it
    huge.replace(body, first_line_end - body, "0 0 1e308");                // beyond single precision
    const Case cases[] = {
        {"short_vertex.ply", short_vertex, "vertex 0 has too few values for its properties"},
        {"early_face.ply", early_face, "has 4 values, more than its properties take"},
        {"fractional.ply", fractional, "is not a valid entry of vertex_indices"},
        {"extra.ply", extra, "the list vertex_indices declares 4 entries but the line holds 3 more values"},
        {"nan.ply", nan_value, "'nan' is not a valid z (a finite number within single precision is needed)"},
        {"huge.ply", huge, "'1e308' is not a valid z"},
    };
    for (const Case& c : cases) {
        INFO(c.name);
        write_bytes(dir / c.name, c.bytes);
        require_error(dir / c.name, {c.message, "line "});
    }
}

TEST_CASE("garbage bytes", "[io]") {
    TempDir dir;
    std::mt19937 random(12345);
    std::string garbage(4096, '\0');
    for (char& c : garbage) c = static_cast<char>(random());
    const std::vector<std::pair<const char*, std::string>> expected = {
        {".off", "not an OFF file"}, {".obj", "binary data"}, {".ply", "cannot parse the PLY file"},
        {".stl", "binary STL"},      {".msh", "not a Gmsh mesh file"}};
    for (const auto& [ext, part] : expected) {
        const auto path = dir / (std::string("garbage") + ext);
        write_bytes(path, garbage);
        SECTION(ext) { require_error(path, {part}); }
    }
    SECTION("text that is not OFF") {
        write_bytes(dir / "words.off", "hello world\n");
        require_error(dir / "words.off", {"not an OFF file", "'hello'"});
    }
    SECTION("garbled vertex line") {
        write_bytes(dir / "garbled.off", "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n");
        require_error(dir / "garbled.off", {"line 4", "vertex 1 needs three numeric coordinates"});
    }
    SECTION("garbled obj vertex") {
        write_bytes(dir / "garbled.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n");
        require_error(dir / "garbled.obj", {"line 2", "vertex needs three numeric coordinates"});
    }
}

TEST_CASE("file-system problems and unknown extensions", "[io]") {
    TempDir dir;
    require_error(dir / "missing.off", {"no such file"});
    std::filesystem::create_directory(dir / "folder.off");
    require_error(dir / "folder.off", {"is a directory"});
    write_bytes(dir / "mesh.txt", encode(tetrahedron(), Format::off));
    require_error(dir / "mesh.txt", {"unknown file extension '.txt'", "supported: .obj .off .ply .stl .msh"});
    write_bytes(dir / "mesh", encode(tetrahedron(), Format::off));
    require_error(dir / "mesh", {"no file extension"});
    // Extensions are case-insensitive.
    write_bytes(dir / "upper.OFF", encode(tetrahedron(), Format::off));
    CHECK(read_error(dir / "upper.OFF").empty());
}

TEST_CASE("malformed faces", "[io]") {
    TempDir dir;
    write_bytes(dir / "zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
    require_error(dir / "zero.obj", {"line 4", "vertex index 0"});
    write_bytes(dir / "edge.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
    require_error(dir / "edge.off", {"face 0 has 2 vertices (at least 3 are needed)"});
    write_bytes(dir / "edge.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n");
    require_error(dir / "edge.obj", {"line 4: face has 2 vertices (at least 3 are needed)"});
    write_bytes(dir / "short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n");
    require_error(dir / "short.off", {"declares 3 vertices but lists 2"});
    write_bytes(dir / "homogeneous.off", "4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n");
    require_error(dir / "homogeneous.off", {"unsupported OFF variant '4OFF'"});
    write_bytes(dir / "binary.off", "OFF BINARY\n");
    require_error(dir / "binary.off", {"binary OFF is not supported"});

    Soup quad = square();
    quad.faces = {{0, 1, 2, 3}};
    write_bytes(dir / "quad.msh", encode(quad, Format::msh));
    require_error(dir / "quad.msh", {"only 3-node triangles are supported"});
    Soup edge_face = tetrahedron();
    edge_face.faces.push_back({0, 1});
    write_bytes(dir / "edge.ply", encode(edge_face, Format::ply_binary));
    require_error(dir / "edge.ply", {"fewer than 3 vertices"});
}
