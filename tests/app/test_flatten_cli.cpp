// The flattening the apps write (doc/flattening.md): madcones' PREFIX.uv.obj and
// madcones-flatten, the OBJ contract (read back by OpenMesh), the same layout from both
// apps, and madcones-flatten's bad input.
#include <catch2/catch.hpp>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../run_command.hpp"
#include "json_number.hpp"
#include "plain_off.hpp"

namespace fs = std::filesystem;

namespace {

using Run = madcones::test::CommandRun;
Run madcones_run(const std::string& args) { return madcones::test::run_command(MADCONES_APP, args); }
Run flatten_run(const std::string& args) { return madcones::test::run_command(MADCONES_FLATTEN, args); }
std::string mesh(const char* name) { return std::string(MADCONES_CGAL_MESHES) + "/" + name; }
using madcones::test::json_number;

// The OBJ as lines: v, vt, f (vertex and vt index per corner, 0-based), l.
struct UvObj {
    std::vector<std::array<double, 3>> v;
    std::vector<std::array<double, 2>> vt;
    std::vector<std::array<int, 3>> fv, ft;
    std::vector<std::array<int, 2>> seams;
};

UvObj read_uv_obj(const std::string& path) {
    std::ifstream in(path);
    REQUIRE(in);
    UvObj o;
    for (std::string line; std::getline(in, line);) {
        std::istringstream ls(line);
        std::string tag;
        ls >> tag;
        if (tag == "v") {
            std::array<double, 3> p{};
            ls >> p[0] >> p[1] >> p[2];
            o.v.push_back(p);
        } else if (tag == "vt") {
            std::array<double, 2> p{};
            ls >> p[0] >> p[1];
            o.vt.push_back(p);
        } else if (tag == "f") {
            std::array<int, 3> a{}, b{};
            for (int k = 0; k < 3; ++k) {
                char slash = 0;
                ls >> a[k] >> slash >> b[k];
                REQUIRE(slash == '/');
                --a[k];
                --b[k];
            }
            o.fv.push_back(a);
            o.ft.push_back(b);
        } else if (tag == "l") {
            std::array<int, 2> s{};
            ls >> s[0] >> s[1];
            o.seams.push_back({s[0] - 1, s[1] - 1});
        }
        REQUIRE(!ls.fail());
    }
    return o;
}

double uv_diameter(const UvObj& o) {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (const auto& p : o.vt)
        for (int d = 0; d < 2; ++d) lo[d] = std::min(lo[d], p[d]), hi[d] = std::max(hi[d], p[d]);
    return std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
}

bool no_files(const fs::path& dir) { return fs::is_empty(dir); }

}  // namespace

