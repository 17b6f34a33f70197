// The one-factorisation backend against the K-factorising one, step by step: for Newton systems
// with every mix of regularised indices (D ≠ 0), fixed indices (Stage II) and free ones, with
// and without a kernel, both paths of the low-rank backend (bordered and factorised) must give
// the CHOLMOD backend's step; and whole solves agree.
#include <catch2/catch.hpp>
#include <limits>
#include <random>

#include "control/cholmod_backend.hpp"
#include "control/lowrank_backend.hpp"
#include "control/semismooth_newton.hpp"
#include "test_problems.hpp"

using namespace madcones::control;
using namespace madcones::control::testing;

namespace {

// A Newton system with `regularized` indices of a = 1, b = 1/γ, `fixed` ones of a = 0, b = 1,
// the rest a = 1, b = 0; random residuals.
NewtonSystem random_system(std::mt19937& rng, int n, int regularized, int fixed, double gamma) {
    NewtonSystem s;
    s.a = Vector::Ones(n);
    s.b = Vector::Zero(n);
    std::vector<int> idx(n);
    for (int i = 0; i < n; ++i) idx[i] = i;
    std::shuffle(idx.begin(), idx.end(), rng);
    for (int k = 0; k < regularized; ++k) s.b[idx[k]] = 1.0 / gamma;
    for (int k = regularized; k < regularized + fixed; ++k) s.a[idx[k]] = 0.0, s.b[idx[k]] = 1.0;
    s.r_state = random_vector(rng, n, -1, 1);
    s.r_adjoint = random_vector(rng, n, -1, 1);
    s.r_control = random_vector(rng, n, -1, 1);
    for (int i = 0; i < n; ++i)
        if (s.a[i] == 1.0 && s.b[i] == 0.0) s.r_control[i] = 0.0;
    s.regularized_stage = fixed == 0;
    return s;
}

double relative_difference(const Vector& x, const Vector& y) {
    return (x - y).lpNorm<Eigen::Infinity>() / std::max(1.0, y.lpNorm<Eigen::Infinity>());
}

}  // namespace

TEST_CASE("lowrank backend: each step equals the CHOLMOD step, bordered and factorised", "[control][lowrank]") {
    const bool kernel = GENERATE(false, true);
    const int n = 60;
    std::mt19937 rng(kernel ? 5 : 3);
    ControlProblem p = make_problem(dirichlet_laplacian(n), random_vector(rng, n, 0.5, 1.5), random_vector(rng, n, -1, 1),
                                    random_vector(rng, n, -1, 1),
                                    std::make_shared<WeightedMeasureNorm>(0.5, random_vector(rng, n, 0.5, 1.5)));
    if (kernel) {
        p.A = ring_laplacian(random_vector(rng, n, 0.5, 2.0));
        p.kernel = Vector::Ones(n);
    }
    INFO((kernel ? "ring (kernel)" : "Dirichlet"));
    CholmodBackend reference;
    reference.setup(p);
    struct Mix {
        int regularized, fixed;
        double gamma;
    };
    for (const Mix mix : {Mix{5, 0, 1e-3}, Mix{0, 4, 1.0}, Mix{3, 3, 1e-8}, Mix{40, 0, 1.0}, Mix{0, 1, 1.0}, Mix{1, 0, 1e-10}}) {
        for (const bool force_factorized : {false, true}) {
            LowRankOptions o;
            if (force_factorized) o.max_bordered = -1;
            else o.column_investment = std::numeric_limits<double>::infinity();  // never priced out
            LowRankBackend lowrank(o);
            lowrank.setup(p);
            const NewtonSystem s = random_system(rng, n, mix.regularized, mix.fixed, mix.gamma);
            INFO("regularized " << mix.regularized << ", fixed " << mix.fixed << ", γ " << mix.gamma
                                << (force_factorized ? ", factorised path" : ", bordered path"));
            const NewtonStep want = reference.solve(s), got = lowrank.solve(s);
            CHECK(lowrank.bordered_steps() == (force_factorized ? 0 : 1));
            // 1e-10 rather than round-off: the bordered system loses digits at tiny γ that the
            // refinement rounds only partly recover (without them: 1e-8).
            CHECK(relative_difference(got.dphi, want.dphi) <= 1e-10);
            CHECK(relative_difference(got.du, want.du) <= 1e-10);
            // δμ = b δφ − r_control amplifies δφ's round-off by b = 1/γ (both backends alike).
            const double amplified = 1e-12 * s.b.maxCoeff() * want.dphi.lpNorm<Eigen::Infinity>();
            CHECK((got.dmu - want.dmu).lpNorm<Eigen::Infinity>() <=
                  1e-8 * std::max(1.0, want.dmu.lpNorm<Eigen::Infinity>()) + amplified);
        }
    }
}

