#pragma once
// What several active-point solves (active_point.hpp) of one problem can share: the
// factorisation of A and the Gram matrix of the atoms met. Problems that differ only in their
// regularizer — another λ, a fixed support, masks, bounds, capped angles — have the same A,
// W, f, y_d and kernel, hence the same state map and the same Gram entries, so a λ path, a
// re-optimisation on a fixed support or a greedy removal pays the factorisation once and
// every atom's two solves once.
#include <memory>

#include "control/atom_responses.hpp"
#include "control/control_problem.hpp"
#include "control/state_operator.hpp"

namespace madcones::control {

// Memory for the Gram matrix among the atoms met (AtomResponses' cap), the default of every
// session (ActivePointOptions::gram_memory_bytes has the same 2e9 for the sessions it makes).
inline constexpr double kDefaultGramMemoryBytes = 2e9;

class ActivePointSession {
public:
    // Factorises A (StateOperator, by `how`); throws as it does.
    explicit ActivePointSession(const ControlProblem& problem, double gram_memory_bytes = kDefaultGramMemoryBytes,
                                StateFactorization how = StateFactorization::cholmod);
    ActivePointSession(const ActivePointSession&) = delete;
    ActivePointSession& operator=(const ActivePointSession&) = delete;

    // Whether `problem` has this session's A, W, f, y_d and kernel (its regularizer is free).
    bool serves(const ControlProblem& problem) const;

    const StateOperator& state_operator() const { return op_; }
    AtomResponses& responses() { return responses_; }
    // Factorisations of A not yet reported by a solve (the session's own, the first time):
    // summed over the solves of a session they give the true count.
    int take_unreported_factorizations() {
        const int n = op_.factorizations() - reported_factorizations_;
        reported_factorizations_ = op_.factorizations();
        return n;
    }

private:
    int reported_factorizations_ = 0;
    ControlProblem data_;  // the data the cache depends on (a copy: callers' problems come and go)
    StateOperator op_;
    AtomResponses responses_;
};

}  // namespace madcones::control
