#include "problems/cones/cone_budget.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "control/active_point.hpp"
#include "problems/cones/removal_model.hpp"
#include "problems/cones/reweighting.hpp"
#include "problems/cones/variant_factory.hpp"
#include "problems/cones/rms_log_scale.hpp"

namespace madcones::problems {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool has_boundary_sites(const ConeProblem& p) {
    for (int k = 0; k < p.num_sites(); ++k)
        if (p.site_kind(k) == SiteKind::boundary_data) return true;
    return false;
}

struct Stored {
    std::unique_ptr<ConeProblem> problem;
    ConeResult result;
    fem::Vector factor;  // reweighted: the factor on w_R per vertex (empty: 1)
};

class Search {
public:
    Search(const BudgetCallbacks& cb, control::LinearSolverBackend& backend, const ConeSolveOptions& so,
           const BudgetOptions& o)
        : cb_(cb), backend_(backend), so_(so), o_(o) {}
    // pdap: every candidate, re-optimisation and greedy step of the search poses the same
    // A, W, f (only λ, weights and supports change), so one session — one factorisation, one
    // Gram cache — serves them all (control/active_point_session.hpp).
    void share_session(const ConeProblem& p) {
        if (so_.method == "pdap" && !so_.session && control::active_point_unsupported(p.control_problem()).empty())
            so_.session = std::make_shared<control::ActivePointSession>(p.control_problem(), control::kDefaultGramMemoryBytes,
                                                                        so_.factorization);
    }
    control::ActivePointSession* session_for(const ConeProblem& p) const {
        return so_.session && so_.session->serves(p.control_problem()) ? so_.session.get() : nullptr;
    }
    // The removal model's session: the search's own (pdap), else one made for the model at
    // first use and kept for every later greedy run (ssn).
    control::ActivePointSession* model_session_for(const ConeProblem& p) {
        if (auto* s = session_for(p)) return s;
        if (!model_session_ || !model_session_->serves(p.control_problem()))
            model_session_ = std::make_shared<control::ActivePointSession>(p.control_problem());
        return model_session_.get();
    }

    BudgetResult run() {
        const auto t0 = Clock::now();
        out_.kind = o_.kind;
        out_.bound = o_.kind == BudgetOptions::Kind::max_rms_u ? o_.max_rms_u : static_cast<double>(o_.max_cones);
        path_search();
        reweight();
        choose_and_greedy();
        out_.seconds = since(t0);
        return std::move(out_);
    }

private:
    bool meets(int cones, double rms) const {
        return o_.kind == BudgetOptions::Kind::max_rms_u ? rms <= o_.max_rms_u : cones <= o_.max_cones;
    }

    static void add_factorizations(BudgetCandidate& c, const control::SolveResult& s) {
        c.factorizations = c.factorizations < 0 || s.factorizations < 0 ? -1 : c.factorizations + s.factorizations;
    }

    // Nearest stored candidate in log λ: the warm start that has least to change.
    int nearest(double lambda) const {
        int best = -1;
        double d = std::numeric_limits<double>::infinity();
        for (size_t i = 0; i < store_.size(); ++i) {
            if (!store_[i].result.solve.converged || store_[i].factor.size()) continue;  // other weights
            const double di = std::abs(std::log(out_.path[i].lambda / lambda));
            if (di < d) d = di, best = static_cast<int>(i);
        }
        return best;
    }

    // A reweighted round: w_R times `factor` (from candidate `weights_from`'s μ), warm-started
    // from candidate `warm_from` (the round before).
    struct Round {
        const Reweighting& weights;
        int weights_from, warm_from, number;
    };

    // A candidate at λ; a reweighted round if `round` is given.
    int evaluate(double lambda, const std::string& origin, const Round* round = nullptr) {
        const auto t0 = Clock::now();
        const fem::Vector* factor = round ? &round->weights.factor : nullptr;
        const int warm_from = round ? round->warm_from : -1;
        Stored s;
        s.problem = factor ? weighted_problem(lambda, *factor) : cb_.make_problem(lambda);
        if (factor) s.factor = *factor;
        BudgetCandidate c;
        c.origin = origin;
        c.lambda = lambda;
        if (round) {
            c.reweight_round = round->number;
            c.reweighted_from = round->weights_from;
            c.reweight_epsilon = round->weights.epsilon;
        }
        const int from = !o_.warm_start ? -1 : factor ? warm_from : nearest(lambda);
        share_session(*s.problem);
        int solves = 0;
        bool done = false;
        if (from >= 0) {
            // The previous optimum with φ scaled to the new box |φ| ≤ λw keeps φ ∈ ∂R(μ) exactly;
            // only the state equation is off, which the last γ of the schedule repair.
            const ConeResult& prev = store_[from].result;
            ConeSolveOptions w = so_;
            w.solver.gammas = o_.warm_gammas;
            w.initial = control::InitialGuess{prev.solve.u, scaled_phi(from, *s.problem, s.factor, lambda), prev.solve.mu};
            try {  // a warm solve that fails is solved cold, like one that does not converge
                s.result = solve_cones(*s.problem, backend_, w);
                solves += s.result.solve.linear_solves;
                add_factorizations(c, s.result.solve);
                done = s.result.solve.converged;
            } catch (const std::runtime_error&) {
                done = false;
            }
            c.warm = done;
        }
        if (!done) {
            s.result = cb_.cold_solve ? cb_.cold_solve(*s.problem, so_) : solve_cones(*s.problem, backend_, so_);
            solves += s.result.solve.linear_solves;
            add_factorizations(c, s.result.solve);
        }
        const ConeResult& r = s.result;
        const ConeConfiguration& fin = r.final_configuration();
        c.raw_cones = static_cast<int>(r.raw.cones.size());
        c.final_cones = static_cast<int>(fin.cones.size());
        c.energy = fin.energy;
        c.rms_u = rms_log_scale(*s.problem, fin.fields);
        c.raw_rms_u = rms_log_scale(*s.problem, r.raw.fields);
        c.absolute_angle = fin.absolute_angle;
        c.objective = r.solve.certificate.primal;
        c.duality_gap = r.solve.certificate.gap;
        c.relative_gap = r.solve.certificate.relative_gap();
        c.converged = r.solve.converged;
        c.linear_solves = solves + r.reoptimization_linear_solves;
        // A configuration with a cone of defect ≥ 2π is no answer to a budget, whatever its RMS u:
        // no flattening realises it (a reweighted round's optimum can put one there itself).
        c.usable = unusable_cones(fin.cones).empty();
        c.meets = c.converged && meets(c.final_cones, c.rms_u) && c.usable;
        c.seconds = since(t0);
        out_.path.push_back(c);
        store_.push_back(std::move(s));
        if (cb_.on_candidate) cb_.on_candidate(c);
        return static_cast<int>(out_.path.size()) - 1;
    }

