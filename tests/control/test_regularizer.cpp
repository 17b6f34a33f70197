// Regularizers against brute force: prox (dense grid + golden section on t·r(μ) + ½(μ − v)²),
// conjugate (sup over μ), project_dual, Fenchel–Young, and the prox slope against central
// finite differences away from kinks.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "control/regularizer.hpp"
#include "test_problems.hpp"

using namespace madcones::control;
using madcones::control::testing::random_vector;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Minimises a convex function h over [a, b] (finite): dense grid, then golden section on the
// bracket around the best grid point.
template <class F>
double brute_minimise(F h, double a, double b, int grid = 4001) {
    if (a == b) return a;
    const double step = (b - a) / (grid - 1);
    int best = 0;
    double hb = h(a);
    for (int k = 1; k < grid; ++k) {
        const double hk = h(a + k * step);
        if (hk < hb) hb = hk, best = k;
    }
    double lo = std::max(a, a + (best - 1) * step), hi = std::min(b, a + (best + 1) * step);
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo), f1 = h(x1), f2 = h(x2);
    for (int k = 0; k < 200 && hi - lo > 1e-15 * (1.0 + std::abs(lo) + std::abs(hi)); ++k) {
        if (f1 <= f2) {
            hi = x2, x2 = x1, f2 = f1;
            x1 = hi - r * (hi - lo), f1 = h(x1);
        } else {
            lo = x1, x1 = x2, f1 = f2;
            x2 = lo + r * (hi - lo), f2 = h(x2);
        }
    }
    // The ends of [a, b] are candidates too (the minimiser of a constrained problem often is one).
    double x = 0.5 * (lo + hi);
    for (double c : {a, b, a + best * step})
        if (h(c) < h(x)) x = c;
    return x;
}

struct Case {
    std::string label;
    std::shared_ptr<const WeightedL1WithBounds> R;
};

std::vector<Case> all_cases() {
    std::mt19937 rng(7);
    const int n = 8;
    Vector w = random_vector(rng, n, 0.3, 2.0);
    w[2] = 0.0;  // zero-weight free site
    Mask excluded(n, 0);
    excluded[5] = 1;
    excluded[2 + 4] = 0;
    const Vector inf = Vector::Constant(n, kInfinity);
    std::vector<Case> cases;
    cases.push_back({"measure norm", std::make_shared<WeightedMeasureNorm>(0.7, w)});
    cases.push_back({"measure norm + exclusion", std::make_shared<WeightedMeasureNorm>(0.7, w, excluded)});
    cases.push_back({"bounded [0,inf)", std::make_shared<BoundedMeasureNorm>(0.5, w, Vector::Zero(n), inf)});
    cases.push_back({"bounded [-pi/2,pi/2]",
                     std::make_shared<BoundedMeasureNorm>(0.5, w, Vector::Constant(n, -kPi / 2), Vector::Constant(n, kPi / 2))});
    cases.push_back({"bounded [0,pi/2] + exclusion",
                     std::make_shared<BoundedMeasureNorm>(1.3, w, Vector::Zero(n), Vector::Constant(n, kPi / 2), excluded)});
    cases.push_back({"box [-1,2]", std::make_shared<BoxConstraint>(Vector::Constant(n, -1.0), Vector::Constant(n, 2.0))});
    cases.push_back({"box [0,inf)", std::make_shared<BoxConstraint>(Vector::Zero(n), inf)});
    cases.push_back({"box (-inf,0.5]", std::make_shared<BoxConstraint>(-inf, Vector::Constant(n, 0.5))});
    // The generic family with bounds that exclude 0 (the conjugate's candidate set then has no 0).
    Vector lo(n), hi(n);
    lo << 0.3, -2.0, -kInfinity, 0.5, -1.0, 0.0, -3.0, 1.0;
    hi << 2.0, -0.4, -0.2, kInfinity, 1.0, 0.0, kInfinity, 1.0;
    cases.push_back({"generic bounds off 0", std::make_shared<WeightedL1WithBounds>(0.8 * w, lo, hi, "generic")});
    return cases;
}

