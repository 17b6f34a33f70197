// Optimal source placement (Clason & Kunisch 2012) as an instance of the generic engine:
// the problem is posed as documented (doc/source-placement.md), the engine solves it to a
// certified optimum on a sequence of meshes, the recovered sources are the true ones, and
// the solutions behave as the theory says they must in α.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <vector>

#include "control/active_point.hpp"
#include "control/cholmod_backend.hpp"
#include "control/semismooth_newton.hpp"
#include "fem/refinement.hpp"
#include "io/gmsh_shapes.hpp"
#include "problems/source_placement.hpp"

using namespace madcones;
using problems::PointSource;
using problems::SourcePlacement;

namespace {

// Three sources of mixed sign, 0.29–0.5 apart and ≥ 0.25 from ∂Ω of the square [-½, ½]².
const std::vector<PointSource> kTruth = {
    {{-0.2, -0.15}, 1.0},
    {{0.2, 0.1}, 0.8},
    {{-0.05, 0.25}, -0.6},
};
constexpr double kTruthMass = 2.4;

// A mesh with its topology and geometry (MeshGeometry keeps references, so the three are
// allocated together and never move).
struct Level {
    fem::SurfaceMesh mesh;
    std::unique_ptr<fem::Topology> topology;
    std::unique_ptr<fem::MeshGeometry> geometry;
    double h = 0;  // longest edge

