#include "apps/madcones/run.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <numbers>

#include "apps/madcones/json_writer.hpp"
#include "apps/madcones/progress.hpp"
#include "apps/madcones/result_files.hpp"
#include "control/backend_factory.hpp"
#include "io/output_set.hpp"
#include "io/read_mesh.hpp"
#include "io/vertex_data.hpp"
#include "io/vertex_numbering.hpp"
#include "problems/cones/cone_budget.hpp"
#include "problems/cones/cone_solver.hpp"
#include "problems/cones/feature_size.hpp"
#include "problems/cones/multires.hpp"
#include "problems/cones/rms_log_scale.hpp"
#include "problems/cones/variant_factory.hpp"

namespace madcones::app {

namespace {

// "1 cone", "8 cones"; "1 vertex", "2 vertices".
std::string plural(size_t n, const char* noun, const char* nouns = nullptr) {
    return std::to_string(n) + " " + (n == 1 ? noun : nouns ? nouns : std::string(noun) + "s");
}

// Per-vertex files and vertex indices refer to the mesh file (io::VertexNumbering).
problems::ConeSettings settings_from(const RunOptions& o, const fem::MeshGeometry& g, const io::VertexNumbering& numbering) {
    const int n = numbering.file_vertices();
    problems::ConeSettings s;
    s.lambda = o.lambda;
    if (o.feature_size_weights) {
        const auto w = problems::feature_size_weights(g, o.feature_size_epsilon);
        s.distortion_weight = w.distortion;
        s.cone_weight = w.cone;
    }
    if (!o.cone_weight_file.empty()) s.cone_weight = numbering.pull_back(io::read_vertex_values(o.cone_weight_file, n));
    if (!o.distortion_weight_file.empty())
        s.distortion_weight = numbering.pull_back(io::read_vertex_values(o.distortion_weight_file, n));
    if (!o.no_cone_file.empty()) s.no_cone = numbering.pull_back(io::read_vertex_mask(o.no_cone_file, n));
    if (!o.no_distortion_file.empty()) s.no_distortion = numbering.pull_back(io::read_vertex_mask(o.no_distortion_file, n));
    for (int v : o.free_cones) s.free_cones.push_back(numbering.from_file(v, "--free-cones"));
    if (!o.free_cones_file.empty())
        for (int v : io::read_vertex_indices(o.free_cones_file, n, numbering.base()))
            s.free_cones.push_back(numbering.from_file(v + numbering.base(), o.free_cones_file));
    if (o.angle_lower) s.angle_lower = *o.angle_lower;
    if (o.angle_upper) s.angle_upper = *o.angle_upper;
    s.allow_cones = o.allow_cones;
    s.boundary_lambda = o.boundary_lambda;
    return s;
}

void print_summary(std::FILE* out, const RunOptions& o, const fem::SurfaceMesh& mesh, const fem::Topology& top,
                   const problems::ConeResult& r, double seconds) {
    const auto& c = r.solve.certificate;
    const double pi = std::numbers::pi;
    std::fprintf(out, "madcones: %s\n", o.input.c_str());
    std::fprintf(out, "  mesh        %s, %s, χ = %d, genus %d, %s\n", plural(mesh.num_vertices(), "vertex", "vertices").c_str(),
                 plural(mesh.num_triangles(), "triangle").c_str(), top.euler_characteristic(), top.genus(),
                 plural(top.boundary_loops().size(), "boundary loop").c_str());
    std::fprintf(out, "  problem     variant %s, λ = %g (unit-area mesh), backend %s\n", r.variant.c_str(), r.lambda,
                r.solve.backend.c_str());
    std::fprintf(out, "  solve       %s in %d linear solves, %.3f s (%.3f s in the linear solver)\n",
                r.solve.converged ? "converged" : "NOT CONVERGED", r.solve.linear_solves, r.solve.seconds,
                r.solve.solve_seconds);
    std::fprintf(out, "  optimality  objective %.10g, duality gap %.2e (relative %.1e), KKT residual %.1e\n", c.primal, c.gap,
                c.relative_gap(), c.kkt_residual());
    auto angles = [pi](const problems::ConeConfiguration& k) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "angle sum %.5gπ, Σ|angle| %.5gπ", k.signed_angle / pi, k.absolute_angle / pi);
        return std::string(buf);
    };
    std::fprintf(out, "  optimum     %s, %s, energy %.10g\n", plural(r.raw.cones.size(), "cone").c_str(), angles(r.raw).c_str(),
                r.raw.energy);
    const auto clusters = problems::count_clusters(r.clusters);
    std::fprintf(out, "  merged      %s (%d of %s merged), %s, energy %.10g\n", plural(r.merged.cones.size(), "cone").c_str(),
                clusters.merged, plural(clusters.several, "cluster").c_str(), angles(r.merged).c_str(), r.merged.energy);
    if (r.reoptimized)
        std::fprintf(out, "  final       %s re-optimised on the merged support, %s, energy %.10g\n",
                    plural(r.reoptimized->cones.size(), "cone").c_str(), angles(*r.reoptimized).c_str(), r.reoptimized->energy);
    else
        std::fprintf(out, "  final       the merged cones (re-optimisation: %s)\n", r.reoptimization_note.c_str());
    std::fprintf(out, "  time        %.3f s in all\n", seconds);
}