    std::unique_ptr<ConeProblem> weighted_problem(double lambda, const fem::Vector& factor) const {
        if (cb_.make_weighted_problem) return cb_.make_weighted_problem(lambda, factor);
        const ConeProblem& first = *store_.front().problem;
        ConeSettings s = reweighted_settings(first.settings(), factor);
        s.lambda = lambda;
        return make_cone_problem(first.variant(), first.geometry(), s);
    }

    // Candidate `from`'s φ moved into the box |φ_k| ≤ λ w_k of `problem`: scaled per site by the
    // ratio of the boxes, so φ ∈ ∂R(μ) still holds exactly (only the state equation is off).
    fem::Vector scaled_phi(int from, const ConeProblem& problem, const fem::Vector& factor, double lambda) const {
        const Stored& prev = store_[from];
        fem::Vector phi = prev.result.solve.phi * (lambda / out_.path[from].lambda);
        if (!factor.size() && !prev.factor.size()) return phi;
        for (int k = 0; k < problem.num_sites(); ++k) {
            if (problem.site_kind(k) != SiteKind::cone) continue;
            const int v = problem.site_vertex(k);
            const double now = factor.size() ? factor[v] : 1.0, before = prev.factor.size() ? prev.factor[v] : 1.0;
            phi[k] *= now / before;
        }
        return phi;
    }

    // Candidates meet the budget at large λ for max_cones and at small λ for max_rms_u. The
    // path walks from the start towards the budget boundary until it is crossed and a rich
    // enough raw support for greedy thinning has been seen, then bisects the bracket in log λ.
    void path_search() {
        const bool rms = o_.kind == BudgetOptions::Kind::max_rms_u;
        double lambda = o_.lambda_start;
        const int first = evaluate(lambda, "path");
        const bool down = out_.path[first].meets ? !rms : rms;
        auto rich = [&](const BudgetCandidate& c) { return is_rich(c); };
        auto crossed = [&] {
            for (const auto& c : out_.path)
                if (c.converged && c.meets != out_.path[first].meets) return true;
            return false;
        };
        auto seen_rich = [&] {
            for (const auto& c : out_.path)
                if (rich(c)) return true;
            return false;
        };
        for (int k = 1; k < o_.max_path; ++k) {
            if (down && (rms ? crossed() && (seen_rich() || !model_fits(out_.path.back().raw_cones)) : crossed() && seen_rich())) break;
            if (!down && crossed()) break;
            // Upwards, closed surfaces reach a regime where λ no longer removes cones (the
            // measure norm is fixed by Gauss–Bonnet for same-sign cones): stop after a few.
            if (!down && k > 4) break;
            if (!down && out_.path.size() >= 2) {  // on the plateau already: identical candidates
                const auto &a = out_.path[out_.path.size() - 1], &b = out_.path[out_.path.size() - 2];
                if (a.raw_cones == b.raw_cones && a.final_cones == b.final_cones && std::abs(a.rms_u - b.rms_u) <= 1e-9 * b.rms_u)
                    break;
            }
            lambda = down ? lambda / o_.lambda_factor : lambda * o_.lambda_factor;
            if (lambda < o_.lambda_min) break;
            evaluate(lambda, "path");
        }
        if (!rms) deepen();
        // Bracket: the meeting and failing candidates adjacent in λ.
        int ok = -1, bad = -1;
        for (size_t i = 0; i < out_.path.size(); ++i) {
            const auto& c = out_.path[i];
            if (!c.converged) continue;
            int& slot = c.meets ? ok : bad;
            // max_cones meets at large λ: keep the smallest meeting λ and the largest failing one below it.
            const bool better = slot < 0 || (c.meets == rms ? c.lambda > out_.path[slot].lambda
                                                            : c.lambda < out_.path[slot].lambda);
            if (better) slot = static_cast<int>(i);
        }
        if (ok < 0 || bad < 0) return;
        double l_ok = out_.path[ok].lambda, l_bad = out_.path[bad].lambda;
        if (rms ? l_bad < l_ok : l_ok < l_bad) return;  // not a bracket (non-monotone path)
        for (int b = 0; b < o_.bisection_steps; ++b) {
            const int i = evaluate(std::sqrt(l_ok * l_bad), "bisection");
            (out_.path[i].meets ? l_ok : l_bad) = out_.path[i].lambda;
        }
    }