    explicit Level(fem::SurfaceMesh m) : mesh(std::move(m)) {
        topology = std::make_unique<fem::Topology>(mesh.triangles, mesh.num_vertices());
        geometry = std::make_unique<fem::MeshGeometry>(mesh, *topology);
        for (const fem::Edge& e : topology->edges())
            h = std::max(h, (mesh.positions.row(e.v0) - mesh.positions.row(e.v1)).norm());
    }
};

// Gmsh square with h = 0.1, then two uniform refinements (144, 533, 2049 vertices).
const std::vector<std::unique_ptr<Level>>& square_levels() {
    static const auto levels = [] {
        std::vector<std::unique_ptr<Level>> out;
        out.push_back(std::make_unique<Level>(io::generate_rectangle(1.0, 1.0, 0.1)));
        for (int k = 0; k < 2; ++k)
            out.push_back(std::make_unique<Level>(fem::refine_uniformly(out.back()->mesh, *out.back()->topology).mesh));
        return out;
    }();
    return levels;
}

control::SolveResult solve(const SourcePlacement& sp) {
    control::CholmodBackend backend;
    return control::solve(sp.control_problem(), backend);
}

void require_certified(const control::SolveResult& r) {
    INFO("primal " << r.certificate.primal << ", dual " << r.certificate.dual << ", gap " << r.certificate.gap
                   << ", state/adjoint/control residuals " << r.certificate.state_residual << " / "
                   << r.certificate.adjoint_residual << " / " << r.certificate.control_residual);
    REQUIRE(r.converged);
    CHECK(std::abs(r.certificate.relative_gap()) <= 1e-9);
    CHECK(r.certificate.kkt_residual() <= 1e-10);
}

int max_steps_per_gamma(const control::SolveResult& r) {
    int m = 0;
    for (const auto& s : problems::newton_steps_per_stage(r))
        if (s.stage == 1) m = std::max(m, s.steps);
    return m;
}

std::string steps_string(const control::SolveResult& r) {
    std::ostringstream os;
    for (const auto& s : problems::newton_steps_per_stage(r)) os << (s.stage == 2 ? " + " : " ") << s.steps;
    return os.str();
}

// Each true source claims the nearest unclaimed cluster of its sign; returns the claimed
// cluster per truth (−1: none) and the total |mass| of the unclaimed clusters.
struct Matching {
    std::vector<int> cluster;
    double extra_mass = 0;
};
Matching match(const std::vector<problems::RecoveredSource>& clusters, const std::vector<PointSource>& truth) {
    Matching m;
    std::vector<char> used(clusters.size(), 0);
    for (const PointSource& t : truth) {
        int best = -1;
        for (size_t k = 0; k < clusters.size(); ++k)
            if (!used[k] && (clusters[k].weight > 0) == (t.weight > 0) &&
                (best < 0 || (clusters[k].position - t.position).norm() < (clusters[best].position - t.position).norm()))
                best = static_cast<int>(k);
        if (best >= 0) used[best] = 1;
        m.cluster.push_back(best);
    }
    for (size_t k = 0; k < clusters.size(); ++k)
        if (!used[k]) m.extra_mass += std::abs(clusters[k].weight);
    return m;
}

// Every true source is found within 2h with its mass within `mass_tol` (relative), and
// clusters that match no source carry at most `extra_tol` of the true total mass.
void check_recovery(const std::vector<problems::RecoveredSource>& clusters, double h, double mass_tol, double extra_tol) {
    const Matching m = match(clusters, kTruth);
    for (size_t j = 0; j < kTruth.size(); ++j) {
        INFO("true source " << kTruth[j].weight << " at (" << kTruth[j].position.transpose() << ")");
        REQUIRE(m.cluster[j] >= 0);
        const auto& c = clusters[m.cluster[j]];
        INFO("recovered " << c.weight << " at (" << c.position.transpose() << "), " << c.vertices.size() << " vertices");
        CHECK((c.position - kTruth[j].position).norm() <= 2 * h);
        CHECK(std::abs(c.weight - kTruth[j].weight) <= mass_tol * std::abs(kTruth[j].weight));
    }
    CHECK(m.extra_mass <= extra_tol * kTruthMass);
}

// Masses the optimum would give the sources if its support were exactly the snapped
// vertices: the optimality condition G_jᵀM(y − y_d) = −α sign(w_j) gives w − α Γ⁻¹ sign(w),
// Γ_jk = ⟨G_j, G_k⟩_M, with G_j the state of a unit source at vertex j.
std::vector<double> fixed_support_masses(const fem::MeshGeometry& geo, double alpha) {
    const auto snapped = SourcePlacement::snap(geo, kTruth);
    const int k = static_cast<int>(snapped.size());
    std::vector<fem::Vector> G;
    for (auto s : snapped) {
        s.weight = 1.0;
        G.push_back(SourcePlacement::state_of(geo, {s}));
    }
    Eigen::MatrixXd gram(k, k);
    Eigen::VectorXd sign(k);
    for (int i = 0; i < k; ++i) {
        sign[i] = snapped[i].weight > 0 ? 1 : -1;
        for (int j = 0; j < k; ++j) gram(i, j) = G[i].dot(geo.lumped_mass().cwiseProduct(G[j]));
    }
    const Eigen::VectorXd loss = alpha * gram.ldlt().solve(sign);
    std::vector<double> out;
    for (int i = 0; i < k; ++i) out.push_back(snapped[i].weight - loss[i]);
    return out;
}

}  // namespace

TEST_CASE("source placement poses A = L_II, W = M_II, f = 0 and α‖μ‖ with μ = −s", "[problems][source]") {
    const Level level(io::generate_rectangle(1.0, 1.0, 0.2));
    const fem::MeshGeometry& geo = *level.geometry;
    const fem::VertexPartition part(*level.topology);
    const fem::Vector y_d = SourcePlacement::target_from_sources(geo, kTruth);
    const double alpha = 1e-3;
    const SourcePlacement sp(geo, y_d, alpha);
    const control::ControlProblem& p = sp.control_problem();
    const auto L = part.blocks(geo.cotan_laplacian());
    const int ni = part.num_interior();

    REQUIRE(p.size() == ni);
    CHECK((fem::SparseMatrix(p.A - L.II)).norm() == 0.0);
    CHECK((fem::SparseMatrix(p.A - fem::SparseMatrix(p.A.transpose()))).norm() <= 1e-14 * p.A.norm());
    CHECK(p.W == part.restrict_interior(geo.lumped_mass()));
    CHECK(p.f == fem::Vector::Zero(ni));
    CHECK(p.y_target == part.restrict_interior(y_d));
    CHECK_FALSE(p.kernel.has_value());
    CHECK_NOTHROW(p.check());
    for (int i = 0; i < ni; i += 7) {
        CHECK(p.regularizer->value(i, 0.3) == Approx(alpha * 0.3));
        CHECK(p.regularizer->value(i, -0.3) == Approx(alpha * 0.3));
    }
    // y_d is 0 on ∂Ω, and the truth (u, μ) = (y_d, −s) satisfies the engine's state equation.
    for (int v : part.boundary()) CHECK(y_d[v] == 0.0);
    fem::Vector s = fem::Vector::Zero(ni);
    for (const auto& t : SourcePlacement::snap(geo, kTruth)) s[part.local_index(t.vertex)] += t.weight;
    CHECK((p.A * p.y_target - p.f + (-s)).lpNorm<Eigen::Infinity>() <= 1e-13);

    // The accessors map the engine's variables back with the physical sign.
    control::SolveResult r;
    r.u = p.y_target;
    r.mu = -s;
    r.phi = fem::Vector::Zero(ni);
    const fem::Vector sv = sp.sources(r);
    for (const auto& t : SourcePlacement::snap(geo, kTruth)) CHECK(sv[t.vertex] == t.weight);
    CHECK(sp.state(r) == y_d);
    CHECK(sp.tracking_error(r) == 0.0);
    CHECK(sp.total_variation(r) == Approx(kTruthMass));
}

