// Singular state operator with a kernel (closed 1-D ring Laplacian, z = 1; conventions.md §3):
// solves that need cones and solves where no cone is optimal, the balance of the kernel mode,
// and invariance under cyclic relabelling of the indices.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <random>

#include "control/kernel_mode.hpp"
#include "test_problems.hpp"

using namespace madcones::control;
using namespace madcones::control::testing;

namespace {

struct RingData {
    Vector edge, W, f, y_d, weights;
};

RingData ring_data(unsigned seed, int n, double f_mean, double f_amplitude, double y_amplitude) {
    std::mt19937 rng(seed);
    RingData d;
    d.edge = random_vector(rng, n, 0.5, 2.0);
    d.W = random_vector(rng, n, 0.5, 1.5);
    d.f = random_vector(rng, n, -f_amplitude, f_amplitude);
    d.f.array() += f_mean - d.f.mean();
    d.y_d = random_vector(rng, n, -y_amplitude, y_amplitude);
    d.weights = random_vector(rng, n, 0.5, 1.5);
    return d;
}

RingData shifted(const RingData& d, int s) {
    const int n = d.f.size();
    auto shift = [&](const Vector& v) {
        Vector out(n);
        for (int i = 0; i < n; ++i) out[(i + s) % n] = v[i];
        return out;
    };
    return {shift(d.edge), shift(d.W), shift(d.f), shift(d.y_d), shift(d.weights)};
}

ControlProblem ring_problem(const RingData& d, double lambda) {
    ControlProblem p = make_problem(ring_laplacian(d.edge), d.W, d.f, d.y_d,
                                    std::make_shared<WeightedMeasureNorm>(lambda, d.weights));
    p.kernel = Vector::Ones(d.f.size());
    return p;
}

void check_solution(const ControlProblem& p, const SolveResult& r) {
    const Certificate& c = r.certificate;
    INFO(r.backend << ": converged=" << r.converged << " solves=" << r.linear_solves << " primal=" << c.primal
                   << " gap=" << c.gap << " naive=" << c.gap_naive << " kkt=" << c.kkt_residual());
    CHECK(r.converged);
    CHECK(r.mu.allFinite());
    CHECK(c.gap >= -1e-12);
    CHECK(c.relative_gap() <= 1e-9);
    CHECK(c.kkt_residual() <= 1e-10);
    CHECK(std::abs(r.mu.sum() - p.f.sum()) <= 1e-11 * std::max(1.0, p.f.cwiseAbs().sum()));
    // The state's kernel component is fixed by optimality: zᵀW(u − y_d) = 0.
    CHECK(std::abs(p.W.dot(r.u - p.target())) <= 1e-10 * std::max(1.0, p.W.dot(r.u.cwiseAbs())));
}

}  // namespace

TEST_CASE("ring Laplacian, f with nonzero sum: cones are needed", "[control][kernel]") {
    const int n = 40;
    const RingData d = ring_data(5, n, 0.15, 1.0, 1.0);
    REQUIRE(std::abs(d.f.sum()) > 1.0);
    const double lambda = GENERATE(0.1, 0.5, 2.0);
    const ControlProblem p = ring_problem(d, lambda);
    CholmodBackend chol;
    EigenUnreducedBackend lu;
    const SolveResult rc = solve(p, chol), re = solve(p, lu);
    int cones = 0;
    for (int i = 0; i < n; ++i) cones += rc.mu[i] != 0;
    INFO("lambda=" << lambda << " cones=" << cones);
    CHECK(cones > 0);
    check_solution(p, rc);
    check_solution(p, re);
    CHECK(std::abs(rc.certificate.primal - re.certificate.primal) <= 1e-10 * std::abs(rc.certificate.primal));
    CHECK((rc.mu - re.mu).lpNorm<Eigen::Infinity>() <= 1e-9);

    SECTION("invariant under cyclic relabelling") {
        for (int s : {1, 7, 23, n - 1}) {
            const RingData ds = shifted(d, s);
            const ControlProblem ps = ring_problem(ds, lambda);
            CholmodBackend b;
            const SolveResult rs = solve(ps, b);
            INFO("shift " << s);
            check_solution(ps, rs);
            CHECK(rs.certificate.primal == Approx(rc.certificate.primal).epsilon(1e-10));
            double dmu = 0, du = 0;
            for (int i = 0; i < n; ++i) {
                dmu = std::max(dmu, std::abs(rs.mu[(i + s) % n] - rc.mu[i]));
                du = std::max(du, std::abs(rs.u[(i + s) % n] - rc.u[i]));
            }
            CHECK(dmu <= 1e-9);
            CHECK(du <= 1e-9);
        }
    }
}

