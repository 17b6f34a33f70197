// madcones-study: research workflows over the cone solver (doc/study.md). Mode "levels": the
// same cone problem on a hierarchy of meshes (a mesh-independence study); mode "lambda": one
// mesh, a list of λ; mode "regularizers": measure norm against the L¹-function norm on two
// tessellations of one surface (Fig. 8). Thin front end: parses options, runs the library's study and writes the
// study file and its plots.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>

#include "apps/common/cli_util.hpp"
#include "apps/common/mpi_rank.hpp"
#include "apps/common/version_text.hpp"
#include "apps/common/shell.hpp"
#include "control/backend_factory.hpp"
#include "control/petsc_session.hpp"
#include "io/output_set.hpp"
#include "io/read_mesh.hpp"
#include "madcones/version.hpp"
#include "problems/cones/variant_factory.hpp"
#include "problems/study/lambda_sweep.hpp"
#include "problems/study/level_study.hpp"
#include "problems/study/regularizer_comparison.hpp"
#include "problems/study/study_file.hpp"
#include "problems/study/study_table.hpp"

using namespace madcones;
namespace study = madcones::problems::study;

namespace {

struct LevelsOptions {
    std::string geometry, mesh;
    std::vector<double> sizes;
    double size = 0;
    int refinements = -1;
    bool project = true;
};

struct SweepOptions {
    std::string geometry, mesh;
    double size = 0;
    std::vector<double> lambdas;
};

struct CommonOptions {
    study::StudySolverOptions solver;
    std::string output_prefix;
    bool pictures = true, quiet = false;
    // False on the MPI ranks other than 0 (apps/common/mpi_rank.hpp): they compute, check the
    // prefix and fail as rank 0 does, but write nothing.
    bool writes_files = true;
    std::string command_line;
};

void add_solver_options(CLI::App& cmd, study::StudySolverOptions& o, bool with_lambda = true) {
    if (with_lambda)
        cmd.add_option("-l,--lambda", o.lambda, "sparsity weight λ > 0 on the unit-area mesh (fewer cones when larger)")
            ->check(app::PositiveFinite)
            ->capture_default_str();
    cmd.add_option("-v,--variant", o.variant, "boundary treatment: " + app::join(problems::variant_names()))
        ->check(CLI::IsMember(problems::variant_names()))
        ->capture_default_str();
    cmd.add_option("-s,--steps", o.steps, "Moreau–Yosida steps N: γ = 10⁰ … 10⁻ᴺ")->check(CLI::Range(0, 30))->capture_default_str();
    cmd.add_option("--intermediate-tolerance", o.intermediate_tolerance,
                   "continuation: stop each γ but the last once its residual is below this fraction of the next γ's "
                   "(0: solve every γ exactly, as the paper's Algorithm 1)")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    cmd.add_flag("--stage2-only", o.stage2_only, "skip the Moreau–Yosida continuation");
    cmd.add_flag("--multires", o.multires, "start each solve's continuation on decimated copies of its mesh (§6.3)");
    cmd.add_option("--multires-levels", o.multires_levels, "meshes in the --multires hierarchy, the solved one included")
        ->check(CLI::Range(1, 10))
        ->capture_default_str();
    std::vector<std::string> backends = control::backend_names();
    backends.insert(backends.begin(), "auto");
    cmd.add_option("-b,--backend", o.backend, "linear solver: " + app::join(backends))
        ->check(CLI::IsMember(backends))
        ->capture_default_str();
    cmd.add_option("--solver", o.solver,
                   "convex solver: ssn (semismooth Newton, the paper's) or pdap (active-point method; experimental)")
        ->check(CLI::IsMember({"ssn", "pdap"}))
        ->capture_default_str();
    cmd.add_option("--cone-tolerance", o.cone_tolerance, "|φ| above this is a cone")->check(app::PositiveFinite)->capture_default_str();
    cmd.add_flag_callback("--no-reoptimize", [&o] { o.reoptimize = false; }, "do not re-optimise angles on the merged cones");
}

void add_output_options(CLI::App& cmd, CommonOptions& o) {
    cmd.add_option("-o,--output", o.output_prefix, "write PREFIX.h5 (the study file) and PNG plots");
    cmd.add_flag_callback("--no-pictures", [&o] { o.pictures = false; }, "do not draw the PNG plots with --output");
    cmd.add_flag("-q,--quiet", o.quiet, "no progress output on stderr");
}

std::string now_iso8601() {
    const std::time_t t = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
    return buf;
}

// Everything the two kinds of level source need to become levels plus their provenance.
std::vector<study::StudyLevel> build_levels(const LevelsOptions& lo, const CommonOptions& co,
                                            study::StudyProvenance& p) {
    if (!lo.geometry.empty()) {
        const study::StudyGeometry g = study::study_geometry(lo.geometry);
        p.source = g.name;
        p.source_description = g.description;
        if (!lo.sizes.empty()) {
            p.source_kind = "gmsh";
            p.projection = "none (every level meshed by Gmsh on the exact surface)";
            return study::gmsh_levels(g, lo.sizes);
        }
        p.source_kind = "refinement";
        const bool project = lo.project && g.projection;
        p.projection = project ? "exact surface (" + g.description + ")" : std::string("none (piecewise flat)");
        return study::refined_levels(g.generate(lo.size), lo.refinements, project ? g.projection : fem::SurfaceProjection{},
                                     lo.size);
    }
    p.source_kind = "refinement";
    p.source = lo.mesh;
    p.projection = "none (piecewise flat: every level is the input surface)";
    io::MeshReadReport report;
    fem::SurfaceMesh mesh = io::read_mesh(lo.mesh, &report);
    for (const auto& w : report.warnings)
        if (!co.quiet) std::cerr << "madcones-study: warning: " << w << "\n";
    p.source_description = std::to_string(mesh.num_vertices()) + " vertices, " + std::to_string(mesh.num_triangles()) +
                           " triangles (as read)";
    return study::refined_levels(mesh, lo.refinements);
}

// Study file and plots, all or none (io::OutputSet); plots are optional and only warned about.
std::vector<std::filesystem::path> write_outputs(const CommonOptions& co, const study::LevelStudy& result,
                                                 const study::StudyProvenance& p) {
    io::OutputSet out;
    const auto h5 = out.stage(co.output_prefix + ".h5");
    study::write_level_study(h5, result, co.solver, p);
    if (co.pictures) {
        const auto iterations = out.stage(co.output_prefix + ".iterations.png"),
                   energy = out.stage(co.output_prefix + ".energy.png");
        const std::string tool = app::helper_tool_path("madcones-study-plot");
        const std::string cmd = app::shell_quote(tool) + " " + app::shell_quote(h5.string()) + " --iterations-png " +
                                app::shell_quote(iterations.string()) + " --energy-png " +
                                app::shell_quote(energy.string()) + " > /dev/null";
        if (tool.empty() || std::system(cmd.c_str()) != 0) {
            std::cerr << "madcones-study: warning: plots not drawn ("
                      << (tool.empty() ? std::string("madcones-study-plot not found") : cmd)
                      << "); use --no-pictures to skip them\n";
            out.unstage(iterations);
            out.unstage(energy);
        }
    }
    out.commit();
    return out.committed();
}

int run_levels(const LevelsOptions& lo, const CommonOptions& co) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!co.output_prefix.empty()) io::OutputSet::check_prefix(co.output_prefix);
    study::StudyProvenance p{kVersion, kGitHash, co.command_line, now_iso8601(), "", "", "", ""};
    const std::vector<study::StudyLevel> levels = build_levels(lo, co, p);
    study::check_options_fit(levels.front().mesh, co.solver);  // every level has the same topology
    if (!co.quiet)
        std::fprintf(stderr, "madcones-study: %zu levels of %s (%s), variant %s, λ = %g, backend %s%s\n", levels.size(),
                     p.source.c_str(), p.source_kind.c_str(), co.solver.variant.c_str(), co.solver.lambda,
                     co.solver.backend.c_str(), co.solver.multires ? ", multires" : "");
    const auto progress = [&](int k, const study::StudyLevel& level, const study::SolveRecord* r) {
        if (co.quiet) return;
        if (!r)
            std::fprintf(stderr, "  level %d  %7d vertices  %7d triangles  solving …\n", k, level.mesh.num_vertices(),
                         level.mesh.num_triangles());
        else
            std::fprintf(stderr, "%s\n", study::format_level_line(k, *r).c_str());
    };
    const study::LevelStudy result = study::run_level_study(levels, co.solver, progress);
    std::vector<std::filesystem::path> files;
    if (!co.output_prefix.empty() && co.writes_files) files = write_outputs(co, result, p);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& first = result.levels.front();
    std::printf("madcones-study levels: %s (%s), variant %s, λ = %g, backend %s\n", p.source.c_str(),
                p.source_kind.c_str(), first.variant.c_str(), first.lambda, first.backend.c_str());
    std::printf("%s", study::format_level_table(result).c_str());
    std::printf("  time        %.2f s in all\n", seconds);
    for (const auto& f : files) std::printf("  wrote       %s\n", f.c_str());
    return result.summary.all_converged ? 0 : 3;
}

