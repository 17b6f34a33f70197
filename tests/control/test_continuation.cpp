// Stage II alone (empty γ schedule) against the full Moreau–Yosida continuation, and Stage II's
// steps against an independent dense primal–dual active-set (PDAS) iteration.
//
// Finding (see the [!mayfail] cases): Stage II alone is plain PDAS with no globalisation. On
// these 1-D problems K = A W⁻¹ Aᵀ is not an M-matrix and PDAS from φ = 0 falls into a cycle
// (period 2 after a few steps) on most instances that need cones, for n ≥ 20 on every instance
// tried. The engine reproduces textbook PDAS exactly, so this is the method, not an
// implementation slip; the continuation is what makes Stage II converge.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <memory>

#include "test_problems.hpp"

using namespace madcones::control;
using namespace madcones::control::testing;

namespace {
int stage_iterations(const SolveResult& r, int stage) {
    int k = 0;
    for (const auto& rec : r.history) k += rec.stage == stage;
    return k;
}

SolverOptions stage2_only() {
    SolverOptions o;
    o.gammas.clear();
    return o;
}

void compare_stage2_alone(const ControlProblem& p, const char* label) {
    CholmodBackend b1, b2;
    const SolveResult rf = solve(p, b1);
    const SolveResult r2 = solve(p, b2, stage2_only());
    int cones = 0;
    for (int i = 0; i < p.size(); ++i) cones += rf.mu[i] != 0;
    INFO(label << ": " << cones << " cones; full continuation " << rf.linear_solves << " linear solves ("
               << stage_iterations(rf, 1) << " Stage I + " << stage_iterations(rf, 2) << " Stage II records), Stage II alone "
               << r2.linear_solves << " linear solves, converged " << r2.converged);
    WARN(label << ": continuation " << rf.linear_solves << " solves, Stage II alone " << r2.linear_solves << " solves"
               << (r2.converged ? "" : " (NOT converged)"));
    CHECK(rf.converged);
    CHECK(r2.converged);
    CHECK(stage_iterations(r2, 1) == 0);
    CHECK(r2.certificate.relative_gap() <= 1e-9);
    CHECK(r2.certificate.kkt_residual() <= 1e-10);
    CHECK(std::abs(r2.certificate.primal - rf.certificate.primal) <= 1e-10 * std::abs(rf.certificate.primal));
    CHECK((r2.mu - rf.mu).lpNorm<Eigen::Infinity>() <= 1e-9);
    CHECK((r2.u - rf.u).lpNorm<Eigen::Infinity>() <= 1e-9);
}

// Textbook PDAS on  max gᵀφ − ½φᵀKφ, |φ| ≤ b  with multiplier μ (Kφ − g + μ = 0): the
// active sets of μ + φ against ±b, then the linear system with φ = ±b on the active and μ = 0
// on the inactive set. Dense, with its own linear algebra; returns the φ iterates.
std::vector<Vector> dense_pdas(const ControlProblem& p, const Vector& b, int steps) {
    const int n = p.size();
    const Eigen::MatrixXd A(p.A);
    const Eigen::MatrixXd K = A * p.W.cwiseInverse().asDiagonal() * A.transpose();
    const Vector g = p.f - A * p.target();
    Vector phi = Vector::Zero(n), mu = Vector::Zero(n);
    std::vector<Vector> out;
    for (int k = 0; k < steps; ++k) {
        Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * n, 2 * n);
        Vector rhs = Vector::Zero(2 * n);
        M.topLeftCorner(n, n) = K;
        M.topRightCorner(n, n).setIdentity();
        rhs.head(n) = g;
        for (int i = 0; i < n; ++i) {
            const double v = mu[i] + phi[i];
            if (v > b[i]) M(n + i, i) = 1, rhs[n + i] = b[i];
            else if (v < -b[i]) M(n + i, i) = 1, rhs[n + i] = -b[i];
            else M(n + i, n + i) = 1;
        }
        const Vector x = M.fullPivLu().solve(rhs);
        phi = x.head(n);
        mu = x.tail(n);
        out.push_back(phi);
    }
    return out;
}
}  // namespace

TEST_CASE("Stage II alone reaches the continuation's optimum on small problems", "[control][continuation]") {
    // Small instances (with cones) on which unglobalised Stage II happens to converge.
    struct Instance {
        int n;
        unsigned seed;
        double lambda;
    };
    for (const Instance& c : {Instance{5, 4, 0.1}, Instance{5, 4, 1.0}, Instance{8, 1, 0.1}, Instance{8, 4, 0.1},
                              Instance{8, 6, 1.0}, Instance{8, 2, 10.0}}) {
        const SpdData d = spd_data(c.seed, c.n);
        const ControlProblem p =
            make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(c.lambda, d.weights));
        INFO("n=" << c.n << " seed=" << c.seed << " lambda=" << c.lambda);
        compare_stage2_alone(p, "small SPD");
    }
}