    // Limits set when the removal model formed H = ZᵀWZ (n·|F|²). The model now reads H from
    // the session and costs the atoms' solves and |F|³, but the limits are kept so that the
    // search visits the same candidates (doc/cone-budgets.md; larger starts not yet measured).
    // `deep` starts are extra (quality only): a tighter limit keeps them to about a second;
    // the rich start may be the only way to meet the budget (boot: merged candidates never do).
    bool model_fits(int cones, bool deep = false) const {
        const double n = static_cast<double>(store_.front().problem->control_problem().size());
        return n * cones * cones <= (deep ? 5e9 : 2e10) && n * cones <= 5e7;  // ≤ 400 MB
    }

    int rich_index() const {
        int rich = -1;
        for (size_t i = 0; i < out_.path.size(); ++i)
            if (is_rich(out_.path[i]) && (rich < 0 || out_.path[i].lambda > out_.path[rich].lambda)) rich = static_cast<int>(i);
        return rich;
    }

    // max_cones on closed surfaces: at large λ the optimum has only same-sign cones (Gauss–
    // Bonnet fixes the measure norm), a support whose RMS u floor can be far above what N cones
    // of both signs reach (fsaverage5: 109 positive cones, floor 0.176). Two steps below the
    // rich candidate the support has both signs; greedy starts there too (choose_and_greedy).
    void deepen() {
        int rich = rich_index();
        if (rich < 0) {  // the path went up (fewer cones) and never saw a rich support: go below it
            double l = std::numeric_limits<double>::infinity();
            for (const auto& c : out_.path) l = std::min(l, c.lambda);
            for (int k = 0; k < 6 && rich < 0; ++k) {
                l /= o_.lambda_factor;
                if (l < o_.lambda_min) return;
                const int i = evaluate(l, "deep");
                if (is_rich(out_.path[i])) rich = i;
                if (!model_fits(out_.path[i].raw_cones, true)) return;
            }
            if (rich < 0) return;
        }
        // Below both the rich candidate and the start: an upward path has seen nothing deeper.
        const double l = std::min(out_.path[rich].lambda, o_.lambda_start);
        for (int k = 1; k <= 2; ++k) {
            const double target = l / std::pow(o_.lambda_factor, k);
            if (target < o_.lambda_min) return;
            bool have = false;
            for (const auto& c : out_.path) have |= c.converged && std::abs(std::log(c.lambda / target)) < 1e-9;
            if (have) continue;
            const int i = evaluate(target, "deep");
            if (!model_fits(out_.path[i].raw_cones, true)) return;
        }
    }

    // A rich candidate is a greedy start, so it must be one the removal model can take
    // (otherwise the path goes on: boot's 724 raw cones at RMS 0.12 are too many).
    bool is_rich(const BudgetCandidate& c) const {
        if (!c.converged) return false;
        if (o_.exact_removal && RemovalModel::applicable(*store_.front().problem) && !model_fits(c.raw_cones)) return false;
        if (o_.kind == BudgetOptions::Kind::max_rms_u) return c.raw_rms_u <= o_.rich_rms_factor * o_.max_rms_u;
        return c.raw_cones >= o_.rich_factor * std::max(o_.max_cones, 1);
    }

