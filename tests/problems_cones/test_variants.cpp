// Every boundary variant on real meshes with boundary from libcgal-demo: certified optimal,
// and ordered as the theory demands.
#include <map>
#include <numbers>

#include "cgal_mesh.hpp"
#include "control/cholmod_backend.hpp"
#include "problems/cones/cone_solver.hpp"
#include "problems/cones/variant_factory.hpp"

using namespace madcones;

namespace {

struct Solved {
    problems::ConeResult result;
    problems::ConeFields fields;
    double objective() const { return result.objective(); }
};

Solved solve(const fem::MeshGeometry& g, const std::string& variant, const problems::ConeSettings& s = {}) {
    auto problem = problems::make_cone_problem(variant, g, s);
    control::CholmodBackend backend;
    problems::ConeSolveOptions opt;
    opt.reoptimize = false;
    Solved out{problems::solve_cones(*problem, backend, opt), {}};
    out.fields = problem->fields(out.result.solve);
    INFO(variant << ": objective " << out.objective() << ", gap " << out.result.solve.certificate.gap << ", KKT "
                 << out.result.solve.certificate.kkt_residual() << ", solves " << out.result.solve.linear_solves);
    CHECK(out.result.solve.converged);
    CHECK(out.result.solve.certificate.gap <= 1e-9 * std::abs(out.objective()));
    CHECK(out.result.solve.certificate.gap >= -1e-12 * std::abs(out.objective()) - 1e-14);
    CHECK(out.result.solve.certificate.kkt_residual() <= 1e-10);
    return out;
}

int count_nonzero_on_boundary(const fem::Topology& top, const fem::Vector& k, double tol) {
    int c = 0;
    for (int v = 0; v < k.size(); ++v) c += top.is_boundary_vertex(v) && std::abs(k[v]) > tol;
    return c;
}

}  // namespace

TEST_CASE("boundary variants: certificates and orderings on meshes with boundary", "[cones][variants]") {
    const char* meshes[] = {"mushroom.off", "three_peaks.off", "head.off", "pig.off"};
    for (const char* name : meshes) {
        INFO(name);
        auto m = test::load_cgal(name);
        const auto& top = *m->topology;
        REQUIRE_FALSE(top.is_closed());
        int boundary_vertices = 0;
        for (int v = 0; v < m->mesh.num_vertices(); ++v) boundary_vertices += top.is_boundary_vertex(v);

        const auto dirichlet = solve(*m->geometry, "dirichlet");
        const auto optimal = solve(*m->geometry, "optimal-dirichlet");
        const auto neumann = solve(*m->geometry, "neumann");
        const auto convex = solve(*m->geometry, "convex");
        const auto polygonal = solve(*m->geometry, "polygonal");

        // Optimising the boundary data can only help; b free and Neumann data free coincide.
        CHECK(optimal.objective() <= dirichlet.objective() + 1e-12);
        CHECK(optimal.objective() == Approx(neumann.objective()).epsilon(1e-10));
        // Convexity is a constraint on the free boundary curvature.
        CHECK(convex.objective() >= neumann.objective() - 1e-12);
        CHECK(convex.fields.boundary_curvature.minCoeff() >= -1e-12);
        // The flattened boundary's turning plus the cones is 2πχ (Gauss–Bonnet).
        for (const Solved* s : {&neumann, &convex, &polygonal, &dirichlet}) {
            const double turning = s->fields.boundary_curvature.sum() + s->fields.mu.sum();
            CHECK(turning == Approx(2 * std::numbers::pi * top.euler_characteristic()).margin(1e-9));
        }
        // Polygonal: the boundary curvature concentrates on few corners.
        const int corners = count_nonzero_on_boundary(top, polygonal.fields.boundary_curvature, 1e-9);
        const int spread = count_nonzero_on_boundary(top, neumann.fields.boundary_curvature, 1e-9);
        INFO("polygonal corners " << corners << " of " << boundary_vertices << " boundary vertices; free boundary: " << spread);
        // "Few": at most a fifth of the boundary vertices, or four corners per boundary loop
        // on meshes whose loops are short (pig.off: 7 loops of ~8 vertices).
        CHECK(corners <= std::max<int>(boundary_vertices / 5, 4 * top.boundary_loops().size()));
        CHECK(corners < spread);

        // "No cones" (Fig. 10a) is feasible for every treatment, so it never does better.
        problems::ConeSettings none;
        none.allow_cones = false;
        for (const auto& [variant, with] : std::map<std::string, const Solved*>{
                 {"dirichlet", &dirichlet}, {"neumann", &neumann}, {"convex", &convex}, {"polygonal", &polygonal}}) {
            INFO("no cones: " << variant);
            if (variant == "convex" && top.euler_characteristic() < 0) {
                // Several boundary loops: a convex boundary alone cannot turn by 2πχ < 0.
                CHECK_THROWS_WITH(problems::make_cone_problem(variant, *m->geometry, none),
                                  Catch::Contains("infeasible: Gauss–Bonnet"));
                continue;
            }
            const auto ref = solve(*m->geometry, variant, none);
            CHECK(ref.fields.mu.cwiseAbs().maxCoeff() == 0.0);
            CHECK(ref.objective() >= with->objective() - 1e-12);
        }
    }
}

