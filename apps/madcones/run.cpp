#include "apps/madcones/run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <optional>

#include "apps/madcones/component_run.hpp"
#include "apps/madcones/distributed_run.hpp"
#include "apps/common/cli_util.hpp"
#include "apps/common/flattening_report.hpp"
#include "apps/common/json_writer.hpp"
#include "apps/madcones/option_table.hpp"
#include "apps/madcones/result_files.hpp"
#include "fem/components.hpp"
#include "fem/topology.hpp"
#include "io/output_set.hpp"
#include "io/read_mesh.hpp"
#include "problems/cones/rms_log_scale.hpp"

namespace madcones::app {

namespace {

const double pi = std::numbers::pi;

// The components a run solves (select_components).
struct Selection {
    // All kept components, positions as read. Emptied once a single kept component has its
    // ComponentRun, which then holds the same mesh (solved_mesh): a large mesh is not kept twice.
    fem::SurfaceMesh mesh;
    std::unique_ptr<io::VertexNumbering> numbering;   // file indices of its vertices
    std::vector<fem::MeshComponent> parts;            // the kept components, largest first, within mesh
    int components_in_file = 0;
    std::string dropped_note;                         // for the summary's mesh line

    const fem::SurfaceMesh& solved_mesh(const std::vector<std::unique_ptr<ComponentRun>>& runs) const {
        return runs.size() == 1 ? runs.front()->original : mesh;
    }
};


std::string angles(const problems::ConeConfiguration& k) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "angle sum %.5gπ, Σ|angle| %.5gπ", k.signed_angle / pi, k.absolute_angle / pi);
    return buf;
}