    // Candidates in order of preference: max_rms_u fewest cones, then lowest RMS u; max_cones lowest RMS u.
    std::vector<int> ranked(const std::function<bool(const BudgetCandidate&)>& pick, bool by_cones) const {
        std::vector<int> idx;
        for (size_t i = 0; i < out_.path.size(); ++i)
            if (out_.path[i].converged && pick(out_.path[i])) idx.push_back(static_cast<int>(i));
        std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
            const auto &A = out_.path[a], &B = out_.path[b];
            if (by_cones && A.final_cones != B.final_cones) return A.final_cones < B.final_cones;
            return A.rms_u < B.rms_u;
        });
        return idx;
    }

    struct Outcome {
        GreedyOutcome g;
        int start;
        bool raw;
    };

    // How far a greedy start may be grown (model_greedy): no further than the largest raw
    // support seen (an unreachable bound must not grow the model to every vertex), max_cones
    // not beyond N, and max_rms_u not at all if no candidate meets the bound (nor would growth)
    // and not beyond twice the fewest final cones of a candidate that meets it — a start grown
    // past that is no sparse start any more (boot: 206 cones grown to 724 without meeting the
    // bound, a third of the run, where 22 final cones of a candidate met it; cow at 0.3: 19
    // grown to 45 meet it, where a candidate's 24 did).
    int grow_limit() const {
        const bool rms = o_.kind == BudgetOptions::Kind::max_rms_u;
        int limit = 0, fewest_meeting = std::numeric_limits<int>::max();
        for (const auto& c : out_.path)
            if (c.converged) {
                limit = std::max(limit, c.raw_cones);
                if (c.meets) fewest_meeting = std::min(fewest_meeting, c.final_cones);
            }
        if (rms) return fewest_meeting == std::numeric_limits<int>::max() ? 0 : std::min(limit, 2 * fewest_meeting);
        return std::min(limit, o_.max_cones);
    }

    // Greedy thinning from candidate `i`: its final cones, or (raw) its whole raw support with
    // angles re-optimised (no merging: the weakest members of a cluster go first instead).
    std::optional<Outcome> thin(int i, bool raw) {
        const bool rms = o_.kind == BudgetOptions::Kind::max_rms_u;
        const Stored& st = store_[i];
        const ConeResult& r = st.result;
        auto keep = [this, rms](int, double u) { return rms ? u <= o_.max_rms_u : true; };
        const int target = rms ? 0 : o_.max_cones;
        if (!raw) {
            if (!r.reoptimized) return std::nullopt;
            if (o_.exact_removal && RemovalModel::applicable(*st.problem)) {
                std::vector<int> v;
                for (const Cone& c : r.reoptimized->cones) v.push_back(c.vertex);
                if (auto g = model_greedy(*st.problem, backend_, v, r.reoptimized_state, so_.solver, i, keep, target,
                                          grow_limit(), o_.exchange, out_.greedy, cb_.on_greedy, false, session_for(*st.problem),
                                          model_session_for(*st.problem)))
                    return Outcome{std::move(*g), i, false};
            }
            return Outcome{greedy_removal(*st.problem, backend_, *r.reoptimized, r.reoptimized_state, so_.solver, i, keep,
                                          target, o_.batch_fraction, out_.greedy, cb_.on_greedy, false, session_for(*st.problem)),
                           i, false};
        }
        std::vector<int> support;
        for (const Cone& c : r.raw.cones) support.push_back(c.vertex);
        // Too large for the model: thinning it by engine solves would cost one solve per step.
        if (o_.exact_removal && RemovalModel::applicable(*st.problem) && !model_fits(static_cast<int>(support.size())))
            return std::nullopt;
        try {
            const auto t0 = Clock::now();
            Reoptimized re = reoptimize_on_support(*st.problem, backend_, support,
                                                   control::InitialGuess{r.solve.u, r.solve.phi, r.solve.mu}, so_.solver,
                                                   session_for(*st.problem));
            GreedyStep s0;
            s0.start_candidate = i;
            s0.start_raw = true;
            s0.removed = 0;
            s0.cones = static_cast<int>(support.size());
            s0.energy = re.configuration.energy;
            s0.rms_u = rms_log_scale(*st.problem, re.configuration.fields);
            s0.absolute_angle = re.configuration.absolute_angle;
            s0.accepted = keep(s0.cones, s0.rms_u);
            s0.seconds = since(t0);
            s0.note = "raw support re-optimised (start)";
            out_.greedy.push_back(s0);
            if (cb_.on_greedy) cb_.on_greedy(s0);
            if (!s0.accepted) return std::nullopt;
            const control::InitialGuess state{re.solve.u, re.solve.phi, re.solve.mu};
            if (o_.exact_removal && RemovalModel::applicable(*st.problem))
                if (auto g = model_greedy(*st.problem, backend_, support, state, so_.solver, i, keep, target,
                                          grow_limit(), o_.exchange, out_.greedy,
                                          cb_.on_greedy, true, session_for(*st.problem), model_session_for(*st.problem)))
                    return Outcome{std::move(*g), i, true};
            GreedyOutcome g = greedy_removal(*st.problem, backend_, re.configuration, state, so_.solver, i, keep, target,
                                             o_.batch_fraction, out_.greedy, cb_.on_greedy, true, session_for(*st.problem));
            return Outcome{std::move(g), i, true};
        } catch (const std::exception&) {
            return std::nullopt;
        }
    }

    static bool reweighted(const BudgetCandidate& c) { return c.reweight_round > 0; }

    // Greedy start (b): the largest-λ "rich" candidate of the unweighted path (raw RMS u within
    // the bound, or at least rich_factor·N raw cones); max_cones falls back to the richest one.
    int rich_start() const {
        const bool rms = o_.kind == BudgetOptions::Kind::max_rms_u;
        int rich = -1;
        for (size_t i = 0; i < out_.path.size(); ++i) {
            const auto& c = out_.path[i];
            if (!reweighted(c) && is_rich(c) && (rich < 0 || c.lambda > out_.path[rich].lambda)) rich = static_cast<int>(i);
        }
        if (rich < 0 && !rms) {  // no candidate had rich_factor·N raw cones: the richest one
            for (size_t i = 0; i < out_.path.size(); ++i)
                if (out_.path[i].converged && !reweighted(out_.path[i]) &&
                    (rich < 0 || out_.path[i].raw_cones > out_.path[rich].raw_cones))
                    rich = static_cast<int>(i);
            if (rich >= 0 && out_.path[rich].raw_cones <= o_.max_cones) rich = -1;
        }
        return rich;
    }

    // The rich start; without one (max_rms_u: the path crossed the bound before any raw
    // optimum met it, e.g. camelhead) the best unweighted candidate within the bound, which is
    // greedy start (a).
    int reweight_start() const {
        if (const int rich = rich_start(); rich >= 0) return rich;
        if (o_.kind != BudgetOptions::Kind::max_rms_u) return -1;
        const auto within = ranked([](const BudgetCandidate& c) { return c.meets && !reweighted(c); }, true);
        return within.empty() ? -1 : within.front();
    }

    // Reweighted rounds from the start's μ at its λ (reweighting.hpp): the start is where the
    // greedy thins from, so the rounds compete with that thinning on equal terms. Each round is
    // sparser than the one before; a round that misses the bound (max_rms_u) or keeps at most N
    // raw cones (max_cones) has gone too far (armadillo: 62 → 40 → 37 cones at RMS 0.21 → 0.23),
    // so the next round re-solves from the same weights at λ / √factor instead. Stops when a
    // round does not converge or its raw support equals the previous one (a fixed point).
    void reweight() {
        if (o_.reweight_rounds <= 0) return;
        const int start = reweight_start();
        if (start < 0) return;
        const bool rms = o_.kind == BudgetOptions::Kind::max_rms_u;
        int prev = start, warm = start;
        double lambda = out_.path[start].lambda;
        for (int k = 1; k <= o_.reweight_rounds; ++k) {
            Reweighting w;
            try {
                w = reweight_from(*store_[prev].problem, store_[prev].result.solve.mu, o_.reweight_epsilon, so_.cone_tolerance);
            } catch (const std::invalid_argument&) {
                return;  // no cone to reweight from
            }
            const Round round{w, prev, warm, k};
            const int i = evaluate(lambda, "reweighted", &round);
            if (!out_.path[i].converged) return;
            warm = i;
            // Too far: max_rms_u misses the bound; max_cones has no more than N raw cones left
            // for the greedy to choose from.
            const bool too_sparse = rms ? !out_.path[i].meets : out_.path[i].raw_cones <= o_.max_cones;
            if (too_sparse && o_.reweight_adapt_lambda) {
                lambda /= std::sqrt(o_.lambda_factor);
                continue;
            }
            if (same_support(store_[i].result.raw, store_[prev].result.raw)) return;
            prev = i;
        }
    }

    static bool same_support(const ConeConfiguration& a, const ConeConfiguration& b) {
        if (a.cones.size() != b.cones.size()) return false;
        for (size_t j = 0; j < a.cones.size(); ++j)
            if (a.cones[j].vertex != b.cones[j].vertex) return false;
        return true;
    }

    std::string label(int i) const {
        const auto& c = out_.path[i];
        return "candidate " + std::to_string(i) + (reweighted(c) ? " (reweighted round " + std::to_string(c.reweight_round) + ")" : "");
    }

    void choose_and_greedy() {
        const bool rms = o_.kind == BudgetOptions::Kind::max_rms_u;
        const auto within = ranked([](const BudgetCandidate& c) { return c.meets; }, rms);
        const int best = within.empty() ? -1 : within.front();
        std::vector<Outcome> outcomes;
        if (o_.greedy) {
            // Starts: (a) max_rms_u the best candidate's final cones; max_cones the candidate with
            // the fewest final cones above N. (b) The raw support of the largest-λ "rich" candidate
            // (raw RMS u within the bound, or at least 2N raw cones). (a)–(c) are chosen among the
            // unweighted candidates, so reweighting only adds starts (d) and never loses one.
            const auto plain_within = ranked([](const BudgetCandidate& c) { return c.meets && !reweighted(c); }, rms);
            int a = plain_within.empty() ? -1 : plain_within.front();
            if (!rms) {
                const auto above = ranked([](const BudgetCandidate& c) { return !c.meets && !reweighted(c); }, true);
                a = above.empty() ? -1 : above.front();
            }
            if (a >= 0)
                if (auto o = thin(a, false)) outcomes.push_back(std::move(*o));
            const int rich = rich_start();
            if (rich >= 0)
                if (auto o = thin(rich, true)) outcomes.push_back(std::move(*o));
            if (!rms && rich >= 0) {
                // The deepest candidate below the rich one whose support the model can take (deepen()).
                int deep = -1;
                for (size_t i = 0; i < out_.path.size(); ++i) {
                    const auto& c = out_.path[i];
                    if (!c.converged || reweighted(c) || c.lambda >= out_.path[rich].lambda || !model_fits(c.raw_cones, true)) continue;
                    if (c.raw_cones <= o_.max_cones) continue;
                    if (deep < 0 || c.lambda < out_.path[deep].lambda) deep = static_cast<int>(i);
                }
                if (deep >= 0)
                    if (auto o = thin(deep, true)) outcomes.push_back(std::move(*o));
            }
            // (e) forward: the sparsest unweighted candidate's final cones, which model_greedy
            // grows by the best cone at a time until they meet the budget, then thins (only with
            // the exact model: the fallback greedy cannot grow; and not twice from start (a)).
            if (o_.forward && o_.exact_removal && RemovalModel::applicable(*store_.front().problem)) {
                int sparse = -1;
                for (size_t i = 0; i < out_.path.size(); ++i) {
                    const auto& c = out_.path[i];
                    if (!c.converged || reweighted(c)) continue;
                    if (sparse < 0 || c.final_cones < out_.path[sparse].final_cones) sparse = static_cast<int>(i);
                }
                if (sparse >= 0 && sparse != a)
                    if (auto o = thin(sparse, false)) outcomes.push_back(std::move(*o));
            }
            // (d) every reweighted round: its raw support, and its final cones where they can help.
            for (size_t i = 0; i < out_.path.size(); ++i) {
                const auto& c = out_.path[i];
                if (!reweighted(c) || !c.converged) continue;
                if (auto o = thin(static_cast<int>(i), true)) outcomes.push_back(std::move(*o));
                if (rms ? c.meets : c.final_cones > o_.max_cones)
                    if (auto o = thin(static_cast<int>(i), false)) outcomes.push_back(std::move(*o));
            }
        }
        // The best greedy outcome within the budget, if it beats the best candidate.
        const Outcome* bg = nullptr;
        auto cones_of = [](const Outcome& o) { return static_cast<int>(o.g.configuration.cones.size()); };
        for (const auto& o : outcomes) {
            if (!meets(cones_of(o), o.g.rms_u) || !unusable_cones(o.g.configuration.cones).empty()) continue;
            const bool better = !bg || (rms ? cones_of(o) < cones_of(*bg) || (cones_of(o) == cones_of(*bg) && o.g.rms_u < bg->g.rms_u)
                                            : o.g.rms_u < bg->g.rms_u);
            if (better) bg = &o;
        }
        if (bg && best >= 0) {
            const auto& c = out_.path[best];
            const bool beats = rms ? cones_of(*bg) < c.final_cones || (cones_of(*bg) == c.final_cones && bg->g.rms_u < c.rms_u)
                                   : bg->g.rms_u < c.rms_u;
            if (!beats) bg = nullptr;
        }
        if (bg) {
            out_.winner = bg->start;
            out_.winner_greedy = true;
            out_.winner_raw_start = bg->raw;
            out_.met = true;
            out_.final_rms_u = bg->g.rms_u;
        } else if (best >= 0) {
            out_.winner = best;
            out_.met = true;
            out_.final_rms_u = out_.path[best].rms_u;
        } else {
            // Nothing meets the budget: report the closest candidate (lowest RMS u, or fewest cones).
            int pick = -1;
            for (size_t i = 0; i < out_.path.size(); ++i) {
                const auto& c = out_.path[i];
                if (!c.converged) continue;
                if (pick < 0 || (rms ? c.rms_u < out_.path[pick].rms_u : c.final_cones < out_.path[pick].final_cones))
                    pick = static_cast<int>(i);
            }
            if (pick < 0) throw std::runtime_error("cone budget: no candidate solve converged");
            out_.winner = pick;
            out_.final_rms_u = out_.path[pick].rms_u;
        }
        char buf[600];
        const auto& w = out_.path[out_.winner];
        if (bg)
            std::snprintf(buf, sizeof buf, "greedy removal from %s's %s (λ = %.4g) to %d cones, RMS u %.4f: %s",
                          label(out_.winner).c_str(), bg->raw ? "raw support" : "final cones", w.lambda, cones_of(*bg), bg->g.rms_u,
                          rms ? "fewer cones than any candidate within the bound; removing its weakest cone breaks it"
                              : "lower RMS u than every candidate on the path with at most N cones");
        else if (out_.met)
            std::snprintf(buf, sizeof buf, "%s (λ = %.4g): %d cones, RMS u %.4f, %s", label(out_.winner).c_str(), w.lambda,
                          w.final_cones, w.rms_u,
                          rms ? "the fewest cones within the bound; greedy removal found no smaller set"
                              : "the lowest RMS u among candidates with at most N cones; greedy removal did no better");
        else
            std::snprintf(buf, sizeof buf, "budget NOT met: closest candidate %d (λ = %.4g): %d cones, RMS u %.4f",
                          out_.winner, w.lambda, w.final_cones, w.rms_u);
        out_.reason = buf;
        Stored& st = store_[out_.winner];
        out_.problem = std::move(st.problem);
        out_.result = std::move(st.result);
        if (bg) {
            out_.result.reoptimized = bg->g.configuration;
            out_.result.reoptimized_state = bg->g.state;
        }
    }

    const BudgetCallbacks& cb_;
    control::LinearSolverBackend& backend_;
    ConeSolveOptions so_;  // a copy: the search adds its session
    std::shared_ptr<control::ActivePointSession> model_session_;
    const BudgetOptions& o_;
    BudgetResult out_;
    std::vector<Stored> store_;
};

}  // namespace

