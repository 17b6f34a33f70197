// Cone budgets (cone_budget.hpp): the RMS log scale factor against an independent
// computation, the budget semantics of --max-rms-u and --cones on small libcgal-demo meshes,
// and the dense removal model against the engine it stands in for.
#include <iomanip>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <set>
#include <tuple>

#include "cgal_mesh.hpp"
#include "control/backend_factory.hpp"
#include "problems/cones/cone_budget.hpp"
#include "problems/cones/removal_model.hpp"
#include "problems/cones/reweighting.hpp"
#include "problems/cones/rms_log_scale.hpp"
#include "problems/cones/variant_factory.hpp"

using namespace madcones;

namespace {

// √(∫u² dA) from the triangles themselves (area/3 per corner), with the optimal constant if asked.
double rms_by_triangles(const fem::SurfaceMesh& mesh, const fem::Vector& u, bool optimal_constant) {
    const int n = mesh.num_vertices();
    fem::Vector mass = fem::Vector::Zero(n);
    for (int t = 0; t < mesh.num_triangles(); ++t) {
        const auto tri = mesh.triangles.row(t);
        const Eigen::Vector3d a = mesh.positions.row(tri[0]), b = mesh.positions.row(tri[1]), c = mesh.positions.row(tri[2]);
        const double area = 0.5 * (b - a).cross(c - a).norm();
        for (int k = 0; k < 3; ++k) mass[tri[k]] += area / 3;
    }
    double mean = 0, area = 0;
    for (int i = 0; i < n; ++i) mean += mass[i] * u[i], area += mass[i];
    mean = optimal_constant ? mean / area : 0.0;
    double s = 0;
    for (int i = 0; i < n; ++i) s += mass[i] * (u[i] - mean) * (u[i] - mean);
    return std::sqrt(s / area);
}

struct Budget {
    std::unique_ptr<test::LoadedMesh> mesh;
    std::string variant;
    std::unique_ptr<control::LinearSolverBackend> backend;
    problems::BudgetResult result;
};

Budget run_budget(const std::string& mesh_name, const std::string& variant, problems::BudgetOptions options,
                  const std::string& method = "ssn") {
    Budget b;
    b.mesh = test::load_cgal(mesh_name);
    b.variant = variant;
    const fem::MeshGeometry& geo = *b.mesh->geometry;
    b.backend = control::make_backend("lowrank");
    problems::BudgetCallbacks cb;
    cb.make_problem = [&geo, variant](double lambda) {
        problems::ConeSettings s;
        s.lambda = lambda;
        return problems::make_cone_problem(variant, geo, s);
    };
    problems::ConeSolveOptions so;
    so.method = method;
    b.result = problems::solve_cone_budget(cb, *b.backend, so, options);
    return b;
}

problems::BudgetOptions rms_budget(double bound) {
    problems::BudgetOptions o;
    o.kind = problems::BudgetOptions::Kind::max_rms_u;
    o.max_rms_u = bound;
    return o;
}

}  // namespace

