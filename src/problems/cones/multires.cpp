#include "problems/cones/multires.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include "control/semismooth_newton.hpp"
#include "problems/cones/variant_factory.hpp"

namespace madcones::problems {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// What one level runs.
struct LevelWork {
    std::vector<double> gammas;
    bool stage2 = false;
    bool empty() const { return gammas.empty() && !stage2; }
};

std::vector<LevelWork> plan(const MultiresOptions& m, const control::SolverOptions& solver, int L) {
    const std::vector<double>& G = solver.gammas;
    const int N = static_cast<int>(G.size());
    int k = 0;  // the finest level's first γ
    while (k < N && G[k] > m.handoff_gamma) ++k;
    std::vector<LevelWork> work(L);
    auto range = [&](int a, int b) { return std::vector<double>(G.begin() + a, G.begin() + std::max(a, b)); };
    work[L - 1].gammas = range(k, N);
    work[L - 1].stage2 = solver.stage2;
    if (m.schedule == MultiresOptions::Schedule::tail) {
        for (int l = 0; l + 1 < L; ++l) {
            work[l].gammas = range(l == 0 ? 0 : k, N);
            work[l].stage2 = m.coarse_stage2;
        }
    } else {
        // The coarser levels share [0, end) as equally as possible, the coarsest taking any
        // extra; with overlap, end includes the finest level's first γ.
        const int end = m.overlap ? std::min(k + 1, N) : k, C = L - 1;
        int next = 0;
        for (int l = 0; l < C; ++l) {
            const int size = end / C + (l < end % C ? 1 : 0);
            const int first = m.overlap && next > 0 ? next - 1 : next;
            work[l].gammas = range(first, next + size);
            next += size;
        }
    }
    // A coarse level with nothing to run (e.g. no schedule at all) would only pass zero on.
    for (int l = 0; l + 1 < L; ++l)
        if (work[l].empty()) work[l].stage2 = true;
    return work;
}

// Per-vertex vectors of a solution (zero where a vertex carries no unknown).
struct VertexState {
    fem::Vector phi, mu;
};

// φ in the exact-conditions form the engine expects of a warm start: a Stage I iterate at γ
// has φ ∈ ∂R(μ) + γμ, so φ − γμ ∈ ∂R(μ) (control::solve adds γ_new μ back; then
// μ = prox_{R/γ_new}(φ/γ_new) is unchanged).
// With recompute_mu, φ as it is (μ is then recomputed from it at the next γ).
VertexState to_vertices(const ConeProblem& p, const control::SolveResult& r, double last_gamma) {
    const int n = p.geometry().mesh().num_vertices();
    VertexState s{fem::Vector::Zero(n), fem::Vector::Zero(n)};
    for (int k = 0; k < p.num_sites(); ++k) {
        s.phi[p.site_vertex(k)] = r.phi[k] - last_gamma * r.mu[k];
        s.mu[p.site_vertex(k)] = r.mu[k];
    }
    return s;
}

VertexState prolong(const VertexState& coarse, const MeshLevel& level) {
    VertexState fine;
    fine.phi = level.prolongation * coarse.phi;
    fine.mu = fem::Vector::Zero(fine.phi.size());
    for (int v = 0; v < static_cast<int>(level.nearest_finer.size()); ++v) fine.mu[level.nearest_finer[v]] += coarse.mu[v];
    return fine;
}

control::InitialGuess to_guess(const ConeProblem& p, const VertexState& s, bool with_mu) {
    control::InitialGuess g;
    g.phi.resize(p.num_sites());
    g.mu = fem::Vector::Zero(p.num_sites());
    for (int k = 0; k < p.num_sites(); ++k) {
        g.phi[k] = s.phi[p.site_vertex(k)];
        if (with_mu) g.mu[k] = s.mu[p.site_vertex(k)];
    }
    return g;
}

}  // namespace

int MultiresReport::total_linear_solves() const {
    int n = 0;
    for (const auto& l : levels) n += l.linear_solves;
    return n;
}

