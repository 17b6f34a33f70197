// The reference values of conventions.md §4 (an independent implementation; unit area, lumped mass,
// λ = 0.5 unless stated, N = 10; boundary meshes with u = 0 on the boundary), to ≥ 8
// significant digits, with the certificate of every solve.
#include <numbers>

#include "cgal_mesh.hpp"
#include "control/backend_factory.hpp"
#include "control/cholmod_backend.hpp"
#include "problems/cones/cone_solver.hpp"
#include "problems/cones/variant_factory.hpp"

using namespace madcones;

TEST_CASE("conventions.md §4 reference objectives, energies, cone counts and total angles", "[cones][reference]") {
    struct Row {
        const char* mesh;
        double lambda, objective, energy;
        int cones;
        double total_over_pi;
    };
    const Row rows[] = {
        {"cow.off", 0.5, 8.1705759129, 1.8873906057, 9, 4.0},
        {"bull.off", 0.5, 8.5734870834, 2.2903017763, 9, 4.0},
        {"homer.off", 0.5, 6.7274339373, 0.4442486301, 18, 4.0},
        {"knot.off", 0.5, 0.1327113996, 0.1327113996, 0, 0.0},
        {"elephant.off", 0.5, 13.504052041, 0.9376814270, 40, 8.0},
        {"lion-head.off", 0.5, 1.8867302903, 1.2407172299, 2, 0.41126},
        {"mushroom.off", 0.1, 0.44115821123, 0.1160366693, 13, 1.03489},
    };
    // The default backend and the one-factorisation backend (K⁻¹ = L⁻¹ M L⁻¹) must both reproduce them.
    const std::string backend_name = GENERATE(std::string("cholmod"), std::string("lowrank"));
    for (const Row& row : rows) {
        INFO(row.mesh << ", backend " << backend_name);
        auto m = test::load_cgal(row.mesh);
        problems::ConeSettings s;
        s.lambda = row.lambda;
        auto problem = problems::make_cone_problem("auto", *m->geometry, s);
        auto backend = control::make_backend(backend_name);
        const auto r = problems::solve_cones(*problem, *backend);
        REQUIRE(r.solve.converged);
        CHECK(r.solve.backend == backend_name);
        CHECK(r.objective() == Approx(row.objective).epsilon(5e-9));
        CHECK(r.raw.energy == Approx(row.energy).epsilon(5e-9));
        CHECK(static_cast<int>(r.raw.cones.size()) == row.cones);
        CHECK(r.raw.absolute_angle / std::numbers::pi == Approx(row.total_over_pi).margin(5e-6));  // table has 5 decimals
        CHECK(r.solve.certificate.relative_gap() <= 1e-9);
        CHECK(r.solve.certificate.relative_gap() >= -1e-12);
        CHECK(r.solve.certificate.kkt_residual() <= 1e-10);
        // The independent implementation needed 30–49 linear solves.
        CHECK(r.solve.linear_solves <= 60);
        // Merging and re-optimising keep the optimum's energy (cone_merging.hpp's guarantee) and
        // never create a cone without a cone angle.
        const problems::MergeOptions merge;
        REQUIRE(r.reoptimized);
        CHECK(r.merged.energy <= r.raw.energy * (1 + merge.energy_tolerance) + merge.energy_floor);
        CHECK(r.reoptimized->energy <= r.merged.energy + 1e-12);
        CHECK(problems::unusable_cones(r.reoptimized->cones).empty());
    }
}

TEST_CASE("the naive L¹-function foil (Fig. 8) is never better than the measure norm", "[cones][foil]") {
    auto m = test::load_cgal("cow.off");
    problems::ConeSettings s;
    auto measure = problems::make_cone_problem("closed", *m->geometry, s);
    auto foil = problems::make_cone_problem("l1-foil", *m->geometry, s);
    control::CholmodBackend cholmod;
    const auto rm = problems::solve_cones(*measure, cholmod);
    // A control operator B ≠ I needs the unreduced backend; the reduced one says so.
    CHECK_THROWS_WITH(problems::solve_cones(*foil, cholmod), Catch::Contains("unreduced backend"));
    auto eigen = control::make_backend("eigen");
    const auto rf = problems::solve_cones(*foil, *eigen);
    INFO("foil objective " << rf.objective() << " gap " << rf.solve.certificate.gap << ", measure " << rm.objective());
    CHECK(rf.solve.converged);
    CHECK(std::abs(rf.solve.certificate.relative_gap()) <= 1e-6);  // Stage I only, γ = 1e-10
    // Σ_i |(Bq)_i| ≤ Σ_t |q_t|: the foil's optimum is feasible for the measure problem at no
    // higher cost, so the measure optimum is at most the foil's objective.
    CHECK(rm.objective() <= rf.objective() + 1e-6);
    // Curvature smeared over triangles: more vertices carry some of it than cones in the optimum.
    CHECK(rf.raw.cones.size() > rm.raw.cones.size());
    double sum = 0;
    for (const auto& c : rf.raw.cones) sum += c.angle;
    CHECK(sum == Approx(4 * std::numbers::pi).margin(1e-8));
}