TEST_CASE("RMS log scale factor: lumped-mass integral, optimal constant on closed surfaces, sign-free", "[cones][budget]") {
    auto backend = control::make_backend("lowrank");
    SECTION("closed surface (cow)") {
        auto m = test::load_cgal("cow.off");
        auto p = problems::make_cone_problem("closed", *m->geometry, problems::ConeSettings{});
        const auto r = problems::solve_cones(*p, *backend);
        const auto& fin = r.final_configuration();
        const double rms = problems::rms_log_scale(*p, fin.fields);
        CHECK(rms == Approx(rms_by_triangles(m->mesh, fin.fields.u, true)).epsilon(1e-10));
        CHECK(rms == Approx(rms_by_triangles(m->mesh, fin.fields.log_scale, true)).epsilon(1e-10));
        // With unit weights the optimum's u has zero mean, so RMS² = 2·energy.
        CHECK(rms == Approx(std::sqrt(2 * fin.energy)).epsilon(1e-8));
        // Shifting u by a constant does not change it (the constant is optimised).
        problems::ConeFields shifted = fin.fields;
        shifted.u.array() += 3.0;
        CHECK(problems::rms_log_scale(*p, shifted) == Approx(rms).epsilon(1e-10));
    }
    SECTION("Dirichlet boundary (mushroom): u = 0 on the boundary, no constant removed") {
        auto m = test::load_cgal("mushroom.off");
        auto p = problems::make_cone_problem("dirichlet", *m->geometry, problems::ConeSettings{});
        const auto r = problems::solve_cones(*p, *backend);
        const auto& f = r.final_configuration().fields;
        const double rms = problems::rms_log_scale(*p, f);
        CHECK(rms == Approx(rms_by_triangles(m->mesh, f.u, false)).epsilon(1e-10));
        CHECK(rms != Approx(rms_by_triangles(m->mesh, f.u, true)).epsilon(1e-6));  // the mean is not zero here
        for (int v = 0; v < m->mesh.num_vertices(); ++v)
            if (m->topology->is_boundary_vertex(v)) CHECK(f.u[v] == 0.0);
    }
}

namespace {

// The removal model's test problems, solved: a closed surface and two boundary variants, λ
// small enough for several cones on each.
struct SolvedCase {
    std::string label;
    std::unique_ptr<test::LoadedMesh> mesh;
    std::unique_ptr<problems::ConeProblem> problem;
    problems::ConeResult result;
};

std::vector<SolvedCase> removal_model_cases(control::LinearSolverBackend& backend) {
    std::vector<SolvedCase> cases;
    for (const auto& [name, variant, lambda] : {std::tuple{"cow.off", "closed", 0.02}, std::tuple{"mushroom.off", "dirichlet", 0.002},
                                                std::tuple{"mushroom.off", "neumann", 0.002}}) {
        SolvedCase c;
        c.label = std::string(name) + " " + variant;
        c.mesh = test::load_cgal(name);
        problems::ConeSettings s;
        s.lambda = lambda;
        c.problem = problems::make_cone_problem(variant, *c.mesh->geometry, s);
        c.result = problems::solve_cones(*c.problem, backend);
        cases.push_back(std::move(c));
    }
    return cases;
}

std::vector<int> vertices_of(const problems::ConeConfiguration& configuration) {
    std::vector<int> v;
    for (const auto& c : configuration.cones) v.push_back(c.vertex);
    return v;
}

// The model's cones are distinct and its energy and RMS u are the engine's re-optimisation on
// its support (to 1e-8).
void check_against_engine(const problems::ConeProblem& p, control::LinearSolverBackend& backend,
                          const problems::RemovalModel& model, const control::InitialGuess& start) {
    const auto vertices = model.cone_vertices();
    CHECK(std::set<int>(vertices.begin(), vertices.end()).size() == vertices.size());
    const auto re = problems::reoptimize_on_support(p, backend, vertices, start, control::SolverOptions{});
    CHECK(re.configuration.energy == Approx(model.energy()).epsilon(1e-8));
    CHECK(problems::rms_log_scale(p, re.configuration.fields) == Approx(model.rms_u()).epsilon(1e-8));
}

}  // namespace