// Combinations CLI11 cannot express; each refusal names the options.
void check_levels_options(const LevelsOptions& lo) {
    if (lo.geometry.empty() == lo.mesh.empty()) throw CLI::ValidationError("levels", "give exactly one of --geometry and --mesh");
    if (!lo.mesh.empty()) {
        if (!lo.sizes.empty() || lo.size > 0) throw CLI::ValidationError("--sizes", "--sizes/--size need --geometry");
        if (lo.refinements < 1) throw CLI::ValidationError("--refinements", "--mesh needs --refinements K ≥ 1");
        return;
    }
    if (!lo.sizes.empty()) {
        if (lo.size > 0 || lo.refinements >= 0)
            throw CLI::ValidationError("--sizes", "--sizes excludes --size and --refinements");
        if (lo.sizes.size() < 2) throw CLI::ValidationError("--sizes", "need at least two sizes");
        for (size_t k = 1; k < lo.sizes.size(); ++k)
            if (!(lo.sizes[k] < lo.sizes[k - 1]))
                throw CLI::ValidationError("--sizes", "sizes must be strictly decreasing (coarsest first)");
        return;
    }
    if (!(lo.size > 0) || lo.refinements < 1)
        throw CLI::ValidationError("--geometry", "needs --sizes H1,H2,… or --size H with --refinements K ≥ 1");
}

