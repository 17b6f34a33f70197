// write_mesh -> read_mesh gives the same mesh; formats that store the same data read the
// same; text formats keep full double precision.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "corpus.hpp"
#include "io/gmsh_shapes.hpp"
#include "io/read_mesh.hpp"
#include "io/write_mesh.hpp"

using namespace madcones;
using namespace madcones::io;
using namespace madcones::io::test;

namespace {

// A sphere mesh: irrational-looking coordinates that no decimal or float format would
// reproduce by accident.
const fem::SurfaceMesh& sphere() {
    static const fem::SurfaceMesh mesh = generate_sphere(1.0, 0.35);
    return mesh;
}

// The same mesh with every coordinate rounded to float, so formats storing floats hold it
// exactly.
fem::SurfaceMesh float_sphere() {
    fem::SurfaceMesh mesh = sphere();
    for (int i = 0; i < mesh.positions.size(); ++i) mesh.positions.data()[i] = static_cast<float>(mesh.positions.data()[i]);
    return mesh;
}

fem::SurfaceMesh read_quietly(const std::filesystem::path& path) {
    MeshReadReport report;
    auto mesh = read_mesh(path, &report);
    INFO(path.filename().string());
    CHECK(report.warnings.empty());
    return mesh;
}

}  // namespace

TEST_CASE("write then read gives back the identical mesh (obj, off, msh)", "[io]") {
    TempDir dir;
    for (const char* ext : {".obj", ".off", ".msh", ".OBJ"}) {
        const auto path = dir / (std::string("sphere") + ext);
        write_mesh(sphere(), path);
        const auto back = read_quietly(path);
        INFO(ext);
        CHECK(back.positions == sphere().positions);  // bit-exact
        CHECK(back.triangles == sphere().triangles);
    }
}

TEST_CASE("ply round trip is exact up to OpenMesh's single-precision positions", "[io]") {
    TempDir dir;
    write_mesh(sphere(), dir / "sphere.ply");
    const auto back = read_quietly(dir / "sphere.ply");
    CHECK(back.triangles == sphere().triangles);
    CHECK((back.positions - sphere().positions).cwiseAbs().maxCoeff() <= 1e-7);

    const auto exact = float_sphere();
    write_mesh(exact, dir / "float.ply");
    CHECK(read_quietly(dir / "float.ply").positions == exact.positions);
}

TEST_CASE("ascii and binary PLY, and ascii and binary STL, read the same", "[io]") {
    TempDir dir;
    const auto mesh = float_sphere();
    const Soup soup = to_soup(mesh);
    for (Format f : {Format::ply_ascii, Format::ply_binary, Format::stl_ascii, Format::stl_binary}) {
        const std::string name = stem_of(f) + extension_of(f);
        write_bytes(dir / name, encode(soup, f));
    }
    const auto ply_a = read_quietly(dir / "PLY_ascii.ply");
    const auto ply_b = read_quietly(dir / "PLY_binary.ply");
    CHECK(ply_a.positions == ply_b.positions);
    CHECK(ply_a.triangles == ply_b.triangles);
    CHECK(ply_a.positions == mesh.positions);
    CHECK(ply_a.triangles == mesh.triangles);

    // STL stores corner positions per facet; OpenMesh merges equal ones, in its own order.
    const auto stl_a = read_quietly(dir / "STL_ascii.stl");
    const auto stl_b = read_quietly(dir / "STL_binary.stl");
    CHECK(stl_a.num_vertices() == mesh.num_vertices());
    CHECK(stl_b.num_vertices() == mesh.num_vertices());
    CHECK(canonical_triangles(stl_a) == canonical_triangles(stl_b));
    CHECK(canonical_triangles(stl_a) == canonical_triangles(mesh));
}

TEST_CASE("text formats read coordinates in full double precision", "[io]") {
    TempDir dir;
    const double x = 0.12345678901234567;  // not representable as a float
    write_bytes(dir / "precise.off", "OFF\n3 1 0\n0.12345678901234567 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    write_bytes(dir / "precise.obj", "v 0.12345678901234567 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    CHECK(read_quietly(dir / "precise.off").positions(0, 0) == x);
    CHECK(read_quietly(dir / "precise.obj").positions(0, 0) == x);
}

TEST_CASE("OBJ polygons, negative indices and attribute lines", "[io]") {
    TempDir dir;
    write_bytes(dir / "quad.obj",
                "# a square as one quad\nmtllib none.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
                "g square\nusemtl x\nf -4/1/1 -3/1/1 -2//1 -1\n");
    const auto mesh = read_quietly(dir / "quad.obj");
    CHECK(mesh.num_vertices() == 4);
    CHECK(mesh.num_triangles() == 2);
    write_bytes(dir / "commented.off", "# comment first\nCOFF # colours follow\n3 1 0\n\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n3 0 1 2 1 1 1\n");
    CHECK(read_quietly(dir / "commented.off").num_triangles() == 1);
}

TEST_CASE("write_mesh refuses unknown formats and never leaves partial files", "[io]") {
    TempDir dir;
    CHECK_THROWS_AS(write_mesh(sphere(), dir / "sphere.txt"), MeshOutputError);
    CHECK_THROWS_WITH(write_mesh(sphere(), dir / "sphere.stl"), Catch::Contains("supported: .obj .off .ply .msh"));
    CHECK_THROWS_AS(write_mesh(sphere(), dir / "no-such-dir" / "sphere.off"), MeshOutputError);
    CHECK_THROWS_AS(write_mesh(sphere(), dir / "no-such-dir" / "sphere.msh"), MeshOutputError);
    fem::SurfaceMesh broken = sphere();
    broken.triangles(0, 0) = broken.num_vertices();
    CHECK_THROWS_AS(write_mesh(broken, dir / "broken.off"), MeshOutputError);

    // Overwriting replaces the file; no temporary is left behind.
    write_mesh(sphere(), dir / "out.off");
    write_mesh(generate_disk(1.0, 0.5), dir / "out.off");
    CHECK(read_quietly(dir / "out.off").num_triangles() == generate_disk(1.0, 0.5).num_triangles());
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
        ++files;
        CHECK(entry.path().filename() == "out.off");
    }
    CHECK(files == 1);
}