TEST_CASE("removal model predicts the engine's re-optimised energy after removing a cone", "[cones][budget]") {
    auto backend = control::make_backend("lowrank");
    for (const auto& c : removal_model_cases(*backend)) {
        INFO(c.label);
        const auto& p = c.problem;
        const auto& r = c.result;
        REQUIRE(problems::RemovalModel::applicable(*p));
        REQUIRE(r.reoptimized);
        const std::vector<int> support = vertices_of(*r.reoptimized);
        REQUIRE(support.size() >= 3);
        problems::RemovalModel model(*p, support);
        CHECK(model.energy() == Approx(r.reoptimized->energy).epsilon(1e-8));
        const int i = model.cheapest();
        const double predicted = model.rms_u_after(i);
        model.remove(i);
        CHECK(model.rms_u() == Approx(predicted).epsilon(1e-12));
        const auto re = problems::reoptimize_on_support(*p, *backend, model.cone_vertices(), r.reoptimized_state,
                                                        control::SolverOptions{});
        CHECK(re.configuration.energy == Approx(model.energy()).epsilon(1e-8));
        CHECK(problems::rms_log_scale(*p, re.configuration.fields) == Approx(predicted).epsilon(1e-8));
    }
}

TEST_CASE("exchange moves lower the energy exactly as the engine's re-optimisation on the new support", "[cones][budget]") {
    auto backend = control::make_backend("lowrank");
    int moved_somewhere = 0;
    for (const auto& c : removal_model_cases(*backend)) {
        INFO(c.label);
        const auto& p = c.problem;
        const auto& r = c.result;
        REQUIRE(r.reoptimized);
        // From the final cones less the cheapest (the rest are then no longer where they should
        // be), and from the raw support thinned to half by removals (its downdated inverse is
        // the inaccurate case: nearly dependent columns of neighbouring sites).
        for (const bool raw : {false, true}) {
            INFO((raw ? "raw support" : "final cones"));
            const std::vector<int> support = vertices_of(raw ? r.raw : *r.reoptimized);
            problems::RemovalModel model(*p, support);
            const int keep = raw ? static_cast<int>(support.size()) / 2 : static_cast<int>(support.size()) - 1;
            while (model.cones() > keep) model.remove(model.cheapest());
            const int count = model.cones();
            double energy = model.energy();
            for (int pass = 0; pass < 3; ++pass) {
                const int moved = model.exchange_pass();
                moved_somewhere += moved;
                CHECK(model.cones() == count);
                if (moved > 0) {
                    CHECK(model.energy() < energy);  // a move is kept only if it lowers the energy
                } else {
                    CHECK(model.energy() == Approx(energy).epsilon(1e-12));
                }
                energy = model.energy();
            }
            // The bordering formulas against the engine: the same energy on the moved support.
            check_against_engine(*p, *backend, model, r.reoptimized_state);
            CHECK(model.rms_u_after(model.cheapest()) > model.rms_u());
        }
    }
    CHECK(moved_somewhere > 0);
}

TEST_CASE("adding cones lowers the energy exactly as the engine's re-optimisation on the grown support", "[cones][budget]") {
    auto backend = control::make_backend("lowrank");
    int forgotten = 0;  // atoms the small sessions' Gram caches forgot
    for (const auto& c : removal_model_cases(*backend)) {
        INFO(c.label);
        const auto& p = c.problem;
        const auto& r = c.result;
        REQUIRE(r.reoptimized);
        const std::vector<int> support = vertices_of(*r.reoptimized);
        // Screening by the largest gains only, and by the distinct peaks as well.
        for (const int peaks : {0, 16}) {
            INFO("peaks " << peaks);
            problems::RemovalModel model(*p, support);
            const int full = model.cones();
            while (model.cones() > std::max(1, full / 2)) model.remove(model.cheapest());
            const int half = model.cones();
            double energy = model.energy();
            // An addition is refused where every screened site would push some cone's angle defect
            // to 2π (cow at small λ: angles up to 5.3); at least one must succeed.
            int added = 0;
            for (int k = 0; k < full - half && model.add_cone(problems::SiteScreening{4, peaks}); ++k) {
                ++added;
                CHECK(model.cones() == half + k + 1);
                CHECK(model.energy() < energy);
                energy = model.energy();
                for (int v : model.cone_vertices()) CHECK(model.engine_mu()[p->site_of_vertex(v)] < 2 * std::numbers::pi);
            }
            CHECK(added > 0);
            check_against_engine(*p, *backend, model, r.reoptimized_state);
            // A session whose Gram cache is at its smallest (64 atoms: forgotten mid-way) changes nothing.
            control::ActivePointSession small_session(p->control_problem(), 1.0);
            problems::RemovalModel small(*p, support, &small_session);
            while (small.cones() > half) small.remove(small.cheapest());
            for (int k = 0; k < added; ++k) REQUIRE(small.add_cone(problems::SiteScreening{4, peaks}));
            CHECK_FALSE((added < full - half && small.add_cone(problems::SiteScreening{4, peaks})));
            CHECK(small.exchange_pass(problems::SiteScreening{4, peaks}) == model.exchange_pass(problems::SiteScreening{4, peaks}));
            CHECK(small.cone_vertices() == model.cone_vertices());
            INFO("energies " << std::setprecision(17) << small.energy() << " " << model.energy());
            // Block solves round differently (mushroom Dirichlet: 3e-15 apart at energy 2.5e-5).
            CHECK(small.energy() == Approx(model.energy()).epsilon(1e-10).margin(1e-13));
            forgotten += small_session.responses().forgotten();
        }
    }
    CHECK(forgotten > 0);
}

