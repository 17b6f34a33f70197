// The worked example of doc/regularizers.md: an elastic-net term r(μ) = c|μ| + (ε/2)μ², added as
// one Regularizer subclass with no engine change. Its prox has slope 1/(1 + tε) ∈ (0, 1) on the
// free piece (not 0/1), so this also exercises the engine with a smooth-ish regularizer.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "test_problems.hpp"

using namespace madcones::control;
using namespace madcones::control::testing;

namespace {

class ElasticNet : public Regularizer {
public:
    ElasticNet(Vector cost, double epsilon) : c_(std::move(cost)), eps_(epsilon) {}
    int size() const override { return static_cast<int>(c_.size()); }
    std::string name() const override { return "elastic net"; }
    double value(int i, double mu) const override { return c_[i] * std::abs(mu) + 0.5 * eps_ * mu * mu; }
    // r*(φ) = (|φ| − c)₊² / (2ε): finite everywhere.
    double conjugate(int i, double phi) const override {
        const double s = std::max(std::abs(phi) - c_[i], 0.0);
        return s * s / (2 * eps_);
    }
    // prox_{t r}(v) = soft(v, t c) / (1 + t ε), slope 1/(1 + t ε) off the threshold.
    ProxValue prox(int i, double v, double t) const override {
        const double thr = t * c_[i], d = 1.0 + t * eps_;
        if (v > thr) return {(v - thr) / d, 1.0 / d};
        if (v < -thr) return {(v + thr) / d, 1.0 / d};
        return {0.0, 0.0};
    }
    double project_dual(int, double phi) const override { return phi; }  // dom r* = ℝ

private:
    Vector c_;
    double eps_;
};

}  // namespace

TEST_CASE("elastic net: prox, slope and conjugate of the documented example", "[control][regularizer][example]") {
    const ElasticNet R(Vector::Constant(1, 0.7), 0.3);
    for (double t : {0.1, 1.0, 4.0})
        for (double v = -5.0; v <= 5.0; v += 0.173) {
            const ProxValue p = R.prox(0, v, t);
            // Optimality of the prox: v − μ ∈ t ∂r(μ).
            const double g = v - p.value;
            if (p.value != 0) CHECK(g == Approx(t * (0.7 * (p.value > 0 ? 1 : -1) + 0.3 * p.value)).margin(1e-12));
            else CHECK(std::abs(g) <= t * 0.7 + 1e-12);
            const double h = 1e-6;
            if (std::abs(std::abs(v) - t * 0.7) > 1e-4)
                CHECK(p.slope == Approx((R.prox(0, v + h, t).value - R.prox(0, v - h, t).value) / (2 * h)).margin(1e-6));
        }
    // Fenchel–Young with equality on μ = prox(v), φ = v − μ.
    for (double v = -4.0; v <= 4.0; v += 0.37) {
        const double mu = R.prox(0, v, 1.0).value, phi = v - mu;
        CHECK(R.value(0, mu) + R.conjugate(0, phi) - mu * phi == Approx(0.0).margin(1e-12));
        CHECK(R.value(0, 1.3) + R.conjugate(0, phi) - 1.3 * phi >= -1e-12);
    }
}

TEST_CASE("elastic net: the unchanged engine solves and certifies it", "[control][regularizer][example]") {
    const SpdData d = spd_data(5);
    const double lambda = 1.0, eps = 0.05;
    auto R = std::make_shared<ElasticNet>(lambda * d.weights, eps);
    const ControlProblem p = make_problem(d.A, d.W, d.f, d.y_d, R);
    CholmodBackend chol;
    EigenUnreducedBackend lu;
    const SolveResult rc = solve(p, chol), re = solve(p, lu);
    for (const SolveResult* r : {&rc, &re}) {
        const Certificate& c = r->certificate;
        INFO(r->backend << " solves=" << r->linear_solves << " primal=" << c.primal << " gap=" << c.gap << " kkt=" << c.kkt_residual());
        CHECK(r->converged);
        CHECK(c.gap >= -1e-12);
        CHECK(c.relative_gap() <= 1e-9);
        CHECK(c.kkt_residual() <= 1e-10);
    }
    CHECK(rc.certificate.primal == Approx(re.certificate.primal).epsilon(1e-10));
    // Sparsity survives a small ε, and ε → 0 approaches the measure-norm optimum from above.
    int cones = 0;
    for (int i = 0; i < p.size(); ++i) cones += rc.mu[i] != 0;
    CHECK(cones > 0);
    CHECK(cones < p.size());
    CholmodBackend b0;
    const SolveResult r0 = solve(make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(lambda, d.weights)), b0);
    CHECK(rc.certificate.primal >= r0.certificate.primal);
}
