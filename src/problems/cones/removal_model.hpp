#pragma once
// Exact greedy cone removal in a dense model (cone_budget.hpp's thinning of large supports).
//
// On a fixed support F the re-optimisation is an equality-constrained quadratic problem in the
// angles μ_F: the state is affine in μ, u = G(f − E_F μ) (G a grounded inverse of A when A has
// the kernel z, which then adds the balance zᵀE_F μ = zᵀf and the free constant of u), and the
// energy is ½ uᵀW̃u with W̃ = W minus its component along z. Removing cone i is the extra
// constraint μ_i = 0; with P the μ-block of the inverse KKT matrix the energy rises by exactly
// μ_i²/(2P_ii) and μ, P follow by a rank-one update (the "optimal brain surgeon" step). So the
// cheapest removal is found and applied in O(|F|²) instead of one engine solve per trial.
// Building the model costs one sparse Cholesky of (grounded) A and |F| solves with it.
//
// Applies when every free site is unbounded and unpriced after restriction: cone sites without
// angle bounds, and boundary-data sites that are free (neumann, optimal-dirichlet) or pinned;
// not to polygonal/convex boundaries, angle bounds or masked distortion (applicable() says).
#include <vector>

#include "problems/cones/cone_problem.hpp"

namespace madcones::problems {

class RemovalModel {
public:
    static bool applicable(const ConeProblem& problem);
    RemovalModel(const ConeProblem& problem, const std::vector<int>& cone_vertices);

    int cones() const { return static_cast<int>(cone_slot_.size()); }
    std::vector<int> cone_vertices() const;
    // Index (into cone_vertices()) of the cone whose removal raises the energy least.
    int cheapest() const;
    void remove(int index);
    // rms_u() if cone `index` were removed. With unit distortion weights RMS u = √(2·energy)
    // and the energy rise is known in O(1); `exact` (or other weights) evaluates the state, O(n|F|).
    double rms_u_after(int index, bool exact = true) const;
    double energy() const;  // ½uᵀW̃u at the current optimum
    double rms_u() const;   // rms_log_scale of the current optimum
    // Engine vectors of the current optimum (a start for the engine's re-optimisation).
    fem::Vector engine_u() const;
    fem::Vector engine_mu() const;

private:
    fem::Vector state() const { return state(mu_); }
    fem::Vector state(const fem::Vector& mu) const;
    fem::Vector engine_mu(const fem::Vector& mu) const;

    const ConeProblem& problem_;
    std::vector<int> site_;       // engine index of each model variable
    std::vector<int> cone_slot_;  // model variables that are cones (removable), in order
    Eigen::MatrixXd Z_;           // n × |F|: G E_F
    fem::Vector uf_;              // G f
    Eigen::MatrixXd P_;           // μ-block of the inverse KKT matrix
    fem::Vector mu_;
    std::vector<char> alive_;
    double energy_ = 0;         // tracked through removals
    bool unit_weights_ = false;  // W is the lumped mass: RMS u = √(2·energy / area)
    double area_ = 1;
};

}  // namespace madcones::problems
