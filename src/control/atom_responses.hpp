#pragma once
// What the active-point solver (active_point.hpp) knows about the map from controls to
// state, on one factorisation of A (StateOperator): the state of a control, the adjoint
// gradient, and the Gram matrix H of the atoms' state responses in W's inner product,
//     H_ij = ⟨Π A⁻¹ ê_i, Π A⁻¹ ê_j⟩_W,
// the finite-dimensional problem's matrix (support_problem.hpp). ê_i is the unit control at
// index i, balanced against the kernel z of a singular A; Π removes the state's component
// along z (it is fixed by optimality, zᵀW(u − y_d) = 0).
//
// H is kept only among the atoms the run has met (they may leave the support and return),
// as a dense matrix over those atoms, never as n-vectors per atom: a new atom's two solves
// give its whole row, H(new, ·) for every atom met so far, and the n-vectors are dropped.
// New atoms are solved as blocks of right-hand sides. When the matrix would outgrow its
// memory cap, atoms outside the current support are forgotten (and solved again if they come
// back).
#include <cassert>
#include <vector>

#include "control/control_problem.hpp"
#include "control/state_operator.hpp"

namespace madcones::control {

class AtomResponses {
public:
    AtomResponses(const ControlProblem& problem, const StateOperator& op, double memory_cap_bytes = 2e9);

    // u for the controls μ (which must balance the kernel: zᵀμ = zᵀf).
    Vector state(const Vector& mu) const;
    // −∇ of ½‖u − y_d‖²_W with respect to the controls, balanced (qᵀφ = 0).
    Vector adjoint_gradient(const Vector& u) const;
    // The gradient at μ = 0 of the balanced data: the support problem's linear term b.
    Vector data_gradient() const;

    // Make H available among `atoms` (every one becomes met; the new ones by block solves).
    void require(const std::vector<int>& atoms);
    // H(atoms, atoms); every atom required.
    Eigen::MatrixXd gram(const std::vector<int>& atoms) const;
    double gram(int i, int j) const {
        assert(slot_[i] >= 0 && slot_[j] >= 0 && "AtomResponses::gram: require() the atoms first");
        return G_(slot_[i], slot_[j]);
    }

    int met() const { return static_cast<int>(atom_of_slot_.size()); }
    int forgotten() const { return forgotten_; }  // atoms dropped by the memory cap

private:
    Vector project(Vector v) const;
    Vector balanced_dual(Vector phi) const;
    void forget_all_but(const std::vector<int>& keep);
    void solve_new(const std::vector<int>& fresh);

    const ControlProblem& p_;
    const StateOperator& op_;
    Vector y_, q_, Wz_;
    double zWz_ = 1;
    int max_slots_;
    std::vector<int> slot_;          // atom → slot of G_, −1 if not met
    std::vector<int> atom_of_slot_;  // slot → atom
    Eigen::MatrixXd G_;              // leading met()×met() block used; grows by doubling
    int forgotten_ = 0;
};

}  // namespace madcones::control
