#include "problems/cones/feature_size.hpp"

#include <stdexcept>

namespace madcones::problems {

FeatureSizeWeights feature_size_weights(const fem::MeshGeometry& g, double epsilon) {
    if (!(epsilon > 0)) throw std::invalid_argument("feature-size ε must be positive");
    const fem::Vector& M = g.lumped_mass();
    const fem::Vector r = ((g.angle_defect() + g.geodesic_curvature()).cwiseAbs().cwiseQuotient(M).array() + epsilon).inverse();
    auto unit_mean = [&](fem::Vector w) { return fem::Vector(w / (w.dot(M) / M.sum())); };
    return {unit_mean(r), unit_mean(r.cwiseInverse())};
}

}  // namespace madcones::problems
