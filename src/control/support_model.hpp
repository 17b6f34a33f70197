#pragma once
// Exact greedy changes of a support — remove an atom, add one, move one — on the Gram matrix of
// an active-point session (active_point_session.hpp), for searches that thin or move supports
// (the cone budgets: problems/cones/removal_model.hpp).
//
// On a support F of atoms (control indices: `removable` ones and `fixed` ones that always stay)
// the support problem without its regularizer — every atom free and unbounded — is the
// equality-constrained quadratic problem
//     minimise J(x) = ½ xᵀH x − bᵀx + c   subject to zᵀx = β   (only with A's kernel z),
// H and b as in atom_responses.hpp, and J = ½‖Π(u − y_d)‖²_W is the tracking energy itself.
// The inverse P of its KKT matrix K = [0 zᵀ; z H] (the balance's multiplier ν first) is kept,
// which makes every change exact and cheap:
//  * removing atom i (the extra constraint x_i = 0) raises J by exactly x_i²/(2P_ii), and x and
//    P follow by a rank-one update (the "optimal brain surgeon" step): O(|F|²);
//  * adding atom j borders K by c = (z_j, H(F, j)): with v = P c and s = H_jj − cᵀv the new
//    atom's value is g_j/s and J falls by g_j²/(2s), where g_j = (b − Hx − νz)_j is the
//    adjoint φ_j of the current optimum — the session's kept response columns give it for
//    every j (else one state and one adjoint solve), and a screened atom's row H(F, j) comes
//    from the same columns, so it pays only for its diagonal (one solve; without the columns,
//    two for meeting it), cached by the session for later moves;
//  * an exchange is a removal followed by the best addition, kept if J falls.
// The model itself holds no n-vector per atom (the session's column cache is capped), so raw
// supports of thousands of atoms fit: the cost is the dense |F|×|F| algebra and the atoms'
// solves, not n·|F|² products.
#include <functional>
#include <memory>
#include <vector>

#include "control/active_point_session.hpp"
#include "control/control_problem.hpp"

namespace madcones::control {

// The atoms an addition evaluates exactly (each new one costs a solve or two, once).
struct AtomScreening {
    int top = 4;     // the largest first-order gains |g_j| (neighbours of the strongest peak)
    int peaks = 16;  // the largest local maxima of |g| over A's graph (distinct places)
};

class SupportModel {
public:
    // Whether a removable atom may take `value` after a change, given its `before` (the cone
    // budgets: a cone keeps a cone angle unless it had none).
    using Admissible = std::function<bool(double value, double before)>;

    // `problem` must be served by `session` (its regularizer is ignored); `addable` marks the
    // controls an addition may use (empty: all). Throws std::invalid_argument for a problem the
    // session does not serve or an atom listed twice, std::runtime_error if the balance cannot
    // be met on F (no atom with z_i ≠ 0).
    SupportModel(ActivePointSession& session, const ControlProblem& problem, const std::vector<int>& removable,
                 const std::vector<int>& fixed, std::vector<char> addable = {}, Admissible admissible = {});

    int removable_count() const { return static_cast<int>(removable_slot_.size()); }
    std::vector<int> removable_atoms() const;  // control indices, in a stable order
    // Indices (into removable_atoms()) of the `count` removals that raise J least, cheapest
    // first; removals the balance forbids or that make another atom inadmissible are skipped.
    std::vector<int> cheapest_removals(int count) const;
    int cheapest() const;  // −1: none
    double energy_after(int index) const;  // J after removing atom `index` (∞ if impossible)
    Vector controls_after(int index) const;
    void remove(int index);
    // Moves each removable atom in turn to the screened atom where (after its removal) an atom
    // lowers J most, if that lowers J; returns the number moved.
    int exchange_pass(const AtomScreening& screening = {});
    // Adds the screened atom that lowers J most; false if none does.
    bool add_atom(const AtomScreening& screening = {});

    double energy() const { return energy_; }  // J at the current optimum
    Vector controls() const { return controls(x_); }  // the optimum as a control vector
    Vector state() const { return state_of(controls()); }  // its u (one solve)
    // u of controls that meet the balance (controls_after(), controls()): one solve.
    Vector state_of(const Vector& controls) const;

private:
    struct Addition {
        int atom = -1;  // −1: none lowers J
        double drop = 0, value = 0, s = 0;
        Vector v;  // P c (the bordering)
    };
    Vector controls(const Vector& x) const;
    int row(int slot) const { return offset_ + slot; }
    double energy_of(const Vector& x) const;  // J of the slots' values x (one solve)
    void refit();                             // P, x and J afresh from the live atoms
    void drop_removed();
    bool exchange(int index, const AtomScreening& screening);
    Addition best_addition(const Eigen::MatrixXd& inv, const Vector& x, int free_slot, const AtomScreening& screening) const;
    int apply_addition(Eigen::MatrixXd inv, Vector x, const Addition& a, double below);
    bool admissible(double value, double before) const { return !shared_->admissible || shared_->admissible(value, before); }

    struct Shared {  // what copies of a model share
        const ControlProblem* problem = nullptr;
        std::vector<char> addable;
        Admissible admissible;
    };
    // The support problem's linear term for every control (kept by the session).
    const Vector& b() const { return session_->responses().data_gradient(); }
    // J's rise when the variable in row k is fixed at 0 (P_kk > 0).
    double rise(int k) const { return x_[k] * x_[k] / (2 * inv_(k, k)); }
    ActivePointSession* session_;
    std::shared_ptr<const Shared> shared_;
    std::vector<int> atom_;            // control index of each model variable (slot)
    std::vector<int> removable_slot_;  // slots of the removable atoms, in order
    std::vector<char> alive_;
    int offset_ = 0;                   // 1 with the kernel balance
    Eigen::MatrixXd inv_;              // P = K⁻¹ over (ν, slots)
    Vector x_;                         // (ν, values)
    bool downdated_ = false;           // P has seen downdates since its last refit
    double energy_ = 0;
};

}  // namespace madcones::control