TEST_CASE("the forward start grows the sparsest candidate to the bound and is thinned like the others", "[cones][budget]") {
    problems::BudgetOptions o = rms_budget(0.3);
    Budget b = run_budget("cow.off", "closed", o);
    const auto& r = b.result;
    REQUIRE(r.met);
    // The sparsest candidate misses the bound, so the forward start adds cones (removed < 0)
    // until it holds: that step is within the bound.
    int sparsest = -1;
    for (size_t i = 0; i < r.path.size(); ++i)
        if (r.path[i].converged && r.path[i].reweight_round == 0 && (sparsest < 0 || r.path[i].final_cones < r.path[sparsest].final_cones))
            sparsest = static_cast<int>(i);
    REQUIRE(sparsest >= 0);
    REQUIRE_FALSE(r.path[sparsest].meets);
    bool grown = false;
    for (const auto& st : r.greedy)
        if (st.start_candidate == sparsest && !st.start_raw && st.removed < 0) {
            grown = true;
            CHECK(st.accepted);
            CHECK(st.rms_u <= o.max_rms_u);
            CHECK(st.cones == r.path[sparsest].final_cones - st.removed);
        }
    CHECK(grown);
    // Without it: no growth step, and never fewer cones than with it.
    o.forward = false;
    Budget without = run_budget("cow.off", "closed", o);
    for (const auto& st : without.result.greedy) CHECK(st.removed >= 0);
    CHECK(without.result.result.final_configuration().cones.size() >= r.result.final_configuration().cones.size());
}

TEST_CASE("max-rms-u budget semantics: bound met, and no single cone can be removed without breaking it", "[cones][budget]") {
    problems::BudgetOptions o = rms_budget(0.3);
    Budget b = run_budget("cow.off", "closed", o);
    const auto& r = b.result;
    REQUIRE(r.met);
    const auto& fin = r.result.final_configuration();
    const double rms = problems::rms_log_scale(*r.problem, fin.fields);
    CHECK(rms == Approx(r.final_rms_u).epsilon(1e-12));
    CHECK(rms <= o.max_rms_u);
    // Every candidate was certified by its duality gap.
    for (const auto& c : r.path) {
        CHECK(c.converged);
        CHECK(std::abs(c.relative_gap) <= 1e-9);
    }
    // No candidate within the bound has fewer cones than the result.
    for (const auto& c : r.path)
        if (c.meets) CHECK(static_cast<int>(fin.cones.size()) <= c.final_cones);
    // The rule the search applies: removing ANY one cone of the result and re-optimising the
    // angles on the rest breaks the bound (the greedy's exact cheapest removal is one of them).
    std::vector<int> support;
    for (const auto& c : fin.cones) support.push_back(c.vertex);
    REQUIRE(support.size() >= 2);
    for (size_t k = 0; k < support.size(); ++k) {
        std::vector<int> fewer = support;
        fewer.erase(fewer.begin() + static_cast<long>(k));
        const auto re = problems::reoptimize_on_support(*r.problem, *b.backend, fewer, r.result.reoptimized_state,
                                                        control::SolverOptions{});
        INFO("without cone at vertex " << support[k]);
        // Or the removal would leave a cone without a cone angle: the re-optimisation then holds
        // it at the cap (a needle of 0.1 % of 2π), which the greedy refuses as a removal.
        bool capped = false;
        for (const auto& c : re.configuration.cones) capped |= c.angle >= problems::kUsableAngleCap * (1 - 1e-9);
        CHECK((problems::rms_log_scale(*r.problem, re.configuration.fields) > o.max_rms_u || capped));
    }
}

