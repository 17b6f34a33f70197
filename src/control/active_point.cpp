#include "control/active_point.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <stdexcept>

#include "control/active_point_rules.hpp"
#include "control/active_point_session.hpp"
#include "control/atom_responses.hpp"
#include "control/certificate.hpp"
#include "control/state_operator.hpp"
#include "control/support_problem.hpp"

namespace madcones::control {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

std::string active_point_unsupported(const ControlProblem& p) {
    if (p.has_control_operator()) return "it needs nodal controls (no control operator B)";
    if (p.has_zero_weights()) return "it needs a positive tracking weight W everywhere (no distortion mask)";
    if (!dynamic_cast<const WeightedL1WithBounds*>(p.regularizer.get()))
        return "it handles the weighted measure norm with bounds, not the regularizer '" + p.regularizer->name() + "'";
    return {};
}

SolveResult solve_active_point(const ControlProblem& p, const ActivePointOptions& options, const InitialGuess& initial,
                               ActivePointSession* session) {
    const auto t0 = Clock::now();
    p.check();
    if (const std::string why = active_point_unsupported(p); !why.empty())
        throw std::invalid_argument("the active-point solver does not apply: " + why);
    const auto& R = static_cast<const WeightedL1WithBounds&>(*p.regularizer);
    const int n = p.size();
    const Vector &cost = R.cost(), &lower = R.lower(), &upper = R.upper();
    std::unique_ptr<ActivePointSession> own_session;
    if (!session) {
        own_session = std::make_unique<ActivePointSession>(p, options.gram_memory_bytes);
        session = own_session.get();
    } else if (!session->serves(p)) {
        throw std::invalid_argument("solve_active_point: the session was made for another problem (A, W, f, y_d or kernel differ)");
    }
    const StateOperator& op = session->state_operator();
    AtomResponses& responses = session->responses();
    const int rhs_solves_before = op.rhs_solves(), forgotten_before = responses.forgotten();
    const bool balance = op.has_kernel();
    const double beta = balance ? op.kernel().dot(p.f) : 0.0;
    // The data scale in control units: the pre-dual's data g = f − A y_d (control_problem.hpp),
    // which is f for the cone problems and −A y_d for source placement (f = 0).
    const double scale = std::max((p.f - p.A * p.target()).lpNorm<Eigen::Infinity>(), 1e-300);
    // The support problem's linear term; corrected by defect correction (below) where the
    // cached Gram rows and the fresh adjoint disagree by round-off.
    Vector b_all = responses.data_gradient();
    DefectCorrection correction;

    // The support: warm start, or free sites plus enough atoms to carry the kernel balance.
    std::vector<int> support;
    std::vector<char> in_support(n, 0);
    Vector x_support;
    auto add = [&](int i) {
        if (in_support[i] || (lower[i] == 0.0 && upper[i] == 0.0)) return false;
        in_support[i] = 1;
        support.push_back(i);
        x_support.conservativeResize(static_cast<Eigen::Index>(support.size()));
        x_support[x_support.size() - 1] = initial.mu.size() ? initial.mu[i] : 0.0;
        return true;
    };
    if (initial.mu.size())
        for (int i = 0; i < n; ++i)
            if (initial.mu[i] != 0.0) add(i);
    for (int i = 0; i < n; ++i)
        if (cost[i] == 0.0 && lower[i] < 0.0 && upper[i] > 0.0) add(i);
    if (balance && beta != 0.0) {
        const Vector& z = op.kernel();
        double capacity = 0;
        for (int i : support) capacity += z[i] * (beta > 0 ? upper[i] : lower[i]);
        std::vector<int> order(n);
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(), [&](int a, int c) { return beta * p.f[a] / z[a] > beta * p.f[c] / z[c]; });
        for (int i : order) {
            if (std::abs(capacity) >= std::abs(beta)) break;
            if (add(i)) capacity += z[i] * (beta > 0 ? upper[i] : lower[i]);
        }
    }

