#pragma once
// The state operator's factorisation by MUMPS through PETSc, over the ranks of
// PETSC_COMM_WORLD (StateOperator's `petsc` factorisation; doc/distributed.md).
//
// Two ways to use it. Replicated (StateOperator, the replicated engine): every rank passes the
// same (grounded) matrix and the same right-hand sides; each rank inserts only the rows PETSc
// assigns it (contiguous blocks, PETSC_DECIDE), MUMPS factorises and solves in parallel, and
// the solution is gathered to every rank (MPI_Allgatherv), so all ranks continue with the same
// bits and stay in step in every collective call. Distributed (distributed_active_point.hpp):
// each rank passes only its rows, and its rows of the right-hand sides, and gets its rows of
// the solutions back (solve_owned); no rank ever holds a whole vector.
//
// The solver is a PETSc KSP with the options prefix madcones_state_: by default preonly with
// MUMPS's Cholesky for a symmetric matrix (flagged MAT_SPD: the grounded Laplacian of every
// cone problem) and its LU otherwise, whose transposed solves go column by column. Any KSP
// and PC from the options database replace it, e.g. -madcones_state_ksp_type cg
// -madcones_state_pc_type gamg (CG with algebraic multigrid, to -madcones_state_ksp_rtol,
// 1e-14 by default): then every right-hand side is one KSP solve, checked for convergence.
#include <memory>
#include <stdexcept>
#include <string>

#include "control/linear_algebra.hpp"

namespace madcones::control {

// The operator could not be factorised or solved (e.g. a Cholesky of a matrix that is not
// positive definite): StateOperator falls back to an LU. Configuration errors (an unknown
// option value, PETSc's own errors) are other std::runtime_errors and are not retried.
struct PetscStateFactorFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class PetscStateFactor {
public:
    // Collective. Throws PetscStateFactorFailure on every rank alike (the ranks' reasons are
    // reduced first) if the factorisation fails, e.g. for a matrix that is singular or not
    // positive definite; std::runtime_error for a KSP that preonly makes inexact (preonly
    // with a preconditioner that is not a factorisation).
    PetscStateFactor(const SparseMatrix& A, bool symmetric);
    // Distributed: this rank's rows of A (owned × n, global columns), the ranks' rows
    // consecutive in rank order; nothing else of A is needed on any rank. With `ground` ≥ 0,
    // row and column `ground` are replaced by the identity as they are inserted
    // (state_operator.hpp's grounding, without a grounded copy of the rows).
    PetscStateFactor(const Eigen::SparseMatrix<double, Eigen::RowMajor>& owned_rows, bool symmetric, int ground = -1);
    ~PetscStateFactor();
    PetscStateFactor(const PetscStateFactor&) = delete;
    PetscStateFactor& operator=(const PetscStateFactor&) = delete;

    // Collective: X with A X = R (Aᵀ X = R when `transposed`), on every rank.
    Eigen::MatrixXd solve(const Eigen::MatrixXd& R, bool transposed) const;
    // Collective, distributed: this rank's rows of R in, its rows of X out (no gather). Every
    // rank passes the same number of columns.
    Eigen::MatrixXd solve_owned(const Eigen::MatrixXd& R, bool transposed) const;

    // A direct factorisation (preonly + Cholesky/LU), not an iterative solver.
    bool is_factorization() const;
    // A symmetric operator: solves with Aᵀ are solves with A.
    bool symmetric() const { return symmetric_; }
    // Entries of the factors summed over the ranks (MUMPS INFOG(29)); 0 for an iterative solver.
    double factor_nonzeros() const { return factor_nonzeros_; }
    // "MUMPS Cholesky", "MUMPS LU", or the KSP and PC types ("cg + gamg").
    const std::string& description() const { return description_; }

private:
    // Throws PetscStateFactorFailure on every rank if the last KSP solve did not converge.
    void check_converged() const;

    struct Impl;
    std::unique_ptr<Impl> impl_;
    bool symmetric_ = false;
    double factor_nonzeros_ = 0;
    std::string description_;
};

}  // namespace madcones::control