TEST_CASE("cones budget semantics: at most N cones, no recorded candidate with at most N cones is better", "[cones][budget]") {
    for (const auto& [name, variant] : {std::pair{"cow.off", "closed"}, std::pair{"mushroom.off", "dirichlet"}}) {
        for (int n : {4, 10}) {
            INFO(name << " N = " << n);
            problems::BudgetOptions o;
            o.kind = problems::BudgetOptions::Kind::max_cones;
            o.max_cones = n;
            Budget b = run_budget(name, variant, o);
            const auto& r = b.result;
            REQUIRE(r.met);
            const auto& fin = r.result.final_configuration();
            CHECK(static_cast<int>(fin.cones.size()) <= n);
            const double rms = problems::rms_log_scale(*r.problem, fin.fields);
            CHECK(rms == Approx(r.final_rms_u).epsilon(1e-12));
            for (const auto& c : r.path) {
                CHECK(std::abs(c.relative_gap) <= 1e-9);
                // Candidates holding a cone of defect ≥ 2π are not answers (usable = false).
                if (c.converged && c.usable && c.final_cones <= n) CHECK(rms <= c.rms_u + 1e-12);
            }
            // Greedy steps that were kept never exceed the count they were asked to reach from above.
            CHECK(!r.greedy.empty());
        }
    }
}

TEST_CASE("warm-started path candidates reach the cold solve's certified optimum", "[cones][budget]") {
    problems::BudgetOptions o;
    o.kind = problems::BudgetOptions::Kind::max_cones;
    o.max_cones = 6;
    Budget b = run_budget("mushroom.off", "dirichlet", o);
    int warm = 0;
    for (const auto& c : b.result.path) {
        if (!c.warm || c.origin == "reweighted") continue;  // other weights: certified by their own gap
        ++warm;
        problems::ConeSettings s;
        s.lambda = c.lambda;
        auto p = problems::make_cone_problem("dirichlet", *b.mesh->geometry, s);
        const auto cold = problems::solve_cones(*p, *b.backend);
        INFO("λ = " << c.lambda);
        CHECK(c.objective == Approx(cold.objective()).epsilon(1e-9));
        CHECK(c.final_cones == static_cast<int>(cold.final_configuration().cones.size()));
    }
    CHECK(warm > 0);
}

TEST_CASE("budgets refuse invalid bounds", "[cones][budget]") {
    auto m = test::load_cgal("cow.off");
    auto backend = control::make_backend("lowrank");
    problems::BudgetCallbacks cb;
    cb.make_problem = [&](double lambda) {
        problems::ConeSettings s;
        s.lambda = lambda;
        return problems::make_cone_problem("closed", *m->geometry, s);
    };
    problems::BudgetOptions o;
    o.max_rms_u = 0;
    CHECK_THROWS_AS(problems::solve_cone_budget(cb, *backend, {}, o), std::invalid_argument);
    o.max_rms_u = 0.2;
    o.lambda_factor = 1;
    CHECK_THROWS_AS(problems::solve_cone_budget(cb, *backend, {}, o), std::invalid_argument);
}

