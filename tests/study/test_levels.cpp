// Level hierarchies: Gmsh sizes give finer meshes, midpoint refinement quadruples the
// triangles, and projections put the new vertices on the exact surface.
#include <catch2/catch.hpp>

#include <cmath>

#include "fem/topology.hpp"
#include "io/gmsh_shapes.hpp"
#include "problems/study/level_hierarchy.hpp"

using namespace madcones;
using namespace madcones::problems::study;

namespace {

double mean_edge(const fem::SurfaceMesh& m) {
    const fem::Topology top(m.triangles, m.num_vertices());
    return fem::MeshGeometry(m, top).mean_edge_length();
}

void require_surface(const fem::SurfaceMesh& m, int chi, size_t loops) {
    const fem::Topology top(m.triangles, m.num_vertices());
    REQUIRE(top.is_manifold());
    CHECK(top.num_components() == 1);
    CHECK(top.inconsistently_oriented_edges().empty());
    CHECK(top.euler_characteristic() == chi);
    CHECK(top.boundary_loops().size() == loops);
}

}  // namespace

TEST_CASE("every study geometry meshes to a valid surface of the right topology", "[study]") {
    struct Expect {
        const char* name;
        int chi;
        size_t loops;
    };
    for (const Expect e : {Expect{"sphere", 2, 0}, Expect{"sphere-cap", 1, 1}, Expect{"bumpy-disc", 1, 1},
                           Expect{"torus", 0, 0}, Expect{"double-torus", -2, 0}}) {
        INFO(e.name);
        const StudyGeometry g = study_geometry(e.name);
        require_surface(g.generate(0.25), e.chi, e.loops);
    }
    CHECK_THROWS_WITH(study_geometry("klein-bottle"), Catch::Contains("known: sphere"));
}

TEST_CASE("Gmsh levels: decreasing target sizes give decreasing mean edge lengths", "[study]") {
    const auto levels = gmsh_levels(study_geometry("sphere-cap"), {0.4, 0.2, 0.1});
    REQUIRE(levels.size() == 3);
    for (size_t k = 1; k < levels.size(); ++k) {
        CHECK(mean_edge(levels[k].mesh) < 0.75 * mean_edge(levels[k - 1].mesh));
        CHECK(levels[k].mesh.num_vertices() > 3 * levels[k - 1].mesh.num_vertices());
        CHECK(levels[k].target_h == Approx(levels[k - 1].target_h / 2));
    }
    CHECK_THROWS_AS(gmsh_levels(study_geometry("torus"), {0.1, 0.2}), std::invalid_argument);
    CHECK_THROWS_AS(gmsh_levels(study_geometry("torus"), {0.2, -0.1}), std::invalid_argument);
}

TEST_CASE("the sphere cap lies on the unit sphere above its boundary circle", "[study]") {
    const auto m = io::generate_sphere_cap(1.0, 2 * M_PI / 3, 0.2);
    CHECK(m.positions.rowwise().norm().minCoeff() == Approx(1.0).epsilon(1e-9));
    CHECK(m.positions.rowwise().norm().maxCoeff() == Approx(1.0).epsilon(1e-9));
    CHECK(m.positions.col(2).minCoeff() == Approx(-0.5).epsilon(1e-9));
    CHECK(m.positions.col(2).maxCoeff() == Approx(1.0).epsilon(1e-3));
}

TEST_CASE("midpoint refinement: V grows about 4x per level, exact projection keeps points on the surface", "[study]") {
    const StudyGeometry g = study_geometry("sphere-cap");
    const auto levels = refined_levels(g.generate(0.3), 2, g.projection, 0.3);
    REQUIRE(levels.size() == 3);
    for (size_t k = 1; k < levels.size(); ++k) {
        const auto& c = levels[k - 1].mesh;
        const auto& f = levels[k].mesh;
        CHECK(f.num_triangles() == 4 * c.num_triangles());
        // V' = V + E, E ≈ 3V on a disc-like mesh: the ratio tends to 4 from below.
        const double ratio = double(f.num_vertices()) / c.num_vertices();
        CHECK(ratio > 3.6);
        CHECK(ratio < 4.0);
        CHECK(mean_edge(f) == Approx(mean_edge(c) / 2).epsilon(0.05));
        CHECK(levels[k].refinements == int(k));
        require_surface(f, 1, 1);
        // On the unit sphere (interior), and the boundary stays on the circle z = −½.
        CHECK(f.positions.rowwise().norm().minCoeff() == Approx(1.0).epsilon(1e-12));
        CHECK(f.positions.col(2).minCoeff() == Approx(-0.5).epsilon(1e-12));
    }
    // Without the projection new vertices lie inside the sphere (on the chords).
    const auto flat = refined_levels(g.generate(0.3), 1);
    CHECK(flat[1].mesh.positions.rowwise().norm().minCoeff() < 1.0 - 1e-4);
}

TEST_CASE("bumpy disc and torus projections map midpoints onto their surfaces", "[study]") {
    const StudyGeometry disc = study_geometry("bumpy-disc");
    const auto d = refined_levels(disc.generate(0.3), 1, disc.projection);
    const auto& m = d[1].mesh;
    double max_off = 0, max_r = 0;
    for (int v = 0; v < m.num_vertices(); ++v) {
        max_off = std::max(max_off, std::abs(m.positions(v, 2) - io::bump_height(
                                                                      {{0.35, 0.2, 0.35, 0.18},
                                                                       {-0.4, 0.25, -0.25, 0.15},
                                                                       {0.05, -0.45, 0.3, 0.2}},
                                                                      m.positions(v, 0), m.positions(v, 1))));
        max_r = std::max(max_r, std::hypot(m.positions(v, 0), m.positions(v, 1)));
    }
    CHECK(max_off < 1e-12);
    CHECK(max_r == Approx(1.0).epsilon(1e-12));
    CHECK(m.positions.col(2).maxCoeff() > 0.2);  // the bumps are there

    const StudyGeometry torus = study_geometry("torus");
    const auto t = refined_levels(torus.generate(0.3), 1, torus.projection);
    for (int v = 0; v < t[1].mesh.num_vertices(); v += 7) {
        const Eigen::Vector3d p = t[1].mesh.positions.row(v).transpose();
        CHECK(std::hypot(std::hypot(p.x(), p.y()) - 1.0, p.z()) == Approx(0.4).epsilon(1e-9));
    }
}
