// Cone extraction, cluster merging, the merged-state energy and re-optimisation; cone files.
#include <filesystem>
#include <fstream>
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
    const auto clusters = problems::cluster_cones(cones, *m->geometry);
    REQUIRE(clusters.size() == 2);
    CHECK(clusters[0].members == std::vector<int>{8, 9, 10});
    CHECK(clusters[0].merged.vertex == 9);
    CHECK(clusters[0].merged.angle == Approx(1.2));
    CHECK(clusters[1].merged.vertex == 40);
    CHECK(problems::total_angle(problems::merged_cones(clusters)) == Approx(1.7));
    // Weighted mean follows the mass: make an end cone dominant.
    mu[10] = 3.0;
    const auto moved = problems::cluster_cones(problems::extract_cones(mu, 1e-12), *m->geometry);
    CHECK(moved[0].merged.vertex == 10);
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
        CHECK(r.merged.cones.size() == r.clusters.size());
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
