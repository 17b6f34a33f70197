#include "control/semismooth_newton.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "control/kernel_mode.hpp"

namespace madcones::control {

std::vector<double> SolverOptions::geometric_schedule(int steps) {
    std::vector<double> g;
    for (int k = 0; k <= steps; ++k) g.push_back(std::pow(10.0, -k));
    return g;
}

namespace {

using Clock = std::chrono::steady_clock;
// Stage II residual below which an unchanged active set counts as converged, relative to the
// scale of each residual block (NewtonLoop::relative_residual).
constexpr double kStage2Acceptance = 1e-8;
// Smallest γ of Stage I relative to the size of Bᵀφ (ContinuationDriver::resolvable).
constexpr double kGammaResolution = 1e-12;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Iterate {
    Vector u, phi, mu;
};

// How one NewtonLoop::run may end besides convergence.
struct AttemptLimits {
    int max_iterations;
    bool stop_on_cycle = false;  // Stage II: stop when the active set repeats (a retry follows)
    int max_damped_steps = std::numeric_limits<int>::max();  // the adaptive schedule's cap
    bool intermediate = false;  // a smaller γ of the schedule follows: the inexact test applies
};

// Residuals and prox data of an iterate for one stage (γ > 0: Stage I, γ = 0: Stage II).
struct Evaluation {
    Vector r_state, r_adjoint, r_control, slope, prox_value;
};

class NewtonLoop {
public:
    NewtonLoop(const ControlProblem& p, LinearSolverBackend& backend, const SolverOptions& opt, SolveResult& result,
               Clock::time_point t0)
        : p_(p), R_(*p.regularizer), backend_(backend), opt_(opt), result_(result), t0_(t0), target_(p.target()),
          g_(p.f - p.A * target_), W_pinv_(p.W_pseudo_inverse()), abs_At_(SparseMatrix(p.A.transpose()).cwiseAbs()) {
        scale_ = std::max(p.f.lpNorm<Eigen::Infinity>(), (p.W.cwiseProduct(target_)).lpNorm<Eigen::Infinity>());
        if (!(scale_ > 0)) scale_ = 1.0;
    }

    // In Stage I μ is a function of φ; keep it so (the paper's F_γ has no μ unknown).
    void apply_regularized_control(Iterate& x, double gamma) const {
        const Vector psi = p_.apply_Bt(x.phi);
        for (int j = 0; j < p_.num_controls(); ++j) {
            const double gj = gamma * p_.my_weight(j);
            x.mu[j] = R_.prox(j, psi[j] / gj, 1.0 / gj).value;
        }
    }

    Evaluation evaluate(const Iterate& x, double gamma) const {
        const int m = p_.num_controls();
        Evaluation e;
        e.r_state = p_.A * x.u - p_.f + p_.apply_B(x.mu);
        e.r_adjoint = p_.A.transpose() * x.phi - p_.W.cwiseProduct(x.u - target_);
        e.r_control.resize(m);
        e.slope.resize(m);
        e.prox_value.resize(m);
        const Vector psi = p_.apply_Bt(x.phi);
        for (int i = 0; i < m; ++i) {
            const double gi = gamma * p_.my_weight(i);
            const ProxValue pv = gamma > 0 ? R_.prox(i, psi[i] / gi, 1.0 / gi) : R_.prox(i, x.mu[i] + psi[i], 1.0);
            e.prox_value[i] = pv.value;
            e.slope[i] = pv.slope;
            e.r_control[i] = x.mu[i] - pv.value;
        }
        return e;
    }