// --cones 0 on a closed surface with χ ≠ 0: Gauss–Bonnet needs cones totalling 2πχ, so the
// budget cannot be met; say so before solving rather than after (exit 4).
void check_cone_count(const RunOptions& o, const fem::Topology& top) {
    const int chi = top.euler_characteristic();
    const bool closed_variant = o.variant == "closed" || (o.variant == "auto" && top.is_closed());
    if (o.max_cones && *o.max_cones == 0 && closed_variant && chi != 0 && o.free_cones.empty() && o.free_cones_file.empty())
        throw UsageError("--cones 0: on a closed surface the cone angles must total 2πχ = " + std::to_string(2 * chi) +
                         "π (Gauss–Bonnet; χ = " + std::to_string(chi) + "), so at least one cone is needed");
}

// A final cone of angle defect ≥ 2π has no positive cone angle: no flattening realises it.
// Merging never creates one (cone_merging.hpp); the convex optimum itself may (a sphere
// with one free cone puts all of 4π there), so say so rather than hand it on silently.
void warn_unusable_cones(const problems::ConeResult& r, const io::VertexNumbering& numbering) {
    const double pi = std::numbers::pi;
    for (const auto& c : problems::unusable_cones(r.final_configuration().cones))
        std::fprintf(stderr,
                     "madcones: warning: final cone at vertex %d has angle defect %.5gπ ≥ 2π (cone angle %.5gπ ≤ 0), which no "
                     "flattening realises; bound it with --angle-bounds LO,HI (HI < 2π)\n",
                     numbering.to_file(c.vertex), c.angle / pi, 2 - c.angle / pi);
}

void print_budget_summary(std::FILE* out, const problems::BudgetResult& b) {
    const bool rms = b.kind == problems::BudgetOptions::Kind::max_rms_u;
    char what[64];
    if (rms)
        std::snprintf(what, sizeof what, "RMS u ≤ %g", b.bound);
    else
        std::snprintf(what, sizeof what, "at most %d cones", static_cast<int>(b.bound));
    std::fprintf(out, "  budget      %s: %zu final cones, RMS u %.4f — %s\n", what, b.result.final_configuration().cones.size(),
                b.final_rms_u, b.met ? "met" : "NOT MET");
    int warm = 0;
    double worst_gap = 0;
    for (const auto& c : b.path) {
        warm += c.warm;
        worst_gap = std::max(worst_gap, std::abs(c.relative_gap));
    }
    std::fprintf(out, "  search      %zu candidates (%d warm-started), %zu greedy steps, worst relative duality gap %.1e, %.3f s\n",
                b.path.size(), warm, b.greedy.size(), worst_gap, b.seconds);
    std::fprintf(out, "  winner      %s\n", b.reason.c_str());
}

