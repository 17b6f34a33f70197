// The active-point solver (control/active_point.hpp) finds the semismooth Newton solver's
// certified optimum on every cone variant and §8 extension, with few solves.
#include <numbers>

#include "cgal_mesh.hpp"
#include "control/active_point.hpp"
#include "control/active_point_session.hpp"
#include "control/backend_factory.hpp"
#include "problems/cones/cone_solver.hpp"
#include "problems/cones/feature_size.hpp"
#include "problems/cones/variant_factory.hpp"

using namespace madcones;

namespace {

problems::ConeResult solve_with(const std::string& method, const problems::ConeProblem& problem) {
    problems::ConeSolveOptions o;
    o.method = method;
    auto backend = control::make_backend(control::resolve_backend("auto", problem.control_problem()));
    return problems::solve_cones(problem, *backend, o);
}

// Both solvers certify their answer; the objectives agree to 1e-9 relative.
void require_same_optimum(const problems::ConeProblem& problem) {
    const auto ssn = solve_with("ssn", problem), pdap = solve_with("pdap", problem);
    REQUIRE(ssn.solve.converged);
    REQUIRE(pdap.solve.converged);
    CHECK(pdap.objective() == Approx(ssn.objective()).epsilon(1e-9));
    CHECK(std::abs(pdap.solve.certificate.relative_gap()) <= 1e-9);
    CHECK(pdap.solve.certificate.kkt_residual() <= 1e-9);
    CHECK(pdap.raw.cones.size() == ssn.raw.cones.size());
    CHECK(pdap.raw.energy == Approx(ssn.raw.energy).epsilon(1e-7));
}

}  // namespace

TEST_CASE("active point: conventions.md §4 reference optima with a few solves per cone", "[cones][active-point]") {
    struct Row {
        const char* mesh;
        double lambda, objective, energy;
        int cones;
    };
    const Row rows[] = {
        {"cow.off", 0.5, 8.1705759129, 1.8873906057, 9},       {"bull.off", 0.5, 8.5734870834, 2.2903017763, 9},
        {"homer.off", 0.5, 6.7274339373, 0.4442486301, 18},    {"knot.off", 0.5, 0.1327113996, 0.1327113996, 0},
        {"elephant.off", 0.5, 13.504052041, 0.9376814270, 40}, {"lion-head.off", 0.5, 1.8867302903, 1.2407172299, 2},
        {"mushroom.off", 0.1, 0.44115821123, 0.1160366693, 13},
    };
    for (const Row& row : rows) {
        INFO(row.mesh);
        auto m = test::load_cgal(row.mesh);
        problems::ConeSettings s;
        s.lambda = row.lambda;
        auto problem = problems::make_cone_problem("auto", *m->geometry, s);
        const auto r = solve_with("pdap", *problem);
        REQUIRE(r.solve.converged);
        CHECK(r.objective() == Approx(row.objective).epsilon(5e-9));
        CHECK(r.raw.energy == Approx(row.energy).epsilon(5e-9));
        CHECK(static_cast<int>(r.raw.cones.size()) == row.cones);
        CHECK(std::abs(r.solve.certificate.relative_gap()) <= 1e-9);
        // One factorisation; two solves per atom ever inserted and two per outer iteration.
        CHECK(r.solve.linear_solves <= 4 * row.cones + 40);
        CHECK(r.solve.history.size() <= 20);
    }
}

TEST_CASE("active point: the semismooth Newton optimum of every boundary variant", "[cones][active-point]") {
    for (const char* mesh : {"mushroom.off", "lion-head.off"})
        for (const char* variant : {"dirichlet", "optimal-dirichlet", "neumann", "polygonal", "convex"}) {
            INFO(mesh << ", " << variant);
            auto m = test::load_cgal(mesh);
            problems::ConeSettings s;
            s.lambda = 0.2;
            require_same_optimum(*problems::make_cone_problem(variant, *m->geometry, s));
        }
}