    NewtonSystem linearize(const Evaluation& e, double gamma) const {
        const int n = p_.num_controls();
        NewtonSystem s;
        s.regularized_stage = gamma > 0;
        s.r_state = e.r_state;
        s.r_adjoint = e.r_adjoint;
        s.r_control = e.r_control;
        if (gamma > 0) {
            s.a = Vector::Ones(n);
            s.b.resize(n);
            for (int j = 0; j < n; ++j) s.b[j] = e.slope[j] / (gamma * p_.my_weight(j));
        } else {
            s.a = Vector::Ones(n) - e.slope;
            s.b = e.slope;
        }
        // Kernel mode (conventions.md §3): with no index free to move, φ's component along z is not
        // determined by the linearisation. Fix it at one index; the kernel line search (Stage I)
        // or the next active set (Stage II) then determines it.
        if (p_.kernel && (s.b.array() == 0.0).all()) {
            const int g = 0;  // any index: the grounded step differs from the others by a multiple of z
            s.a[g] = 0.0;
            s.b[g] = 1.0;
            s.r_control[g] = 0.0;
            s.regularized_stage = false;
        }
        return s;
    }

    // Runs one stage to convergence (or to a limit); returns true if it converged. Whether it
    // stopped on the inexact test is the last history record's left_early.
    bool run(Iterate& x, double gamma, const AttemptLimits& limits) {
        const auto [max_iterations, stop_on_cycle, max_damped_steps, intermediate] = limits;
        const int stage = gamma > 0 ? 1 : 2;
        if (stage == 1) {
            apply_regularized_control(x, gamma);
            if (p_.kernel) balance_kernel_mode(p_, x.phi, x.mu, gamma);
        }
        bool last_full_step = false;
        int damped_steps = 0;  // line-search-shortened steps: the sign of a crawl
        ActiveSetHistory stage2_sets;  // Stage II: a set seen before means PDAS is cycling
        for (int it = 0;; ++it) {
            Evaluation e = evaluate(x, gamma);
            const ActiveSet active = ActiveSet::classify(e.prox_value, e.slope);
            IterationRecord rec;
            rec.stage = stage;
            rec.gamma = gamma;
            rec.iteration = it;
            rec.r_state = e.r_state.lpNorm<Eigen::Infinity>();
            rec.r_adjoint = e.r_adjoint.lpNorm<Eigen::Infinity>();
            rec.r_control = e.r_control.lpNorm<Eigen::Infinity>();
            rec.num_positive = active.num_positive();
            rec.num_negative = active.num_negative();
            // At a stage's first iterate, changes count against the previous stage's last set.
            rec.changes = active.changes_from(previous_);
            rec.elapsed = seconds_since(t0_);
            const double res = std::max({rec.r_state, rec.r_adjoint, rec.r_control});
            // §5.3.3: stop when the residual vanishes, or when the last step left the active
            // sets unchanged (the step then solved the system on the right piece exactly).
            // (Small γ amplify round-off in μ = prox(φ/γ) by 1/γ, so only the second test can
            // fire there; it needs the last step to have been a full one.)
            // In Stage II there is no such amplification, so a stalled iteration with a large
            // residual is not accepted as converged there.
            const bool unchanged = it > 0 && rec.changes == 0 && last_full_step && std::isfinite(res);
            // Inexact continuation (SolverOptions::intermediate_tolerance): close enough for a γ
            // that only starts the next one. At least two Newton steps: at large γ (K ≫ D/γ) the
            // first step leaves a residual far below the jump whatever the active set (measured:
            // one step sufficed on most meshes but left bunny00 with 75 factorised steps of 99
            // instead of 26 of 81, nefertiti 108 solves instead of 90).
            const bool close_enough = intermediate && it >= 2 && last_full_step &&
                                      res <= opt_.intermediate_tolerance * next_gamma_jump(x, gamma);
            const double rel = relative_residual(rec, x);
            const bool solved = rel <= opt_.tolerance || (unchanged && (stage == 1 || rel <= kStage2Acceptance));
            const bool converged = solved || close_enough;
            rec.left_early = converged && !solved;
            previous_ = active;
            // Stage II's step depends on the active set only, so meeting an earlier set again
            // (not the last one: that is convergence) means it will cycle for ever. Only an
            // attempt that can be retried stops there; otherwise the iteration runs to its cap.
            const bool cycling = stop_on_cycle && stage == 2 && !converged && revisits(stage2_sets.sets(), active);
            if (stage == 2) stage2_sets.record(active);
            if (converged || cycling || it >= max_iterations || damped_steps >= max_damped_steps) {
                push(rec);
                return converged;
            }
            const NewtonSystem sys = linearize(e, gamma);
            const auto ts = Clock::now();
            const NewtonStep step = backend_.solve(sys);
            rec.solve_seconds = seconds_since(ts);
            result_.solve_seconds += rec.solve_seconds;
            ++result_.linear_solves;
            rec.step_norm = step.dphi.lpNorm<Eigen::Infinity>();
            rec.step_length = take_step(x, step, e, gamma);
            last_full_step = rec.step_length == 1.0;
            damped_steps += !last_full_step;
            push(rec);
        }
    }

private:
    // The residual blocks of iterate x relative to what round-off alone leaves in them: the
    // data scale ‖f‖∞ for the state; for the adjoint the terms |A_ji φ_j| that cancel in Aᵀφ
    // (φ ≈ λ·constant at a huge λ: cow at λ = 1e9 leaves 5e-6 where ‖f‖∞ ≈ 0.1, and would never
    // converge against ‖f‖∞); for the control the sizes of φ and μ it compares.
    double relative_residual(const IterationRecord& rec, const Iterate& x) const {
        const double adjoint = std::max(scale_, (abs_At_ * x.phi.cwiseAbs()).lpNorm<Eigen::Infinity>());
        const double control = std::max({scale_, x.phi.lpNorm<Eigen::Infinity>(), x.mu.lpNorm<Eigen::Infinity>()});
        return std::max({rec.r_state / scale_, rec.r_adjoint / adjoint, rec.r_control / control});
    }