void check_sweep_options(const SweepOptions& so) {
    if (so.geometry.empty() == so.mesh.empty()) throw CLI::ValidationError("lambda", "give exactly one of --geometry and --mesh");
    if (!so.geometry.empty() && !(so.size > 0)) throw CLI::ValidationError("--geometry", "needs --size H");
    if (!so.mesh.empty() && so.size > 0) throw CLI::ValidationError("--size", "--size needs --geometry");
    for (size_t k = 1; k < so.lambdas.size(); ++k)
        if (!(so.lambdas[k] > so.lambdas[k - 1])) throw CLI::ValidationError("--lambdas", "λ must be strictly increasing");
}

std::vector<std::filesystem::path> write_sweep_outputs(const CommonOptions& co, const study::LambdaSweep& sweep,
                                                       const study::StudyProvenance& p) {
    io::OutputSet out;
    const auto h5 = out.stage(co.output_prefix + ".h5");
    study::write_lambda_sweep(h5, sweep, co.solver, p);
    if (co.pictures) {
        const auto cones = out.stage(co.output_prefix + ".cones.png");
        const std::string tool = app::helper_tool_path("madcones-study-plot");
        const std::string cmd = app::shell_quote(tool) + " " + app::shell_quote(h5.string()) + " --cones-png " +
                                app::shell_quote(cones.string()) + " > /dev/null";
        if (tool.empty() || std::system(cmd.c_str()) != 0) {
            std::cerr << "madcones-study: warning: plots not drawn ("
                      << (tool.empty() ? std::string("madcones-study-plot not found") : cmd)
                      << "); use --no-pictures to skip them\n";
            out.unstage(cones);
        }
    }
    out.commit();
    return out.committed();
}

