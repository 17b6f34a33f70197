#pragma once
// Cone budgets: the user states a budget instead of a λ.
//   max_rms_u: the fewest final cones whose RMS log scale factor (rms_log_scale.hpp) is ≤ R;
//   max_cones: the lowest final RMS u with at most N final cones.
// "Final" is what solve_cones delivers: merged clusters with angles re-optimised on their
// support. The search (doc/cone-budgets.md):
//   1. a λ-continuation path from lambda_start downwards by lambda_factor (fewer cones at large
//      λ), each convex solve warm-started from the previous optimum with a shortened γ schedule
//      (cold solve if that fails), every candidate certified (its duality gap is recorded);
//   2. bisection in log λ between the two path candidates that bracket the budget;
//   3. greedy removal, re-optimising after each step, from up to four starts (and step 4's):
//      (a) a candidate's final cones (max_rms_u: the best candidate within the bound; max_cones: the
//      one with the fewest cones above N); (b) the raw, unmerged support of the largest-λ
//      "rich" candidate (raw optimum within the bound; max_cones: ≥ rich_factor·N raw cones);
//      (c) max_cones only: a raw support two path steps further down ("deep": both signs of
//      cones on closed surfaces); (e) with the exact model, the sparsest candidate's final cones
//      grown by the best cone at a time until they meet the budget ("forward"). Each step
//      removes the cone whose removal raises the energy
//      least, exactly (removal_model.hpp; smallest |angle| where the model does not apply).
//      max_rms_u removes while the bound holds, so no single cone of the result can be removed
//      (re-optimised) without breaking it (with the exact model and unit distortion weights;
//      otherwise this holds for the cone greedy tried last); max_cones removes down to N. With
//      the exact model, exchange moves (RemovalModel::exchange_pass) move cones to better sites:
//      a removal that breaks the bound is kept if moves repair it, and the result is moved to
//      a local energy minimum at its count (exchange_passes). A greedy result wins
//      only if it beats every candidate (fewer cones; or lower RMS u with ≤ N cones).
//   4. (between 2 and 3, reweight_rounds > 0) an iteratively reweighted measure norm
//      (reweighting.hpp) from the greedy's raw start (max_rms_u without one: the best candidate
//      within the bound): a few rounds at its λ (halved after a round that went too far), each
//      a certified convex solve with cone weights from the previous μ; every round is a
//      candidate ("reweighted") and its supports more greedy starts. The other starts are
//      chosen among the unweighted candidates as before, so the answer is never worse than
//      without.
// For max_cones the quantity compared is the RMS u; with unit distortion weights it is
// √(2·energy), so this is also the lowest energy.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "problems/cones/cone_solver.hpp"
#include "problems/cones/removal_model.hpp"

