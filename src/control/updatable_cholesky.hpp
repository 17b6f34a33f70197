#pragma once
// A dense Cholesky factor L Lᵀ = H_FF of a principal submatrix of a symmetric positive
// definite matrix H, kept current while indices join and leave F — the inner solver of the
// active-point method (support_problem.hpp) changes F by one index at a time, and at
// thousands of atoms refactorising H_FF on every change (O(f³)) is what made it slow.
// Appending an index costs one triangular solve, O(f²); removing one costs a rank-one update
// of the trailing block, O(f²). Eigen's LLT has a rankUpdate, but only of a factor it computed
// itself over the whole matrix, so the update of a trailing block is written here.
#include <vector>

#include "control/linear_algebra.hpp"

namespace madcones::control {

class UpdatableCholesky {
public:
    // Index i of H joins F (at the end). `column` is H(F, i) in the current order of F,
    // `diagonal` is H(i, i). False (and F unchanged) if H_FF would be numerically singular:
    // the new index is, to round-off, a combination of the others.
    bool append(int index, const Vector& column, double diagonal);
    // The index at `position` of F leaves it.
    void remove_at(int position);
    void clear() { order_.clear(); }

    // x with H_FF x = r, both in the order of F.
    Vector solve(Vector r) const;

    int size() const { return static_cast<int>(order_.size()); }
    const std::vector<int>& order() const { return order_; }
    int position_of(int index) const;  // −1 if not in F

private:
    Eigen::MatrixXd L_;  // leading size()×size() block used; grows by doubling
    std::vector<int> order_;
};

}  // namespace madcones::control
