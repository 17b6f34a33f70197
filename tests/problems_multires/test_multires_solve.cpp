// The multiresolution solve (src/problems/cones/multires.hpp) is only a warm start: on the
// input mesh it reaches the same certified optimum as the direct solve, in fewer linear solves
// there. Timings are measured with the app and reported in doc/multires.md, not tested.
#include <catch2/catch.hpp>
#include <cmath>

#include "control/backend_factory.hpp"
#include "problems/cones/multires.hpp"
#include "problems/cones/variant_factory.hpp"
#include "problems_cones/cgal_mesh.hpp"

using namespace madcones;

namespace {

void check_same_optimum(const problems::ConeResult& direct, const problems::ConeResult& multi) {
    REQUIRE(direct.solve.converged);
    REQUIRE(multi.solve.converged);
    const double rel = std::abs(multi.objective() - direct.objective()) / std::abs(direct.objective());
    INFO("direct " << direct.objective() << ", multires " << multi.objective());
    CHECK(rel <= 1e-9);
    CHECK(multi.solve.certificate.gap <= 1e-9);
    CHECK(multi.solve.certificate.kkt_residual() <= 1e-9);
    CHECK(multi.raw.cones.size() == direct.raw.cones.size());
    CHECK(std::abs(multi.raw.absolute_angle - direct.raw.absolute_angle) <= 1e-8);
    CHECK(multi.variant == direct.variant);
}

void compare(const std::string& name, const std::string& expected_variant,
             problems::MultiresOptions::Strategy strategy = problems::MultiresOptions::Strategy::adaptive) {
    INFO(name);
    const auto mesh = test::load_cgal(name);
    const auto problem = problems::make_cone_problem("auto", *mesh->geometry, {});
    REQUIRE(problem->variant() == expected_variant);
    auto backend = control::make_backend("cholmod");
    problems::ConeSolveOptions opt;
    const problems::ConeResult direct = problems::solve_cones(*problem, *backend, opt);
    problems::MultiresOptions m;  // default: 4 levels, each with half the vertices
    m.strategy = strategy;
    problems::MultiresReport report;
    const problems::ConeResult multi = problems::solve_cones_multires(*problem, *backend, opt, m, &report);
    INFO(report.summary());
    check_same_optimum(direct, multi);
    CHECK(!report.fell_back);
    REQUIRE(report.levels.size() == 4);
    for (size_t l = 0; l + 1 < report.levels.size(); ++l) CHECK(report.levels[l].vertices < report.levels[l + 1].vertices);
    CHECK(report.levels.back().vertices == mesh->mesh.num_vertices());
    // The point of it: fewer (expensive) linear solves on the input mesh, failed attempts included.
    CHECK(report.levels.back().linear_solves <= direct.solve.linear_solves);
    CHECK(report.levels.back().linear_solves == multi.solve.linear_solves);
    if (strategy == problems::MultiresOptions::Strategy::safe) CHECK(report.path == "safe");
    else CHECK((report.path == "late" || report.path == "late → safe"));
    // The post-processing is solve_cones' own.
    REQUIRE(multi.reoptimized.has_value());
    REQUIRE(direct.reoptimized.has_value());
    CHECK(multi.merged.cones.size() == direct.merged.cones.size());
    CHECK(std::abs(multi.reoptimized->energy - direct.reoptimized->energy) <= 1e-8 * (1 + direct.reoptimized->energy));
}

}  // namespace

TEST_CASE("multires on a closed mesh: the direct optimum, fewer fine solves", "[multires][solve]") {
    SECTION("adaptive (bull's cones move between levels: the late hand-off fails, the safe path finishes)") {
        compare("bull.off", "closed");
    }
    SECTION("safe path only") { compare("bull.off", "closed", problems::MultiresOptions::Strategy::safe); }
}

TEST_CASE("multires on a disc (Dirichlet): the direct optimum, fewer fine solves", "[multires][solve]") {
    SECTION("adaptive (lion-head's two cones stay put: the late hand-off succeeds)") {
        compare("lion-head.off", "dirichlet");
    }
    SECTION("safe path only") { compare("lion-head.off", "dirichlet", problems::MultiresOptions::Strategy::safe); }
}