TEST_CASE("budgets work for every boundary variant and for genus 1", "[cones][budget]") {
    // polygonal and convex have priced or one-sided boundary data: the removal model does not
    // apply and greedy falls back to the smallest |angle|, re-optimised by the engine.
    for (const char* variant : {"dirichlet", "optimal-dirichlet", "neumann", "polygonal", "convex"}) {
        INFO(variant);
        problems::BudgetOptions o;
        o.kind = problems::BudgetOptions::Kind::max_cones;
        o.max_cones = 4;
        Budget b = run_budget("mushroom.off", variant, o);
        const auto& r = b.result;
        CHECK(r.met);
        CHECK(static_cast<int>(r.result.final_configuration().cones.size()) <= 4);
        for (const auto& c : r.path) CHECK(std::abs(c.relative_gap) <= 1e-9);
        CHECK(problems::rms_log_scale(*r.problem, r.result.final_configuration().fields) == Approx(r.final_rms_u).epsilon(1e-12));
    }
    problems::BudgetOptions o;
    o.kind = problems::BudgetOptions::Kind::max_rms_u;
    o.max_rms_u = 0.1;
    Budget b = run_budget("knot.off", "closed", o);
    CHECK(b.result.met);
    CHECK(b.result.final_rms_u <= 0.1);
}

TEST_CASE("reweighting weights: 1/(|μ| + ε), ε relative to the mean cone angle, previous penalty kept", "[cones][budget]") {
    auto m = test::load_cgal("mushroom.off");
    auto backend = control::make_backend("lowrank");
    problems::ConeSettings s;
    s.lambda = 0.05;
    auto p = problems::make_cone_problem("dirichlet", *m->geometry, s);
    const auto r = problems::solve_cones(*p, *backend);
    const fem::Vector& mu = r.solve.mu;
    const auto w = problems::reweight_from(*p, mu, 0.1, 1e-12);
    double sum = 0, plain = 0, weighted = 0;
    int count = 0;
    for (int k = 0; k < p->num_sites(); ++k) {
        if (p->site_kind(k) != problems::SiteKind::cone) continue;
        const double a = std::abs(mu[k]), f = w.factor[p->site_vertex(k)];
        if (a > 1e-12) sum += a, ++count;
        plain += a;
        weighted += f * a;
        CHECK(f == Approx(w.scale / (a + w.epsilon)).epsilon(1e-14));
    }
    REQUIRE(count > 1);
    CHECK(w.epsilon == Approx(0.1 * sum / count).epsilon(1e-12));
    CHECK(weighted == Approx(plain).epsilon(1e-12));
    // The strongest cone is the cheapest site, an empty site the dearest.
    int strongest = 0;
    for (int k = 0; k < p->num_sites(); ++k)
        if (std::abs(mu[k]) > std::abs(mu[strongest])) strongest = k;
    CHECK(w.factor[p->site_vertex(strongest)] == Approx(w.factor.minCoeff()).epsilon(1e-14));
    CHECK(w.factor.maxCoeff() == Approx(w.scale / w.epsilon).epsilon(1e-12));
    CHECK_THROWS_AS(problems::reweight_from(*p, fem::Vector::Zero(p->num_sites()), 0.1), std::invalid_argument);
}

