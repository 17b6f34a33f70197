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
#include "problems/cones/cone_solver.hpp"
#include "problems/cones/feature_size.hpp"
#include "problems/cones/multires.hpp"
#include "problems/cones/variant_factory.hpp"

namespace madcones::app {

namespace {

problems::ConeSettings settings_from(const RunOptions& o, const fem::MeshGeometry& g) {
    const int n = g.mesh().num_vertices();
    problems::ConeSettings s;
    s.lambda = o.lambda;
    if (o.feature_size_weights) {
        const auto w = problems::feature_size_weights(g, o.feature_size_epsilon);
        s.distortion_weight = w.distortion;
        s.cone_weight = w.cone;
    }
    if (!o.cone_weight_file.empty()) s.cone_weight = io::read_vertex_values(o.cone_weight_file, n);
    if (!o.distortion_weight_file.empty()) s.distortion_weight = io::read_vertex_values(o.distortion_weight_file, n);
    if (!o.no_cone_file.empty()) s.no_cone = io::read_vertex_mask(o.no_cone_file, n);
    if (!o.no_distortion_file.empty()) s.no_distortion = io::read_vertex_mask(o.no_distortion_file, n);
    const int base = o.one_based ? 1 : 0;
    for (int v : o.free_cones) {
        if (v - base < 0 || v - base >= n)
            throw std::invalid_argument("--free-cones: vertex " + std::to_string(v) + " is out of range (" +
                                        std::to_string(base) + "…" + std::to_string(n - 1 + base) + ")");
        s.free_cones.push_back(v - base);
    }
    if (!o.free_cones_file.empty())
        for (int v : io::read_vertex_indices(o.free_cones_file, n, base)) s.free_cones.push_back(v);
    if (o.angle_lower) s.angle_lower = *o.angle_lower;
    if (o.angle_upper) s.angle_upper = *o.angle_upper;
    s.allow_cones = o.allow_cones;
    s.boundary_lambda = o.boundary_lambda;
    return s;
}

void print_summary(const RunOptions& o, const fem::SurfaceMesh& mesh, const fem::Topology& top,
                   const problems::ConeResult& r, double seconds) {
    const auto& c = r.solve.certificate;
    const double pi = std::numbers::pi;
    std::printf("madcones: %s\n", o.input.c_str());
    std::printf("  mesh        %d vertices, %d triangles, χ = %d, genus %d, %zu boundary loop(s)\n", mesh.num_vertices(),
                mesh.num_triangles(), top.euler_characteristic(), top.genus(), top.boundary_loops().size());
    std::printf("  problem     variant %s, λ = %g (unit-area mesh), backend %s\n", r.variant.c_str(), r.lambda,
                r.solve.backend.c_str());
    std::printf("  solve       %s in %d linear solves, %.3f s (%.3f s in the linear solver)\n",
                r.solve.converged ? "converged" : "NOT CONVERGED", r.solve.linear_solves, r.solve.seconds,
                r.solve.solve_seconds);
    std::printf("  optimality  objective %.10g, duality gap %.2e (relative %.1e), KKT residual %.1e\n", c.primal, c.gap,
                c.relative_gap(), c.kkt_residual());
    std::printf("  optimum     %zu cones, total angle %.5gπ, energy %.10g\n", r.raw.cones.size(), r.raw.total_angle / pi,
                r.raw.energy);
    std::printf("  merged      %zu cones (%zu clusters), total angle %.5gπ, energy %.10g\n", r.merged.cones.size(),
                r.clusters.size(), r.merged.total_angle / pi, r.merged.energy);
    if (r.reoptimized)
        std::printf("  final       %zu cones re-optimised on the merged support, total angle %.5gπ, energy %.10g\n",
                    r.reoptimized->cones.size(), r.reoptimized->total_angle / pi, r.reoptimized->energy);
    else
        std::printf("  final       merged cones (re-optimisation: %s)\n", r.reoptimization_note.c_str());
    std::printf("  time        %.3f s in all\n", seconds);
}

std::string json_summary(const fem::SurfaceMesh& mesh, const problems::ConeResult& r, double seconds,
                         const std::vector<std::filesystem::path>& files) {
    const auto& c = r.solve.certificate;
    const double pi = std::numbers::pi;
    const auto& fin = r.final_configuration();
    JsonObject j;
    j.add("vertices", mesh.num_vertices())
        .add("faces", mesh.num_triangles())
        .add("variant", r.variant)
        .add("lambda", r.lambda)
        .add("objective", c.primal)
        .add("energy", r.raw.energy)
        .add("total_angle_over_pi", r.raw.total_angle / pi)
        .add("cones", static_cast<int>(r.raw.cones.size()))
        .add("duality_gap", c.gap)
        .add("relative_duality_gap", c.relative_gap())
        .add("kkt_residual", c.kkt_residual())
        .add("linear_solves", r.solve.linear_solves)
        .add("rejected_gammas", r.solve.rejected_gammas)
        .add("schedule_extensions", r.solve.schedule_extensions)
        .add("converged", r.solve.converged)
        .add("backend", r.solve.backend)
        .add("clusters", static_cast<int>(r.clusters.size()))
        .add("energy_merged", r.merged.energy)
        .add("cones_final", static_cast<int>(fin.cones.size()))
        .add("energy_final", fin.energy)
        .add("total_angle_final_over_pi", fin.total_angle / pi)
        .add("reoptimized", r.reoptimized.has_value())
        .add("solve_seconds", r.solve.seconds)
        .add("seconds", seconds);
    for (const auto& [name, v] : r.solve.backend_counters) j.add("backend_" + name, v);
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
    if (!o.output_prefix.empty()) io::OutputSet::check_writable(o.output_prefix + ".h5");

    io::MeshReadReport report;
    fem::SurfaceMesh mesh = io::read_mesh(o.input, &report);
    for (const auto& w : report.warnings) std::cerr << "madcones: warning: " << w << "\n";
    const fem::SurfaceMesh original = mesh;
    const double scale = fem::normalize_to_unit_area(mesh);
    fem::Topology top(mesh.triangles, mesh.num_vertices());
    fem::MeshGeometry geo(mesh, top);

    auto problem = problems::make_cone_problem(o.variant, geo, settings_from(o, geo));
    const std::string backend_name = control::resolve_backend(o.backend, problem->control_problem());
    auto backend = control::make_backend(backend_name);
    problems::ConeSolveOptions opt;
    opt.solver.gammas = o.stage2_only ? std::vector<double>{} : control::SolverOptions::geometric_schedule(o.steps);
    opt.cone_tolerance = o.cone_tolerance;
    opt.reoptimize = o.reoptimize;
    if (!o.quiet) {
        std::fprintf(stderr, "madcones: %s: %d vertices, variant %s, λ = %g, backend %s\n", o.input.c_str(),
                     mesh.num_vertices(), problem->variant().c_str(), o.lambda, backend_name.c_str());
        opt.solver.monitor = print_progress;
    }
    problems::MultiresReport multires_report;
    const problems::ConeResult result = o.multires ? problems::solve_cones_multires(*problem, *backend, opt, o.multires_levels, &multires_report) : problems::solve_cones(*problem, *backend, opt);
    if (o.multires && !o.quiet) std::fprintf(stderr, "%s", multires_report.summary().c_str());

    std::vector<std::filesystem::path> files;
    if (!o.output_prefix.empty()) {
        const double so_far = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ResultFilesInput in{o, original, mesh, scale, top, *problem, result, so_far};
        files = write_result_files(in);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    print_summary(o, original, top, result, seconds);
    for (const auto& f : files) std::printf("  wrote       %s\n", f.c_str());
    if (o.json) std::printf("%s\n", json_summary(original, result, seconds, files).c_str());
    return result.solve.converged ? 0 : 3;
}

}  // namespace madcones::app
