// Bounds and exclusion masks: feasibility of the solution and monotonicity of the optimum
// (adding constraints never lowers it).
#include <catch2/catch.hpp>

#include <memory>

#include "test_problems.hpp"

using namespace madcones::control;
using namespace madcones::control::testing;

namespace {
constexpr double kPi2 = 1.5707963267948966;

void check_certified(const SolveResult& r) {
    const Certificate& c = r.certificate;
    INFO("primal=" << c.primal << " gap=" << c.gap << " kkt=" << c.kkt_residual() << " solves=" << r.linear_solves);
    CHECK(r.converged);
    CHECK(c.gap >= -1e-12);
    CHECK(c.relative_gap() <= 1e-9);
    CHECK(c.kkt_residual() <= 1e-10);
}
}  // namespace

TEST_CASE("bounded measure norm: lo <= mu <= hi and objective >= unbounded", "[control][bounds]") {
    const SpdData d = spd_data(6);
    const int n = d.f.size();
    const double lambda = 0.3;
    // f scaled up so that the unbounded μ exceeds the bounds somewhere.
    const Vector f = 3.0 * d.f;
    CholmodBackend b0;
    const ControlProblem p0 = make_problem(d.A, d.W, f, d.y_d, std::make_shared<WeightedMeasureNorm>(lambda, d.weights));
    const SolveResult r0 = solve(p0, b0);
    check_certified(r0);
    INFO("unbounded: max mu=" << r0.mu.maxCoeff() << " min mu=" << r0.mu.minCoeff() << " objective=" << r0.certificate.primal);
    REQUIRE(r0.mu.maxCoeff() > 0.5);
    REQUIRE(r0.mu.minCoeff() < -0.5);

    struct Bounds {
        const char* label;
        double lo, hi;
    };
    for (const Bounds& bd : {Bounds{"[0,inf)", 0.0, kInfinity}, Bounds{"[-pi/2,pi/2]", -kPi2, kPi2}, Bounds{"[0,pi/2]", 0.0, kPi2},
                             Bounds{"[-0.5,0.5]", -0.5, 0.5}}) {
        const Vector lo = Vector::Constant(n, bd.lo), hi = Vector::Constant(n, bd.hi);
        const ControlProblem p = make_problem(d.A, d.W, f, d.y_d, std::make_shared<BoundedMeasureNorm>(lambda, d.weights, lo, hi));
        CholmodBackend b;
        EigenUnreducedBackend e;
        const SolveResult r = solve(p, b), re = solve(p, e);
        INFO(bd.label << ": objective=" << r.certificate.primal << " max mu=" << r.mu.maxCoeff() << " min mu=" << r.mu.minCoeff());
        check_certified(r);
        check_certified(re);
        CHECK(r.mu.minCoeff() >= bd.lo);
        CHECK(r.mu.maxCoeff() <= bd.hi);
        CHECK(r.certificate.primal >= r0.certificate.primal * (1 - 1e-12));
        CHECK(r.certificate.primal == Approx(re.certificate.primal).epsilon(1e-10));
    }

    SECTION("box constraint alone (no sparsity term)") {
        const ControlProblem p = make_problem(d.A, d.W, f, d.y_d,
                                              std::make_shared<BoxConstraint>(Vector::Constant(n, -0.5), Vector::Constant(n, 0.5)));
        CholmodBackend b;
        const SolveResult r = solve(p, b);
        check_certified(r);
        CHECK(r.mu.minCoeff() >= -0.5);
        CHECK(r.mu.maxCoeff() <= 0.5);
        // Without the norm the optimum is lower than with it on the same box.
        const ControlProblem pn = make_problem(
            d.A, d.W, f, d.y_d,
            std::make_shared<BoundedMeasureNorm>(lambda, d.weights, Vector::Constant(n, -0.5), Vector::Constant(n, 0.5)));
        CholmodBackend bn;
        const SolveResult rn = solve(pn, bn);
        CHECK(r.certificate.primal <= rn.certificate.primal);
    }
}

TEST_CASE("exclusion mask: mu = 0 where excluded, objective >= unmasked", "[control][bounds]") {
    const SpdData d = spd_data(9);
    const int n = d.f.size();
    const double lambda = 0.3;
    CholmodBackend b0;
    const ControlProblem p0 = make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(lambda, d.weights));
    const SolveResult r0 = solve(p0, b0);
    check_certified(r0);
    // Exclude every other index where the unmasked solution has a cone, plus a block.
    Mask excluded(n, 0);
    int flip = 0, hit = 0;
    for (int i = 0; i < n; ++i)
        if (r0.mu[i] != 0 && (flip++ % 2 == 0)) excluded[i] = 1, ++hit;
    for (int i = 10; i < 15; ++i) excluded[i] = 1;
    REQUIRE(hit > 0);
    const ControlProblem p = make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(lambda, d.weights, excluded));
    CholmodBackend b;
    EigenUnreducedBackend e;
    const SolveResult r = solve(p, b), re = solve(p, e);
    INFO("excluded cones: " << hit << " objective masked=" << r.certificate.primal << " unmasked=" << r0.certificate.primal);
    check_certified(r);
    check_certified(re);
    for (int i = 0; i < n; ++i)
        if (excluded[i]) CHECK(r.mu[i] == 0.0);
    CHECK(r.certificate.primal > r0.certificate.primal);
    CHECK(r.certificate.primal == Approx(re.certificate.primal).epsilon(1e-10));

    SECTION("zero-weight free sites: objective <= weighted, phi = 0 there") {
        Vector w = d.weights;
        for (int i = 0; i < n; i += 7) w[i] = 0.0;
        const ControlProblem pf = make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(lambda, w));
        CholmodBackend bf;
        const SolveResult rf = solve(pf, bf);
        check_certified(rf);
        CHECK(rf.certificate.primal <= r0.certificate.primal);
        // A free site's multiplier vanishes: φ_i = 0 there.
        for (int i = 0; i < n; i += 7) CHECK(std::abs(rf.phi[i]) <= 1e-12);
    }
}
