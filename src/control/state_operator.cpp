#include "control/state_operator.hpp"
#include "control/cholmod_quiet.hpp"
#include "control/petsc_state_factor.hpp"

#include <cmath>
#include <stdexcept>

namespace madcones::control {

namespace {
constexpr int kNestedDissectionRows = 100000;
}  // namespace

StateOperator::~StateOperator() = default;
StateOperator::StateOperator(StateOperator&&) noexcept = default;

double StateOperator::factor_nonzeros() const {
    if (petsc_) return petsc_->factor_nonzeros();
    return cholesky_ ? cholesky_->cholmod().lnz : 0.0;
}

std::string StateOperator::description() const {
    if (petsc_) return petsc_->description() + (petsc_->is_factorization() ? " of A" : " on A") + " over the MPI ranks";
    return cholesky_ ? "CHOLMOD Cholesky of A" : "sparse LU of A";
}

StateOperator::StateOperator(const SparseMatrix& A, const std::optional<Vector>& kernel, StateFactorization how) : kernel_(kernel) {
    SparseMatrix G = A;
    if (kernel_) {
        // Ground where z is largest: that equation is the best-conditioned one to drop.
        kernel_->cwiseAbs().maxCoeff(&ground_);
        for (int c = 0; c < G.outerSize(); ++c)
            for (SparseMatrix::InnerIterator it(G, c); it; ++it)
                if (it.row() == ground_ || it.col() == ground_) it.valueRef() = (it.row() == it.col()) ? 1.0 : 0.0;
    }
    // The one symmetry tolerance of the engine (the low-rank backend requires symmetry too).
    symmetric_ = (G - SparseMatrix(G.transpose())).cwiseAbs().sum() <= 1e-12 * G.cwiseAbs().sum();
    if (how == StateFactorization::petsc) {
        // A failed Cholesky is reported on every rank alike (PetscStateFactor reduces the
        // ranks' failure reasons), so every rank falls back to the LU together; any other
        // error (a bad option) is not retried.
        if (symmetric_) {
            try {
                petsc_ = std::make_unique<PetscStateFactor>(G, true);
            } catch (const PetscStateFactorFailure&) {
                symmetric_ = false;
            }
            ++factorizations_;
        }
        if (!petsc_) {
            try {
                petsc_ = std::make_unique<PetscStateFactor>(G, false);
            } catch (const PetscStateFactorFailure&) {
                throw std::runtime_error("the state operator is singular beyond its declared kernel");
            }
            ++factorizations_;
        }
        grounded_ = std::move(G);
        return;
    }
    if (symmetric_) {
        cholesky_ = std::make_unique<Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower>>();
        quiet_cholmod(*cholesky_);
        if (G.rows() >= kNestedDissectionRows) {
            // Nested dissection for large meshes: the factor's nonzeros, which every solve pays,
            // fall by a quarter at 150k vertices (bunny00 refined once: 6.7e6 → 5.0e6) and more
            // beyond; CHOLMOD's default tries METIS only when AMD's fill is poor, which it never
            // was on these meshes. Below 100k rows METIS's analysis costs more than it saves (a
            // 20k threshold: armadillo.obj 0.24 → 0.41 s, bunny00 1.11 → 1.17 s for a pdap solve).
            cholesky_->cholmod().nmethods = 1;
            cholesky_->cholmod().method[0].ordering = CHOLMOD_METIS;
            cholesky_->cholmod().postorder = 1;
        }
        cholesky_->compute(G);
        ++factorizations_;
        if (cholesky_->info() != Eigen::Success) cholesky_.reset();
    }
    grounded_ = std::move(G);
    if (!cholesky_) factorize_lu();
}

void StateOperator::factorize_lu() const {
    lu_ = std::make_unique<Eigen::SparseLU<SparseMatrix>>(grounded_);
    ++factorizations_;
    if (lu_->info() != Eigen::Success) throw std::runtime_error("the state operator is singular beyond its declared kernel");
}

void StateOperator::balance(Eigen::MatrixXd& R) const {
    if (!kernel_) return;
    const Vector& z = *kernel_;
    R -= z * ((z.transpose() * R) / z.squaredNorm());
    R.row(ground_).setZero();
}

Vector StateOperator::solve(Vector r) const {
    // One code path for single and block right-hand sides (balancing, the Cholesky's LU fallback).
    return solve_block(Eigen::MatrixXd(std::move(r))).col(0);
}

Eigen::MatrixXd StateOperator::solve_block(Eigen::MatrixXd R) const {
    balance(R);
    rhs_solves_ += static_cast<int>(R.cols());
    Eigen::MatrixXd X;
    if (petsc_) X = petsc_->solve(R, false);
    if (cholesky_) {
        X = cholesky_->solve(R);
        if (cholesky_->info() != Eigen::Success || !X.allFinite()) {
            cholesky_.reset();
            symmetric_ = false;
            factorize_lu();
        }
    }
    if (!petsc_ && !cholesky_) X = lu_->solve(R);
    if (kernel_) X.row(ground_).setZero();
    return X;
}

Vector StateOperator::solve_transposed(Vector v) const { return solve_transposed_block(Eigen::MatrixXd(std::move(v))).col(0); }

Eigen::MatrixXd StateOperator::solve_transposed_block(Eigen::MatrixXd V) const {
    if (cholesky_ || (petsc_ && petsc_->symmetric())) return solve_block(std::move(V));  // symmetric: the same factorisation
    if (!petsc_ && !lu_transposed_) {
        lu_transposed_ = std::make_unique<Eigen::SparseLU<SparseMatrix>>(SparseMatrix(grounded_.transpose()));
        ++factorizations_;
        if (lu_transposed_->info() != Eigen::Success) throw std::runtime_error("the state operator's transpose is singular");
    }
    balance(V);
    rhs_solves_ += static_cast<int>(V.cols());
    Eigen::MatrixXd P = petsc_ ? petsc_->solve(V, true) : Eigen::MatrixXd(lu_transposed_->solve(V));
    if (kernel_) P.row(ground_).setZero();
    return P;
}

}  // namespace madcones::control