// Sample points v, t used throughout.
std::vector<double> sample_v() {
    std::vector<double> v;
    for (int k = -60; k <= 60; ++k) v.push_back(0.0625 * k + 0.0123);
    for (double x : {0.0, 1e-9, -1e-9, 17.0, -23.0, 1e3, -1e3}) v.push_back(x);
    return v;
}
const std::vector<double> kT = {0.0, 0.05, 0.5, 1.0, 2.7};

}  // namespace

TEST_CASE("prox matches brute-force 1-D minimisation", "[control][regularizer]") {
    for (const auto& c : all_cases()) {
        const auto& R = *c.R;
        for (int i = 0; i < R.size(); ++i) {
            const double lo = R.lower()[i], hi = R.upper()[i];
            for (double t : kT)
                for (double v : sample_v()) {
                    auto h = [&](double mu) { return t * R.value(i, mu) + 0.5 * (mu - v) * (mu - v); };
                    // The minimiser lies in [lo, hi] and between min(v,0) and max(v,0) before clamping.
                    const double a = std::isfinite(lo) ? lo : std::min({v, 0.0, hi}) - 1.0;
                    const double b = std::isfinite(hi) ? hi : std::max({v, 0.0, a}) + 1.0;
                    const double ref = brute_minimise(h, a, b);
                    const ProxValue p = R.prox(i, v, t);
                    INFO(c.label << " i=" << i << " v=" << v << " t=" << t << " prox=" << p.value << " brute=" << ref);
                    REQUIRE(std::isfinite(p.value));
                    CHECK(p.value >= lo);
                    CHECK(p.value <= hi);
                    CHECK(std::abs(p.value - ref) <= 1e-6 * (1.0 + std::abs(v)));
                    // The prox is the exact minimiser: no brute-force point does better.
                    CHECK(h(p.value) <= h(ref) + 1e-12 * (1.0 + v * v));
                    CHECK((p.slope == 0.0 || p.slope == 1.0));
                }
        }
    }
}

TEST_CASE("conjugate matches brute-force sup, +inf outside dom r*", "[control][regularizer]") {
    for (const auto& c : all_cases()) {
        const auto& R = *c.R;
        for (int i = 0; i < R.size(); ++i) {
            const double lo = R.lower()[i], hi = R.upper()[i], ci = R.cost()[i];
            for (int k = -80; k <= 80; ++k) {
                const double phi = 0.05 * k + 0.0071;
                auto neg = [&](double mu) { return -(phi * mu - R.value(i, mu)); };
                // sup over [lo, hi] ∩ [−M, M] for two M: a finite conjugate does not grow with M.
                auto sup_on = [&](double M) {
                    const double a = std::max(lo, -M), b = std::min(hi, M);
                    return -neg(brute_minimise(neg, a, b));
                };
                const double s1 = sup_on(1e2), s2 = sup_on(1e3);
                const double rc = R.conjugate(i, phi);
                INFO(c.label << " i=" << i << " phi=" << phi << " r*=" << rc << " sup(1e2)=" << s1 << " sup(1e3)=" << s2);
                const bool must_be_infinite = (hi == kInfinity && phi > ci) || (lo == -kInfinity && phi < -ci);
                if (must_be_infinite) {
                    CHECK(rc == kInfinity);
                    CHECK(s2 > s1);  // brute force sees the sup grow without bound
                } else {
                    REQUIRE(std::isfinite(rc));
                    CHECK(std::abs(rc - s2) <= 1e-9 * (1.0 + std::abs(rc)));
                    CHECK(std::abs(s2 - s1) <= 1e-9 * (1.0 + std::abs(rc)));
                }
            }
        }
    }
}