void print_candidate(const problems::BudgetCandidate& c) {
    std::fprintf(stderr, "  budget  %-9s λ %9.3e  raw %5d  final %4d  RMS u %8.4f  gap %8.1e  %s  %7.3f s%s\n",
                 c.origin.c_str(), c.lambda, c.raw_cones, c.final_cones, c.rms_u, c.duality_gap,
                 c.warm ? "warm" : "cold", c.seconds, c.converged ? (c.meets ? "  within budget" : "") : "  NOT CONVERGED");
}

void print_greedy(const problems::GreedyStep& g) {
    // The removal model's own steps can number thousands (all in /budget/greedy); show the engine's.
    if (g.note == "model") return;
    std::fprintf(stderr, "  greedy  from %3d%s  remove %4d (weakest %+.4f)  cones %4d  RMS u %8.4f  %s  %7.3f s%s%s\n",
                 g.start_candidate, g.start_raw ? " raw  " : " final", g.removed, g.removed_angle, g.cones, g.rms_u,
                 g.accepted ? "kept    " : "rejected", g.seconds, g.note.empty() ? "" : "  ", g.note.c_str());
}

std::string json_budget(const problems::BudgetResult& b) {
    std::string list = "[";
    for (size_t k = 0; k < b.path.size(); ++k) {
        const auto& c = b.path[k];
        JsonObject j;
        j.add("origin", c.origin)
            .add("reweight_round", c.reweight_round)
            .add("reweighted_from", c.reweighted_from)
            .add("lambda", c.lambda)
            .add("raw_cones", c.raw_cones)
            .add("final_cones", c.final_cones)
            .add("energy", c.energy)
            .add("rms_u", c.rms_u)
            .add("abs_angle_sum_over_pi", c.absolute_angle / std::numbers::pi)
            .add("duality_gap", c.duality_gap)
            .add("relative_duality_gap", c.relative_gap)
            .add("converged", c.converged)
            .add("warm_start", c.warm)
            .add("linear_solves", c.linear_solves)
            .add("seconds", c.seconds)
            .add("meets_budget", c.meets);
        list += (k ? ", " : "") + j.str();
    }
    return list + "]";
}

