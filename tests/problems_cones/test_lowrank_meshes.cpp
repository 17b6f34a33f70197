// The one-factorisation backend on real meshes where its bordered systems are ill-conditioned
// (tiny γ, clustered active sets): without iterative refinement of each step, triceratops.off
// did not converge (Stage II diverged, 467 solves) and camel.off ended with a KKT residual of
// 8.7e-9; cholmod is the reference.
#include "cgal_mesh.hpp"
#include "control/backend_factory.hpp"
#include "control/lowrank_backend.hpp"
#include "problems/cones/cone_solver.hpp"
#include "problems/cones/variant_factory.hpp"

using namespace madcones;

TEST_CASE("lowrank backend: same certified optimum as cholmod on ill-conditioned meshes", "[cones][lowrank]") {
    const std::string mesh = GENERATE(std::string("triceratops.off"), std::string("anchor.off"));
    INFO(mesh);
    auto m = test::load_cgal(mesh);
    auto problem = problems::make_cone_problem("auto", *m->geometry, problems::ConeSettings{});
    // Both solve every γ exactly: the inexact continuation's exits depend on round-off, so with
    // it the two backends can take different paths (triceratops: one rejected γ with lowrank).
    problems::ConeSolveOptions exact;
    exact.solver.intermediate_tolerance = 0.0;
    auto reference_backend = control::make_backend("cholmod");
    const auto reference = problems::solve_cones(*problem, *reference_backend, exact);
    REQUIRE(reference.solve.converged);

    control::LowRankBackend lowrank;
    const auto r = problems::solve_cones(*problem, lowrank, exact);
    REQUIRE(r.solve.converged);
    CHECK(r.objective() == Approx(reference.objective()).epsilon(1e-9));
    // The certificate's KKT residual of these ill-conditioned optima varies with the path's
    // round-off (triceratops: cholmod 7.5e-11, lowrank 2e-10 … 1.5e-9); the gap is what certifies.
    CHECK(r.solve.certificate.kkt_residual() <= 1e-8);
    CHECK(r.solve.certificate.relative_gap() <= 1e-9);
    CHECK(r.solve.linear_solves <= reference.solve.linear_solves + 5);
    // The counters of the convex solve reach the result (not the re-optimisation's): every one
    // of its linear solves took one of the two paths.
    double steps = 0;
    for (const auto& [name, value] : r.solve.backend_counters)
        if (name == "bordered_steps" || name == "factorized_steps") steps += value;
    CHECK(steps == r.solve.linear_solves);
}
