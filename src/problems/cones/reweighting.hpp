#pragma once
// Iteratively reweighted measure norm (Candès, Wakin & Boyd 2008, "Enhancing sparsity by
// reweighted ℓ1 minimization") for the cone budgets (cone_budget.hpp, doc/cone-budgets.md).
//
// MAD's measure norm λΣ w_R,i |μ_i| is convex, so it shrinks every cone by the same price λ and
// prefers clusters of small cones to one large one. Re-solving with per-vertex cone weights
//     w_i = c / (|μ_i^prev| + ε)
// from the previous optimum μ^prev approximates the concave penalty λΣ log(|μ_i| + ε): strong
// cones become cheap, weak ones and empty sites expensive. Each round is still a convex MAD
// solve (weighted measure norm) with its own duality-gap certificate.
//
//   ε = epsilon_relative · (mean |angle| of the previous raw cones): relative to the typical
//       cone angle of that optimum, so the choice does not depend on how a cluster splits
//       its angle (a site off the support costs (mean + ε)/ε ≈ 11× a typical cone at 0.1).
//   c   makes Σ w_i |μ_i^prev| = Σ |μ_i^prev|: the previous optimum keeps its penalty, so λ
//       keeps its meaning from round to round and the budget's λ can be reused.
#include "fem/geometry.hpp"
#include "problems/cones/cone_problem.hpp"

namespace madcones::problems {

struct Reweighting {
    fem::Vector factor;  // per vertex: multiplies the settings' w_R (1 where a vertex is no cone site)
    double epsilon = 0;  // radians
    double scale = 0;    // c
};

// Weights from `mu` (engine vector of `problem`: one entry per site). Boundary-data sites and
// vertices without a site get factor 1. Throws std::invalid_argument if `mu` has no cone
// (nothing to reweight from) or epsilon_relative ≤ 0.
Reweighting reweight_from(const ConeProblem& problem, const fem::Vector& mu, double epsilon_relative,
                          double cone_tolerance = 1e-6);

// Settings of the next round: the base w_R (1 if empty) times the factor.
ConeSettings reweighted_settings(const ConeSettings& base, const fem::Vector& factor);

}  // namespace madcones::problems