TEST_CASE("active point: weights, masks, free cones and angle bounds", "[cones][active-point]") {
    auto cow = test::load_cgal("cow.off");
    auto lion = test::load_cgal("lion-head.off");
    const int n = cow->mesh.num_vertices();
    SECTION("feature-size weights") {
        problems::ConeSettings s;
        const auto w = problems::feature_size_weights(*cow->geometry, 1.0);
        s.distortion_weight = w.distortion;
        s.cone_weight = w.cone;
        require_same_optimum(*problems::make_cone_problem("auto", *cow->geometry, s));
    }
    SECTION("no cones on half the vertices") {
        problems::ConeSettings s;
        s.no_cone.assign(n, 0);
        for (int v = 0; v < n; v += 2) s.no_cone[v] = 1;
        require_same_optimum(*problems::make_cone_problem("auto", *cow->geometry, s));
    }
    SECTION("free cones") {
        problems::ConeSettings s;
        s.free_cones = {0, 100, 2000};
        require_same_optimum(*problems::make_cone_problem("auto", *cow->geometry, s));
    }
    SECTION("bounded angles on a closed surface") {
        problems::ConeSettings s;
        s.angle_lower = -0.3;
        s.angle_upper = 0.8;
        require_same_optimum(*problems::make_cone_problem("auto", *cow->geometry, s));
    }
    SECTION("positive cones with a boundary") {
        problems::ConeSettings s;
        s.lambda = 0.1;
        s.angle_lower = 0.0;
        require_same_optimum(*problems::make_cone_problem("dirichlet", *lion->geometry, s));
    }
}

TEST_CASE("active point: problems it does not handle are refused with the reason", "[cones][active-point]") {
    auto cow = test::load_cgal("cow.off");
    problems::ConeSettings s;
    s.no_distortion.assign(cow->mesh.num_vertices(), 0);
    s.no_distortion[5] = 1;
    auto problem = problems::make_cone_problem("auto", *cow->geometry, s);
    CHECK_THAT(control::active_point_unsupported(problem->control_problem()), Catch::Contains("positive tracking weight"));
    CHECK_THROWS_WITH(solve_with("pdap", *problem), Catch::Contains("the active-point solver does not apply"));
    auto foil = problems::make_cone_problem("l1-foil", *cow->geometry, problems::ConeSettings{});
    CHECK_THAT(control::active_point_unsupported(foil->control_problem()), Catch::Contains("control operator"));
}

TEST_CASE("active point: a session shares one factorisation and the Gram cache across λ", "[cones][active-point]") {
    auto cow = test::load_cgal("cow.off");
    problems::ConeSettings s;
    s.lambda = 0.5;
    auto first = problems::make_cone_problem("auto", *cow->geometry, s);
    s.lambda = 0.2;
    auto second = problems::make_cone_problem("auto", *cow->geometry, s);
    control::ActivePointSession session(first->control_problem());
    REQUIRE(session.serves(second->control_problem()));  // only the regularizer differs
    const auto a = control::solve_active_point(first->control_problem(), {}, {}, &session);
    const auto b = control::solve_active_point(second->control_problem(), {}, {}, &session);
    const auto fresh = control::solve_active_point(second->control_problem());
    REQUIRE(a.converged);
    REQUIRE(b.converged);
    CHECK(a.factorizations == 1);  // the session's, made before it
    CHECK(b.factorizations == 0);
    CHECK(fresh.factorizations == 1);
    CHECK(b.certificate.primal == Approx(fresh.certificate.primal).epsilon(1e-12));
    // The atoms the first solve met are not solved again.
    CHECK(b.rhs_solves < fresh.rhs_solves);
    // A problem with other data is refused.
    auto lion = test::load_cgal("lion-head.off");
    auto other = problems::make_cone_problem("auto", *lion->geometry, s);
    CHECK_FALSE(session.serves(other->control_problem()));
    CHECK_THROWS_WITH(control::solve_active_point(other->control_problem(), {}, {}, &session), Catch::Contains("another problem"));
}

TEST_CASE("active point: a support beyond a quarter of the vertices hands over to SSN", "[cones][active-point]") {
    // cheese.off: genus 133, the optimum has negative cones on 70 % of the vertices.
    auto cheese = test::load_cgal("cheese.off");
    auto problem = problems::make_cone_problem("auto", *cheese->geometry, problems::ConeSettings{});
    const auto pdap = solve_with("pdap", *problem), ssn = solve_with("ssn", *problem);
    REQUIRE(pdap.solve.converged);
    CHECK(pdap.solve.solver == "pdap+ssn");
    CHECK_THAT(pdap.solve.note, Catch::Contains("not a sparse optimum"));
    CHECK(pdap.objective() == Approx(ssn.objective()).epsilon(1e-9));
    CHECK(pdap.raw.cones.size() == ssn.raw.cones.size());
    CHECK(pdap.raw.cones.size() > cheese->mesh.num_vertices() / 2);
    // The generic solver itself only stops, and says so.
    const auto alone = control::solve_active_point(problem->control_problem());
    CHECK_FALSE(alone.converged);
    CHECK(alone.stopped_early);
    CHECK(alone.mu.size() == problem->control_problem().size());
}
