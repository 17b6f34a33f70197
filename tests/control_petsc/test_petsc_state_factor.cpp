// The state operator factorised by MUMPS over the ranks (StateFactorization::petsc,
// control/petsc_state_factor.hpp) against CHOLMOD / Eigen's LU, serially and (in the
// control_petsc_mpi2 ctest) on 2 ranks: a grounded singular Laplacian (Cholesky, with a
// kernel), a non-symmetric operator (LU, transposed solves), and the active-point solver on it.
#include <catch2/catch.hpp>
#include <petscsys.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "control/active_point.hpp"
#include "control/active_point_session.hpp"
#include "control/petsc_session.hpp"
#include "control/regularizer.hpp"
#include "control/state_operator.hpp"
#include "rank_agreement.hpp"

using namespace madcones::control;

namespace {

// Closed ring Laplacian with varying conductances (kernel: the constants).
SparseMatrix ring(int n, double skew = 0) {
    std::vector<Eigen::Triplet<double>> t;
    for (int e = 0; e < n; ++e) {
        const int i = e, j = (e + 1) % n;
        const double c = 1.0 + 0.3 * std::sin(2.0 * std::numbers::pi * (e + 0.5) / n);
        t.emplace_back(i, i, c + skew);
        t.emplace_back(j, j, c);
        t.emplace_back(i, j, -c - skew);  // skew ≠ 0: not symmetric, no kernel
        t.emplace_back(j, i, -c);
    }
    SparseMatrix A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    return A;
}

Eigen::MatrixXd balanced_rhs(int n, int k) {
    Eigen::MatrixXd R(n, k);
    for (int c = 0; c < k; ++c)
        for (int i = 0; i < n; ++i) R(i, c) = std::cos(0.37 * (c + 1) * i) + 0.1 * c;
    R.rowwise() -= R.colwise().mean();
    return R;
}

// A closed ring with sources of both signs and a net mass (the kernel balance is active):
// the active-point solver's test problem, with a sparse optimum of several atoms.
ControlProblem ring_source_problem(int n) {
    ControlProblem p;
    p.A = ring(n) * static_cast<double>(n);  // conductances / h, h = 1/n
    p.W = Vector::Constant(n, 1.0 / n);
    p.f.resize(n);
    for (int i = 0; i < n; ++i)
        p.f[i] = (0.8 * std::cos(2 * std::numbers::pi * i / n) + 0.3 * std::sin(6 * std::numbers::pi * i / n)) / n;
    p.f[n / 7] += 0.2;
    p.f[n / 2] -= 0.1;
    p.f[(4 * n) / 5] += 0.15;
    p.kernel = Vector::Ones(n);
    p.regularizer = std::make_shared<WeightedMeasureNorm>(3e-4, Vector::Ones(n));
    return p;
}

// Every rank holds the same bits (the gathered solution is what the replicated engine uses).
bool same_on_all_ranks(const Eigen::MatrixXd& X) {
    return madcones::test::same_on_all_ranks(madcones::test::fnv1a(X.data(), static_cast<std::size_t>(X.size())));
}

}  // namespace

TEST_CASE("petsc state operator: MUMPS Cholesky of a grounded singular Laplacian solves as CHOLMOD does", "[petsc]") {
    const int n = 400;
    const SparseMatrix A = ring(n);
    const Vector z = Vector::Ones(n);
    const StateOperator serial(A, z), mumps(A, z, StateFactorization::petsc);
    CHECK(mumps.factorization() == StateFactorization::petsc);
    CHECK(mumps.symmetric());
    CHECK(mumps.factor_nonzeros() > 0);
    const Eigen::MatrixXd R = balanced_rhs(n, 5);
    const Eigen::MatrixXd X = mumps.solve_block(R), Y = serial.solve_block(R);
    CHECK((X - Y).norm() <= 1e-10 * Y.norm());
    CHECK((A * X - R).norm() <= 1e-10 * R.norm());  // balanced right-hand sides: exact solutions
    CHECK(X.row(mumps.ground()).norm() == 0.0);
    CHECK((mumps.solve_transposed_block(R) - X).norm() == 0.0);  // the same factorisation
    CHECK(same_on_all_ranks(X));
    const Vector x1 = mumps.solve(R.col(1)), y1 = serial.solve(R.col(1));  // a single column too
    CHECK((x1 - y1).norm() <= 1e-10 * y1.norm());
    // An unbalanced right-hand side: both remove its component along the kernel first.
    const Vector r = Vector::LinSpaced(n, 0.0, 1.0);
    CHECK((mumps.solve(r) - serial.solve(r)).norm() <= 1e-10 * serial.solve(r).norm());
    CHECK(mumps.rhs_solves() == 12);
    CHECK(mumps.solve_block(Eigen::MatrixXd(n, 0)).cols() == 0);  // an empty block, as CHOLMOD allows
    CHECK(mumps.factorizations() == 1);
}

TEST_CASE("petsc state operator: a non-symmetric operator gets a MUMPS LU, transposed solves included", "[petsc]") {
    const int n = 300;
    SparseMatrix A = ring(n, 0.2);
    for (int i = 0; i < n; ++i) A.coeffRef(i, i) += 0.5;  // regular
    const StateOperator mumps(A, std::nullopt, StateFactorization::petsc);
    CHECK_FALSE(mumps.symmetric());
    const Eigen::MatrixXd R = balanced_rhs(n, 3);
    const Eigen::MatrixXd X = mumps.solve_block(R), P = mumps.solve_transposed_block(R);
    CHECK((A * X - R).norm() <= 1e-10 * R.norm());
    CHECK((SparseMatrix(A.transpose()) * P - R).norm() <= 1e-10 * R.norm());
    CHECK((X - P).norm() > 1e-6 * X.norm());  // really the other system
    CHECK(same_on_all_ranks(X));
    CHECK(same_on_all_ranks(P));
}

