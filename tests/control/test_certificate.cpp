// The optimality certificate on a small SPD problem (1-D Dirichlet Laplacian, n = 50): solves
// with both backends, an independent FISTA solve of the pre-dual box QP, and the algebra of
// the stable gap formula at arbitrary (non-optimal) points.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <random>

#include "control/backend_factory.hpp"
#include "control/certificate.hpp"
#include "control/cholmod_backend.hpp"
#include "control/eigen_backend.hpp"
#include "control/semismooth_newton.hpp"
#include "test_problems.hpp"

using namespace madcones::control;
using namespace madcones::control::testing;

TEST_CASE("certificate after solve: SPD problem, CHOLMOD and unreduced backends", "[control][certificate]") {
    const double lambda = GENERATE(0.1, 1.0, 10.0);
    const unsigned seed = GENERATE(1u, 2u);
    const SpdData d = spd_data(seed);
    const int n = d.f.size();
    auto R = std::make_shared<WeightedMeasureNorm>(lambda, d.weights);
    const ControlProblem p = make_problem(d.A, d.W, d.f, d.y_d, R);

    CholmodBackend chol;
    EigenUnreducedBackend lu;
    const SolveResult rc = solve(p, chol);
    const SolveResult re = solve(p, lu);
    const DenseDualSolution ref = fista_box_qp(p, -lambda * d.weights, lambda * d.weights);

    int cones = 0;
    for (int i = 0; i < n; ++i) cones += rc.mu[i] != 0.0;
    INFO("lambda=" << lambda << " seed=" << seed << " cones=" << cones << " linear solves cholmod=" << rc.linear_solves
                   << " eigen=" << re.linear_solves << " fista iterations=" << ref.iterations
                   << " fista projected gradient=" << ref.projected_gradient);
    CHECK(rc.backend == "cholmod");
    CHECK(re.backend == "eigen");
    for (const SolveResult* r : {&rc, &re}) {
        const Certificate& c = r->certificate;
        INFO(r->backend << ": primal=" << c.primal << " dual=" << c.dual << " gap=" << c.gap << " naive=" << c.gap_naive
                        << " rel=" << c.relative_gap() << " kkt=" << c.kkt_residual());
        CHECK(r->converged);
        CHECK(c.gap >= -1e-12);
        CHECK(std::abs(c.gap - c.gap_naive) <= 1e-12 * std::max(1.0, std::abs(c.primal)));
        CHECK(c.relative_gap() <= 1e-9);
        CHECK(c.kkt_residual() <= 1e-10);
        CHECK(c.primal == Approx(objective(p, r->u, r->mu)).epsilon(1e-14));
        // The result really is a solution of the constraint A u = f − μ and carries μ = g − Kφ.
        CHECK((p.A * r->u - p.f + r->mu).lpNorm<Eigen::Infinity>() <= 1e-10);
        // Dual feasibility of the returned φ (no projection needed at the optimum).
        for (int i = 0; i < n; ++i) CHECK(std::abs(r->phi[i]) <= lambda * d.weights[i] * (1 + 1e-12));
    }
    CHECK(std::abs(rc.certificate.primal - re.certificate.primal) <= 1e-10 * std::abs(rc.certificate.primal));
    CHECK((rc.mu - re.mu).lpNorm<Eigen::Infinity>() <= 1e-9);

    // Independent solve of the same convex problem.
    REQUIRE(ref.projected_gradient <= 1e-11);
    const double phi_scale = std::max(1.0, ref.phi.lpNorm<Eigen::Infinity>());
    CHECK((rc.phi - ref.phi).lpNorm<Eigen::Infinity>() <= 1e-6 * phi_scale);
    CHECK((rc.mu - ref.mu).lpNorm<Eigen::Infinity>() <= 1e-6 * std::max(1.0, ref.mu.lpNorm<Eigen::Infinity>()));
    CHECK((rc.u - ref.u).lpNorm<Eigen::Infinity>() <= 1e-6 * std::max(1.0, ref.u.lpNorm<Eigen::Infinity>()));
    CHECK(objective(p, ref.u, ref.mu) == Approx(rc.certificate.primal).epsilon(1e-9));
    // The support agrees wherever FISTA's μ is clearly nonzero.
    for (int i = 0; i < n; ++i)
        if (std::abs(ref.mu[i]) > 1e-6) CHECK(rc.mu[i] * ref.mu[i] > 0);
}

