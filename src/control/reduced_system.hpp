#pragma once
// Reduction of the Newton system (newton_system.hpp) to one SPD system in δφ, conventions.md §2:
//
//     (K + diag(b/a)) δφ = t + r_control/a   on indices with a > 0,
//     δφ_i = r_control_i / b_i               on indices with a = 0 (fixed),
//     K = A W⁻¹ Aᵀ,  t = −r_state − A W⁻¹ r_adjoint,
//
// then δμ = t − K δφ (fixed) or (b δφ − r_control)/a (free), δu = W⁻¹(Aᵀ δφ + r_adjoint).
// Fixed indices become identity rows and columns, so every step's matrix has K's sparsity
// pattern: one symbolic factorisation serves the whole solve. Used by the CHOLMOD and PETSc
// backends, which differ only in how they factor or iterate on the SPD matrix.
#include "control/newton_system.hpp"

namespace madcones::control {

class ReducedSystem {
public:
    explicit ReducedSystem(const ControlProblem& problem);

    // K itself (lower triangle included, full symmetric storage), every diagonal entry
    // structurally present. Formed on first use: the product A W⁻¹ Aᵀ is a noticeable part of a
    // small solve's set-up, and backends that never factorise K (lowrank) need only K·v.
    const SparseMatrix& pattern() const;
    // K v without forming K: A (W⁻¹ (Aᵀ v)), fewer operations than with K's denser pattern.
    Vector apply_K(const Vector& v) const;

    struct Reduced {
        SparseMatrix matrix;  // same pattern as K, full symmetric storage
        Vector rhs;
    };
    Reduced reduce(const NewtonSystem& system) const;

    // The reduced system before it is assembled: (K + diag(D)) δφ = rhs on the free indices
    // (a > 0; rhs = t + r_control/a, D = b/a), δφ = fixed_value on the fixed ones (a = 0; rhs
    // and D are 0 there). Backends that do not factorise K (lowrank) start from this.
    struct Split {
        Vector rhs, D, fixed_value;
        Mask fixed;
    };
    Split split(const NewtonSystem& system) const;
    NewtonStep recover(const NewtonSystem& system, const Vector& dphi) const;

private:
    const ControlProblem& problem_;
    Vector W_inv_;
    mutable SparseMatrix K_;                      // empty until pattern() is first called
    mutable std::vector<int> diagonal_position_;  // index into K_'s value array of entry (i, i)
};

}  // namespace madcones::control
