// The PETSc backend against the CHOLMOD and unreduced Eigen backends, serially and (in the
// control_petsc_mpi2 ctest) on 2 MPI ranks. Every rank runs every test: the engine is
// replicated, so all ranks must reach bitwise identical results, which is checked too.
#include <catch2/catch.hpp>
#include <petscksp.h>

#include <Eigen/SparseCholesky>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "control/cholmod_backend.hpp"
#include "control/eigen_backend.hpp"
#include "control/petsc_backend.hpp"
#include "control/petsc_session.hpp"
#include "control/regularizer.hpp"
#include "control/semismooth_newton.hpp"
#include "rank_agreement.hpp"

using namespace madcones::control;

namespace {

int world_rank() { return PetscSession::rank(); }
int world_size() { return PetscSession::size(); }

// 2-D 5-point Dirichlet Laplacian (P1 stiffness on a uniform m×m interior grid).
SparseMatrix grid_laplacian(int m) {
    std::vector<Eigen::Triplet<double>> t;
    auto id = [m](int i, int j) { return i * m + j; };
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
            t.emplace_back(id(i, j), id(i, j), 4.0);
            if (i > 0) t.emplace_back(id(i, j), id(i - 1, j), -1.0);
            if (i + 1 < m) t.emplace_back(id(i, j), id(i + 1, j), -1.0);
            if (j > 0) t.emplace_back(id(i, j), id(i, j - 1), -1.0);
            if (j + 1 < m) t.emplace_back(id(i, j), id(i, j + 1), -1.0);
        }
    SparseMatrix A(m * m, m * m);
    A.setFromTriplets(t.begin(), t.end());
    return A;
}

// λ above which μ = 0 is optimal (Dirichlet case): max_i |φ₀_i| / w_i, φ₀ = A⁻ᵀ W A⁻¹ f.
double zero_control_lambda(const SparseMatrix& A, const Vector& W, const Vector& f, const Vector& weights) {
    Eigen::SimplicialLDLT<SparseMatrix> ldlt(A);
    const Vector u0 = ldlt.solve(f);
    const Vector phi0 = ldlt.solve(W.cwiseProduct(u0));
    return phi0.cwiseAbs().cwiseQuotient(weights).maxCoeff();
}

// A = 2-D Dirichlet Laplacian on m×m, W = h², f = h²·(smooth positive source) + 4 spikes,
// weights w ∈ [0.75, 1.25], λ a fraction of the zero-control threshold.
ControlProblem dirichlet_grid_problem(int m, double lambda_fraction = 0.2) {
    const int n = m * m;
    const double h = 1.0 / (m + 1);
    ControlProblem p;
    p.A = grid_laplacian(m);
    p.W = Vector::Constant(n, h * h);
    p.f.resize(n);
    Vector weights(n);
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
            const double x = (i + 1) * h, y = (j + 1) * h;
            p.f[i * m + j] = h * h * (1.0 + 2.0 * x * y + std::sin(3.0 * x));
            weights[i * m + j] = 1.0 + 0.25 * std::cos(2.0 * x + y);
        }
    const int spikes[][2] = {{m / 4, m / 3}, {m / 2, m / 2}, {3 * m / 4, m / 5}, {m / 5, 4 * m / 5}};
    const double spike_mass[] = {0.02, 0.05, -0.03, 0.04};
    for (int s = 0; s < 4; ++s) p.f[spikes[s][0] * m + spikes[s][1]] += spike_mass[s];
    const double lambda = lambda_fraction * zero_control_lambda(p.A, p.W, p.f, weights);
    p.regularizer = std::make_shared<WeightedMeasureNorm>(lambda, weights);
    return p;
}

