#include "control/state_solve.hpp"

#include <cmath>
#include <stdexcept>

namespace madcones::control {

namespace {
// Ground index 0 of a singular A: for a balanced right-hand side its equation is implied by
// the others, so replacing its row and column by the identity leaves the solution unchanged.
constexpr int kGround = 0;
}  // namespace

StateSolver::StateSolver(const ControlProblem& p) : problem_(p) {
    SparseMatrix A = p.A;
    if (p.kernel)
        for (int c = 0; c < A.outerSize(); ++c)
            for (SparseMatrix::InnerIterator it(A, c); it; ++it)
                if (it.row() == kGround || it.col() == kGround) it.valueRef() = (it.row() == it.col()) ? 1.0 : 0.0;
    // A symmetric positive definite A (every cone problem, grounded) goes to CHOLMOD's
    // supernodal Cholesky, about ten times faster than a general sparse LU on these meshes;
    // anything else (or a failed Cholesky: A indefinite) to the LU.
    const bool symmetric = (A - SparseMatrix(A.transpose())).cwiseAbs().sum() <= 1e-14 * A.cwiseAbs().sum();
    if (symmetric) {
        cholesky_ = std::make_unique<Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower>>(A);
        if (cholesky_->info() != Eigen::Success) cholesky_.reset();
    }
    grounded_ = std::move(A);
    if (!cholesky_) factorize_lu();
}

void StateSolver::factorize_lu() const {
    lu_ = std::make_unique<Eigen::SparseLU<SparseMatrix>>(grounded_);
    if (lu_->info() != Eigen::Success) throw std::runtime_error("solve_state: state operator is singular");
}

Vector StateSolver::solve(const Vector& mu) const {
    const ControlProblem& p = problem_;
    Vector rhs = p.f - p.apply_B(mu);
    if (p.kernel) {
        const Vector& z = *p.kernel;
        // Relative to the data, not to f − μ itself, which vanishes where the control cancels
        // f (a cube: cones exactly at its corners, f − μ ≈ 0 everywhere).
        const double imbalance = z.dot(rhs),
                     scale = z.cwiseAbs().dot(p.f.cwiseAbs() + p.apply_B(mu).cwiseAbs()) + 1e-300;
        if (std::abs(imbalance) > 1e-9 * scale)
            throw std::invalid_argument("solve_state: the control does not balance the kernel (zᵀ(f − μ) = " +
                                        std::to_string(imbalance) + ", relative " + std::to_string(imbalance / scale) + ")");
        rhs -= (imbalance / z.squaredNorm()) * z;
        rhs[kGround] = 0.0;
    }
    Vector u;
    if (cholesky_) {
        u = cholesky_->solve(rhs);
        // A grounded A that is not positive definite can pass CHOLMOD's factorisation and
        // fail here: fall back to the LU for this and every later solve.
        if (cholesky_->info() != Eigen::Success || !u.allFinite()) {
            cholesky_.reset();
            factorize_lu();
        }
    }
    if (!cholesky_) u = lu_->solve(rhs);
    if (p.kernel) {
        const Vector& z = *p.kernel;
        const Vector Wz = p.W.cwiseProduct(z);
        u -= (Wz.dot(u - p.target()) / Wz.dot(z)) * z;
    }
    return u;
}

Vector solve_state(const ControlProblem& problem, const Vector& mu) { return StateSolver(problem).solve(mu); }

double tracking_energy(const ControlProblem& p, const Vector& u) {
    const Vector e = u - p.target();
    return 0.5 * e.dot(p.W.cwiseProduct(e));
}

}  // namespace madcones::control