    // The state residual that moving the iterate to γ/10 creates (the warm start of
    // ContinuationDriver::continue_to shifts φ by −0.9γ sμ): 0.9γ‖A W⁻¹Aᵀ(sμ)‖∞. A residual far
    // below it means further Newton steps at this γ refine what the next γ changes anyway.
    double next_gamma_jump(const Iterate& x, double gamma) const {
        Vector s_mu(p_.num_controls());
        for (int j = 0; j < p_.num_controls(); ++j) s_mu[j] = p_.my_weight(j) * x.mu[j];
        const Vector v = W_pinv_.cwiseProduct(p_.A.transpose() * p_.apply_B(s_mu));
        return 0.9 * gamma * (p_.A * v).lpNorm<Eigen::Infinity>();
    }

    // Off the subspace (Aᵀφ)_i = 0 at masked indices (after a warm-start shift of φ) Θ_γ is not
    // the pre-dual; a full Newton step satisfies these linear equations exactly.
    bool violates_mask_constraint(const Evaluation& e) const {
        for (int i = 0; i < p_.size(); ++i)
            if (p_.W[i] == 0.0 && std::abs(e.r_adjoint[i]) > opt_.tolerance * scale_) return true;
        return false;
    }

    static bool revisits(const std::vector<ActiveSet>& earlier, const ActiveSet& set) {
        for (size_t k = 0; k + 1 < earlier.size(); ++k)
            if (set.changes_from(earlier[k]) == 0) return true;
        return false;
    }

    Iterate trial(const Iterate& x, const NewtonStep& s, double alpha, double gamma) const {
        Iterate y{x.u + alpha * s.du, x.phi + alpha * s.dphi, x.mu + alpha * s.dmu};
        if (gamma > 0) {
            apply_regularized_control(y, gamma);
            if (p_.kernel) balance_kernel_mode(p_, y.phi, y.mu, gamma);
        }
        return y;
    }

