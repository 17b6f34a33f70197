// control::SupportModel (greedy removal, additions, exchange moves on a fixed support) against
// an independent dense solve of the equality-constrained least-squares problem on each
// support: u = Π A⁺(f − E_F μ), J = ½‖u − y_d‖²_W (Π: the W-orthogonal removal of the kernel
// component), minimised over μ_F subject to zᵀμ = zᵀf. No meshes.
#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <limits>
#include <random>
#include <set>

#include "control/active_point_session.hpp"
#include "control/atom_responses.hpp"
#include "control/state_operator.hpp"
#include "control/support_model.hpp"
#include "control/support_problem.hpp"
#include "test_problems.hpp"

using namespace madcones::control;
using namespace madcones::control::testing;

namespace {

struct DenseOptimum {
    double energy = std::numeric_limits<double>::infinity();
    Vector mu;  // all controls
};

// The reference: dense pseudo-inverse of A, the KKT system of the constrained least squares.
DenseOptimum dense_optimum(const ControlProblem& p, const std::vector<int>& support) {
    const int n = p.size(), s = static_cast<int>(support.size());
    const Eigen::MatrixXd A = Eigen::MatrixXd(p.A);
    const Eigen::MatrixXd Ap = A.completeOrthogonalDecomposition().pseudoInverse();
    auto project = [&](Vector v) {
        if (p.kernel) v -= (p.W.dot(p.kernel->cwiseProduct(v)) / p.W.dot(p.kernel->cwiseAbs2())) * *p.kernel;
        return v;
    };
    // With the balance, A⁺ acts on balanced right-hand sides: f − Eμ is balanced at the optimum.
    Eigen::MatrixXd Q(n, s);
    for (int a = 0; a < s; ++a) Q.col(a) = project(Ap.col(support[a]));
    const Vector y = p.target();
    // u = Π A⁺ f − Q μ + (the kernel component, fixed by Π); residual r = Π(A⁺f) − Qμ − Π y.
    const Vector r0 = project(Ap * p.f) - project(y);
    const int k = p.kernel ? 1 : 0;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(s + k, s + k);
    Vector rhs(s + k);
    K.topLeftCorner(s, s) = Q.transpose() * p.W.asDiagonal() * Q;
    rhs.head(s) = Q.transpose() * p.W.cwiseProduct(r0);
    if (p.kernel) {
        for (int a = 0; a < s; ++a) K(s, a) = K(a, s) = (*p.kernel)[support[a]];
        rhs[s] = p.kernel->dot(p.f);
    }
    const Vector sol = K.fullPivLu().solve(rhs);
    DenseOptimum out;
    out.mu = Vector::Zero(n);
    for (int a = 0; a < s; ++a) out.mu[support[a]] = sol[a];
    const Vector r = r0 - Q * sol.head(s);
    out.energy = 0.5 * r.dot(p.W.cwiseProduct(r));
    return out;
}

ControlProblem ring(unsigned seed, int n) {
    std::mt19937 rng(seed);
    ControlProblem p = make_problem(ring_laplacian(random_vector(rng, n, 0.5, 2.0)), random_vector(rng, n, 0.5, 1.5),
                                    random_vector(rng, n, -1.0, 1.0), Vector(), std::make_shared<WeightedMeasureNorm>(0.1, Vector::Ones(n)));
    p.y_target.resize(0);
    p.kernel = Vector::Ones(n);
    return p;
}

ControlProblem spd(unsigned seed, int n) {
    const SpdData d = spd_data(seed, n);
    return make_problem(d.A, d.W, d.f, d.y_d, std::make_shared<WeightedMeasureNorm>(0.1, d.weights));
}

std::vector<int> every_kth(int n, int k, int first) {
    std::vector<int> v;
    for (int i = first; i < n; i += k) v.push_back(i);
    return v;
}

}  // namespace

