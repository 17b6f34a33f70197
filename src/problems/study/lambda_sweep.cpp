#include "problems/study/lambda_sweep.hpp"

#include <cmath>
#include <stdexcept>

namespace madcones::problems::study {

LambdaSweep run_lambda_sweep(const fem::SurfaceMesh& mesh, const std::vector<double>& lambdas,
                             const StudySolverOptions& options, const SweepProgress& progress) {
    if (lambdas.empty()) throw std::invalid_argument("--lambdas: need at least one λ");
    for (size_t k = 0; k < lambdas.size(); ++k) {
        if (!std::isfinite(lambdas[k]) || lambdas[k] <= 0)
            throw std::invalid_argument("--lambdas: every λ must be a finite number > 0");
        if (k > 0 && !(lambdas[k] > lambdas[k - 1]))
            throw std::invalid_argument("--lambdas: λ must be strictly increasing");
    }
    LambdaSweep sweep;
    StudySolverOptions o = options;
    for (size_t k = 0; k < lambdas.size(); ++k) {
        o.lambda = lambdas[k];
        if (progress) progress(static_cast<int>(k), lambdas[k], nullptr);
        sweep.solves.push_back(solve_mesh(mesh, o));
        match_consecutive(sweep.solves);
        if (progress) progress(static_cast<int>(k), lambdas[k], &sweep.solves.back());
    }
    return sweep;
}

}  // namespace madcones::problems::study