    // Stage I objective: the Moreau–Yosida regularised pre-dual, written as a function to
    // minimise, Θ_γ(φ) = ½ vᵀW v − gᵀφ + Σ_i (r_i + γ s_i/2·²)*(ψ_i), v = W⁻¹Aᵀφ, ψ = Bᵀφ. Its gradient is
    // the state residual and the Newton matrix is its (generalised) Hessian, so the Newton
    // direction is a descent direction and Armijo backtracking on Θ_γ globalises Stage I.
    double stage1_objective(const Iterate& x, double gamma) const {
        // Masked indices (W_i = 0) contribute nothing: there (Aᵀφ)_i = 0 is a constraint that
        // Newton steps keep once it holds (take_step restores it first).
        const Vector v = W_pinv_.cwiseProduct(p_.A.transpose() * x.phi);
        const Vector psi = p_.apply_Bt(x.phi);
        double conj = 0.0;
        for (int i = 0; i < p_.num_controls(); ++i)
            conj += psi[i] * x.mu[i] - R_.value(i, x.mu[i]) - 0.5 * gamma * p_.my_weight(i) * x.mu[i] * x.mu[i];
        return 0.5 * v.dot(p_.W.cwiseProduct(v)) - g_.dot(x.phi) + conj;
    }

    // Stage I: Armijo backtracking on Θ_γ. Stage II: full primal–dual active-set steps (the
    // paper's observation, §5.3: after the regularising sequence they are always sufficient).
    double take_step(Iterate& x, const NewtonStep& s, const Evaluation& e, double gamma) const {
        if (gamma == 0 || !opt_.line_search || violates_mask_constraint(e)) {
            x = trial(x, s, 1.0, gamma);
            return 1.0;
        }
        // Θ_γ is a convex piecewise quadratic and the Newton step minimises the quadratic of
        // the current piece; if the full step stays on that piece (same active set) it is the
        // exact minimiser, whatever round-off (amplified by 1/γ) does to Armijo's test.
        {
            Iterate y = trial(x, s, 1.0, gamma);
            const Evaluation ey = evaluate(y, gamma);
            if (ActiveSet::classify(ey.prox_value, ey.slope).changes_from(ActiveSet::classify(e.prox_value, e.slope)) == 0) {
                x = std::move(y);
                return 1.0;
            }
        }
        const double theta0 = stage1_objective(x, gamma);
        const double slope = e.r_state.dot(s.dphi);  // directional derivative of Θ_γ (∇Θ_γ = r_state)
        double alpha = 1.0;
        for (int k = 0; k < 30; ++k, alpha *= 0.5) {
            Iterate y = trial(x, s, alpha, gamma);
            // The last term admits changes at the round-off level of Θ_γ itself, where
            // Armijo's test is meaningless (e.g. near the optimum of an ill-conditioned K).
            if (stage1_objective(y, gamma) <= theta0 + 1e-4 * alpha * slope + 1e-14 * std::abs(theta0) || slope >= 0) {
                x = std::move(y);
                return alpha;
            }
        }
        x = trial(x, s, alpha, gamma);  // tiny step: Θ_γ is flat to round-off here
        return alpha;
    }

    void push(const IterationRecord& rec) {
        result_.history.push_back(rec);
        if (opt_.monitor) opt_.monitor(rec);
    }

    const ControlProblem& p_;
    const Regularizer& R_;
    ActiveSet previous_;  // active set of the last iterate evaluated, across stages
    LinearSolverBackend& backend_;
    const SolverOptions& opt_;
    SolveResult& result_;
    Clock::time_point t0_;
    Vector target_, g_, W_pinv_;
    SparseMatrix abs_At_;  // |Aᵀ| entrywise
    double scale_ = 1.0;
};

}  // namespace

namespace {

// The continuation around the Newton loop: the γ schedule with its adaptive refinement, then
// Stage II with its safeguard. Owns the iterate between calls of NewtonLoop::run.
class ContinuationDriver {
public:
    ContinuationDriver(const ControlProblem& problem, const SolverOptions& options, NewtonLoop& loop, Iterate& x,
                       SolveResult& result)
        : problem_(problem), options_(options), loop_(loop), x_(x), result_(result) {}

