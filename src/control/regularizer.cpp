#include "control/regularizer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace madcones::control {

double Regularizer::total_value(const Vector& mu) const {
    double s = 0.0;
    for (int i = 0; i < size(); ++i) s += value(i, mu[i]);
    return s;
}

double Regularizer::total_conjugate(const Vector& phi) const {
    double s = 0.0;
    for (int i = 0; i < size(); ++i) s += conjugate(i, phi[i]);
    return s;
}

double Regularizer::fenchel_young_gap(const Vector& mu, const Vector& phi) const {
    double s = 0.0;
    for (int i = 0; i < size(); ++i) s += value(i, mu[i]) + conjugate(i, phi[i]) - mu[i] * phi[i];
    return s;
}

WeightedL1WithBounds::WeightedL1WithBounds(Vector cost, Vector lower, Vector upper, std::string name)
    : cost_(std::move(cost)), lower_(std::move(lower)), upper_(std::move(upper)), name_(std::move(name)) {
    if (lower_.size() != cost_.size() || upper_.size() != cost_.size())
        throw std::invalid_argument(name_ + ": cost and bound vectors differ in length");
    for (int i = 0; i < size(); ++i) {
        if (!(cost_[i] >= 0.0) || std::isinf(cost_[i]))
            throw std::invalid_argument(name_ + ": cost weights must be finite and non-negative");
        if (!(lower_[i] <= upper_[i]) || lower_[i] == kInfinity || upper_[i] == -kInfinity)
            throw std::invalid_argument(name_ + ": need lower ≤ upper at every index");
    }
}

double WeightedL1WithBounds::value(int i, double mu) const {
    if (mu < lower_[i] || mu > upper_[i]) return kInfinity;
    return cost_[i] * std::abs(mu);
}

double WeightedL1WithBounds::conjugate(int i, double phi) const {
    // sup over μ ∈ [lo, hi] of g(μ) = φμ − c|μ|, concave piecewise linear with its kink at 0.
    // It is +∞ if g still rises towards an infinite end; otherwise it is attained at a finite
    // end or at 0 (g is monotone on each side of 0), and that candidate set is never empty.
    const double c = cost_[i], lo = lower_[i], hi = upper_[i];
    if (hi == kInfinity && phi > c) return kInfinity;
    if (lo == -kInfinity && phi < -c) return kInfinity;
    auto g = [&](double mu) { return phi * mu - c * std::abs(mu); };
    double best = -kInfinity;
    if (std::isfinite(lo)) best = std::max(best, g(lo));
    if (std::isfinite(hi)) best = std::max(best, g(hi));
    if (lo <= 0.0 && hi >= 0.0) best = std::max(best, 0.0);
    return best;
}

ProxValue WeightedL1WithBounds::prox(int i, double v, double t) const {
    // The minimiser of a 1-D convex function over an interval is the clamped unconstrained
    // minimiser; the unconstrained one is the soft threshold.
    const double thr = t * cost_[i];
    double s = 0.0, slope = 0.0;
    if (v > thr) {
        s = v - thr;
        slope = 1.0;
    } else if (v < -thr) {
        s = v + thr;
        slope = 1.0;
    }
    if (s <= lower_[i]) return {lower_[i], 0.0};
    if (s >= upper_[i]) return {upper_[i], 0.0};
    return {s, slope};
}

double WeightedL1WithBounds::project_dual(int i, double phi) const {
    if (upper_[i] == kInfinity) phi = std::min(phi, cost_[i]);
    if (lower_[i] == -kInfinity) phi = std::max(phi, -cost_[i]);
    return phi;
}

namespace {
Vector scaled_cost(double lambda, const Vector& w, const Mask& excluded) {
    if (!(lambda > 0.0) || std::isinf(lambda)) throw std::invalid_argument("measure norm: λ must be positive and finite");
    if (!excluded.empty() && static_cast<int>(excluded.size()) != w.size())
        throw std::invalid_argument("measure norm: exclusion mask length differs from weight length");
    return lambda * w;
}
Vector apply_exclusion(Vector bound, const Mask& excluded) {
    for (int i = 0; i < static_cast<int>(excluded.size()); ++i)
        if (excluded[i]) bound[i] = 0.0;
    return bound;
}
}  // namespace

WeightedMeasureNorm::WeightedMeasureNorm(double lambda, const Vector& w, const Mask& excluded)
    : WeightedL1WithBounds(scaled_cost(lambda, w, excluded), apply_exclusion(Vector::Constant(w.size(), -kInfinity), excluded),
                           apply_exclusion(Vector::Constant(w.size(), kInfinity), excluded), "weighted measure norm") {}

BoundedMeasureNorm::BoundedMeasureNorm(double lambda, const Vector& w, const Vector& lower, const Vector& upper,
                                       const Mask& excluded)
    : WeightedL1WithBounds(scaled_cost(lambda, w, excluded), apply_exclusion(lower, excluded),
                           apply_exclusion(upper, excluded), "bounded measure norm") {}

BoxConstraint::BoxConstraint(const Vector& lower, const Vector& upper)
    : WeightedL1WithBounds(Vector::Zero(lower.size()), lower, upper, "box constraint") {}

}  // namespace madcones::control