namespace {
// Independent dense evaluation of primal and pre-dual (no engine code except r and r*).
struct PrimalDual {
    double primal, dual;
};
PrimalDual dense_primal_dual(const ControlProblem& p, const Vector& u, const Vector& phi, const Vector& mu) {
    const Eigen::MatrixXd A(p.A);
    const Eigen::MatrixXd K = A * p.W.cwiseInverse().asDiagonal() * A.transpose();
    const Vector e = u - p.target();
    const Vector g = p.f - A * p.target();
    double Rmu = 0, Rstar = 0;
    for (int i = 0; i < p.size(); ++i) {
        Rmu += p.regularizer->value(i, mu[i]);
        Rstar += p.regularizer->conjugate(i, phi[i]);
    }
    return {0.5 * e.dot(p.W.asDiagonal() * e) + Rmu, g.dot(phi) - 0.5 * phi.dot(K * phi) - Rstar};
}
}  // namespace

TEST_CASE("stable gap formula equals primal - dual at arbitrary points", "[control][certificate]") {
    std::mt19937 rng(99);
    const SpdData d = spd_data(3);
    const int n = d.f.size();
    const double lambda = 0.7;
    const double pi2 = 1.5707963267948966;
    std::vector<std::shared_ptr<const WeightedL1WithBounds>> regs = {
        std::make_shared<WeightedMeasureNorm>(lambda, d.weights),
        std::make_shared<BoundedMeasureNorm>(lambda, d.weights, Vector::Constant(n, -pi2), Vector::Constant(n, pi2)),
        std::make_shared<BoundedMeasureNorm>(lambda, d.weights, Vector::Zero(n), Vector::Constant(n, kInfinity)),
        std::make_shared<BoxConstraint>(Vector::Constant(n, -0.5), Vector::Constant(n, 2.0)),
    };
    for (const auto& R : regs) {
        const ControlProblem p = make_problem(d.A, d.W, d.f, d.y_d, R);
        for (int trial = 0; trial < 20; ++trial) {
            // Random μ ∈ dom R, random u (not satisfying the state equation), random φ ∈ dom R*.
            Vector mu = random_vector(rng, n, -3, 3), u = random_vector(rng, n, -5, 5), phi = random_vector(rng, n, -3, 3);
            for (int i = 0; i < n; ++i) {
                mu[i] = std::clamp(mu[i], R->lower()[i], R->upper()[i]);
                phi[i] = R->project_dual(i, phi[i]);
            }
            const Certificate c = certify(p, u, phi, mu);
            const PrimalDual ref = dense_primal_dual(p, u, phi, mu);
            const double scale = std::abs(ref.primal) + std::abs(ref.dual);
            INFO(R->name() << " trial " << trial << " primal=" << c.primal << " dual=" << c.dual << " gap=" << c.gap
                           << " naive=" << c.gap_naive);
            CHECK(c.primal == Approx(ref.primal).epsilon(1e-13));
            CHECK(std::abs(c.dual - ref.dual) <= 1e-13 * scale);
            CHECK(std::abs(c.gap - (ref.primal - ref.dual)) <= 1e-12 * scale);
            CHECK(std::abs(c.gap - c.gap_naive) <= 1e-12 * scale);
            CHECK(c.fenchel_young == Approx(R->fenchel_young_gap(mu, phi)).margin(1e-12));
            CHECK(c.state_residual == Approx((p.A * u - p.f + mu).lpNorm<Eigen::Infinity>()));

            // A dual-infeasible φ is projected first: the formula still equals primal − dual there.
            const Vector phi_bad = 3.0 * random_vector(rng, n, -3, 3);
            Vector phi_proj(n);
            for (int i = 0; i < n; ++i) phi_proj[i] = R->project_dual(i, phi_bad[i]);
            const Certificate cb = certify(p, u, phi_bad, mu);
            const PrimalDual rb = dense_primal_dual(p, u, phi_proj, mu);
            CHECK(std::isfinite(cb.dual));
            CHECK(std::abs(cb.gap - (rb.primal - rb.dual)) <= 1e-12 * (std::abs(rb.primal) + std::abs(rb.dual)));

            // Weak duality at a primal-feasible point: u solves A u = f − μ exactly (dense LU).
            const Eigen::MatrixXd A(p.A);
            const Vector uf = A.partialPivLu().solve(p.f - mu);
            const Certificate cf = certify(p, uf, phi, mu);
            CHECK(cf.gap >= -1e-12 * (std::abs(cf.primal) + std::abs(cf.dual)));
            CHECK(cf.gap_naive >= -1e-10 * (std::abs(cf.primal) + std::abs(cf.dual)));
        }
    }
}

