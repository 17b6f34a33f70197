// Cone extraction, cluster merging, the merged-state energy and re-optimisation; cone files.
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <numbers>

#include "../fem/small_meshes.hpp"
#include "cgal_mesh.hpp"
#include "control/cholmod_backend.hpp"
#include "problems/cones/cone_file.hpp"
#include "problems/cones/cone_solver.hpp"
#include "problems/cones/variant_factory.hpp"

using namespace madcones;

TEST_CASE("edge-connected cones merge into one cone at the weighted discrete Fréchet mean", "[cones][extraction]") {
    auto m = test::load_unit_area(test::grid(6, 6));
    // A path of three cones 8-9-10 (row 1) with the middle one dominant, and an isolated one.
    fem::Vector mu = fem::Vector::Zero(m->mesh.num_vertices());
    mu[8] = 0.1;
    mu[9] = 1.0;
    mu[10] = 0.1;
    mu[40] = -0.5;
    const auto cones = problems::extract_cones(mu, 1e-12);
    REQUIRE(cones.size() == 4);
    // The grid's spacing is 1/6 on unit area: a radius of 1 keeps the path of three together.
    const auto clusters = problems::cluster_cones(cones, *m->geometry, 1.0);
    REQUIRE(clusters.size() == 2);
    CHECK(clusters[0].members == std::vector<int>{8, 9, 10});
    CHECK(clusters[0].merged.vertex == 9);
    CHECK(clusters[0].merged.angle == Approx(1.2));
    CHECK(clusters[1].merged.vertex == 40);
    CHECK(problems::absolute_angle(problems::merged_cones(clusters)) == Approx(1.7));
    CHECK(problems::signed_angle(problems::merged_cones(clusters)) == Approx(0.7));
    CHECK(clusters[0].radius == Approx(1.0 / 6));  // grid(6, 6) on unit area: spacing 1/6
    // Weighted mean follows the mass: make an end cone dominant.
    mu[10] = 3.0;
    const auto moved = problems::cluster_cones(problems::extract_cones(mu, 1e-12), *m->geometry, 1.0);
    CHECK(moved[0].merged.vertex == 10);
    // A cluster kept apart hands on its members as they are.
    auto apart = clusters;
    apart[0].merge = false;
    const auto cones_apart = problems::merged_cones(apart);
    REQUIRE(cones_apart.size() == 4);
    CHECK(cones_apart[1].vertex == 9);
    CHECK(cones_apart[1].angle == 1.0);
}

TEST_CASE("a wide group of cones is covered by clusters no wider than the radius", "[cones][extraction]") {
    auto m = test::load_unit_area(test::grid(8, 8));  // spacing 1/7 on unit area
    // Every vertex of the grid is a cone (a sphere-like optimum): one edge-connected group.
    fem::Vector mu = fem::Vector::Constant(m->mesh.num_vertices(), 0.1);
    mu[27] = 0.5;  // the heaviest cone is the first centre
    const double radius = 0.3;
    const auto clusters = problems::cluster_cones(problems::extract_cones(mu, 1e-12), *m->geometry, radius);
    CHECK(clusters.size() > 1);
    std::vector<int> seen;
    double sum = 0;
    for (const auto& c : clusters) {
        CHECK(c.radius <= 2 * radius);  // members within `radius` of the centre, the mean among them
        seen.insert(seen.end(), c.members.begin(), c.members.end());
        sum += c.merged.angle;
        if (std::find(c.members.begin(), c.members.end(), 27) != c.members.end()) CHECK(c.members.size() > 1);
    }
    std::sort(seen.begin(), seen.end());
    CHECK(std::adjacent_find(seen.begin(), seen.end()) == seen.end());  // a partition
    CHECK(seen.size() == static_cast<size_t>(m->mesh.num_vertices()));
    CHECK(sum == Approx(mu.sum()));
}

namespace {

problems::ConeResult solve_cgal(const std::string& name, problems::ConeSettings s = {}) {
    auto m = test::load_cgal(name);
    auto problem = problems::make_cone_problem("auto", *m->geometry, s);
    control::CholmodBackend backend;
    auto r = problems::solve_cones(*problem, backend);
    REQUIRE(r.solve.converged);
    REQUIRE(r.reoptimized);
    return r;
}

// What cone_merging.hpp promises for every result.
void check_merging_kept_the_optimum(const problems::ConeResult& r) {
    const problems::MergeOptions merge;
    CHECK(r.merged.energy <= r.raw.energy * (1 + merge.energy_tolerance) + merge.energy_floor);
    CHECK(r.reoptimized->energy <= r.merged.energy + 1e-12);
    if (problems::unusable_cones(r.raw.cones).empty()) CHECK(problems::unusable_cones(r.reoptimized->cones).empty());
    CHECK(problems::signed_angle(r.merged.cones) == Approx(problems::signed_angle(r.raw.cones)).margin(1e-9));
}

}  // namespace