std::string json_summary(const fem::SurfaceMesh& mesh, const problems::ConeProblem& problem, const problems::ConeResult& r,
                         double seconds, const std::vector<std::filesystem::path>& files,
                         const problems::BudgetResult* budget, const io::VertexNumbering& numbering) {
    const auto& c = r.solve.certificate;
    const double pi = std::numbers::pi;
    const auto& fin = r.final_configuration();
    const auto clusters = problems::count_clusters(r.clusters);
    std::string cones = "[";
    for (size_t k = 0; k < fin.cones.size(); ++k) {
        JsonObject c;
        c.add("vertex", numbering.to_file(fin.cones[k].vertex)).add("angle", fin.cones[k].angle);
        cones += (k ? ", " : "") + c.str();
    }
    JsonObject j;
    j.add("vertices", mesh.num_vertices())
        .add("faces", mesh.num_triangles())
        .add("variant", r.variant)
        .add("lambda", r.lambda)
        .add("objective", c.primal)
        .add("energy", r.raw.energy)
        .add("angle_sum_over_pi", r.raw.signed_angle / pi)
        .add("abs_angle_sum_over_pi", r.raw.absolute_angle / pi)
        .add("cones", static_cast<int>(r.raw.cones.size()))
        .add("duality_gap", c.gap)
        .add("relative_duality_gap", c.relative_gap())
        .add("kkt_residual", c.kkt_residual())
        .add("linear_solves", r.solve.linear_solves)
        .add("rejected_gammas", r.solve.rejected_gammas)
        .add("inexact_gammas", r.solve.inexact_gammas)
        .add("schedule_extensions", r.solve.schedule_extensions)
        .add("converged", r.solve.converged)
        .add("backend", r.solve.backend)
        .add("clusters", clusters.several)
        .add("clusters_merged", clusters.merged)
        .add("energy_merged", r.merged.energy)
        .add("cones_final", static_cast<int>(fin.cones.size()))
        .add("energy_final", fin.energy)
        .add("angle_sum_final_over_pi", fin.signed_angle / pi)
        .add("abs_angle_sum_final_over_pi", fin.absolute_angle / pi)
        .add("reoptimized", r.reoptimized.has_value())
        .add("rms_u_final", problems::rms_log_scale(problem, fin.fields))
        .add("solve_seconds", r.solve.seconds)
        .add("seconds", seconds);
    for (const auto& [name, v] : r.solve.backend_counters) j.add("backend_" + name, v);
    if (budget) {
        const auto& b = *budget;
        j.add("budget_kind", b.kind == problems::BudgetOptions::Kind::max_rms_u ? "max_rms_u" : "max_cones")
            .add("budget_bound", b.bound)
            .add("budget_met", b.met)
            .add("budget_winner", b.winner)
            .add("budget_winner_lambda", b.path[b.winner].lambda)
            .add("budget_winner_greedy", b.winner_greedy)
            .add("budget_final_cones", static_cast<int>(fin.cones.size()))
            .add("budget_rms_u", b.final_rms_u)
            .add("budget_candidates", static_cast<int>(b.path.size()))
            .add("budget_greedy_steps", static_cast<int>(b.greedy.size()))
            .add("budget_seconds", b.seconds)
            .add("budget_reason", b.reason)
            .raw("budget_path", json_budget(b));
    }
    j.add("index_base", numbering.base()).add("mesh_renumbered", numbering.renumbered()).raw("final_cones", cones + "]");
    std::string list = "[";
    for (size_t k = 0; k < files.size(); ++k) {
        if (k) list += ", ";
        list += JsonObject::quote(files[k].string());
    }
    j.raw("files", list + "]");
    return j.str();
}

}  // namespace

