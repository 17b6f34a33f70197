#pragma once
// The state for a given control: u with A u = f − Bμ, and, if A has the kernel z, the
// component along z chosen optimally (zᵀW(u − y_d) = 0), as at every optimum. Used to
// evaluate controls that did not come out of an optimisation (e.g. merged cones), often
// many of them for one problem: StateSolver factorises A once and solves for each.
#include <Eigen/CholmodSupport>
#include <Eigen/SparseLU>
#include <memory>

#include "control/control_problem.hpp"

namespace madcones::control {

class StateSolver {
public:
    // Factorises (grounded) A: CHOLMOD's Cholesky if A is symmetric positive definite, else a
    // sparse LU. Throws std::runtime_error if A is singular beyond its declared kernel.
    explicit StateSolver(const ControlProblem& problem);
    // Throws std::invalid_argument if zᵀ(f − Bμ) ≠ 0 beyond round-off (no state exists).
    Vector solve(const Vector& mu) const;

private:
    void factorize_lu() const;

    const ControlProblem& problem_;
    SparseMatrix grounded_;  // A, with the ground row and column replaced by the identity if A has a kernel
    mutable std::unique_ptr<Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower>> cholesky_;
    mutable std::unique_ptr<Eigen::SparseLU<SparseMatrix>> lu_;
};

// One state, with a factorisation of its own.
Vector solve_state(const ControlProblem& problem, const Vector& mu);

// ½(u − y_d)ᵀW(u − y_d) of that state.
double tracking_energy(const ControlProblem& problem, const Vector& u);

}  // namespace madcones::control