TEST_CASE("ring Laplacian, zero-sum small data: no cone is optimal", "[control][kernel]") {
    const int n = 40;
    const RingData d = ring_data(8, n, 0.0, 1e-3, 0.0);
    REQUIRE(std::abs(d.f.sum()) < 1e-14);
    const ControlProblem p = ring_problem(d, 0.5);
    CholmodBackend chol;
    EigenUnreducedBackend lu;
    for (LinearSolverBackend* b : {static_cast<LinearSolverBackend*>(&chol), static_cast<LinearSolverBackend*>(&lu)}) {
        const SolveResult r = solve(p, *b);
        check_solution(p, r);
        // μ = 0 up to round-off: the index the engine grounds (index 0) gets μ_0 from the state
        // equation's kernel balance, which is zero only to round-off (seen: 8e-19).
        CHECK(r.mu.lpNorm<Eigen::Infinity>() <= 1e-15);
        WARN("no-cone ring (" << b->name() << "): max |mu| = " << r.mu.lpNorm<Eigen::Infinity>() << ", last record |A+|="
                              << r.history.back().num_positive << " |A-|=" << r.history.back().num_negative);
        // μ = 0 is optimal iff some shift of φ is dual feasible: the returned one is.
        for (int i = 0; i < n; ++i) CHECK(std::abs(r.phi[i]) <= 0.5 * d.weights[i]);
    }
    SECTION("invariant under cyclic relabelling") {
        const SolveResult r0 = solve(p, chol);
        for (int s : {3, 20}) {
            const ControlProblem ps = ring_problem(shifted(d, s), 0.5);
            CholmodBackend b;
            const SolveResult rs = solve(ps, b);
            check_solution(ps, rs);
            double du = 0;
            for (int i = 0; i < n; ++i) du = std::max(du, std::abs(rs.u[(i + s) % n] - r0.u[i]));
            CHECK(rs.mu.lpNorm<Eigen::Infinity>() <= 1e-15);
            CHECK(du <= 1e-12);
            CHECK(rs.certificate.primal == Approx(r0.certificate.primal).epsilon(1e-10));
        }
    }
}

TEST_CASE("balance_kernel_mode: z^T mu = z^T f, phi moves along z only", "[control][kernel]") {
    const int n = 30;
    std::mt19937 rng(21);
    const RingData d = ring_data(13, n, 0.2, 1.0, 1.0);
    const ControlProblem p = ring_problem(d, 0.4);
    const Regularizer& R = *p.regularizer;
    for (double gamma : {1.0, 1e-2, 1e-6}) {
        for (int trial = 0; trial < 10; ++trial) {
            const Vector phi0 = random_vector(rng, n, -2, 2);
            Vector phi = phi0, mu = Vector::Zero(n);
            balance_kernel_mode(p, phi, mu, gamma);
            const Vector shift = phi - phi0;
            INFO("gamma=" << gamma << " trial=" << trial << " shift=" << shift[0] << " z'mu=" << mu.sum() << " z'f=" << p.f.sum());
            CHECK((shift.array() - shift[0]).abs().maxCoeff() <= 1e-12 * (1 + std::abs(shift[0])));
            for (int i = 0; i < n; ++i) CHECK(mu[i] == R.prox(i, phi[i] / gamma, 1.0 / gamma).value);
            // μ = prox(φ/γ) amplifies φ's round-off by 1/γ: that is the attainable accuracy.
            const double attainable = 1e-11 * std::max(1.0, std::abs(p.f.sum())) + 4 * n * 2.2e-16 * phi.lpNorm<Eigen::Infinity>() / gamma;
            CHECK(std::abs(mu.sum() - p.f.sum()) <= attainable);
        }
    }
}

TEST_CASE("balance_kernel_mode: plateau of roots takes its midpoint", "[control][kernel]") {
    const int n = 20;
    std::mt19937 rng(4);
    RingData d = ring_data(2, n, 0.0, 1.0, 0.0);  // zᵀf = 0
    const double lambda = 0.5;
    const ControlProblem p = ring_problem(d, lambda);
    for (double gamma : {1.0, 1e-3}) {
        const Vector phi0 = random_vector(rng, n, -0.1, 0.1);
        Vector phi = phi0, mu(n);
        balance_kernel_mode(p, phi, mu, gamma);
        // All μ = 0 exactly for c in [max(−λw − φ0), min(λw − φ0)]: the midpoint is chosen.
        const double left = (-lambda * d.weights - phi0).maxCoeff(), right = (lambda * d.weights - phi0).minCoeff();
        REQUIRE(left < right);
        INFO("gamma=" << gamma << " c=" << (phi - phi0)[0] << " plateau=[" << left << ", " << right << "]");
        CHECK(mu.lpNorm<Eigen::Infinity>() == 0.0);
        CHECK((phi - phi0)[0] == Approx(0.5 * (left + right)).margin(1e-10));
    }
}