void print_summary(std::FILE* out, const ComponentRun& run) {
    const auto& r = run.result();
    const auto& top = *run.topology;
    const auto& c = r.solve.certificate;
    std::fprintf(out, "  mesh        %s, %s, χ = %d, genus %d, %s\n", plural(run.original.num_vertices(), "vertex", "vertices").c_str(),
                 plural(run.original.num_triangles(), "triangle").c_str(), top.euler_characteristic(), top.genus(),
                 plural(top.boundary_loops().size(), "boundary loop").c_str());
    std::fprintf(out, "  problem     variant %s, λ = %g (unit-area mesh), backend %s\n", r.variant.c_str(), r.lambda,
                 r.solve.backend.c_str());
    if (r.solve.solver == "pdap")  // right-hand sides of one factorisation: no Newton systems to time apart
        std::fprintf(out, "  solve       %s in %d linear solves, %d support updates, %.3f s\n",
                     r.solve.converged ? "converged" : "NOT CONVERGED", r.solve.linear_solves, r.solve.outer_iterations,
                     r.solve.seconds);
    else
        std::fprintf(out, "  solve       %s in %d linear solves, %.3f s (%.3f s in the linear solver)\n",
                     r.solve.converged ? "converged" : "NOT CONVERGED", r.solve.linear_solves, r.solve.seconds,
                     r.solve.solve_seconds);
    if (!r.solve.note.empty()) std::fprintf(out, "  note        %s\n", r.solve.note.c_str());
    std::fprintf(out, "  optimality  objective %.10g, duality gap %.2e (relative %.1e), KKT residual %.1e\n", c.primal, c.gap,
                 c.relative_gap(), c.kkt_residual());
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
    print_flattening_line(out, run.flattening_outcome());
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

// Several components: one table row each, then the totals.
void print_components_summary(std::FILE* out, const std::vector<std::unique_ptr<ComponentRun>>& runs, const Selection& sel) {
    std::fprintf(out, "  mesh        %s, %s, %s%s\n", plural(sel.mesh.num_vertices(), "vertex", "vertices").c_str(),
                 plural(sel.mesh.num_triangles(), "triangle").c_str(), plural(runs.size(), "component").c_str(),
                 sel.dropped_note.c_str());
    std::fprintf(out, "  component   triangles     χ  genus  loops  variant             cones  energy        rel. gap  solves  status\n");
    for (size_t k = 0; k < runs.size(); ++k) {
        const auto& run = *runs[k];
        const auto& r = run.result();
        const auto& fin = r.final_configuration();
        const auto* b = run.budget_result();
        std::fprintf(out, "  %9zu   %9d  %4d  %5d  %5zu  %-18s  %5zu  %.6e  %8.1e  %6d  %s%s\n", k, run.original.num_triangles(),
                     run.topology->euler_characteristic(), run.topology->genus(), run.topology->boundary_loops().size(),
                     r.variant.c_str(), fin.cones.size(), fin.energy, r.solve.certificate.relative_gap(), r.solve.linear_solves,
                     r.solve.converged ? "converged" : "NOT CONVERGED", b ? (b->met ? ", budget met" : ", budget NOT MET") : "");
    }
    size_t cones = 0;
    double energy = 0;
    bool converged = true;
    for (const auto& run : runs) {
        cones += run->result().final_configuration().cones.size();
        energy += run->result().final_configuration().energy;
        converged &= run->result().solve.converged;
    }
    std::fprintf(out, "  total       %s, energy %.10g (sum over the components, each on unit area), %s\n",
                 plural(cones, "final cone").c_str(), energy, converged ? "all converged" : "NOT ALL CONVERGED");
    int flattened = 0, valid = 0, flipped = 0;
    for (const auto& run : runs) {
        flattened += run->flattening.has_value() || !run->flattening_error.empty();
        if (!run->flattening) continue;
        valid += run->flattening->stats.valid;
        flipped += run->flattening->stats.flipped;
    }
    if (flattened)
        std::fprintf(out, "  flattening  %d of %s valid, %s flipped (one chart per component in the UV atlas)\n", valid,
                     plural(runs.size(), "component").c_str(), plural(flipped, "triangle").c_str());
}

// A final cone of angle defect ≥ 2π has no positive cone angle: no flattening realises it.
// Merging never creates one (cone_merging.hpp); the convex optimum itself may (a sphere
// with one free cone puts all of 4π there), so say so rather than hand it on silently.
void warn_unusable_cones(const ComponentRun& run) {
    for (const auto& c : problems::unusable_cones(run.result().final_configuration().cones))
        std::fprintf(stderr,
                     "madcones: warning: final cone at vertex %d has angle defect %.5gπ ≥ 2π (cone angle %.5gπ ≤ 0), which no "
                     "flattening realises; bound it with --angle-bounds LO,HI (HI < 2π)\n",
                     run.numbering.to_file(c.vertex), c.angle / pi, 2 - c.angle / pi);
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
            .add("abs_angle_sum_over_pi", c.absolute_angle / pi)
            .add("duality_gap", c.duality_gap)
            .add("relative_duality_gap", c.relative_gap)
            .add("converged", c.converged)
            .add("warm_start", c.warm)
            .add("linear_solves", c.linear_solves)
            .add("factorizations", c.factorizations)
            .add("seconds", c.seconds)
            .add("meets_budget", c.meets);
        list += (k ? ", " : "") + j.str();
    }
    return list + "]";
}

std::string json_cones(const ComponentRun& run, int component) {
    std::string cones = "[";
    const auto& fin = run.result().final_configuration();
    for (size_t k = 0; k < fin.cones.size(); ++k) {
        JsonObject c;
        c.add("vertex", run.numbering.to_file(fin.cones[k].vertex)).add("angle", fin.cones[k].angle);
        if (component >= 0) c.add("component", component);
        cones += (k ? ", " : "") + c.str();
    }
    return cones + "]";
}