TEST_CASE("madcones --output writes the flattening as an OBJ that OpenMesh reads back with the input's faces", "[app][flattening]") {
    const fs::path dir = madcones::test::fresh_directory("madcones_flatten_obj");
    for (const char* name : {"lion-head.off", "knot1.off"}) {
        INFO(name);
        const std::string prefix = (dir / name).string();
        const Run r = madcones_run(mesh(name) + " --output " + prefix + " --no-pictures --json -q");
        INFO(r.err);
        REQUIRE(r.status == 0);
        const auto input = madcones::test::read_plain_off(mesh(name));
        const UvObj obj = read_uv_obj(prefix + ".uv.obj");
        // Our own reading: the contract line by line.
        REQUIRE(obj.v.size() == input.vertices.size());
        for (size_t i = 0; i < obj.v.size(); ++i) CHECK(obj.v[i] == input.vertices[i]);  // exact: shortest round-trip text
        REQUIRE(obj.fv.size() == input.faces.size());
        for (size_t t = 0; t < obj.fv.size(); ++t) CHECK(obj.fv[t] == input.faces[t]);
        CHECK(static_cast<double>(obj.vt.size()) == json_number(r.out, "uv_vertices"));
        CHECK(static_cast<double>(obj.seams.size()) == json_number(r.out, "uv_seam_edges"));
        CHECK(r.out.find("\"uv_valid\": true") != std::string::npos);
        CHECK(json_number(r.out, "uv_flipped") == 0);
        // A vt belongs to one vertex; a vertex has more than one vt only on a seam.
        std::vector<int> owner(obj.vt.size(), -1);
        for (size_t t = 0; t < obj.fv.size(); ++t)
            for (int k = 0; k < 3; ++k) {
                int& o = owner[obj.ft[t][k]];
                CHECK((o == -1 || o == obj.fv[t][k]));
                o = obj.fv[t][k];
            }
        std::vector<char> on_seam(obj.v.size(), 0);
        for (const auto& s : obj.seams) on_seam[s[0]] = on_seam[s[1]] = 1;
        std::vector<int> uv_count(obj.v.size(), 0);
        for (int o : owner) {
            REQUIRE(o >= 0);  // every vt is used
            ++uv_count[o];
        }
        for (size_t v = 0; v < obj.v.size(); ++v)
            if (!on_seam[v]) CHECK(uv_count[v] == 1);
        // The UV area is the unit-area mesh's.
        double area = 0;
        for (const auto& t : obj.ft) {
            const auto &a = obj.vt[t[0]], &b = obj.vt[t[1]], &c = obj.vt[t[2]];
            area += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
        }
        CHECK(area == Approx(1.0).epsilon(1e-9));

        // OpenMesh, with texture coordinates per halfedge, reads the same faces.
        using Mesh = OpenMesh::TriMesh_ArrayKernelT<>;
        Mesh m;
        m.request_halfedge_texcoords2D();
        OpenMesh::IO::Options opt = OpenMesh::IO::Options::FaceTexCoord;
        REQUIRE(OpenMesh::IO::read_mesh(m, prefix + ".uv.obj", opt));
        CHECK(opt.check(OpenMesh::IO::Options::FaceTexCoord));
        REQUIRE(m.n_vertices() == input.vertices.size());
        REQUIRE(m.n_faces() == input.faces.size());
        size_t t = 0;
        for (auto f : m.faces()) {
            std::array<int, 3> ids{};
            std::array<std::array<float, 2>, 3> uv{};
            int k = 0;
            for (auto h : m.fh_range(f)) {
                ids[k] = m.to_vertex_handle(h).idx();
                const auto tc = m.texcoord2D(h);
                uv[k] = {tc[0], tc[1]};
                ++k;
            }
            // Same cyclic order as the input's face, and the texture coordinate of each corner.
            int shift = 0;
            while (shift < 3 && ids[shift] != input.faces[t][0]) ++shift;
            REQUIRE(shift < 3);
            for (int c = 0; c < 3; ++c) {
                CHECK(ids[(shift + c) % 3] == input.faces[t][c]);
                const auto& expected = obj.vt[obj.ft[t][c]];
                CHECK(uv[(shift + c) % 3][0] == Approx(expected[0]).margin(1e-6));
                CHECK(uv[(shift + c) % 3][1] == Approx(expected[1]).margin(1e-6));
            }
            ++t;
        }
    }
}

TEST_CASE("an invalid flattening is reported, written, and leaves stdout one JSON document", "[app][flattening]") {
    // pig.off (no cones, isometric boundary): obtuse boundary triangles fold the layout, no
    // repair can move their corners, and the exact discrete conformal metric degenerates (a
    // failing Cholesky on the way would be announced by CHOLMOD on stdout if it were let).
    const fs::path dir = madcones::test::fresh_directory("madcones_flatten_invalid");
    const std::string prefix = (dir / "pig").string();
    const Run r = madcones_run(mesh("pig.off") + " --json -q --no-pictures --output " + prefix);
    REQUIRE(r.status == 0);
    CHECK(r.out.front() == '{');
    CHECK(r.out.find('\n') == r.out.size() - 1);  // one line: the document alone
    CHECK(r.out.find("\"uv_valid\": false") != std::string::npos);
    CHECK(json_number(r.out, "uv_flipped") > 0);
    CHECK(r.err.find("the flattening is not valid") != std::string::npos);
    CHECK(fs::exists(prefix + ".uv.obj"));
}