TEST_CASE("balance_kernel_mode: bounds that cannot absorb z^T f throw", "[control][kernel]") {
    const int n = 12;
    const RingData d = ring_data(3, n, -0.3, 0.5, 0.0);  // zᵀf < 0
    ControlProblem p = make_problem(ring_laplacian(d.edge), d.W, d.f, d.y_d,
                                    std::make_shared<BoundedMeasureNorm>(0.5, d.weights, Vector::Zero(n),
                                                                         Vector::Constant(n, kInfinity)));
    p.kernel = Vector::Ones(n);
    Vector phi = Vector::Zero(n), mu = Vector::Zero(n);
    CHECK_THROWS_AS(balance_kernel_mode(p, phi, mu, 0.1), std::runtime_error);
    CholmodBackend b;
    CHECK_THROWS(solve(p, b));  // runtime_error from the balance, or invalid_argument from check()
}

TEST_CASE("ring Laplacian with nonnegative cones only: sum balances, bounds hold", "[control][kernel]") {
    const int n = 40;
    const RingData d = ring_data(6, n, 0.1, 0.5, 0.5);
    ControlProblem p = make_problem(ring_laplacian(d.edge), d.W, d.f, d.y_d,
                                    std::make_shared<BoundedMeasureNorm>(0.3, d.weights, Vector::Zero(n),
                                                                         Vector::Constant(n, kInfinity)));
    p.kernel = Vector::Ones(n);
    CholmodBackend b;
    const SolveResult r = solve(p, b);
    check_solution(p, r);
    CHECK(r.mu.minCoeff() >= 0.0);
}

TEST_CASE("ring Laplacian: independent FISTA solve of the pre-dual agrees", "[control][kernel]") {
    // K = A W⁻¹ Aᵀ is singular along z, but the box keeps the pre-dual bounded and u, μ are
    // unique (the primal is strictly convex in u): compare those, and Kφ.
    const int n = 40;
    const RingData d = ring_data(5, n, 0.15, 1.0, 1.0);
    const double lambda = 0.5;
    const ControlProblem p = ring_problem(d, lambda);
    CholmodBackend b;
    const SolveResult r = solve(p, b);
    check_solution(p, r);
    const DenseDualSolution ref = fista_box_qp(p, -lambda * d.weights, lambda * d.weights, 2000000, 1e-12);
    INFO("fista iterations " << ref.iterations << " projected gradient " << ref.projected_gradient);
    REQUIRE(ref.projected_gradient <= 1e-10);
    CHECK((r.mu - ref.mu).lpNorm<Eigen::Infinity>() <= 1e-6 * std::max(1.0, ref.mu.lpNorm<Eigen::Infinity>()));
    CHECK((r.u - ref.u).lpNorm<Eigen::Infinity>() <= 1e-6 * std::max(1.0, ref.u.lpNorm<Eigen::Infinity>()));
    CHECK(objective(p, ref.u, ref.mu) == Approx(r.certificate.primal).epsilon(1e-9));
}

TEST_CASE("non-constant kernel vector: A = S L S, z = S^-1 1", "[control][kernel]") {
    const int n = 30;
    std::mt19937 rng(77);
    const RingData d = ring_data(9, n, 0.2, 1.0, 1.0);
    const Vector s = random_vector(rng, n, 0.5, 2.0);
    const SparseMatrix L = ring_laplacian(d.edge);
    const SparseMatrix A = s.asDiagonal() * SparseMatrix(L * s.asDiagonal());
    ControlProblem p = make_problem(A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(0.4, d.weights));
    const Vector z = s.cwiseInverse();
    p.kernel = z;
    REQUIRE_NOTHROW(p.check());
    CholmodBackend b;
    EigenUnreducedBackend e;
    for (LinearSolverBackend* be : {static_cast<LinearSolverBackend*>(&b), static_cast<LinearSolverBackend*>(&e)}) {
        const SolveResult r = solve(p, *be);
        const Certificate& c = r.certificate;
        INFO(r.backend << " primal=" << c.primal << " gap=" << c.gap << " kkt=" << c.kkt_residual());
        CHECK(r.converged);
        CHECK(c.relative_gap() <= 1e-9);
        CHECK(c.kkt_residual() <= 1e-10);
        CHECK(std::abs(z.dot(r.mu) - z.dot(p.f)) <= 1e-11 * std::max(1.0, z.dot(p.f.cwiseAbs())));
        CHECK(std::abs(z.dot(p.W.cwiseProduct(r.u - p.target()))) <= 1e-10);
    }
    // balance on a random φ with this z
    Vector phi = random_vector(rng, n, -1, 1), mu(n);
    const Vector phi0 = phi;
    balance_kernel_mode(p, phi, mu, 0.05);
    const Vector c = (phi - phi0).cwiseQuotient(z);
    CHECK((c.array() - c[0]).abs().maxCoeff() <= 1e-12 * (1 + std::abs(c[0])));
    CHECK(std::abs(z.dot(mu) - z.dot(p.f)) <= 1e-11 * std::max(1.0, std::abs(z.dot(p.f))));
}