namespace {
// Removals (cheapest first) a broken bound may be repaired from by exchange moves; more than one
// bought spot_low a lower RMS u at the same count for twice the time (doc/cone-budgets.md).
constexpr int kRepairedRemovals = 1;

// Up to `passes` exchange passes, ending early once `done()` holds or a pass moves nothing;
// returns the number of cones moved.
int exchange_until(RemovalModel& m, const ExchangeOptions& x, const std::function<bool()>& done) {
    int moves = 0;
    for (int p = 0; p < x.passes && !done(); ++p) {
        const int k = m.exchange_pass(x.sites);
        moves += k;
        if (k == 0) break;
    }
    return moves;
}

struct Repair {
    RemovalModel model;
    int removed;  // index into the cone_vertices() before the removal
    int moves;
};

// A removal that breaks `keep` where the other cones are may hold once they are moved: the
// first of the kRepairedRemovals cheapest removals that exchange moves repair.
std::optional<Repair> repair_by_exchanges(const RemovalModel& m, const ExchangeOptions& x,
                                         const std::function<bool(int, double)>& keep) {
    for (int r : m.cheapest_removals(kRepairedRemovals)) {
        RemovalModel moved = m;
        moved.remove(r);
        auto holds = [&] { return keep(moved.cones(), moved.rms_u()); };
        const int moves = exchange_until(moved, x, holds);
        if (moves > 0 && holds()) return Repair{std::move(moved), r, moves};
    }
    return std::nullopt;
}
}  // namespace