std::string MultiresReport::summary() const {
    std::string s;
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "multires    %zu level(s) (asked %d), path %s, hierarchy %.3f s, total %.3f s, %d linear solves\n",
                  levels.size(), levels_requested, path.c_str(), hierarchy_seconds, total_seconds, total_linear_solves());
    s += buf;
    for (size_t l = 0; l < levels.size(); ++l) {
        const auto& r = levels[l];
        std::snprintf(buf, sizeof buf, "  level %zu %8d vertices %4d solves %8.3f s", l, r.vertices, r.linear_solves,
                      r.solve_seconds);
        s += buf;
        for (const auto& ph : r.phases) {
            std::string g;
            if (!ph.gammas.empty()) {
                std::snprintf(buf, sizeof buf, ph.gammas.size() > 1 ? "γ %.1e…%.1e" : "γ %.1e", ph.gammas.front(),
                              ph.gammas.back());
                g = buf;
            }
            if (ph.stage2) g += g.empty() ? "II" : " + II";
            std::snprintf(buf, sizeof buf, " | %s %s: %d%s", ph.name.c_str(), g.c_str(), ph.linear_solves,
                          ph.converged ? "" : " ✗");
            s += buf;
        }
        std::snprintf(buf, sizeof buf, " | objective %.10g\n", r.objective);
        s += buf;
    }
    for (const auto& n : notes) s += "  note: " + n + "\n";
    return s;
}

ConeSettings coarsen_settings(const ConeSettings& finer, const MeshLevel& coarse) {
    ConeSettings s = finer;
    const auto& near = coarse.nearest_finer;
    const int n = static_cast<int>(near.size());
    auto pick = [&](const fem::Vector& w) {
        if (!w.size()) return w;
        fem::Vector out(n);
        for (int v = 0; v < n; ++v) out[v] = w[near[v]];
        return out;
    };
    s.distortion_weight = pick(finer.distortion_weight);
    s.cone_weight = pick(finer.cone_weight);
    auto pick_mask = [&](const std::vector<char>& m) {
        std::vector<char> out;
        if (!m.empty()) {
            out.assign(n, 0);
            for (int v = 0; v < n; ++v) out[v] = m[near[v]];
        }
        return out;
    };
    s.no_cone = pick_mask(finer.no_cone);
    s.no_distortion = pick_mask(finer.no_distortion);
    s.free_cones.clear();
    for (int v : finer.free_cones) {
        const int c = coarse.nearest_coarser_of_finer[v];
        if (std::find(s.free_cones.begin(), s.free_cones.end(), c) == s.free_cones.end()) s.free_cones.push_back(c);
    }
    return s;
}

namespace {

// The solves of one multires run: problems per level, the report, and the transfers.
class Multires {
public:
    Multires(const ConeProblem& fine, control::LinearSolverBackend& backend, const ConeSolveOptions& options,
             const MultiresOptions& m, const MeshHierarchy& h, std::vector<std::unique_ptr<ConeProblem>> coarse,
             MultiresReport& rep)
        : fine_(fine), backend_(backend), options_(options), m_(m), h_(h), coarse_(std::move(coarse)), rep_(rep),
          L_(h.num_levels()), work_(plan(m, options.solver, L_)), safe_(L_) {
        const std::vector<double>& G = options.solver.gammas;
        late_first_ = 0;
        while (late_first_ < static_cast<int>(G.size()) && G[late_first_] > m.late_handoff_gamma) ++late_first_;
    }

    const ConeProblem& problem(int l) const { return l == L_ - 1 ? fine_ : *coarse_[l]; }
    // The late solves on the input mesh (a failed attempt included), to be accounted to the
    // answer's SolveResult.
    const std::vector<control::SolveResult>& finest_attempts() const { return finest_attempts_; }
    double gamma_scale(int l) const {
        return m_.scale_gamma ? static_cast<double>(h_.levels[l]->mesh.num_vertices()) / h_.finest().mesh.num_vertices()
                              : 1.0;
    }

