#include "control/active_set.hpp"

namespace madcones::control {

ActiveSet ActiveSet::classify(const Vector& value, const Vector& slope) {
    ActiveSet s;
    s.state_.resize(value.size());
    for (int i = 0; i < value.size(); ++i) {
        if (slope[i] > 0.0) s.state_[i] = value[i] < 0.0 ? IndexState::negative : IndexState::positive;
        else if (value[i] > 0.0) s.state_[i] = IndexState::at_upper;
        else if (value[i] < 0.0) s.state_[i] = IndexState::at_lower;
        else s.state_[i] = IndexState::inactive;
    }
    return s;
}

int ActiveSet::num_positive() const {
    int k = 0;
    for (auto st : state_) k += st == IndexState::positive || st == IndexState::at_upper;
    return k;
}

int ActiveSet::num_negative() const {
    int k = 0;
    for (auto st : state_) k += st == IndexState::negative || st == IndexState::at_lower;
    return k;
}

int ActiveSet::num_free() const {
    int k = 0;
    for (auto st : state_) k += st == IndexState::positive || st == IndexState::negative;
    return k;
}

int ActiveSet::changes_from(const ActiveSet& previous) const {
    if (previous.size() != size()) return size();
    int k = 0;
    for (int i = 0; i < size(); ++i) k += state_[i] != previous.state_[i];
    return k;
}

}  // namespace madcones::control
