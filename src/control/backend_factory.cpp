#include "control/backend_factory.hpp"

#include <stdexcept>

#include "control/cholmod_backend.hpp"
#include "control/eigen_backend.hpp"
#include "control/lowrank_backend.hpp"
#if __has_include("control/petsc_backend.hpp")
#include "control/petsc_backend.hpp"
#define MADCONES_HAVE_PETSC_BACKEND 1
#endif

namespace madcones::control {

std::vector<std::string> backend_names() {
#ifdef MADCONES_HAVE_PETSC_BACKEND
    return {"cholmod", "lowrank", "eigen", "petsc"};
#else
    return {"cholmod", "lowrank", "eigen"};
#endif
}

std::string resolve_backend(const std::string& name, const ControlProblem& problem) {
    if (name != "auto") return name;
    // lowrank: same optima as cholmod (110 libcgal-demo meshes, ≤ 1e-10) and faster from a few
    // thousand vertices on (doc/performance.md); eigen where the reduced form does not exist.
    return problem.needs_unreduced_backend() ? "eigen" : "lowrank";
}

std::unique_ptr<LinearSolverBackend> make_backend(const std::string& name) {
    if (name == "cholmod") return std::make_unique<CholmodBackend>();
    if (name == "eigen") return std::make_unique<EigenUnreducedBackend>();
    if (name == "lowrank") return std::make_unique<LowRankBackend>();
#ifdef MADCONES_HAVE_PETSC_BACKEND
    if (name == "petsc") return std::make_unique<PetscBackend>();
#endif
    std::string known;
    for (const auto& n : backend_names()) {
        if (!known.empty()) known += ", ";
        known += n;
    }
    throw std::invalid_argument("unknown backend '" + name + "' (known: " + known + ")");
}

}  // namespace madcones::control