    // One control::solve on level l; `cap` > 0 limits Newton steps per γ and stage.
    control::SolveResult run(int l, const std::string& name, std::vector<double> gammas, bool stage2,
                             const control::InitialGuess& guess, int cap = 0) {
        control::SolverOptions so = options_.solver;
        for (double& g : gammas) g *= gamma_scale(l);
        so.gammas = gammas;
        so.stage2 = stage2;
        if (cap > 0) so.max_iterations = cap;
        control::SolveResult r = control::solve(problem(l).control_problem(), backend_, so, guess);
        record(l, name, gammas, stage2, r);
        return r;
    }

    void record(int l, const std::string& name, const std::vector<double>& gammas, bool stage2,
                const control::SolveResult& r) {
        MultiresLevelReport& lr = rep_.levels[l];
        if (l == L_ - 1 && name == "late") finest_attempts_.push_back(r);
        lr.phases.push_back({name, gammas, stage2, r.linear_solves, r.seconds, r.converged});
        lr.linear_solves += r.linear_solves;
        lr.solve_seconds += r.seconds;
        lr.converged = r.converged;
        lr.objective = r.certificate.primal;
        lr.gap = r.certificate.gap;
    }

    // The safe path's state leaving level l (l < L − 1), on level l's vertices; computed on
    // first use, from the coarser levels' states.
    const VertexState& safe_state(int l) {
        if (!safe_[l]) {
            const bool keep = m_.transfer == MultiresOptions::Transfer::keep_mu;
            const control::InitialGuess guess =
                l == 0 ? control::InitialGuess{} : to_guess(problem(l), prolong(safe_state(l - 1), *h_.levels[l - 1]), keep);
            const control::SolveResult r = run(l, "safe", work_[l].gammas, work_[l].stage2, guess);
            if (!r.converged) rep_.notes.push_back("level " + std::to_string(l) + " did not converge (used as warm start)");
            const double last = !keep || work_[l].stage2 || work_[l].gammas.empty() ? 0.0
                                                                                       : work_[l].gammas.back() * gamma_scale(l);
            safe_[l] = to_vertices(problem(l), r, last);
            if (l == 0) coarsest_safe_ = r;
        }
        return *safe_[l];
    }

    // Adaptive path: the coarsest level's exact optimum, then the late hand-off level by level.
    // Returns the finest level's converged late solve, or nothing if some level failed.
    std::optional<control::SolveResult> late_path() {
        const std::vector<double>& G = options_.solver.gammas;
        safe_state(0);  // saved for the safe path, and the start of the coarsest's continuation
        const control::SolveResult& r0 = *coarsest_safe_;
        control::SolveResult exact = r0;
        if (!work_[0].stage2) {
            const int done = static_cast<int>(work_[0].gammas.size());
            const double g = work_[0].gammas.empty() ? 0.0 : work_[0].gammas.back() * gamma_scale(0);
            exact = run(0, "exact", std::vector<double>(G.begin() + done, G.end()), true,
                        control::InitialGuess{{}, r0.phi - g * r0.mu, r0.mu});
            if (!exact.converged) return std::nullopt;
        }
        VertexState state = to_vertices(problem(0), exact, 0.0);
        const std::vector<double> late(G.begin() + late_first_, G.end());
        for (int l = 1; l < L_; ++l) {
            const int cap = l == L_ - 1 ? m_.late_max_iterations_finest : m_.late_max_iterations;
            control::InitialGuess guess = to_guess(problem(l), prolong(state, *h_.levels[l - 1]), true);
            // First the first late γ alone (where a misplaced cone shows), then the rest.
            std::vector<double> rest = late;
            if (!late.empty()) {
                const control::SolveResult r1 = run(l, "late", {late.front()}, false, guess, cap);
                if (!r1.converged) return fail(l);
                guess = control::InitialGuess{{}, r1.phi - late.front() * gamma_scale(l) * r1.mu, r1.mu};
                rest.erase(rest.begin());
            }
            const control::SolveResult r2 = run(l, "late", rest, true, guess, cap);
            if (!r2.converged) return fail(l);
            if (l == L_ - 1) return r2;
            state = to_vertices(problem(l), r2, 0.0);
        }
        return std::nullopt;
    }

