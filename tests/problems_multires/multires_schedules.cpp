// multires_schedules: measures the choices of doc/multires.md (not a test; timings vary with
// the machine's load, the linear-solve counts do not).
//
//   multires_schedules MESH [CONFIG ...]
// runs the direct solve, then one multires solve per CONFIG, a comma-separated list of
//   L=levels r=reduction h=handoff_gamma s=split|tail o=overlap(0|1) c=coarse_stage2(0|1)
//   g=scale_gamma(0|1) m=r|k (transfer: recompute μ | keep μ) a=adaptive(0|1)
//   lh=late_handoff_gamma lc=late_max_iterations lcf=late_max_iterations_finest
// e.g. `multires_schedules bull.off h=1e-4 h=1e-5,r=0.25,L=3`. Environment: VARIANT (default
// auto), STEPS (N of the schedule), MAXIT (max Newton iterations per γ, multires runs), VERBOSE (every Newton iteration), AGAIN (direct solve
// once more at the end), HIER=L (print the hierarchy's levels and stop).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include "control/backend_factory.hpp"
#include "io/read_mesh.hpp"
#include "problems/cones/multires.hpp"
#include "problems/cones/variant_factory.hpp"
using namespace madcones;
int main(int argc, char** argv) {
    fem::SurfaceMesh mesh = io::read_mesh(argv[1]);
    fem::normalize_to_unit_area(mesh);
    fem::Topology top(mesh.triangles, mesh.num_vertices());
    fem::MeshGeometry geo(mesh, top);
    if (std::getenv("HIER")) {
        problems::HierarchyOptions ho;
        ho.levels = std::atoi(std::getenv("HIER"));
        const auto h = problems::build_mesh_hierarchy(mesh, ho);
        std::printf("hierarchy %.3f s\n", h.seconds);
        for (int l = 0; l < h.num_levels(); ++l) {
            const auto& L = *h.levels[l];
            int nb = 0;
            for (int v = 0; v < L.mesh.num_vertices(); ++v) nb += L.topology->is_boundary_vertex(v);
            std::printf("  level %d: %d vertices, %d boundary, chi %d, loops %zu, min angle %.3f deg, mean edge %.4f, %.3f s\n", l,
                        L.mesh.num_vertices(), nb, L.topology->euler_characteristic(), L.topology->boundary_loops().size(),
                        L.geometry->min_corner_angle() * 180 / 3.14159265358979, L.geometry->mean_edge_length(), L.seconds);
        }
        for (const auto& n : h.notes) std::printf("  note: %s\n", n.c_str());
        return 0;
    }
    auto p = problems::make_cone_problem(std::getenv("VARIANT") ? std::getenv("VARIANT") : "auto", geo, {});
    auto backend = control::make_backend("cholmod");
    problems::ConeSolveOptions opt;
    if (std::getenv("STEPS")) opt.solver.gammas = control::SolverOptions::geometric_schedule(std::atoi(std::getenv("STEPS")));
    const bool verbose = std::getenv("VERBOSE");
    const auto t0 = std::chrono::steady_clock::now();
    problems::ConeResult direct = problems::solve_cones(*p, *backend, opt);
    const double direct_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("direct: %d solves %.3f s (convex %.3f s) obj %.12g\n", direct.solve.linear_solves, direct_wall, direct.solve.seconds, direct.objective());
    for (int i = 2; i < argc; ++i) {
        std::map<std::string, std::string> kv;
        std::stringstream ss(argv[i]);
        std::string item;
        while (std::getline(ss, item, ',')) kv[item.substr(0, item.find('='))] = item.substr(item.find('=') + 1);
        problems::MultiresOptions m;
        auto get = [&](const char* k, const std::string& d) { return kv.count(k) ? kv[k] : d; };
        m.hierarchy.levels = std::stoi(get("L", "4"));
        m.hierarchy.reduction = std::stod(get("r", "0.5"));
        m.schedule = get("s", "split") == "split" ? problems::MultiresOptions::Schedule::split : problems::MultiresOptions::Schedule::tail;
        m.handoff_gamma = std::stod(get("h", "1e-4"));
        m.strategy = std::stoi(get("a", "1")) ? problems::MultiresOptions::Strategy::adaptive : problems::MultiresOptions::Strategy::safe;
        m.late_handoff_gamma = std::stod(get("lh", "1e-9"));
        m.late_max_iterations = std::stoi(get("lc", "12"));
        m.late_max_iterations_finest = std::stoi(get("lcf", "6"));
        m.overlap = std::stoi(get("o", "1"));
        m.coarse_stage2 = std::stoi(get("c", "0"));
        m.scale_gamma = std::stoi(get("g", "1"));
        m.transfer = get("m", "r") == "r" ? problems::MultiresOptions::Transfer::recompute_mu : problems::MultiresOptions::Transfer::keep_mu;
        m.fallback = false;
        problems::MultiresReport rep;
        problems::ConeSolveOptions o2 = opt;
        if (std::getenv("MAXIT")) o2.solver.max_iterations = std::atoi(std::getenv("MAXIT"));
        if (verbose) o2.solver.monitor = [](const control::IterationRecord& r) { std::printf("   st%d g %.0e it %d |F| %.2e A+ %d A- %d d %d step %.2g\n", r.stage, r.gamma, r.iteration, std::max({r.r_state, r.r_adjoint, r.r_control}), r.num_positive, r.num_negative, r.changes, r.step_length); };
        auto r = problems::solve_cones_multires(*p, *backend, o2, m, &rep);
        std::printf("%s: rel obj diff %.2e gap %.1e fine solves %d (direct %d) total %.3f s (direct %.3f)\n", argv[i],
                    std::abs(r.objective() - direct.objective()) / direct.objective(), r.solve.certificate.gap, rep.levels.back().linear_solves, direct.solve.linear_solves, rep.total_seconds, direct_wall);
        std::printf("%s", rep.summary().c_str());
        std::printf("   fine: %.4f s per solve (direct %.4f)\n", r.solve.solve_seconds / r.solve.linear_solves, direct.solve.solve_seconds / direct.solve.linear_solves);
    }
    if (std::getenv("AGAIN")) {
        const problems::ConeResult again = problems::solve_cones(*p, *backend, opt);
        std::printf("direct again: %d solves %.3f s, %.4f s per solve\n", again.solve.linear_solves, again.solve.seconds, again.solve.solve_seconds / again.solve.linear_solves);
    }
}
