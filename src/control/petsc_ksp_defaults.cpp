#include "control/petsc_ksp_defaults.hpp"

#include "control/petsc_session.hpp"

namespace madcones::control {

bool is_factor_pc(PC pc) {
    PetscBool factor = PETSC_FALSE;
    MADCONES_PETSC_CHECK(PetscObjectTypeCompareAny(reinterpret_cast<PetscObject>(pc), &factor, PCCHOLESKY, PCLU, ""));
    return factor == PETSC_TRUE;
}

void configure_ksp_from_options(KSP ksp, const std::string& prefix, bool cholesky) {
    MADCONES_PETSC_CHECK(KSPSetOptionsPrefix(ksp, prefix.c_str()));
    MADCONES_PETSC_CHECK(KSPSetType(ksp, KSPPREONLY));
    PC pc = nullptr;
    MADCONES_PETSC_CHECK(KSPGetPC(ksp, &pc));
    MADCONES_PETSC_CHECK(PCSetType(pc, cholesky ? PCCHOLESKY : PCLU));
    MADCONES_PETSC_CHECK(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
    MADCONES_PETSC_CHECK(KSPSetTolerances(ksp, 1e-14, 1e-300, PETSC_DEFAULT, 10000));
    MADCONES_PETSC_CHECK(KSPSetFromOptions(ksp));
    if (is_factor_pc(pc)) {
        PetscBool named = PETSC_FALSE;
        MADCONES_PETSC_CHECK(PetscOptionsHasName(nullptr, prefix.c_str(), "-pc_factor_mat_solver_type", &named));
        if (!named) MADCONES_PETSC_CHECK(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
    }
}

}  // namespace madcones::control
