#pragma once
// Active-set bookkeeping (paper §5.3.1), shared by the Newton loop (stopping test, Jacobian)
// and the certificate. An index is classified by the piece of the prox it sits on: where the
// prox has slope > 0 the control is free to move ("active": μ > 0 is A⁺, μ < 0 is A⁻); where
// the slope is 0 it is pinned, either at 0 (inactive) or at a bound (A⁺/A⁻ "at bound").
#include <vector>

#include "control/linear_algebra.hpp"

namespace madcones::control {

enum class IndexState : unsigned char { inactive, positive, negative, at_upper, at_lower };

class ActiveSet {
public:
    ActiveSet() = default;
    // Classify every index from the prox value and slope at the current iterate.
    static ActiveSet classify(const Vector& prox_value, const Vector& prox_slope);

    int size() const { return static_cast<int>(state_.size()); }
    IndexState state(int i) const { return state_[i]; }
    int num_positive() const;  // |A⁺|: μ > 0 (free or at an upper bound)
    int num_negative() const;  // |A⁻|: μ < 0
    int num_free() const;      // slope > 0: the indices whose φ is pinned by Newton
    // Number of indices whose state differs from `previous` (all of them if sizes differ).
    int changes_from(const ActiveSet& previous) const;
    bool empty_support() const { return num_positive() + num_negative() == 0; }

private:
    std::vector<IndexState> state_;
};

// The sets of a whole solve, in order: what an analysis of the active-set history needs.
class ActiveSetHistory {
public:
    void record(const ActiveSet& set) { sets_.push_back(set); }
    const std::vector<ActiveSet>& sets() const { return sets_; }
    int last_changes() const { return sets_.size() < 2 ? -1 : sets_.back().changes_from(sets_[sets_.size() - 2]); }

private:
    std::vector<ActiveSet> sets_;
};

}  // namespace madcones::control
