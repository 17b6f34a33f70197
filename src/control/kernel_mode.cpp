#include "control/kernel_mode.hpp"

#include <cmath>
#include <stdexcept>

namespace madcones::control {

namespace {
// h(c) = zᵀBμ(φ + c z) − zᵀf with μ_j = prox((Bᵀφ)_j + c (Bᵀz)_j): non-decreasing and
// piecewise linear in c (ψ = Bᵀφ and w = Bᵀz are precomputed; B = I gives ψ = φ, w = z).
struct Balance {
    const ControlProblem& p;
    const Vector& psi;
    const Vector& w;
    double gamma, target;
    double operator()(double c) const {
        const Regularizer& R = *p.regularizer;
        double s = 0.0;
        for (int j = 0; j < p.num_controls(); ++j)
            if (w[j] != 0.0) {
                const double gj = gamma * p.my_weight(j);
                s += w[j] * R.prox(j, (psi[j] + c * w[j]) / gj, 1.0 / gj).value;
            }
        return s - target;
    }
};

// Smallest/largest c in [lo, hi] with h(c) ≥ 0 / h(c) ≤ 0, by bisection on a monotone function.
double bisect(const Balance& h, double lo, double hi, bool first_nonnegative) {
    for (int k = 0; k < 200 && hi - lo > 1e-15 * std::max({1.0, std::abs(lo), std::abs(hi)}); ++k) {
        const double mid = 0.5 * (lo + hi);
        const double v = h(mid);
        if (first_nonnegative ? v >= 0 : v > 0) hi = mid;
        else lo = mid;
    }
    return first_nonnegative ? hi : lo;
}
}  // namespace

void balance_kernel_mode(const ControlProblem& p, Vector& phi, Vector& mu, double gamma) {
    const Vector& z = *p.kernel;
    const Vector psi = p.apply_Bt(phi), w = p.apply_Bt(z);
    const Balance h{p, psi, w, gamma, z.dot(p.f)};
    const double scale = std::max(std::abs(h.target), 1.0) * 1e-14;
    // Bracket a root by doubling outwards.
    double lo = 0.0, hi = 0.0, h0 = h(0.0);
    double step = std::max(1.0, phi.lpNorm<Eigen::Infinity>());
    if (h0 < 0) {
        hi = step;
        while (h(hi) < 0) {
            lo = hi;
            hi += (step *= 2);
            if (step > 1e30) throw std::runtime_error("kernel mode: no shift balances zᵀμ = zᵀf (infeasible bounds?)");
        }
    } else {
        lo = -step;
        while (h(lo) > 0) {
            hi = lo;
            lo -= (step *= 2);
            if (step > 1e30) throw std::runtime_error("kernel mode: no shift balances zᵀμ = zᵀf (infeasible bounds?)");
        }
    }
    // Regula falsi (Illinois) is exact on a linear piece; fall back to the plateau midpoint
    // when h vanishes on a whole interval.
    double flo = h(lo), fhi = h(hi), c = lo;
    int side = 0;
    for (int k = 0; k < 100; ++k) {
        c = (fhi - flo) != 0 ? lo - flo * (hi - lo) / (fhi - flo) : 0.5 * (lo + hi);
        const double fc = h(c);
        if (std::abs(fc) <= scale) break;
        if (fc < 0) {
            lo = c;
            flo = fc;
            if (side == -1) fhi *= 0.5;
            side = -1;
        } else {
            hi = c;
            fhi = fc;
            if (side == 1) flo *= 0.5;
            side = 1;
        }
    }
    // A plateau of roots: take its midpoint (the ends by bisection). A plateau unbounded on
    // one side (e.g. positive cones only and zᵀf = 0: every small enough shift leaves μ = 0)
    // has no midpoint; take its finite end, where the first index is about to activate.
    const double width = std::max(1.0, phi.lpNorm<Eigen::Infinity>());
    const bool flat_left = std::abs(h(c - 1e-9 * width)) <= scale, flat_right = std::abs(h(c + 1e-9 * width)) <= scale;
    if (flat_left || flat_right) {
        const double reach = 1e6 * width;  // far beyond any bound: the plateau is unbounded there
        double far_lo = c - width, far_hi = c + width;
        while (h(far_lo) >= -scale && far_lo > c - reach) far_lo -= (far_hi - far_lo);
        while (h(far_hi) <= scale && far_hi < c + reach) far_hi += (far_hi - far_lo);
        const bool open_left = h(far_lo) >= -scale, open_right = h(far_hi) <= scale;
        const Balance hm{p, psi, w, gamma, h.target - scale};
        const Balance hp{p, psi, w, gamma, h.target + scale};
        const double left = open_left ? 0.0 : bisect(hm, far_lo, c, true);
        const double right = open_right ? 0.0 : bisect(hp, c, far_hi, false);
        if (open_left && open_right) c = 0.0;  // h ≡ 0: any shift is optimal, keep φ
        else if (open_left) c = right;
        else if (open_right) c = left;
        else c = 0.5 * (left + right);
    }
    phi += c * z;
    const Regularizer& R = *p.regularizer;
    for (int j = 0; j < p.num_controls(); ++j) {
        const double gj = gamma * p.my_weight(j);
        mu[j] = R.prox(j, (psi[j] + c * w[j]) / gj, 1.0 / gj).value;
    }
}

}  // namespace madcones::control