TEST_CASE("adaptive schedule: a crawling γ is rejected and split, the optimum is the same", "[cones][schedule]") {
    // On anchor.off (a CAD part: sharp creases, many cones) the plain decade schedule makes the
    // line search crawl at some γ; the adaptive one (engine.md, "Adaptive schedule") rejects it
    // and solves its geometric midpoint first.
    auto m = test::load_cgal("anchor.off");
    auto problem = problems::make_cone_problem("auto", *m->geometry, {});
    auto backend = control::make_backend("cholmod");
    problems::ConeSolveOptions adaptive, plain;
    plain.solver.gamma_attempt_iterations = 0;
    // Every γ solved exactly in both, so that only the schedule differs (the inexact
    // continuation changes both paths; it has its own test).
    adaptive.solver.intermediate_tolerance = plain.solver.intermediate_tolerance = 0.0;
    const auto a = problems::solve_cones(*problem, *backend, adaptive);
    const auto p = problems::solve_cones(*problem, *backend, plain);
    INFO("adaptive: " << a.solve.linear_solves << " solves, " << a.solve.rejected_gammas << " rejected; plain: "
                      << p.solve.linear_solves << " solves");
    REQUIRE(a.solve.converged);
    CHECK(a.solve.rejected_gammas >= 1);
    CHECK(p.solve.rejected_gammas == 0);
    CHECK(a.solve.certificate.relative_gap() <= 1e-9);
    CHECK(a.solve.certificate.kkt_residual() <= 1e-10);
    REQUIRE(p.solve.converged);
    CHECK(a.objective() == Approx(p.objective()).epsilon(1e-9));
    CHECK(a.solve.linear_solves < p.solve.linear_solves);  // measured: 54 against 58
}

TEST_CASE("a cube: one cone of π/2 at each corner, zero distortion, post-processing intact", "[cones][reference]") {
    // The cones cancel the curvature exactly, so f − μ ≈ 0 everywhere: the merged-state solve
    // once measured the kernel balance relative to that and refused the optimum.
    auto m = test::load_cgal("cube-meshed.off");
    auto problem = problems::make_cone_problem("auto", *m->geometry, {});
    auto backend = control::make_backend("cholmod");
    const auto r = problems::solve_cones(*problem, *backend);
    REQUIRE(r.solve.converged);
    REQUIRE(r.raw.cones.size() == 8);
    for (const auto& c : r.raw.cones) CHECK(c.angle == Approx(std::numbers::pi / 2).epsilon(1e-9));
    CHECK(r.raw.energy < 1e-12);
    REQUIRE(r.reoptimized.has_value());
    CHECK(r.merged.cones.size() == 8);
    CHECK(r.reoptimized->energy < 1e-12);
}

TEST_CASE("inexact continuation: the same certified optimum with fewer linear solves", "[cones][schedule]") {
    // SolverOptions::intermediate_tolerance (engine.md, "Inexact continuation"): every γ but the
    // last stops once its residual is 1e-3 of the jump the next γ creates. Measured (lowrank):
    // cow 34 → 25, bull 34 → 24, homer 37 → 28, lion-head 30 → 24 solves.
    const std::string mesh = GENERATE(std::string("cow.off"), std::string("bull.off"), std::string("homer.off"),
                                      std::string("lion-head.off"));
    INFO(mesh);
    auto m = test::load_cgal(mesh);
    auto problem = problems::make_cone_problem("auto", *m->geometry, {});
    auto backend = control::make_backend("lowrank");
    problems::ConeSolveOptions inexact, exact;
    exact.solver.intermediate_tolerance = 0.0;
    REQUIRE(inexact.solver.intermediate_tolerance > 0.0);  // the default
    const auto a = problems::solve_cones(*problem, *backend, inexact);
    const auto e = problems::solve_cones(*problem, *backend, exact);
    INFO("inexact: " << a.solve.linear_solves << " solves, " << a.solve.inexact_gammas << " γ left early; exact: "
                     << e.solve.linear_solves);
    REQUIRE(a.solve.converged);
    REQUIRE(e.solve.converged);
    CHECK(a.solve.inexact_gammas >= 1);
    CHECK(e.solve.inexact_gammas == 0);
    CHECK(a.objective() == Approx(e.objective()).epsilon(1e-10));
    CHECK(a.raw.cones.size() == e.raw.cones.size());
    CHECK(a.solve.certificate.relative_gap() <= 1e-9);
    CHECK(a.solve.certificate.kkt_residual() <= 1e-10);
    CHECK(a.solve.linear_solves + 4 <= e.solve.linear_solves);
}
