#pragma once
// Feature-size weighting of §8.1: r_i = 1 / (|Ω_i| / M_i + ε) from the angle defect and the
// lumped (barycentric) area, then w_E = r and w_R = 1/r. Both are rescaled to unit
// area-weighted mean so that λ keeps its meaning on the unit-area mesh. (The paper's prose
// calls r "small in flat regions"; its formula makes r large there, as a feature size
// should be. We follow the formula.)
#include "fem/geometry.hpp"

namespace madcones::problems {

struct FeatureSizeWeights {
    fem::Vector distortion;  // w_E
    fem::Vector cone;        // w_R
};

FeatureSizeWeights feature_size_weights(const fem::MeshGeometry& geometry, double epsilon = 1.0);

}  // namespace madcones::problems
