#include "control/certificate.hpp"

#include <algorithm>
#include <cmath>

namespace madcones::control {

double Certificate::kkt_residual() const { return std::max({state_residual, adjoint_residual, control_residual}); }

double Certificate::relative_gap() const { return gap / std::max(std::abs(primal), 1e-300); }

Certificate certify(const ControlProblem& p, const Vector& u, const Vector& phi_in, const Vector& mu) {
    const Regularizer& R = *p.regularizer;
    const int n = p.size();
    Vector phi(n);
    for (int i = 0; i < n; ++i) phi[i] = R.project_dual(i, phi_in[i]);
    // μ may leave dom R by round-off (e.g. at a grounded index, where μ is set by the state
    // equation); evaluate at its projection onto the domain and let the state residual carry
    // the difference, which keeps the gap formula exact and finite.
    Vector mu_c = mu;
    for (int i = 0; i < n; ++i) {
        const auto [lo, hi] = R.domain(i);
        mu_c[i] = std::clamp(mu[i], lo, hi);
    }
    const Vector e = u - p.target();
    const Vector r_state = p.A * u - p.f + mu_c;
    const Vector At_phi = p.A.transpose() * phi;
    const Vector r_adjoint = At_phi - p.W.cwiseProduct(e);
    Vector prox_residual(n);
    for (int i = 0; i < n; ++i) prox_residual[i] = mu_c[i] - R.prox(i, mu_c[i] + phi_in[i], 1.0).value;

    Certificate c;
    c.primal = 0.5 * e.dot(p.W.cwiseProduct(e)) + R.total_value(mu_c);
    const Vector g = p.f - p.A * p.target();
    c.dual = g.dot(phi) - 0.5 * At_phi.dot(p.W.cwiseInverse().cwiseProduct(At_phi)) - R.total_conjugate(phi);
    c.gap_naive = c.primal - c.dual;
    c.fenchel_young = R.fenchel_young_gap(mu_c, phi);
    c.gap = c.fenchel_young + r_state.dot(phi) + 0.5 * r_adjoint.dot(p.W.cwiseInverse().cwiseProduct(r_adjoint));
    c.state_residual = r_state.lpNorm<Eigen::Infinity>();
    c.adjoint_residual = r_adjoint.lpNorm<Eigen::Infinity>();
    c.control_residual = prox_residual.lpNorm<Eigen::Infinity>();
    return c;
}

}  // namespace madcones::control
