#include "control/support_problem.hpp"

#include "control/updatable_cholesky.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace madcones::control {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The feasible interval of a free atom with sign s: [0, hi] or [lo, 0] — the orthant where its
// term c|x| is linear. Without a price (c = 0: free sites, a re-optimisation on a fixed support)
// there is no kink at 0 and the whole [lo, hi]: blocking there made every sign change of a raw
// support's atoms an active-set step of its own (rocker_arm, 253 atoms: 0.87 s, most of it QR).
std::pair<double, double> orthant(double lo, double hi, int s, double c) {
    if (c == 0.0) return {lo, hi};
    return s > 0 ? std::pair{0.0, hi} : std::pair{lo, 0.0};
}

}  // namespace

std::pair<double, double> subdifferential(double c, double lo, double hi, double x) {
    double a = x > 0 ? c : -c, b = x < 0 ? -c : c;
    if (x <= lo) a = -kInf;
    if (x >= hi) b = kInf;
    return {a, b};
}

// A primal active-set method (the piecewise-quadratic analogue of Lawson–Hanson): the iterate
// stays feasible and the objective never increases, so it cannot cycle the way a primal–dual
// active-set iteration can on these dense Gram matrices. Working set: free atoms with a sign
// (their term is the linear c_i s_i x_i on an orthant), the others fixed at 0 or a bound.
SupportSolution solve_support_problem(const SupportProblem& P, const Vector& x0, double nu0, int max_iterations,
                                      UpdatableCholesky* factor_cache) {
    const int s = static_cast<int>(P.b.size());
    const bool balance = P.z.has_value();
    SupportSolution out;
    out.nu = balance ? nu0 : 0.0;
    if (s == 0) {
        out.x = Vector();
        out.converged = !balance || P.beta == 0.0;
        if (!out.converged) out.failure = "no atom can carry the kernel balance";
        return out;
    }
    Vector x = x0.size() == s ? x0 : Vector::Zero(s);
    for (int i = 0; i < s; ++i) x[i] = std::clamp(x[i], P.lower[i], P.upper[i]);
    // A feasible start: put what the balance lacks on the atoms in turn, up to their bounds.
    if (balance) {
        const Vector& z = *P.z;
        double missing = P.beta - z.dot(x);
        for (int i = 0; i < s && missing != 0.0; ++i) {
            if (z[i] == 0.0) continue;
            const double want = x[i] + missing / z[i];
            const double got = std::clamp(want, P.lower[i], P.upper[i]);
            missing -= z[i] * (got - x[i]);
            x[i] = got;
        }
        if (std::abs(missing) > 1e-12 * (std::abs(P.beta) + 1.0)) {
            out.x = x;
            out.failure = "the atoms' bounds cannot carry the kernel balance";
            return out;
        }
    }
    // sign[i]: ±1 free in that orthant; 0 fixed at x[i] (0 or a bound).
    std::vector<int> sign(s, 0);
    for (int i = 0; i < s; ++i)
        if (x[i] != 0.0 && x[i] != P.lower[i] && x[i] != P.upper[i]) sign[i] = x[i] > 0 ? 1 : -1;
    const double tol = 1e-13 * (P.b.lpNorm<Eigen::Infinity>() + P.cost.cwiseAbs().maxCoeff() + 1e-300);
    const int bulk_limit = max_iterations / 2;

    // The factor of H_FF follows the free set from iteration to iteration (one append or
    // removal per change instead of a refactorisation), and from call to call through
    // `factor_cache`; it holds keys (P.keys, or positions), so it survives the caller's
    // renumbering of the support. `factor_ok` false: rebuild it.
    UpdatableCholesky local_factor;
    UpdatableCholesky& factor = factor_cache ? *factor_cache : local_factor;
    auto key = [&](int i) { return P.keys.empty() ? i : P.keys[i]; };
    std::unordered_map<int, int> position;
    for (int i = 0; i < s; ++i) position.emplace(key(i), i);
    auto position_in_factor = [&](int k) {
        const auto it = position.find(factor.order()[k]);
        return it == position.end() ? -1 : it->second;
    };
    bool factor_ok = true;
    // H x_fixed (x on the fixed atoms, 0 on the free ones), kept by column updates: fixed atoms
    // change one at a time, and a product with H per iteration was most of the time at
    // thousands of atoms. Recomputed now and then against drift.
    Vector fixed_value = Vector::Zero(s), H_fixed = Vector::Zero(s);
    int column_updates = s;  // forces the first full product

    for (out.iterations = 0; out.iterations < max_iterations; ++out.iterations) {
        // Bring the factor to the current free set: drop who left, append who joined. Many
        // removals cost more than a new factor (each is O(f²), a new factor f³/3).
        int leaving = 0;
        for (int k = 0; k < factor.size(); ++k) {
            const int i = position_in_factor(k);
            leaving += i < 0 || sign[i] == 0;
        }
        if (!factor_ok || 4 * leaving > factor.size()) factor.clear();
        for (int k = factor.size() - 1; k >= 0; --k) {
            const int i = position_in_factor(k);
            if (i < 0 || sign[i] == 0) factor.remove_at(k);
        }
        factor_ok = true;
        std::vector<int> free;
        for (int k = 0; k < factor.size(); ++k) free.push_back(position_in_factor(k));
        // An atom with no response at all (H_ii = 0: the kernel balance's own atom, the unit
        // control at A's ground index, which the balance alone carries) cannot enter the
        // factor; free, it fixes ν by its own condition b_i − νz_i = c_i s_i and takes up the
        // balance (below). Through the pivoted QR instead it made every support holding it a
        // dense solve per step (torus.obj, whose first vertex is a raw cone: 126 QRs of ~500
        // atoms in one support problem).
        int lone = -1;
        {
            std::vector<char> in_factor(s, 0);
            for (int i : free) in_factor[i] = 1;
            for (int i = 0; i < s && factor_ok; ++i) {
                if (sign[i] == 0 || in_factor[i]) continue;
                if (balance && lone < 0 && P.H(i, i) == 0.0 && (*P.z)[i] != 0.0 && P.H.col(i).isZero(0.0)) {
                    lone = i;
                    continue;
                }
                Vector column(factor.size());
                for (int a = 0; a < factor.size(); ++a) column[a] = P.H(free[a], i);
                factor_ok = factor.append(key(i), column, P.H(i, i));
                if (factor_ok) free.push_back(i);
            }
        }
        if (!factor_ok) {  // singular in effect: the dense path below, on every free atom
            free.clear();
            lone = -1;
            for (int i = 0; i < s; ++i)
                if (sign[i] != 0) free.push_back(i);
        }
        int f = static_cast<int>(free.size());
        // The minimiser x̂ on the working set (fixed atoms at their values).
        Vector xhat = x;
        for (int i : free) xhat[i] = 0.0;
        if (lone >= 0) xhat[lone] = 0.0;
        if (column_updates >= s) {
            fixed_value = xhat;
            H_fixed = P.H * xhat;
            column_updates = 0;
        } else {
            for (int i = 0; i < s; ++i)
                if (xhat[i] != fixed_value[i]) {
                    H_fixed += (xhat[i] - fixed_value[i]) * P.H.col(i);
                    fixed_value[i] = xhat[i];
                    ++column_updates;
                }
        }
        double nu = out.nu;
        if (f > 0 || lone >= 0) {
            // H_FF x_F = r − ν z_F with z_Fᵀx_F = β': the factor of the Gram block (positive
            // definite for distinct atoms) and the Schur complement of the balance; pivoted QR
            // of the bordered matrix if the block is singular (an atom repeated in effect).
            // Atom i's right-hand side in the free system (its term linear, the fixed ones moved over).
            auto rhs = [&](int i) { return P.b[i] - P.cost[i] * sign[i] - H_fixed[i]; };
            Vector r(f), zf(f);
            for (int a = 0; a < f; ++a) {
                r[a] = rhs(free[a]);
                zf[a] = balance ? (*P.z)[free[a]] : 0.0;
            }
            double target = 0;
            if (balance) {
                double fixed_balance = 0;
                for (int i = 0; i < s; ++i)
                    if (sign[i] == 0) fixed_balance += (*P.z)[i] * xhat[i];
                target = P.beta - fixed_balance;
            }
            Vector xf;
            bool solved = factor_ok;
            if (solved && lone >= 0) {
                const double zl = (*P.z)[lone];
                nu = rhs(lone) / zl;
                xf = f > 0 ? factor.solve(r - nu * zf) : Vector();
                xhat[lone] = (target - (f > 0 ? zf.dot(xf) : 0.0)) / zl;
                solved = xf.allFinite() && std::isfinite(xhat[lone]);
                factor_ok = solved;
            } else if (solved) {
                xf = factor.solve(r);
                if (balance) {
                    const Vector w = factor.solve(zf);
                    const double zw = zf.dot(w);
                    solved = zw > 0 && std::isfinite(zw);
                    if (solved) {
                        nu = (zf.dot(xf) - target) / zw;
                        xf -= nu * w;
                    }
                }
                solved = solved && xf.allFinite();
                factor_ok = solved;
            }
            if (!solved && lone >= 0) {  // the lone atom joins the dense path
                free.push_back(lone);
                lone = -1;
                f = static_cast<int>(free.size());
                r.conservativeResize(f);
                zf.conservativeResize(f);
                r[f - 1] = rhs(free[f - 1]);
                zf[f - 1] = (*P.z)[free[f - 1]];
            }
            if (!solved) {
                const int dim = f + (balance ? 1 : 0);
                Eigen::MatrixXd M = Eigen::MatrixXd::Zero(dim, dim);
                Vector rr(dim);
                for (int a = 0; a < f; ++a)
                    for (int c = 0; c < f; ++c) M(a, c) = P.H(free[a], free[c]);
                rr.head(f) = r;
                if (balance) {
                    M.block(0, f, f, 1) = zf;
                    M.block(f, 0, 1, f) = zf.transpose();
                    rr[f] = target;
                }
                const Vector sol = M.colPivHouseholderQr().solve(rr);
                xf = sol.head(f);
                if (balance) nu = sol[f];
            }
            for (int a = 0; a < f; ++a) xhat[free[a]] = xf[a];
        }
        if (lone >= 0) free.push_back(lone);  // free like the others from here on
        // Step towards x̂ until a free atom reaches 0 or a bound; that atom becomes fixed.
        double alpha = 1.0;
        int blocking = -1;
        for (int i : free) {
            const auto [lo, hi] = orthant(P.lower[i], P.upper[i], sign[i], P.cost[i]);
            const double d = xhat[i] - x[i];
            if (xhat[i] < lo && d < 0) {
                const double a = (lo - x[i]) / d;
                if (a < alpha) alpha = a, blocking = i;
            } else if (xhat[i] > hi && d > 0) {
                const double a = (hi - x[i]) / d;
                if (a < alpha) alpha = a, blocking = i;
            }
        }
        if (blocking >= 0) {
            x += std::max(alpha, 0.0) * (xhat - x);
            const auto [lo, hi] = orthant(P.lower[blocking], P.upper[blocking], sign[blocking], P.cost[blocking]);
            x[blocking] = xhat[blocking] < lo ? lo : hi;
            sign[blocking] = 0;
            continue;
        }
        x = xhat;
        // Optimal on the working set. ν when nothing is free: the middle of the interval that
        // keeps every fixed atom's condition (any value there is a multiplier).
        const Vector g = P.b - P.H * x;
        if (balance && f == 0) {
            double lo = -kInf, hi = kInf;
            for (int i = 0; i < s; ++i) {
                const double zi = (*P.z)[i];
                if (zi == 0.0) continue;
                const auto [a, b] = subdifferential(P.cost[i], P.lower[i], P.upper[i], x[i]);
                double l = (g[i] - b) / zi, h = (g[i] - a) / zi;  // a ≤ g_i − ν z_i ≤ b
                if (zi < 0) std::swap(l, h);
                lo = std::max(lo, l);
                hi = std::min(hi, h);
            }
            nu = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : std::isfinite(lo) ? lo : std::isfinite(hi) ? hi : 0.0;
        }
        out.nu = nu;
        // Release the fixed atoms whose condition φ_i ∈ ∂r_i(x_i) fails: all of them at once
        // while that makes progress (far fewer dense solves when hundreds of atoms arrive
        // together), only the worst one after `bulk_limit` iterations (the classical rule,
        // which terminates).
        const bool bulk = out.iterations < bulk_limit;
        int worst = -1, worst_sign = 0, released = 0;
        double worst_violation = tol;
        for (int i = 0; i < s; ++i) {
            if (sign[i] != 0) continue;
            const double phi = g[i] - (balance ? nu * (*P.z)[i] : 0.0);
            const auto [a, b] = subdifferential(P.cost[i], P.lower[i], P.upper[i], x[i]);
            // Above the interval the objective falls as x_i grows, below as it shrinks.
            const double up = phi - b, down = a - phi;
            int dir = 0;
            double violation = 0;
            if (up > tol && x[i] < P.upper[i]) dir = x[i] < 0 ? -1 : 1, violation = up;
            if (down > tol && x[i] > P.lower[i] && down > violation) dir = x[i] > 0 ? 1 : -1, violation = down;
            if (dir == 0) continue;
            if (bulk) {
                sign[i] = dir;
                ++released;
            } else if (violation > worst_violation) {
                worst = i, worst_violation = violation, worst_sign = dir;
            }
        }
        if (!bulk && worst >= 0) sign[worst] = worst_sign, released = 1;
        if (released == 0) {
            out.x = x;
            out.converged = true;
            return out;
        }
    }
    out.x = x;
    out.failure = "the active-set iteration did not finish in " + std::to_string(max_iterations) + " steps";
    return out;
}

}  // namespace madcones::control
