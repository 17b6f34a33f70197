#include "control/distributed_active_point.hpp"

#include <petscsys.h>

#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "control/active_point_rules.hpp"
#include "control/distributed_responses.hpp"
#include "control/regularizer.hpp"
#include "control/support_problem.hpp"
#include "control/updatable_cholesky.hpp"

namespace madcones::control {

namespace {

using Clock = std::chrono::steady_clock;

void check_scope(const DistributedControlProblem& p) {
    const int owned = p.layout.owned();
    std::string why;
    if (!p.A || p.A->rows() != owned || p.A->cols() != p.layout.size()) why = "A's rows do not match the layout";
    else if (p.W.size() != owned || p.f.size() != owned || p.cost.size() != owned || p.lower.size() != owned ||
             p.upper.size() != owned || (p.kernel && p.kernel->size() != owned))
        why = "a vector does not have this rank's entries";
    else if (owned && !(p.W.array() > 0).all()) why = "the distributed solver needs W > 0 (no distortion mask)";
    else
        for (int i = 0; i < owned && why.empty(); ++i)  // what WeightedL1WithBounds would refuse, on one rank alone
            if (!(p.cost[i] >= 0.0) || std::isinf(p.cost[i]) || !(p.lower[i] <= p.upper[i]) ||
                p.lower[i] == std::numeric_limits<double>::infinity() || p.upper[i] == -std::numeric_limits<double>::infinity())
                why = "the regularizer needs finite costs ≥ 0 and lower ≤ upper at every index";
    int bad = !why.empty();
    MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
    if (bad) throw std::invalid_argument("solve_active_point_distributed: " + (why.empty() ? std::string("another rank's data is invalid") : why));
    if (!p.kernel) return;
    // The kernel balance zᵀμ = zᵀf must be reachable within the bounds (ControlProblem::check).
    double lo = 0, hi = 0, target = 0, scale = 0;
    for (int i = 0; i < owned; ++i) {
        const double z = (*p.kernel)[i];
        lo += z * p.lower[i];
        hi += z * p.upper[i];
        target += z * p.f[i];
        scale += std::abs(z * p.f[i]);
    }
    double sums[4] = {lo, hi, target, scale};
    MPI_Allreduce(MPI_IN_PLACE, sums, 4, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
    const double tol = 1e-10 * sums[3];
    if (sums[2] < sums[0] - tol || sums[2] > sums[1] + tol)
        throw std::invalid_argument("control problem is infeasible: zᵀμ must equal zᵀf = " + std::to_string(sums[2]) +
                                    " but the regularizer allows only [" + std::to_string(sums[0]) + ", " + std::to_string(sums[1]) + "]");
}

// The candidates of every rank, largest violation first and then by global index: the same
// order on every rank. At most `cap` per rank are gathered (no more can be taken).
std::vector<int> gather_largest(const std::vector<std::pair<double, int>>& mine, size_t cap) {
    std::vector<double> values;
    std::vector<int> indices;
    for (size_t k = 0; k < mine.size() && k < cap; ++k) values.push_back(mine[k].first), indices.push_back(mine[k].second);
    const std::vector<double> all_values = DistributedLayout::all_gather(values);
    const std::vector<int> all_indices = DistributedLayout::all_gather(indices);
    std::vector<std::pair<double, int>> all(all_values.size());
    for (size_t k = 0; k < all.size(); ++k) all[k] = {all_values[k], all_indices[k]};
    std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
    std::vector<int> out;
    for (size_t k = 0; k < all.size() && k < cap; ++k) out.push_back(all[k].second);
    return out;
}

}  // namespace

Certificate certify_distributed(const DistributedControlProblem& p, const GhostValues& ghosts, const Vector& u, const Vector& phi_in,
                                const Vector& mu) {
    const DistributedLayout& L = p.layout;
    const int n = L.owned();
    const WeightedL1WithBounds R(p.cost, p.lower, p.upper, "owned entries");
    Vector phi(n), mu_c(n), prox_residual(n);
    for (int i = 0; i < n; ++i) {
        phi[i] = R.project_dual(i, phi_in[i]);
        mu_c[i] = std::clamp(mu[i], p.lower[i], p.upper[i]);
        prox_residual[i] = mu_c[i] - R.prox(i, mu_c[i] + phi_in[i], 1.0).value;
    }
    const Vector r_state = ghosts.apply(u) - p.f + mu_c;
    const Vector At_phi = ghosts.apply(phi);  // A symmetric
    const Vector r_adjoint = At_phi - p.W.cwiseProduct(u);
    const Vector W_inv = p.W.cwiseInverse();
    Certificate c;
    c.primal = L.sum(0.5 * u.dot(p.W.cwiseProduct(u)) + R.total_value(mu_c));
    c.dual = L.sum(p.f.dot(phi) - 0.5 * At_phi.dot(W_inv.cwiseProduct(At_phi)) - R.total_conjugate(phi));
    c.gap_naive = c.primal - c.dual;
    c.fenchel_young = L.sum(R.fenchel_young_gap(mu_c, phi));
    c.gap = c.fenchel_young + L.sum(r_state.dot(phi) + 0.5 * r_adjoint.dot(W_inv.cwiseProduct(r_adjoint)));
    auto norm = [&](const Vector& v) { return L.max(v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0); };
    c.state_residual = norm(r_state);
    c.adjoint_residual = norm(r_adjoint);
    c.control_residual = norm(prox_residual);
    return c;
}

DistributedSolveResult solve_active_point_distributed(const DistributedControlProblem& p, const ActivePointOptions& options,
                                                      DistributedResponses* shared, const std::vector<int>& start_atoms) {
    const auto t0 = Clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
    check_scope(p);
    const DistributedLayout& layout = p.layout;
    const int owned = layout.owned(), first = layout.first(), N = layout.size();
    std::unique_ptr<DistributedResponses> own;
    if (!shared) own = std::make_unique<DistributedResponses>(layout, *p.A, p.W, p.f, p.kernel);
    DistributedResponses& responses = shared ? *shared : *own;
    const int rhs_solves_before = responses.rhs_solves();
    const GhostValues& ghosts = responses.ghosts();
    const bool balance = p.kernel.has_value();
    const double beta = balance ? layout.sum(p.kernel->dot(p.f)) : 0.0;
    const double scale = std::max(layout.max(owned ? p.f.lpNorm<Eigen::Infinity>() : 0.0), 1e-300);
    Vector b_all = responses.data_gradient();
    DefectCorrection correction;

    // The support (global indices, the same list on every rank) and its weights.
    std::vector<int> support;
    std::vector<char> in_support(owned, 0);
    Vector x_support;
    // Entries of the support's atoms that live on their owners: gathered once per change.
    auto gathered = [&](const Vector& v) { return layout.values_at(support, v); };
    auto add_global = [&](int g, const Vector& lower_all, const Vector& upper_all, int k) {
        if (lower_all[k] == 0.0 && upper_all[k] == 0.0) return false;
        if (std::find(support.begin(), support.end(), g) != support.end()) return false;
        if (layout.owns(g)) in_support[g - first] = 1;
        support.push_back(g);
        x_support.conservativeResize(static_cast<Eigen::Index>(support.size()));
        x_support[x_support.size() - 1] = 0.0;
        return true;
    };
    // Adds global indices (the same list on every rank); their bounds come from their owners.
    auto add_all = [&](const std::vector<int>& globals) {
        const Vector lo = layout.values_at(globals, p.lower), hi = layout.values_at(globals, p.upper);
        int added = 0;
        for (size_t k = 0; k < globals.size(); ++k) added += add_global(globals[k], lo, hi, static_cast<int>(k));
        return added;
    };
    {  // free sites
        std::vector<std::pair<double, int>> free_sites;
        for (int i = 0; i < owned; ++i)
            if (p.cost[i] == 0.0 && p.lower[i] < 0.0 && p.upper[i] > 0.0) free_sites.push_back({0.0, first + i});
        const int count = layout.sum(static_cast<int>(free_sites.size()));
        std::vector<int> all = gather_largest(free_sites, static_cast<size_t>(count));
        std::sort(all.begin(), all.end());
        add_all(all);
        add_all(start_atoms);
    }
    if (balance && beta != 0.0) {
        // Enough atoms to carry the kernel balance, in the order of β f_i / z_i (largest first).
        const Vector& z = *p.kernel;
        auto capacity_of = [&](const std::vector<int>& atoms) {
            const Vector za = layout.values_at(atoms, z), bound = layout.values_at(atoms, beta > 0 ? p.upper : p.lower);
            double c = 0;
            for (size_t k = 0; k < atoms.size(); ++k) c += za[static_cast<Eigen::Index>(k)] * bound[static_cast<Eigen::Index>(k)];
            return c;
        };
        double capacity = capacity_of(support);
        std::vector<char> tried(owned, 0);
        while (std::abs(capacity) < std::abs(beta)) {
            double best = -std::numeric_limits<double>::infinity();
            int best_index = -1;
            const Vector& bound = beta > 0 ? p.upper : p.lower;
            for (int i = 0; i < owned; ++i) {
                const double key = beta * p.f[i] / z[i];
                // Only controls that carry some of the balance (bounds open in its direction).
                if (!tried[i] && !in_support[i] && z[i] * bound[i] != 0.0 && key > best) best = key, best_index = first + i;
            }
            const int g = layout.max_location(best, best_index).second;
            if (g < 0) break;
            if (layout.owns(g)) tried[g - first] = 1;
            if (add_all({g})) capacity += capacity_of({g});
        }
    }

    DistributedSolveResult result;
    result.backend = "distributed active-point (" + responses.description() + " over the MPI ranks)";
    double nu = 0;
    Vector mu = Vector::Zero(owned);
    UpdatableCholesky factor;
    std::vector<int> previous_kept;
    const double support_cap = options.max_support_fraction * N;
    auto too_dense = [&](size_t atoms) {
        return options.max_support_fraction > 0 && static_cast<int>(atoms) > options.min_atoms_to_stop &&
               static_cast<double>(atoms) > support_cap;
    };
    for (int outer = 0; outer <= options.max_iterations; ++outer) {
        // 4. The support problem, exactly (replicated: the same data on every rank).
        const int s = static_cast<int>(support.size());
        SupportProblem sp;
        responses.require(support);
        sp.H = responses.gram(support);
        sp.b = gathered(b_all);
        sp.cost = gathered(p.cost);
        sp.lower = gathered(p.lower);
        sp.upper = gathered(p.upper);
        if (balance) {
            sp.z = gathered(*p.kernel);
            sp.beta = beta;
        }
        sp.keys = support;
        const int inner_cap = std::max(options.max_inner_iterations, 4 * s);
        const SupportSolution sol = solve_support_problem(sp, x_support, nu, inner_cap, &factor);
        if (!sol.converged)
            throw CollectiveFailure("active-point solver: the problem on " + std::to_string(s) + " atoms failed: " + sol.failure);
        nu = sol.nu;
        // 5. Drop the zeros.
        mu.setZero();
        std::vector<int> kept;
        Vector x_kept(s);
        int dropped = 0;
        for (int a = 0; a < s; ++a) {
            const int g = support[a];
            if (sol.x[a] == 0.0) {
                if (layout.owns(g)) in_support[g - first] = 0;
                ++dropped;
                continue;
            }
            if (layout.owns(g)) mu[g - first] = sol.x[a];
            x_kept[static_cast<Eigen::Index>(kept.size())] = sol.x[a];
            kept.push_back(g);
        }
        const bool stagnant = outer > 0 && kept == previous_kept;
        previous_kept = kept;
        support = kept;
        x_support = x_kept.head(static_cast<Eigen::Index>(kept.size()));

        // 1. State and adjoint; 2. the certificate.
        const Vector u = responses.state(mu);
        Vector phi = responses.adjoint_gradient(u);
        if (balance) phi -= nu * *p.kernel;
        const Certificate cert = certify_distributed(p, ghosts, u, phi, mu);
        Vector violation(owned);
        double worst = 0;
        for (int i = 0; i < owned; ++i) {
            violation[i] = std::abs(mu[i] - prox_l1_box(p.cost[i], p.lower[i], p.upper[i], mu[i] + phi[i]));
            worst = std::max(worst, violation[i]);
        }
        worst = layout.max(worst);
        IterationRecord rec;
        rec.stage = 3;
        rec.iteration = outer;
        rec.r_state = cert.state_residual;
        rec.r_adjoint = cert.adjoint_residual;
        rec.r_control = worst;
        for (int a = 0; a < static_cast<int>(support.size()); ++a) (x_support[a] > 0 ? rec.num_positive : rec.num_negative)++;
        rec.elapsed = elapsed();
        result.u = u;
        result.phi = phi;
        result.mu = mu;
        result.certificate = cert;
        const bool done = active_point_done(cert, worst, scale, options);
        // 3. Insert the local maxima of the violation (over A's graph) off the support: each
        // rank tests its rows against its neighbours' values, ghosts included.
        int inserted = 0;
        if (!done && outer < options.max_iterations) {
            const Vector v_all = ghosts.with_ghosts(violation);
            const auto& rows = ghosts.local_rows();
            std::vector<std::pair<double, int>> candidates;
            for (int j = 0; j < owned; ++j) {
                if (in_support[j] || violation[j] <= options.tolerance * scale) continue;
                bool peak = true;
                for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rows, j); it && peak; ++it)
                    if (it.col() != j && v_all[it.col()] > violation[j]) peak = false;
                if (peak) candidates.push_back({violation[j], first + j});
            }
            std::sort(candidates.begin(), candidates.end(),
                      [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
            const size_t cap = std::max<size_t>(options.min_insertions, support.size());
            inserted = add_all(gather_largest(candidates, cap));
            if (inserted == 0) {  // no separated peak: the largest violation off the support
                double best = -1;
                int best_index = -1;
                for (int j = 0; j < owned; ++j)
                    if (!in_support[j] && violation[j] > options.tolerance * scale && violation[j] > best)
                        best = violation[j], best_index = first + j;
                const int g = layout.max_location(best, best_index).second;
                if (g >= 0) inserted = add_all({g});
            }
        }
        rec.changes = inserted + dropped;
        if (options.monitor && layout.rank == 0) options.monitor(rec);
        result.history.push_back(rec);
        if (!done && too_dense(support.size())) {
            result.stopped_early = true;
            result.note = "the support grew to " + std::to_string(support.size()) + " of " + std::to_string(N) +
                          " controls: not a sparse optimum; the distributed solver has no semismooth Newton to hand over "
                          "to (a run on one rank does)";
            break;
        }
        if (done) {
            result.converged = true;
            break;
        }
        if ((inserted == 0 || stagnant) && outer > 0) {
            // Defect correction (active_point_rules.hpp), or the end; each owner moves its
            // atoms' entries of b.
            if (!correction.another_round(worst)) {
                result.converged = DefectCorrection::accepted(cert, worst, scale, options);
                break;
            }
            responses.require(support);
            for (size_t a = 0; a < support.size(); ++a) {
                const int g = support[a];
                if (!layout.owns(g)) continue;
                double hx = 0;
                for (size_t c = 0; c < support.size(); ++c) hx += responses.gram(g, support[c]) * x_support[static_cast<Eigen::Index>(c)];
                const int i = g - first;
                const double model = b_all[i] - (balance ? nu * (*p.kernel)[i] : 0.0);
                b_all[i] += phi[i] - (model - hx);
            }
        }
    }
    result.atoms = support;
    result.weights = x_support;
    result.rhs_solves = responses.rhs_solves() - rhs_solves_before;
    result.seconds = elapsed();
    return result;
}

}  // namespace madcones::control