TEST_CASE("multires with one level is the direct solve", "[multires][solve]") {
    const auto mesh = test::load_cgal("cow.off");
    const auto problem = problems::make_cone_problem("auto", *mesh->geometry, {});
    auto backend = control::make_backend("cholmod");
    const problems::ConeResult direct = problems::solve_cones(*problem, *backend, {});
    problems::MultiresReport report;
    const problems::ConeResult multi = problems::solve_cones_multires(*problem, *backend, {}, 1, &report);
    REQUIRE(report.levels.size() == 1);
    CHECK(multi.solve.linear_solves == direct.solve.linear_solves);
    CHECK(multi.objective() == direct.objective());
}

TEST_CASE("multires carries per-vertex settings to the coarse levels", "[multires][solve]") {
    // Free cones, a no-cone region and varying weights on cow.off (closed, 2904 vertices).
    const auto mesh = test::load_cgal("cow.off");
    const int n = mesh->mesh.num_vertices();
    problems::ConeSettings s;
    s.free_cones = {0, 1000};
    s.no_cone.assign(n, 0);
    for (int v = 0; v < n; ++v)
        if (mesh->mesh.positions(v, 0) > 0.3) s.no_cone[v] = 1;
    s.cone_weight = fem::Vector::Ones(n);
    s.distortion_weight = fem::Vector::Ones(n);
    for (int v = 0; v < n; ++v) {
        s.cone_weight[v] = 1.0 + 0.5 * std::sin(10 * mesh->mesh.positions(v, 1));
        s.distortion_weight[v] = 1.0 + 0.5 * std::cos(7 * mesh->mesh.positions(v, 2));
    }
    s.free_cones.erase(std::remove_if(s.free_cones.begin(), s.free_cones.end(), [&](int v) { return s.no_cone[v]; }),
                       s.free_cones.end());
    const auto problem = problems::make_cone_problem("auto", *mesh->geometry, s);
    auto backend = control::make_backend("cholmod");
    const problems::ConeResult direct = problems::solve_cones(*problem, *backend, {});
    problems::MultiresOptions m;
    m.hierarchy.levels = 2;
    problems::MultiresReport report;
    const problems::ConeResult multi = problems::solve_cones_multires(*problem, *backend, {}, m, &report);
    INFO(report.summary());
    check_same_optimum(direct, multi);
    REQUIRE(report.levels.size() == 2);

    // The coarse level's settings: free cones on surviving (locked) vertices, masks and
    // weights from the nearest fine vertex.
    problems::HierarchyOptions ho;
    ho.levels = 2;
    ho.locked_vertices = s.free_cones;
    const problems::MeshHierarchy h = problems::build_mesh_hierarchy(mesh->mesh, ho);
    REQUIRE(h.num_levels() == 2);
    const problems::MeshLevel& coarse = *h.levels[0];
    const problems::ConeSettings cs = problems::coarsen_settings(s, coarse);
    REQUIRE(cs.free_cones.size() == s.free_cones.size());
    for (size_t k = 0; k < s.free_cones.size(); ++k) CHECK(coarse.nearest_finer[cs.free_cones[k]] == s.free_cones[k]);
    const int nc = coarse.mesh.num_vertices();
    REQUIRE(static_cast<int>(cs.no_cone.size()) == nc);
    REQUIRE(cs.cone_weight.size() == nc);
    for (int v = 0; v < nc; ++v) {
        const int f = coarse.nearest_finer[v];
        CHECK(cs.no_cone[v] == s.no_cone[f]);
        CHECK(cs.cone_weight[v] == s.cone_weight[f]);
        CHECK(cs.distortion_weight[v] == s.distortion_weight[f]);
    }
}

TEST_CASE("multires convenience entry point poses the variant on the mesh", "[multires][solve]") {
    const auto mesh = test::load_cgal("cow.off");
    auto backend = control::make_backend("cholmod");
    problems::MultiresReport report;
    const problems::ConeResult multi =
        problems::solve_cones_multires("closed", mesh->mesh, {}, *backend, {}, 2, &report);
    CHECK(multi.solve.converged);
    CHECK(std::abs(multi.objective() - 8.1705759129) < 1e-8);  // conventions.md §4
    CHECK(report.levels.size() == 2);
}