std::optional<GreedyOutcome> model_greedy(const ConeProblem& problem, control::LinearSolverBackend& backend,
                                          const std::vector<int>& start, const control::InitialGuess& start_state,
                                          const control::SolverOptions& solver, int start_candidate,
                                          const std::function<bool(int, double)>& keep, int target, int grow_limit,
                                          const ExchangeOptions& exchange, std::vector<GreedyStep>& steps,
                                          const std::function<void(const GreedyStep&)>& on_step, bool start_raw,
                                          control::ActivePointSession* session, control::ActivePointSession* model_session) {
    auto t0 = Clock::now();
    auto record = [&](GreedyStep st) {
        st.start_candidate = start_candidate;
        st.start_raw = start_raw;
        st.seconds = since(t0);
        t0 = Clock::now();
        steps.push_back(st);
        if (on_step) on_step(st);
    };
    try {
        RemovalModel m(problem, start, model_session ? model_session : session);
        const int chi = problem.geometry().topology().euler_characteristic();
        const bool needs_a_cone = problem.control_problem().kernel && !has_boundary_sites(problem) && chi != 0;
        auto engine = [&](const std::vector<int>& support, const fem::Vector& mu) {
            return reoptimize_on_support(problem, backend, support, control::InitialGuess{m.engine_u(), start_state.phi, mu}, solver,
                                         session);
        };
        // Growth first, if the start breaks the rule or has fewer than `target` cones (a forward
        // start): the best cone at a time, as the inverse of the cheapest removal. The limit keeps
        // an unreachable bound from growing the model to every vertex.
        auto short_of = [&] { return m.cones() < target || !keep(m.cones(), m.rms_u()); };
        if (short_of()) {
            const int from = m.cones();
            while (short_of() && m.cones() < grow_limit && m.add_cone(exchange.sites)) {
            }
            GreedyStep st;
            st.removed = from - m.cones();
            st.cones = m.cones();
            st.rms_u = m.rms_u();
            st.accepted = !short_of();
            st.note = "model, " + std::to_string(m.cones() - from) + " cones added";
            record(st);
            if (!st.accepted) return std::nullopt;
        }
        // Removals until the rule stops them, then exchange moves at that count; if the moves
        // lowered the energy, the cheapest removal may hold again (so the answer keeps the
        // rule that every single removal breaks the bound). Each round removes a cone or
        // lowers the energy at a fixed count, so this ends; the cap only bounds the time.
        for (int round = 0; round < 8; ++round) {
            while (m.cones() > target && !(needs_a_cone && m.cones() == 1)) {
                const int i = m.cheapest();
                if (i < 0) break;
                const auto vertices = m.cone_vertices();
                GreedyStep st;
                st.removed_vertex = vertices[i];
                st.removed_angle = m.engine_mu()[problem.site_of_vertex(vertices[i])];
                st.cones = m.cones() - 1;
                st.rms_u = m.rms_u_after(i, /*exact=*/false);
                st.accepted = keep(st.cones, st.rms_u);
                st.note = "model";
                if (!st.accepted && exchange.passes > 0)
                    if (auto fix = repair_by_exchanges(m, exchange, keep)) {
                        st.removed_vertex = vertices[fix->removed];
                        st.removed_angle = m.engine_mu()[problem.site_of_vertex(vertices[fix->removed])];
                        st.rms_u = fix->model.rms_u();
                        st.accepted = true;
                        st.note = "model, after " + std::to_string(fix->moves) + " exchange moves";
                        record(st);
                        m = std::move(fix->model);
                        continue;
                    }
                if (!st.accepted) {
                    // The model says stop: the engine decides (and supplies the reported numbers).
                    std::vector<int> support = vertices;
                    support.erase(support.begin() + i);
                    fem::Vector mu = m.engine_mu();
                    mu[problem.site_of_vertex(vertices[i])] = 0;
                    const Reoptimized re = engine(support, mu);
                    st.rms_u = rms_log_scale(problem, re.configuration.fields);
                    st.energy = re.configuration.energy;
                    st.absolute_angle = re.configuration.absolute_angle;
                    st.accepted = keep(st.cones, st.rms_u);
                    st.note = "engine check";
                    record(st);
                    if (!st.accepted) break;
                } else {
                    record(st);
                }
                m.remove(i);
            }
            if (exchange.passes <= 0) break;
            const double before = m.rms_u();
            const int moves = exchange_until(m, exchange, [] { return false; });
            if (moves == 0) break;
            GreedyStep st;
            st.removed = 0;
            st.cones = m.cones();
            st.rms_u = m.rms_u();
            st.accepted = keep(st.cones, st.rms_u);
            char note[96];
            std::snprintf(note, sizeof note, "%d exchange moves at the same count (RMS u %.4f before)", moves, before);
            st.note = note;
            record(st);
        }
        Reoptimized fin = engine(m.cone_vertices(), m.engine_mu());
        GreedyOutcome out{std::move(fin.configuration), control::InitialGuess{fin.solve.u, fin.solve.phi, fin.solve.mu}, 0};
        out.rms_u = rms_log_scale(problem, out.configuration.fields);
        GreedyStep st;
        st.removed = 0;
        st.cones = static_cast<int>(out.configuration.cones.size());
        st.energy = out.configuration.energy;
        st.rms_u = out.rms_u;
        st.absolute_angle = out.configuration.absolute_angle;
        st.accepted = keep(st.cones, st.rms_u);
        st.note = "engine re-optimisation of the model's result";
        record(st);
        if (!st.accepted) return std::nullopt;
        return out;
    } catch (const std::exception& e) {
        GreedyStep st;
        st.removed = 0;
        st.note = std::string("model greedy failed: ") + e.what();
        record(st);
        return std::nullopt;
    }
}

