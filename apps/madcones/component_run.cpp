#include "apps/madcones/component_run.hpp"

#include <cstdio>

#include "apps/madcones/progress.hpp"
#include "apps/madcones/run.hpp"
#include "control/backend_factory.hpp"
#include "io/vertex_data.hpp"
#include "problems/cones/feature_size.hpp"
#include "problems/cones/rms_log_scale.hpp"
#include "problems/cones/variant_factory.hpp"

namespace madcones::app {

namespace {

// Per-vertex files and vertex indices refer to the mesh file (io::VertexNumbering). Indices
// are checked against the whole file; each component keeps those on its own vertices.
problems::ConeSettings settings_from(const RunOptions& o, const fem::MeshGeometry& g, const io::VertexNumbering& numbering,
                                     const io::VertexNumbering& whole) {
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
    auto add_free_cone = [&](long long index, const std::string& what) {
        whole.from_file(index, what);  // out of range or removed on reading: an error, whichever component
        if (numbering.contains(index)) s.free_cones.push_back(numbering.from_file(index, what));
    };
    for (int v : o.free_cones) add_free_cone(v, "--free-cones");
    if (!o.free_cones_file.empty())
        for (int v : io::read_vertex_indices(o.free_cones_file, n, numbering.base()))
            add_free_cone(v + numbering.base(), o.free_cones_file);
    if (o.angle_lower) s.angle_lower = *o.angle_lower;
    if (o.angle_upper) s.angle_upper = *o.angle_upper;
    s.allow_cones = o.allow_cones;
    s.boundary_lambda = o.boundary_lambda;
    return s;
}

// --cones 0 on a closed surface with χ ≠ 0: Gauss–Bonnet needs cones totalling 2πχ, so the
// budget cannot be met; say so before solving rather than after (exit 4).
void check_cone_count(const RunOptions& o, const fem::Topology& top, bool has_free_cones, const std::string& label) {
    const int chi = top.euler_characteristic();
    const bool closed_variant = o.variant == "closed" || (o.variant == "auto" && top.is_closed());
    if (o.max_cones && *o.max_cones == 0 && closed_variant && chi != 0 && !has_free_cones)
        throw UsageError("--cones 0: on a closed surface" + (label.empty() ? "" : " (" + label + ")") +
                         " the cone angles must total 2πχ = " + std::to_string(2 * chi) + "π (Gauss–Bonnet; χ = " +
                         std::to_string(chi) + "), so at least one cone is needed");
}

}  // namespace

ComponentRun::ComponentRun(fem::SurfaceMesh original_mesh, io::VertexNumbering numbering_, std::vector<int> vertex_,
                           std::vector<int> triangle_)
    : vertex(std::move(vertex_)),
      triangle(std::move(triangle_)),
      original(std::move(original_mesh)),
      unit(original),
      numbering(std::move(numbering_)) {
    scale = fem::normalize_to_unit_area(unit);
    topology = std::make_unique<fem::Topology>(unit.triangles, unit.num_vertices());
    geometry = std::make_unique<fem::MeshGeometry>(unit, *topology);
}

double ComponentRun::final_rms_u() const {
    return distributed_rms_u ? *distributed_rms_u : problems::rms_log_scale(used_problem(), result().final_configuration().fields);
}

void solve_component(ComponentRun& c, const RunOptions& o, const io::VertexNumbering& whole, const std::string& label) {
    const std::string where = label.empty() ? o.input : o.input + " (" + label + ")";
    const problems::ConeSettings base = settings_from(o, *c.geometry, c.numbering, whole);
    check_cone_count(o, *c.topology, !base.free_cones.empty(), label);
    try {
        c.problem = problems::make_cone_problem(o.variant, *c.geometry, base);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(where + ": " + e.what());  // the mesh does not suit the options
    }
    c.backend = control::resolve_backend(o.backend, c.problem->control_problem());
    auto backend = control::make_backend(c.backend);
    problems::ConeSolveOptions opt;
    opt.solver.gammas = o.stage2_only ? std::vector<double>{} : control::SolverOptions::geometric_schedule(o.steps);
    opt.solver.intermediate_tolerance = o.intermediate_tolerance;
    opt.cone_tolerance = o.cone_tolerance;
    opt.merge.radius = o.merge_radius;
    opt.merge.energy_tolerance = o.merge_energy_tolerance;
    opt.reoptimize = o.reoptimize;
    opt.method = o.solver;
    // pdap with --backend petsc: the one factorisation of A is MUMPS's, over the MPI ranks.
    if (o.solver == "pdap" && c.backend == "petsc") opt.factorization = control::StateFactorization::petsc;
    c.budget_mode = o.max_rms_u || o.max_cones;
    if (!o.quiet) {
        // The active-point solver has no Newton-system backend: name what solves with A.
        const std::string how = o.solver != "pdap" ? "backend " + c.backend
                                : c.backend == "petsc" ? "solver pdap, A by PETSc over the MPI ranks"
                                                       : "solver pdap";
        std::fprintf(stderr, "madcones: %s: %d vertices, variant %s, %s %g, %s\n", where.c_str(), c.unit.num_vertices(),
                     c.problem->variant().c_str(), c.budget_mode ? "cone budget, λ path from" : "λ =", o.lambda, how.c_str());
        opt.solver.monitor = print_progress;
    }
    if (c.budget_mode) {
        // Per-candidate lines instead of per-Newton-step ones: a budget run makes dozens of solves.
        opt.solver.monitor = nullptr;
        problems::BudgetCallbacks cb;
        cb.make_problem = [&](double lambda) {
            problems::ConeSettings s = base;
            s.lambda = lambda;
            return problems::make_cone_problem(o.variant, *c.geometry, s);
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
        c.budget = problems::solve_cone_budget(cb, *backend, opt, budget_options(o));
    } else {
        c.direct = o.multires ? problems::solve_cones_multires(*c.problem, *backend, opt, o.multires_levels, &c.multires)
                              : problems::solve_cones(*c.problem, *backend, opt);
        if (o.multires && !o.quiet) std::fprintf(stderr, "%s", c.multires.summary().c_str());
    }
}

void flatten_component(ComponentRun& c) {
    const auto& fin = c.result().final_configuration();
    try {
        c.flattening = problems::flatten_with_cones(*c.geometry, fin.fields.log_scale, fin.cones);
    } catch (const std::exception& e) {  // no cut makes a disc, or a layout's solve failed: the cones still stand
        c.flattening_error = e.what();
    }
}

}  // namespace madcones::app
