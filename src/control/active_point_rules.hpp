#pragma once
// The decisions the active-point solver takes at every iteration, shared by its serial
// (active_point.cpp) and distributed (distributed_active_point.cpp) implementations so that
// both stop, accept and correct by the same rules.
#include <algorithm>
#include <cmath>

#include "control/active_point.hpp"
#include "control/certificate.hpp"

namespace madcones::control {

// prox of c|·| + indicator([lo, hi]) at v, with step 1.
inline double prox_l1_box(double c, double lo, double hi, double v) {
    const double s = v > c ? v - c : v < -c ? v + c : 0.0;
    return std::clamp(s, lo, hi);
}

// Certified: the relative duality gap and the prox residual (relative to the data scale)
// within the tolerances.
inline bool active_point_done(const Certificate& c, double worst, double scale, const ActivePointOptions& o) {
    return std::abs(c.relative_gap()) <= o.gap_tolerance && worst <= o.tolerance * scale;
}

// Nothing to insert (or only atoms that do not stay), yet not certified: the support problem
// was solved with Gram rows whose round-off (thousands of atoms) exceeds the tolerance.
// Defect correction then moves b by the difference between the fresh φ and the model's on
// the support and solves again, a few rounds at most. A round that did not halve the residual
// will not be followed by one that does: the floor is the state solves' own round-off (a
// 400k-vertex bull stalls at 3e-11).
class DefectCorrection {
public:
    // Whether to try another round, given the current prox residual; if not, the solve ends.
    bool another_round(double worst) {
        const bool stalled = rounds_ > 0 && worst > 0.5 * residual_before_;
        residual_before_ = worst;
        return rounds_++ < 3 && !stalled;
    }
    // At the end: as close as round-off on this mesh allows, converged if the certificate
    // still meets the acceptance bar (ill-conditioned meshes: mpi_triang.off, triceratops.off).
    static bool accepted(const Certificate& c, double worst, double scale, const ActivePointOptions& o) {
        return std::abs(c.relative_gap()) <= o.accept_gap && worst <= o.accept_gap * scale;
    }

private:
    int rounds_ = 0;
    double residual_before_ = 0;
};

}  // namespace madcones::control
