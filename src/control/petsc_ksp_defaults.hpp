#pragma once
// The one way this project configures a PETSc KSP: MUMPS's direct factorisation by default,
// with every choice overridable from PETSc's options database under the object's prefix
// (doc/petsc-backend.md, "Choosing the solver"). Shared by the semismooth Newton backend
// (prefix madcones_) and the active-point solver's state operator (madcones_state_).
#include <petscksp.h>

#include <string>

namespace madcones::control {

// Sets `ksp` to preonly + Cholesky (or LU) with MUMPS and tolerances 1e-14 / 1e-300 /
// 10 000 iterations (used only if an iterative KSP is chosen), then applies the options
// database under `prefix`. A factorisation PC chosen by option without a solver type gets
// MUMPS too (PETSc's own factorisations are serial only).
void configure_ksp_from_options(KSP ksp, const std::string& prefix, bool cholesky);

// True if the PC is a Cholesky or LU factorisation.
bool is_factor_pc(PC pc);

}  // namespace madcones::control
