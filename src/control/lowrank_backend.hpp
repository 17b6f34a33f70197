#pragma once
// Backend "lowrank": every Newton step from ONE sparse Cholesky factorisation of A (conventions.md §2:
// K⁻¹ = A⁻¹ W A⁻¹ for K = A W⁻¹ A, A symmetric), instead of a numeric factorisation of the much
// denser K per step.
//
// A step of the reduced system (reduced_system.hpp) is: (K + D) q = r on the free indices, with
// D = diag(b/a) non-zero only on a set S (the active set of Stage I), and q fixed on a set X (the
// active set of Stage II). With G = K⁻¹ that is a bordered system of size |S| + |X| (+1 for the
// kernel mode of a singular A):
//
//     q = G (r − E_S w + E_X λ) + c z,   (D_S⁻¹ + G_SS) w − G_SX λ − c z_S = (G r)_S,
//     G_XS w − G_XX λ − c z_X = (G r)_X − q̂_X,   z_Sᵀ w − z_Xᵀ λ = zᵀ r,
//
// whose dense matrix needs the columns G e_i, i ∈ S ∪ X: two solves with the factor each,
// cached for the whole solve (active sets change little between steps). When the sets are large
// (the first, strongly regularised γ) the step falls back to factorising K + D like the
// "cholmod" backend. With a kernel z (closed surfaces, free boundaries) A is grounded at one
// index and G is a generalised inverse with K G y = y on z⊥, made W-orthogonal to z.
#include <Eigen/CholmodSupport>
#include <memory>
#include <unordered_map>

#include "control/reduced_system.hpp"
#include "control/state_operator.hpp"

namespace madcones::control {

struct LowRankOptions {
    // A step uses the bordered system if |S ∪ X| ≤ max_bordered and either it needs at most
    // max_new_columns / 4 new cached columns or its estimated flops are at most
    // column_investment × those of factorising K + D; otherwise it factorises K + D.
    int max_new_columns = 64;
    double column_investment = 2.0;
    int max_bordered = 1500;
    double cache_megabytes = 2048;  // cached columns G e_i (8n bytes each)
    int refinement_rounds = 5;      // iterative refinement of a bordered step (0: none) …
    double refinement_tolerance = 1e-12;  // … while |r − (K + D) q|∞ > this × |r|∞
};

class LowRankBackend : public LinearSolverBackend {
public:
    explicit LowRankBackend(LowRankOptions options = {}) : options_(options) {}
    std::string name() const override { return "lowrank"; }
    void setup(const ControlProblem& problem) override;
    NewtonStep solve(const NewtonSystem& system) override;

    // Counters of the last solve (for benchmarks): steps by path, columns computed.
    int bordered_steps() const { return bordered_steps_; }
    int factorized_steps() const { return factorized_steps_; }
    int columns_computed() const { return columns_computed_; }
    int refinement_rounds() const { return refinement_rounds_; }
    std::vector<std::pair<std::string, double>> counters() const override;
    // A's factorisation (unless a previous setup's was reused) and each factorised step's K;
    // every column block and refinement solve with A, and each factorised step's solve.
    SolveCounts solve_counts() const override;

private:
    int a_factorizations_since_setup_ = 0, a_rhs_solves_at_setup_ = 0;
    // K⁻¹ y column by column (a generalised inverse with a kernel).
    Eigen::MatrixXd apply_G(const Eigen::MatrixXd& y) const;
    Eigen::MatrixXd apply_A_inverse(const Eigen::MatrixXd& y) const;  // grounded, W-orthogonal to z
    void compute_columns(const std::vector<int>& indices);          // cache G e_i, one block solve
    NewtonStep solve_factorized(const NewtonSystem& system);
    void analyse_K();  // symbolic analysis of K (once): pattern and flop count of its factor
    bool same_operators(const ControlProblem& problem) const;  // A, W, kernel as last factorised

    LowRankOptions options_;
    const ControlProblem* problem_ = nullptr;
    std::unique_ptr<ReducedSystem> reduced_;
    std::unique_ptr<StateOperator> a_operator_;  // the one (grounded) Cholesky of A
    Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower> k_factor_;  // fallback, analysed lazily
    bool k_analysed_ = false;
    Vector z_, Wz_;    // kernel vector and W z (empty without a kernel)
    double zWz_ = 0;
    std::unordered_map<int, Vector> columns_;
    size_t max_columns_ = 0;
    int bordered_steps_ = 0, factorized_steps_ = 0, columns_computed_ = 0, refinement_rounds_ = 0;
    double column_total_seconds_ = 0, factor_total_seconds_ = 0;  // reported, never decided on
    double a_factor_nonzeros_ = 0, a_factor_flops_ = 0;  // CHOLMOD's lnz and fl of A's factor
    SparseMatrix factored_A_;  // the operators behind the factor and the cache, to detect reuse
    Vector factored_W_;
    bool has_factor_ = false, reused_setup_ = false;
    double k_factor_flops_ = 0, k_factor_nonzeros_ = 0;  // of K's, once analysed
};

}  // namespace madcones::control
