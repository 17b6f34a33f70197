#pragma once
// The finite-dimensional problem on a fixed support S of atoms (the inner problem of the
// active-point solver, active_point.hpp):
//     minimise ½ xᵀH x − bᵀx + Σ_i (c_i |x_i| + indicator(lo_i ≤ x_i ≤ hi_i))
//     subject to zᵀx = β   (only if `z` is given: the kernel balance of a singular A)
// H symmetric positive semidefinite (a Gram matrix), small and dense. Solved exactly by a
// primal–dual active-set iteration: each index is either free (the smooth condition
// (b − Hx − νz)_i = c_i sign(x_i) holds) or fixed at 0 or a bound, decided by the prox of
// its term; one dense solve per iteration; it stops when the decision repeats. Warm starts
// (the previous support's solution, new atoms at 0) make that a few iterations.
#include <optional>
#include <string>
#include <vector>

#include "control/linear_algebra.hpp"
#include "control/updatable_cholesky.hpp"

namespace madcones::control {

struct SupportProblem {
    Eigen::MatrixXd H;
    Vector b, cost, lower, upper;
    std::optional<Vector> z;  // kernel balance zᵀx = beta
    double beta = 0;
    // Stable names of the atoms (the caller's indices), for a factor cache that outlives
    // one call; empty: positions 0..s−1.
    std::vector<int> keys;
};

struct SupportSolution {
    Vector x;
    double nu = 0;       // multiplier of zᵀx = β (0 without it); φ = b − Hx − νz ∈ ∂r(x)
    int iterations = 0;
    bool converged = false;
    std::string failure;  // why not, if not
};

// `factor_cache`, if given, carries the Cholesky factor of the free atoms' Gram block from
// one call to the next (the active-point solver's support changes by a few atoms between
// calls; the factor is updated, not recomputed). It must only ever see one H (same keys,
// same entries).
SupportSolution solve_support_problem(const SupportProblem& problem, const Vector& x0, double nu0, int max_iterations,
                                      UpdatableCholesky* factor_cache = nullptr);

// The interval ∂r_i(x) of r = c|·| + indicator([lo, hi]) at x (infinite ends at the bounds).
std::pair<double, double> subdifferential(double c, double lo, double hi, double x);

}  // namespace madcones::control