namespace madcones::problems {

// Exchange moves of the exact greedy (RemovalModel::exchange_pass: each cone in turn moved to
// the site where it lowers the energy most, among the screened sites). passes = 0: cones keep
// the candidates' positions.
struct ExchangeOptions {
    int passes = 3;
    SiteScreening sites;  // peaks = 0 (top 4 only): armadillo 39 cones instead of 36
};

struct BudgetOptions {
    enum class Kind { max_rms_u, max_cones };
    Kind kind = Kind::max_rms_u;
    double max_rms_u = 0.2;
    int max_cones = 8;
    // Closed surfaces sit on a plateau for λ ≳ 0.1 (same-sign cones only, nothing changes):
    // starting below it saves solves; --cones walks upwards if the start has too many cones.
    double lambda_start = 0.0625;
    double lambda_factor = 4.0;  // path step: λ_{k+1} = λ_k / factor
    double lambda_min = 1e-6;    // the path gives up below this
    int max_path = 30;           // candidates on the path proper (bisection and greedy extra)
    int bisection_steps = 3;
    bool warm_start = true;
    // γ schedule of a warm-started solve; the cold solve uses ConeSolveOptions::solver.gammas.
    std::vector<double> warm_gammas = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
    bool greedy = true;
    // Greedy removes this fraction of the cones per step (at least one) until a step breaks
    // the rule, then one at a time; 0: one at a time throughout.
    double batch_fraction = 0.1;
    // Greedy picks the removal that raises the energy least, exactly, in a dense model
    // (removal_model.hpp) where it applies; false (or not applicable): the smallest |angle|.
    bool exact_removal = true;
    // With the exact model: exchange moves (ExchangeOptions) when a removal breaks the rule
    // (keep the removal if the moves repair it) and at the greedy's end.
    ExchangeOptions exchange;
    // With the exact model: a forward start too (the sparsest candidate's final cones grown by
    // the best cone at a time until they meet the budget, then thinned as the others).
    bool forward = true;
    // The raw-support greedy start is the largest-λ candidate that is "rich": max_cones at
    // least rich_factor·N raw cones, max_rms_u a raw optimum with RMS u ≤ rich_rms_factor·R.
    // Richer supports give the greedy more sites to choose from (doc/cone-budgets.md).
    double rich_factor = 8.0;
    double rich_rms_factor = 1.0;
    // Iteratively reweighted measure norm (reweighting.hpp): rounds from the raw greedy start
    // (0: off), and ε relative to the previous optimum's mean raw cone angle.
    int reweight_rounds = 3;
    double reweight_epsilon = 0.1;
    // After a round that went too far (max_rms_u: misses the bound; max_cones: ≤ N raw cones),
    // the next one uses λ / √lambda_factor (same weights) instead of reweighting from it.
    bool reweight_adapt_lambda = true;
};

struct BudgetCandidate {
    std::string origin;  // "path", "bisection", "deep", "reweighted"
    int reweight_round = 0;     // reweighted: 1, 2, … (0 otherwise)
    int reweighted_from = -1;   // reweighted: the candidate whose μ gave the weights
    double reweight_epsilon = 0;  // reweighted: ε of its weights (radians)
    double lambda = 0;
    int raw_cones = 0, final_cones = 0;
    double energy = 0;       // final configuration, ½uᵀM_E u
    double rms_u = 0;        // final configuration
    double raw_rms_u = 0;    // the convex optimum's own u (λ-shrunk angles, unmerged)
    double absolute_angle = 0;  // final configuration, Σ|φ|
    double objective = 0, duality_gap = 0, relative_gap = 0;
    bool converged = false, warm = false;
    int linear_solves = 0;
    // Factorisations this candidate paid (its solves, warm and cold; −1 if a solver could not
    // say). With pdap the search shares one factorisation: the first candidate reports it.
    int factorizations = 0;
    double seconds = 0;
    bool usable = true;  // no final cone of angle defect ≥ 2π (else never within the budget)
    bool meets = false;  // within the budget
};

struct GreedyStep {
    int start_candidate = -1;  // index into BudgetResult::path
    bool start_raw = false;    // started from that candidate's raw support (else its final cones)
    int removed = 1;           // cones removed in this step (0: the start itself)
    int removed_vertex = -1;   // the weakest of them
    double removed_angle = 0;
    int cones = 0;  // after the removal
    double energy = 0, rms_u = 0, absolute_angle = 0;
    bool accepted = false;  // kept (within the rule) or the step that ended the greedy run
    double seconds = 0;
    std::string note;  // why a step failed, if it did
};

struct BudgetResult {
    BudgetOptions::Kind kind = BudgetOptions::Kind::max_rms_u;
    double bound = 0;  // R or N
    std::vector<BudgetCandidate> path;
    std::vector<GreedyStep> greedy;
    int winner = -1;             // candidate index: the one that won, or greedy's start
    bool winner_greedy = false;  // the final configuration came from greedy removal
    bool winner_raw_start = false;  // ... started from the winner candidate's raw support
    bool met = false;            // the budget holds for the final configuration
    std::string reason;          // one sentence: why this configuration
    ConeResult result;           // the winner's solve; final_configuration() is the budget's answer
    std::unique_ptr<ConeProblem> problem;  // the winner's problem (λ of the winner)
    double final_rms_u = 0;
    double seconds = 0;
};

// `make_problem(λ)` poses the variant with all other settings fixed. `solve_options` carries the
// cold solver schedule, cone tolerance and monitor; `cold_solve` (optional) replaces solve_cones
// for cold solves (e.g. multires). `progress` sees each candidate and greedy step as it is done.
struct BudgetCallbacks {
    std::function<std::unique_ptr<ConeProblem>(double lambda)> make_problem;
    // The same with the cone weights w_R multiplied by `factor` (per vertex) for the reweighted
    // rounds; optional: by default make_cone_problem(variant, geometry, reweighted_settings(...))
    // of the first candidate's problem, which is right unless make_problem sets more than ConeSettings.
    std::function<std::unique_ptr<ConeProblem>(double lambda, const fem::Vector& factor)> make_weighted_problem;
    std::function<ConeResult(const ConeProblem&, const ConeSolveOptions&)> cold_solve;
    std::function<void(const BudgetCandidate&)> on_candidate;
    std::function<void(const GreedyStep&)> on_greedy;
};

BudgetResult solve_cone_budget(const BudgetCallbacks& callbacks, control::LinearSolverBackend& backend,
                               const ConeSolveOptions& solve_options, const BudgetOptions& options);

// Weakest-cone removal from `start` (a configuration on `problem` with its engine state),
// re-optimising after each removal, while `keep(after)` holds (checked after each removal)
// or until at most `target` cones remain. Removes ⌊batch_fraction·n⌋ (≥ 1) weakest cones per
// step until a step fails `keep`, then retries one at a time from the last accepted set; the
// run ends at the first single removal that fails. Steps are appended to `steps`; returns the last
// accepted configuration (start if none) and its state.
struct GreedyOutcome {
    ConeConfiguration configuration;
    control::InitialGuess state;
    double rms_u = 0;
};
// The same with the exact cheapest removal of removal_model.hpp, checked by the engine where
// the model says stop and once at the end; nullopt if the model cannot be built or the
// engine's final configuration breaks `keep`. With exchange.passes > 0 a removal that breaks
// `keep` is kept if up to that many passes of exchange moves repair it, and the result is
// polished by such passes at its final count. A start that breaks `keep` or has fewer than
// `target` cones is first grown by the best cone at a time (RemovalModel::add_cone), to at
// most `grow_limit` cones (nullopt if that does not reach the rule; 0: never grown).
std::optional<GreedyOutcome> model_greedy(const ConeProblem& problem, control::LinearSolverBackend& backend,
                                          const std::vector<int>& start, const control::InitialGuess& start_state,
                                          const control::SolverOptions& solver, int start_candidate,
                                          const std::function<bool(int, double)>& keep, int target, int grow_limit,
                                          const ExchangeOptions& exchange, std::vector<GreedyStep>& steps,
                                          const std::function<void(const GreedyStep&)>& on_step, bool start_raw,
                                          control::ActivePointSession* session = nullptr,
                                          control::ActivePointSession* model_session = nullptr);

// `session` (both functions): re-optimise on supports by the active-point method on its
// factorisation (reoptimize_on_support) instead of SSN with `backend`. `model_session`: the
// session the removal model works on (`session` if null; a model-owned one if both are null),
// so that an SSN search, too, pays A's factorisation and each atom's solves once.
GreedyOutcome greedy_removal(const ConeProblem& problem, control::LinearSolverBackend& backend,
                             const ConeConfiguration& start, const control::InitialGuess& start_state,
                             const control::SolverOptions& solver, int start_candidate,
                             const std::function<bool(int cones, double rms_u)>& keep, int target,
                             double batch_fraction, std::vector<GreedyStep>& steps, const std::function<void(const GreedyStep&)>& on_step,
                             bool start_raw = false, control::ActivePointSession* session = nullptr);

}  // namespace madcones::problems
