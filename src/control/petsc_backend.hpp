#pragma once
// PETSc backend: the reduced SPD system in φ (reduced_system.hpp), solved by a PETSc KSP
// whose rows are distributed over PETSC_COMM_WORLD (doc/petsc-backend.md).
//
// Every rank runs the whole engine redundantly; only this linear solve is distributed. Each
// rank builds the (full-length) reduced system, inserts the rows it owns into an AIJ matrix
// (MPIAIJ on several ranks, SeqAIJ on one), the KSP solves, and the solution is gathered to
// every rank (VecScatterCreateToAll), so all ranks continue with bitwise identical vectors.
//
// The solver comes from PETSc's options database under the prefix "madcones_" (e.g.
// `-madcones_ksp_type cg -madcones_pc_type gamg`); without options it is a direct sparse
// Cholesky by MUMPS (preonly + cholesky), serial or parallel. The matrix pattern never
// changes and values are only ever overwritten (MatSetValues on the preallocated pattern), so
// PETSc sees SAME_NONZERO_PATTERN at every step: the symbolic factorisation (or, for AMG,
// whatever the PC keeps between numeric set-ups) is done once per setup().
#include <memory>
#include <string>

#include "control/reduced_system.hpp"

namespace madcones::control {

class PetscBackend : public LinearSolverBackend {
public:
    // options_prefix: PETSc options prefix of the KSP, PC and matrix ("madcones_").
    explicit PetscBackend(std::string options_prefix = "madcones_");
    ~PetscBackend() override;
    PetscBackend(const PetscBackend&) = delete;
    PetscBackend& operator=(const PetscBackend&) = delete;

    std::string name() const override { return "petsc"; }
    void setup(const ControlProblem& problem) override;
    // Throws std::runtime_error on any PETSc error and if the KSP does not converge.
    NewtonStep solve(const NewtonSystem& system) override;

    // Introspection, valid after setup().
    std::string solver_description() const;  // e.g. "ksp preonly, pc cholesky (mumps), mat mpiaij, 2 ranks"
    int ranks() const;
    int first_owned_row() const;             // this rank owns rows [first, end)
    int end_owned_row() const;
    int last_iterations() const;             // KSP iterations of the last solve
    long total_iterations() const;           // summed over the solves since setup()
    int solves() const;                      // solves since setup()
    // A factorising PC (lu, cholesky): one factorisation and one solve per step; an
    // iterative one: no factorisations, and the right-hand sides are not solved with one (−1).
    SolveCounts solve_counts() const override;

private:
    struct Impl;
    std::string prefix_;
    std::unique_ptr<ReducedSystem> reduced_;
    std::unique_ptr<Impl> impl_;
};

}  // namespace madcones::control