// Closed ring: A = periodic 1-D P1 stiffness (singular, kernel z = 1), W = h.
ControlProblem ring_problem(int n, double lambda) {
    const double h = 1.0 / n;
    std::vector<Eigen::Triplet<double>> t;
    for (int e = 0; e < n; ++e) {
        const int i = e, j = (e + 1) % n;
        const double c = (1.0 + 0.3 * std::sin(2.0 * std::numbers::pi * (e + 0.5) * h)) / h;
        t.emplace_back(i, i, c);
        t.emplace_back(j, j, c);
        t.emplace_back(i, j, -c);
        t.emplace_back(j, i, -c);
    }
    ControlProblem p;
    p.A.resize(n, n);
    p.A.setFromTriplets(t.begin(), t.end());
    p.W = Vector::Constant(n, h);
    p.f.resize(n);
    // Mixed signs with a small net mass (0.25), so the measure norm makes μ sparse.
    for (int i = 0; i < n; ++i) {
        const double x = i * h;
        p.f[i] = h * (0.8 * std::cos(2.0 * std::numbers::pi * x) + 0.3 * std::sin(6.0 * std::numbers::pi * x));
    }
    p.f[n / 7] += 0.2;
    p.f[n / 2] -= 0.1;
    p.f[(4 * n) / 5] += 0.15;
    p.kernel = Vector::Ones(n);
    p.regularizer = std::make_shared<WeightedMeasureNorm>(lambda, Vector::Ones(n));
    return p;
}

struct Run {
    SolveResult result;
    double seconds = 0;
};

