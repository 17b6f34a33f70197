// The cone problem on real meshes with every linear-solver backend in one run, against the
// lower bound of conventions.md §5: one sparse Cholesky factorisation + solve of the Poisson matrix
// (L_II on meshes with boundary, L with one vertex grounded on closed meshes).
//
// Per mesh (read, scaled to unit area, problem "auto", λ = 0.5, default schedule N = 10):
//   1. problems::solve_cones with each backend (cholmod, eigen, petsc serial): linear solves,
//      convex-solve seconds, seconds inside the backend, post-processing (cone extraction,
//      merging, re-optimisation), objective and its agreement between backends (and with the
//      conventions.md §4 reference where there is one), time ratio backend / cholmod;
//   2. the same solve with an instrumented copy of the CHOLMOD backend, which splits the time
//      into forming K, symbolic analysis, per-step reduction, numeric factorisation, triangular
//      solves and recovery, and the engine's own work outside the backend;
//   3. one CHOLMOD factorisation + solve of L_II (or grounded L) and of the engine's reduced
//      matrix K = A W⁻¹ Aᵀ (grounded likewise): times, factor fill and flop counts, and the
//      ratios full solve / one Cholesky of L and Cholesky(K) / Cholesky(L);
//   4. (meshes up to --stage2-max-vertices) the convex solve with an empty γ schedule (Stage II
//      from zero alone), iterations capped at --stage2-max-iterations, to measure what the
//      continuation buys (paper §5.2: about 10×).
//
// A backend name with the suffix "+multires" (e.g. lowrank+multires) runs the same backend under
// the coarse-to-fine solver (problems::solve_cones_multires, 4 levels); the name "pdap" runs the
// active-point solver (control/active_point.hpp) instead of SSN. Every run's peak RSS is
// measured on its own (VmHWM reset before it), and a last table compares each run's whole
// solve_cones time with the eigen baseline and with one Cholesky of L (issue 6's yardsticks).
//
// Timings are medians over up to --reps repetitions (fewer if a measurement exceeds --budget
// seconds in total; the count used is printed). Prints Markdown tables and one JSON line per
// measurement (lines starting with '{').
//
//   bench_backends [--backends cholmod,eigen,petsc,lowrank,lowrank+multires,pdap] [--lambda 0.5] [--reps 3] [--budget 60]
//                  [--stage2-max-vertices 20000] [--stage2-max-iterations 200] [--no-breakdown]
//                  [--no-stage2] [--history] [--refine K] [--intermediate-tolerance ETA] [MESH...]
//   --refine K: solve each mesh after K rounds of 1→4 midpoint refinement (≥ 1M faces from
//   bunny00 with K = 2).
//   --intermediate-tolerance ETA: the inexact continuation's tolerance for every run (default
//   SolverOptions'; 0 solves every γ exactly, the paper's Algorithm 1).
#include <Eigen/CholmodSupport>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "control/backend_factory.hpp"
#include "control/petsc_backend.hpp"
#include "control/reduced_system.hpp"
#include "control/semismooth_newton.hpp"
#include "fem/geometry.hpp"
#include "fem/partition.hpp"
#include "fem/refinement.hpp"
#include "fem/topology.hpp"
#include "io/read_mesh.hpp"
#include "problems/cones/cone_solver.hpp"
#include "problems/cones/multires.hpp"
#include "problems/cones/variant_factory.hpp"

using namespace madcones;
namespace fs = std::filesystem;
using control::SparseMatrix;
using control::Vector;
using Cholmod = Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower>;

