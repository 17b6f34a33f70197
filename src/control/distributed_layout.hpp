#pragma once
// How the distributed engine (distributed_active_point.hpp) spreads the controls over the
// ranks of PETSC_COMM_WORLD: rank r owns the global indices offsets[r] .. offsets[r+1] − 1 and
// holds only their entries of every vector; reductions and the ghost values a rank's rows of
// A reference are the only communication besides the state operator's solves.
#include <memory>
#include <string>
#include <vector>

#include "control/linear_algebra.hpp"

namespace madcones::control {

struct DistributedLayout {
    std::vector<int> offsets{0};  // first global index of each rank, and the total last
    int rank = 0;

    int first() const { return offsets[rank]; }
    int owned() const { return offsets[rank + 1] - offsets[rank]; }
    int size() const { return offsets.back(); }
    int ranks() const { return static_cast<int>(offsets.size()) - 1; }
    bool owns(int global) const { return global >= first() && global < offsets[rank + 1]; }
    int owner(int global) const;

    // The layout of `owned` entries on this rank, consecutive in rank order (collective).
    static DistributedLayout from_owned(int owned);

    // Collective reductions over the ranks.
    double sum(double local) const;
    double max(double local) const;
    int sum(int local) const;
    void sum_in_place(Eigen::MatrixXd& M) const;  // entrywise (same shape on every rank)
    // The entry with the largest value over the ranks, lowest global index on ties
    // (value −∞ and index −1 if every rank passes index −1).
    std::pair<double, int> max_location(double value, int global) const;
    // The owners' entries at `globals`, on every rank (one reduction).
    Vector values_at(const std::vector<int>& globals, const Vector& owned_values) const;
    // Every rank's `mine` concatenated in rank order, on every rank (collective).
    static std::vector<int> all_gather(const std::vector<int>& mine);
    static std::vector<double> all_gather(const std::vector<double>& mine);
    // Rank 0's `value`, on every rank (collective; the others' argument is ignored).
    static std::string broadcast(std::string value);
};

// This rank's rows of a distributed matrix A with the values of a distributed vector at the
// ghost indices they reference (their columns outside the rank's range), by a PETSc ghosted
// vector and its scatter: products A x and neighbourhood tests on owned entries.
class GhostValues {
public:
    GhostValues(const DistributedLayout& layout, const Eigen::SparseMatrix<double, Eigen::RowMajor>& owned_rows);
    ~GhostValues();
    GhostValues(const GhostValues&) = delete;
    GhostValues& operator=(const GhostValues&) = delete;

    // Collective: the owned entries and, after them, the ghosts' (ascending global index).
    Vector with_ghosts(const Vector& owned_values) const;
    // Local index (owned first, then ghosts) of every global index this rank's rows use.
    int local_index(int global) const;
    // Collective: this rank's entries of A x, from its entries of x.
    Vector apply(const Vector& owned_values) const { return local_rows_ * with_ghosts(owned_values); }
    // The rows with local column indices (owned first, then ghosts).
    const Eigen::SparseMatrix<double, Eigen::RowMajor>& local_rows() const { return local_rows_; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    DistributedLayout layout_;
    std::vector<int> ghosts_;  // sorted
    Eigen::SparseMatrix<double, Eigen::RowMajor> local_rows_;
};

}  // namespace madcones::control
