// write_msh_with_views: the file re-opens in Gmsh with the same nodes and triangles and
// every view, by name, with the right per-vertex values; Gmsh is left clean.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include <gmsh.h>

#include "io/gmsh_session.hpp"
#include "io/msh_views.hpp"
#include "scratch_dir.hpp"

using namespace madcones;
using io::test::ScratchDir;

namespace {

fem::SurfaceMesh grid(int n) {
    fem::SurfaceMesh mesh;
    mesh.positions.resize(n * n, 3);
    mesh.triangles.resize(2 * (n - 1) * (n - 1), 3);
    for (int j = 0, t = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            mesh.positions.row(j * n + i) << i / 3.0, j / 7.0, std::sin(i + 0.1 * j);
            if (i + 1 < n && j + 1 < n) {
                mesh.triangles.row(t++) << j * n + i, j * n + i + 1, (j + 1) * n + i + 1;
                mesh.triangles.row(t++) << j * n + i, (j + 1) * n + i + 1, (j + 1) * n + i;
            }
        }
    return mesh;
}

struct Reopened {
    std::vector<std::size_t> node_tags;
    std::vector<double> coords;
    std::size_t triangles = 0;
    std::map<std::string, std::map<std::size_t, double>> views;  // name -> node (or element) tag -> value
    std::map<std::string, std::string> types;                     // name -> NodeData / ElementData
};

Reopened reopen(const std::filesystem::path& path) {
    Reopened r;
    io::GmshSession::get().run(path.string(), [&] {
        gmsh::open(path.string());
        std::vector<double> parametric;
        gmsh::model::mesh::getNodes(r.node_tags, r.coords, parametric);
        std::vector<std::size_t> element_tags, element_nodes;
        gmsh::model::mesh::getElementsByType(2, element_tags, element_nodes);
        r.triangles = element_tags.size();
        std::vector<int> tags;
        gmsh::view::getTags(tags);
        for (int tag : tags) {
            std::string name, type;
            gmsh::option::getString("View[" + std::to_string(gmsh::view::getIndex(tag)) + "].Name", name);
            std::vector<std::size_t> data_tags;
            std::vector<double> data;
            double time = 0;
            int components = 0;
            gmsh::view::getHomogeneousModelData(tag, 0, type, data_tags, data, time, components);
            REQUIRE((type == "NodeData" || type == "ElementData"));
            r.types[name] = type;
            REQUIRE(components == 1);
            REQUIRE(data.size() == data_tags.size());
            for (std::size_t i = 0; i < data.size(); ++i) r.views[name][data_tags[i]] = data[i];
        }
    });
    gmsh::clear();
    return r;
}

bool gmsh_is_clean() {
    std::vector<int> views;
    gmsh::view::getTags(views);
    gmsh::vectorpair entities;
    gmsh::model::getEntities(entities);
    return views.empty() && entities.empty();
}

std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("write_msh_with_views re-opens in Gmsh with mesh and views", "[msh]") {
    ScratchDir dir;
    const fem::SurfaceMesh mesh = grid(6);
    Eigen::VectorXd u(mesh.num_vertices()), phi(mesh.num_vertices());
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        u[v] = std::exp(0.1 * v) / 3.0;
        phi[v] = v % 2 ? -1e-300 * v : 1e300 / (v + 1);
    }
    const auto path = dir / "views.msh";
    io::write_msh_with_views(path, mesh, {{"u", u}, {"phi (cone measure)", phi}});
    CHECK(dir.files() == std::set<std::string>{"views.msh"});
    CHECK(gmsh_is_clean());

