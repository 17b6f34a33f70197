#pragma once
// Linear-solver backends by name, so front ends and benchmarks pick them from options.
#include <memory>
#include <string>
#include <vector>

#include "control/newton_system.hpp"

namespace madcones::control {

// "cholmod" (default), "eigen" (unreduced baseline), "petsc". Throws std::invalid_argument
// listing the known names for anything else.
std::unique_ptr<LinearSolverBackend> make_backend(const std::string& name);
std::vector<std::string> backend_names();

}  // namespace madcones::control
