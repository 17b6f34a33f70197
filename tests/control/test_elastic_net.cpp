// control::ElasticNet (src/control/elastic_net.hpp), the class of doc/tutorials/adding-a-regularizer.md:
// its prox, slope and conjugate by brute force, certified solves with both kinds of backend, and
// the limit β → 0, which must give the measure-norm optimum.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "control/elastic_net.hpp"
#include "test_problems.hpp"

using namespace madcones::control;
using namespace madcones::control::testing;

namespace {

// r(μ) by definition, for the brute-force checks.
double minimise_1d(const std::function<double(double)>& g, double lo, double hi) {
    double best = lo, fbest = g(lo);
    for (int k = 1; k <= 200000; ++k) {
        const double x = lo + (hi - lo) * k / 200000.0;
        if (const double fx = g(x); fx < fbest) fbest = fx, best = x;
    }
    return best;
}

void check_certified(const SolveResult& r) {
    const Certificate& c = r.certificate;
    INFO(r.backend << " solves=" << r.linear_solves << " primal=" << c.primal << " gap=" << c.gap
                   << " kkt=" << c.kkt_residual());
    CHECK(r.converged);
    CHECK(c.gap >= -1e-12);
    CHECK(c.relative_gap() <= 1e-9);
    CHECK(c.kkt_residual() <= 1e-10);
}

}  // namespace

TEST_CASE("elastic net: prox, slope, conjugate and dual projection", "[control][regularizer][elastic-net]") {
    // Index 0 has both terms, index 1 is a pure measure norm (m = 0), index 2 pure quadratic (w = 0).
    const ElasticNet R(0.7, (Vector(3) << 1.0, 1.0, 0.0).finished(), 0.3, (Vector(3) << 1.0, 0.0, 2.0).finished());
    for (int i = 0; i < 3; ++i)
        for (double t : {0.1, 1.0, 4.0})
            for (double v = -5.0; v <= 5.0; v += 0.173) {
                const ProxValue p = R.prox(i, v, t);
                const double brute = minimise_1d([&](double m) { return t * R.value(i, m) + 0.5 * (m - v) * (m - v); }, -6, 6);
                CHECK(p.value == Approx(brute).margin(1e-4));
                CHECK(p.slope >= 0.0);
                CHECK(p.slope <= 1.0);
                const double h = 1e-6, c = 0.7 * (i < 2);
                if (std::abs(std::abs(v) - t * c) > 1e-4)
                    CHECK(p.slope == Approx((R.prox(i, v + h, t).value - R.prox(i, v - h, t).value) / (2 * h)).margin(1e-6));
            }
    for (int i = 0; i < 3; ++i)
        for (double phi = -3.0; phi <= 3.0; phi += 0.29) {
            // r*(φ) = sup_μ φμ − r(μ), by brute force over a range that contains the maximiser.
            const double arg = minimise_1d([&](double m) { return R.value(i, m) - phi * m; }, -20, 20);
            const double brute = phi * arg - R.value(i, arg);
            const double exact = R.conjugate(i, phi);
            if (i == 1 && std::abs(phi) > 0.7) CHECK(exact == kInfinity);  // outside the measure norm's box
            else CHECK(exact == Approx(brute).margin(1e-6));
            const double q = R.project_dual(i, phi);
            CHECK(std::isfinite(R.conjugate(i, q)));
            if (std::isfinite(exact)) CHECK(q == phi);
        }
    // Fenchel–Young holds with equality at μ = prox(v), φ = v − μ (the certificate's terms vanish);
    // φ is projected as the certificate does, since v − μ can leave the box |φ| ≤ c by one ulp.
    for (int i = 0; i < 3; ++i)
        for (double v = -4.0; v <= 4.0; v += 0.37) {
            const double mu = R.prox(i, v, 1.0).value, phi = R.project_dual(i, v - mu);
            CHECK(R.value(i, mu) + R.conjugate(i, phi) - mu * phi == Approx(0.0).margin(1e-12));
        }
    CHECK_THROWS_AS(ElasticNet(-1.0, Vector::Ones(2), 0.1, Vector::Ones(2)), std::invalid_argument);
    CHECK_THROWS_AS(ElasticNet(1.0, Vector::Ones(2), 0.1, Vector::Ones(3)), std::invalid_argument);
}

TEST_CASE("elastic net: certified solves, and β → 0 is the measure norm", "[control][regularizer][elastic-net]") {
    const SpdData d = spd_data(5);
    const double alpha = 1.0;
    const Vector m = d.W.cwiseInverse();  // the density's L² norm, as the tutorial uses it
    auto solve_with = [&](std::shared_ptr<const Regularizer> R, LinearSolverBackend& b) {
        return solve(make_problem(d.A, d.W, d.f, d.y_d, std::move(R)), b);
    };
    CholmodBackend chol;
    EigenUnreducedBackend lu;
    const SolveResult measure = solve_with(std::make_shared<WeightedMeasureNorm>(alpha, d.weights), chol);
    check_certified(measure);
    double previous = kInfinity;
    for (double beta : {1e-1, 1e-2, 1e-3, 1e-4, 1e-6}) {
        auto R = std::make_shared<ElasticNet>(alpha, d.weights, beta, m);
        const SolveResult rc = solve_with(R, chol), re = solve_with(R, lu);
        check_certified(rc);
        check_certified(re);
        CHECK(rc.certificate.primal == Approx(re.certificate.primal).epsilon(1e-10));
        // R_β ≥ R_0 pointwise, so the optimum lies above the measure norm's and decreases with β,
        // by at most (β/2) Σ m μ₀² (the elastic net's value at the measure-norm optimum).
        const double excess = rc.certificate.primal - measure.certificate.primal;
        const double bound = 0.5 * beta * measure.mu.cwiseAbs2().dot(m);
        INFO("β = " << beta << ": excess " << excess << ", bound " << bound);
        CHECK(excess >= -1e-12);
        CHECK(excess <= bound + 1e-12);
        CHECK(rc.certificate.primal <= previous + 1e-12);
        previous = rc.certificate.primal;
        int support = 0;
        for (int i = 0; i < rc.mu.size(); ++i) support += rc.mu[i] != 0;
        CHECK(support > 0);
        CHECK(support < rc.mu.size());  // still sparse
    }
    // β = 0 exactly: the same problem as the measure norm.
    const SolveResult zero = solve_with(std::make_shared<ElasticNet>(alpha, d.weights, 0.0, m), chol);
    check_certified(zero);
    CHECK(zero.certificate.primal == Approx(measure.certificate.primal).epsilon(1e-10));
    CHECK((zero.mu - measure.mu).cwiseAbs().maxCoeff() <= 1e-8);
}