TEST_CASE("support model: energies of removals, additions and moves are the dense optimum's", "[control][support-model]") {
    for (const bool with_kernel : {true, false}) {
        INFO((with_kernel ? "ring Laplacian (kernel)" : "Dirichlet Laplacian with a target"));
        const ControlProblem p = with_kernel ? ring(7, 60) : spd(7, 60);
        ActivePointSession session(p);
        const std::vector<int> removable = every_kth(60, 5, 1), fixed = {30};
        SupportModel m(session, p, removable, fixed);
        std::vector<int> support = removable;
        support.push_back(30);
        const DenseOptimum d0 = dense_optimum(p, support);
        CHECK(m.energy() == Approx(d0.energy).epsilon(1e-10));
        CHECK((m.controls() - d0.mu).lpNorm<Eigen::Infinity>() <= 1e-9 * d0.mu.lpNorm<Eigen::Infinity>());

        // The cheapest removal is the cheapest among all single removals, and exact.
        const int i = m.cheapest();
        REQUIRE(i >= 0);
        double best = std::numeric_limits<double>::infinity();
        for (int a = 0; a < m.removable_count(); ++a) {
            std::vector<int> less = support;
            less.erase(std::find(less.begin(), less.end(), m.removable_atoms()[a]));
            const double e = dense_optimum(p, less).energy;
            CHECK(m.energy_after(a) == Approx(e).epsilon(1e-9));
            best = std::min(best, e);
        }
        CHECK(m.energy_after(i) == Approx(best).epsilon(1e-9));
        const int removed = m.removable_atoms()[i];
        m.remove(i);
        support.erase(std::find(support.begin(), support.end(), removed));
        CHECK(m.energy() == Approx(dense_optimum(p, support).energy).epsilon(1e-9));

        // An addition lowers J to the dense optimum of the grown support; moves keep the count.
        const double before = m.energy();
        REQUIRE(m.add_atom());
        std::vector<int> grown = m.removable_atoms();
        grown.push_back(30);
        CHECK(grown.size() == support.size() + 1);
        CHECK(m.energy() < before);
        CHECK(m.energy() == Approx(dense_optimum(p, grown).energy).epsilon(1e-9));
        const int count = m.removable_count();
        const double e_before_moves = m.energy();
        const int moved = m.exchange_pass();
        CHECK(m.removable_count() == count);
        std::vector<int> moved_support = m.removable_atoms();
        CHECK(std::set<int>(moved_support.begin(), moved_support.end()).size() == moved_support.size());
        moved_support.push_back(30);
        if (moved > 0) CHECK(m.energy() < e_before_moves);
        CHECK(m.energy() == Approx(dense_optimum(p, moved_support).energy).epsilon(1e-9));
        // The fixed atom stays.
        CHECK(std::find(moved_support.begin(), moved_support.end(), 30) != moved_support.end());
        CHECK(m.controls()[30] != 0.0);
    }
}

TEST_CASE("support model: removals never make another atom inadmissible", "[control][support-model]") {
    const ControlProblem p = ring(11, 50);
    ActivePointSession session(p);
    const std::vector<int> removable = every_kth(50, 3, 0);
    SupportModel free_model(session, p, removable, {});
    // A cap at the current largest |value|: removals that push a value beyond it are refused.
    double cap = 0;
    for (int a : removable) cap = std::max(cap, std::abs(free_model.controls()[a]));
    cap *= 1.1;  // several removals pass, at least one is refused
    SupportModel capped(session, p, removable, {}, {}, [cap](double v, double before) { return std::abs(v) <= cap || std::abs(before) > cap; });
    int refused = 0;
    // The cheapest removal the cap allows crosses it nowhere; the model without the cap would
    // have taken a cheaper one only where that one crosses it.
    auto crosses = [&](const SupportModel& m, int index) {
        const Vector after = m.controls_after(index);
        for (int a : m.removable_atoms())
            if (a != m.removable_atoms()[index] && std::abs(after[a]) > cap) return true;
        return false;
    };
    while (capped.removable_count() > 2) {
        const int i = capped.cheapest(), j = free_model.cheapest();
        REQUIRE(j >= 0);
        if (i < 0 || free_model.removable_atoms()[j] != capped.removable_atoms()[i]) {
            ++refused;
            CHECK(crosses(free_model, j));
        }
        if (i < 0) break;
        CHECK_FALSE(crosses(capped, i));
        capped.remove(i);
        free_model = SupportModel(session, p, capped.removable_atoms(), {});
    }
    CHECK(refused > 0);
}

TEST_CASE("support model: a session made for another problem is refused", "[control][support-model]") {
    const ControlProblem p = ring(3, 30), q = ring(4, 30);
    ActivePointSession session(p);
    CHECK_THROWS_AS(SupportModel(session, q, {1, 2}, {}), std::invalid_argument);
    CHECK_THROWS_AS(SupportModel(session, p, {1, 1}, {}), std::invalid_argument);
}

