// The distortion mask U_E (paper App. A.2): w_E = 0 outside U_E. The pre-dual then has the
// equality constraints (Lφ)_i = 0 at the masked vertices, which only the unreduced backend
// represents; the reduced backends refuse, and "auto" picks the unreduced one.
#include <algorithm>

#include "cgal_mesh.hpp"
#include "control/backend_factory.hpp"
#include "problems/cones/cone_solver.hpp"
#include "problems/cones/variant_factory.hpp"

using namespace madcones;

namespace {

// The top 30% of the mesh along its longest axis; boundary vertices optionally left out.
std::vector<char> top_region(const test::LoadedMesh& m, bool include_boundary) {
    const auto& P = m.mesh.positions;
    const Eigen::RowVector3d extent = P.colwise().maxCoeff() - P.colwise().minCoeff();
    int axis = 0;
    extent.maxCoeff(&axis);
    std::vector<double> c(P.rows());
    for (int v = 0; v < P.rows(); ++v) c[v] = P(v, axis);
    std::vector<double> sorted = c;
    std::sort(sorted.begin(), sorted.end());
    const double threshold = sorted[static_cast<size_t>(0.7 * (sorted.size() - 1))];
    std::vector<char> mask(P.rows(), 0);
    for (int v = 0; v < P.rows(); ++v)
        mask[v] = c[v] > threshold && (include_boundary || !m.topology->is_boundary_vertex(v));
    return mask;
}

problems::ConeResult solve(const std::string& variant, const test::LoadedMesh& m, const problems::ConeSettings& s,
                           std::string* backend_used = nullptr) {
    const auto problem = problems::make_cone_problem(variant, *m.geometry, s);
    const std::string name = control::resolve_backend("auto", problem->control_problem());
    if (backend_used) *backend_used = name;
    auto backend = control::make_backend(name);
    return problems::solve_cones(*problem, *backend, {});
}

void require_certified(const problems::ConeResult& r) {
    const auto& c = r.solve.certificate;
    INFO("objective " << c.primal << ", gap " << c.gap << ", KKT " << c.kkt_residual());
    REQUIRE(r.solve.converged);
    CHECK(std::abs(c.gap) <= 1e-9 * std::abs(c.primal));
    CHECK(c.kkt_residual() <= 1e-10);
}

}  // namespace

TEST_CASE("distortion mask: certified optimum, below the unmasked one, the limit of small weights",
          "[cones][extensions][mask]") {
    struct Case {
        const char* mesh;
        const char* variant;
        bool mask_boundary;
    };
    const Case c = GENERATE(Case{"cow.off", "closed", true}, Case{"lion-head.off", "dirichlet", true},
                            Case{"mushroom.off", "neumann", false}, Case{"mushroom.off", "convex", false});
    INFO(c.mesh << ", " << c.variant);
    const auto m = test::load_cgal(c.mesh);
    problems::ConeSettings masked;
    masked.no_distortion = top_region(*m, c.mask_boundary);
    REQUIRE(std::count(masked.no_distortion.begin(), masked.no_distortion.end(), 1) > 100);

    std::string backend;
    const problems::ConeResult r0 = solve(c.variant, *m, masked, &backend);
    CHECK(backend == "eigen");
    require_certified(r0);
    // The energy counts U_E only: the masked vertices' u do not enter it.
    const problems::ConeResult full = solve(c.variant, *m, {});
    require_certified(full);
    CHECK(r0.objective() <= full.objective() * (1 + 1e-12));

    // w_E = ε on the mask is an ordinary (reduced, CHOLMOD) problem whose optimum decreases to
    // the masked one, linearly in ε: an independent check of the saddle-point solve.
    double previous = full.objective(), previous_excess = 0;
    for (double eps : {1e-2, 1e-4, 1e-6}) {
        problems::ConeSettings weighted;
        weighted.distortion_weight = fem::Vector::Ones(m->mesh.num_vertices());
        for (int v = 0; v < m->mesh.num_vertices(); ++v)
            if (masked.no_distortion[v]) weighted.distortion_weight[v] = eps;
        const problems::ConeResult r = solve(c.variant, *m, weighted, &backend);
        CHECK(backend == "lowrank");
        require_certified(r);
        const double excess = r.objective() - r0.objective();
        INFO("ε = " << eps << ": objective " << r.objective() << ", masked " << r0.objective());
        CHECK(excess >= -1e-10 * r0.objective());
        CHECK(r.objective() <= previous * (1 + 1e-12));
        CHECK(excess <= 10 * eps * r0.objective());
        if (previous_excess > 0 && eps == 1e-6) CHECK(excess < 0.05 * previous_excess);  // O(ε): 100× smaller
        previous = r.objective();
        previous_excess = excess;
    }
}

TEST_CASE("distortion mask: reduced backends refuse it, free boundaries must stay measured", "[cones][extensions][mask]") {
    const auto m = test::load_cgal("mushroom.off");
    problems::ConeSettings s;
    s.no_distortion = top_region(*m, true);
    const auto dirichlet = problems::make_cone_problem("dirichlet", *m->geometry, s);
    auto cholmod = control::make_backend("cholmod");
    CHECK_THROWS_WITH(problems::solve_cones(*dirichlet, *cholmod, {}), Catch::Contains("--backend eigen"));
    // The same mask covers boundary vertices: with a free boundary that is ill-posed.
    for (const char* v : {"neumann", "optimal-dirichlet", "polygonal", "convex"}) {
        INFO(v);
        CHECK_THROWS_WITH(problems::make_cone_problem(v, *m->geometry, s), Catch::Contains("boundary vertices"));
    }
    // Masking everything leaves nothing to minimise.
    s.no_distortion.assign(m->mesh.num_vertices(), 1);
    CHECK_THROWS_WITH(problems::make_cone_problem("dirichlet", *m->geometry, s), Catch::Contains("measured nowhere"));
}
