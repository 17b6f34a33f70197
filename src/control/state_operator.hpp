#pragma once
// The one factorisation of the state operator A (control_problem.hpp) that solvers share:
// solves with A and with Aᵀ for right-hand sides the kernel allows.
//
// A singular A has the declared kernel z (A z = 0 = Aᵀ z). Then A u = r has solutions only
// for zᵀr = 0, and they differ by multiples of z. The operator is grounded: row and column
// k (the ground index) are replaced by the identity, which for a balanced r leaves the other
// equations' solution unchanged and implies equation k (conventions.md §3). solve() and
// solve_transposed() return the solution with component k equal to 0; callers fix the
// component along z as their problem requires (StateSolver: zᵀW(u − y_d) = 0).
//
// CHOLMOD's Cholesky serves both solves when (grounded) A is symmetric positive definite
// (every cone problem); otherwise two sparse LUs, of A and of Aᵀ (the transposed one only
// when first needed). With StateFactorization::petsc, MUMPS through PETSc factorises A over
// the ranks of PETSC_COMM_WORLD instead (petsc_state_factor.hpp: Cholesky, or LU if that
// fails); every rank then calls every solve with the same data (collective).
#include <Eigen/CholmodSupport>
#include <Eigen/SparseLU>
#include <memory>
#include <optional>
#include <string>

#include "control/linear_algebra.hpp"

namespace madcones::control {

enum class StateFactorization { cholmod, petsc };

class PetscStateFactor;

class StateOperator {
public:
    // Throws std::runtime_error if A is singular beyond the declared kernel.
    StateOperator(const SparseMatrix& A, const std::optional<Vector>& kernel, StateFactorization how = StateFactorization::cholmod);
    ~StateOperator();
    StateOperator(StateOperator&&) noexcept;

    // u with A u = r (zᵀr must vanish up to round-off: its z-component is removed first).
    Vector solve(Vector r) const;
    // p with Aᵀ p = v (likewise).
    Vector solve_transposed(Vector v) const;
    // Column by column, as one block solve (each column counts as a right-hand side).
    Eigen::MatrixXd solve_block(Eigen::MatrixXd R) const;
    Eigen::MatrixXd solve_transposed_block(Eigen::MatrixXd V) const;

    // A Cholesky factor (not an LU): what the low-rank backend requires.
    bool has_cholesky() const { return cholesky_ != nullptr; }
    // The factor's nonzeros (CHOLMOD's, or MUMPS's over all ranks) and CHOLMOD's flop count
    // (0 for an Eigen LU; flops 0 for MUMPS).
    double factor_nonzeros() const;
    double factor_flops() const { return cholesky_ ? cholesky_->cholmod().fl : 0.0; }
    StateFactorization factorization() const { return petsc_ ? StateFactorization::petsc : StateFactorization::cholmod; }
    // What solves with A: "CHOLMOD Cholesky of A", "sparse LU of A", "MUMPS Cholesky of A
    // over the MPI ranks", "cg + gamg on A over the MPI ranks", …
    std::string description() const;

    bool has_kernel() const { return kernel_.has_value(); }
    const Vector& kernel() const { return *kernel_; }
    int ground() const { return ground_; }
    bool symmetric() const { return symmetric_; }
    int factorizations() const { return factorizations_; }
    int rhs_solves() const { return rhs_solves_; }  // every right-hand side solved (both directions)

private:
    void balance(Eigen::MatrixXd& R) const;
    void factorize_lu() const;

    std::optional<Vector> kernel_;
    int ground_ = 0;
    mutable bool symmetric_ = false;  // false after a Cholesky that failed in a solve
    SparseMatrix grounded_;
    mutable std::unique_ptr<Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower>> cholesky_;
    mutable std::unique_ptr<Eigen::SparseLU<SparseMatrix>> lu_, lu_transposed_;
    std::unique_ptr<PetscStateFactor> petsc_;
    mutable int factorizations_ = 0, rhs_solves_ = 0;
};

}  // namespace madcones::control