    std::optional<control::SolveResult> fail(int l) {
        rep_.notes.push_back("late hand-off failed on level " + std::to_string(l) + " (" +
                             std::to_string(h_.levels[l]->mesh.num_vertices()) + " vertices): safe path");
        return std::nullopt;
    }

    // Safe path on the finest level: solve_cones from the prolonged safe state.
    ConeSolveOptions safe_finest_options() {
        ConeSolveOptions fo = options_;
        fo.solver.gammas = work_[L_ - 1].gammas;
        fo.solver.stage2 = work_[L_ - 1].stage2;
        const bool keep = m_.transfer == MultiresOptions::Transfer::keep_mu;
        fo.initial = to_guess(fine_, prolong(safe_state(L_ - 2), *h_.levels[L_ - 2]), keep);
        return fo;
    }

private:
    const ConeProblem& fine_;
    control::LinearSolverBackend& backend_;
    const ConeSolveOptions& options_;
    const MultiresOptions& m_;
    const MeshHierarchy& h_;
    std::vector<std::unique_ptr<ConeProblem>> coarse_;
    MultiresReport& rep_;
    int L_;
    std::vector<LevelWork> work_;
    std::vector<std::optional<VertexState>> safe_;
    std::optional<control::SolveResult> coarsest_safe_;
    int late_first_ = 0;
    std::vector<control::SolveResult> finest_attempts_;
};

// The convex solves of several calls on one problem, as one SolveResult (the last one's
// iterate and certificate).
void prepend(control::SolveResult& into, const control::SolveResult& before) {
    into.linear_solves += before.linear_solves;
    into.seconds += before.seconds;
    into.solve_seconds += before.solve_seconds;
    into.history.insert(into.history.begin(), before.history.begin(), before.history.end());
}

}  // namespace