int run(const RunOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!o.output_prefix.empty()) {
        try {
            io::OutputSet::check_prefix(o.output_prefix);
        } catch (const std::invalid_argument& e) {
            throw UsageError(e.what());
        }
    }

    io::MeshReadReport report;
    fem::SurfaceMesh mesh = io::read_mesh(o.input, &report);
    for (const auto& w : report.warnings) std::cerr << "madcones: warning: " << w << "\n";
    const io::VertexNumbering numbering(report, o.one_based ? 1 : 0);
    const fem::SurfaceMesh original = mesh;
    const double scale = fem::normalize_to_unit_area(mesh);
    fem::Topology top(mesh.triangles, mesh.num_vertices());
    fem::MeshGeometry geo(mesh, top);

    check_cone_count(o, top);
    std::unique_ptr<problems::ConeProblem> problem;
    try {
        problem = problems::make_cone_problem(o.variant, geo, settings_from(o, geo, numbering));
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(o.input + ": " + e.what());  // the mesh does not suit the options
    }
    const std::string backend_name = control::resolve_backend(o.backend, problem->control_problem());
    auto backend = control::make_backend(backend_name);
    problems::ConeSolveOptions opt;
    opt.solver.gammas = o.stage2_only ? std::vector<double>{} : control::SolverOptions::geometric_schedule(o.steps);
    opt.solver.intermediate_tolerance = o.intermediate_tolerance;
    opt.cone_tolerance = o.cone_tolerance;
    opt.merge.radius = o.merge_radius;
    opt.merge.energy_tolerance = o.merge_energy_tolerance;
    opt.reoptimize = o.reoptimize;
    if (!o.quiet) {
        std::fprintf(stderr, "madcones: %s: %d vertices, variant %s, %s %g, backend %s\n", o.input.c_str(),
                     mesh.num_vertices(), problem->variant().c_str(),
                     o.max_rms_u || o.max_cones ? "cone budget, λ path from" : "λ =", o.lambda, backend_name.c_str());
        opt.solver.monitor = print_progress;
    }
    problems::MultiresReport multires_report;
    const bool budget_mode = o.max_rms_u || o.max_cones;
    problems::BudgetResult budget;
    problems::ConeResult direct;
    if (budget_mode) {
        // Per-candidate lines instead of per-Newton-step ones: a budget run makes dozens of solves.
        opt.solver.monitor = nullptr;
        const problems::ConeSettings base = settings_from(o, geo, numbering);
        problems::BudgetCallbacks cb;
        cb.make_problem = [&](double lambda) {
            problems::ConeSettings s = base;
            s.lambda = lambda;
            return problems::make_cone_problem(o.variant, geo, s);
        };
        // The reweighted rounds' problems: BudgetCallbacks' default (the first candidate's
        // variant and settings with the weights applied) is what this app would build.
        if (o.multires)
            cb.cold_solve = [&](const problems::ConeProblem& p, const problems::ConeSolveOptions& so) {
                return problems::solve_cones_multires(p, *backend, so, o.multires_levels);
            };
        if (!o.quiet) {
            cb.on_candidate = print_candidate;
            cb.on_greedy = print_greedy;
        }
        problems::BudgetOptions bo;
        bo.kind = o.max_rms_u ? problems::BudgetOptions::Kind::max_rms_u : problems::BudgetOptions::Kind::max_cones;
        if (o.max_rms_u) bo.max_rms_u = *o.max_rms_u;
        if (o.max_cones) bo.max_cones = *o.max_cones;
        bo.lambda_start = o.lambda;
        bo.batch_fraction = o.budget_batch;
        bo.lambda_factor = o.budget_lambda_factor;
        bo.warm_start = !o.budget_cold;
        bo.exact_removal = !o.budget_weakest;
        bo.rich_factor = o.budget_rich;
        bo.rich_rms_factor = o.budget_rich_rms;
        bo.reweight_rounds = o.budget_no_reweight ? 0 : o.budget_reweight_rounds;
        bo.reweight_epsilon = o.budget_reweight_epsilon;
        bo.exchange.passes = o.budget_exchange_passes;
        bo.exchange.sites.top = o.budget_exchange_sites;
        bo.exchange.sites.peaks = o.budget_exchange_peaks;
        budget = problems::solve_cone_budget(cb, *backend, opt, bo);
    } else {
        direct = o.multires ? problems::solve_cones_multires(*problem, *backend, opt, o.multires_levels, &multires_report)
                            : problems::solve_cones(*problem, *backend, opt);
        if (o.multires && !o.quiet) std::fprintf(stderr, "%s", multires_report.summary().c_str());
    }
    const problems::ConeResult& result = budget_mode ? budget.result : direct;
    const problems::ConeProblem& used = budget_mode ? *budget.problem : *problem;
    const problems::BudgetResult* budget_ptr = budget_mode ? &budget : nullptr;

    warn_unusable_cones(result, numbering);

    std::vector<std::filesystem::path> files;
    if (!o.output_prefix.empty()) {
        const double so_far = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ResultFilesInput in{o, original, mesh, scale, top, used, result, so_far, numbering, budget_ptr};
        files = write_result_files(in);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // With --json, stdout carries the JSON document alone (pipeable); the summary goes to
    // stderr, or nowhere with --quiet.
    std::FILE* summary = o.json ? (o.quiet ? nullptr : stderr) : stdout;
    if (summary) {
        print_summary(summary, o, original, top, result, seconds);
        if (budget_mode) print_budget_summary(summary, budget);
        for (const auto& f : files) std::fprintf(summary, "  wrote       %s\n", f.c_str());
    }
    if (o.json) std::printf("%s\n", json_summary(original, used, result, seconds, files, budget_ptr, numbering).c_str());
    if (!result.solve.converged) return 3;
    return budget_mode && !budget.met ? 4 : 0;
}

}  // namespace madcones::app