TEST_CASE("target_from_sources snaps to interior vertices, superposes, and adds reproducible noise",
          "[problems][source]") {
    const Level level(io::generate_rectangle(1.0, 1.0, 0.1));
    const fem::MeshGeometry& geo = *level.geometry;
    const fem::VertexPartition part(*level.topology);
    const auto snapped = SourcePlacement::snap(geo, kTruth);
    REQUIRE(snapped.size() == kTruth.size());
    for (size_t j = 0; j < snapped.size(); ++j) {
        const auto& s = snapped[j];
        REQUIRE_FALSE(part.is_boundary(s.vertex));
        CHECK(s.weight == kTruth[j].weight);
        CHECK(s.position.x() == level.mesh.positions(s.vertex, 0));
        CHECK(s.snap_distance == Approx((s.position - kTruth[j].position).norm()));
        for (int v : part.interior())
            CHECK(s.snap_distance <= (Eigen::Vector2d(level.mesh.positions(v, 0), level.mesh.positions(v, 1)) -
                                      kTruth[j].position).norm());
        CHECK(s.snap_distance <= level.h);
    }
    // Superposition, and the maximum principle for one positive source (L_II is an M-matrix
    // on this Delaunay mesh).
    fem::Vector sum = fem::Vector::Zero(level.mesh.num_vertices());
    for (const auto& s : snapped) sum += SourcePlacement::state_of(geo, {s});
    const fem::Vector y = SourcePlacement::state_of(geo, snapped);
    CHECK((y - sum).lpNorm<Eigen::Infinity>() <= 1e-14);
    CHECK(SourcePlacement::target_from_sources(geo, kTruth) == y);
    const fem::Vector single = SourcePlacement::state_of(geo, {snapped[0]});
    CHECK(single.minCoeff() >= 0.0);
    CHECK(single[snapped[0].vertex] == single.maxCoeff());

    const fem::Vector noisy = SourcePlacement::target_from_sources(geo, kTruth, 0.01, 7);
    CHECK(noisy == SourcePlacement::target_from_sources(geo, kTruth, 0.01, 7));
    CHECK(noisy != SourcePlacement::target_from_sources(geo, kTruth, 0.01, 8));
    for (int v : part.boundary()) CHECK(noisy[v] == 0.0);
    const fem::Vector noise = part.restrict_interior(noisy - y);
    const double sigma = 0.01 * y.cwiseAbs().maxCoeff();
    const double rms = std::sqrt(noise.squaredNorm() / noise.size());
    CHECK(rms == Approx(sigma).epsilon(0.25));  // ~100 samples
    CHECK(std::abs(noise.mean()) <= 0.4 * sigma);

    CHECK_THROWS_AS(SourcePlacement::state_of(geo, {{part.boundary()[0], Eigen::Vector2d::Zero(), 1.0, 0.0}}), std::invalid_argument);
}