// ---- Regressions: once-reported failures (kernel plateau unbounded on one side; round-off
// outside the bounds at a grounded index), fixed and kept as ordinary tests --------------

TEST_CASE("positive cones only on a closed ring with zero total: no cone, finite phi", "[control][kernel]") {
    // Genus-1 analogue with the §8.2 positive-cone variant: zᵀμ = zᵀf = 0 and μ ≥ 0 force μ = 0.
    // h(c) = zᵀμ(φ + cz) − zᵀf vanishes for every c below some c₀ (a half-infinite plateau).
    // kernel_mode.cpp takes the "midpoint" of [−1e30-ish, c₀] (lines 80–88), shifting φ by
    // ~ −6e29; solve then reports converged = true with a KKT residual ~1e18.
    const int n = 20;
    std::mt19937 rng(3);
    Vector f = random_vector(rng, n, -0.01, 0.01);
    f.array() -= f.mean();
    const Vector W = random_vector(rng, n, 0.5, 1.5), edge = random_vector(rng, n, 0.5, 2.0);
    ControlProblem p = make_problem(ring_laplacian(edge), W, f, Vector::Zero(n),
                                    std::make_shared<BoundedMeasureNorm>(0.5, Vector::Ones(n), Vector::Zero(n),
                                                                         Vector::Constant(n, kInfinity)));
    p.kernel = Vector::Ones(n);

    Vector phi = Vector::Zero(n), mu(n);
    balance_kernel_mode(p, phi, mu, 1.0);
    INFO("balance shift from phi = 0: " << phi[0]);
    CHECK(std::abs(phi[0]) <= 10.0);  // any c ≤ c₀ balances; a finite, O(λw) one is expected
    CHECK(mu.lpNorm<Eigen::Infinity>() == 0.0);

    CholmodBackend b;
    const SolveResult r = solve(p, b);
    INFO("converged=" << r.converged << " kkt=" << r.certificate.kkt_residual() << " gap=" << r.certificate.gap
                      << " |phi|=" << r.phi.lpNorm<Eigen::Infinity>() << " |mu|=" << r.mu.lpNorm<Eigen::Infinity>());
    CHECK(r.converged);
    CHECK(r.certificate.kkt_residual() <= 1e-10);
    CHECK(r.certificate.gap <= 1e-12);
    CHECK(r.mu.lpNorm<Eigen::Infinity>() <= 1e-15);
    // A solve that reports convergence must have a small residual.
    if (r.converged) CHECK(r.certificate.kkt_residual() <= 1e-8);
}

TEST_CASE("bounded cones on a ring, every index pinned: certificate stays finite", "[control][kernel]") {
    // Bounds [0, 0.5], zᵀf = 4.5 = 9 × 0.5: the optimum pins nine indices at the upper bound and
    // one at 0, so every prox slope is 0 and linearize() grounds index 0 (semismooth_newton.cpp
    // line 82: a[0] = 0). μ_0 then comes from the state equation and ends 1 ulp above its bound
    // (0.5 + 2.2e-16): R(μ) = +∞, so primal = gap = +∞ and relative_gap() = NaN although
    // converged = true and the KKT residual is 2e-16.
    const int n = 10;
    std::mt19937 rng(3);
    (void)random_vector(rng, n, -1, 1);  // (the second draw of this seed is the reproducer)
    Vector f = random_vector(rng, n, -1, 1);
    f.array() += 0.9 * 0.5 - f.mean();
    ControlProblem p = make_problem(ring_laplacian(Vector::Ones(n)), Vector::Ones(n), f, Vector::Zero(n),
                                    std::make_shared<BoundedMeasureNorm>(0.3, Vector::Ones(n), Vector::Zero(n),
                                                                         Vector::Constant(n, 0.5)));
    p.kernel = Vector::Ones(n);
    CholmodBackend b;
    const SolveResult r = solve(p, b);
    INFO("converged=" << r.converged << " primal=" << r.certificate.primal << " gap=" << r.certificate.gap
                      << " kkt=" << r.certificate.kkt_residual() << " max mu - 0.5 = " << r.mu.maxCoeff() - 0.5
                      << " min mu = " << r.mu.minCoeff());
    CHECK(r.converged);
    CHECK(r.certificate.kkt_residual() <= 1e-10);
    CHECK(std::isfinite(r.certificate.primal));
    CHECK(r.certificate.relative_gap() <= 1e-9);
    CHECK(r.mu.maxCoeff() <= 0.5);
    CHECK(r.mu.minCoeff() >= 0.0);
}