TEST_CASE("non-symmetric A (convection-diffusion): backends agree, certificate holds", "[control][certificate]") {
    // A = Dirichlet Laplacian + upwind convection: not symmetric, so K = A W⁻¹ Aᵀ ≠ A W⁻¹ A.
    const int n = 40;
    const SpdData d = spd_data(12, n);
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < n; ++i) {
        t.emplace_back(i, i, 0.8);
        if (i > 0) t.emplace_back(i, i - 1, -0.8);
    }
    SparseMatrix C(n, n);
    C.setFromTriplets(t.begin(), t.end());
    const SparseMatrix A = d.A + C;
    const double lambda = 0.5;
    const ControlProblem p = make_problem(A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(lambda, d.weights));
    CholmodBackend chol;
    EigenUnreducedBackend lu;
    const SolveResult rc = solve(p, chol), re = solve(p, lu);
    for (const SolveResult* r : {&rc, &re}) {
        INFO(r->backend << " gap=" << r->certificate.gap << " kkt=" << r->certificate.kkt_residual());
        CHECK(r->converged);
        CHECK(r->certificate.relative_gap() <= 1e-9);
        CHECK(r->certificate.kkt_residual() <= 1e-10);
    }
    CHECK(rc.certificate.primal == Approx(re.certificate.primal).epsilon(1e-10));
    const DenseDualSolution ref = fista_box_qp(p, -lambda * d.weights, lambda * d.weights);
    REQUIRE(ref.projected_gradient <= 1e-11);
    CHECK((rc.mu - ref.mu).lpNorm<Eigen::Infinity>() <= 1e-6 * std::max(1.0, ref.mu.lpNorm<Eigen::Infinity>()));
}

TEST_CASE("warm start from the optimum: Stage II needs no step", "[control][certificate]") {
    const SpdData d = spd_data(2);
    const ControlProblem p = make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(1.0, d.weights));
    CholmodBackend b;
    const SolveResult r = solve(p, b);
    REQUIRE(r.converged);
    SolverOptions o;
    o.gammas.clear();
    CholmodBackend b2;
    const SolveResult w = solve(p, b2, o, InitialGuess{Vector(), r.phi, r.mu});
    CHECK(w.converged);
    CHECK(w.linear_solves == 0);
    CHECK(w.certificate.primal == Approx(r.certificate.primal).epsilon(1e-14));
    // A full continuation from the optimum stays there.
    CholmodBackend b3;
    const SolveResult wf = solve(p, b3, SolverOptions{}, InitialGuess{Vector(), r.phi, r.mu});
    CHECK(wf.converged);
    CHECK(wf.certificate.primal == Approx(r.certificate.primal).epsilon(1e-12));
}

