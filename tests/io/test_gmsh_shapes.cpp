// Generated analytic surfaces are valid, correctly oriented, and have the topology of the
// shape they claim to be.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "fem/topology.hpp"
#include "io/gmsh_shapes.hpp"

using namespace madcones;
using namespace madcones::io;

namespace {

struct Measures {
    double area = 0;
    double volume = 0;        // signed, by the divergence theorem (closed surfaces)
    double normal_z = 0;      // summed area vector z component (flat surfaces)
    double max_abs_z = 0;
};

Measures measure(const fem::SurfaceMesh& m) {
    Measures r;
    for (int t = 0; t < m.num_triangles(); ++t) {
        const Eigen::Vector3d a = m.positions.row(m.triangles(t, 0)).transpose();
        const Eigen::Vector3d b = m.positions.row(m.triangles(t, 1)).transpose();
        const Eigen::Vector3d c = m.positions.row(m.triangles(t, 2)).transpose();
        const Eigen::Vector3d n = (b - a).cross(c - a);
        r.area += 0.5 * n.norm();
        r.volume += a.dot(b.cross(c)) / 6;
        r.normal_z += 0.5 * n.z();
    }
    r.max_abs_z = m.positions.col(2).cwiseAbs().maxCoeff();
    return r;
}

void require_topology(const fem::SurfaceMesh& m, int chi, int loops) {
    const fem::Topology topo(m.triangles, m.num_vertices());
    CHECK(topo.is_manifold());
    CHECK(topo.num_components() == 1);
    CHECK(topo.unreferenced_vertices().empty());
    CHECK(topo.inconsistently_oriented_edges().empty());
    CHECK(topo.euler_characteristic() == chi);
    CHECK(static_cast<int>(topo.boundary_loops().size()) == loops);
}

}  // namespace

TEST_CASE("Gmsh sphere: closed, chi = 2, outward", "[io][gmsh]") {
    const auto m = generate_sphere(2.0, 0.3);
    require_topology(m, 2, 0);
    const auto r = measure(m);
    CHECK(r.volume == Approx(4.0 / 3 * std::numbers::pi * 8).epsilon(0.05));
    CHECK(r.area == Approx(4 * std::numbers::pi * 4).epsilon(0.05));
    CHECK(m.positions.rowwise().norm().minCoeff() == Approx(2.0).epsilon(1e-9));
}

TEST_CASE("Gmsh torus: closed, chi = 0, outward", "[io][gmsh]") {
    const auto m = generate_torus(1.0, 0.4, 0.15);
    require_topology(m, 0, 0);
    const auto r = measure(m);
    CHECK(r.volume == Approx(2 * std::numbers::pi * std::numbers::pi * 1.0 * 0.16).epsilon(0.05));
}

TEST_CASE("Gmsh disk and rectangle: flat, chi = 1, +z normal", "[io][gmsh]") {
    const auto disk = generate_disk(1.0, 0.2);
    require_topology(disk, 1, 1);
    const auto d = measure(disk);
    CHECK(d.max_abs_z == 0.0);
    CHECK(d.normal_z == Approx(d.area));
    CHECK(d.area == Approx(std::numbers::pi).epsilon(0.02));

    const auto rect = generate_rectangle(2.0, 1.0, 0.1);
    require_topology(rect, 1, 1);
    const auto r = measure(rect);
    CHECK(r.max_abs_z == 0.0);
    CHECK(r.normal_z == Approx(2.0));
    CHECK(r.area == Approx(2.0));
    CHECK(rect.positions.col(0).minCoeff() == Approx(-1.0));
    CHECK(rect.positions.col(1).maxCoeff() == Approx(0.5));
}

TEST_CASE("Gmsh meshes are reproducible and refine with h", "[io][gmsh]") {
    const auto a = generate_sphere(1.0, 0.2);
    const auto b = generate_sphere(1.0, 0.2);
    CHECK(a.positions == b.positions);
    CHECK(a.triangles == b.triangles);
    CHECK(generate_sphere(1.0, 0.1).num_triangles() > 3 * a.num_triangles());
}

TEST_CASE("Gmsh shapes reject bad arguments", "[io][gmsh]") {
    CHECK_THROWS_AS(generate_sphere(-1.0, 0.1), std::invalid_argument);
    CHECK_THROWS_AS(generate_disk(1.0, 0.0), std::invalid_argument);
    CHECK_THROWS_AS(generate_rectangle(1.0, 1.0, 2.0), std::invalid_argument);
    CHECK_THROWS_AS(generate_torus(0.5, 1.0, 0.1), std::invalid_argument);
}
