#pragma once
// Default backend: the reduced SPD system in φ (reduced_system.hpp) factored by CHOLMOD.
// The sparsity pattern of K never changes, so the symbolic analysis (fill-reducing ordering,
// supernode structure) is done once in setup() and every Newton step pays only for the
// numeric factorisation and two triangular solves.
#include <Eigen/CholmodSupport>
#include <memory>

#include "control/reduced_system.hpp"

namespace madcones::control {

class CholmodBackend : public LinearSolverBackend {
public:
    std::string name() const override { return "cholmod"; }
    void setup(const ControlProblem& problem) override;
    NewtonStep solve(const NewtonSystem& system) override;
    SolveCounts solve_counts() const override { return {solves_, solves_}; }  // one factorisation and one solve per step

private:
    std::unique_ptr<ReducedSystem> reduced_;
    Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower> cholesky_;
    int solves_ = 0;
};

}  // namespace madcones::control
