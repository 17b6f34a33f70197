#pragma once
// λ sweep (the paper's Figs. 13–14: cones against λ): the same mesh solved for each λ, every
// solve certified on its own. Cones of consecutive λ are matched by nearest point, so one can
// follow which cones survive as λ grows.
#include <functional>
#include <vector>

#include "problems/study/solve_mesh.hpp"

namespace madcones::problems::study {

struct LambdaSweep {
    std::vector<SolveRecord> solves;  // in the order of the λ given
};

// Called before solve k (record == nullptr) and after it.
using SweepProgress = std::function<void(int k, double lambda, const SolveRecord* record)>;

// `lambdas` positive, finite and strictly increasing (else std::invalid_argument); options.lambda
// is ignored.
LambdaSweep run_lambda_sweep(const fem::SurfaceMesh& mesh, const std::vector<double>& lambdas,
                             const StudySolverOptions& options, const SweepProgress& progress = {});

}  // namespace madcones::problems::study