namespace {

// ---------------------------------------------------------------------------------------------
// Default meshes.

std::vector<fs::path> cgal_dirs() {
    std::vector<fs::path> d;
    if (const char* e = std::getenv("MADCONES_CGAL_MESHES")) d.emplace_back(e);
#ifdef MADCONES_CGAL_MESHES_DIR
    if (std::string(MADCONES_CGAL_MESHES_DIR).size()) d.emplace_back(MADCONES_CGAL_MESHES_DIR);
#endif
    d.emplace_back(fs::path(MADCONES_SOURCE_DIR) / ".data/cgal/data/meshes");
    d.emplace_back("/tmp/cgal/data/meshes");
    return d;
}

std::vector<fs::path> default_meshes() {
    std::vector<fs::path> out;
    for (const char* name : {"cow.off", "homer.off", "lion-head.off"}) {
        fs::path found;
        for (const fs::path& d : cgal_dirs())
            if (fs::exists(d / name)) {
                found = d / name;
                break;
            }
        if (found.empty()) {
            std::printf("note: CGAL mesh %s not found (looked in $MADCONES_CGAL_MESHES, %s/.data/cgal/data/meshes, "
                        "/tmp/cgal/data/meshes); unpack it with\n"
                        "      mkdir -p /tmp/cgal && tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C /tmp/cgal\n",
                        name, MADCONES_SOURCE_DIR);
            continue;
        }
        out.push_back(found);
    }
    return out;
}

// conventions.md §4 reference objectives (unit area, lumped mass, λ = 0.5, N = 10).
std::optional<double> reference_objective(const std::string& file, double lambda) {
    if (lambda != 0.5) return std::nullopt;
    static const std::map<std::string, double> ref = {
        {"cow.off", 8.1705759129},   {"bull.off", 8.5734870834},     {"homer.off", 6.7274339373},
        {"knot.off", 0.1327113996},  {"elephant.off", 13.504052041}, {"lion-head.off", 1.8867302903},
    };
    const auto it = ref.find(file);
    if (it == ref.end()) return std::nullopt;
    return it->second;
}

// ---------------------------------------------------------------------------------------------
// Instrumented copy of control::CholmodBackend (same algorithm, same CHOLMOD class), with a
// timer around each part of a step.

struct BackendTimes {
    double form_K = 0, analyze = 0;                          // setup()
    double reduce = 0, factorize = 0, triangular = 0, recover = 0;  // summed over solve()s
    int solves = 0;
    double lnz = 0, flops = 0;
    long nnz_K = 0;
    int ordering = -1;
    double per_step() const { return reduce + factorize + triangular + recover; }
};

class TimedCholmodBackend : public control::LinearSolverBackend {
public:
    std::string name() const override { return "cholmod-timed"; }
    void setup(const control::ControlProblem& problem) override {
        times_ = {};
        times_.form_K = bench::time_once([&] { reduced_ = std::make_unique<control::ReducedSystem>(problem); });
        times_.analyze = bench::time_once([&] { cholesky_.analyzePattern(reduced_->pattern()); });
        if (cholesky_.info() != Eigen::Success) throw std::runtime_error("cholmod-timed: symbolic analysis failed");
        const cholmod_common& c = cholesky_.cholmod();
        times_.lnz = c.lnz;
        times_.flops = c.fl;
        times_.ordering = c.method[c.selected].ordering;
        times_.nnz_K = reduced_->pattern().nonZeros();
    }
    control::NewtonStep solve(const control::NewtonSystem& system) override {
        std::optional<control::ReducedSystem::Reduced> reduced;
        times_.reduce += bench::time_once([&] { reduced = reduced_->reduce(system); });
        times_.factorize += bench::time_once([&] { cholesky_.factorize(reduced->matrix); });
        if (cholesky_.info() != Eigen::Success)
            throw std::runtime_error("cholmod-timed: the reduced Newton matrix is not positive definite");
        Vector dphi;
        times_.triangular += bench::time_once([&] { dphi = cholesky_.solve(reduced->rhs); });
        control::NewtonStep step;
        times_.recover += bench::time_once([&] { step = reduced_->recover(system, dphi); });
        ++times_.solves;
        return step;
    }
    const BackendTimes& times() const { return times_; }

private:
    std::unique_ptr<control::ReducedSystem> reduced_;
    Cholmod cholesky_;
    BackendTimes times_;
};

// Wraps any backend to time its setup() separately from its solve()s.
class SetupTimer : public control::LinearSolverBackend {
public:
    explicit SetupTimer(control::LinearSolverBackend& inner) : inner_(inner) {}
    std::string name() const override { return inner_.name(); }
    void setup(const control::ControlProblem& p) override {
        const double t = bench::time_once([&] { inner_.setup(p); });
        if (setups++ == 0) first_setup_seconds = t;
    }
    control::NewtonStep solve(const control::NewtonSystem& s) override { return inner_.solve(s); }
    std::vector<std::pair<std::string, double>> counters() const override { return inner_.counters(); }
    double first_setup_seconds = 0;  // the convex solve's (later ones: re-optimisation)
    int setups = 0;

private:
    control::LinearSolverBackend& inner_;
};

const char* ordering_name(int o) {
    switch (o) {
        case CHOLMOD_NATURAL: return "natural";
        case CHOLMOD_GIVEN: return "given";
        case CHOLMOD_AMD: return "AMD";
        case CHOLMOD_METIS: return "METIS";
        case CHOLMOD_NESDIS: return "NESDIS";
        case CHOLMOD_COLAMD: return "COLAMD";
        default: return "?";
    }
}

// ---------------------------------------------------------------------------------------------
// One Cholesky factorisation + solve of a matrix, from scratch (symbolic included) and
// numeric only.

struct CholeskyTiming {
    int n = 0;
    long nnz = 0;
    double lnz = 0, flops = 0;
    int ordering = -1;
    double analyze = 0, factorize = 0, solve = 0;  // medians
    double full() const { return analyze + factorize + solve; }
    double numeric() const { return factorize + solve; }
    int reps = 0;
};

// ordering < 0: CHOLMOD's default choice (AMD, METIS tried only if AMD's fill is poor), as in
// the engine; otherwise that one ordering (CHOLMOD_AMD, CHOLMOD_METIS, ...).
CholeskyTiming time_cholesky(const SparseMatrix& A, int reps, double budget, int ordering = -1) {
    CholeskyTiming t;
    t.n = static_cast<int>(A.rows());
    t.nnz = A.nonZeros();
    const Vector rhs = Vector::Ones(t.n);
    std::vector<double> ta, tf, ts;
    double spent = 0;
    for (int r = 0; r < reps && (r == 0 || spent < budget); ++r) {
        Cholmod chol;  // fresh object: nothing cached between repetitions
        if (ordering >= 0) {
            chol.cholmod().nmethods = 1;
            chol.cholmod().method[0].ordering = ordering;
            chol.cholmod().postorder = 1;
        }
        ta.push_back(bench::time_once([&] { chol.analyzePattern(A); }));
        tf.push_back(bench::time_once([&] { chol.factorize(A); }));
        if (chol.info() != Eigen::Success) throw std::runtime_error("Cholesky failed (matrix not positive definite)");
        Vector x;
        ts.push_back(bench::time_once([&] { x = chol.solve(rhs); }));
        const cholmod_common& c = chol.cholmod();
        t.lnz = c.lnz;
        t.flops = c.fl;
        t.ordering = c.method[c.selected].ordering;
        spent += ta.back() + tf.back() + ts.back();
        t.reps = r + 1;
    }
    t.analyze = bench::median(ta);
    t.factorize = bench::median(tf);
    t.solve = bench::median(ts);
    return t;
}

// Removes index g (grounds it): the kernel of a closed surface's L.
SparseMatrix ground(const SparseMatrix& A, int g) {
    std::vector<char> flag(A.rows(), 0);
    flag[g] = 1;
    return fem::VertexPartition(static_cast<int>(A.rows()), flag).blocks(A).II;
}

// ---------------------------------------------------------------------------------------------

struct BackendRun {
    std::string backend;
    bool ok = false;
    std::string error;
    int reps = 0;
    int linear_solves = 0, reopt_solves = 0;
    double convex_seconds = 0;    // control::solve (median)
    double backend_seconds = 0;   // of which in backend solve() calls (median)
    double setup_seconds = 0;     // backend setup() of the convex solve (median)
    double total_seconds = 0;     // solve_cones (median)
    double objective = 0, gap = 0;
    bool converged = false;
    int cones = 0;
    std::string description;
    std::vector<std::pair<std::string, double>> counters;  // the backend's, convex solve
    double peak_mib = 0;          // peak RSS during the run (first repetition)
    int all_level_solves = 0;     // +multires: linear solves on every level (else = linear_solves)
};

// "lowrank+multires" → backend lowrank under the coarse-to-fine solver; "pdap" → the
// active-point method (which factorises A itself: the backend is not used).
struct RunKind {
    std::string backend;
    bool multires = false;
    std::string method = "ssn";
};
RunKind parse_run_name(std::string name) {
    RunKind kind;
    const std::string suffix = "+multires";
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
        name.resize(name.size() - suffix.size());
        kind.multires = true;
    }
    if (name == "pdap") {
        kind.method = "pdap";
        name = "cholmod";
    }
    kind.backend = name;
    return kind;
}

