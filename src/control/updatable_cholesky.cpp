#include "control/updatable_cholesky.hpp"

#include <algorithm>
#include <cmath>

namespace madcones::control {

bool UpdatableCholesky::append(int index, const Vector& column, double diagonal) {
    const int f = size();
    // [L 0; lᵀ d] [Lᵀ l; 0 d] = [H_FF c; cᵀ h]: L l = c, d² = h − lᵀl.
    Vector l = column;
    if (f > 0) L_.topLeftCorner(f, f).triangularView<Eigen::Lower>().solveInPlace(l);
    const double d2 = diagonal - l.squaredNorm();
    // Relative to h: below this the new atom's response lies in the span of the others to
    // about 8 digits, and the factor would amplify round-off beyond what the certificate allows.
    if (!(d2 > 1e-16 * std::abs(diagonal)) || !l.allFinite()) return false;
    if (f + 1 > L_.rows()) {
        const int capacity = std::max(16, 2 * (f + 1));
        Eigen::MatrixXd grown = Eigen::MatrixXd::Zero(capacity, capacity);
        grown.topLeftCorner(f, f) = L_.topLeftCorner(f, f);
        L_.swap(grown);
    }
    L_.block(f, 0, 1, f) = l.transpose();
    L_.block(0, f, f, 1).setZero();
    L_(f, f) = std::sqrt(d2);
    order_.push_back(index);
    return true;
}

void UpdatableCholesky::remove_at(int k) {
    const int f = size(), m = f - k - 1;
    // Deleting row and column k leaves [L11 0; L31 L33] with L33' L33'ᵀ = L33 L33ᵀ + l lᵀ,
    // l = L(k+1:, k): the classical rank-one update by rotations, column by column.
    Vector l = L_.block(k + 1, k, m, 1);
    for (int j = 0; j < m; ++j) {
        const int c = k + 1 + j;
        const double a = L_(c, c), r = std::hypot(a, l[j]);
        const double cs = r / a, sn = l[j] / a;
        L_(c, c) = r;
        for (int i = j + 1; i < m; ++i) {
            L_(k + 1 + i, c) = (L_(k + 1 + i, c) + sn * l[i]) / cs;
            l[i] = cs * l[i] - sn * L_(k + 1 + i, c);
        }
    }
    // Close the gap. L is lower triangular, so only two pieces move: the rows below k of the
    // columns before it (up by one), and the trailing block (up and left by one).
    for (int c = 0; c < k; ++c) L_.block(k, c, m, 1) = L_.block(k + 1, c, m, 1).eval();
    for (int c = k; c < f - 1; ++c) L_.block(c, c, f - 1 - c, 1) = L_.block(c + 1, c + 1, f - 1 - c, 1).eval();
    L_.block(f - 1, 0, 1, f).setZero();
    L_.block(0, f - 1, f, 1).setZero();
    order_.erase(order_.begin() + k);
}

Vector UpdatableCholesky::solve(Vector r) const {
    const int f = size();
    const auto L = L_.topLeftCorner(f, f).triangularView<Eigen::Lower>();
    L.solveInPlace(r);
    L.transpose().solveInPlace(r);
    return r;
}

int UpdatableCholesky::position_of(int index) const {
    const auto it = std::find(order_.begin(), order_.end(), index);
    return it == order_.end() ? -1 : static_cast<int>(it - order_.begin());
}

}  // namespace madcones::control