TEST_CASE("recovered_sources finds the peaks of |s| on the support", "[problems][source]") {
    const Level level(io::generate_rectangle(1.0, 1.0, 0.2));
    const fem::MeshGeometry& geo = *level.geometry;
    const fem::VertexPartition part(*level.topology);
    const SourcePlacement sp(geo, fem::Vector::Zero(level.mesh.num_vertices()), 1.0);
    const auto nbrs = level.topology->vertex_neighbours();
    // A path b — a — c of interior vertices (b, c not adjacent) and an interior vertex d
    // adjacent to none of them.
    auto interior = [&](int v) { return !part.is_boundary(v); };
    auto adjacent = [&](int v, int w) { return std::binary_search(nbrs[v].begin(), nbrs[v].end(), w); };
    int a = -1, b = -1, c = -1, d = -1;
    for (int v : part.interior())
        for (int w : nbrs[v])
            for (int x : nbrs[v])
                if (a < 0 && interior(w) && interior(x) && w != x && !adjacent(w, x)) a = v, b = w, c = x;
    REQUIRE(a >= 0);
    for (int v : part.interior())
        if (v != a && v != b && v != c && !adjacent(v, a) && !adjacent(v, b) && !adjacent(v, c)) d = v;
    REQUIRE(d >= 0);
    auto pos = [&](int v) { return Eigen::Vector2d(level.mesh.positions(v, 0), level.mesh.positions(v, 1)); };
    auto result_for = [&](const fem::Vector& s) {
        control::SolveResult r;
        r.mu = -part.restrict_interior(s);  // the engine's sign
        r.u = r.phi = fem::Vector::Zero(part.num_interior());
        return r;
    };
    auto sorted = [](int x, int y) { return std::vector<int>{std::min(x, y), std::max(x, y)}; };

    SECTION("a source smeared over adjacent vertices is one cluster; opposite signs never mix") {
        fem::Vector s = fem::Vector::Zero(level.mesh.num_vertices());
        s[a] = 0.6;
        s[b] = 0.2;
        s[c] = -0.5;  // adjacent to a, other sign
        const auto clusters = sp.recovered_sources(result_for(s));
        REQUIRE(clusters.size() == 2);
        CHECK(clusters[0].weight == Approx(0.8));
        CHECK(clusters[0].vertex == a);
        CHECK(clusters[0].peak_weight == 0.6);
        CHECK(clusters[0].vertices == sorted(a, b));
        CHECK((clusters[0].position - (0.6 * pos(a) + 0.2 * pos(b)) / 0.8).norm() <= 1e-14);
        CHECK(clusters[1].weight == Approx(-0.5));
        CHECK(clusters[1].vertex == c);
        CHECK(clusters[1].vertices == std::vector<int>{c});
    }
    SECTION("two peaks joined by a small weight stay two clusters; a threshold drops small ones") {
        fem::Vector s = fem::Vector::Zero(level.mesh.num_vertices());
        s[b] = 0.5;
        s[a] = 0.01;  // the saddle drains to its higher neighbour b
        s[c] = 0.4;
        s[d] = 1e-3;
        const auto clusters = sp.recovered_sources(result_for(s));
        REQUIRE(clusters.size() == 3);
        CHECK(clusters[0].vertex == b);
        CHECK(clusters[0].weight == Approx(0.51));
        CHECK(clusters[0].vertices == sorted(a, b));
        CHECK(clusters[1].vertex == c);
        CHECK(clusters[1].weight == Approx(0.4));
        CHECK(clusters[2].vertex == d);
        CHECK(clusters[2].position == pos(d));
        const auto big = sp.recovered_sources(result_for(s), 0.01);  // keeps |s| > 0.005
        REQUIRE(big.size() == 2);
        CHECK(big[0].weight == Approx(0.51));
        // Saddle ratio 0 (connected components) or ≤ 0.01/0.4 merges the two peaks.
        for (double ratio : {0.0, 0.02}) {
            const auto merged = sp.recovered_sources(result_for(s), 0.0, ratio);
            REQUIRE(merged.size() == 2);
            CHECK(merged[0].weight == Approx(0.91));
            CHECK(merged[0].vertex == b);
        }
    }
    SECTION("a secondary bump of one source is merged into it") {
        fem::Vector s = fem::Vector::Zero(level.mesh.num_vertices());
        s[b] = 0.5;
        s[a] = 0.1;  // saddle ≥ 0.1 · 0.3: one source (default saddle ratio 0.1)
        s[c] = 0.3;
        const auto clusters = sp.recovered_sources(result_for(s));
        REQUIRE(clusters.size() == 1);
        CHECK(clusters[0].weight == Approx(0.9));
        CHECK(clusters[0].vertex == b);
        CHECK(clusters[0].vertices.size() == 3);
        CHECK(sp.recovered_sources(result_for(s), 0.0, 2.0).size() == 2);  // ratio > 1: never merge
    }
    SECTION("no support, no clusters") { CHECK(sp.recovered_sources(result_for(fem::Vector::Zero(level.mesh.num_vertices()))).empty()); }
}