TEST_CASE("petsc state operator: the active-point solver with MUMPS reaches CHOLMOD's optimum", "[petsc]") {
    const int n = 200;
    const ControlProblem p = ring_source_problem(n);
    ActivePointSession cholmod(p), mumps(p, 2e9, StateFactorization::petsc);
    const SolveResult a = solve_active_point(p, {}, {}, &cholmod), b = solve_active_point(p, {}, {}, &mumps);
    REQUIRE(a.converged);
    REQUIRE(b.converged);
    int atoms = 0;
    for (int i = 0; i < n; ++i) atoms += a.mu[i] != 0.0;
    CHECK(atoms > 1);  // a sparse optimum with several atoms
    CHECK(atoms < n / 4);
    CHECK(std::abs(a.certificate.primal - b.certificate.primal) <= 1e-12 * std::abs(a.certificate.primal));
    CHECK((a.mu - b.mu).lpNorm<Eigen::Infinity>() <= 1e-9 * a.mu.lpNorm<Eigen::Infinity>());
    CHECK(b.backend.find("MUMPS") != std::string::npos);
    CHECK(same_on_all_ranks(Eigen::MatrixXd(b.mu)));
}

namespace {
// Options for the state operator's KSP for the lifetime of the object (the database is
// process-wide: later test cases must see the MUMPS default again).
struct StateOptions {
    std::vector<std::string> names;
    explicit StateOptions(std::vector<std::pair<std::string, std::string>> options) {
        PetscSession::ensure_initialized();
        for (const auto& [name, value] : options) {
            PetscOptionsSetValue(nullptr, name.c_str(), value.c_str());
            names.push_back(name);
        }
    }
    ~StateOptions() {
        for (const auto& name : names) PetscOptionsClearValue(nullptr, name.c_str());
    }
};
}  // namespace

TEST_CASE("petsc state operator: CG with algebraic multigrid from the options database solves as CHOLMOD does", "[petsc]") {
    const StateOptions cg({{"-madcones_state_ksp_type", "cg"}, {"-madcones_state_pc_type", "gamg"}});
    const int n = 400;
    const SparseMatrix A = ring(n);
    const Vector z = Vector::Ones(n);
    const StateOperator serial(A, z), iterative(A, z, StateFactorization::petsc);
    CHECK(iterative.factor_nonzeros() == 0);  // no factor
    CHECK(iterative.description() == "cg + gamg on A over the MPI ranks");
    const Eigen::MatrixXd R = balanced_rhs(n, 4);
    const Eigen::MatrixXd X = iterative.solve_block(R), Y = serial.solve_block(R);
    CHECK((X - Y).norm() <= 1e-9 * Y.norm());  // the default rtol 1e-14 of the residual
    CHECK(X.row(iterative.ground()).norm() == 0.0);
    CHECK((iterative.solve_transposed_block(R) - X).norm() <= 1e-12 * X.norm());  // symmetric: the same solves
    CHECK(same_on_all_ranks(X));
}

TEST_CASE("petsc state operator: an iterative solve that does not converge is an error, not a wrong answer", "[petsc]") {
    const StateOptions starved({{"-madcones_state_ksp_type", "cg"}, {"-madcones_state_pc_type", "jacobi"}, {"-madcones_state_ksp_max_it", "3"}});
    const int n = 400;
    const StateOperator iterative(ring(n), Vector::Ones(n), StateFactorization::petsc);
    try {
        (void)iterative.solve(balanced_rhs(n, 1).col(0));
        FAIL("three CG iterations reached the tolerance");
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        CHECK(what.find("did not converge") != std::string::npos);
        CHECK(what.find("cg + jacobi") != std::string::npos);
    }
}

TEST_CASE("petsc state operator: the active-point optimum with CG + GAMG equals CHOLMOD's", "[petsc]") {
    const StateOptions cg({{"-madcones_state_ksp_type", "cg"}, {"-madcones_state_pc_type", "gamg"}});
    const int n = 200;
    const ControlProblem p = ring_source_problem(n);
    ActivePointSession cholmod(p), iterative(p, 2e9, StateFactorization::petsc);
    const SolveResult a = solve_active_point(p, {}, {}, &cholmod), b = solve_active_point(p, {}, {}, &iterative);
    REQUIRE(a.converged);
    REQUIRE(b.converged);
    CHECK(std::abs(a.certificate.primal - b.certificate.primal) <= 1e-9 * std::abs(a.certificate.primal));
    CHECK(std::abs(b.certificate.relative_gap()) <= 1e-9);
    CHECK((a.mu - b.mu).lpNorm<Eigen::Infinity>() <= 1e-6 * a.mu.lpNorm<Eigen::Infinity>());
    CHECK(b.backend.find("cg + gamg") != std::string::npos);
    CHECK(same_on_all_ranks(Eigen::MatrixXd(b.mu)));
}

TEST_CASE("petsc state operator: preonly without a factorisation is refused with the reason, not retried as singular", "[petsc]") {
    const StateOptions approximate({{"-madcones_state_ksp_type", "preonly"}, {"-madcones_state_pc_type", "jacobi"}});
    const int n = 100;
    try {
        const StateOperator op(ring(n), Vector::Ones(n), StateFactorization::petsc);
        FAIL("preonly + jacobi was accepted");
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        CHECK(what.find("needs a factorisation") != std::string::npos);
        CHECK(what.find("singular") == std::string::npos);
    }
}