    // Stage I over options.gammas; false if some γ did not converge.
    bool run_schedule() {
        bool converged = true;
        double step = INFINITY;  // adaptive step in decades; kept across the schedule's intervals
        for (double gamma : options_.gammas) {
            if (!(gamma > 0)) throw std::invalid_argument("solve: every γ in the schedule must be positive");
            if (!resolvable(gamma)) break;
            const bool intermediate = gamma != options_.gammas.back();
            if (last_gamma_ == 0.0 || gamma >= last_gamma_ || options_.gamma_attempt_iterations <= 0) {
                converged = continue_to(gamma, {.max_iterations = options_.max_iterations, .intermediate = intermediate}) &&
                            converged;
                last_gamma_ = gamma;
                continue;
            }
            // Adaptive refinement of the schedule: a γ whose Newton iteration needed
            // gamma_attempt_iterations damped steps started too far from its solution (on noisy
            // meshes the regularised support reorganises between decades and the line search
            // then crawls). Return to the last solution and try the geometric midpoint, down to
            // min_gamma_step decades; then run uncapped. Every scheduled γ is still solved. A
            // reduced step stays reduced for the following intervals and doubles back after an
            // easy γ (≤ ⅓ of the cap).
            step = std::min(step, std::log10(last_gamma_ / gamma));
            while (last_gamma_ > gamma) {
                double next = last_gamma_ / std::pow(10.0, step);
                if (next < gamma * (1 + 1e-9)) next = gamma;
                const bool can_refine = step / 2 >= options_.min_gamma_step;
                const Iterate saved = x_;
                const double saved_previous = previous_gamma_;
                const bool saved_inexact = last_attempt_left_early();
                const int solves_before = result_.linear_solves;
                const int damped_cap = can_refine ? options_.gamma_attempt_iterations : std::numeric_limits<int>::max();
                const bool ok = continue_to(next, {.max_iterations = options_.max_iterations,
                                                   .max_damped_steps = damped_cap,
                                                   .intermediate = intermediate || next > gamma});
                if (!ok && can_refine) {
                    x_ = saved;
                    previous_gamma_ = saved_previous;
                    // The crawl may come from the inexact start: finish the last γ exactly first.
                    // (Measured: solving every later γ exactly as well gave back most of the
                    // savings — bunny00 99 → 113 solves — and helped nowhere.)
                    if (saved_inexact) continue_to(last_gamma_, {.max_iterations = options_.max_iterations});
                    step /= 2;
                    ++result_.rejected_gammas;
                    continue;
                }
                converged = ok && converged;
                last_gamma_ = next;
                if (3 * (result_.linear_solves - solves_before) <= options_.gamma_attempt_iterations) step *= 2;
            }
        }
        return converged;
    }

    // Stage II is the primal–dual active-set method, which converges only from close enough
    // (it cycles otherwise: K is not an M-matrix). If the schedule ended too early for this
    // problem — on a finer mesh, the same γ regularises less (nodal weights) or more (density
    // weights) — a capped attempt fails; return to the schedule's last iterate and continue it
    // by another factor of 10, then try again. The last attempt runs uncapped. Returns whether
    // the exact conditions hold (whatever Stage I's last γ did).
    bool run_stage2() {
        int extensions = last_gamma_ > 0 ? options_.max_schedule_extensions : 0;
        for (;; --extensions) {
            const Iterate stage1_end = x_;
            const double stage1_gamma = previous_gamma_;
            const int cap = extensions > 0 ? options_.stage2_attempt_iterations : options_.max_iterations;
            if (continue_to(0.0, {.max_iterations = cap, .stop_on_cycle = extensions > 0})) return true;
            if (extensions == 0 || !resolvable(last_gamma_ / 10.0)) return false;
            x_ = stage1_end;
            previous_gamma_ = stage1_gamma;
            last_gamma_ /= 10.0;
            ++result_.schedule_extensions;
            continue_to(last_gamma_, {.max_iterations = options_.max_iterations});  // the next Stage II attempt judges it
        }
    }

private:
    // In Stage I the control is μ = prox(φ/γ), a difference of numbers of size |Bᵀφ| (≈ λ at
    // the optimum) divided by γ: below γ ≈ 1e-12 |Bᵀφ| round-off leaves fewer than four digits
    // of μ and Newton's method wanders (cow at λ = 1e9: 100 iterations at every γ below 1e-6).
    // Such γ are skipped; Stage II, which has no 1/γ, finishes from the last resolvable one.
    // With |φ| ≤ 1 (every λ ≤ 1 on the unit-area mesh) the default schedule is unaffected.
    bool resolvable(double gamma) const {
        const double size = problem_.apply_Bt(x_.phi).lpNorm<Eigen::Infinity>();
        return gamma >= kGammaResolution * std::max(1.0, size);
    }