TEST_CASE("three point sources are recovered on three mesh levels with certified optimality",
          "[problems][source][convergence]") {
    // α = 1e-4: the sources lose 2–8% of their mass to the penalty (α/‖G_k‖² ≈ 1.2% for an
    // isolated source, more for the two nearby sources of opposite sign); α = 1e-5: ten
    // times less (doc/source-placement.md, "Choosing α").
    const double alpha = GENERATE(1e-4, 1e-5);
    const double mass_tol = alpha == 1e-4 ? 0.10 : 0.015;
    std::vector<int> max_steps;
    std::vector<int> solves;
    for (const auto& level : square_levels()) {
        const fem::MeshGeometry& geo = *level->geometry;
        const SourcePlacement sp(geo, SourcePlacement::target_from_sources(geo, kTruth), alpha);
        const control::SolveResult r = solve(sp);
        INFO("α = " << alpha << ", " << level->mesh.num_vertices() << " vertices, h = " << level->h
                    << ", Newton steps per γ:" << steps_string(r));
        require_certified(r);
        const auto clusters = sp.recovered_sources(r);
        check_recovery(clusters, level->h, mass_tol, 0.01);
        // The masses follow the shrinkage law of the fixed-support optimum to within 15% of
        // the shrinkage itself (the optimum's support is a few vertices, not one).
        const Matching m = match(clusters, kTruth);
        const auto predicted = fixed_support_masses(geo, alpha);
        for (size_t j = 0; j < kTruth.size(); ++j) {
            INFO("true source " << kTruth[j].weight << ": recovered " << clusters[m.cluster[j]].weight
                                << ", fixed-support prediction " << predicted[j]);
            CHECK(std::abs(clusters[m.cluster[j]].weight - predicted[j]) <= 0.15 * std::abs(kTruth[j].weight - predicted[j]));
        }

        // Optimality in the physical variables: |φ| ≤ α, φ = −α·sign(s) on the support.
        const fem::Vector phi = sp.adjoint(r), s = sp.sources(r);
        CHECK(phi.cwiseAbs().maxCoeff() <= alpha * (1 + 1e-9));
        for (int v = 0; v < s.size(); ++v)
            if (s[v] != 0) CHECK(phi[v] == Approx(-alpha * (s[v] > 0 ? 1 : -1)).epsilon(1e-9));
        int steps = 0;
        for (const auto& st : problems::newton_steps_per_stage(r)) steps += st.steps;
        CHECK(steps == r.linear_solves);  // one linear solve per Newton step
        max_steps.push_back(max_steps_per_gamma(r));
        solves.push_back(r.linear_solves);
    }
    INFO("α = " << alpha << ": max Newton steps per γ by level " << max_steps[0] << ", " << max_steps[1] << ", "
                << max_steps[2] << "; linear solves " << solves[0] << ", " << solves[1] << ", " << solves[2]);
    if (alpha == 1e-4) {
        // Mesh independence of the continuation (4, 4, 5 observed).
        CHECK(max_steps.back() <= max_steps.front() + 2);
        CHECK(solves.back() <= 2 * solves.front());
    } else {
        // At α = 1e-5 the per-γ counts grow (5, 8, 10 observed; doc/source-placement.md §8).
        CHECK(solves.back() <= 3 * solves.front());
    }
}