Run run(const ControlProblem& p, LinearSolverBackend& backend) {
    const auto t0 = std::chrono::steady_clock::now();
    Run r;
    r.result = solve(p, backend);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

// Sign pattern of μ: −1, 0, +1 per index.
std::vector<int> support(const Vector& mu) {
    const double tiny = 1e-12 * std::max(mu.lpNorm<Eigen::Infinity>(), 1e-300);
    std::vector<int> s(mu.size());
    for (int i = 0; i < mu.size(); ++i) s[i] = mu[i] > tiny ? 1 : (mu[i] < -tiny ? -1 : 0);
    return s;
}

int support_size(const std::vector<int>& s) {
    int k = 0;
    for (int v : s) k += v != 0;
    return k;
}

double relative_difference(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// FNV-1a over the bytes of u, φ, μ: equal on all ranks iff the ranks agree bit for bit.
std::uint64_t fingerprint(const SolveResult& r) {
    std::uint64_t h = madcones::test::fnv1a(r.u.data(), static_cast<std::size_t>(r.u.size()));
    h = madcones::test::fnv1a(r.phi.data(), static_cast<std::size_t>(r.phi.size()), h);
    return madcones::test::fnv1a(r.mu.data(), static_cast<std::size_t>(r.mu.size()), h);
}

using madcones::test::same_on_all_ranks;

// Sets PETSc options for one test and restores what was there before (e.g. from PETSC_OPTIONS).
class ScopedOptions {
public:
    ScopedOptions(std::initializer_list<std::pair<const char*, const char*>> options) {
        for (const auto& [name, value] : options) {
            char previous[256] = "";
            PetscBool was_set = PETSC_FALSE;
            MADCONES_PETSC_CHECK(PetscOptionsGetString(nullptr, nullptr, name, previous, sizeof previous, &was_set));
            saved_.push_back({name, was_set == PETSC_TRUE, previous});
            MADCONES_PETSC_CHECK(PetscOptionsSetValue(nullptr, name, value));
        }
    }
    ~ScopedOptions() {
        for (auto it = saved_.rbegin(); it != saved_.rend(); ++it) {
            PetscOptionsClearValue(nullptr, it->name.c_str());
            if (it->was_set) PetscOptionsSetValue(nullptr, it->name.c_str(), it->value.empty() ? nullptr : it->value.c_str());
        }
    }

private:
    struct Saved {
        std::string name;
        bool was_set;
        std::string value;
    };
    std::vector<Saved> saved_;
};

bool user_chose_solver() {
    PetscBool ksp = PETSC_FALSE, pc = PETSC_FALSE;
    PetscOptionsHasName(nullptr, "madcones_", "-ksp_type", &ksp);
    PetscOptionsHasName(nullptr, "madcones_", "-pc_type", &pc);
    return ksp || pc;
}

int event_count(const char* name) {
    PetscLogEvent id = 0;
    MADCONES_PETSC_CHECK(PetscLogEventGetId(name, &id));
    PetscEventPerfInfo info;
    std::memset(&info, 0, sizeof info);
    MADCONES_PETSC_CHECK(PetscLogEventGetPerfInfo(PETSC_DETERMINE, id, &info));
    return info.count;
}

void print_timing(const char* problem, const Run& r, const std::string& detail = {}) {
    if (world_rank() != 0) return;
    std::printf("  [timing] %-18s %-8s %8.4f s total, %8.4f s in backend, %3d linear solves%s%s\n", problem,
                r.result.backend.c_str(), r.seconds, r.result.solve_seconds, r.result.linear_solves,
                detail.empty() ? "" : ", ", detail.c_str());
    std::fflush(stdout);
}

// The comparison the brief asks for: objective to 1e-10 relative, same support, certified gap.
void check_against(const Run& petsc, const Run& reference, double objective_tolerance = 1e-10) {
    INFO("reference backend: " << reference.result.backend);
    const Certificate& c = petsc.result.certificate;
    const Certificate& ref = reference.result.certificate;
    CHECK(petsc.result.converged);
    CHECK(reference.result.converged);
    CHECK(relative_difference(c.primal, ref.primal) <= objective_tolerance);
    CHECK(c.relative_gap() <= 1e-9);
    CHECK(ref.relative_gap() <= 1e-9);
    CHECK(support(petsc.result.mu) == support(reference.result.mu));
    const double mu_scale = reference.result.mu.lpNorm<Eigen::Infinity>();
    const double mu_difference = (petsc.result.mu - reference.result.mu).lpNorm<Eigen::Infinity>() / mu_scale;
    CHECK(mu_difference <= 1e-8);
    if (world_rank() == 0)
        std::printf("  [compare] petsc vs %-8s primal rel. diff %.1e, max|dmu|/max|mu| %.1e, rel. gap %.1e\n",
                    reference.result.backend.c_str(), relative_difference(c.primal, ref.primal), mu_difference,
                    c.relative_gap());
}

}  // namespace

TEST_CASE("petsc backend: the run uses the expected number of MPI ranks and distributes the rows", "[petsc]") {
    if (const char* expected = std::getenv("MADCONES_TEST_EXPECTED_RANKS")) REQUIRE(world_size() == std::atoi(expected));
    const ControlProblem p = dirichlet_grid_problem(10);
    PetscBackend backend;
    backend.setup(p);
    CHECK(backend.ranks() == world_size());
    const int owned = backend.end_owned_row() - backend.first_owned_row();
    int total = 0, previous_end = 0;
    MPI_Allreduce(&owned, &total, 1, MPI_INT, MPI_SUM, PETSC_COMM_WORLD);
    CHECK(total == p.size());
    // Contiguous ranges in rank order.
    MPI_Exscan(&owned, &previous_end, 1, MPI_INT, MPI_SUM, PETSC_COMM_WORLD);
    if (world_rank() == 0) previous_end = 0;
    CHECK(backend.first_owned_row() == previous_end);
    if (world_size() > 1) CHECK(owned < p.size());
}

TEST_CASE("petsc backend: same optimum as cholmod and eigen on a 30x30 Dirichlet grid", "[petsc]") {
    const ControlProblem p = dirichlet_grid_problem(30);
    CholmodBackend cholmod;
    EigenUnreducedBackend eigen;
    PetscBackend petsc;
    const Run rc = run(p, cholmod);
    const Run re = run(p, eigen);
    const Run rp = run(p, petsc);
    const int k = support_size(support(rc.result.mu));
    INFO("support size " << k << ", primal " << rc.result.certificate.primal << ", petsc: " << petsc.solver_description());
    REQUIRE(k > 4);  // a non-trivial problem: more than the spikes
    REQUIRE(k < p.size() / 2);
    check_against(rp, rc);
    check_against(rp, re);
    CHECK(relative_difference(re.result.certificate.primal, rc.result.certificate.primal) <= 1e-10);
    CHECK(same_on_all_ranks(fingerprint(rp.result)));
    print_timing("grid 30x30", rc);
    print_timing("grid 30x30", re);
    print_timing("grid 30x30", rp, petsc.solver_description());
}

TEST_CASE("petsc backend: same optimum as cholmod and eigen on a closed ring (singular A)", "[petsc]") {
    const ControlProblem p = ring_problem(400, 3e-4);
    CholmodBackend cholmod;
    EigenUnreducedBackend eigen;
    PetscBackend petsc;
    const Run rc = run(p, cholmod);
    const Run re = run(p, eigen);
    const Run rp = run(p, petsc);
    const int k = support_size(support(rc.result.mu));
    INFO("support size " << k << ", primal " << rc.result.certificate.primal);
    REQUIRE(k >= 1);
    REQUIRE(k < p.size() / 2);
    // Gauss–Bonnet-like balance zᵀμ = zᵀf holds on the PETSc result.
    CHECK(std::abs(rp.result.mu.sum() - p.f.sum()) <= 1e-10 * p.f.cwiseAbs().sum());
    check_against(rp, rc);
    check_against(rp, re);
    CHECK(same_on_all_ranks(fingerprint(rp.result)));
    print_timing("ring n=400", rc);
    print_timing("ring n=400", re);
    print_timing("ring n=400", rp, petsc.solver_description());
}

TEST_CASE("petsc backend: default is a MUMPS Cholesky whose symbolic factorisation is reused", "[petsc]") {
    if (user_chose_solver()) {
        WARN("solver options given on the command line or in PETSC_OPTIONS; default checks skipped");
        return;
    }
    const ControlProblem p = dirichlet_grid_problem(20);
    PetscBackend petsc;
    const int symbolic0 = event_count("MatCholFctrSym"), numeric0 = event_count("MatCholFctrNum");
    const Run rp = run(p, petsc);
    const std::string d = petsc.solver_description();
    INFO(d);
    CHECK(d.find("ksp preonly") != std::string::npos);
    CHECK(d.find("pc cholesky (mumps)") != std::string::npos);
    CHECK(d.find(world_size() > 1 ? "mat mpiaij" : "mat seqaij") != std::string::npos);
    REQUIRE(rp.result.linear_solves > 3);
    CHECK(petsc.solves() == rp.result.linear_solves);
    CHECK(event_count("MatCholFctrSym") - symbolic0 == 1);
    CHECK(event_count("MatCholFctrNum") - numeric0 == rp.result.linear_solves);
}

TEST_CASE("petsc backend: an iterative KSP chosen through the options database", "[petsc]") {
    const ControlProblem p = dirichlet_grid_problem(30);
    CholmodBackend cholmod;
    const Run rc = run(p, cholmod);
    SECTION("cg + gamg") {
        ScopedOptions options{{"-madcones_ksp_type", "cg"}, {"-madcones_pc_type", "gamg"}};
        PetscBackend petsc;
        const Run rp = run(p, petsc);
        INFO(petsc.solver_description() << ", " << petsc.total_iterations() << " KSP iterations");
        CHECK(petsc.solver_description().find("ksp cg, pc gamg") != std::string::npos);
        CHECK(petsc.total_iterations() > petsc.solves());
        check_against(rp, rc);
        CHECK(same_on_all_ranks(fingerprint(rp.result)));
        print_timing("grid 30x30", rp,
                     petsc.solver_description() + ", " + std::to_string(petsc.total_iterations()) + " KSP its");
    }
    SECTION("cg + block Jacobi/ICC") {
        ScopedOptions options{{"-madcones_ksp_type", "cg"}, {"-madcones_pc_type", "bjacobi"},
                              {"-madcones_sub_pc_type", "icc"}};
        PetscBackend petsc;
        const Run rp = run(p, petsc);
        INFO(petsc.solver_description() << ", " << petsc.total_iterations() << " KSP iterations");
        check_against(rp, rc);
        CHECK(same_on_all_ranks(fingerprint(rp.result)));
        print_timing("grid 30x30", rp,
                     petsc.solver_description() + ", " + std::to_string(petsc.total_iterations()) + " KSP its");
    }
}

TEST_CASE("petsc backend: LU by option also defaults to MUMPS", "[petsc]") {
    ScopedOptions options{{"-madcones_ksp_type", "preonly"}, {"-madcones_pc_type", "lu"}};
    const ControlProblem p = ring_problem(200, 3e-4);
    CholmodBackend cholmod;
    PetscBackend petsc;
    const Run rc = run(p, cholmod);
    const Run rp = run(p, petsc);
    INFO(petsc.solver_description());
    CHECK(petsc.solver_description().find("pc lu (mumps)") != std::string::npos);
    check_against(rp, rc);
}

TEST_CASE("petsc backend: serial-only factorisations (CHOLMOD, PETSc's own Cholesky)", "[petsc]") {
    if (world_size() != 1) {
        SUCCEED("skipped: these PETSc solvers are serial only");
        return;
    }
    const ControlProblem p = dirichlet_grid_problem(30);
    CholmodBackend cholmod;
    const Run rc = run(p, cholmod);
    for (const char* solver : {"cholmod", "petsc"}) {
        ScopedOptions options{{"-madcones_ksp_type", "preonly"},
                              {"-madcones_pc_type", "cholesky"},
                              {"-madcones_pc_factor_mat_solver_type", solver}};
        PetscBackend petsc;
        const Run rp = run(p, petsc);
        INFO(petsc.solver_description());
        CHECK(petsc.solver_description().find(std::string("pc cholesky (") + solver + ")") != std::string::npos);
        check_against(rp, rc);
        print_timing("grid 30x30", rp, petsc.solver_description());
    }
}

TEST_CASE("petsc backend: a KSP that does not converge raises a clear std::runtime_error", "[petsc]") {
    ScopedOptions options{{"-madcones_ksp_type", "cg"}, {"-madcones_pc_type", "none"}, {"-madcones_ksp_max_it", "2"}};
    const ControlProblem p = dirichlet_grid_problem(20);
    PetscBackend petsc;
    try {
        (void)solve(p, petsc);
        FAIL("no exception");
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(what.find("petsc backend") != std::string::npos);
        CHECK(what.find("DIVERGED_ITS") != std::string::npos);
    }
}

TEST_CASE("petsc backend: PETSc errors become std::runtime_error with PETSc's message", "[petsc]") {
    ScopedOptions options{{"-madcones_ksp_type", "preonly"},
                          {"-madcones_pc_type", "cholesky"},
                          {"-madcones_pc_factor_mat_solver_type", "no_such_solver"}};
    const ControlProblem p = dirichlet_grid_problem(8);
    PetscBackend petsc;
    try {
        (void)solve(p, petsc);
        FAIL("no exception");
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(what.find("petsc: error") != std::string::npos);
        CHECK(what.find("no_such_solver") != std::string::npos);
    }
}

TEST_CASE("petsc backend: timings on a larger grid", "[.timing][petsc]") {
    const int m = std::getenv("MADCONES_TIMING_GRID") ? std::atoi(std::getenv("MADCONES_TIMING_GRID")) : 100;
    const ControlProblem p = dirichlet_grid_problem(m);
    const std::string name = "grid " + std::to_string(m) + "x" + std::to_string(m);
    CholmodBackend cholmod;
    PetscBackend petsc;
    const Run rc = run(p, cholmod);
    const Run rp = run(p, petsc);
    print_timing(name.c_str(), rc);
    if (!std::getenv("MADCONES_TIMING_SKIP_EIGEN")) {
        EigenUnreducedBackend eigen;
        const Run re = run(p, eigen);
        print_timing(name.c_str(), re);
        check_against(rp, re);
    }
    print_timing(name.c_str(), rp, petsc.solver_description());
    check_against(rp, rc);
}

// Self-test of main.cpp's MPI handling, run by hand: `mpirun -n 2 test_control_petsc
// "[.harness]"` must print rank 1's report (prefixed "[rank 1]") and exit non-zero although
// rank 0 passes.
TEST_CASE("harness: a failure on rank 1 only", "[.harness]") { CHECK(world_rank() != 1); }