// The keys of one surface's solve (the whole JSON document for a single surface, one entry
// of "components" otherwise).
JsonObject json_solve(const ComponentRun& run) {
    const auto& r = run.result();
    const auto& c = r.solve.certificate;
    const auto& fin = r.final_configuration();
    const auto clusters = problems::count_clusters(r.clusters);
    JsonObject j;
    j.add("vertices", run.original.num_vertices())
        .add("faces", run.original.num_triangles())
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
        .add("solver", r.solve.solver)
        .add("solver_note", r.solve.note)
        .add("outer_iterations", r.solve.outer_iterations)
        .add("factorizations", r.solve.factorizations)
        .add("rhs_solves", r.solve.rhs_solves)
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
        .add("rms_u_final", run.final_rms_u())
        .add("solve_seconds", r.solve.seconds);
    for (const auto& [name, v] : r.solve.backend_counters) j.add("backend_" + name, v);
    add_flattening_keys(j, run.flattening_outcome());
    if (const auto* b = run.budget_result()) {
        j.add("budget_kind", b->kind == problems::BudgetOptions::Kind::max_rms_u ? "max_rms_u" : "max_cones")
            .add("budget_bound", b->bound)
            .add("budget_met", b->met)
            .add("budget_winner", b->winner)
            .add("budget_winner_lambda", b->path[b->winner].lambda)
            .add("budget_winner_greedy", b->winner_greedy)
            .add("budget_final_cones", static_cast<int>(fin.cones.size()))
            .add("budget_rms_u", b->final_rms_u)
            .add("budget_candidates", static_cast<int>(b->path.size()))
            .add("budget_greedy_steps", static_cast<int>(b->greedy.size()))
            .add("budget_seconds", b->seconds)
            .add("budget_reason", b->reason)
            .raw("budget_path", json_budget(*b));
    }
    return j;
}

// The run's parameters as one JSON object: the same names and values as /parameters.
std::string json_parameters(const RunOptions& o, const problems::ConeResult& r) {
    JsonObject j;
    for (const auto& p : run_parameters(o, r))
        std::visit(
            [&](const auto& v) {
                using T = std::decay_t<decltype(v)>;
                if constexpr (std::is_same_v<T, std::int64_t>)
                    j.raw(p.name, std::to_string(v));
                else
                    j.add(p.name, v);
            },
            p.value);
    return j.str();
}

std::string json_files(const std::vector<std::filesystem::path>& files) {
    std::string list = "[";
    for (size_t k = 0; k < files.size(); ++k) list += (k ? ", " : "") + JsonObject::quote(files[k].string());
    return list + "]";
}

// Several components: totals over them at the top (sums; RMS u over the union of the
// unit-area components), each component's own keys in "components".
std::string json_components(const RunOptions& o, const std::vector<std::unique_ptr<ComponentRun>>& runs, const Selection& sel,
                            double seconds, const std::vector<std::filesystem::path>& files, const io::VertexNumbering& numbering) {
    double objective = 0, energy = 0, energy_final = 0, gap = 0, rms2 = 0, signed_final = 0, abs_final = 0, kkt = 0,
           solve_seconds = 0;
    int cones = 0, cones_final = 0, solves = 0;
    bool converged = true, budget = false, budget_met = true;
    std::string comps = "[", cones_list = "[", variant;
    for (size_t k = 0; k < runs.size(); ++k) {
        const auto& run = *runs[k];
        const auto& r = run.result();
        const auto& fin = r.final_configuration();
        objective += r.solve.certificate.primal;
        gap += r.solve.certificate.gap;
        kkt = std::max(kkt, r.solve.certificate.kkt_residual());
        solve_seconds += r.solve.seconds;
        energy += r.raw.energy;
        energy_final += fin.energy;
        signed_final += fin.signed_angle;
        abs_final += fin.absolute_angle;
        cones += static_cast<int>(r.raw.cones.size());
        cones_final += static_cast<int>(fin.cones.size());
        solves += r.solve.linear_solves;
        converged &= r.solve.converged;
        const double rms = run.final_rms_u();
        rms2 += rms * rms;
        if (const auto* b = run.budget_result()) {
            budget = true;
            budget_met &= b->met;
        }
        variant = k == 0 || variant == r.variant ? r.variant : "mixed";
        JsonObject c = json_solve(run);
        c.add("component", static_cast<int>(k));
        comps += (k ? ", " : "") + c.str();
        const std::string list = json_cones(run, static_cast<int>(k));
        if (list != "[]") cones_list += (cones_list.size() > 1 ? ", " : "") + list.substr(1, list.size() - 2);
    }
    JsonObject j;
    j.add("vertices", sel.mesh.num_vertices())
        .add("faces", sel.mesh.num_triangles())
        .add("variant", variant)
        .add("lambda", runs.front()->result().lambda)
        .add("objective", objective)
        .add("energy", energy)
        .add("cones", cones)
        .add("duality_gap", gap)
        .add("relative_duality_gap", gap / std::max(std::abs(objective), 1e-300))
        .add("kkt_residual", kkt)
        .add("linear_solves", solves)
        .add("converged", converged)
        .add("cones_final", cones_final)
        .add("energy_final", energy_final)
        .add("angle_sum_final_over_pi", signed_final / pi)
        .add("abs_angle_sum_final_over_pi", abs_final / pi)
        .add("rms_u_final", std::sqrt(rms2 / static_cast<double>(runs.size())))
        .add("solve_seconds", solve_seconds)
        .add("seconds", seconds)
        .add("components_in_file", sel.components_in_file)
        .add("components_solved", static_cast<int>(runs.size()));
    if (budget) j.add("budget_met", budget_met);
    std::vector<FlatteningOutcome> flattenings;
    for (const auto& run : runs) flattenings.push_back(run->flattening_outcome());
    add_flattening_totals(j, flattenings);
    j.add("index_base", numbering.base())
        .add("mesh_renumbered", numbering.renumbered())
        .raw("final_cones", cones_list + "]")
        .raw("components", comps + "]")
        .raw("parameters", json_parameters(o, runs.front()->result()))
        .raw("files", json_files(files));
    return j.str();
}