TEST_CASE("project_dual lands in dom r* and is the nearest point", "[control][regularizer]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> d(-10.0, 10.0);
    for (const auto& c : all_cases()) {
        const auto& R = *c.R;
        for (int i = 0; i < R.size(); ++i)
            for (int k = 0; k < 400; ++k) {
                const double phi = d(rng);
                const double q = R.project_dual(i, phi);
                INFO(c.label << " i=" << i << " phi=" << phi << " projected=" << q);
                CHECK(std::isfinite(R.conjugate(i, q)));
                CHECK(R.project_dual(i, q) == q);  // idempotent
                if (std::isfinite(R.conjugate(i, phi))) CHECK(q == phi);  // identity on dom r*
                else {
                    // q is on the boundary of dom r*, on the side of φ: one step further is outside.
                    const double beyond = q + (phi > q ? 1e-9 : -1e-9);
                    CHECK(R.conjugate(i, beyond) == kInfinity);
                }
            }
    }
}

TEST_CASE("Fenchel-Young inequality, with equality iff phi in the subdifferential", "[control][regularizer]") {
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> d(-4.0, 4.0);
    std::uniform_int_distribution<int> pick(0, 3);
    for (const auto& c : all_cases()) {
        const auto& R = *c.R;
        for (int i = 0; i < R.size(); ++i) {
            const double lo = R.lower()[i], hi = R.upper()[i];
            int equalities = 0;
            for (int k = 0; k < 2000; ++k) {
                // μ ∈ dom r: at a bound, at 0 (if allowed) or random inside; φ ∈ dom r*.
                double mu = 0.0;
                switch (pick(rng)) {
                    case 0: mu = std::isfinite(lo) ? lo : d(rng); break;
                    case 1: mu = std::isfinite(hi) ? hi : d(rng); break;
                    case 2: mu = (lo <= 0 && hi >= 0) ? 0.0 : d(rng); break;
                    default: mu = d(rng);
                }
                mu = std::clamp(mu, lo, hi);
                const double phi = R.project_dual(i, d(rng));
                const double fy = R.value(i, mu) + R.conjugate(i, phi) - mu * phi;
                const double prox_residual = std::abs(R.prox(i, mu + phi, 1.0).value - mu);
                INFO(c.label << " i=" << i << " mu=" << mu << " phi=" << phi << " FY=" << fy << " |prox(mu+phi)-mu|=" << prox_residual);
                CHECK(fy >= -1e-12);
                const bool equal = fy <= 1e-10, subgradient = prox_residual <= 1e-10;
                CHECK(equal == subgradient);
                equalities += equal;
            }
            // And pairs built to satisfy φ ∈ ∂r(μ): μ = prox(v), φ = v − μ.
            for (int k = 0; k < 500; ++k) {
                const double v = 1.5 * d(rng);
                // φ = v − μ equals ±c to round-off where μ is free; project_dual (as the
                // certificate does) removes the ulp that would put it outside dom r*.
                const double mu = R.prox(i, v, 1.0).value, phi = R.project_dual(i, v - mu);
                const double fy = R.value(i, mu) + R.conjugate(i, phi) - mu * phi;
                INFO(c.label << " i=" << i << " v=" << v << " mu=" << mu << " phi=" << phi << " FY=" << fy);
                CHECK(std::abs(fy) <= 1e-12 * (1.0 + std::abs(v) * std::abs(v)));
                CHECK(std::abs(R.prox(i, mu + phi, 1.0).value - mu) <= 1e-14 * (1.0 + std::abs(v)));
            }
            (void)equalities;
        }
    }
}

TEST_CASE("Fenchel-Young gap summed over indices", "[control][regularizer]") {
    std::mt19937 rng(17);
    for (const auto& c : all_cases()) {
        const auto& R = *c.R;
        const int n = R.size();
        Vector v = random_vector(rng, n, -3, 3), mu(n), phi(n);
        for (int i = 0; i < n; ++i) {
            mu[i] = R.prox(i, v[i], 1.0).value;
            phi[i] = R.project_dual(i, v[i] - mu[i]);
        }
        INFO(c.label);
        CHECK(std::abs(R.fenchel_young_gap(mu, phi)) <= 1e-12);
        CHECK(std::abs(R.total_value(mu) + R.total_conjugate(phi) - mu.dot(phi) - R.fenchel_young_gap(mu, phi)) <= 1e-12);
    }
}

