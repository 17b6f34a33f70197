#include "problems/cones/multires.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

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
    int n = direct_linear_solves;
    for (const auto& l : levels) n += l.linear_solves;
    return n;
}

std::string MultiresReport::summary() const {
    std::string s;
    char buf[256];
    std::snprintf(buf, sizeof buf, "multires    %zu level(s) (asked %d), hierarchy %.3f s, total %.3f s, %d linear solves\n",
                  levels.size(), levels_requested, hierarchy_seconds, total_seconds, total_linear_solves());
    s += buf;
    for (size_t l = 0; l < levels.size(); ++l) {
        const auto& r = levels[l];
        std::string g;
        if (!r.gammas.empty()) {
            std::snprintf(buf, sizeof buf, "γ %.1e…%.1e", r.gammas.front(), r.gammas.back());
            g = buf;
        }
        if (r.stage2) g += g.empty() ? "Stage II" : " + Stage II";
        std::snprintf(buf, sizeof buf,
                      "  level %zu   %7d vertices  %-26s %3d solves  %7.3f s solve  %6.3f s mesh  objective %.10g%s\n", l,
                      r.vertices, g.c_str(), r.linear_solves, r.solve_seconds, r.mesh_seconds, r.objective,
                      r.converged ? "" : "  (not converged)");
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
    if (!finer.no_cone.empty()) {
        s.no_cone.assign(n, 0);
        for (int v = 0; v < n; ++v) s.no_cone[v] = finer.no_cone[near[v]];
    }
    s.free_cones.clear();
    for (int v : finer.free_cones) {
        const int c = coarse.nearest_coarser_of_finer[v];
        if (std::find(s.free_cones.begin(), s.free_cones.end(), c) == s.free_cones.end()) s.free_cones.push_back(c);
    }
    return s;
}

ConeResult solve_cones_multires(const ConeProblem& fine, control::LinearSolverBackend& backend,
                                const ConeSolveOptions& options, const MultiresOptions& multires,
                                MultiresReport* report) {
    const auto t0 = Clock::now();
    MultiresReport local;
    MultiresReport& rep = report ? *report : local;
    rep = MultiresReport{};
    rep.levels_requested = multires.hierarchy.levels;

    // The transfer maps engine indices through the vertex sites; controls that are not one per
    // site (the L¹ foil's face densities) get the direct solve.
    const control::ControlProblem& fcp = fine.control_problem();
    if (fine.num_sites() != fcp.size() || fcp.has_control_operator()) {
        rep.notes.push_back("variant " + fine.variant() + " has no per-vertex controls: solved directly");
        ConeResult result = solve_cones(fine, backend, options);
        MultiresLevelReport lr;
        lr.vertices = fine.geometry().mesh().num_vertices();
        lr.triangles = fine.geometry().mesh().num_triangles();
        lr.gammas = options.solver.gammas;
        lr.stage2 = options.solver.stage2;
        lr.linear_solves = result.solve.linear_solves;
        lr.solve_seconds = result.solve.seconds;
        lr.converged = result.solve.converged;
        lr.objective = result.solve.certificate.primal;
        lr.gap = result.solve.certificate.gap;
        rep.levels.push_back(lr);
        rep.total_seconds = seconds_since(t0);
        return result;
    }

    HierarchyOptions ho = multires.hierarchy;
    ho.locked_vertices = fine.settings().free_cones;  // keep prescribed cones on every level
    const MeshHierarchy h = build_mesh_hierarchy(fine.geometry().mesh(), ho);
    rep.hierarchy_seconds = h.seconds;
    rep.notes = h.notes;
    const int L = h.num_levels();
    const std::vector<LevelWork> work = plan(multires, options.solver, L);

    // Settings per level, finest first.
    std::vector<ConeSettings> settings(L);
    settings[L - 1] = fine.settings();
    for (int l = L - 2; l >= 0; --l) settings[l] = coarsen_settings(settings[l + 1], *h.levels[l]);

    VertexState state;
    bool have_state = false;
    const bool keep_mu = multires.transfer == MultiresOptions::Transfer::keep_mu;
    const int n_finest = fine.geometry().mesh().num_vertices();
    for (int l = 0; l + 1 < L; ++l) {
        const MeshLevel& level = *h.levels[l];
        MultiresLevelReport lr;
        lr.vertices = level.mesh.num_vertices();
        lr.triangles = level.mesh.num_triangles();
        lr.gammas = work[l].gammas;
        lr.stage2 = work[l].stage2;
        lr.mesh_seconds = level.seconds;
        const auto tl = Clock::now();
        std::unique_ptr<ConeProblem> p;
        try {
            p = make_cone_problem(fine.variant(), *level.geometry, settings[l]);
        } catch (const std::exception& e) {
            rep.notes.push_back("level " + std::to_string(l) + " skipped: " + e.what());
        }
        if (p && !work[l].empty()) {
            try {
                control::SolverOptions so = options.solver;
                so.gammas = work[l].gammas;
                if (multires.scale_gamma)
                    for (double& g : so.gammas) g *= static_cast<double>(level.mesh.num_vertices()) / n_finest;
                so.stage2 = work[l].stage2;
                lr.gammas = so.gammas;
                const control::InitialGuess guess =
                    have_state ? to_guess(*p, state, keep_mu) : control::InitialGuess{};
                const auto ts = Clock::now();
                const control::SolveResult r = control::solve(p->control_problem(), backend, so, guess);
                lr.solve_seconds = seconds_since(ts);
                lr.linear_solves = r.linear_solves;
                lr.converged = r.converged;
                lr.objective = r.certificate.primal;
                lr.gap = r.certificate.gap;
                if (!r.converged) rep.notes.push_back("level " + std::to_string(l) + " did not converge (used as warm start)");
                const double last_gamma = !keep_mu || work[l].stage2 || work[l].gammas.empty() ? 0.0 : so.gammas.back();
                state = to_vertices(*p, r, last_gamma);
                have_state = true;
            } catch (const std::exception& e) {
                rep.notes.push_back("level " + std::to_string(l) + " failed (" + e.what() + "): not used");
            }
        }
        if (have_state) state = prolong(state, level);
        lr.transfer_seconds = seconds_since(tl) - lr.solve_seconds;
        rep.levels.push_back(lr);
    }

    // Finest level: the full post-processing of solve_cones from the warm start.
    MultiresLevelReport lr;
    lr.vertices = fine.geometry().mesh().num_vertices();
    lr.triangles = fine.geometry().mesh().num_triangles();
    lr.gammas = work[L - 1].gammas;
    lr.stage2 = work[L - 1].stage2;
    ConeSolveOptions fo = options;
    if (L > 1 && !have_state) rep.notes.push_back("no coarse level could be solved: direct solve");
    if (L > 1 && have_state) {
        fo.solver.gammas = work[L - 1].gammas;
        fo.solver.stage2 = work[L - 1].stage2;
        fo.initial = to_guess(fine, state, keep_mu);
    }
    const auto ts = Clock::now();
    ConeResult result = solve_cones(fine, backend, fo);
    lr.solve_seconds = result.solve.seconds;
    lr.postprocess_seconds = seconds_since(ts) - result.solve.seconds;
    lr.linear_solves = result.solve.linear_solves;
    lr.converged = result.solve.converged;
    lr.objective = result.solve.certificate.primal;
    lr.gap = result.solve.certificate.gap;
    rep.levels.push_back(lr);
    if (!result.solve.converged && multires.fallback && have_state) {
        rep.notes.push_back("the warm-started finest solve did not converge: solved directly instead");
        rep.fell_back = true;
        result = solve_cones(fine, backend, options);
        rep.direct_linear_solves = result.solve.linear_solves;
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