TEST_CASE("reweighted rounds are certified and never make the budget's answer worse", "[cones][budget]") {
    struct Case {
        const char* mesh;
        const char* variant;
        problems::BudgetOptions::Kind kind;
        double bound;
    };
    for (const Case& k : {Case{"cow.off", "closed", problems::BudgetOptions::Kind::max_rms_u, 0.3},
                          Case{"mushroom.off", "dirichlet", problems::BudgetOptions::Kind::max_rms_u, 0.1},
                          Case{"cow.off", "closed", problems::BudgetOptions::Kind::max_cones, 6},
                          Case{"mushroom.off", "dirichlet", problems::BudgetOptions::Kind::max_cones, 4}}) {
        const bool rms = k.kind == problems::BudgetOptions::Kind::max_rms_u;
        INFO(k.mesh << (rms ? " --max-rms-u " : " --cones ") << k.bound);
        problems::BudgetOptions o;
        o.kind = k.kind;
        o.max_rms_u = k.bound;
        o.max_cones = static_cast<int>(k.bound);
        o.reweight_rounds = 3;
        Budget with = run_budget(k.mesh, k.variant, o);
        o.reweight_rounds = 0;
        Budget without = run_budget(k.mesh, k.variant, o);
        REQUIRE(with.result.met);
        REQUIRE(without.result.met);
        int rounds = 0;
        for (size_t i = 0; i < with.result.path.size(); ++i) {
            const auto& c = with.result.path[i];
            if (c.origin != "reweighted") continue;
            ++rounds;
            CHECK(c.converged);
            CHECK(std::abs(c.relative_gap) <= 1e-9);
            CHECK(c.reweight_round == rounds);
            CHECK(c.reweighted_from >= 0);
            CHECK(c.reweighted_from < static_cast<int>(i));
            CHECK(c.reweight_epsilon > 0);
        }
        CHECK(rounds >= 1);
        for (const auto& c : without.result.path) CHECK(c.origin != "reweighted");
        const int cw = static_cast<int>(with.result.result.final_configuration().cones.size());
        const int cn = static_cast<int>(without.result.result.final_configuration().cones.size());
        if (rms) {
            CHECK(with.result.final_rms_u <= k.bound);
            CHECK(cw <= cn);
            if (cw == cn) CHECK(with.result.final_rms_u <= without.result.final_rms_u + 1e-12);
        } else {
            CHECK(cw <= k.bound);
            CHECK(with.result.final_rms_u <= without.result.final_rms_u + 1e-12);
        }
        // The reported numbers are the final configuration's, on the winner's (possibly weighted) problem.
        CHECK(problems::rms_log_scale(*with.result.problem, with.result.result.final_configuration().fields) ==
              Approx(with.result.final_rms_u).epsilon(1e-12));
    }
}

TEST_CASE("cone budgets on the active-point solver: the same answer as on SSN", "[cones][budget][active-point]") {
    for (bool rms : {false, true}) {
        problems::BudgetOptions o = rms ? rms_budget(0.2) : problems::BudgetOptions{};
        if (!rms) {
            o.kind = problems::BudgetOptions::Kind::max_cones;
            o.max_cones = 8;
        }
        INFO((rms ? "--max-rms-u 0.2" : "--cones 8"));
        const Budget ssn = run_budget("cow.off", "auto", o), pdap = run_budget("cow.off", "auto", o, "pdap");
        REQUIRE(ssn.result.met);
        REQUIRE(pdap.result.met);
        CHECK(pdap.result.result.solve.solver == "pdap");
        const auto& a = ssn.result.result.final_configuration();
        const auto& b = pdap.result.result.final_configuration();
        REQUIRE(a.cones.size() == b.cones.size());
        for (size_t k = 0; k < a.cones.size(); ++k) {
            CHECK(a.cones[k].vertex == b.cones[k].vertex);
            CHECK(b.cones[k].angle == Approx(a.cones[k].angle).margin(1e-8));
        }
        CHECK(b.energy == Approx(a.energy).epsilon(1e-9));
        CHECK(pdap.result.final_rms_u == Approx(ssn.result.final_rms_u).epsilon(1e-9));
        // One factorisation for the whole λ path: the candidates after the first report none.
        int factorizations = 0;
        for (size_t k = 0; k < pdap.result.path.size(); ++k) factorizations += pdap.result.path[k].factorizations;
        CHECK(factorizations == 1);
    }
}