TEST_CASE("prox slope matches central finite differences away from kinks", "[control][regularizer]") {
    const double h = 1e-6;
    for (const auto& c : all_cases()) {
        const auto& R = *c.R;
        for (int i = 0; i < R.size(); ++i) {
            const double lo = R.lower()[i], hi = R.upper()[i];
            for (double t : kT) {
                const double thr = t * R.cost()[i];
                std::vector<double> kinks = {thr, -thr};
                for (double b : {lo, hi})
                    if (std::isfinite(b)) kinks.insert(kinks.end(), {b + thr, b - thr, b});
                for (double v : sample_v()) {
                    bool near = false;
                    for (double k : kinks) near = near || std::abs(v - k) < 1e-4;
                    if (near) continue;
                    const double fd = (R.prox(i, v + h, t).value - R.prox(i, v - h, t).value) / (2 * h);
                    const double slope = R.prox(i, v, t).slope;
                    INFO(c.label << " i=" << i << " v=" << v << " t=" << t << " slope=" << slope << " fd=" << fd);
                    CHECK(std::abs(slope - fd) <= 1e-6);
                }
            }
        }
    }
}

TEST_CASE("named regularizers: free sites, exclusion, construction errors", "[control][regularizer]") {
    Vector w(4);
    w << 1.0, 0.0, 2.0, 0.0;
    Mask ex = {0, 0, 1, 1};
    const WeightedMeasureNorm R(0.5, w, ex);
    // index 1: zero weight, not excluded: a free site (r = 0 on ℝ, r* = indicator of {0}).
    CHECK(R.value(1, 123.0) == 0.0);
    CHECK(R.prox(1, -3.25, 2.0).value == -3.25);
    CHECK(R.prox(1, -3.25, 2.0).slope == 1.0);
    CHECK(R.conjugate(1, 0.0) == 0.0);
    CHECK(R.conjugate(1, 1e-12) == kInfinity);
    CHECK(R.project_dual(1, 5.0) == 0.0);
    // index 2/3: excluded: μ = 0 only, r* = 0 everywhere, every φ is dual feasible.
    for (int i : {2, 3}) {
        CHECK(R.value(i, 0.0) == 0.0);
        CHECK(R.value(i, 1e-12) == kInfinity);
        CHECK(R.prox(i, 7.0, 0.1).value == 0.0);
        CHECK(R.prox(i, 7.0, 0.1).slope == 0.0);
        CHECK(R.conjugate(i, -40.0) == 0.0);
        CHECK(R.project_dual(i, -40.0) == -40.0);
    }
    // index 0: soft threshold at λw = 0.5.
    CHECK(R.prox(0, 0.75, 1.0).value == Approx(0.25));
    CHECK(R.prox(0, 0.4, 1.0).value == 0.0);
    CHECK(R.conjugate(0, 0.5) == 0.0);
    CHECK(R.conjugate(0, 0.5000001) == kInfinity);

    CHECK_THROWS_AS(WeightedMeasureNorm(0.0, w), std::invalid_argument);
    CHECK_THROWS_AS(WeightedMeasureNorm(-1.0, w), std::invalid_argument);
    CHECK_THROWS_AS(WeightedMeasureNorm(0.5, w, Mask(3, 0)), std::invalid_argument);
    CHECK_THROWS_AS(WeightedMeasureNorm(0.5, -w.array() - 1.0), std::invalid_argument);
    CHECK_THROWS_AS(BoxConstraint(Vector::Constant(4, 1.0), Vector::Zero(4)), std::invalid_argument);
    CHECK_THROWS_AS(BoxConstraint(Vector::Zero(3), Vector::Zero(4)), std::invalid_argument);
    CHECK(R.name() == "weighted measure norm");
    CHECK(R.size() == 4);
}