int run_sweep(const SweepOptions& so, const CommonOptions& co) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!co.output_prefix.empty()) io::OutputSet::check_prefix(co.output_prefix);
    study::StudyProvenance p{kVersion, kGitHash, co.command_line, now_iso8601(), "", "", "", "none"};
    fem::SurfaceMesh mesh;
    if (!so.geometry.empty()) {
        const study::StudyGeometry g = study::study_geometry(so.geometry);
        p.source_kind = "gmsh";
        p.source = g.name;
        p.source_description = g.description + ", h = " + std::to_string(so.size);
        mesh = g.generate(so.size);
    } else {
        p.source_kind = "mesh";
        p.source = so.mesh;
        io::MeshReadReport report;
        mesh = io::read_mesh(so.mesh, &report);
        for (const auto& w : report.warnings)
            if (!co.quiet) std::cerr << "madcones-study: warning: " << w << "\n";
        p.source_description = std::to_string(mesh.num_vertices()) + " vertices, " +
                               std::to_string(mesh.num_triangles()) + " triangles (as read)";
    }
    study::check_options_fit(mesh, co.solver);
    if (!co.quiet)
        std::fprintf(stderr, "madcones-study: %zu values of λ on %s (%d vertices), variant %s, backend %s%s\n",
                     so.lambdas.size(), p.source.c_str(), mesh.num_vertices(), co.solver.variant.c_str(),
                     co.solver.backend.c_str(), co.solver.multires ? ", multires" : "");
    const auto progress = [&](int k, double lambda, const study::SolveRecord* r) {
        if (co.quiet) return;
        if (!r)
            std::fprintf(stderr, "  λ %-8g (%d)  solving …\n", lambda, k);
        else
            std::fprintf(stderr, "%s\n", study::format_sweep_line(k, *r).c_str());
    };
    const study::LambdaSweep result = study::run_lambda_sweep(mesh, so.lambdas, co.solver, progress);
    std::vector<std::filesystem::path> files;
    if (!co.output_prefix.empty() && co.writes_files) files = write_sweep_outputs(co, result, p);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& first = result.solves.front();
    std::printf("madcones-study lambda: %s, %d vertices, variant %s, backend %s\n", p.source.c_str(),
                first.unit_mesh.num_vertices(), first.variant.c_str(), first.backend.c_str());
    std::printf("%s", study::format_sweep_table(result).c_str());
    std::printf("  time        %.2f s in all\n", seconds);
    for (const auto& f : files) std::printf("  wrote       %s\n", f.c_str());
    bool converged = true;
    for (const auto& r : result.solves) converged = converged && r.converged;
    return converged ? 0 : 3;
}

// Two tessellations: two Gmsh sizes, or one mesh (Gmsh or input) and its midpoint refinement.
void check_regularizers_options(const LevelsOptions& lo) {
    if (lo.geometry.empty() == lo.mesh.empty())
        throw CLI::ValidationError("regularizers", "give exactly one of --geometry and --mesh");
    if (!lo.mesh.empty()) {
        if (!lo.sizes.empty() || lo.size > 0) throw CLI::ValidationError("--sizes", "--sizes/--size need --geometry");
        return;
    }
    if (lo.sizes.empty() == !(lo.size > 0))
        throw CLI::ValidationError("--geometry", "needs exactly one of --sizes H1,H2 and --size H");
    if (!lo.sizes.empty() && (lo.sizes.size() != 2 || !(lo.sizes[1] < lo.sizes[0])))
        throw CLI::ValidationError("--sizes", "needs two sizes, coarsest first");
}