TEST_CASE("ControlProblem::check rejects inconsistent problems", "[control][certificate]") {
    const SpdData d = spd_data(1, 6);
    auto R = std::make_shared<WeightedMeasureNorm>(1.0, d.weights);
    const ControlProblem good = make_problem(d.A, d.W, d.f, d.y_d, R);
    REQUIRE_NOTHROW(good.check());
    ControlProblem p = good;
    p.W[2] = -1e-3;  // zeros are allowed (masks), negative weights are not
    CHECK_THROWS_AS(p.check(), std::invalid_argument);
    p = good;
    p.y_target = Vector::Zero(5);
    CHECK_THROWS_AS(p.check(), std::invalid_argument);
    p = good;
    p.regularizer = std::make_shared<WeightedMeasureNorm>(1.0, Vector::Ones(5));
    CHECK_THROWS_AS(p.check(), std::invalid_argument);
    p = good;
    p.kernel = Vector::Ones(6);  // the Dirichlet Laplacian has no kernel
    CHECK_THROWS_AS(p.check(), std::invalid_argument);
    p = good;
    p.f[0] = std::nan("");
    CHECK_THROWS_AS(p.check(), std::invalid_argument);
    p = good;
    p.y_target = Vector();  // empty target means zero
    CHECK_NOTHROW(p.check());
    CHECK(p.target().isZero());
}

TEST_CASE("zero tracking weights: the unreduced backend solves and certifies, the ε → 0 limit agrees",
          "[control][certificate][mask]") {
    // W_i = 0 at every fifth index (a distortion mask): the pre-dual gains (Aᵀφ)_i = 0 there.
    const bool ring = GENERATE(false, true);
    SpdData d = spd_data(7, 40);
    ControlProblem p = make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(0.3, d.weights));
    if (ring) {
        p.A = ring_laplacian(Vector::Ones(40));
        p.f.array() -= p.f.mean() - 0.2;  // a kernel problem with a non-trivial balance
        p.kernel = Vector::Ones(40);
    }
    for (int i = 0; i < 40; i += 5) p.W[i] = 0.0;
    INFO((ring ? "ring (kernel)" : "Dirichlet"));
    REQUIRE(p.has_zero_weights());
    CHECK(resolve_backend("auto", p) == "eigen");
    CholmodBackend cholmod;
    CHECK_THROWS_WITH(solve(p, cholmod), Catch::Contains("--backend eigen"));

    EigenUnreducedBackend eigen;
    const SolveResult r = solve(p, eigen);
    REQUIRE(r.converged);
    CHECK(std::abs(r.certificate.gap) <= 1e-9 * std::abs(r.certificate.primal));
    CHECK(r.certificate.kkt_residual() <= 1e-10);
    // The masked rows of the adjoint equation are the constraints (Aᵀφ)_i = 0.
    const Vector At_phi = p.A.transpose() * r.phi;
    for (int i = 0; i < 40; i += 5) CHECK(std::abs(At_phi[i]) <= 1e-10);
    CHECK(objective(p, r.u, r.mu) == Approx(r.certificate.primal).epsilon(1e-12));

    double last_excess = INFINITY;
    for (double eps : {1e-3, 1e-5, 1e-7}) {
        ControlProblem q = p;
        for (int i = 0; i < 40; i += 5) q.W[i] = eps;
        CholmodBackend b;
        const SolveResult s = solve(q, b);
        REQUIRE(s.converged);
        const double excess = s.certificate.primal - r.certificate.primal;
        INFO("ε = " << eps << ": excess " << excess);
        CHECK(excess >= -1e-12);
        CHECK(excess < 0.05 * last_excess);
        last_excess = excess;
    }
    // All weights zero is not a problem.
    p.W.setZero();
    CHECK_THROWS_WITH(p.check(), Catch::Contains("not all zero"));
}
