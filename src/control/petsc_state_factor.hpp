#pragma once
// The state operator's factorisation by MUMPS through PETSc, over the ranks of
// PETSC_COMM_WORLD (StateOperator's `petsc` factorisation; doc/distributed.md).
//
// Every rank passes the same (grounded) matrix and the same right-hand sides: the engine
// is replicated, as with the PETSc backend of the semismooth Newton solver. Each rank
// inserts only the rows PETSc assigns it (contiguous blocks, PETSC_DECIDE), MUMPS factorises
// and solves in parallel, and the solution is gathered to every rank (MPI_Allgatherv), so all
// ranks continue with the same bits and stay in step in every collective call.
//
// A symmetric matrix gets a Cholesky factorisation (MUMPS SYM = 1 for SPD: the matrix is
// flagged MAT_SPD; the grounded Laplacian of every cone problem), any other an LU, whose
// transposed solves go column by column through MatSolveTranspose.
#include <memory>

#include "control/linear_algebra.hpp"

namespace madcones::control {

class PetscStateFactor {
public:
    // Collective. Throws std::runtime_error (MUMPS's error code in the message) if the
    // factorisation fails, e.g. for a matrix that is singular or not positive definite.
    PetscStateFactor(const SparseMatrix& A, bool symmetric);
    ~PetscStateFactor();
    PetscStateFactor(const PetscStateFactor&) = delete;
    PetscStateFactor& operator=(const PetscStateFactor&) = delete;

    // Collective: X with A X = R (Aᵀ X = R when `transposed`), on every rank.
    Eigen::MatrixXd solve(const Eigen::MatrixXd& R, bool transposed) const;

    bool cholesky() const { return cholesky_; }
    // Entries of the factors summed over the ranks (MUMPS INFOG(29)).
    double factor_nonzeros() const { return factor_nonzeros_; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    bool cholesky_ = false;
    double factor_nonzeros_ = 0;
};

}  // namespace madcones::control