TEST_CASE("madcones-flatten gives madcones' own layout from its cone file", "[app][flattening]") {
    const fs::path dir = madcones::test::fresh_directory("madcones_flatten_same");
    for (const char* name : {"cow.off", "lion-head.off", "eight.off"}) {
        INFO(name);
        const std::string a = (dir / name).string() + ".a", b = (dir / name).string() + ".b";
        REQUIRE(madcones_run(mesh(name) + " --output " + a + " --no-pictures -q").status == 0);
        const Run r = flatten_run(mesh(name) + " " + a + ".cones.txt --output " + b + " --no-pictures --json -q");
        INFO(r.err);
        REQUIRE(r.status == 0);
        const UvObj x = read_uv_obj(a + ".uv.obj"), y = read_uv_obj(b + ".uv.obj");
        REQUIRE(x.vt.size() == y.vt.size());
        CHECK(x.ft == y.ft);
        CHECK(x.seams == y.seams);
        // The cone file's angles (17 digits) and the solver's u (its own solve) agree closely,
        // not bit for bit.
        const double scale = uv_diameter(x);
        double worst = 0;
        for (size_t w = 0; w < x.vt.size(); ++w) worst = std::max(worst, std::hypot(x.vt[w][0] - y.vt[w][0], x.vt[w][1] - y.vt[w][1]));
        CHECK(worst <= 1e-6 * scale);
    }
}

TEST_CASE("madcones-flatten refuses bad input with one line and writes nothing", "[app][flattening]") {
    const fs::path dir = madcones::test::fresh_directory("madcones_flatten_bad");
    const fs::path out = dir / "out";
    fs::create_directories(out);
    auto write = [&](const char* file, const std::string& text) {
        std::ofstream(dir / file) << text;
        return (dir / file).string();
    };
    const std::string prefix = (out / "p").string();
    struct Case {
        std::string args, message;
        int status;
    };
    const auto ps = madcones::test::read_plain_off(mesh("bull.off"));  // bull reads without repairs
    const Case cases[] = {
        {mesh("cow.off") + " " + (dir / "missing.txt").string(), "missing.txt", 1},
        {mesh("cow.off") + " " + write("empty.txt", "") , "must sum to 2πχ", 1},
        {mesh("cow.off") + " " + write("range.txt", "999999 1.0\n"), "999999", 1},
        {mesh("cow.off") + " " + write("garbled.txt", "12 abc\n"), "line 1", 1},
        {mesh("cow.off") + " " + write("sum.txt", "0 3.0\n10 3.0\n"), "Gauss–Bonnet", 1},
        {mesh("lion-head.off") + " " + write("boundary.txt", "2 0.5\n"), "boundary vertex 2", 1},  // lion-head's first boundary vertex
        {(dir / "none.off").string() + " " + write("ok.txt", "0 1\n"), "none.off", 1},
        {mesh("cow.off") + " " + write("ok2.txt", "0 1\n") + " --bogus", "--bogus", 2},
        {mesh("cow.off") + " " + write("ok3.txt", "0 1\n") + " --output " + (out / "d").string() + "/", "directory", 2},
    };
    // Two components in one file: no cut makes one disc of it.
    {
        std::ofstream o(dir / "two.off");
        o.precision(17);
        o << "OFF\n" << 2 * ps.vertices.size() << ' ' << 2 * ps.faces.size() << " 0\n";
        for (int copy = 0; copy < 2; ++copy)
            for (const auto& v : ps.vertices) o << v[0] + 10 * copy << ' ' << v[1] << ' ' << v[2] << '\n';
        const int n = static_cast<int>(ps.vertices.size());
        for (int copy = 0; copy < 2; ++copy)
            for (const auto& f : ps.faces) o << "3 " << f[0] + copy * n << ' ' << f[1] + copy * n << ' ' << f[2] + copy * n << '\n';
    }
    const std::string two = (dir / "two.off").string() + " " + write("two.txt", "0 6.283185307179586\n10 6.283185307179586\n");
    for (const auto& c : cases) {
        INFO(c.args);
        const Run r = flatten_run(c.args + (c.args.find("--output") == std::string::npos ? " --output " + prefix : ""));
        INFO(r.err);
        CHECK(r.status == c.status);
        CHECK(r.err.find("madcones-flatten: error: ") != std::string::npos);
        CHECK(r.err.find(c.message) != std::string::npos);
        size_t errors = 0;
        for (size_t p = r.err.find("error:"); p != std::string::npos; p = r.err.find("error:", p + 1)) ++errors;
        CHECK(errors == 1);
        CHECK(no_files(out));
        fs::remove_all(out);  // one failure, one message
        fs::create_directories(out);
    }
    const Run r = flatten_run(two + " --output " + prefix);
    INFO(r.err);
    CHECK(r.status == 1);
    CHECK(r.err.find("component") != std::string::npos);
    CHECK(no_files(out));
    // --help and --version work, and say what the tool is.
    const Run help = flatten_run("--help");
    CHECK(help.status == 0);
    CHECK(help.out.find("madcones-flatten") != std::string::npos);
    const Run version = flatten_run("--version");
    CHECK(version.status == 0);
    CHECK(version.out.find("madcones-flatten") != std::string::npos);
}

