#pragma once
// User-facing parameters shared by every cone problem (paper §5, §8, App. A.2).
#include <limits>
#include <vector>

#include "fem/geometry.hpp"

namespace madcones::problems {

struct ConeSettings {
    // Sparsity weight, posed on the unit-area mesh (conventions.md §1): default 1/2, useful 0.1–1.
    double lambda = 0.5;
    // w_E: per-vertex weight of the distortion energy (empty: 1). Zero entries exclude a
    // vertex from the energy (region U_E).
    fem::Vector distortion_weight;
    // w_R: per-vertex cost of a cone (empty: 1).
    fem::Vector cone_weight;
    // Vertices where no cone may be placed (complement of U_R); empty: none.
    std::vector<char> no_cone;
    // Vertices whose distortion is not measured (complement of U_E): w_E = 0 there. The
    // problem then needs the unreduced backend (control::resolve_backend picks it).
    std::vector<char> no_distortion;
    // Prescribed cone sites whose angles are optimised at no cost (§8.1 "free cones").
    std::vector<int> free_cones;
    // Bounds on every cone angle (§8.2), e.g. [0, ∞) for positive cones only.
    double angle_lower = -std::numeric_limits<double>::infinity();
    double angle_upper = std::numeric_limits<double>::infinity();
    // False: the "no cones" reference of Fig. 10a (only the boundary treatment optimises).
    bool allow_cones = true;
    // Sparsity weight of the flattened boundary's curvature in the polygonal variant,
    // on the unit-area mesh (negative: use λ).
    double boundary_lambda = -1.0;
};

}  // namespace madcones::problems