TEST_CASE("Stage II steps are textbook primal-dual active-set steps", "[control][continuation]") {
    for (int n : {5, 50}) {
        const SpdData d = spd_data(n == 5 ? 1 : 4, n);
        const double lambda = 1.0;
        const ControlProblem p = make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(lambda, d.weights));
        const std::vector<Vector> ref = dense_pdas(p, lambda * d.weights, 20);
        for (int k : {1, 2, 3, 4, 5, 6, 7, 8, 19, 20}) {
            SolverOptions o = stage2_only();
            o.max_iterations = k;  // k Newton steps from φ = 0
            CholmodBackend b;
            const SolveResult r = solve(p, b, o);
            INFO("n=" << n << " after " << k << " steps");
            CHECK((r.phi - ref[k - 1]).lpNorm<Eigen::Infinity>() <= 1e-9 * std::max(1.0, ref[k - 1].lpNorm<Eigen::Infinity>()));
        }
        // The two-cycle: iterates 18 and 20 coincide and differ from 19.
        CHECK((ref[17] - ref[19]).lpNorm<Eigen::Infinity>() <= 1e-10);
        CHECK((ref[18] - ref[19]).lpNorm<Eigen::Infinity>() > 1e-3);
    }
}

TEST_CASE("Stage II alone converges on the n = 50 SPD problem", "[control][continuation][!mayfail]") {
    // Expected to fail: PDAS from φ = 0 cycles here (see the header comment).
    const double lambda = GENERATE(0.1, 1.0, 10.0);
    const SpdData d = spd_data(4);
    const ControlProblem p = make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(lambda, d.weights));
    INFO("lambda=" << lambda);
    compare_stage2_alone(p, "n=50 SPD");
}

TEST_CASE("Stage II alone converges on the ring (kernel) problem", "[control][continuation][kernel][!mayfail]") {
    const int n = 40;
    std::mt19937 rng(31);
    Vector f = random_vector(rng, n, -1, 1);
    f.array() += 0.1;
    ControlProblem p = make_problem(ring_laplacian(random_vector(rng, n, 0.5, 2.0)), random_vector(rng, n, 0.5, 1.5), f,
                                    random_vector(rng, n, -1, 1),
                                    std::make_shared<WeightedMeasureNorm>(0.5, random_vector(rng, n, 0.5, 1.5)));
    p.kernel = Vector::Ones(n);
    compare_stage2_alone(p, "ring n=40");
}

TEST_CASE("history records and monitor", "[control][continuation]") {
    const SpdData d = spd_data(1);
    const ControlProblem p = make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(1.0, d.weights));
    SolverOptions opt;
    int calls = 0;
    opt.monitor = [&](const IterationRecord&) { ++calls; };
    CholmodBackend b;
    const SolveResult r = solve(p, b, opt);
    CHECK(calls == static_cast<int>(r.history.size()));
    // One record per evaluated iterate: Newton steps = records − (one final record per stage).
    const int stages = static_cast<int>(opt.gammas.size()) + 1;
    CHECK(r.linear_solves == static_cast<int>(r.history.size()) - stages);
    CHECK(r.history.back().stage == 2);
    CHECK(r.history.back().gamma == 0.0);
    CHECK(r.solve_seconds <= r.seconds);
    for (size_t k = 1; k < r.history.size(); ++k)
        if (r.history[k].stage == 1 && r.history[k - 1].stage == 1) CHECK(r.history[k].gamma <= r.history[k - 1].gamma);
    // The default schedule is 10⁰ … 10⁻¹⁰.
    REQUIRE(opt.gammas.size() == 11);
    CHECK(opt.gammas.front() == 1.0);
    CHECK(opt.gammas.back() == Approx(1e-10).epsilon(1e-12));
}

TEST_CASE("Moreau–Yosida weights change the path, not the optimum", "[control][continuation]") {
    // The weights s_j of (γ/2) Σ s_j μ_j² only shape Stage I; Stage II solves the same exact
    // problem, so the certified optimum must not depend on them.
    const auto d = spd_data(11);
    auto R = std::make_shared<WeightedMeasureNorm>(0.3, d.weights);
    ControlProblem p = make_problem(d.A, d.W, d.f, d.y_d, R);
    CholmodBackend backend;
    const SolveResult plain = solve(p, backend);
    p.regularization_weight = d.W.cwiseInverse();  // the density-weighted choice
    const SolveResult weighted = solve(p, backend);
    REQUIRE(plain.converged);
    REQUIRE(weighted.converged);
    CHECK(weighted.certificate.primal == Approx(plain.certificate.primal).epsilon(1e-12));
    CHECK((weighted.mu - plain.mu).lpNorm<Eigen::Infinity>() < 1e-10);
    CHECK(weighted.certificate.relative_gap() <= 1e-9);
    p.regularization_weight = Vector::Constant(p.size(), -1.0);
    CHECK_THROWS_AS(solve(p, backend), std::invalid_argument);
}
