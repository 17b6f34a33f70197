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
//
// Exchange moves (exchange_pass): the inverse removal — adding a cone at a new site j — is a
// bordering of the same KKT matrix, and its first-order gain for every site at once is one
// solve with A's factor (the adjoint of the current optimum), so a cone can be moved to the site
// where it lowers the energy most, exactly, at the cost of a few solves. This is the discrete
// counterpart of MovingCones' continuous cone motion: positions are no longer limited to the
// support the model started from.
#include <memory>
#include <vector>

#include <Eigen/CholmodSupport>

#include "problems/cones/cone_problem.hpp"

namespace madcones::problems {

// The sites a move or an addition evaluates exactly; each costs a solve with A's factor.
struct SiteScreening {
    int top = 4;     // the largest first-order gains |g_j| (neighbours of the strongest peak)
    int peaks = 16;  // the largest local maxima of |g| over the matrix graph (distinct places)
};

class RemovalModel {
public:
    static bool applicable(const ConeProblem& problem);
    // `green_cache_columns`: how many Green's function columns of screened sites are kept (0:
    // as many as fit in ≈ 240 MB).
    RemovalModel(const ConeProblem& problem, const std::vector<int>& cone_vertices, size_t green_cache_columns = 0);

    int cones() const { return static_cast<int>(cone_slot_.size()); }
    std::vector<int> cone_vertices() const;
    // Index (into cone_vertices()) of the cone whose removal raises the energy least (−1: none).
    // Removals, moves and additions never give a cone an angle defect ≥ 2π (a cone angle ≤ 0,
    // which no flattening realises) unless it had one before.
    int cheapest() const;
    // Indices of the `count` cheapest such removals, cheapest first.
    std::vector<int> cheapest_removals(int count) const;
    void remove(int index);
    // rms_u() if cone `index` were removed. With unit distortion weights RMS u = √(2·energy)
    // and the energy rise is known in O(1); `exact` (or other weights) evaluates the state, O(n|F|).
    double rms_u_after(int index, bool exact = true) const;
    // Moves each cone in turn to the site where (after its removal) a cone lowers the energy
    // most — among the screened sites, evaluated exactly — if that lowers the energy.
    // Returns the number of cones moved.
    int exchange_pass(const SiteScreening& screening = {});
    // Adds a cone at the site where it lowers the energy most (among the screened sites,
    // evaluated exactly); false if no site lowers it.
    bool add_cone(const SiteScreening& screening = {});
    double energy() const;  // ½uᵀW̃u at the current optimum
    double rms_u() const;   // rms_log_scale of the current optimum
    // Engine vectors of the current optimum (a start for the engine's re-optimisation).
    fem::Vector engine_u() const;
    fem::Vector engine_mu() const;

private:
    // Whether a cone of angle defect `angle` (which had `before`) still has a cone angle.
    static bool keeps_cone_angle(double angle, double before);
    using Factor = Eigen::CholmodDecomposition<control::SparseMatrix, Eigen::Lower>;
    fem::Vector state() const { return state(mu()); }
    fem::Vector state(const fem::Vector& mu) const;
    fem::Vector engine_mu(const fem::Vector& mu) const;
    fem::Vector mu() const { return x_.tail(site_.size()); }
    int row(int slot) const { return offset_ + slot; }  // a model variable's row in the KKT system
    fem::Vector grounded_solve(const fem::Vector& rhs) const;  // G rhs (0 at the ground index)
    fem::Vector weighted(const fem::Vector& u) const;          // W̃ u
    fem::Vector with_optimal_constant(fem::Vector u) const;    // u less its W-mean along the kernel
    bool exchange(int index, const SiteScreening& screening);
    struct Addition {
        int site = -1;  // engine index; −1: none lowers the energy
        double drop = 0, angle = 0, s = 0;
        fem::Vector z, v;  // G e_site and K⁻¹c (the bordering)
    };
    Addition best_addition(const Eigen::MatrixXd& inv, const fem::Vector& x, int free_slot, const SiteScreening& screening) const;
    int apply_addition(Eigen::MatrixXd inv, fem::Vector x, const Addition& a, double below);
    void drop_removed();  // forgets removed variables (their rows are zero)
    void refit();         // the KKT inverse, solution and energy afresh from Z_ and site_

    const ConeProblem* problem_;
    std::shared_ptr<const Factor> factor_;  // grounded A (copies of the model share it)
    struct GreenCache;
    std::shared_ptr<GreenCache> green_;     // G e_j of screened sites (shared by copies too)
    std::vector<fem::Vector> green_columns(const std::vector<int>& sites) const;
    std::vector<int> pos_;                  // engine index → row of the grounded A (−1: the ground)
    std::vector<int> site_;       // engine index of each model variable
    std::vector<int> cone_slot_;  // model variables that are cones (removable), in order
    Eigen::MatrixXd Z_;           // n × |F|: G E_F
    fem::Vector uf_;              // G f
    // Inverse of the KKT matrix [0 kᵀ; k H] (the kernel balance's multiplier first, if any,
    // then one row per model variable) and its solution x = (ν, μ).
    Eigen::MatrixXd kkt_inv_;
    fem::Vector x_;
    int offset_ = 0;  // 1 with the kernel balance
    std::vector<char> alive_;
    double energy_ = 0;         // tracked through removals
    bool unit_weights_ = false;  // W is the lumped mass: RMS u = √(2·energy / area)
    double area_ = 1;
};

}  // namespace madcones::problems