int run_regularizers(LevelsOptions lo, const CommonOptions& co) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!co.output_prefix.empty()) io::OutputSet::check_prefix(co.output_prefix);
    study::StudyProvenance p{kVersion, kGitHash, co.command_line, now_iso8601(), "", "", "", ""};
    if (lo.sizes.empty()) lo.refinements = 1;
    std::vector<study::StudyLevel> tessellations = build_levels(lo, co, p);
    for (auto r : study::kComparedRegularizers) study::check_options_fit(tessellations.front().mesh, study::options_for(r, co.solver));
    if (!co.quiet)
        std::fprintf(stderr, "madcones-study: measure norm against L¹ function on 2 tessellations of %s (%s), λ = %g\n",
                     p.source.c_str(), p.source_kind.c_str(), co.solver.lambda);
    const auto progress = [&](int t, study::ComparedRegularizer reg, const study::SolveRecord* r) {
        if (co.quiet) return;
        if (!r)
            std::fprintf(stderr, "  tessellation %d  %-12s  solving …\n", t, study::regularizer_key(reg).c_str());
        else
            std::fprintf(stderr, "%s\n", study::format_comparison_line(t, reg, *r).c_str());
    };
    const study::RegularizerComparison result = study::run_regularizer_comparison(std::move(tessellations), co.solver, progress);
    std::vector<std::filesystem::path> files;
    if (!co.output_prefix.empty() && co.writes_files) {
        io::OutputSet out;
        const auto h5 = out.stage(co.output_prefix + ".h5");
        study::write_regularizer_comparison(h5, result, co.solver, p);
        if (co.pictures) {
            const auto png = out.stage(co.output_prefix + ".regularizers.png");
            const std::string tool = app::helper_tool_path("madcones-study-plot");
            const std::string cmd = app::shell_quote(tool) + " " + app::shell_quote(h5.string()) + " --regularizers-png " +
                                    app::shell_quote(png.string()) + " > /dev/null";
            if (tool.empty() || std::system(cmd.c_str()) != 0) {
                std::cerr << "madcones-study: warning: plots not drawn ("
                          << (tool.empty() ? std::string("madcones-study-plot not found") : cmd)
                          << "); use --no-pictures to skip them\n";
                out.unstage(png);
            }
        }
        out.commit();
        files = out.committed();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("madcones-study regularizers: %s (%s), λ = %g\n", p.source.c_str(), p.source_kind.c_str(), co.solver.lambda);
    std::printf("%s", study::format_comparison_table(result).c_str());
    std::printf("  time        %.2f s in all\n", seconds);
    for (const auto& f : files) std::printf("  wrote       %s\n", f.c_str());
    bool converged = true;
    for (const auto& runs : result.runs)
        for (const auto& run : runs) converged = converged && run.record.converged;
    return converged ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
    const bool writes_files = app::report_from_rank_zero_only();  // under mpirun: rank 0 reports
    // CLI11 would only say "A subcommand is required" for a misspelt mode.
    const std::vector<std::string> modes{"levels", "lambda", "regularizers"};
    if (argc > 1 && argv[1][0] != '-' && std::find(modes.begin(), modes.end(), argv[1]) == modes.end()) {
        std::cerr << "madcones-study: error: unknown mode '" << argv[1] << "' (modes: " << app::join(modes)
                  << "; see madcones-study --help)\n";
        return 2;
    }
    CommonOptions co;
    co.writes_files = writes_files;
    for (int i = 0; i < argc; ++i) co.command_line += (i ? " " : "") + std::string(argv[i]);
    LevelsOptions lo;

    CLI::App cli{"madcones-study: research workflows over the madcones cone solver.", "madcones-study"};
    cli.set_version_flag("--version", app::version_text("madcones-study"), "print the version, git commit and library versions");
    cli.require_subcommand(1);
    cli.footer("Run 'madcones-study MODE --help' for the options of a mode (doc/study.md).");
    CLI::App* levels = cli.add_subcommand("levels", "mesh-independence study: the same problem on finer and finer meshes");
    levels->footer(
        "Examples:\n"
        "  madcones-study levels --geometry sphere-cap --sizes 0.2,0.1,0.05,0.025 --variant dirichlet --output out/cap\n"
        "  madcones-study levels --geometry torus --size 0.2 --refinements 3 --output out/torus\n"
        "  madcones-study levels --mesh cow.off --refinements 2 --multires --output out/cow\n"
        "Gmsh levels are independent meshes of the exact surface; refined levels are nested, their\n"
        "new midpoints projected onto the exact surface for --geometry (unless --no-projection) and\n"
        "left on the input's flat triangles for --mesh (every level is then the same surface).\n"
        "Exit status: 0 success, 1 error, 2 invalid options, 3 some level did not converge (file written).");
    levels->add_option("-g,--geometry", lo.geometry, "Gmsh geometry: " + app::join(study::study_geometry_names()))
        ->check(CLI::IsMember(study::study_geometry_names()));
    levels->add_option("-m,--mesh", lo.mesh, "input mesh (.obj .off .ply .stl .msh), refined --refinements times");
    levels->add_option("--sizes", lo.sizes, "Gmsh target edge lengths, coarsest first (e.g. 0.2,0.1,0.05)")
        ->delimiter(',')
        ->check(app::PositiveFinite);
    levels->add_option("--size", lo.size, "Gmsh target edge length of the base mesh to refine")->check(app::PositiveFinite);
    levels->add_option("-r,--refinements", lo.refinements, "midpoint refinements of the base mesh (levels = K + 1)")
        ->check(CLI::Range(0, 8));
    levels->add_flag_callback("--no-projection", [&lo] { lo.project = false; },
                              "--geometry with --refinements: keep new midpoints on the flat triangles");
    add_solver_options(*levels, co.solver);
    add_output_options(*levels, co);

    SweepOptions so;
    CLI::App* sweep = cli.add_subcommand("lambda", "λ sweep: cones, energy and total angle against λ on one mesh");
    sweep->footer(
        "Examples:\n"
        "  madcones-study lambda --mesh cow.off --lambdas 0.05,0.1,0.2,0.5,1,2 --output out/cow-lambda\n"
        "  madcones-study lambda --geometry bumpy-disc --size 0.03 --lambdas 0.02,0.05,0.1,0.2 --variant dirichlet\n"
        "Every λ is an independent certified solve; cones of consecutive λ are matched by nearest point.\n"
        "Exit status: 0 success, 1 error, 2 invalid options, 3 some solve did not converge (file written).");
    sweep->add_option("-g,--geometry", so.geometry, "Gmsh geometry: " + app::join(study::study_geometry_names()))
        ->check(CLI::IsMember(study::study_geometry_names()));
    sweep->add_option("--size", so.size, "Gmsh target edge length for --geometry")->check(app::PositiveFinite);
    sweep->add_option("-m,--mesh", so.mesh, "input mesh (.obj .off .ply .stl .msh)");
    sweep->add_option("--lambdas", so.lambdas, "λ values, increasing (e.g. 0.05,0.1,0.2,0.5,1)")
        ->delimiter(',')
        ->check(app::PositiveFinite)
        ->required();
    add_solver_options(*sweep, co.solver, false);
    add_output_options(*sweep, co);
    LevelsOptions ro;
    CLI::App* regs = cli.add_subcommand("regularizers", "Fig. 8: measure norm against the L¹-function norm on two tessellations");
    regs->footer(
        "Examples:\n"
        "  madcones-study regularizers --geometry cube --sizes 0.1,0.07 --output out/fig8\n"
        "  madcones-study regularizers --geometry cube --size 0.1 --output out/fig8-nested\n"
        "  madcones-study regularizers --mesh eight.off --output out/eight-fig8\n"
        "Tessellations: two Gmsh meshes (--sizes), or one mesh and its midpoint refinement (--size, projected\n"
        "onto the exact surface unless --no-projection; --mesh: left flat). Closed surfaces only. The measure\n"
        "norm is variant 'closed' with --backend; the L¹ function is variant 'l1-foil' on the unreduced backend.\n"
        "Exit status: 0 success, 1 error, 2 invalid options, 3 some solve did not converge (file written).");
    regs->add_option("-g,--geometry", ro.geometry, "Gmsh geometry: " + app::join(study::study_geometry_names()))
        ->check(CLI::IsMember(study::study_geometry_names()));
    regs->add_option("-m,--mesh", ro.mesh, "input mesh (.obj .off .ply .stl .msh); the second tessellation is its midpoint refinement");
    regs->add_option("--sizes", ro.sizes, "two Gmsh target edge lengths, coarsest first")->delimiter(',')->check(app::PositiveFinite);
    regs->add_option("--size", ro.size, "Gmsh target edge length; the second tessellation is its midpoint refinement")
        ->check(app::PositiveFinite);
    regs->add_flag_callback("--no-projection", [&ro] { ro.project = false; }, "--size: keep new midpoints on the flat triangles");
    regs->add_option("-l,--lambda", co.solver.lambda, "sparsity weight λ > 0 on the unit-area mesh")
        ->check(app::PositiveFinite)
        ->capture_default_str();
    {
        std::vector<std::string> backends = control::backend_names();
        backends.insert(backends.begin(), "auto");
        regs->add_option("-b,--backend", co.solver.backend, "linear solver of the measure norm: " + app::join(backends))
            ->check(CLI::IsMember(backends))
            ->capture_default_str();
    }
    regs->add_option("-s,--steps", co.solver.steps, "Moreau–Yosida steps N: γ = 10⁰ … 10⁻ᴺ")->check(CLI::Range(0, 30))->capture_default_str();
    regs->add_option("--cone-tolerance", co.solver.cone_tolerance, "|μ| above this is in the support")
        ->check(app::PositiveFinite)
        ->capture_default_str();
    add_output_options(*regs, co);
    try {
        cli.parse(argc, argv);
        if (levels->parsed()) check_levels_options(lo);
        if (sweep->parsed()) check_sweep_options(so);
        if (regs->parsed()) check_regularizers_options(ro);
    } catch (const CLI::CallForHelp& e) {
        return cli.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return cli.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return cli.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "madcones-study: error: " << e.what() << " (see madcones-study --help)\n";
        return 2;
    }
    try {
        // PETSc reads its options from PETSC_OPTIONS here (no "--" pass-through in the study app).
        std::unique_ptr<control::PetscSession> petsc;
        if (co.solver.backend == "petsc") petsc = std::make_unique<control::PetscSession>();
        if (regs->parsed()) return run_regularizers(ro, co);
        return levels->parsed() ? run_levels(lo, co) : run_sweep(so, co);
    } catch (const std::exception& e) {
        std::cerr << "madcones-study: error: " << e.what() << "\n";
        return 1;
    }
}