    const Reopened r = reopen(path);
    REQUIRE(r.node_tags.size() == static_cast<std::size_t>(mesh.num_vertices()));  // not duplicated
    CHECK(r.triangles == static_cast<std::size_t>(mesh.num_triangles()));
    for (std::size_t i = 0; i < r.node_tags.size(); ++i) {
        const auto v = static_cast<int>(r.node_tags[i]) - 1;
        for (int c = 0; c < 3; ++c) CHECK(r.coords[3 * i + c] == Approx(mesh.positions(v, c)).epsilon(1e-15));
    }
    REQUIRE(r.views.size() == 2);
    REQUIRE(r.views.count("u") == 1);
    REQUIRE(r.views.count("phi (cone measure)") == 1);
    for (const auto& [name, values] : r.views) {
        CAPTURE(name);
        const Eigen::VectorXd& expected = name == "u" ? u : phi;
        REQUIRE(values.size() == static_cast<std::size_t>(mesh.num_vertices()));
        for (const auto& [tag, value] : values) {
            REQUIRE(tag >= 1);
            REQUIRE(tag <= static_cast<std::size_t>(mesh.num_vertices()));
            // ASCII .msh: Gmsh prints 16 significant digits.
            CHECK(value == Approx(expected[static_cast<int>(tag) - 1]).epsilon(1e-15).margin(0));
        }
    }

    SECTION("a per-triangle view is ElementData on the triangles' tags") {
        Eigen::VectorXd area(mesh.num_triangles());
        for (int t = 0; t < mesh.num_triangles(); ++t) area[t] = 0.5 + t;
        io::write_msh_with_views(path, mesh, {{"u", u}, {"area", area, true}});
        const Reopened again = reopen(path);
        REQUIRE(again.types.at("area") == "ElementData");
        CHECK(again.types.at("u") == "NodeData");
        REQUIRE(again.views.at("area").size() == static_cast<std::size_t>(mesh.num_triangles()));
        for (const auto& [tag, value] : again.views.at("area")) CHECK(value == area[static_cast<int>(tag) - 1]);
        CHECK_THAT(message_of([&] { io::write_msh_with_views(path, mesh, {{"a", Eigen::VectorXd::Ones(4), true}}); }),
                   Catch::Contains("view 'a' has 4 values for 50 triangles"));
    }

    SECTION("no views: just the mesh") {
        io::write_msh_with_views(path, mesh, {});
        const Reopened again = reopen(path);
        CHECK(again.node_tags.size() == static_cast<std::size_t>(mesh.num_vertices()));
        CHECK(again.views.empty());
    }
}

TEST_CASE("write_msh_with_views rejects bad input and unwritable places", "[msh]") {
    ScratchDir dir;
    const fem::SurfaceMesh mesh = grid(3);
    const Eigen::VectorXd ok = Eigen::VectorXd::Ones(mesh.num_vertices());
    const auto path = dir / "bad.msh";
    CHECK_THAT(message_of([&] { io::write_msh_with_views(path, mesh, {{"u", Eigen::VectorXd::Ones(4)}}); }),
               Catch::Contains("bad.msh: view 'u' has 4 values for 9 vertices"));
    CHECK_THAT(message_of([&] { io::write_msh_with_views(path, mesh, {{"say \"hi\"", ok}}); }),
               Catch::Contains("quote"));
    CHECK_THAT(message_of([&] { io::write_msh_with_views(path, mesh, {{"", ok}}); }), Catch::Contains("no name"));
    CHECK_THAT(message_of([&] { io::write_msh_with_views(dir / "bad.vtk", mesh, {}); }), Catch::Contains(".msh"));
    fem::SurfaceMesh broken = mesh;
    broken.triangles(0, 1) = 9;
    CHECK_THAT(message_of([&] { io::write_msh_with_views(path, broken, {{"u", ok}}); }),
               Catch::Contains("refers to vertex 9 of 9"));
    CHECK(dir.files().empty());

    {
        std::ofstream(dir / "plain_file") << "x";
    }
    for (const auto& target : {dir / "no_such_dir" / "out.msh", dir / "plain_file" / "out.msh"}) {
        CAPTURE(target);
        const std::string message = message_of([&] { io::write_msh_with_views(target, mesh, {{"u", ok}}); });
        CHECK_THAT(message, Catch::StartsWith(target.string() + ": "));
        CHECK(dir.files() == std::set<std::string>{"plain_file"});
        CHECK(gmsh_is_clean());
    }
    // Gmsh still works after the failures.
    io::write_msh_with_views(dir / "after.msh", mesh, {{"u", ok}});
    CHECK(reopen(dir / "after.msh").views.at("u").size() == 9);
}
