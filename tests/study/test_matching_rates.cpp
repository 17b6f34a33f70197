// Nearest-cone matching and the convergence-rate fit on constructed data.
#include <catch2/catch.hpp>

#include <cmath>

#include "problems/study/cone_matching.hpp"
#include "problems/study/convergence_rate.hpp"
#include "problems/study/solve_record.hpp"

using namespace madcones::problems::study;

TEST_CASE("cones are matched to the nearest cone of the coarser level", "[study]") {
    Points coarse(3, 3), fine(4, 3);
    coarse << 0, 0, 1,  //
        1, 0, 0,        //
        0, -1, 0;
    // Two cones near coarse cone 1 (a split), one near 0, one near 2.
    fine << 0.9, 0.1, 0,  //
        0.02, 0, 0.99,    //
        1.0, -0.05, 0.0,  //
        0, -0.7, 0;
    const auto m = match_nearest(fine, coarse);
    REQUIRE(m.size() == 4);
    CHECK(m[0].nearest == 1);
    CHECK(m[0].distance == Approx(std::sqrt(0.02)));
    CHECK(m[1].nearest == 0);
    CHECK(m[1].distance == Approx(std::hypot(0.02, 0.01)));
    CHECK(m[2].nearest == 1);
    CHECK(m[2].distance == Approx(0.05));
    CHECK(m[3].nearest == 2);
    CHECK(m[3].distance == Approx(0.3));
    // Nothing to match against: no partner.
    const auto none = match_nearest(fine, Points(0, 3));
    CHECK(none[0].nearest == -1);
    CHECK(std::isinf(none[0].distance));
}

TEST_CASE("match_consecutive matches each level's final cones against the previous level", "[study]") {
    std::vector<SolveRecord> levels(3);
    levels[0].final_cones = {{5, 1.0, {1, 0, 0}}, {9, 1.0, {-1, 0, 0}}};
    levels[1].final_cones = {{7, 1.0, {-0.9, 0, 0}}, {8, 1.0, {1, 0.1, 0}}};
    levels[2].final_cones = {{3, 2.0, {1, 0.12, 0}}};
    match_consecutive(levels);
    CHECK(levels[0].matches.empty());
    REQUIRE(levels[1].matches.size() == 2);
    CHECK(levels[1].matches[0].nearest == 1);
    CHECK(levels[1].matches[1].nearest == 0);
    REQUIRE(levels[2].matches.size() == 1);
    CHECK(levels[2].matches[0].nearest == 1);
    CHECK(levels[2].matches[0].distance == Approx(0.02));
}

TEST_CASE("the rate fit recovers p from x_k = x* + C h_k^p", "[study]") {
    const std::vector<double> h = {0.2, 0.1, 0.05, 0.025, 0.0125};
    for (double p : {1.0, 2.0, 1.5}) {
        std::vector<double> x;
        for (double hk : h) x.push_back(3.0 + 0.7 * std::pow(hk, p));
        const RateFit f = successive_difference_rate(h, x);
        CHECK(f.points == 4);
        CHECK(f.rate == Approx(p).epsilon(1e-10));
        // |x_k − x_{k+1}| = 0.7 (1 − 2^{−p}) h_k^p.
        CHECK(f.constant == Approx(0.7 * (1 - std::pow(2.0, -p))).epsilon(1e-10));
    }
    // Fewer than two usable differences: no rate.
    CHECK(std::isnan(successive_difference_rate({0.2, 0.1}, {1.0, 1.1}).rate));
    CHECK(std::isnan(successive_difference_rate({0.2, 0.1, 0.05}, {1.0, 1.0, 1.0}).rate));
    CHECK(relative_spread({20, 25, 22}) == Approx(0.25));
    CHECK(successive_differences({1.0, 0.5, 0.75}) == std::vector<double>{0.5, 0.25});
}

TEST_CASE("Newton steps per γ come from the history's attempts", "[study]") {
    using R = madcones::control::IterationRecord;
    auto rec = [](int stage, double gamma, int it, double step) {
        R r;
        r.stage = stage;
        r.gamma = gamma;
        r.iteration = it;
        r.step_length = step;
        return r;
    };
    // γ = 1: 2 steps then converged; γ = 0.1 attempt rejected after 1 step, midpoint, retry;
    // Stage II: 1 step.
    const std::vector<R> h = {rec(1, 1, 0, 1),   rec(1, 1, 1, 0.5), rec(1, 1, 2, 0),   rec(1, 0.1, 0, 0.25),
                              rec(1, 0.3, 0, 1), rec(1, 0.3, 1, 0), rec(1, 0.1, 0, 1), rec(1, 0.1, 1, 1),
                              rec(1, 0.1, 2, 1), rec(1, 0.1, 3, 0), rec(2, 0, 0, 1),   rec(2, 0, 1, 0)};
    const auto g = newton_steps_per_gamma(h);
    REQUIRE(g.size() == 5);
    CHECK(g[0].newton_steps == 2);
    CHECK(g[1].gamma == 0.1);
    CHECK(g[1].newton_steps == 1);
    CHECK(g[2].gamma == 0.3);
    CHECK(g[3].newton_steps == 3);
    CHECK(g[4].stage == 2);
    CHECK(g[4].newton_steps == 1);
}