TEST_CASE("Stage II safeguard: where the schedule ends too early, Stage II cycles and one more γ fixes it",
          "[problems][source][convergence]") {
    // With the density-weighted Moreau–Yosida term (γ/2)Σ μ_i²/M_i the schedule's last γ = 1e-10
    // regularises the nodal problem like γ/M_i ≈ 2e-7 on the 2049-vertex square: too much for
    // the primal–dual active-set method of Stage II, which then cycles (measured: 100 steps,
    // relative gap 1.3). The safeguard returns to the schedule's last iterate and adds γ = 1e-11.
    const Level& level = *square_levels()[2];
    const fem::MeshGeometry& geo = *level.geometry;
    const SourcePlacement sp(geo, SourcePlacement::target_from_sources(geo, kTruth), 1e-5);
    control::ControlProblem problem = sp.control_problem();
    problem.regularization_weight = problem.W.cwiseInverse();
    control::CholmodBackend backend;
    control::SolverOptions options;
    options.max_schedule_extensions = 0;
    options.max_iterations = 30;
    const control::SolveResult plain = control::solve(problem, backend, options);
    CHECK_FALSE(plain.converged);
    CHECK(plain.schedule_extensions == 0);

    const control::SolveResult safe = control::solve(problem, backend, control::SolverOptions{});
    INFO("Newton steps per γ:" << steps_string(safe));
    require_certified(safe);
    CHECK(safe.schedule_extensions >= 1);
    CHECK(safe.schedule_extensions <= 2);
    // Same optimum as the paper's nodal weighting, which needs no extension here.
    const control::SolveResult nodal = solve(sp);
    require_certified(nodal);
    CHECK(nodal.schedule_extensions == 0);
    CHECK(safe.certificate.primal == Approx(nodal.certificate.primal).epsilon(1e-10));
    // The failed attempt is in the history: a Stage II run followed by a Stage I γ < 1e-10.
    const auto stages = problems::newton_steps_per_stage(safe);
    REQUIRE(stages.size() >= 3);
    CHECK(stages.back().stage == 2);
    CHECK(stages[stages.size() - 2].stage == 1);
    CHECK(stages[stages.size() - 2].gamma < 1e-10);
}

TEST_CASE("smaller α gives a smaller tracking error and a larger total variation", "[problems][source]") {
    const Level& level = *square_levels()[1];
    const fem::MeshGeometry& geo = *level.geometry;
    const fem::Vector y_d = SourcePlacement::target_from_sources(geo, kTruth);
    double last_tracking = -1, last_tv = kTruthMass * 2, last_objective = -1;
    for (double alpha : {1e-5, 3e-5, 1e-4, 3e-4, 1e-3}) {  // increasing α
        const SourcePlacement sp(geo, y_d, alpha);
        const control::SolveResult r = solve(sp);
        require_certified(r);
        const double tracking = sp.tracking_error(r), tv = sp.total_variation(r);
        INFO("α = " << alpha << ": tracking " << tracking << ", total variation " << tv);
        CHECK(tracking > last_tracking);
        CHECK(tv < last_tv);
        CHECK(r.certificate.primal > last_objective);  // the optimal value increases with α
        // The truth is feasible with zero tracking error: J(μ_α) ≤ α‖s_true‖, hence ‖s_α‖ ≤ ‖s_true‖.
        CHECK(r.certificate.primal <= alpha * kTruthMass * (1 + 1e-12));
        CHECK(tv <= kTruthMass * (1 + 1e-12));
        last_tracking = tracking;
        last_tv = tv;
        last_objective = r.certificate.primal;
    }
}

