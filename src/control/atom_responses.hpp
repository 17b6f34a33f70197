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
//
// The second solve of a new atom gives more than its Gram row: the whole column
// R_a = H(·, a) over every control, so that the adjoint of controls x on atoms S is
// φ = b − Σ_a x_a R_a without a solve. Those columns are kept while they fit a second, smaller
// memory cap (oldest forgotten first): on small and mid-sized meshes the greedy moves of the
// cone budgets (support_model.hpp) then need no solve for their gains; on large meshes few fit
// and adjoint_of() solves.
#include <cassert>
#include <list>
#include <unordered_map>
#include <vector>

#include "control/control_problem.hpp"
#include "control/state_operator.hpp"

namespace madcones::control {

class AtomResponses {
public:
    AtomResponses(const ControlProblem& problem, const StateOperator& op, double memory_cap_bytes = 2e9,
                  double column_memory_bytes = 2.5e8);

    // u for the controls μ (which must balance the kernel: zᵀμ = zᵀf).
    Vector state(const Vector& mu) const;
    // −∇ of ½‖u − y_d‖²_W with respect to the controls, balanced (qᵀφ = 0).
    Vector adjoint_gradient(const Vector& u) const;
    // The gradient at μ = 0 of the balanced data: the support problem's linear term b
    // (two solves the first time, then kept).
    const Vector& data_gradient() const;
    // adjoint_gradient(state(μ)) for μ = Σ x_a e_{atoms[a]} (balanced): from the kept columns
    // when every atom with x_a ≠ 0 has one, else by a state and an adjoint solve.
    Vector adjoint_of(const std::vector<int>& atoms, const Vector& x) const;
    int kept_columns() const { return static_cast<int>(columns_.size()); }
    // R_a = H(·, a) over every control if kept (null otherwise); marks it recently used.
    const Vector* kept_column(int atom) const;
    // H_jj of `atoms` without meeting them: from the Gram matrix if met, else ‖Π A⁻¹ ê_j‖²_W by
    // one block solve (half of what meeting an atom costs), kept. For screening candidates
    // whose row against a support comes from the support's kept columns (support_model.hpp).
    void require_diagonal(const std::vector<int>& atoms);
    double diagonal(int atom) const;  // after require_diagonal() or require()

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
    // Π A⁻¹ ê_a of `atoms` (one block solve): their state responses.
    Eigen::MatrixXd state_responses(const std::vector<int>& atoms) const;
    // The columns R_a of `atoms` (two block solves), kept within the column cap.
    Eigen::MatrixXd responses_of(const std::vector<int>& atoms) const;

    const ControlProblem& p_;
    const StateOperator& op_;
    Vector y_, q_, Wz_;
    double zWz_ = 1;
    int max_slots_;
    std::vector<int> slot_;          // atom → slot of G_, −1 if not met
    std::vector<int> atom_of_slot_;  // slot → atom
    Eigen::MatrixXd G_;              // leading met()×met() block used; grows by doubling
    int forgotten_ = 0;
    mutable Vector b_;               // data_gradient(), once computed
    // R_a by atom, least recently used first (the support's columns are used by every
    // adjoint_of; screened atoms' columns, many more, are used once or twice).
    mutable std::list<std::pair<int, Vector>> columns_;
    mutable std::unordered_map<int, std::list<std::pair<int, Vector>>::iterator> column_of_;
    size_t max_columns_ = 0;
    std::unordered_map<int, double> diagonal_;  // H_jj of atoms not met
};

}  // namespace madcones::control