TEST_CASE("a mesh of several components gets one chart per component side by side in one OBJ", "[app][flattening]") {
    // knot1 (a torus, no cones) and mushroom (a disc) in one file, the mushroom's vertices after the knot's.
    const auto knot = madcones::test::read_plain_off(mesh("knot1.off")), mush = madcones::test::read_plain_off(mesh("mushroom.off"));
    const fs::path dir = madcones::test::fresh_directory("madcones_flatten_components");
    {
        std::ofstream o(dir / "two.off");
        o.precision(17);
        o << "OFF\n" << knot.vertices.size() + mush.vertices.size() << ' ' << knot.faces.size() + mush.faces.size() << " 0\n";
        for (const auto& v : knot.vertices) o << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
        for (const auto& v : mush.vertices) o << v[0] + 10 << ' ' << v[1] << ' ' << v[2] << '\n';
        const size_t n = knot.vertices.size();
        for (const auto& f : knot.faces) o << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
        for (const auto& f : mush.faces) o << "3 " << f[0] + n << ' ' << f[1] + n << ' ' << f[2] + n << '\n';
    }
    const std::string prefix = (dir / "two").string();
    const Run r = madcones_run((dir / "two.off").string() + " --output " + prefix + " --no-pictures --json -q");
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("\"uv_valid\": true") != std::string::npos);
    const UvObj obj = read_uv_obj(prefix + ".uv.obj");
    REQUIRE(obj.fv.size() == knot.faces.size() + mush.faces.size());
    // The two charts' UV boxes do not overlap in x: the knot's left of the mushroom's.
    double knot_right = -1e300, mush_left = 1e300;
    for (size_t t = 0; t < obj.ft.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            const double x = obj.vt[obj.ft[t][k]][0];
            if (t < knot.faces.size()) knot_right = std::max(knot_right, x);
            else mush_left = std::min(mush_left, x);
        }
    CHECK(knot_right < mush_left);
    // The atlas has area 1, and each chart the share of its component in the mesh's area (the
    // same texel density on both).
    double area[2] = {0, 0}, surface[2] = {0, 0};
    for (size_t t = 0; t < obj.ft.size(); ++t) {
        const auto &a = obj.vt[obj.ft[t][0]], &b = obj.vt[obj.ft[t][1]], &c = obj.vt[obj.ft[t][2]];
        area[t < knot.faces.size() ? 0 : 1] += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
        const auto &p = obj.v[obj.fv[t][0]], &q = obj.v[obj.fv[t][1]], &w = obj.v[obj.fv[t][2]];
        const double e1[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, e2[3] = {w[0] - p[0], w[1] - p[1], w[2] - p[2]};
        const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        surface[t < knot.faces.size() ? 0 : 1] += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
    CHECK(area[0] + area[1] == Approx(1.0).epsilon(1e-9));
    CHECK(area[0] / area[1] == Approx(surface[0] / surface[1]).epsilon(1e-9));
}
