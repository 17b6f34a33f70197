#pragma once
// PETSc-monitor-style progress lines on stderr, one per Newton iteration (there is no
// progress-bar library in Debian 12, conventions.md §6):
//   stage I  γ 1.0e-03  it  2  |F| 1.52e-01  A+ 28  A- 0  Δ 5  solve 0.012 s  t 0.41 s
#include <cstdio>

#include "control/solver_options.hpp"

namespace madcones::app {

inline void print_progress(const control::IterationRecord& r) {
    const double res = std::max({r.r_state, r.r_adjoint, r.r_control});
    if (r.stage == 1)
        std::fprintf(stderr, "  stage I   γ %7.1e  it %3d  |F| %9.3e  A+ %6d  A- %6d  Δ %6d  step %7.1e  solve %7.3f s  t %7.2f s%s\n",
                     r.gamma, r.iteration, res, r.num_positive, r.num_negative, r.changes, r.step_length, r.solve_seconds,
                     r.elapsed, r.left_early ? "  (close enough for the next γ)" : "");
    else
        std::fprintf(stderr, "  stage II  exact    it %3d  |F| %9.3e  A+ %6d  A- %6d  Δ %6d  step %7.1e  solve %7.3f s  t %7.2f s\n",
                     r.iteration, res, r.num_positive, r.num_negative, r.changes, r.step_length, r.solve_seconds,
                     r.elapsed);
}

}  // namespace madcones::app
