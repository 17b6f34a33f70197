#include "problems/flattening/discrete_conformal.hpp"
#include "control/cholmod_quiet.hpp"

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace madcones::problems {

void triangle_angles(double a, double b, double c, double angle[3]) {
    const double s = 0.5 * (a + b + c);
    const double sa = s - a, sb = s - b, sc = s - c;
    if (sa <= 0 || sb <= 0 || sc <= 0) {  // degenerate: π opposite the longest side
        angle[0] = angle[1] = angle[2] = 0;
        angle[sa <= 0 ? 0 : sb <= 0 ? 1 : 2] = std::numbers::pi;
        return;
    }
    // tan(α/2) = √((s−b)(s−c) / (s(s−a))), and the same by symmetry.
    angle[0] = 2 * std::atan(std::sqrt(sb * sc / (s * sa)));
    angle[1] = 2 * std::atan(std::sqrt(sc * sa / (s * sb)));
    angle[2] = std::numbers::pi - angle[0] - angle[1];
}

namespace {

struct Metric {
    fem::Vector angle_sum;        // per vertex
    std::vector<double> cotan;    // per corner, 0 in a degenerate triangle
    fem::Vector length;           // per edge
    int degenerate = 0;
};

Metric evaluate(const fem::MeshGeometry& g, const fem::Vector& log_length, const fem::Vector& u) {
    const fem::Topology& top = g.topology();
    const auto& tri = g.mesh().triangles;
    Metric m;
    m.length.resize(top.num_edges());
    for (int e = 0; e < top.num_edges(); ++e)
        m.length[e] = std::exp(0.5 * (log_length[e] + u[top.edges()[e].v0] + u[top.edges()[e].v1]));
    m.angle_sum = fem::Vector::Zero(g.mesh().num_vertices());
    m.cotan.assign(3 * static_cast<size_t>(top.num_triangles()), 0.0);
    for (int t = 0; t < top.num_triangles(); ++t) {
        double angle[3];
        triangle_angles(m.length[top.triangle_edge(t, 0)], m.length[top.triangle_edge(t, 1)], m.length[top.triangle_edge(t, 2)],
                        angle);
        const bool flat = angle[0] == 0 || angle[1] == 0 || angle[2] == 0;
        m.degenerate += flat;
        for (int c = 0; c < 3; ++c) {
            m.angle_sum[tri(t, c)] += angle[c];
            if (!flat) m.cotan[3 * t + c] = 1 / std::tan(angle[c]);
        }
    }
    return m;
}

}  // namespace

DiscreteConformalResult discrete_conformal_metric(const fem::MeshGeometry& g, const fem::Vector& u0, const fem::Vector& target,
                                                  const std::vector<char>& fixed_in, const DiscreteConformalOptions& options) {
    const fem::Topology& top = g.topology();
    const auto& tri = g.mesh().triangles;
    const int n = g.mesh().num_vertices();
    std::vector<char> fixed = fixed_in;
    if (std::find(fixed.begin(), fixed.end(), 1) == fixed.end()) fixed[0] = 1;  // the scale of a closed surface
    std::vector<int> index(n, -1), free_vertex;
    for (int v = 0; v < n; ++v)
        if (!fixed[v]) {
            index[v] = static_cast<int>(free_vertex.size());
            free_vertex.push_back(v);
        }
    const int nf = static_cast<int>(free_vertex.size());
    fem::Vector log_length(top.num_edges());  // log ℓ² of the input, λ of the paper
    for (int e = 0; e < top.num_edges(); ++e)
        log_length[e] = 2 * std::log((g.mesh().positions.row(top.edges()[e].v0) - g.mesh().positions.row(top.edges()[e].v1)).norm());

    DiscreteConformalResult out;
    out.u = u0;
    auto gradient = [&](const Metric& m) {  // Θ − angle sums on the free vertices
        fem::Vector r(nf);
        for (int k = 0; k < nf; ++k) r[k] = target[free_vertex[k]] - m.angle_sum[free_vertex[k]];
        return r;
    };
    Metric metric = evaluate(g, log_length, out.u);
    fem::Vector r = gradient(metric);
    Eigen::CholmodDecomposition<fem::SparseMatrix, Eigen::Lower> solver;
    control::quiet_cholmod(solver);
    bool analysed = false;
    for (;;) {
        out.angle_error = nf ? r.cwiseAbs().maxCoeff() : 0.0;
        if (out.angle_error <= options.tolerance) {
            out.converged = true;
            break;
        }
        if (out.iterations >= options.max_iterations) break;
        // Hessian: the cotan Laplacian of the current lengths on the free vertices.
        std::vector<Eigen::Triplet<double>> entries;
        entries.reserve(12 * static_cast<size_t>(top.num_triangles()));
        for (int t = 0; t < top.num_triangles(); ++t)
            for (int c = 0; c < 3; ++c) {
                const double w = 0.5 * metric.cotan[3 * t + c];
                const int i = index[tri(t, (c + 1) % 3)], j = index[tri(t, (c + 2) % 3)];
                if (i >= 0) entries.emplace_back(i, i, w);
                if (j >= 0) entries.emplace_back(j, j, w);
                if (i >= 0 && j >= 0) {
                    entries.emplace_back(i, j, -w);
                    entries.emplace_back(j, i, -w);
                }
            }
        // A vertex whose triangles are all degenerate has no weight left, and the Laplacian is
        // singular there: a shift of 1e-10 of the mean diagonal keeps it positive definite
        // (such a vertex then moves along its own gradient, the line search decides how far)
        // and changes the step elsewhere by about as little.
        double trace = 0;
        for (const auto& e : entries)
            if (e.row() == e.col()) trace += e.value();
        const double shift = 1e-10 * std::max(trace / std::max(nf, 1), 1e-300);
        for (int k = 0; k < nf; ++k) entries.emplace_back(k, k, shift);
        fem::SparseMatrix H(nf, nf);
        H.setFromTriplets(entries.begin(), entries.end());
        if (!analysed) {
            solver.analyzePattern(H);
            analysed = true;
        }
        solver.factorize(H);
        if (solver.info() != Eigen::Success) break;
        // The energy's gradient is r = Θ − angle sums and its Hessian H (angle sums fall by
        // H d to first order): the Newton step solves H d = −r.
        const fem::Vector d = -solver.solve(r);
        // Line search on the directional derivative φ'(t) = r(u + t d)·d of the convex
        // energy along d: accept t when the trapezoidal estimate of the decrease is at least
        // 1e-4 of the linear one (exact for a quadratic); halve t otherwise.
        const double slope0 = r.dot(d);
        double t = 1;
        fem::Vector trial_u = out.u;
        Metric trial;
        fem::Vector trial_r;
        bool accepted = false;
        for (int halving = 0; halving < 60; ++halving, t *= 0.5) {
            trial_u = out.u;
            for (int k = 0; k < nf; ++k) trial_u[free_vertex[k]] += t * d[k];
            trial = evaluate(g, log_length, trial_u);
            trial_r = gradient(trial);
            const double slope = trial_r.dot(d);
            if (0.5 * (slope0 + slope) <= 1e-4 * slope0) {
                accepted = true;
                break;
            }
        }
        if (!accepted) break;
        out.u = trial_u;
        metric = std::move(trial);
        r = trial_r;
        ++out.iterations;
    }
    out.edge_length = metric.length;
    out.degenerate = metric.degenerate;
    return out;
}

}  // namespace madcones::problems
