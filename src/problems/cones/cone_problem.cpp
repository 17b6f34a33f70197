#include "problems/cones/cone_problem.hpp"

#include <stdexcept>

namespace madcones::problems {

ConeProblem::ConeProblem(const fem::MeshGeometry& geometry, ConeSettings settings)
    : geometry_(geometry), settings_(std::move(settings)) {
    const int n = geometry.mesh().num_vertices();
    auto check_length = [n](const auto& v, const char* what) {
        if (v.size() != 0 && static_cast<int>(v.size()) != n)
            throw std::invalid_argument(std::string(what) + " has " + std::to_string(v.size()) + " entries but the mesh has " +
                                        std::to_string(n) + " vertices");
    };
    check_length(settings_.distortion_weight, "distortion weight");
    check_length(settings_.cone_weight, "cone weight");
    check_length(settings_.no_cone, "no-cone mask");
    for (int v : settings_.free_cones)
        if (v < 0 || v >= n) throw std::invalid_argument("free cone vertex " + std::to_string(v) + " is out of range");
    if (!(settings_.lambda > 0) || !std::isfinite(settings_.lambda)) throw std::invalid_argument("λ must be positive and finite");
    if (!(settings_.angle_lower <= 0 && settings_.angle_upper >= 0))
        throw std::invalid_argument("cone angle bounds must contain 0 (no cone is always allowed)");
}

fem::Vector ConeProblem::distortion_weight() const {
    return settings_.distortion_weight.size() ? settings_.distortion_weight
                                              : fem::Vector::Ones(geometry_.mesh().num_vertices());
}

fem::Vector ConeProblem::cone_weight() const {
    fem::Vector w = settings_.cone_weight.size() ? settings_.cone_weight : fem::Vector::Ones(geometry_.mesh().num_vertices());
    for (int v : settings_.free_cones) w[v] = 0.0;
    return w;
}

std::shared_ptr<const control::Regularizer> ConeProblem::cone_regularizer(const std::vector<int>& indices) const {
    const fem::Vector w = cone_weight();
    const int k = static_cast<int>(indices.size());
    fem::Vector wk(k), lo(k), hi(k);
    control::Mask excluded(k, 0);
    for (int j = 0; j < k; ++j) {
        const int v = indices[j];
        wk[j] = w[v];
        lo[j] = settings_.angle_lower;
        hi[j] = settings_.angle_upper;
        if (!settings_.no_cone.empty() && settings_.no_cone[v]) excluded[j] = 1;
    }
    return std::make_shared<control::BoundedMeasureNorm>(settings_.lambda, wk, lo, hi, excluded);
}

}  // namespace madcones::problems
