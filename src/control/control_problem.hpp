#pragma once
// The discrete measure-space optimal control problem the engine solves:
//
//     minimise   ½ (u − y_d)ᵀ W (u − y_d) + R(μ)
//     subject to A u = f − μ
//
// u: state (n), μ: nodal Dirac weights of the measure-valued control (n; App. B's variational
// discretisation), W: positive diagonal weight of the tracking term (a lumped mass), R:
// separable convex regularizer (control/regularizer.hpp). A is square and may be singular
// with a one-dimensional kernel spanned by a positive vector z (a closed surface: A = L,
// z = 1), which the problem must then declare: the engine treats that mode explicitly
// (conventions.md §3), and optimality fixes the state's component along z by zᵀW(u − y_d) = 0.
//
// Boundary controls are not a separate mechanism: a boundary variant poses A over all
// vertices and puts the boundary data (Neumann data) into μ at boundary indices, priced by
// their own per-index regularizer terms (zero cost = optimised freely).
//
// With lumped W the pre-dual (conventions.md §2) is the bound-constrained QP
//     max_φ  gᵀφ − ½ φᵀ K φ − R*(Bᵀφ),   K = A W⁻¹ Aᵀ,  g = f − A y_d,
// with u = y_d + W⁻¹ Aᵀ φ and (B = I) μ = g − K φ. The control sees φ through ψ = Bᵀφ.
#include <memory>
#include <optional>

#include "control/linear_algebra.hpp"
#include "control/regularizer.hpp"

namespace madcones::control {

struct ControlProblem {
    SparseMatrix A;
    // Control operator: the state equation is A u = f − B μ with μ ∈ ℝᵐ. Empty means the
    // identity (nodal Dirac measures, m = n), which is what the reduced backends require;
    // a general B (e.g. a function-valued control through a mass matrix, the naive L¹
    // discretisation of Fig. 8) needs the unreduced backend.
    SparseMatrix B;
    // Diagonal, ≥ 0 and not all zero. A zero W_i takes u_i out of the tracking term (a
    // distortion mask): the pre-dual then has the equality constraint (Aᵀφ)_i = 0, which only
    // the unreduced backend can represent (needs_unreduced_backend()).
    Vector W;
    Vector f;
    Vector y_target;  // y_d; empty means zero
    std::optional<Vector> kernel;  // z > 0 with A z = 0 and Aᵀ z = 0, if A is singular
    std::shared_ptr<const Regularizer> regularizer;
    // Per-control weight s_j of the Moreau–Yosida term (γ/2) Σ_j s_j μ_j² (empty: 1, the
    // paper's nodal choice). With s_j = 1/M_jj the term is (γ/2)‖μ/M‖²_{L²(M)}, the L² norm of
    // the measure's density: a fixed γ then means the same on every refinement of a mesh.
    Vector regularization_weight;
    double my_weight(int j) const { return regularization_weight.size() ? regularization_weight[j] : 1.0; }

    int size() const { return static_cast<int>(f.size()); }
    bool has_control_operator() const { return B.size() != 0; }
    bool has_zero_weights() const { return W.size() && (W.array() == 0.0).any(); }
    // The reduced SPD systems K = A W⁻¹ Aᵀ exist only for B = I and W > 0.
    bool needs_unreduced_backend() const { return has_control_operator() || has_zero_weights(); }
    // W⁻¹ where W > 0 and 0 where W = 0 (the masked indices carry no tracking term).
    Vector W_pseudo_inverse() const;
    // The state on the adjoint equation's solution set, u = y_d + W⁻¹Aᵀφ, where W > 0; at
    // masked indices u is a free unknown and keeps the value of `u`.
    Vector state_from_adjoint(const Vector& phi, const Vector& u) const;
    int num_controls() const { return has_control_operator() ? static_cast<int>(B.cols()) : size(); }
    Vector apply_B(const Vector& mu) const { return has_control_operator() ? Vector(B * mu) : mu; }
    Vector apply_Bt(const Vector& phi) const { return has_control_operator() ? Vector(B.transpose() * phi) : phi; }
    Vector target() const { return y_target.size() ? y_target : Vector::Zero(size()); }
    // Throws std::invalid_argument describing the first inconsistency found, including an
    // infeasible kernel balance (the controls' bounds cannot make zᵀμ = zᵀf).
    void check() const;
    // Range of zᵀμ over the regularizer's domain (requires a kernel).
    std::pair<double, double> kernel_balance_range() const;
};

}  // namespace madcones::control
