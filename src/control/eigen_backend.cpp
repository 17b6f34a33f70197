#include "control/eigen_backend.hpp"

#include <stdexcept>

namespace madcones::control {

void EigenUnreducedBackend::setup(const ControlProblem& problem) {
    problem_ = &problem;
    analysed_size_ = 0;
    analysed_nonzeros_ = -1;
    solves_ = 0;
}

SparseMatrix EigenUnreducedBackend::assemble(const NewtonSystem& s) const {
    const ControlProblem& p = *problem_;
    const int n = p.size(), m = p.num_controls();
    const SparseMatrix& A = p.A;
    SparseMatrix B = p.B;
    if (!p.has_control_operator()) {
        B.resize(n, n);
        B.setIdentity();
    }
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(2 * A.nonZeros() + 3 * B.nonZeros() + 2 * static_cast<size_t>(n + m));
    for (int c = 0; c < A.outerSize(); ++c)
        for (SparseMatrix::InnerIterator it(A, c); it; ++it) {
            trip.emplace_back(it.row(), it.col(), it.value());          // A δu
            trip.emplace_back(n + it.col(), n + it.row(), it.value());  // Aᵀ δφ
        }
    for (int i = 0; i < n; ++i) trip.emplace_back(n + i, i, -p.W[i]);  // −W δu
    if (s.regularized_stage) {
        // δμ = b∘Bᵀδφ − r_control substituted into the state rows: B diag(b) Bᵀ δφ.
        const SparseMatrix BDBt = B * s.b.asDiagonal() * SparseMatrix(B.transpose());
        for (int c = 0; c < BDBt.outerSize(); ++c)
            for (SparseMatrix::InnerIterator it(BDBt, c); it; ++it) trip.emplace_back(it.row(), n + it.col(), it.value());
        for (int i = 0; i < n; ++i) trip.emplace_back(i, n + i, 0.0);  // keep the diagonal in the pattern
    } else {
        for (int c = 0; c < B.outerSize(); ++c)
            for (SparseMatrix::InnerIterator it(B, c); it; ++it) {
                trip.emplace_back(it.row(), 2 * n + it.col(), it.value());               // B δμ
                trip.emplace_back(2 * n + it.col(), n + it.row(), -s.b[it.col()] * it.value());  // −b∘Bᵀδφ
            }
        for (int j = 0; j < m; ++j) trip.emplace_back(2 * n + j, 2 * n + j, s.a[j]);
    }
    const int N = s.regularized_stage ? 2 * n : 2 * n + m;
    SparseMatrix J(N, N);
    J.setFromTriplets(trip.begin(), trip.end());  // explicit zeros kept: the pattern is fixed
    J.makeCompressed();
    return J;
}

NewtonStep EigenUnreducedBackend::solve(const NewtonSystem& s) {
    const ControlProblem& p = *problem_;
    const int n = p.size(), m = p.num_controls();
    const SparseMatrix J = assemble(s);
    if (J.rows() != analysed_size_ || J.nonZeros() != analysed_nonzeros_) {
        lu_.analyzePattern(J);
        analysed_size_ = static_cast<int>(J.rows());
        analysed_nonzeros_ = J.nonZeros();
    }
    lu_.factorize(J);
    if (lu_.info() != Eigen::Success) throw std::runtime_error("eigen: SparseLU factorisation failed: " + lu_.lastErrorMessage());
    ++solves_;
    Vector rhs(J.rows());
    NewtonStep step;
    if (s.regularized_stage) {
        rhs << -s.r_state + p.apply_B(s.r_control), -s.r_adjoint;
        const Vector x = lu_.solve(rhs);
        step.du = x.head(n);
        step.dphi = x.segment(n, n);
        step.dmu = s.b.cwiseProduct(p.apply_Bt(step.dphi)) - s.r_control;
    } else {
        rhs << -s.r_state, -s.r_adjoint, -s.r_control;
        const Vector x = lu_.solve(rhs);
        step.du = x.head(n);
        step.dphi = x.segment(n, n);
        step.dmu = x.segment(2 * n, m);
    }
    return step;
}

}  // namespace madcones::control