    SolveResult result;
    result.backend = "active-point (" + op.description() + ")";
    double nu = 0;
    Vector mu = Vector::Zero(n);
    UpdatableCholesky factor;  // of the free atoms' Gram block, kept across support problems
    std::vector<int> previous_kept;
    const double support_cap = options.max_support_fraction * n;
    auto too_dense = [&](size_t atoms) {
        return options.max_support_fraction > 0 && static_cast<int>(atoms) > options.min_atoms_to_stop &&
               static_cast<double>(atoms) > support_cap;
    };
    auto dense_note = [&](size_t atoms, const std::string& what) {
        return what + " " + std::to_string(atoms) + " of " + std::to_string(n) + " controls (more than " +
               std::to_string(static_cast<int>(100 * options.max_support_fraction)) + " %): not a sparse optimum";
    };
    // A warm start that is already dense (a reweighted round from a deep candidate's 960 atoms
    // on torus.obj's 2 304 vertices) is handed back before its support problem, which alone
    // took 3 s there: the iterate is the start.
    const bool start_too_dense = too_dense(support.size());
    if (start_too_dense) {
        result.u = initial.u;
        result.phi = initial.phi;
        result.mu = initial.mu;
        result.stopped_early = true;
        result.note = dense_note(support.size(), "the warm start holds");
    }
    for (int outer = 0; !start_too_dense && outer <= options.max_iterations; ++outer) {
        // 4. The support problem, exactly.
        const int s = static_cast<int>(support.size());
        SupportProblem sp;
        responses.require(support);
        sp.H = responses.gram(support);
        sp.b.resize(s);
        sp.cost.resize(s);
        sp.lower.resize(s);
        sp.upper.resize(s);
        for (int a = 0; a < s; ++a) {
            sp.b[a] = b_all[support[a]];
            sp.cost[a] = cost[support[a]];
            sp.lower[a] = lower[support[a]];
            sp.upper[a] = upper[support[a]];
        }
        if (balance) {
            Vector zs(s);
            for (int a = 0; a < s; ++a) zs[a] = op.kernel()[support[a]];
            sp.z = zs;
            sp.beta = beta;
        }
        sp.keys = support;
        // A warm start far from the support's optimum (a reweighted round from 724 raw cones on
        // boot.obj, of which about 20 stay) drops atoms about one per active-set step.
        const int inner_cap = std::max(options.max_inner_iterations, 4 * s);
        const SupportSolution sol = solve_support_problem(sp, x_support, nu, inner_cap, &factor);
        if (!sol.converged) throw std::runtime_error("active-point solver: the problem on " + std::to_string(s) + " atoms failed: " + sol.failure);
        nu = sol.nu;
        // 5. Drop the zeros.
        mu.setZero();
        std::vector<int> kept;
        Vector x_kept(s);
        int dropped = 0;
        for (int a = 0; a < s; ++a) {
            if (sol.x[a] == 0.0) {
                in_support[support[a]] = 0;
                ++dropped;
                continue;
            }
            mu[support[a]] = sol.x[a];
            x_kept[static_cast<Eigen::Index>(kept.size())] = sol.x[a];
            kept.push_back(support[a]);
        }
        // Stagnation: every atom inserted last time came out zero again. At round-off level
        // (the violation just above the tolerance, 1.2M-face bunny00) that repeats forever.
        const bool stagnant = outer > 0 && kept == previous_kept;
        previous_kept = kept;
        support = kept;
        x_support = x_kept.head(static_cast<Eigen::Index>(kept.size()));

        // 1. State and adjoint; 2. the certificate.
        const Vector u = responses.state(mu);
        Vector phi = responses.adjoint_gradient(u);
        if (balance) phi -= nu * op.kernel();
        const Certificate cert = certify(p, u, phi, mu);
        double worst = 0;
        Vector violation = Vector::Zero(n);
        for (int i = 0; i < n; ++i) {
            violation[i] = std::abs(mu[i] - prox_l1_box(cost[i], lower[i], upper[i], mu[i] + phi[i]));
            worst = std::max(worst, violation[i]);
        }
        IterationRecord rec;
        rec.stage = 3;
        rec.iteration = outer;
        rec.r_state = cert.state_residual;
        rec.r_adjoint = cert.adjoint_residual;
        rec.r_control = worst;
        for (int i : support) (mu[i] > 0 ? rec.num_positive : rec.num_negative)++;
        rec.elapsed = seconds_since(t0);
        result.u = u;
        result.phi = phi;
        result.mu = mu;
        result.certificate = cert;
        const bool done = active_point_done(cert, worst, scale, options);
        // 3. Insert the local maxima of the violation (over A's graph) off the support.
        int inserted = 0;
        if (!done && outer < options.max_iterations) {
            std::vector<int> candidates;
            for (int j = 0; j < p.A.outerSize(); ++j) {
                if (in_support[j] || violation[j] <= options.tolerance * scale) continue;
                bool peak = true;
                for (SparseMatrix::InnerIterator it(p.A, j); it && peak; ++it)
                    if (it.row() != j && violation[it.row()] > violation[j]) peak = false;
                if (peak) candidates.push_back(j);
            }
            std::sort(candidates.begin(), candidates.end(), [&](int a, int c) { return violation[a] > violation[c]; });
            const size_t cap = std::max<size_t>(options.min_insertions, support.size());
            for (size_t k = 0; k < candidates.size() && k < cap; ++k) inserted += add(candidates[k]);
            if (inserted == 0) {  // no separated peak: the largest violation off the support
                int best = -1;
                for (int j = 0; j < n; ++j)
                    if (!in_support[j] && violation[j] > options.tolerance * scale && (best < 0 || violation[j] > violation[best])) best = j;
                if (best >= 0) inserted += add(best);
            }
        }
        rec.changes = inserted + dropped;
        if (!done && too_dense(support.size())) {
            if (options.monitor) options.monitor(rec);
            result.history.push_back(rec);
            result.stopped_early = true;
            result.note = dense_note(support.size(), "the support grew to");
            break;
        }
        if (options.monitor) options.monitor(rec);
        result.history.push_back(rec);
        if (done) {
            result.converged = true;
            break;
        }
        if ((inserted == 0 || stagnant) && outer > 0) {
            // Defect correction (active_point_rules.hpp), or the end.
            if (!correction.another_round(worst)) {
                result.converged = DefectCorrection::accepted(cert, worst, scale, options);
                break;
            }
            const Vector model = b_all - (balance ? Vector(nu * op.kernel()) : Vector::Zero(n));
            responses.require(support);  // after a stagnant insertion the new atoms are not met yet
            for (size_t a = 0; a < support.size(); ++a) {
                const int i = support[a];
                double hx = 0;
                for (size_t c = 0; c < support.size(); ++c) hx += responses.gram(i, support[c]) * x_support[static_cast<Eigen::Index>(c)];
                b_all[i] += phi[i] - (model[i] - hx);
            }
        }
    }
    result.solver = "pdap";
    result.outer_iterations = static_cast<int>(result.history.size());
    result.factorizations = session->take_unreported_factorizations();
    result.rhs_solves = op.rhs_solves() - rhs_solves_before;
    result.linear_solves = result.rhs_solves;
    result.seconds = seconds_since(t0);
    result.backend_counters = {{"factorizations", result.factorizations},
                               {"rhs_solves", result.rhs_solves},
                               {"atoms_met", responses.met()},
                               {"atoms_forgotten", responses.forgotten() - forgotten_before}};
    return result;
}

}  // namespace madcones::control
