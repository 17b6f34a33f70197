// The Fig. 8 comparison (problems/study/regularizer_comparison.hpp) on a Gmsh cube at two
// independent tessellations: the measure norm puts the curvature on the 8 corners as isolated
// vertices, the same on both meshes; the naive L¹ function cannot carry a point mass and
// smears every corner over its triangles, a region that shrinks with the mesh width.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "problems/study/regularizer_comparison.hpp"

using namespace madcones;
using namespace madcones::problems::study;

namespace {

const RegularizerComparison& cube_comparison() {
    static const RegularizerComparison c = [] {
        const StudyGeometry g = study_geometry("cube");
        return run_regularizer_comparison(gmsh_levels(g, {0.2, 0.14}), StudySolverOptions{});
    }();
    return c;
}

}  // namespace

TEST_CASE("Fig. 8: the measure norm's cones are isolated vertices that agree across tessellations", "[study][fig8]") {
    const auto& c = cube_comparison();
    REQUIRE(c.runs.size() == 2);
    for (int t = 0; t < 2; ++t) {
        const RegularizerRun& m = c.runs[t][0];
        INFO("tessellation " << t << ": support " << m.support.support << ", clusters " << m.support.clusters);
        REQUIRE(m.record.converged);
        CHECK(m.record.relative_gap <= 1e-9);
        // Measured: 8 vertices, 8 clusters, all of Σ|μ| = 4π on them, energy ~1e-28.
        CHECK(m.support.support == 8);
        CHECK(m.support.clusters == 8);
        CHECK(m.support.max_cluster_radius == 0.0);  // every cluster is one vertex
        CHECK(top_fraction(m.support, 8) == Approx(1.0).margin(1e-12));
        CHECK(m.support.absolute_angle == Approx(4 * std::numbers::pi).epsilon(1e-10));
        for (const auto& cone : m.record.raw_cones) CHECK(cone.angle == Approx(std::numbers::pi / 2).epsilon(1e-8));
        CHECK(m.record.energy_raw <= 1e-12);
    }
    CHECK(c.runs[0][0].record.unit_mesh.num_vertices() != c.runs[1][0].record.unit_mesh.num_vertices());
    // Matched by nearest point: measured 0.05 h (the unit-area centring differs slightly).
    const RegularizerRun& fine = c.runs[1][0];
    REQUIRE(fine.raw_matches.size() == 8);
    std::vector<int> partners;
    for (size_t i = 0; i < fine.raw_matches.size(); ++i) {
        CHECK(fine.raw_matches[i].distance <= 0.5 * fine.record.h_mean);
        CHECK(std::abs(fine.angle_differences[i]) <= 1e-8);
        partners.push_back(fine.raw_matches[i].nearest);
    }
    std::sort(partners.begin(), partners.end());
    CHECK(std::unique(partners.begin(), partners.end()) == partners.end());  // one to one
}

TEST_CASE("Fig. 8: the L¹-function norm spreads the curvature over regions", "[study][fig8]") {
    const auto& c = cube_comparison();
    for (int t = 0; t < 2; ++t) {
        const RegularizerRun& m = c.runs[t][0];
        const RegularizerRun& l1 = c.runs[t][1];
        INFO("tessellation " << t << ": L¹ support " << l1.support.support << " against " << m.support.support
                             << ", top-8 share " << top_fraction(l1.support, 8) << ", energy " << l1.record.energy_raw);
        REQUIRE(l1.record.converged);
        CHECK(std::abs(l1.record.relative_gap) <= 1e-4);  // Stage I only (doc/regularizers.md)
        // Measured: 56 vertices (7 per corner) on both meshes, i.e. 7× the measure norm's 8.
        CHECK(l1.support.support >= 4 * m.support.support);
        // Still one region per corner, but a region: measured radius 1.1 h.
        CHECK(l1.support.clusters == 8);
        CHECK(l1.support.max_cluster_radius >= 0.5 * l1.record.h_mean);
        CHECK(l1.support.max_cluster_radius <= 3 * l1.record.h_mean);
        // The 8 largest entries carry a third (measured 0.333), not all of it.
        CHECK(top_fraction(l1.support, 8) <= 0.5);
        // It distorts where the measure norm does not, and never beats it (Σ|Bq| ≤ Σ|q|).
        CHECK(l1.record.energy_raw >= 1e-4);
        CHECK(l1.record.objective >= m.record.objective - 1e-6);
    }
    // The region is a few triangles at every mesh width, so its size and the energy follow the
    // tessellation: measured radius 0.085 vs 0.053 (unit-area units), energy 3.3e-3 vs 1.3e-3.
    const auto& coarse = c.runs[0][1].support;
    const auto& fine = c.runs[1][1].support;
    CHECK(fine.max_cluster_radius <= 0.8 * coarse.max_cluster_radius);
    CHECK(c.runs[1][1].record.energy_raw <= 0.7 * c.runs[0][1].record.energy_raw);
}

TEST_CASE("the regularizer comparison refuses open surfaces and a wrong number of meshes", "[study][fig8]") {
    const StudyGeometry cap = study_geometry("sphere-cap");
    CHECK_THROWS_WITH(run_regularizer_comparison(gmsh_levels(cap, {0.4, 0.3}), StudySolverOptions{}),
                      Catch::Contains("closed surface"));
    const StudyGeometry cube = study_geometry("cube");
    CHECK_THROWS_WITH(run_regularizer_comparison(gmsh_levels(cube, {0.4}), StudySolverOptions{}),
                      Catch::Contains("exactly two"));
}
