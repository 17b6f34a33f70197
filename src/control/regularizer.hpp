#pragma once
// Regularizers R(μ) = Σ_i r_i(μ_i) of the measure-valued control, behind one interface.
//
// The engine needs exactly four things from a separable convex regularizer, all per index:
//   value(i, μ)          r_i(μ)                       (+∞ outside its domain)
//   conjugate(i, φ)      r_i*(φ) = sup_μ φμ − r_i(μ)  (+∞ outside the dual feasible set)
//   prox(i, v, t)        argmin_μ t·r_i(μ) + ½(μ − v)², with its slope d prox/dv — the
//                        generalised derivative that defines the active sets (0 where the
//                        prox is locally constant, 1 where μ is free, in between for smooth r)
//   project_dual(i, φ)   nearest point of dom r_i* (makes any φ a dual feasible point, for
//                        the certificate)
// The optimality condition φ ∈ ∂r(μ) is μ = prox_r(μ + φ) (Stage II); the Moreau–Yosida
// regularised problem adds (γ/2)μ² to the primal, i.e. μ = prox_{r/γ}(φ/γ) (Stage I).
// A new regularizer is one new subclass; see doc/regularizers.md.
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "control/linear_algebra.hpp"

namespace madcones::control {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct ProxValue {
    double value;  // prox_{t r}(v)
    double slope;  // d prox / dv in [0, 1] (a generalised derivative at kinks)
};

class Regularizer {
public:
    virtual ~Regularizer() = default;
    virtual int size() const = 0;
    virtual std::string name() const = 0;
    virtual double value(int i, double mu) const = 0;
    virtual double conjugate(int i, double phi) const = 0;
    virtual ProxValue prox(int i, double v, double t) const = 0;
    virtual double project_dual(int i, double phi) const = 0;
    // Closed interval containing dom r_i (where r_i < ∞); used to detect infeasible problems.
    virtual std::pair<double, double> domain(int) const { return {-kInfinity, kInfinity}; }

    // Sums over all indices (convenience; +∞ if any term is).
    double total_value(const Vector& mu) const;
    double total_conjugate(const Vector& phi) const;
    // Fenchel–Young gap Σ r_i(μ_i) + r_i*(φ_i) − μ_i φ_i ≥ 0, summed term by term so that no
    // large numbers cancel; it is the duality gap when the state equations hold (conventions.md §2).
    double fenchel_young_gap(const Vector& mu, const Vector& phi) const;
};

// r_i(μ) = c_i |μ| + indicator(lo_i ≤ μ ≤ hi_i), the one family that covers the measure norm
// (weighted, with exclusion masks and zero-cost free sites), bounded cone angles, and pure
// bounds. Each piece of its prox has slope 0 or 1, so Newton on it is a primal–dual
// active-set method. Requires c_i ≥ 0 and lo_i ≤ hi_i (either may be infinite).
class WeightedL1WithBounds : public Regularizer {
public:
    WeightedL1WithBounds(Vector cost, Vector lower, Vector upper, std::string name);
    int size() const override { return static_cast<int>(cost_.size()); }
    std::string name() const override { return name_; }
    double value(int i, double mu) const override;
    double conjugate(int i, double phi) const override;
    ProxValue prox(int i, double v, double t) const override;
    double project_dual(int i, double phi) const override;
    std::pair<double, double> domain(int i) const override { return {lower_[i], upper_[i]}; }

    const Vector& cost() const { return cost_; }
    const Vector& lower() const { return lower_; }
    const Vector& upper() const { return upper_; }

private:
    Vector cost_, lower_, upper_;
    std::string name_;
};

// λ Σ w_i |μ_i|: the measure norm of nodal Dirac measures (paper Eq. 9 discretised).
// w_i = 0 makes i a free site (no cost, e.g. prescribed cones); excluded[i] forces μ_i = 0
// (cones not allowed in region U_R).
class WeightedMeasureNorm : public WeightedL1WithBounds {
public:
    WeightedMeasureNorm(double lambda, const Vector& weights, const Mask& excluded = {});
};

// λ Σ w_i |μ_i| with lo_i ≤ μ_i ≤ hi_i (positive cones only, |μ| ≤ π/2, ...; paper §8.2).
class BoundedMeasureNorm : public WeightedL1WithBounds {
public:
    BoundedMeasureNorm(double lambda, const Vector& weights, const Vector& lower, const Vector& upper,
                       const Mask& excluded = {});
};

// Bounds only, no sparsity term (paper §8.2: non-negative cones without the norm).
class BoxConstraint : public WeightedL1WithBounds {
public:
    BoxConstraint(const Vector& lower, const Vector& upper);
};

}  // namespace madcones::control
