#include "control/certificate.hpp"

#include <algorithm>
#include <cmath>

namespace madcones::control {

double Certificate::kkt_residual() const { return std::max({state_residual, adjoint_residual, control_residual}); }

double Certificate::relative_gap() const { return gap / std::max(std::abs(primal), 1e-300); }

Certificate certify(const ControlProblem& p, const Vector& u, const Vector& phi_in, const Vector& mu) {
    const Regularizer& R = *p.regularizer;
    const int n = p.size(), m = p.num_controls();
    // The dual point must have ψ = Bᵀφ in dom R*. With B = I, project φ; with a general B,
    // shrink φ towards 0 (0 ∈ dom R* for every regularizer here) just enough, which changes
    // nothing at a converged, feasible iterate.
    Vector phi = phi_in;
    if (!p.has_control_operator()) {
        for (int i = 0; i < n; ++i) phi[i] = R.project_dual(i, phi_in[i]);
    } else {
        const Vector psi = p.apply_Bt(phi_in);
        double shrink = 1.0;
        for (int j = 0; j < m; ++j) {
            const double proj = R.project_dual(j, psi[j]);
            if (proj != psi[j] && psi[j] != 0.0) shrink = std::min(shrink, std::abs(proj / psi[j]));
        }
        phi *= shrink;
    }
    const Vector psi = p.apply_Bt(phi), psi_in = p.apply_Bt(phi_in);
    // μ may leave dom R by round-off (e.g. at a grounded index, where μ is set by the state
    // equation); evaluate at its projection onto the domain and let the state residual carry
    // the difference, which keeps the gap formula exact and finite.
    Vector mu_c = mu;
    for (int j = 0; j < m; ++j) {
        const auto [lo, hi] = R.domain(j);
        mu_c[j] = std::clamp(mu[j], lo, hi);
    }
    const Vector e = u - p.target();
    const Vector r_state = p.A * u - p.f + p.apply_B(mu_c);
    const Vector At_phi = p.A.transpose() * phi;
    const Vector r_adjoint = At_phi - p.W.cwiseProduct(e);
    Vector prox_residual(m);
    for (int j = 0; j < m; ++j) prox_residual[j] = mu_c[j] - R.prox(j, mu_c[j] + psi_in[j], 1.0).value;

    Certificate c;
    c.primal = 0.5 * e.dot(p.W.cwiseProduct(e)) + R.total_value(mu_c);
    const Vector g = p.f - p.A * p.target();
    // Masked indices (W_i = 0): the dual is finite only on (Aᵀφ)_i = 0, a linear constraint
    // whose residual r_adjoint,i is reported in adjoint_residual; the dual value is that of the
    // constraint's W > 0 part, and the gap identity gains the term −Σ_masked e_i r_adjoint,i.
    const Vector W_pinv = p.W_pseudo_inverse();
    c.dual = g.dot(phi) - 0.5 * At_phi.dot(W_pinv.cwiseProduct(At_phi)) - R.total_conjugate(psi);
    c.gap_naive = c.primal - c.dual;
    c.fenchel_young = R.fenchel_young_gap(mu_c, psi);
    double masked = 0.0;
    for (int i = 0; i < n; ++i)
        if (p.W[i] == 0.0) masked -= e[i] * r_adjoint[i];
    c.gap = c.fenchel_young + r_state.dot(phi) + 0.5 * r_adjoint.dot(W_pinv.cwiseProduct(r_adjoint)) + masked;
    c.state_residual = r_state.lpNorm<Eigen::Infinity>();
    c.adjoint_residual = r_adjoint.lpNorm<Eigen::Infinity>();
    c.control_residual = prox_residual.lpNorm<Eigen::Infinity>();
    return c;
}

}  // namespace madcones::control
