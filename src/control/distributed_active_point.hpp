#pragma once
// The active-point solver (active_point.hpp) on data distributed over the ranks of
// PETSC_COMM_WORLD: each rank holds its rows of A and its entries of every vector, never a
// whole one (doc/distributed.md). Same algorithm, step for step, as solve_active_point:
//   - state, adjoint and the atoms' responses by the one distributed factorisation
//     (distributed_responses.hpp);
//   - the certificate from owned entries and reductions, A u from owned rows and ghost values;
//   - insertion: each rank's local maxima of the violation over A's graph (ghost values of
//     the violation from the neighbouring ranks), the largest of them over all ranks
//     (gathered, ordered by violation and then global index, the same on every rank);
//   - the support problem on the atoms' Gram matrix, replicated: every rank solves the same
//     small problem with the same bits, so every rank takes the same decisions.
// Scope (what the cone problems' default runs need): y_d = 0, A symmetric, nodal controls,
// W > 0, the weighted measure norm with bounds; no warm start, no session shared between
// solves, no Gram memory cap.
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/active_point.hpp"
#include "control/certificate.hpp"
#include "control/distributed_layout.hpp"

namespace madcones::control {

// A failure every rank meets alike (it follows from replicated or reduced data), so every
// rank throws it and they stop together; any other exception on the distributed path may be
// one rank's alone, and the ranks cannot agree on it (madcones aborts them).
struct CollectiveFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct DistributedControlProblem {
    DistributedLayout layout;
    // This rank's rows, global columns; shared by problems that differ only in their
    // regularizer (a re-optimisation on a fixed support), so it is never copied.
    std::shared_ptr<const Eigen::SparseMatrix<double, Eigen::RowMajor>> A;
    Vector W, f;                                     // this rank's entries
    std::optional<Vector> kernel;                    // z's entries here, if A is singular
    Vector cost, lower, upper;                       // the regularizer Σ cost_i|μ_i|, lower ≤ μ ≤ upper
};

struct DistributedSolveResult {
    bool converged = false;
    bool stopped_early = false;
    std::string note;
    Certificate certificate;  // global (the same on every rank)
    Vector u, phi, mu;        // this rank's entries
    std::vector<int> atoms;   // the support, global indices (every rank)
    Vector weights;           // μ on the support (every rank)
    std::vector<IterationRecord> history;
    int rhs_solves = 0;
    double seconds = 0;
    std::string backend;
};

class DistributedResponses;

// Collective. Throws std::invalid_argument (on every rank) for data outside the scope above or
// an infeasible kernel balance, CollectiveFailure if a support problem fails.
// `responses`, if given, supplies the factorisation and the Gram matrix (and keeps what this
// solve adds): it must have been made for this problem's A, W, f and kernel — problems that
// differ only in cost and bounds (a re-optimisation on a fixed support) share it. The solve
// starts from the free sites and `start_atoms` (global indices, the same on every rank).
DistributedSolveResult solve_active_point_distributed(const DistributedControlProblem& problem,
                                                      const ActivePointOptions& options = {},
                                                      DistributedResponses* responses = nullptr,
                                                      const std::vector<int>& start_atoms = {});

// The certificate of (u, φ, μ) from this rank's entries (collective); `ghosts` serves A's rows.
Certificate certify_distributed(const DistributedControlProblem& problem, const GhostValues& ghosts, const Vector& u,
                                const Vector& phi, const Vector& mu);

}  // namespace madcones::control
