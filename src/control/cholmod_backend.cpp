#include "control/cholmod_backend.hpp"
#include "control/cholmod_quiet.hpp"

#include <stdexcept>

namespace madcones::control {

void CholmodBackend::setup(const ControlProblem& problem) {
    reduced_ = std::make_unique<ReducedSystem>(problem);
    solves_ = 0;
    quiet_cholmod(cholesky_);
    cholesky_.analyzePattern(reduced_->pattern());
    if (cholesky_.info() != Eigen::Success) throw std::runtime_error("cholmod: symbolic analysis failed");
}

NewtonStep CholmodBackend::solve(const NewtonSystem& system) {
    auto reduced = reduced_->reduce(system);
    cholesky_.factorize(reduced.matrix);
    if (cholesky_.info() != Eigen::Success)
        throw std::runtime_error("cholmod: the reduced Newton matrix is not positive definite");
    const Vector dphi = cholesky_.solve(reduced.rhs);
    ++solves_;
    return reduced_->recover(system, dphi);
}

}  // namespace madcones::control