GreedyOutcome greedy_removal(const ConeProblem& problem, control::LinearSolverBackend& backend,
                             const ConeConfiguration& start, const control::InitialGuess& start_state,
                             const control::SolverOptions& solver, int start_candidate,
                             const std::function<bool(int, double)>& keep, int target, double batch_fraction,
                             std::vector<GreedyStep>& steps, const std::function<void(const GreedyStep&)>& on_step,
                             bool start_raw, control::ActivePointSession* session) {
    GreedyOutcome cur{start, start_state, rms_log_scale(problem, start.fields)};
    const int chi = problem.geometry().topology().euler_characteristic();
    const bool needs_a_cone = problem.control_problem().kernel && !has_boundary_sites(problem) && chi != 0;
    double fraction = batch_fraction;
    while (static_cast<int>(cur.configuration.cones.size()) > target) {
        const auto t0 = Clock::now();
        const auto& cones = cur.configuration.cones;
        const int n = static_cast<int>(cones.size());
        const int floor_count = needs_a_cone ? std::max(target, 1) : target;
        int k = std::max(1, static_cast<int>(fraction * n));
        k = std::min(k, n - floor_count);
        if (k <= 0) break;  // Gauss–Bonnet: the last cone carries 2πχ
        std::vector<size_t> order(cones.size());
        for (size_t j = 0; j < order.size(); ++j) order[j] = j;
        std::stable_sort(order.begin(), order.end(),
                         [&](size_t a, size_t b) { return std::abs(cones[a].angle) < std::abs(cones[b].angle); });
        GreedyStep st;
        st.start_candidate = start_candidate;
        st.start_raw = start_raw;
        st.removed = k;
        st.removed_vertex = cones[order[0]].vertex;
        st.removed_angle = cones[order[0]].angle;
        st.cones = n - k;
        std::vector<char> gone(cones.size(), 0);
        fem::Vector mu = cur.state.mu;
        for (int j = 0; j < k; ++j) gone[order[j]] = 1;
        // Spread the removed angles over the kept cones: keeps the Gauss–Bonnet balance of the start.
        double removed_angle = 0;
        for (size_t j = 0; j < cones.size(); ++j)
            if (gone[j]) {
                removed_angle += cones[j].angle;
                mu[problem.site_of_vertex(cones[j].vertex)] = 0.0;
            }
        std::vector<int> support;
        for (size_t j = 0; j < cones.size(); ++j)
            if (!gone[j]) support.push_back(cones[j].vertex);
        for (int v : support) mu[problem.site_of_vertex(v)] += removed_angle / static_cast<double>(support.size());
        try {
            Reoptimized re = reoptimize_on_support(problem, backend, support, control::InitialGuess{cur.state.u, cur.state.phi, mu}, solver,
                                                   session);
            st.energy = re.configuration.energy;
            st.rms_u = rms_log_scale(problem, re.configuration.fields);
            st.absolute_angle = re.configuration.absolute_angle;
            st.accepted = keep(st.cones, st.rms_u);
            // As in the exact model (RemovalModel::cheapest): no removal may leave a cone without a
            // cone angle (defect ≥ 2π) that had one.
            if (unusable_cones(re.configuration.cones).size() > unusable_cones(cur.configuration.cones).size()) {
                st.accepted = false;
                st.note = "a cone's angle defect would reach 2π";
            }
            st.seconds = since(t0);
            if (!st.accepted && k > 1) st.note = "batch too large: one at a time from here";
            steps.push_back(st);
            if (on_step) on_step(st);
            if (!st.accepted) {
                if (k > 1) {
                    fraction = 0;  // back to single removals from the last accepted set
                    continue;
                }
                break;
            }
            cur = GreedyOutcome{std::move(re.configuration), control::InitialGuess{re.solve.u, re.solve.phi, re.solve.mu}, st.rms_u};
        } catch (const std::exception& e) {
            st.note = e.what();
            st.seconds = since(t0);
            steps.push_back(st);
            if (on_step) on_step(st);
            if (k > 1) {
                fraction = 0;
                continue;
            }
            break;
        }
    }
    return cur;
}

BudgetResult solve_cone_budget(const BudgetCallbacks& callbacks, control::LinearSolverBackend& backend,
                               const ConeSolveOptions& solve_options, const BudgetOptions& options) {
    if (!callbacks.make_problem) throw std::invalid_argument("cone budget: no problem factory");
    if (options.kind == BudgetOptions::Kind::max_rms_u && !(options.max_rms_u > 0 && std::isfinite(options.max_rms_u)))
        throw std::invalid_argument("cone budget: the RMS bound must be positive and finite");
    if (options.kind == BudgetOptions::Kind::max_cones && options.max_cones < 0)
        throw std::invalid_argument("cone budget: the cone count must be non-negative");
    if (!(options.lambda_start > 0) || !(options.lambda_factor > 1))
        throw std::invalid_argument("cone budget: need λ_start > 0 and a λ factor > 1");
    return Search(callbacks, backend, solve_options, options).run();
}

}  // namespace madcones::problems
