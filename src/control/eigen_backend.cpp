#include "control/eigen_backend.hpp"

#include <stdexcept>

namespace madcones::control {

void EigenUnreducedBackend::setup(const ControlProblem& problem) {
    problem_ = &problem;
    analysed_size_ = 0;
}

SparseMatrix EigenUnreducedBackend::assemble(const NewtonSystem& s) const {
    const int n = problem_->size();
    const SparseMatrix& A = problem_->A;
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(2 * A.nonZeros() + 4 * static_cast<size_t>(n));
    for (int c = 0; c < A.outerSize(); ++c)
        for (SparseMatrix::InnerIterator it(A, c); it; ++it) {
            trip.emplace_back(it.row(), it.col(), it.value());          // A δu
            trip.emplace_back(n + it.col(), n + it.row(), it.value());  // Aᵀ δφ
        }
    for (int i = 0; i < n; ++i) {
        trip.emplace_back(n + i, i, -problem_->W[i]);  // −W δu
        if (s.regularized_stage) {
            trip.emplace_back(i, n + i, s.b[i]);  // δμ = b δφ − r_control substituted
        } else {
            trip.emplace_back(i, 2 * n + i, 1.0);
            trip.emplace_back(2 * n + i, n + i, -s.b[i]);
            trip.emplace_back(2 * n + i, 2 * n + i, s.a[i]);
        }
    }
    const int N = s.regularized_stage ? 2 * n : 3 * n;
    SparseMatrix J(N, N);
    J.setFromTriplets(trip.begin(), trip.end());  // explicit zeros kept: the pattern is fixed
    J.makeCompressed();
    return J;
}

NewtonStep EigenUnreducedBackend::solve(const NewtonSystem& s) {
    const int n = problem_->size();
    const SparseMatrix J = assemble(s);
    if (J.rows() != analysed_size_) {
        lu_.analyzePattern(J);
        analysed_size_ = static_cast<int>(J.rows());
    }
    lu_.factorize(J);
    if (lu_.info() != Eigen::Success) throw std::runtime_error("eigen: SparseLU factorisation failed: " + lu_.lastErrorMessage());
    Vector rhs(J.rows());
    NewtonStep step;
    if (s.regularized_stage) {
        rhs << -s.r_state + s.r_control, -s.r_adjoint;
        const Vector x = lu_.solve(rhs);
        step.du = x.head(n);
        step.dphi = x.segment(n, n);
        step.dmu = s.b.cwiseProduct(step.dphi) - s.r_control;
    } else {
        rhs << -s.r_state, -s.r_adjoint, -s.r_control;
        const Vector x = lu_.solve(rhs);
        step.du = x.head(n);
        step.dphi = x.segment(n, n);
        step.dmu = x.segment(2 * n, n);
    }
    return step;
}

}  // namespace madcones::control
