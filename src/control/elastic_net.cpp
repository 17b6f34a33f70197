#include "control/elastic_net.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace madcones::control {

namespace {
bool finite_nonnegative(double x) { return x >= 0.0 && std::isfinite(x); }
}  // namespace

ElasticNet::ElasticNet(double alpha, const Vector& w, double beta, const Vector& m) {
    if (!finite_nonnegative(alpha) || !finite_nonnegative(beta))
        throw std::invalid_argument("elastic net: α and β must be finite and non-negative");
    if (w.size() != m.size()) throw std::invalid_argument("elastic net: weight vectors differ in length");
    for (Eigen::Index i = 0; i < w.size(); ++i)
        if (!finite_nonnegative(w[i]) || !finite_nonnegative(m[i]))
            throw std::invalid_argument("elastic net: weights must be finite and non-negative");
    l1_ = alpha * w;
    l2_ = beta * m;
}

double ElasticNet::value(int i, double mu) const { return l1_[i] * std::abs(mu) + 0.5 * l2_[i] * mu * mu; }

double ElasticNet::conjugate(int i, double phi) const {
    // sup_μ φμ − c|μ| − (q/2)μ² is attained at μ = soft(φ, c)/q, giving (|φ| − c)₊²/(2q); for
    // q = 0 it is the indicator of |φ| ≤ c (the measure norm's box).
    const double excess = std::abs(phi) - l1_[i];
    if (l2_[i] == 0.0) return excess > 0.0 ? kInfinity : 0.0;
    return excess > 0.0 ? excess * excess / (2.0 * l2_[i]) : 0.0;
}

ProxValue ElasticNet::prox(int i, double v, double t) const {
    // 0 ∈ t c ∂|μ| + t q μ + μ − v: soft-threshold, then shrink by 1 + t q. The slope on the free
    // piece is 1/(1 + t q) ∈ (0, 1], not 0/1: Newton is then no longer a pure active-set method,
    // which the engine allows (doc/regularizers.md).
    const double thr = t * l1_[i], d = 1.0 + t * l2_[i];
    if (v > thr) return {(v - thr) / d, 1.0 / d};
    if (v < -thr) return {(v + thr) / d, 1.0 / d};
    return {0.0, 0.0};
}

double ElasticNet::project_dual(int i, double phi) const {
    if (l2_[i] > 0.0) return phi;  // dom r* = ℝ
    return std::clamp(phi, -l1_[i], l1_[i]);
}

}  // namespace madcones::control
