#pragma once
// One cone solve as `madcones` runs it (unit-area scaling, variant, backend, schedule,
// optional multires), recorded for a study.
#include <functional>

#include "problems/study/solve_record.hpp"
#include "problems/study/study_options.hpp"

namespace madcones::problems::study {

// `mesh` in any units; it is centred and scaled to unit area first. `monitor` (may be empty)
// sees every Newton iteration. Throws std::invalid_argument for a variant or backend that
// does not fit the mesh, like madcones.
SolveRecord solve_mesh(const fem::SurfaceMesh& mesh, const StudySolverOptions& options,
                       const std::function<void(const control::IterationRecord&)>& monitor = {});

// Poses the problem on `mesh` without solving it: throws what solve_mesh would for options
// that do not fit the mesh, so that a study can refuse them before any work.
void check_options_fit(const fem::SurfaceMesh& mesh, const StudySolverOptions& options);

}  // namespace madcones::problems::study