    bool continue_to(double gamma, const AttemptLimits& limits) {
        // Warm start that keeps μ: φ ∈ ∂R(μ) + γ_old μ implies φ + (γ − γ_old) μ ∈ ∂R(μ) + γ μ,
        // so μ = prox_{R/γ}(φ/γ) is unchanged. (Recomputing μ from the old φ instead would
        // multiply it by γ_old/γ.) Then restore u on the adjoint equation, which moves the
        // state residual by (γ − γ_old) K μ; the first Newton step removes it.
        // With a control operator B the shift would have to act on ψ = Bᵀφ, which B (not
        // invertible) does not allow; keep φ then, as the paper does.
        if (!problem_.has_control_operator()) {
            for (int j = 0; j < problem_.num_controls(); ++j)
                x_.phi[j] += (gamma - previous_gamma_) * problem_.my_weight(j) * x_.mu[j];
        }
        x_.u = problem_.state_from_adjoint(x_.phi, x_.u);
        previous_gamma_ = gamma;
        const bool ok = loop_.run(x_, gamma, limits);
        result_.inexact_gammas += last_attempt_left_early();
        return ok;
    }

    // Whether the last continue_to stopped on the inexact-continuation test (every run ends
    // with a history record).
    bool last_attempt_left_early() const {
        return !result_.history.empty() && result_.history.back().left_early;
    }

    const ControlProblem& problem_;
    const SolverOptions& options_;
    NewtonLoop& loop_;
    Iterate& x_;
    SolveResult& result_;
    double previous_gamma_ = 0.0;  // the warm start (or zero) solves the exact conditions
    double last_gamma_ = 0.0;      // the last γ the schedule solved
};

}  // namespace

SolveResult solve(const ControlProblem& problem, LinearSolverBackend& backend, const SolverOptions& options,
                  const InitialGuess& initial) {
    problem.check();
    const auto t0 = Clock::now();
    const int n = problem.size();
    SolveResult result;
    result.backend = backend.name();
    backend.setup(problem);
    const int m = problem.num_controls();
    auto init = [](const Vector& v, int size) { return v.size() == size ? v : Vector::Zero(size); };
    Iterate x{init(initial.u, n), init(initial.phi, n), init(initial.mu, m)};
    // Start on the adjoint equation's solution set, u = y_d + W⁻¹Aᵀφ: Stage I then moves along
    // it (the equation is linear, Newton steps keep it) and Θ_γ is the right merit function.
    x.u = problem.state_from_adjoint(x.phi, x.u);
    NewtonLoop loop(problem, backend, options, result, t0);
    ContinuationDriver driver(problem, options, loop, x, result);
    const bool schedule_converged = driver.run_schedule();
    result.converged = options.stage2 ? driver.run_stage2() : schedule_converged;
    // Return a μ inside dom R: round-off can leave an index a few ulps outside its bounds
    // (at a grounded index μ is set by the state equation).
    for (int i = 0; i < m; ++i) {
        const auto [lo, hi] = problem.regularizer->domain(i);
        x.mu[i] = std::clamp(x.mu[i], lo, hi);
    }
    result.u = std::move(x.u);
    result.phi = std::move(x.phi);
    result.mu = std::move(x.mu);
    result.certificate = certify(problem, result.u, result.phi, result.mu);
    result.backend_counters = backend.counters();
    const LinearSolverBackend::SolveCounts counts = backend.solve_counts();
    result.factorizations = counts.factorizations;
    result.rhs_solves = counts.rhs_solves;
    result.outer_iterations = static_cast<int>(result.history.size());
    result.seconds = seconds_since(t0);
    return result;
}

}  // namespace madcones::control