TEST_CASE("with 1% noise the three largest clusters are the true sources", "[problems][source]") {
    for (int k : {1, 2}) {
        const Level& level = *square_levels()[k];
        const fem::MeshGeometry& geo = *level.geometry;
        const SourcePlacement sp(geo, SourcePlacement::target_from_sources(geo, kTruth, 0.01, 2012), 1e-4);
        const control::SolveResult r = solve(sp);
        INFO(level.mesh.num_vertices() << " vertices");
        require_certified(r);
        const auto clusters = sp.recovered_sources(r);
        REQUIRE(clusters.size() >= 3);
        // The three heaviest clusters are the matches (spurious clusters are all lighter).
        const Matching m = match(clusters, kTruth);
        std::vector<int> matched = m.cluster;
        std::sort(matched.begin(), matched.end());
        CHECK(matched == std::vector<int>{0, 1, 2});
        check_recovery(clusters, level.h, 0.12, 0.05);
    }
}

TEST_CASE("source placement on a Gmsh disc", "[problems][source]") {
    fem::SurfaceMesh coarse = io::generate_disk(1.0, 0.15);
    const fem::Topology top(coarse.triangles, coarse.num_vertices());
    const Level level(fem::refine_uniformly(coarse, top, fem::disk_boundary_projection(1.0)).mesh);
    const fem::MeshGeometry& geo = *level.geometry;
    const SourcePlacement sp(geo, SourcePlacement::target_from_sources(geo, kTruth), 1e-5);
    const control::SolveResult r = solve(sp);
    INFO(level.mesh.num_vertices() << " vertices, Newton steps per γ:" << steps_string(r));
    require_certified(r);
    check_recovery(sp.recovered_sources(r), level.h, 0.02, 0.01);
}

TEST_CASE("source placement rejects invalid input", "[problems][source]") {
    const Level square(io::generate_rectangle(1.0, 1.0, 0.25));
    const int n = square.mesh.num_vertices();
    CHECK_THROWS_AS(SourcePlacement(*square.geometry, fem::Vector::Zero(n - 1), 1e-3), std::invalid_argument);
    CHECK_THROWS_AS(SourcePlacement(*square.geometry, fem::Vector::Zero(n), 0.0), std::invalid_argument);
    CHECK_THROWS_AS(SourcePlacement(*square.geometry, fem::Vector::Zero(n), INFINITY), std::invalid_argument);
    CHECK_THROWS_AS(SourcePlacement(*square.geometry, fem::Vector::Constant(n, NAN), 1e-3), std::invalid_argument);
    CHECK_THROWS_AS(SourcePlacement::target_from_sources(*square.geometry, kTruth, -1.0), std::invalid_argument);
    CHECK_THROWS_AS(SourcePlacement::snap(*square.geometry, {{{NAN, 0.0}, 1.0}}), std::invalid_argument);

    const Level sphere(io::generate_sphere(1.0, 0.5));  // no boundary, not planar
    CHECK_THROWS_AS(SourcePlacement(*sphere.geometry, fem::Vector::Zero(sphere.mesh.num_vertices()), 1e-3),
                    std::invalid_argument);
    fem::SurfaceMesh bent = square.mesh;
    bent.positions(0, 2) = 0.1;
    const Level tilted(bent);
    CHECK_THROWS_AS(SourcePlacement(*tilted.geometry, fem::Vector::Zero(n), 1e-3), std::invalid_argument);
}

TEST_CASE("the active-point solver finds the same certified optimum on every level", "[problems][source][active-point]") {
    // The engine's second solver family sees the same ControlProblem (engine.md §10); f = 0
    // here, so its tolerances must come from the pre-dual data −A y_d, not from f.
    const double alpha = GENERATE(1e-4, 1e-5);
    for (const auto& level : square_levels()) {
        const fem::MeshGeometry& geo = *level->geometry;
        const SourcePlacement sp(geo, SourcePlacement::target_from_sources(geo, kTruth), alpha);
        const control::SolveResult ssn = solve(sp), pdap = control::solve_active_point(sp.control_problem());
        INFO("α = " << alpha << ", " << level->mesh.num_vertices() << " vertices");
        require_certified(pdap);
        CHECK(pdap.solver == "pdap");
        CHECK(pdap.certificate.primal == Approx(ssn.certificate.primal).epsilon(1e-12));
        CHECK(pdap.factorizations == 1);
        CHECK(sp.sources(pdap).cwiseAbs().sum() == Approx(sp.sources(ssn).cwiseAbs().sum()).epsilon(1e-8));
    }
}