std::string per_gamma_solves(const control::SolveResult& s) {
    // "γ=1:3 0.1:2 ... II:1": linear solves per stage.
    std::vector<std::pair<double, int>> counts;
    for (const auto& rec : s.history) {
        if (rec.step_length == 0) continue;  // a stage's last record: no step taken from it
        if (counts.empty() || counts.back().first != rec.gamma) counts.push_back({rec.gamma, 0});
        ++counts.back().second;
    }
    std::string out;
    for (const auto& [g, c] : counts) {
        char buf[48];
        if (g == 0)
            std::snprintf(buf, sizeof buf, "%sII:%d", out.empty() ? "" : " ", c);
        else
            std::snprintf(buf, sizeof buf, "%s%g:%d", out.empty() ? "" : " ", g, c);
        out += buf;
    }
    return out;
}

int usage(const char* argv0) {
    std::fprintf(stderr,
                 "usage: %s [--backends cholmod,eigen,petsc,lowrank,lowrank+multires,…] [--lambda L] [--reps R] [--budget S]\n"
                 "          [--stage2-max-vertices N] [--stage2-max-iterations K] [--no-breakdown] [--no-stage2]\n"
                 "          [--history] [--refine K] [--intermediate-tolerance ETA] [MESH...]\n",
                 argv0);
    return 2;
}

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    size_t start = 0;
    while (start <= s.size()) {
        const size_t end = std::min(s.find(',', start), s.size());
        if (end > start) out.push_back(s.substr(start, end - start));
        start = end + 1;
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> backends = {"cholmod", "eigen", "petsc"};
    double lambda = 0.5, budget = 60;
    int reps = 3, stage2_max_vertices = 20000, stage2_max_iterations = 200;
    bool breakdown = true, stage2 = true, history = false;
    int refine = 0;
    double intermediate_tolerance = control::SolverOptions{}.intermediate_tolerance;  // 0: every γ exactly
    std::vector<fs::path> meshes;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool has = i + 1 < argc;
        if (a == "--backends" && has) backends = split(argv[++i]);
        else if (a == "--lambda" && has) lambda = std::atof(argv[++i]);
        else if (a == "--reps" && has) reps = std::max(1, std::atoi(argv[++i]));
        else if (a == "--budget" && has) budget = std::atof(argv[++i]);
        else if (a == "--stage2-max-vertices" && has) stage2_max_vertices = std::atoi(argv[++i]);
        else if (a == "--stage2-max-iterations" && has) stage2_max_iterations = std::atoi(argv[++i]);
        else if (a == "--refine" && has) refine = std::max(0, std::atoi(argv[++i]));
        else if (a == "--intermediate-tolerance" && has) intermediate_tolerance = std::atof(argv[++i]);
        else if (a == "--no-breakdown") breakdown = false;
        else if (a == "--no-stage2") stage2 = false;
        else if (a == "--history") history = true;
        else if (a == "-h" || a == "--help") return usage(argv[0]);
        else if (!a.empty() && a[0] == '-') return usage(argv[0]);
        else meshes.emplace_back(a);
    }
    for (const auto& b : backends) {
        try {
            (void)control::make_backend(parse_run_name(b).backend);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "bench_backends: %s\n", e.what());
            return 2;
        }
    }
    if (meshes.empty()) meshes = default_meshes();
    if (meshes.empty()) {
        std::fprintf(stderr, "bench_backends: no meshes (give paths as arguments)\n");
        return 1;
    }
    std::printf("bench_backends: λ = %g, up to %d repetitions (budget %g s per measurement), load average %.2f\n",
                lambda, reps, budget, bench::load_average());

    std::string t_solve, t_breakdown, t_chol, t_order, t_stage2, t_floor;  // Markdown table bodies
    int status = 0;
    char line[1024];
    for (const fs::path& path : meshes) {
        const std::string name = bench::stem(path) + (refine ? " (refined " + std::to_string(refine) + "×)" : std::string());
        if (!fs::exists(path)) {
            std::fprintf(stderr, "bench_backends: mesh file not found: %s (skipped)\n", path.c_str());
            status = 1;
            continue;
        }
        fem::SurfaceMesh mesh;
        try {
            io::MeshReadReport report;
            mesh = io::read_mesh(path, &report);
            for (const auto& w : report.warnings) std::printf("  read_mesh warning: %s\n", w.c_str());
        } catch (const std::exception& e) {
            std::fprintf(stderr, "bench_backends: %s (skipped)\n", e.what());
            status = 1;
            continue;
        }
        // Midpoint-refined copies (1→4 per round) for the ≥ 1M-face measurements: the same
        // piecewise-flat surface, so the optimum barely changes while the mesh grows.
        for (int k = 0; k < refine; ++k) {
            const fem::Topology t(mesh.triangles, mesh.num_vertices());
            mesh = fem::refine_uniformly(mesh, t).mesh;
        }
        fem::normalize_to_unit_area(mesh);
        const fem::Topology top(mesh.triangles, mesh.num_vertices());
        const fem::MeshGeometry geo(mesh, top);
        problems::ConeSettings settings;
        settings.lambda = lambda;
        std::unique_ptr<problems::ConeProblem> problem;
        const double t_build = bench::time_once([&] {
            (void)geo.cotan_laplacian();
            (void)geo.lumped_mass();
            (void)geo.angle_defect();
            problem = problems::make_cone_problem("auto", geo, settings);
        });
        const control::ControlProblem& cp = problem->control_problem();
        const int V = mesh.num_vertices(), F = mesh.num_triangles();
        std::printf("\n== %s: %d vertices, %d triangles, χ = %d, variant %s, %d unknowns (problem built in %.3f s)\n",
                    name.c_str(), V, F, top.euler_characteristic(), problem->variant().c_str(), cp.size(), t_build);
        std::fflush(stdout);
        const auto ref = reference_objective(name, lambda);

        // --- 1. every backend ----------------------------------------------------------------
        std::vector<BackendRun> runs;
        std::optional<control::SolveResult> cholmod_result;
        for (const std::string& bname : backends) {
            BackendRun run;
            run.backend = bname;
            std::vector<double> conv, inb, setup, total;
            try {
                double spent = 0;
                for (int r = 0; r < reps && (r == 0 || spent < budget); ++r) {
                    const RunKind kind = parse_run_name(bname);
                    const bool multires = kind.multires;
                    auto backend = control::make_backend(kind.backend);
                    SetupTimer timed(*backend);
                    problems::ConeSolveOptions opt;
                    opt.method = kind.method;
                    opt.solver.intermediate_tolerance = intermediate_tolerance;
                    problems::ConeResult res;
                    problems::MultiresReport levels;
                    bench::reset_peak_rss();
                    const double t = bench::time_once([&] {
                        res = multires ? problems::solve_cones_multires(*problem, timed, opt, 4, &levels)
                                       : problems::solve_cones(*problem, timed, opt);
                    });
                    if (r == 0) run.peak_mib = bench::peak_rss_since_reset_mib();
                    run.all_level_solves = multires ? levels.total_linear_solves() : res.solve.linear_solves;
                    spent += t;
                    total.push_back(t);
                    conv.push_back(res.solve.seconds);
                    inb.push_back(res.solve.solve_seconds);
                    setup.push_back(timed.first_setup_seconds);
                    run.linear_solves = res.solve.linear_solves;
                    run.reopt_solves = res.reoptimization_linear_solves;
                    run.objective = res.objective();
                    run.gap = res.solve.certificate.gap;
                    run.converged = res.solve.converged;
                    run.cones = static_cast<int>(res.raw.cones.size());
                    run.counters = res.solve.backend_counters;
                    run.reps = r + 1;
                    if (auto* pb = dynamic_cast<control::PetscBackend*>(backend.get()))
                        run.description = pb->solver_description();
                    if (r == 0) {
                        std::printf("  %-8s %s, %d linear solves (%s), re-optimisation %d solves, %.3f s\n",
                                    bname.c_str(), res.solve.converged ? "converged" : "NOT CONVERGED",
                                    res.solve.linear_solves, per_gamma_solves(res.solve).c_str(),
                                    res.reoptimization_linear_solves, t);
                        if (history)
                            for (const auto& h : res.solve.history)
                                std::printf("    stage %d γ=%-6g it %2d  res %.2e %.2e %.2e  |A+|=%d |A-|=%d  "
                                            "changes %d  step %.2e α=%g  solve %.4f s  t=%.3f s\n",
                                            h.stage, h.gamma, h.iteration, h.r_state, h.r_adjoint, h.r_control,
                                            h.num_positive, h.num_negative, h.changes, h.step_norm, h.step_length,
                                            h.solve_seconds, h.elapsed);
                        std::fflush(stdout);
                        if (multires) std::printf("%s", levels.summary().c_str());
                        if (bname == "cholmod") cholmod_result = res.solve;
                    }
                }
                run.ok = true;
            } catch (const std::exception& e) {
                run.error = e.what();
                std::printf("  %-8s FAILED: %s\n", bname.c_str(), e.what());
                status = 1;
            }
            run.convex_seconds = bench::median(conv);
            run.backend_seconds = bench::median(inb);
            run.setup_seconds = bench::median(setup);
            run.total_seconds = bench::median(total);
            runs.push_back(run);
        }
        const BackendRun* base = nullptr;
        for (const auto& r : runs)
            if (r.ok && r.backend == "cholmod") base = &r;
        for (const auto& r : runs) {
            if (!r.ok) {
                std::snprintf(line, sizeof line, "| %s | %d | %s | FAILED: %s |||||||||\n", name.c_str(), F,
                              r.backend.c_str(), r.error.c_str());
                t_solve += line;
                bench::JsonLine()
                    .add("benchmark", "backends")
                    .add("mesh", name)
                    .add("backend", r.backend)
                    .add("ok", false)
                    .add("error", r.error)
                    .print();
                continue;
            }
            const double rel = base ? std::abs(r.objective - base->objective) / std::abs(base->objective) : std::nan("");
            const double rel_ref = ref ? std::abs(r.objective - *ref) / std::abs(*ref) : std::nan("");
            const double ratio = base ? r.convex_seconds / base->convex_seconds : std::nan("");
            char refbuf[32] = "–";
            if (ref) std::snprintf(refbuf, sizeof refbuf, "%.1e", rel_ref);
            std::snprintf(line, sizeof line,
                          "| %s | %d | %s | %d | %.3f | %.3f (%.0f%%) | %.3f | %.3f | %.10g | %.1e | %s | %.2f |\n",
                          name.c_str(), F, r.backend.c_str(), r.linear_solves, r.convex_seconds, r.backend_seconds,
                          100 * r.backend_seconds / r.convex_seconds, r.setup_seconds,
                          r.total_seconds - r.convex_seconds, r.objective, rel, refbuf, ratio);
            t_solve += line;
            bench::JsonLine j;
            j.add("benchmark", "backends")
                .add("mesh", name)
                .add("vertices", V)
                .add("triangles", F)
                .add("variant", problem->variant())
                .add("backend", r.backend)
                .add("ok", true)
                .add("reps", r.reps)
                .add("converged", r.converged)
                .add("linear_solves", r.linear_solves)
                .add("reoptimization_linear_solves", r.reopt_solves)
                .add("seconds", r.convex_seconds)
                .add("backend_seconds", r.backend_seconds)
                .add("setup_seconds", r.setup_seconds)
                .add("solve_cones_seconds", r.total_seconds)
                .add("objective", r.objective)
                .add("duality_gap", r.gap)
                .add("cones", r.cones)
                .add("objective_rel_diff_vs_cholmod", rel)
                .add("objective_rel_diff_vs_reference", rel_ref)
                .add("seconds_ratio_vs_cholmod", ratio);
            if (!r.description.empty()) j.add("solver", r.description);
            for (const auto& [key, value] : r.counters) j.add(key, value);
            j.add("peak_rss_mib", r.peak_mib).add("linear_solves_all_levels", r.all_level_solves);
            j.print();
        }

        // --- 2. instrumented CHOLMOD breakdown ------------------------------------------------
        if (breakdown) {
            try {
                TimedCholmodBackend timed;
                const control::SolveResult s = control::solve(cp, timed, control::SolverOptions{});
                const BackendTimes& bt = timed.times();
                const double engine = s.seconds - bt.form_K - bt.analyze - bt.per_step();
                std::snprintf(line, sizeof line,
                              "| %s | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f (%.0f%%) |\n",
                              name.c_str(), s.linear_solves, s.seconds, bt.form_K, bt.analyze, bt.reduce, bt.factorize,
                              bt.triangular, bt.recover, bt.factorize / std::max(1, bt.solves), engine,
                              100 * engine / s.seconds);
                t_breakdown += line;
                bench::JsonLine()
                    .add("benchmark", "cholmod_breakdown")
                    .add("mesh", name)
                    .add("vertices", V)
                    .add("linear_solves", s.linear_solves)
                    .add("seconds", s.seconds)
                    .add("form_K", bt.form_K)
                    .add("analyze", bt.analyze)
                    .add("reduce", bt.reduce)
                    .add("factorize", bt.factorize)
                    .add("triangular_solve", bt.triangular)
                    .add("recover", bt.recover)
                    .add("engine_outside_backend", engine)
                    .add("nnz_K", bt.nnz_K)
                    .add("lnz_K", bt.lnz)
                    .add("flops_K", bt.flops)
                    .add("ordering", ordering_name(bt.ordering))
                    .print();
            } catch (const std::exception& e) {
                std::printf("  breakdown FAILED: %s\n", e.what());
                status = 1;
            }
        }

        // --- 3. the lower bound: one Cholesky of L_II / grounded L, and of K -----------------
        try {
            const bool closed = cp.kernel.has_value();
            const SparseMatrix L = closed ? ground(cp.A, 0) : cp.A;  // A = L_II for the Dirichlet variant
            SparseMatrix K = (cp.A * cp.W.cwiseInverse().asDiagonal() * SparseMatrix(cp.A.transpose())).pruned(0.0, 0.0);
            if (closed) K = ground(K, 0);
            // The floor is the denominator of every ratio and takes a fraction of a second: its
            // median over at least floor_reps repetitions, so that one unlucky measurement on a
            // shared machine does not move every ratio of the table (seen: 0.08 – 0.2 s on one mesh).
            const int floor_reps = std::max(reps, 7);
            const CholeskyTiming cl = time_cholesky(L, floor_reps, budget);
            const CholeskyTiming ck = time_cholesky(K, floor_reps, budget);
            const CholeskyTiming ck_metis = time_cholesky(K, floor_reps, budget, CHOLMOD_METIS);
            std::snprintf(line, sizeof line, "| %s | K | %d | %.3g / %.3g | %.3g / %.3g | %.4f / %.4f | %.2f |\n",
                          name.c_str(), ck.n, ck.lnz, ck_metis.lnz, ck.flops, ck_metis.flops, ck.numeric(),
                          ck_metis.numeric(), ck_metis.numeric() / ck.numeric());
            t_order += line;
            // L too: the active-point solver's one factor, whose solves are its whole cost.
            const CholeskyTiming cl_metis = time_cholesky(L, floor_reps, budget, CHOLMOD_METIS);
            std::snprintf(line, sizeof line, "| %s | L | %d | %.3g / %.3g | %.3g / %.3g | %.4f / %.4f | %.2f |\n",
                          name.c_str(), cl.n, cl.lnz, cl_metis.lnz, cl.flops, cl_metis.flops, cl.numeric(),
                          cl_metis.numeric(), cl_metis.numeric() / cl.numeric());
            t_order += line;
            const double full = base ? base->convex_seconds : std::nan("");
            std::snprintf(line, sizeof line,
                          "| %s | %s | %d | %ld / %ld | %.3g / %.3g | %.3g / %.3g | %s | %.4f (%.4f) | %.4f (%.4f) | %.1f | "
                          "%.0f | %.0f |\n",
                          name.c_str(), closed ? "L, 1 grounded" : "L_II", cl.n, cl.nnz, ck.nnz, cl.lnz, ck.lnz,
                          cl.flops, ck.flops, ordering_name(cl.ordering), cl.full(), cl.numeric(), ck.full(),
                          ck.numeric(), ck.full() / cl.full(), full / cl.full(), full / ck.full());
            t_chol += line;
            // Issue 6's yardsticks for every run: speed-up over the eigen baseline and the total
            // (solve_cones, post-processing included) over one Cholesky of L.
            const BackendRun* eigen = nullptr;
            for (const auto& r : runs)
                if (r.ok && r.backend == "eigen") eigen = &r;
            for (const auto& r : runs) {
                if (!r.ok) continue;
                char vs_eigen[32] = "–", rel_eigen[32] = "–";
                if (eigen) {
                    std::snprintf(vs_eigen, sizeof vs_eigen, "%.1f", eigen->total_seconds / r.total_seconds);
                    std::snprintf(rel_eigen, sizeof rel_eigen, "%.1e", std::abs(r.objective - eigen->objective) / std::abs(eigen->objective));
                }
                std::snprintf(line, sizeof line, "| %s | %d | %s | %d | %d | %.3f | %s | %.4f | %.0f | %.0f | %s |\n", name.c_str(), F,
                              r.backend.c_str(), r.linear_solves, r.all_level_solves, r.total_seconds, vs_eigen, cl.full(),
                              r.total_seconds / cl.full(), r.peak_mib, rel_eigen);
                t_floor += line;
                bench::JsonLine()
                    .add("benchmark", "floor")
                    .add("mesh", name)
                    .add("backend", r.backend)
                    .add("seconds", r.total_seconds)
                    .add("speedup_vs_eigen", eigen ? eigen->total_seconds / r.total_seconds : std::nan(""))
                    .add("chol_L_seconds", cl.full())
                    .add("over_chol_L", r.total_seconds / cl.full())
                    .add("peak_rss_mib", r.peak_mib)
                    .print();
            }
            auto emit = [&](const char* which, const CholeskyTiming& c) {
                bench::JsonLine()
                    .add("benchmark", "cholesky")
                    .add("mesh", name)
                    .add("matrix", which)
                    .add("grounded", closed)
                    .add("n", c.n)
                    .add("nnz", c.nnz)
                    .add("lnz", c.lnz)
                    .add("flops", c.flops)
                    .add("ordering", ordering_name(c.ordering))
                    .add("reps", c.reps)
                    .add("analyze", c.analyze)
                    .add("factorize", c.factorize)
                    .add("solve", c.solve)
                    .add("seconds", c.full())
                    .add("full_solve_over_this", full / c.full())
                    .print();
            };
            emit("L", cl);
            emit("K", ck);
            emit("K_metis", ck_metis);
        } catch (const std::exception& e) {
            std::printf("  Cholesky lower bound FAILED: %s\n", e.what());
            status = 1;
        }

        // --- 4. Stage II alone --------------------------------------------------------------
        if (stage2 && V <= stage2_max_vertices) {
            try {
                auto backend = control::make_backend("cholmod");
                control::SolverOptions opt;
                opt.gammas.clear();
                opt.max_iterations = stage2_max_iterations;
                const control::SolveResult s = control::solve(cp, *backend, opt);
                const double rel = base ? std::abs(s.certificate.primal - base->objective) / std::abs(base->objective)
                                        : std::nan("");
                const int full_solves = base ? base->linear_solves : 0;
                const double full_sec = base ? base->convex_seconds : std::nan("");
                std::snprintf(line, sizeof line, "| %s | %s | %d | %d | %.2f | %.3f | %.3f | %.2f | %.1e |\n",
                              name.c_str(), s.converged ? "yes" : "NO (cap)", s.linear_solves, full_solves,
                              double(s.linear_solves) / std::max(1, full_solves), s.seconds, full_sec,
                              s.seconds / full_sec, rel);
                t_stage2 += line;
                std::printf("  stage II alone: %s after %d linear solves, %.3f s\n",
                            s.converged ? "converged" : "NOT converged", s.linear_solves, s.seconds);
                bench::JsonLine()
                    .add("benchmark", "stage2_only")
                    .add("mesh", name)
                    .add("vertices", V)
                    .add("max_iterations", stage2_max_iterations)
                    .add("converged", s.converged)
                    .add("linear_solves", s.linear_solves)
                    .add("seconds", s.seconds)
                    .add("objective", s.certificate.primal)
                    .add("duality_gap", s.certificate.gap)
                    .add("objective_rel_diff_vs_full", rel)
                    .add("full_linear_solves", full_solves)
                    .add("full_seconds", full_sec)
                    .print();
            } catch (const std::exception& e) {
                std::snprintf(line, sizeof line, "| %s | FAILED: %s ||||||||\n", name.c_str(), e.what());
                t_stage2 += line;
                std::printf("  stage II alone FAILED: %s\n", e.what());
            }
        } else if (stage2) {
            std::printf("  stage II alone: skipped (%d vertices > --stage2-max-vertices %d)\n", V, stage2_max_vertices);
        }
        std::fflush(stdout);
    }

    std::printf("\n### Full solves (problems::solve_cones, λ = %g, N = 10)\n\n"
                "| mesh | triangles | backend | linear solves | convex solve s | in backend s | backend setup s | "
                "post-processing s | objective | rel. diff vs cholmod | rel. diff vs conventions.md §4 | time / cholmod |\n"
                "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n%s",
                lambda, t_solve.c_str());
    if (!t_breakdown.empty())
        std::printf("\n### Where the CHOLMOD backend's time goes (one convex solve, seconds)\n\n"
                    "| mesh | linear solves | total | form K | symbolic | reduce | numeric factor | triangular solves | "
                    "recover | per factorisation | engine outside backend |\n"
                    "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n%s",
                    t_breakdown.c_str());
    if (!t_chol.empty())
        std::printf("\n### Lower bound: one CHOLMOD Cholesky (symbolic + numeric + solve; numeric + solve in brackets)\n\n"
                    "| mesh | matrix | n | nnz L / K | nnz factor L / K | flops L / K | ordering | chol(L) s | chol(K) s | "
                    "K / L | full solve / chol(L) | full solve / chol(K) |\n"
                    "|---|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|\n%s",
                    t_chol.c_str());
    if (!t_floor.empty())
        std::printf("\n### Against the baseline and the floor (issue 6): whole solve_cones, post-processing included\n\n"
                    "| mesh | triangles | run | linear solves (input mesh) | all levels | seconds | speed-up vs eigen | "
                    "chol(L) s | seconds / chol(L) | peak RSS MiB | objective rel. diff vs eigen |\n"
                    "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n%s",
                    t_floor.c_str());
    if (!t_order.empty())
        std::printf("\n### Fill-reducing ordering of K and L: CHOLMOD's default choice vs METIS (numeric factor + solve)\n\n"
                    "| mesh | matrix | n | nnz factor default / METIS | flops default / METIS | seconds default / METIS | "
                    "METIS / default |\n|---|---|---:|---:|---:|---:|---:|\n%s",
                    t_order.c_str());
    if (!t_stage2.empty())
        std::printf("\n### Stage II alone (empty γ schedule, cholmod) vs continuation N = 10\n\n"
                    "| mesh | converged | linear solves | with continuation | ratio | seconds | with continuation | "
                    "ratio | objective rel. diff |\n"
                    "|---|---|---:|---:|---:|---:|---:|---:|---:|\n%s",
                    t_stage2.c_str());
    std::printf("\nload average at the end: %.2f\n", bench::load_average());
    return status;
}