ConeResult solve_cones_multires(const ConeProblem& fine, control::LinearSolverBackend& backend,
                                const ConeSolveOptions& options, const MultiresOptions& multires,
                                MultiresReport* report) {
    const auto t0 = Clock::now();
    MultiresReport local;
    MultiresReport& rep = report ? *report : local;
    rep = MultiresReport{};
    rep.levels_requested = multires.hierarchy.levels;
    const int nf = fine.geometry().mesh().num_vertices();

    auto direct = [&](const std::string& why) {
        if (!why.empty()) rep.notes.push_back(why);
        rep.path = rep.path.empty() ? "direct" : rep.path + " → direct";
        rep.levels.resize(std::max<size_t>(rep.levels.size(), 1));
        MultiresLevelReport& lr = rep.levels.back();
        lr.vertices = nf;
        lr.triangles = fine.geometry().mesh().num_triangles();
        const auto ts = Clock::now();
        ConeResult result = solve_cones(fine, backend, options);
        lr.phases.push_back({"direct", options.solver.gammas, options.solver.stage2, result.solve.linear_solves,
                             result.solve.seconds, result.solve.converged});
        lr.linear_solves += result.solve.linear_solves;
        lr.solve_seconds += result.solve.seconds;
        lr.postprocess_seconds = seconds_since(ts) - result.solve.seconds;
        lr.converged = result.solve.converged;
        lr.objective = result.solve.certificate.primal;
        lr.gap = result.solve.certificate.gap;
        rep.total_seconds = seconds_since(t0);
        return result;
    };

    // The transfer maps engine indices through the vertex sites; controls that are not one per
    // site (the L¹ foil's face densities) get the direct solve.
    const control::ControlProblem& fcp = fine.control_problem();
    if (fine.num_sites() != fcp.size() || fcp.has_control_operator())
        return direct("variant " + fine.variant() + " has no per-vertex controls: solved directly");

    HierarchyOptions ho = multires.hierarchy;
    ho.locked_vertices = fine.settings().free_cones;  // keep prescribed cones on every level
    const MeshHierarchy h = build_mesh_hierarchy(fine.geometry().mesh(), ho);
    rep.hierarchy_seconds = h.seconds;
    rep.notes = h.notes;
    const int L = h.num_levels();
    rep.levels.resize(L);
    for (int l = 0; l < L; ++l) {
        rep.levels[l].vertices = h.levels[l]->mesh.num_vertices();
        rep.levels[l].triangles = h.levels[l]->mesh.num_triangles();
        rep.levels[l].mesh_seconds = h.levels[l]->seconds;
    }
    if (L == 1) return direct("");

    // The problem on every coarse level, with the settings carried down by nearest vertex.
    std::vector<std::unique_ptr<ConeProblem>> coarse(L - 1);
    ConeSettings s = fine.settings();
    for (int l = L - 2; l >= 0; --l) {
        s = coarsen_settings(s, *h.levels[l]);
        try {
            coarse[l] = make_cone_problem(fine.variant(), *h.levels[l]->geometry, s);
        } catch (const std::exception& e) {
            return direct("the problem cannot be posed on level " + std::to_string(l) + " (" + e.what() +
                          "): solved directly");
        }
    }

    Multires mr(fine, backend, options, multires, h, std::move(coarse), rep);
    ConeResult result;
    bool done = false;
    try {
        if (multires.strategy == MultiresOptions::Strategy::adaptive) {
            if (const auto late = mr.late_path()) {
                // Finish on the input mesh with solve_cones' Stage II (from the optimum: at most
                // a step) and post-processing; account the late solves to it.
                ConeSolveOptions fo = options;
                fo.solver.gammas.clear();
                fo.solver.stage2 = true;
                fo.initial = control::InitialGuess{late->u, late->phi, late->mu};
                const auto ts = Clock::now();
                result = solve_cones(fine, backend, fo);
                mr.record(L - 1, "final", {}, true, result.solve);
                rep.levels[L - 1].postprocess_seconds = seconds_since(ts) - result.solve.seconds;
                rep.path = "late";
                done = result.solve.converged;
            } else {
                rep.path = "late → safe";
            }
        } else {
            rep.path = "safe";
        }
        if (!done) {
            const ConeSolveOptions fo = mr.safe_finest_options();
            const auto ts = Clock::now();
            result = solve_cones(fine, backend, fo);
            mr.record(L - 1, "safe", fo.solver.gammas, fo.solver.stage2, result.solve);
            rep.levels[L - 1].postprocess_seconds = seconds_since(ts) - result.solve.seconds;
            done = result.solve.converged;
        }
        // Every convex solve on the input mesh counts for the answer (a failed attempt too).
        const auto& attempts = mr.finest_attempts();
        for (auto it = attempts.rbegin(); it != attempts.rend(); ++it) prepend(result.solve, *it);
    } catch (const std::exception& e) {
        rep.notes.push_back(std::string("multires failed: ") + e.what());
        done = false;
    }
    if (!done && multires.fallback) {
        rep.fell_back = true;
        return direct("the warm-started solve did not converge: solved directly instead");
    }
    rep.total_seconds = seconds_since(t0);
    return result;
}

ConeResult solve_cones_multires(const ConeProblem& fine, control::LinearSolverBackend& backend,
                                const ConeSolveOptions& options, int levels, MultiresReport* report) {
    MultiresOptions m;
    m.hierarchy.levels = levels;
    return solve_cones_multires(fine, backend, options, m, report);
}

ConeResult solve_cones_multires(const std::string& variant, const fem::SurfaceMesh& unit_mesh,
                                const ConeSettings& settings, control::LinearSolverBackend& backend,
                                const ConeSolveOptions& options, int levels, MultiresReport* report) {
    const fem::Topology top(unit_mesh.triangles, unit_mesh.num_vertices());
    const fem::MeshGeometry geo(unit_mesh, top);
    const auto problem = make_cone_problem(variant, geo, settings);
    return solve_cones_multires(*problem, backend, options, levels, report);
}

}  // namespace madcones::problems
