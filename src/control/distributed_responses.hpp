#pragma once
// AtomResponses (atom_responses.hpp) for the distributed engine: the one factorisation of the
// grounded state operator over the ranks (PetscStateFactor from each rank's rows), the state
// and adjoint of a control, and the Gram matrix of the atoms met — with every n-vector held
// as this rank's entries only. The Gram matrix (atoms × atoms) is the same on every rank: a
// new atom's entries against the others are the owners' entries of its response, summed over
// the ranks.
//
// Same mathematics as the serial class: ê_i balanced against the kernel z by q (zᵀq = 1, at
// the ground index), Π removing the state's component along z in W's inner product, and the
// ground index where |z| is largest (the lowest global index among equals).
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "control/distributed_layout.hpp"
#include "control/petsc_state_factor.hpp"

namespace madcones::control {

class DistributedResponses {
public:
    // Collective; factorises A (Cholesky, LU if that fails). A must be symmetric.
    DistributedResponses(const DistributedLayout& layout, const Eigen::SparseMatrix<double, Eigen::RowMajor>& A_rows,
                         const Vector& W, const Vector& f, const std::optional<Vector>& kernel);

    Vector state(const Vector& mu) const;                  // u for controls μ (balanced)
    Vector adjoint_gradient(const Vector& u) const;        // balanced −∇ of ½‖u‖²_W
    const Vector& data_gradient() const;                   // the support problem's b on this rank
    void require(const std::vector<int>& atoms);           // collective: the Gram rows of new atoms
    Eigen::MatrixXd gram(const std::vector<int>& atoms) const;
    double gram(int i, int j) const { return G_(slot_.at(i), slot_.at(j)); }

    // A's rows with their ghost values (for A x and neighbourhood tests), shared by the solves.
    const GhostValues& ghosts() const { return ghosts_; }
    int ground() const { return ground_; }
    int rhs_solves() const { return rhs_solves_; }
    int met() const { return static_cast<int>(atom_of_slot_.size()); }
    // What solves with A: "MUMPS Cholesky of A", "cg + gamg on A", ...
    std::string description() const { return factor_->description() + (factor_->is_factorization() ? " of A" : " on A"); }

private:
    void balance(Eigen::MatrixXd& R) const;
    Eigen::MatrixXd solve(Eigen::MatrixXd R) const;  // grounded solve of owned rows
    void solve_new(const std::vector<int>& fresh);    // one block of new atoms' Gram rows
    Vector project(Vector v) const;
    Vector balanced_dual(Vector phi) const;

    const DistributedLayout& layout_;
    GhostValues ghosts_;
    const Vector &W_, &f_;
    std::optional<Vector> z_;
    int ground_ = -1;
    Vector Wz_;
    double zWz_ = 1, zz_ = 1;
    std::unique_ptr<PetscStateFactor> factor_;
    mutable int rhs_solves_ = 0;
    mutable Vector b_;
    mutable bool have_b_ = false;
    std::unordered_map<int, int> slot_;
    std::vector<int> atom_of_slot_;
    Eigen::MatrixXd G_;
};

}  // namespace madcones::control