TEST_CASE("atom responses: the adjoint from kept columns is the adjoint of the state", "[control][support-model]") {
    for (const bool with_kernel : {true, false}) {
        INFO((with_kernel ? "ring Laplacian (kernel)" : "Dirichlet Laplacian with a target"));
        const ControlProblem p = with_kernel ? ring(5, 40) : spd(5, 40);
        const StateOperator op(p.A, p.kernel);
        // Columns for 6 atoms only: the support of 8 exceeds it, so both ways are taken.
        AtomResponses kept(p, op, 2e9, 6 * 40 * sizeof(double)), none(p, op, 2e9, 0.0);
        const std::vector<int> atoms = {2, 7, 11, 19, 23, 30, 33, 38};
        Vector x(8);
        x << 0.3, -0.2, 0.5, 0.1, -0.4, 0.2, 0.6, 0.0;
        if (with_kernel) x[7] = p.kernel->dot(p.f) - x.head(7).sum();  // balanced: zᵀμ = zᵀf (z = 1)
        Vector mu = Vector::Zero(40);
        for (int a = 0; a < 8; ++a) mu[atoms[a]] = x[a];
        const Vector direct = none.adjoint_gradient(none.state(mu));
        const std::vector<int> first(atoms.begin(), atoms.begin() + 6);
        kept.require(first);  // six columns kept
        CHECK(kept.kept_columns() == 6);
        Vector x6 = x;
        x6.tail(2).setZero();
        if (with_kernel) x6[5] += x[6] + x[7];  // still balanced, on the first six atoms only
        Vector mu6 = Vector::Zero(40);
        for (int a = 0; a < 6; ++a) mu6[atoms[a]] = x6[a];
        const Vector from_columns = kept.adjoint_of(atoms, x6);
        CHECK((from_columns - none.adjoint_gradient(none.state(mu6))).lpNorm<Eigen::Infinity>() <= 1e-12 * direct.lpNorm<Eigen::Infinity>());
        // Two missing columns are solved and kept (the oldest pushed out), more fall back.
        CHECK((kept.adjoint_of(atoms, x) - direct).lpNorm<Eigen::Infinity>() <= 1e-12 * direct.lpNorm<Eigen::Infinity>());
        CHECK(kept.kept_columns() == 6);
        CHECK((none.adjoint_of(atoms, x) - direct).lpNorm<Eigen::Infinity>() == 0.0);
    }
}

TEST_CASE("support problem: a support holding the ground atom (no response) is solved to its KKT conditions",
          "[control][support-model]") {
    const ControlProblem p = ring(13, 40);
    const StateOperator op(p.A, p.kernel);
    AtomResponses responses(p, op);
    // Every fourth control and the ground index, whose balanced unit control is zero.
    std::vector<int> atoms = every_kth(40, 4, 1);
    if (std::find(atoms.begin(), atoms.end(), op.ground()) == atoms.end()) atoms.push_back(op.ground());
    responses.require(atoms);
    const int s = static_cast<int>(atoms.size());
    SupportProblem sp;
    sp.H = responses.gram(atoms);
    const int g = static_cast<int>(std::find(atoms.begin(), atoms.end(), op.ground()) - atoms.begin());
    REQUIRE(sp.H.col(g).isZero(0.0));
    sp.b.resize(s);
    for (int a = 0; a < s; ++a) sp.b[a] = responses.data_gradient()[atoms[a]];
    sp.cost = Vector::Constant(s, 1e-3);
    sp.lower = Vector::Constant(s, -std::numeric_limits<double>::infinity());
    sp.upper = Vector::Constant(s, std::numeric_limits<double>::infinity());
    Vector zs(s);
    for (int a = 0; a < s; ++a) zs[a] = (*p.kernel)[atoms[a]];
    sp.z = zs;
    sp.beta = p.kernel->dot(p.f);
    const SupportSolution sol = solve_support_problem(sp, Vector::Zero(s), 0.0, 500);
    REQUIRE(sol.converged);
    CHECK(zs.dot(sol.x) == Approx(sp.beta).margin(1e-12));
    CHECK(sol.x[g] != 0.0);  // the ground atom carries part of the balance: the path under test
    const Vector phi = sp.b - sp.H * sol.x - sol.nu * zs;
    for (int a = 0; a < s; ++a) {
        const auto [lo, hi] = subdifferential(sp.cost[a], sp.lower[a], sp.upper[a], sol.x[a]);
        CHECK(phi[a] >= lo - 1e-12);
        CHECK(phi[a] <= hi + 1e-12);
    }
}