TEST_CASE("lowrank backend: whole solves agree with CHOLMOD and reuse cached columns", "[control][lowrank]") {
    const SpdData d = spd_data(11, 200);
    const ControlProblem p = make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(0.05, d.weights));
    CholmodBackend cholmod;
    LowRankBackend lowrank;
    const SolveResult a = solve(p, cholmod), b = solve(p, lowrank);
    REQUIRE(a.converged);
    REQUIRE(b.converged);
    CHECK(b.certificate.primal == Approx(a.certificate.primal).epsilon(1e-12));
    CHECK(b.linear_solves == a.linear_solves);
    CHECK(lowrank.bordered_steps() > 0);
    // Far fewer columns than steps × active indices: the cache serves later steps.
    int active_total = 0;
    for (const auto& h : b.history) active_total += h.num_positive + h.num_negative;
    CHECK(lowrank.columns_computed() < active_total);
    // The solver-independent counts: CHOLMOD factorises K and solves once per Newton system;
    // lowrank factorises A once plus K on its factorised steps, and its bordered steps solve
    // blocks of columns with A.
    CHECK(a.factorizations == a.linear_solves);
    CHECK(a.rhs_solves == a.linear_solves);
    CHECK(b.factorizations == 1 + lowrank.factorized_steps());
    CHECK(b.rhs_solves >= 2 * lowrank.columns_computed());  // G e_i = A⁻¹WA⁻¹e_i: two solves per column
}

TEST_CASE("lowrank backend: a second solve with the same operators keeps the factor and the columns", "[control][lowrank]") {
    const SpdData d = spd_data(11, 200);
    const ControlProblem p = make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(0.05, d.weights));
    // Same A, W; another regularizer (as the re-optimisation and the λ path pose it).
    const ControlProblem q = make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(0.08, d.weights));
    LowRankOptions bordered_only;  // on 200 unknowns factorising K is cheaper than columns
    bordered_only.column_investment = std::numeric_limits<double>::infinity();
    LowRankBackend shared(bordered_only);
    const SolveResult first = solve(p, shared);
    REQUIRE(first.converged);
    const SolveResult second = solve(q, shared);
    const auto reused = [](const LowRankBackend& b) {
        for (const auto& [name, value] : b.counters())
            if (name == "reused_setup") return value;
        return -1.0;
    };
    CHECK(reused(shared) == 1.0);
    const int columns_second = shared.columns_computed();
    LowRankBackend fresh(bordered_only);
    const SolveResult alone = solve(q, fresh);
    CHECK(reused(fresh) == 0.0);
    REQUIRE(second.converged);
    REQUIRE(alone.converged);
    // The answer does not depend on the cache …
    CHECK(second.certificate.primal == Approx(alone.certificate.primal).epsilon(1e-12));
    CHECK(relative_difference(second.mu, alone.mu) <= 1e-9);
    // … but the work does: columns of the first solve's active sets are not recomputed.
    INFO("columns: second solve " << columns_second << ", fresh " << fresh.columns_computed() << ", bordered " << fresh.bordered_steps() << ", factorised " << fresh.factorized_steps());
    CHECK(columns_second < fresh.columns_computed());
    // Another W is another K: nothing may be kept.
    const ControlProblem other = make_problem(d.A, 1.1 * d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(0.05, d.weights));
    LowRankBackend again;
    (void)solve(p, again);
    const SolveResult changed = solve(other, again);
    CHECK(reused(again) == 0.0);
    CholmodBackend reference;
    const SolveResult want = solve(other, reference);
    REQUIRE(changed.converged);
    CHECK(changed.certificate.primal == Approx(want.certificate.primal).epsilon(1e-12));
}

TEST_CASE("lowrank backend refuses what it cannot represent", "[control][lowrank]") {
    const SpdData d = spd_data(2, 20);
    ControlProblem p = make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(1.0, d.weights));
    SparseMatrix A = p.A;
    A.coeffRef(0, 1) += 0.1;  // not symmetric
    p.A = A;
    LowRankBackend b;
    CHECK_THROWS_WITH(b.setup(p), Catch::Contains("symmetric"));
}
