#include "control/kernel_mode.hpp"

#include <cmath>
#include <limits>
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
    double operator()(double c) const { return evaluate(c).value; }
    // h(c) and a generalised derivative h'(c) = Σ w_j² prox'_j / γ_j (≥ 0).
    ProxValue evaluate(double c) const {
        const Regularizer& R = *p.regularizer;
        double s = 0.0, ds = 0.0;
        for (int j = 0; j < p.num_controls(); ++j)
            if (w[j] != 0.0) {
                const double gj = gamma * p.my_weight(j);
                const ProxValue v = R.prox(j, (psi[j] + c * w[j]) / gj, 1.0 / gj);
                s += w[j] * v.value;
                ds += w[j] * w[j] * v.slope / gj;
            }
        return {s - target, ds};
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
    // h is monotone and piecewise linear: Newton's step lands on the root of the current piece,
    // so a handful of evaluations suffice (the bracketing regula falsi this replaces took ~100
    // per call on bunny00.off, 11% of a solve). The bracket [lo, hi] keeps it safe: a step that
    // leaves the bracket, or a flat piece, is replaced by regula falsi or by doubling outwards.
    double step = std::max(1.0, phi.lpNorm<Eigen::Infinity>());
    const double inf = std::numeric_limits<double>::infinity();
    double lo = -inf, hi = inf, flo = 0, fhi = 0, c = 0.0;
    bool found = false;
    for (int k = 0; k < 200; ++k) {
        const ProxValue hv = h.evaluate(c);
        if (std::abs(hv.value) <= scale) {
            found = true;
            break;
        }
        if (hv.value < 0) lo = c, flo = hv.value;
        else hi = c, fhi = hv.value;
        double next = hv.slope > 0 ? c - hv.value / hv.slope : (hv.value < 0 ? c + step : c - step);
        if (hv.slope <= 0) step *= 2;
        if (std::isfinite(lo) && std::isfinite(hi) && !(next > lo && next < hi)) {
            next = lo - flo * (hi - lo) / (fhi - flo);  // regula falsi inside the bracket
            if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        }
        if (std::abs(next) > 1e30) throw std::runtime_error("kernel mode: no shift balances zᵀμ = zᵀf (infeasible bounds?)");
        if (std::isfinite(lo) && std::isfinite(hi) && hi - lo <= 1e-15 * std::max({1.0, std::abs(lo), std::abs(hi)})) {
            c = 0.5 * (lo + hi);  // h jumps here (a kink steeper than round-off): its best point
            found = true;
            break;
        }
        c = next;
    }
    if (!found && std::isfinite(lo) && std::isfinite(hi)) c = lo - flo * (hi - lo) / (fhi - flo);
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