TEST_CASE("bounds and masks never lower the objective", "[cones][variants]") {
    for (const char* name : {"mushroom.off", "elephant.off"}) {
        INFO(name);
        auto m = test::load_cgal(name);
        const int n = m->mesh.num_vertices();
        const auto base = solve(*m->geometry, "auto");
        struct Case {
            const char* what;
            double lo, hi;
        };
        const double pi = std::numbers::pi;
        for (const Case c : {Case{"positive", 0.0, INFINITY}, Case{"|φ| ≤ π/2", -pi / 2, pi / 2}, Case{"[0, π/2]", 0.0, pi / 2}}) {
            INFO(c.what);
            problems::ConeSettings s;
            s.angle_lower = c.lo;
            s.angle_upper = c.hi;
            if (m->topology->is_closed() && m->topology->euler_characteristic() < 0 && c.lo == 0.0) {
                // Gauss–Bonnet needs negative cones totalling 2πχ: positive-only is infeasible.
                CHECK_THROWS_WITH(problems::make_cone_problem("auto", *m->geometry, s), Catch::Contains("infeasible"));
                continue;
            }
            const auto bounded = solve(*m->geometry, "auto", s);
            CHECK(bounded.objective() >= base.objective() - 1e-12);
            CHECK(bounded.fields.mu.minCoeff() >= c.lo - 1e-12);
            CHECK(bounded.fields.mu.maxCoeff() <= c.hi + 1e-12);
        }
        // Forbid cones on every vertex where the unconstrained optimum put one, and on
        // every other vertex for good measure.
        problems::ConeSettings masked;
        masked.no_cone.assign(n, 0);
        for (int v = 0; v < n; ++v) masked.no_cone[v] = (v % 2 == 0) || std::abs(base.fields.mu[v]) > 0;
        // On a closed surface Gauss–Bonnet needs somewhere to put 2πχ: keep a few sites.
        const auto masked_result = solve(*m->geometry, "auto", masked);
        CHECK(masked_result.objective() >= base.objective() - 1e-12);
        for (int v = 0; v < n; ++v)
            if (masked.no_cone[v]) CHECK(masked_result.fields.mu[v] == 0.0);
        // A free cone costs nothing where it is: the optimum can only improve.
        problems::ConeSettings free;
        Eigen::Index top_vertex;
        m->geometry->angle_defect().maxCoeff(&top_vertex);
        free.free_cones = {static_cast<int>(top_vertex)};
        CHECK(solve(*m->geometry, "auto", free).objective() <= base.objective() + 1e-12);
    }
}