TEST_CASE("merging keeps valid optima: the cube's eight corners and the sphere's cone at every vertex", "[cones][extraction]") {
    SECTION("cube.off: 8 mutually adjacent corner cones of π/2, energy 0, stay 8 cones") {
        const auto r = solve_cgal("cube.off");
        REQUIRE(r.raw.cones.size() == 8);
        CHECK(r.raw.energy < 1e-12);
        check_merging_kept_the_optimum(r);
        CHECK(r.reoptimized->cones.size() == 8);
        CHECK(r.reoptimized->energy < 1e-12);
    }
    SECTION("sphere.ply: the optimum is the curvature itself; no cone of 4π") {
        const auto r = solve_cgal("sphere.ply");
        CHECK(r.raw.cones.size() > 100);
        check_merging_kept_the_optimum(r);
        CHECK(r.reoptimized->energy < 1e-9);
        for (const auto& c : r.reoptimized->cones) CHECK(c.angle < std::numbers::pi);
    }
    SECTION("sphere.ply with one free cone: the optimum itself puts 4π there, merging changes nothing") {
        problems::ConeSettings s;
        s.free_cones = {0};
        const auto r = solve_cgal("sphere.ply", s);
        REQUIRE(problems::unusable_cones(r.raw.cones).size() == 1);
        check_merging_kept_the_optimum(r);
        const auto bad = problems::unusable_cones(r.reoptimized->cones);
        REQUIRE(bad.size() == 1);
        CHECK(bad[0].vertex == 0);
        CHECK(bad[0].angle == Approx(4 * std::numbers::pi));
    }
}

TEST_CASE("re-optimising never turns a usable cone into one with defect ≥ 2π", "[cones][extraction]") {
    // corner_tris_with_hole.off: the optimum's single cone is below 2π with the λ-shrinkage;
    // without it the best angle would be 6.42 > 2π, so the re-optimisation holds it below.
    const auto r = solve_cgal("corner_tris_with_hole.off");
    REQUIRE(r.raw.cones.size() == 1);
    CHECK(problems::unusable_cones(r.raw.cones).empty());
    check_merging_kept_the_optimum(r);
    REQUIRE(r.reoptimized->cones.size() == 1);
    CHECK(r.reoptimized->cones[0].angle == Approx(problems::kUsableAngleCap));
}

TEST_CASE("tight clusters of a genus-3 optimum still merge, a zero-cone torus optimum stays empty", "[cones][extraction]") {
    SECTION("elephant.off: 40 raw cones in 4 tight clusters become 4 cones") {
        const auto r = solve_cgal("elephant.off");
        REQUIRE(r.raw.cones.size() == 40);
        check_merging_kept_the_optimum(r);
        CHECK(r.reoptimized->cones.size() == 4);
        for (const auto& c : r.clusters) CHECK(c.merge);
        CHECK(problems::signed_angle(r.reoptimized->cones) == Approx(-8 * std::numbers::pi).margin(1e-9));
    }
    SECTION("knot1.off (genus 1): no cones, and the re-optimisation of the empty support succeeds") {
        const auto r = solve_cgal("knot1.off");
        CHECK(r.raw.cones.empty());
        CHECK(r.reoptimization_note.empty());
        CHECK(r.reoptimized->cones.empty());
        CHECK(r.reoptimized->energy == Approx(r.raw.energy).epsilon(1e-9));
    }
}


TEST_CASE("merging and re-optimisation on real meshes", "[cones][extraction]") {
    for (const char* name : {"cow.off", "elephant.off", "lion-head.off"}) {
        INFO(name);
        auto m = test::load_cgal(name);
        auto problem = problems::make_cone_problem("auto", *m->geometry, {});
        control::CholmodBackend backend;
        const auto r = problems::solve_cones(*problem, backend);
        REQUIRE(r.reoptimized);
        // Merging keeps the total angle; re-optimising on the support can only lower the
        // merged configuration's energy; Gauss–Bonnet holds for every configuration.
        double sum_raw = 0, sum_merged = 0;
        for (const auto& c : r.raw.cones) sum_raw += c.angle;
        for (const auto& c : r.merged.cones) sum_merged += c.angle;
        CHECK(sum_merged == Approx(sum_raw).margin(1e-12));
        CHECK(r.reoptimized->energy <= r.merged.energy + 1e-12);
        CHECK(r.reoptimized->cones.size() == r.merged.cones.size());
        if (m->topology->is_closed()) {
            double sum = 0;
            for (const auto& c : r.reoptimized->cones) sum += c.angle;
            CHECK(sum == Approx(2 * std::numbers::pi * m->topology->euler_characteristic()).margin(1e-9));
        }
        // The merged energy is the state of the merged cones: re-solving it by hand agrees.
        CHECK(r.merged.energy == Approx(r.merged.fields.energy));
    }
}

TEST_CASE("cone files state their index base and round-trip", "[cones][extraction]") {
    const std::vector<problems::Cone> cones = {{0, 1.25}, {17, -0.5}, {3, 1e-3}};
    const auto dir = std::filesystem::temp_directory_path();
    for (int base : {0, 1}) {
        const auto path = dir / ("madcones_test_cones_" + std::to_string(base) + ".txt");
        problems::write_cone_file(path, cones, {"mesh.off", "closed", 0.5, "raw"}, base);
        std::ifstream in(path);
        std::string text((std::istreambuf_iterator<char>(in)), {});
        CHECK(text.find("# index base " + std::to_string(base)) != std::string::npos);
        CHECK(text.find("mesh.off") != std::string::npos);
        const auto back = problems::read_cone_file(path, 1 - base);  // the header wins
        REQUIRE(back.size() == cones.size());
        for (size_t k = 0; k < cones.size(); ++k) {
            CHECK(back[k].vertex == cones[k].vertex);
            CHECK(back[k].angle == cones[k].angle);
        }
        std::filesystem::remove(path);
    }
}
