#include "problems/source_placement.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "control/regularizer.hpp"
#include "fem/union_find.hpp"

namespace madcones::problems {

namespace {

Eigen::Vector2d planar_position(const fem::SurfaceMesh& mesh, int v) {
    return {mesh.positions(v, 0), mesh.positions(v, 1)};
}

void require_planar_with_boundary(const fem::MeshGeometry& geometry, const fem::VertexPartition& partition) {
    const auto& mesh = geometry.mesh();
    if (mesh.num_vertices() == 0) throw std::invalid_argument("source placement: empty mesh");
    if (partition.num_boundary() == 0) throw std::invalid_argument("source placement needs a mesh with boundary");
    if (partition.num_interior() == 0) throw std::invalid_argument("source placement: the mesh has no interior vertex");
    const double extent = (mesh.positions.colwise().maxCoeff() - mesh.positions.colwise().minCoeff()).maxCoeff();
    if (mesh.positions.col(2).cwiseAbs().maxCoeff() > 1e-12 * std::max(extent, 1e-300))
        throw std::invalid_argument("source placement: the mesh must lie in the plane z = 0");
}

// Uniform double in [0, 1) from the top 53 bits (portable, unlike std::uniform_real_distribution).
double unit_uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double standard_normal(std::mt19937_64& rng) {
    const double u1 = 1.0 - unit_uniform(rng);  // (0, 1]
    const double u2 = unit_uniform(rng);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace

std::vector<StageSteps> newton_steps_per_stage(const control::SolveResult& result) {
    std::vector<StageSteps> out;
    for (const control::IterationRecord& rec : result.history) {
        // A stage starts at iteration 0; consecutive stages may share γ only in theory
        // (a schedule with a repeated γ), so split on the iteration counter, not on γ.
        if (rec.iteration == 0 || out.empty()) out.push_back({rec.stage, rec.gamma, 0});
        if (rec.step_length > 0) ++out.back().steps;  // a step was taken: one linear solve
    }
    return out;
}

SourcePlacement::SourcePlacement(const fem::MeshGeometry& geometry, const fem::Vector& target, double alpha)
    : geometry_(geometry), partition_(geometry.topology()), alpha_(alpha) {
    require_planar_with_boundary(geometry, partition_);
    const int n = geometry.mesh().num_vertices();
    if (target.size() != n)
        throw std::invalid_argument("source placement: the target has " + std::to_string(target.size()) +
                                    " entries but the mesh has " + std::to_string(n) + " vertices");
    if (!target.allFinite()) throw std::invalid_argument("source placement: non-finite target");
    if (!(alpha > 0) || !std::isfinite(alpha)) throw std::invalid_argument("source placement: α must be positive and finite");
    const int ni = partition_.num_interior();
    const fem::Vector y_d = partition_.restrict_interior(target);
    target_ = partition_.assemble(y_d, fem::Vector::Zero(partition_.num_boundary()));

    problem_.A = partition_.blocks(geometry.cotan_laplacian()).II;
    problem_.W = partition_.restrict_interior(geometry.lumped_mass());
    problem_.f = fem::Vector::Zero(ni);
    problem_.y_target = y_d;
    problem_.regularizer = std::make_shared<control::WeightedMeasureNorm>(alpha, fem::Vector::Ones(ni));
    problem_.check();
}

fem::Vector SourcePlacement::state(const control::SolveResult& r) const {
    return partition_.assemble(r.u, fem::Vector::Zero(partition_.num_boundary()));
}

fem::Vector SourcePlacement::sources(const control::SolveResult& r) const {
    return partition_.assemble(-r.mu, fem::Vector::Zero(partition_.num_boundary()));
}

fem::Vector SourcePlacement::adjoint(const control::SolveResult& r) const {
    return partition_.assemble(r.phi, fem::Vector::Zero(partition_.num_boundary()));
}

double SourcePlacement::tracking_error(const control::SolveResult& r) const {
    const fem::Vector e = r.u - problem_.y_target;
    return 0.5 * e.dot(problem_.W.cwiseProduct(e));
}

double SourcePlacement::total_variation(const control::SolveResult& r) const { return r.mu.lpNorm<1>(); }

std::vector<RecoveredSource> SourcePlacement::recovered_sources(const control::SolveResult& r, double relative_threshold,
                                                                double saddle_ratio) const {
    if (!(relative_threshold >= 0) || !(saddle_ratio >= 0))
        throw std::invalid_argument("recovered_sources: threshold and saddle ratio must be non-negative");
    const fem::Vector s = sources(r);
    const int n = static_cast<int>(s.size());
    const double cut = relative_threshold * s.cwiseAbs().maxCoeff();
    std::vector<int> support;
    for (int v = 0; v < n; ++v)
        if (s[v] != 0.0 && std::abs(s[v]) > cut) support.push_back(v);
    // "Higher" is a strict total order: |s|, ties broken by index.
    auto higher = [&](int a, int b) { return std::abs(s[a]) > std::abs(s[b]) || (std::abs(s[a]) == std::abs(s[b]) && a > b); };
    std::sort(support.begin(), support.end(), higher);

    // Sweep the support from the top down (0-dimensional persistence): a vertex with no
    // higher support neighbour of its sign starts a cluster (a peak); otherwise it joins the
    // cluster of its highest such neighbour, and every other cluster it touches is merged
    // into the higher one if this vertex (the saddle) is at least saddle_ratio times that
    // cluster's own peak.
    std::vector<std::vector<int>> neighbours(n);
    for (const fem::Edge& e : geometry_.topology().edges()) {
        neighbours[e.v0].push_back(e.v1);
        neighbours[e.v1].push_back(e.v0);
    }
    std::vector<char> seen(n, 0);
    fem::UnionFind clusters(n);
    std::vector<int> peak_of(n, -1);  // valid at roots
    for (const int v : support) {
        int best = -1;  // highest processed neighbour of the same sign
        for (const int w : neighbours[v])
            if (seen[w] && (s[w] > 0) == (s[v] > 0) && (best < 0 || higher(w, best))) best = w;
        seen[v] = 1;
        if (best < 0) {
            peak_of[v] = v;
            continue;
        }
        const int root = clusters.find(best);
        clusters.unite(v, root);
        peak_of[clusters.find(v)] = peak_of[root];
        for (const int w : neighbours[v]) {
            if (!seen[w] || w == v || (s[w] > 0) != (s[v] > 0)) continue;
            const int a = clusters.find(v), b = clusters.find(w);
            if (a == b) continue;
            const int pa = peak_of[a], pb = peak_of[b];
            const int low = higher(pa, pb) ? pb : pa, high = low == pa ? pb : pa;
            if (std::abs(s[v]) >= saddle_ratio * std::abs(s[low])) {
                clusters.unite(a, b);
                peak_of[clusters.find(a)] = high;
            }
        }
    }

    std::vector<int> cluster_of_root(n, -1);
    std::vector<RecoveredSource> out;
    std::vector<double> abs_mass;
    const auto& mesh = geometry_.mesh();
    std::sort(support.begin(), support.end());
    for (const int v : support) {
        const int root = clusters.find(v);
        if (cluster_of_root[root] < 0) {
            cluster_of_root[root] = static_cast<int>(out.size());
            RecoveredSource c;
            c.vertex = peak_of[root];
            c.peak_weight = s[c.vertex];
            c.position.setZero();
            out.push_back(c);
            abs_mass.push_back(0.0);
        }
        const int k = cluster_of_root[root];
        RecoveredSource& c = out[k];
        c.vertices.push_back(v);
        c.weight += s[v];
        c.position += std::abs(s[v]) * planar_position(mesh, v);
        abs_mass[k] += std::abs(s[v]);
    }
    for (size_t k = 0; k < out.size(); ++k) out[k].position /= abs_mass[k];
    std::stable_sort(out.begin(), out.end(),
                     [](const RecoveredSource& a, const RecoveredSource& b) { return std::abs(a.weight) > std::abs(b.weight); });
    return out;
}

std::vector<SnappedSource> SourcePlacement::snap(const fem::MeshGeometry& geometry, const std::vector<PointSource>& sources) {
    const fem::VertexPartition partition(geometry.topology());
    require_planar_with_boundary(geometry, partition);
    std::vector<SnappedSource> out;
    for (const PointSource& p : sources) {
        if (!p.position.allFinite() || !std::isfinite(p.weight))
            throw std::invalid_argument("source placement: non-finite source position or weight");
        SnappedSource s;
        s.weight = p.weight;
        s.snap_distance = std::numeric_limits<double>::infinity();
        for (int v : partition.interior()) {
            const double d = (planar_position(geometry.mesh(), v) - p.position).norm();
            if (d < s.snap_distance) {
                s.snap_distance = d;
                s.vertex = v;
            }
        }
        s.position = planar_position(geometry.mesh(), s.vertex);
        out.push_back(s);
    }
    return out;
}

fem::Vector SourcePlacement::state_of(const fem::MeshGeometry& geometry, const std::vector<SnappedSource>& sources) {
    const fem::VertexPartition partition(geometry.topology());
    require_planar_with_boundary(geometry, partition);
    fem::Vector rhs = fem::Vector::Zero(partition.num_interior());
    for (const SnappedSource& s : sources) {
        if (s.vertex < 0 || s.vertex >= geometry.mesh().num_vertices() || partition.is_boundary(s.vertex))
            throw std::invalid_argument("source placement: a source must sit at an interior vertex");
        rhs[partition.local_index(s.vertex)] += s.weight;
    }
    Eigen::SimplicialLDLT<fem::SparseMatrix> solver(partition.blocks(geometry.cotan_laplacian()).II);
    if (solver.info() != Eigen::Success) throw std::runtime_error("source placement: L_II is not positive definite");
    const fem::Vector y = solver.solve(rhs);
    return partition.assemble(y, fem::Vector::Zero(partition.num_boundary()));
}

fem::Vector SourcePlacement::target_from_sources(const fem::MeshGeometry& geometry, const std::vector<PointSource>& sources,
                                                 double noise_level, std::uint64_t seed) {
    fem::Vector y = state_of(geometry, snap(geometry, sources));
    if (noise_level < 0 || !std::isfinite(noise_level))
        throw std::invalid_argument("source placement: the noise level must be finite and non-negative");
    if (noise_level > 0) {
        const fem::VertexPartition partition(geometry.topology());
        const double sigma = noise_level * y.cwiseAbs().maxCoeff();
        std::mt19937_64 rng(seed);
        for (int v : partition.interior()) y[v] += sigma * standard_normal(rng);
    }
    return y;
}

}  // namespace madcones::problems
