#pragma once
// Exact greedy cone removal, exchange moves and additions for the cone budgets
// (cone_budget.hpp's thinning of large supports): the cone problem's reading of the engine's
// control::SupportModel (control/support_model.hpp), which holds the mathematics.
//
// On a fixed support F the re-optimisation of the angles is an equality-constrained quadratic
// problem (the balance zᵀμ = zᵀf when A has the constants in its kernel); removing a cone,
// adding one at a new vertex and moving one are exact rank-one changes of its KKT inverse,
// O(|F|²) each, on the Gram matrix of an active-point session — the factorisation of A and the
// atoms' responses that the search's pdap solves already hold, or a session of the model's own.
//
// Applies when every free site is unbounded and unpriced after restriction: cone sites without
// angle bounds, and boundary-data sites that are free (neumann, optimal-dirichlet) or pinned;
// not to polygonal/convex boundaries, angle bounds or masked distortion (applicable() says).
//
// Exchange moves (exchange_pass) are the discrete counterpart of MovingCones' continuous cone
// motion: each cone in turn goes to the vertex where it lowers the energy most, among the
// screened vertices; the first-order gain of every vertex is one adjoint of the current optimum.
#include <memory>
#include <vector>

#include "control/active_point_session.hpp"
#include "control/support_model.hpp"
#include "problems/cones/cone_problem.hpp"

namespace madcones::problems {

// The vertices a move or an addition evaluates exactly (each new one costs a solve or two, once).
using SiteScreening = control::AtomScreening;

class RemovalModel {
public:
    static bool applicable(const ConeProblem& problem);
    // `session` must serve the problem's control problem (ActivePointSession::serves); null: the
    // model factorises A in a session of its own (copies of the model share it).
    RemovalModel(const ConeProblem& problem, const std::vector<int>& cone_vertices,
                 control::ActivePointSession* session = nullptr);

    int cones() const { return model_.removable_count(); }
    std::vector<int> cone_vertices() const;
    // Index (into cone_vertices()) of the cone whose removal raises the energy least (−1: none).
    // Removals, moves and additions never give a cone an angle defect ≥ 2π (a cone angle ≤ 0,
    // which no flattening realises) unless it had one before.
    int cheapest() const { return model_.cheapest(); }
    // Indices of the `count` cheapest such removals, cheapest first.
    std::vector<int> cheapest_removals(int count) const { return model_.cheapest_removals(count); }
    void remove(int index) { model_.remove(index); }
    // rms_u() if cone `index` were removed. With unit distortion weights RMS u = √(2·energy)
    // and the energy rise is known in O(1); `exact` (or other weights) evaluates the state (one solve).
    double rms_u_after(int index, bool exact = true) const;
    // Moves each cone in turn to the vertex where (after its removal) a cone lowers the energy
    // most — among the screened vertices, evaluated exactly — if that lowers the energy.
    // Returns the number of cones moved.
    int exchange_pass(const SiteScreening& screening = {}) { return model_.exchange_pass(screening); }
    // Adds a cone at the vertex where it lowers the energy most (among the screened vertices,
    // evaluated exactly); false if none lowers it.
    bool add_cone(const SiteScreening& screening = {}) { return model_.add_atom(screening); }
    double energy() const { return model_.energy(); }  // ½uᵀWu at the current optimum (u with its optimal constant)
    double rms_u() const;                              // rms_log_scale of the current optimum
    // Engine vectors of the current optimum (a start for the engine's re-optimisation).
    fem::Vector engine_u() const { return model_.state(); }
    fem::Vector engine_mu() const { return model_.controls(); }

private:
    double rms_of(const fem::Vector& mu) const;

    const ConeProblem* problem_;
    std::shared_ptr<control::ActivePointSession> own_session_;  // when none was given
    control::SupportModel model_;
    bool unit_weights_ = false;  // W is the lumped mass: RMS u = √(2·energy / area)
    double area_ = 1;
};

}  // namespace madcones::problems
