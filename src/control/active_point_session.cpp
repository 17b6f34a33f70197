#include "control/active_point_session.hpp"

namespace madcones::control {

ActivePointSession::ActivePointSession(const ControlProblem& problem, double gram_memory_bytes, StateFactorization how)
    : data_(problem), op_(data_.A, data_.kernel, how), responses_(data_, op_, gram_memory_bytes) {}

bool ActivePointSession::serves(const ControlProblem& p) const {
    auto same = [](const Vector& a, const Vector& b) { return a.size() == b.size() && a == b; };
    if (p.size() != data_.size() || p.A.nonZeros() != data_.A.nonZeros()) return false;
    if (!same(p.W, data_.W) || !same(p.f, data_.f) || !same(p.target(), data_.target())) return false;
    if (p.kernel.has_value() != data_.kernel.has_value() || (p.kernel && !same(*p.kernel, *data_.kernel))) return false;
    if (p.has_control_operator() || data_.has_control_operator()) return false;
    // Same pattern and values (O(nnz), small next to one solve).
    for (int c = 0; c < p.A.outerSize(); ++c) {
        SparseMatrix::InnerIterator a(p.A, c), b(data_.A, c);
        for (; a && b; ++a, ++b)
            if (a.row() != b.row() || a.value() != b.value()) return false;
        if (a || b) return false;
    }
    return true;
}

}  // namespace madcones::control