// A piece whose every vertex lies on the boundary, under the Dirichlet variant: u is fixed
// everywhere, so its optimum is trivial (u = 0, no cones) and the variant refuses it. In a
// mesh of several components such pieces are slivers of a scan; they are left out, with a
// warning, rather than failing the whole run. (A single such surface is still refused.)
bool nothing_to_optimise(const RunOptions& o, const fem::SurfaceMesh& piece) {
    const fem::Topology top(piece.triangles, piece.num_vertices());
    const bool dirichlet = o.variant == "dirichlet" || (o.variant == "auto" && !top.is_closed());
    if (!dirichlet) return false;
    for (int v = 0; v < piece.num_vertices(); ++v)
        if (!top.is_boundary_vertex(v)) return false;
    return true;
}

// Which components are solved: all, the largest (--largest-component), or those of at least
// --min-component-faces triangles; never the ones with nothing to optimise.
Selection select_components(const RunOptions& o, fem::SurfaceMesh mesh, const io::VertexNumbering& numbering) {
    Selection sel;
    std::vector<fem::MeshComponent> parts = fem::split_components(mesh);
    sel.components_in_file = static_cast<int>(parts.size());
    if (parts.size() == 1) {
        sel.mesh = std::move(mesh);
        sel.numbering = std::make_unique<io::VertexNumbering>(numbering);
        sel.parts = std::move(parts);
        return sel;
    }
    std::vector<fem::MeshComponent> kept;
    int by_option = 0, by_option_faces = 0, trivial = 0, trivial_faces = 0;
    const int largest_faces = parts.front().mesh.num_triangles();
    for (size_t k = 0; k < parts.size(); ++k) {
        const int faces = parts[k].mesh.num_triangles();
        if ((o.largest_component && k > 0) || faces < o.min_component_faces) {
            ++by_option;
            by_option_faces += faces;
        } else if (nothing_to_optimise(o, parts[k].mesh)) {
            ++trivial;
            trivial_faces += faces;
        } else {
            kept.push_back(std::move(parts[k]));
        }
    }
    if (kept.empty() && by_option)
        throw std::invalid_argument(o.input + ": no connected component has at least " + std::to_string(o.min_component_faces) +
                                    " triangles (--min-component-faces; the largest has " + std::to_string(largest_faces) + ")");
    if (kept.empty())
        throw std::invalid_argument(o.input + ": every connected component has all its vertices on the boundary: with u fixed "
                                              "there (variant dirichlet) there is nothing to optimise; use --variant neumann");
    std::vector<std::string> notes;
    if (by_option)
        notes.push_back(plural(by_option, "component") + " of " + plural(by_option_faces, "triangle") + " dropped by " +
                        (o.largest_component ? "--largest-component" : "--min-component-faces"));
    if (trivial)
        notes.push_back(plural(trivial, "component") + " of " + plural(trivial_faces, "triangle") +
                        " left out: every vertex on the boundary, nothing to optimise with u fixed there");
    for (const auto& n : notes) {
        sel.dropped_note += (sel.dropped_note.empty() ? " (" : "; ") + n;
        std::fprintf(stderr, "madcones: warning: %s: %s (%zu of %s solved)\n", o.input.c_str(), n.c_str(), kept.size(),
                     plural(parts.size(), "component").c_str());
    }
    if (!notes.empty()) {
        sel.dropped_note += ")";
        std::vector<int> triangles;
        for (const auto& k : kept) triangles.insert(triangles.end(), k.triangle.begin(), k.triangle.end());
        const fem::MeshComponent sub = fem::sub_mesh(mesh, triangles);
        sel.mesh = sub.mesh;
        sel.numbering = std::make_unique<io::VertexNumbering>(numbering.restricted(sub.vertex));
        kept = fem::split_components(sel.mesh);  // renumbered within the kept mesh
    } else {
        sel.mesh = std::move(mesh);
        sel.numbering = std::make_unique<io::VertexNumbering>(numbering);
    }
    sel.parts = std::move(kept);
    return sel;
}

