#pragma once
// Baseline backend with the paper's structure: the unreduced Newton system, 2n unknowns
// (δu, δφ) in Stage I (δμ eliminated as in Eq. 25) and 3n unknowns (δu, δφ, δμ) in Stage II
// (Eq. 26), factored by Eigen's SparseLU. The paper used sparse QR every step; LU with one
// ordering per stage is the fair, faster version of that approach. It needs no W⁻¹, so it
// also serves problems the reduced form cannot (it is the reference every benchmark compares
// the reduced backends against).
#include <Eigen/SparseLU>

#include "control/newton_system.hpp"

namespace madcones::control {

class EigenUnreducedBackend : public LinearSolverBackend {
public:
    std::string name() const override { return "eigen"; }
    void setup(const ControlProblem& problem) override;
    NewtonStep solve(const NewtonSystem& system) override;
    SolveCounts solve_counts() const override { return {solves_, solves_}; }  // one LU and one solve per step

private:
    SparseMatrix assemble(const NewtonSystem& system) const;
    const ControlProblem* problem_ = nullptr;
    Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>> lu_;
    int analysed_size_ = 0;          // 2n or 2n + m: the form whose ordering lu_ holds
    Eigen::Index analysed_nonzeros_ = -1;
    int solves_ = 0;
};

}  // namespace madcones::control
