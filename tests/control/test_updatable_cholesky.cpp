// The updatable Cholesky factor (control/updatable_cholesky.hpp) and the Gram matrix of atom
// responses (control/atom_responses.hpp) against dense recomputation.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <numeric>
#include <random>

#include "control/atom_responses.hpp"
#include "control/state_operator.hpp"
#include "control/updatable_cholesky.hpp"
#include "test_problems.hpp"

using namespace madcones::control;

namespace {

// A random SPD matrix with condition number about 1e3.
Eigen::MatrixXd random_spd(std::mt19937& rng, int n) {
    const Eigen::MatrixXd B = testing::random_vector(rng, n * n, -1, 1).reshaped(n, n);
    return B * B.transpose() + 0.01 * n * Eigen::MatrixXd::Identity(n, n);
}

}  // namespace

TEST_CASE("updatable Cholesky: appends and removals in any order solve like a fresh factor", "[control][cholesky]") {
    std::mt19937 rng(7);
    const int n = 60;
    const Eigen::MatrixXd H = random_spd(rng, n);
    UpdatableCholesky factor;
    std::vector<int> in;  // expected order
    std::uniform_int_distribution<int> pick(0, n - 1);
    for (int step = 0; step < 400; ++step) {
        const int i = pick(rng);
        const int pos = factor.position_of(i);
        if (pos >= 0 && step % 3 != 0) {
            factor.remove_at(pos);
            in.erase(in.begin() + pos);
        } else if (pos < 0) {
            Vector column(factor.size());
            for (int a = 0; a < factor.size(); ++a) column[a] = H(factor.order()[a], i);
            REQUIRE(factor.append(i, column, H(i, i)));
            in.push_back(i);
        }
        REQUIRE(factor.order() == in);
        if (in.empty()) continue;
        const int f = static_cast<int>(in.size());
        Eigen::MatrixXd Hff(f, f);
        for (int a = 0; a < f; ++a)
            for (int c = 0; c < f; ++c) Hff(a, c) = H(in[a], in[c]);
        const Vector r = testing::random_vector(rng, f, -1, 1);
        const Vector x = factor.solve(r);
        REQUIRE((Hff * x - r).norm() <= 1e-10 * r.norm() * Hff.norm() * x.norm() / r.norm() + 1e-10);
        REQUIRE((x - Hff.llt().solve(r)).norm() <= 1e-8 * x.norm());
    }
}

TEST_CASE("updatable Cholesky: a dependent column is refused and leaves the factor as it was", "[control][cholesky]") {
    // H = V Vᵀ with column 2 of Vᵀ equal to column 0 + column 1: index 2 depends on 0 and 1.
    Eigen::MatrixXd V(3, 3);
    V << 1, 0, 1, 0, 1, 1, 0, 0, 0;
    const Eigen::MatrixXd H = V.transpose() * V;
    UpdatableCholesky factor;
    REQUIRE(factor.append(0, Vector(), H(0, 0)));
    REQUIRE(factor.append(1, Vector(H.block(0, 1, 1, 1)), H(1, 1)));
    CHECK_FALSE(factor.append(2, Vector(H.block(0, 2, 2, 1)), H(2, 2)));
    CHECK(factor.size() == 2);
    const Vector x = factor.solve(Vector::Ones(2));
    CHECK((H.topLeftCorner(2, 2) * x - Vector::Ones(2)).norm() <= 1e-14);
}

TEST_CASE("atom responses: the Gram matrix equals the dense Green's matrix, also after the memory cap forgets atoms",
          "[control][active-point]") {
    std::mt19937 rng(3);
    for (bool closed : {false, true}) {
        INFO((closed ? "ring (kernel = constants)" : "Dirichlet"));
        const int n = 100;
        ControlProblem p;
        p.A = closed ? testing::ring_laplacian(testing::random_vector(rng, n, 0.5, 1.5)) : testing::dirichlet_laplacian(n);
        if (closed) p.kernel = Vector::Ones(n);
        p.W = testing::random_vector(rng, n, 0.5, 1.5);
        p.f = testing::random_vector(rng, n, -1, 1);
        p.regularizer = std::make_shared<WeightedL1WithBounds>(Vector::Ones(n), Vector::Constant(n, -10), Vector::Constant(n, 10), "measure norm");
        const StateOperator op(p.A, p.kernel);
        // Dense reference: the state response Π A⁺ ê_i of a unit control, in W's inner product.
        Eigen::MatrixXd Z(n, n);
        const Eigen::MatrixXd Ad = Eigen::MatrixXd(p.A);
        for (int i = 0; i < n; ++i) {
            Vector e = Vector::Zero(n);
            e[i] = 1;
            if (closed) e[op.ground()] -= 1.0;  // balanced as the engine does: ê_i = e_i − z_i q, q at the ground
            Vector g = closed ? Vector(Ad.completeOrthogonalDecomposition().pseudoInverse() * e) : Vector(Ad.llt().solve(e));
            if (closed) g -= (p.W.dot(g) / p.W.sum()) * Vector::Ones(n);
            Z.col(i) = g;
        }
        const Eigen::MatrixXd reference = Z.transpose() * p.W.asDiagonal() * Z;
        // A cap of 64 slots (the minimum) with 3 rounds of 50 of 100 atoms forces forgetting.
        AtomResponses responses(p, op, 1.0);
        std::vector<int> all(n);
        std::iota(all.begin(), all.end(), 0);
        for (int round = 0; round < 3; ++round) {
            std::shuffle(all.begin(), all.end(), rng);
            const std::vector<int> atoms(all.begin(), all.begin() + 50);
            responses.require(atoms);
            const Eigen::MatrixXd H = responses.gram(atoms);
            for (int a = 0; a < 50; ++a)
                for (int b = 0; b < 50; ++b) REQUIRE(H(a, b) == Approx(reference(atoms[a], atoms[b])).margin(1e-10 * reference.norm()));
            CHECK(H == H.transpose());
        }
        CHECK(responses.forgotten() > 0);
        CHECK(responses.met() <= 64);
    }
}
