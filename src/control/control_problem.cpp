#include "control/control_problem.hpp"

#include <stdexcept>

namespace madcones::control {

void ControlProblem::check() const {
    const int n = size();
    if (A.rows() != n || A.cols() != n) throw std::invalid_argument("control problem: A must be n×n with n = |f|");
    if (W.size() != n) throw std::invalid_argument("control problem: W has the wrong length");
    if (!(W.array() > 0.0).all()) throw std::invalid_argument("control problem: W must be positive");
    if (y_target.size() && y_target.size() != n) throw std::invalid_argument("control problem: y_d has the wrong length");
    if (!regularizer || regularizer->size() != n)
        throw std::invalid_argument("control problem: regularizer missing or of the wrong size");
    if (!f.allFinite() || !W.allFinite()) throw std::invalid_argument("control problem: non-finite data");
    if (kernel) {
        if (kernel->size() != n || !(kernel->array() > 0.0).all())
            throw std::invalid_argument("control problem: kernel vector must be positive");
        const double scale = A.cwiseAbs().sum() / n + 1e-300;
        if ((A * *kernel).cwiseAbs().maxCoeff() > 1e-9 * scale * kernel->cwiseAbs().maxCoeff())
            throw std::invalid_argument("control problem: A z ≠ 0 for the declared kernel vector");
        const auto [lo, hi] = kernel_balance_range();
        const double target = kernel->dot(f);
        if (target < lo - 1e-12 * std::abs(target) || target > hi + 1e-12 * std::abs(target))
            throw std::invalid_argument("control problem is infeasible: zᵀμ must equal zᵀf = " + std::to_string(target) +
                                        " but the regularizer allows only [" + std::to_string(lo) + ", " +
                                        std::to_string(hi) + "]");
    }
}

std::pair<double, double> ControlProblem::kernel_balance_range() const {
    double lo = 0.0, hi = 0.0;
    for (int i = 0; i < size(); ++i) {
        const auto [a, b] = regularizer->domain(i);
        lo += (*kernel)[i] * a;
        hi += (*kernel)[i] * b;
    }
    return {lo, hi};
}

}  // namespace madcones::control