// The results files, the summary, the JSON document and the exit status of solved runs.
// `fill_fields_on_ranks`: a distributed run's (ResultFilesInput).
int finish(const RunOptions& o, const Selection& sel, const io::VertexNumbering& numbering,
           const std::vector<std::unique_ptr<ComponentRun>>& runs, std::chrono::steady_clock::time_point t0,
           const std::function<void(const std::filesystem::path&)>& fill_fields_on_ranks = {}) {
    const size_t count = runs.size();
    std::vector<std::filesystem::path> files;
    if (!o.output_prefix.empty() && o.writes_files) {
        const double so_far = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        files = write_result_files(
            ResultFilesInput{o, sel.solved_mesh(runs), *sel.numbering, runs, so_far, sel.components_in_file, fill_fields_on_ranks});
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // With --json, stdout carries the JSON document alone (pipeable); the summary goes to
    // stderr, or nowhere with --quiet.
    std::FILE* summary = o.json ? (o.quiet ? nullptr : stderr) : stdout;
    if (summary) {
        std::fprintf(summary, "madcones: %s\n", o.input.c_str());
        if (count == 1) {
            print_summary(summary, *runs.front());
            if (const auto* b = runs.front()->budget_result()) print_budget_summary(summary, *b);
        } else {
            print_components_summary(summary, runs, sel);
        }
        std::fprintf(summary, "  time        %.3f s in all\n", seconds);
        for (const auto& f : files) std::fprintf(summary, "  wrote       %s\n", f.c_str());
    }
    if (o.json) {
        if (count == 1) {
            JsonObject j = json_solve(*runs.front());
            j.add("seconds", seconds)
                .add("components_in_file", sel.components_in_file)
                .add("components_solved", 1)
                .add("index_base", numbering.base())
                .add("mesh_renumbered", sel.numbering->renumbered())
                .raw("final_cones", json_cones(*runs.front(), -1))
                .raw("parameters", json_parameters(o, runs.front()->result()))
                .raw("files", json_files(files));
            std::printf("%s\n", j.str().c_str());
        } else {
            std::printf("%s\n", json_components(o, runs, sel, seconds, files, *sel.numbering).c_str());
        }
    }
    bool converged = true, met = true;
    for (const auto& r : runs) {
        converged &= r->result().solve.converged;
        if (const auto* b = r->budget_result()) met &= b->met;
    }
    if (!converged) return 3;
    return met ? 0 : 4;
}

// On several ranks with --solver pdap --backend petsc: the distributed run and its exit
// status, or nothing (after a note saying why) when the run has to be the replicated one.
std::optional<int> run_distributed(const RunOptions& o, std::chrono::steady_clock::time_point t0) {
    if (!distributed_requested(o)) return std::nullopt;
    std::string why = distributed_unsupported(o);
    if (why.empty()) {
        DistributedRun d = solve_distributed(o);
        if (d.taken && !d.run) {  // ranks other than 0: their rows of the fields, then rank 0 reports
            d.fields->serve();
            return d.converged ? 0 : 3;
        }
        if (d.taken) {
            warn_unusable_cones(*d.run);
            Selection sel;  // its mesh is the run's (solved_mesh)
            sel.numbering = std::move(d.numbering);
            sel.components_in_file = 1;
            std::vector<std::unique_ptr<ComponentRun>> runs;
            runs.push_back(std::move(d.run));
            RunOptions without_layout = o;
            if (o.flatten && !o.quiet)
                std::fprintf(stderr, "madcones: note: the flattening is not distributed: madcones-flatten %s %s.cones.txt makes "
                                     "it serially\n", o.input.c_str(), o.output_prefix.empty() ? "PREFIX" : o.output_prefix.c_str());
            without_layout.flatten = false;
            // (if no results file is written, or writing fails, d.fields lets the other ranks go)
            return finish(without_layout, sel, *sel.numbering, runs, t0,
                          [&](const std::filesystem::path& h5) { d.fields->write_on_every_rank(h5); });
        }
        why = d.why;
    }
    if (!o.quiet) std::fprintf(stderr, "madcones: note: not distributed (%s): every rank solves the whole problem\n", why.c_str());
    return std::nullopt;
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
    if (const auto status = run_distributed(o, t0)) return *status;

    io::MeshReadReport report;
    io::MeshReadOptions read_options;
    read_options.several_components = true;  // each is solved on its own (doc/components.md)
    fem::SurfaceMesh mesh = io::read_mesh(o.input, &report, read_options);
    for (const auto& w : report.warnings) std::cerr << "madcones: warning: " << w << "\n";
    if (o.multires && o.solver == "pdap")
        std::cerr << "madcones: warning: --multires only adds time with --solver pdap (the same optimum, reached without a "
                     "continuation to warm-start; doc/multires.md)\n";
    const io::VertexNumbering numbering(report, o.one_based ? 1 : 0);
    Selection sel = select_components(o, std::move(mesh), numbering);

    std::vector<std::unique_ptr<ComponentRun>> runs;
    const size_t count = sel.parts.size();
    for (size_t k = 0; k < count; ++k) {
        auto& part = sel.parts[k];
        const std::string label = count == 1 ? "" : "component " + std::to_string(k) + " of " + std::to_string(count) + ", " +
                                                        plural(part.mesh.num_triangles(), "triangle");
        io::VertexNumbering part_numbering = count == 1 ? *sel.numbering : sel.numbering->restricted(part.vertex);
        runs.push_back(std::make_unique<ComponentRun>(std::move(part.mesh), std::move(part_numbering), std::move(part.vertex),
                                                      std::move(part.triangle)));
        if (count == 1) sel.mesh = fem::SurfaceMesh();  // the run holds it now (Selection::solved_mesh)
        solve_component(*runs.back(), o, numbering, label);
        warn_unusable_cones(*runs.back());
        if (o.flatten) {
            flatten_component(*runs.back());
            warn_invalid_flattening(runs.back()->flattening_outcome(), "madcones", label.empty() ? o.input : o.input + " (" + label + ")");
        }
    }

    return finish(o, sel, numbering, runs, t0);
}

}  // namespace madcones::app
