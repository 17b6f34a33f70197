// ActiveSet::classify / counts / changes_from and ActiveSetHistory on hand-made cases.
#include <catch2/catch.hpp>

#include "control/active_set.hpp"
#include "control/regularizer.hpp"

using namespace madcones::control;

namespace {
Vector vec(std::initializer_list<double> x) {
    Vector v(static_cast<int>(x.size()));
    int i = 0;
    for (double a : x) v[i++] = a;
    return v;
}
}  // namespace

TEST_CASE("ActiveSet::classify distinguishes free, pinned-at-zero and pinned-at-bound", "[control][active_set]") {
    //                       inactive free+  free−  upper  lower  free at 0  pinned +  pinned −
    const Vector value = vec({0.0, 0.8, -0.3, 1.5707963, -1.5707963, 0.0, 0.3, -2.0});
    const Vector slope = vec({0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0});
    const ActiveSet s = ActiveSet::classify(value, slope);
    REQUIRE(s.size() == 8);
    CHECK(s.state(0) == IndexState::inactive);
    CHECK(s.state(1) == IndexState::positive);
    CHECK(s.state(2) == IndexState::negative);
    CHECK(s.state(3) == IndexState::at_upper);
    CHECK(s.state(4) == IndexState::at_lower);
    // A free index sitting exactly at μ = 0 (zero-weight site, or v = 0 in a box) counts as A⁺.
    CHECK(s.state(5) == IndexState::positive);
    // Pinned with μ > 0 is reported as at_upper whichever bound it is (e.g. lo = 0.3 > 0):
    // the label is the sign of μ, not which bound binds.
    CHECK(s.state(6) == IndexState::at_upper);
    CHECK(s.state(7) == IndexState::at_lower);
    CHECK(s.num_positive() == 4);  // 1, 3, 5, 6
    CHECK(s.num_negative() == 3);  // 2, 4, 7
    CHECK(s.num_free() == 3);      // 1, 2, 5
    CHECK_FALSE(s.empty_support());
}

TEST_CASE("ActiveSet from real prox values", "[control][active_set]") {
    // Bounded measure norm on [0, π/2] with λw = 1: v ↦ prox(v, 1).
    const double pi2 = 1.5707963267948966;
    const BoundedMeasureNorm R(1.0, Vector::Ones(5), Vector::Zero(5), Vector::Constant(5, pi2));
    const Vector v = vec({-3.0, 0.5, 1.7, 9.0, 1.0});
    Vector value(5), slope(5);
    for (int i = 0; i < 5; ++i) {
        const ProxValue p = R.prox(i, v[i], 1.0);
        value[i] = p.value;
        slope[i] = p.slope;
    }
    const ActiveSet s = ActiveSet::classify(value, slope);
    CHECK(s.state(0) == IndexState::inactive);  // clamped at the lower bound 0
    CHECK(s.state(1) == IndexState::inactive);  // inside the threshold
    CHECK(s.state(2) == IndexState::positive);  // 0.7, free
    CHECK(s.state(3) == IndexState::at_upper);  // π/2
    CHECK(s.num_positive() == 2);
    CHECK(s.num_negative() == 0);
    CHECK(s.num_free() == 1);
}

TEST_CASE("ActiveSet::changes_from and ActiveSetHistory", "[control][active_set]") {
    const ActiveSet a = ActiveSet::classify(vec({0, 1, -1, 0}), vec({0, 1, 1, 0}));
    const ActiveSet b = ActiveSet::classify(vec({0, 1, 0, 2}), vec({0, 1, 0, 0}));
    const ActiveSet c = ActiveSet::classify(vec({0, 1, -1}), vec({0, 1, 1}));
    CHECK(a.changes_from(a) == 0);
    CHECK(b.changes_from(a) == 2);  // index 2: negative → inactive, index 3: inactive → at_upper
    CHECK(a.changes_from(b) == 2);
    CHECK(c.changes_from(a) == 3);  // sizes differ: every index of c counts
    CHECK(a.changes_from(ActiveSet{}) == 4);
    CHECK(ActiveSet{}.changes_from(ActiveSet{}) == 0);
    // Same values, different slope (free vs pinned at the same μ) is a change.
    const ActiveSet d = ActiveSet::classify(vec({0, 1, -1, 0}), vec({0, 0, 1, 0}));
    CHECK(d.changes_from(a) == 1);
    const ActiveSet empty = ActiveSet::classify(vec({0, 0}), vec({0, 0}));
    CHECK(empty.empty_support());
    CHECK(empty.num_positive() + empty.num_negative() + empty.num_free() == 0);

    ActiveSetHistory h;
    CHECK(h.last_changes() == -1);
    h.record(a);
    CHECK(h.last_changes() == -1);
    h.record(b);
    CHECK(h.last_changes() == 2);
    h.record(b);
    CHECK(h.last_changes() == 0);
    CHECK(h.sets().size() == 3);
}
