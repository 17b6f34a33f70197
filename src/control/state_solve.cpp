#include "control/state_solve.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseLU>
#include <cmath>
#include <stdexcept>

namespace madcones::control {

Vector solve_state(const ControlProblem& p, const Vector& mu) {
    Vector rhs = p.f - p.apply_B(mu);
    SparseMatrix A = p.A;
    if (p.kernel) {
        const Vector& z = *p.kernel;
        // Relative to the data, not to f − μ itself, which vanishes where the control cancels
        // f (a cube: cones exactly at its corners, f − μ ≈ 0 everywhere).
        const double imbalance = z.dot(rhs),
                     scale = z.cwiseAbs().dot(p.f.cwiseAbs() + p.apply_B(mu).cwiseAbs()) + 1e-300;
        if (std::abs(imbalance) > 1e-9 * scale)
            throw std::invalid_argument("solve_state: the control does not balance the kernel (zᵀ(f − μ) = " +
                                        std::to_string(imbalance) + ", relative " + std::to_string(imbalance / scale) + ")");
        // Ground index 0: its equation is implied by the others once the rhs is balanced.
        rhs -= (imbalance / z.squaredNorm()) * z;
        for (int c = 0; c < A.outerSize(); ++c)
            for (SparseMatrix::InnerIterator it(A, c); it; ++it)
                if (it.row() == 0 || it.col() == 0) it.valueRef() = (it.row() == it.col()) ? 1.0 : 0.0;
        rhs[0] = 0.0;
    }
    Vector u;
    // A symmetric positive definite A (every cone problem, grounded) goes to CHOLMOD's
    // supernodal Cholesky, about ten times faster than a general sparse LU on these meshes;
    // anything else (or a failed Cholesky: A indefinite) to the LU.
    const bool symmetric = (A - SparseMatrix(A.transpose())).cwiseAbs().sum() <= 1e-14 * A.cwiseAbs().sum();
    bool solved = false;
    if (symmetric) {
        Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower> cholesky(A);
        if (cholesky.info() == Eigen::Success) {
            u = cholesky.solve(rhs);
            solved = cholesky.info() == Eigen::Success && u.allFinite();
        }
    }
    if (!solved) {
        Eigen::SparseLU<SparseMatrix> lu(A);
        if (lu.info() != Eigen::Success) throw std::runtime_error("solve_state: state operator is singular");
        u = lu.solve(rhs);
    }
    if (p.kernel) {
        const Vector& z = *p.kernel;
        const Vector Wz = p.W.cwiseProduct(z);
        u -= (Wz.dot(u - p.target()) / Wz.dot(z)) * z;
    }
    return u;
}

double tracking_energy(const ControlProblem& p, const Vector& u) {
    const Vector e = u - p.target();
    return 0.5 * e.dot(p.W.cwiseProduct(e));
}

}  // namespace madcones::control
