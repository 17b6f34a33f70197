#pragma once
// Linear-solver backends by name, so front ends and benchmarks pick them from options.
#include <memory>
#include <string>
#include <vector>

#include "control/newton_system.hpp"

namespace madcones::control {

// "cholmod", "lowrank" (what "auto" picks where the reduced form exists), "eigen" (unreduced
// baseline), "petsc". Throws std::invalid_argument
// listing the known names for anything else.
std::unique_ptr<LinearSolverBackend> make_backend(const std::string& name);
// "auto" → "eigen" if the problem has no reduced SPD form (a control operator or zero
// tracking weights), else "lowrank"; any other name is returned unchanged.
std::string resolve_backend(const std::string& name, const ControlProblem& problem);
std::vector<std::string> backend_names();

}  // namespace madcones::control
