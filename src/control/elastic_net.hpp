#pragma once
// Elastic net r_i(μ) = c_i|μ| + (q_i/2) μ², c_i = α w_i ≥ 0, q_i = β m_i ≥ 0: the measure norm
// plus a quadratic that trades a little sparsity for a smoother support (doc/tutorials/
// adding-a-regularizer.md derives every member). q_i = 0 is the measure norm at that index
// (then dom r_i* is the box |φ| ≤ c_i), so β = 0 recovers WeightedMeasureNorm exactly.
//
// With m_i = 1/M_ii (inverse lumped mass) the quadratic is (β/2)‖μ/M‖²_{L²}, the L² norm of
// the measure's density: the same penalty on every tessellation, and exactly the form of the
// engine's density-weighted Moreau–Yosida term (ControlProblem::regularization_weight), so
// the elastic-net optimum at β is the Stage I optimum at γ = β.
#include "control/regularizer.hpp"

namespace madcones::control {

class ElasticNet : public Regularizer {
public:
    // R(μ) = α Σ w_i|μ_i| + (β/2) Σ m_i μ_i²; α, β ≥ 0 finite, w, m ≥ 0 finite, same length.
    ElasticNet(double alpha, const Vector& w, double beta, const Vector& m);
    int size() const override { return static_cast<int>(l1_.size()); }
    std::string name() const override { return "elastic net"; }
    double value(int i, double mu) const override;
    double conjugate(int i, double phi) const override;
    ProxValue prox(int i, double v, double t) const override;
    double project_dual(int i, double phi) const override;

    const Vector& l1_weight() const { return l1_; }  // c = α w
    const Vector& l2_weight() const { return l2_; }  // q = β m

private:
    Vector l1_, l2_;
};

}  // namespace madcones::control
