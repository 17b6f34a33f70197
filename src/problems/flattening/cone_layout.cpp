#include "problems/flattening/cone_layout.hpp"
#include "control/cholmod_quiet.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "fem/partition.hpp"
#include "problems/flattening/discrete_conformal.hpp"

namespace madcones::problems {

namespace {

long long edge_key(int a, int b) { return a < b ? (static_cast<long long>(a) << 32) | b : (static_cast<long long>(b) << 32) | a; }


// Per wedge of `cut`, the sum of a per-corner quantity (index 3t + c) over its corners.
fem::Vector sum_per_wedge(const fem::CutGraph& cut, const std::vector<double>& per_corner) {
    fem::Vector sum = fem::Vector::Zero(cut.num_wedges());
    for (size_t k = 0; k < per_corner.size(); ++k) sum[cut.corner_wedge[k]] += per_corner[k];
    return sum;
}

// The shift s ≥ 0 for which Σ min(c_i + s, hi) = total (total < hi·n; bisection: the sum
// is monotone in s).
double capped_shift(const std::vector<double>& c, double hi, double total) {
    auto sum = [&](double s) {
        double out = 0;
        for (double x : c) out += std::min(x + s, hi);
        return out;
    };
    double a = 0, b = 2 * std::numbers::pi * static_cast<double>(c.size());
    for (int it = 0; it < 200 && b - a > 1e-15; ++it) (sum(0.5 * (a + b)) < total ? a : b) = 0.5 * (a + b);
    return 0.5 * (a + b);
}

}  // namespace

std::vector<double> prescribed_corner_angles(const fem::MeshGeometry& geometry, const fem::Vector& u) {
    const fem::SurfaceMesh& mesh = geometry.mesh();
    const int f = mesh.num_triangles();
    const fem::CornerAngles& theta = geometry.corner_angles();
    const fem::CornerAngles& cot = geometry.corner_cotangents();
    std::vector<double> angle(3 * static_cast<size_t>(f));
    for (int t = 0; t < f; ++t)
        for (int c = 0; c < 3; ++c) {
            const int ci = (c + 1) % 3, cj = (c + 2) % 3;
            const double uv = u[mesh.triangles(t, c)], ui = u[mesh.triangles(t, ci)], uj = u[mesh.triangles(t, cj)];
            angle[3 * t + c] = theta(t, c) - 0.5 * cot(t, cj) * (uv - ui) - 0.5 * cot(t, ci) * (uv - uj);
        }
    return angle;
}

bool relieve_overfull_wedges(const fem::MeshGeometry& geometry, const fem::CutGraph& cut, std::vector<double>& corner_angle) {
    const fem::SurfaceMesh& mesh = geometry.mesh();
    const int n = mesh.num_vertices(), nw = cut.num_wedges();
    const fem::Vector wedge_angle = sum_per_wedge(cut, corner_angle);
    const fem::Vector wedge_corners = sum_per_wedge(cut, std::vector<double>(corner_angle.size(), 1.0));
    std::vector<std::vector<int>> corners(n);
    for (int k = 0; k < 3 * mesh.num_triangles(); ++k) corners[mesh.triangles(k / 3, k % 3)].push_back(k);
    std::vector<char> overfull(n, 0);
    for (int w = 0; w < nw; ++w)
        if (wedge_angle[w] > kMaxCornerAngle * wedge_corners[w] && !geometry.topology().is_boundary_vertex(cut.wedge_vertex[w]))
            overfull[cut.wedge_vertex[w]] = 1;
    bool changed = false;
    for (int v = 0; v < n; ++v) {
        if (!overfull[v]) continue;
        std::vector<double> c;
        double total = 0;
        for (int k : corners[v]) c.push_back(corner_angle[k]), total += corner_angle[k];
        if (!(total < kMaxCornerAngle * static_cast<double>(c.size()))) continue;  // no fan can hold it
        const double shift = capped_shift(c, kMaxCornerAngle, total);
        for (size_t i = 0; i < c.size(); ++i) corner_angle[corners[v][i]] = std::min(c[i] + shift, kMaxCornerAngle);
        changed = true;
    }
    return changed;
}

// The cotan Laplacian of the cut mesh in the scaled metric e^{(u_i+u_j)/2}ℓ_ij rather than
// the input's: the coordinates of a flat metric's layout are discrete harmonic for its own
// cotan weights (linear precision), so with these weights the extension reproduces the
// layout the scaled lengths describe wherever they are nearly flat — near strong cones, where
// u changes a lot within one ring, the input's weights do not (the discrete counterpart of
// the conformal invariance of harmonic maps fails there and the extension folds). A triangle
// whose scaled lengths violate the triangle inequality contributes nothing.
static fem::SparseMatrix scaled_metric_laplacian(const fem::MeshGeometry& geometry, const fem::Vector& u, const fem::CutGraph& cut) {
    const fem::SurfaceMesh& mesh = geometry.mesh();
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(12 * static_cast<size_t>(mesh.num_triangles()));
    for (int t = 0; t < mesh.num_triangles(); ++t) {
        double length[3], angle[3];
        for (int c = 0; c < 3; ++c) {
            const int a = mesh.triangles(t, (c + 1) % 3), b = mesh.triangles(t, (c + 2) % 3);
            length[c] = scaled_length(mesh, u, a, b);
        }
        triangle_angles(length[0], length[1], length[2], angle);
        if (angle[0] == 0 || angle[1] == 0 || angle[2] == 0) continue;
        for (int c = 0; c < 3; ++c) {
            const double w = 0.5 / std::tan(angle[c]);
            const int i = cut.corner_wedge[3 * t + (c + 1) % 3], j = cut.corner_wedge[3 * t + (c + 2) % 3];
            entries.emplace_back(i, i, w);
            entries.emplace_back(j, j, w);
            entries.emplace_back(i, j, -w);
            entries.emplace_back(j, i, -w);
        }
    }
    fem::SparseMatrix L(cut.num_wedges(), cut.num_wedges());
    L.setFromTriplets(entries.begin(), entries.end());
    return L;
}

ConeLayout layout_with_scale_factor(const fem::MeshGeometry& geometry, const fem::Vector& u, const std::vector<int>& cones,
                                    HarmonicWeights weights) {
    const fem::SurfaceMesh& mesh = geometry.mesh();
    const fem::Topology& topology = geometry.topology();
    ConeLayout out;
    // No wedge wider than kMaxWedgeAngle in the scaled metric (fem::WedgeLimit).
    fem::WedgeLimit limit;
    limit.max_angle = kMaxWedgeAngle;
    limit.max_mean_corner_angle = kMaxMeanCornerAngle;
    limit.corner_angle = prescribed_corner_angles(geometry, u);
    out.cut = fem::make_cut_graph(mesh, topology, cones, &limit);
    if (relieve_overfull_wedges(geometry, out.cut, limit.corner_angle)) out.cut = fem::make_cut_graph(mesh, topology, cones, &limit);
    if (topology.is_closed() && out.cut.num_cut_edges == 0)
        throw std::invalid_argument("a closed surface of genus 0 needs at least two cones to be cut open");

    // The cut mesh: one vertex per wedge, at its mesh vertex's position.
    const int nw = out.cut.num_wedges();
    fem::SurfaceMesh disc;
    disc.positions.resize(nw, 3);
    for (int w = 0; w < nw; ++w) disc.positions.row(w) = mesh.positions.row(out.cut.wedge_vertex[w]);
    disc.triangles = out.cut.cut_triangles();
    const fem::Topology disc_topology(disc.triangles, nw);
    const fem::MeshGeometry disc_geometry(disc, disc_topology);
    if (disc_topology.boundary_loops().size() != 1) throw std::logic_error("cone layout: the cut mesh is not a disc");
    out.boundary_wedges = disc_topology.boundary_loops().front();
    const std::vector<int>& loop = out.boundary_wedges;
    const int nb = static_cast<int>(loop.size());

    // Turning angles π − (wedge angle) at the boundary wedges (they sum to 2π).
    const fem::Vector wedge_angle = sum_per_wedge(out.cut, limit.corner_angle);
    std::vector<double> direction(nb);
    double alpha = 0;
    for (int i = 0; i < nb; ++i) {
        if (i > 0) alpha += std::numbers::pi - wedge_angle[loop[i]];
        direction[i] = alpha;
    }

    // One scaled length per mesh edge on the boundary (a seam's two sides share it), closed by
    // the least change Σ (ℓ*_e − ℓ̃_e)² / ℓ̃_e with Σ_e ℓ*_e S_e = 0, S_e the sum of the unit
    // tangents of e's occurrences.
    // (Topology has no vertex-pair lookup; a map over the edges, once per layout.)
    std::unordered_map<long long, int> edge_of;
    for (int e = 0; e < topology.num_edges(); ++e) edge_of[edge_key(topology.edges()[e].v0, topology.edges()[e].v1)] = e;
    std::unordered_map<int, int> slot;  // mesh edge → index among the boundary's edges
    std::vector<int> occurrence(nb);
    std::vector<double> scaled;
    std::vector<Eigen::Vector2d> tangent_sum;
    for (int i = 0; i < nb; ++i) {
        const int a = out.cut.wedge_vertex[loop[i]], b = out.cut.wedge_vertex[loop[(i + 1) % nb]];
        const int e = edge_of.at(edge_key(a, b));
        auto [it, fresh] = slot.emplace(e, static_cast<int>(scaled.size()));
        if (fresh) {
            scaled.push_back(scaled_length(mesh, u, a, b));
            tangent_sum.push_back(Eigen::Vector2d::Zero());
        }
        occurrence[i] = it->second;
        tangent_sum[it->second] += Eigen::Vector2d(std::cos(direction[i]), std::sin(direction[i]));
    }
    Eigen::Matrix2d N = Eigen::Matrix2d::Zero();
    Eigen::Vector2d gap = Eigen::Vector2d::Zero();
    for (size_t k = 0; k < scaled.size(); ++k) {
        N += scaled[k] * tangent_sum[k] * tangent_sum[k].transpose();
        gap += scaled[k] * tangent_sum[k];
    }
    // N is singular when every boundary edge is a seam whose sides cancel (a torus without
    // cones): the curve then closes by itself in that direction, and no length changes for it.
    double total_length = 0;
    for (double l : scaled) total_length += l;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(N);
    Eigen::Vector2d lambda = Eigen::Vector2d::Zero();
    for (int k = 0; k < 2; ++k)  // directions in which seams cancel need (and allow) no change
        if (eig.eigenvalues()[k] > 1e-12 * total_length)
            lambda += eig.eigenvectors().col(k) * (eig.eigenvectors().col(k).dot(gap) / eig.eigenvalues()[k]);
    double change = 0, norm = 0;
    std::vector<double> closed(scaled.size());
    for (size_t k = 0; k < scaled.size(); ++k) {
        closed[k] = scaled[k] - scaled[k] * tangent_sum[k].dot(lambda);
        change += (closed[k] - scaled[k]) * (closed[k] - scaled[k]);
        norm += scaled[k] * scaled[k];
    }
    out.closing_correction = std::sqrt(change / norm);

    // The boundary polygon, then x and y harmonic inside (cotan weights of the input mesh).
    out.uv = Eigen::MatrixX2d::Zero(nw, 2);
    Eigen::Vector2d point = Eigen::Vector2d::Zero();
    std::vector<double> arc(nb);
    double perimeter = 0;
    for (int i = 0; i < nb; ++i) {
        out.uv.row(loop[i]) = point;
        arc[i] = perimeter;
        point += closed[occurrence[i]] * Eigen::Vector2d(std::cos(direction[i]), std::sin(direction[i]));
        perimeter += closed[occurrence[i]];
    }
    // What the correction could not close (round-off, or a direction in which seams cancel:
    // on knot1 5e-10) is spread along the curve by arc length instead of left in one edge.
    for (int i = 0; i < nb; ++i) out.uv.row(loop[i]) -= (arc[i] / perimeter) * point.transpose();
    const fem::VertexPartition partition(disc_topology);
    if (partition.num_interior() > 0) {
        const auto blocks = partition.blocks(weights == HarmonicWeights::scaled_metric ? scaled_metric_laplacian(geometry, u, out.cut)
                                                                                         : disc_geometry.cotan_laplacian());
        Eigen::CholmodDecomposition<fem::SparseMatrix, Eigen::Lower> interior;
        control::quiet_cholmod(interior);
        interior.compute(blocks.II);
        if (interior.info() != Eigen::Success) throw std::runtime_error("cone layout: the cut mesh's Laplacian is not positive definite");
        for (int d = 0; d < 2; ++d) {
            const fem::Vector xb = partition.restrict_boundary(out.uv.col(d));
            const fem::Vector xi = interior.solve(-(blocks.IB * xb));
            out.uv.col(d) = partition.assemble(xi, xb);
        }
    }
    return out;
}

ConeLayout layout_in_metric(const fem::MeshGeometry& geometry, fem::CutGraph cut, const fem::Vector& edge_length) {
    const fem::Topology& topology = geometry.topology();
    const int f = topology.num_triangles();
    ConeLayout out;
    out.cut = std::move(cut);
    const auto& wedge = out.cut.corner_wedge;
    const int nw = out.cut.num_wedges();
    out.uv = Eigen::MatrixX2d::Zero(nw, 2);
    std::vector<char> placed(nw, 0), visited(f, 0);
    auto length = [&](int t, int c) { return edge_length[topology.triangle_edge(t, c)]; };  // opposite corner c
    // The third corner x of triangle t, left of the directed edge p → q (corners c+1, c+2).
    auto place_third = [&](int t, int c) {
        const int p = (c + 1) % 3, q = (c + 2) % 3;
        double angle[3];
        triangle_angles(length(t, 0), length(t, 1), length(t, 2), angle);
        const Eigen::Vector2d P = out.uv.row(wedge[3 * t + p]), Q = out.uv.row(wedge[3 * t + q]);
        const Eigen::Vector2d along = (Q - P).normalized();
        const double a = angle[p];
        const Eigen::Vector2d dir(std::cos(a) * along.x() - std::sin(a) * along.y(), std::sin(a) * along.x() + std::cos(a) * along.y());
        out.uv.row(wedge[3 * t + c]) = P + length(t, q) * dir;  // |px| is the side opposite q
        placed[wedge[3 * t + c]] = 1;
    };
    std::vector<int> queue;
    queue.reserve(f);
    for (int start = 0; start < f; ++start) {  // one start: the disc is connected
        if (visited[start]) continue;
        out.uv.row(wedge[3 * start]) = Eigen::Vector2d::Zero();
        out.uv.row(wedge[3 * start + 1]) = Eigen::Vector2d(length(start, 2), 0);
        placed[wedge[3 * start]] = placed[wedge[3 * start + 1]] = 1;
        place_third(start, 2);
        visited[start] = 1;
        queue.push_back(start);
        for (size_t head = queue.size() - 1; head < queue.size(); ++head) {
            const int t = queue[head];
            for (int c = 0; c < 3; ++c) {
                const int e = topology.triangle_edge(t, c);
                const auto& across = topology.edge_triangles(e);
                if (across.size() != 2 || out.cut.cut[e]) continue;
                const int s = across[0] == t ? across[1] : across[0];
                if (visited[s]) continue;
                visited[s] = 1;
                for (int k = 0; k < 3; ++k)
                    if (topology.triangle_edge(s, k) == e && !placed[wedge[3 * s + k]]) place_third(s, k);
                queue.push_back(s);
            }
        }
    }
    fem::SurfaceMesh disc;
    disc.positions = Eigen::MatrixX3d::Zero(nw, 3);
    disc.triangles = out.cut.cut_triangles();
    const fem::Topology disc_topology(disc.triangles, nw);
    if (disc_topology.boundary_loops().size() != 1) throw std::logic_error("cone layout: the cut mesh is not a disc");
    out.boundary_wedges = disc_topology.boundary_loops().front();
    return out;
}

LayoutQuality measure_layout(const fem::MeshGeometry& geometry, const ConeLayout& layout) {
    const fem::SurfaceMesh& mesh = geometry.mesh();
    const fem::Topology& topology = geometry.topology();
    const int f = mesh.num_triangles();
    LayoutQuality q;
    q.angle_sum = fem::Vector::Zero(mesh.num_vertices());
    q.log_area.resize(f);
    const auto& wedge = layout.cut.corner_wedge;
    for (int t = 0; t < f; ++t) {
        const int w[3] = {wedge[3 * t], wedge[3 * t + 1], wedge[3 * t + 2]};
        const double area = layout.signed_area(t);
        if (!(area > 0)) ++q.flipped;
        q.log_area[t] = std::log(std::abs(area) / geometry.triangle_areas()[t]);
        for (int c = 0; c < 3; ++c) {
            const Eigen::Vector2d p = layout.uv.row(w[(c + 1) % 3]) - layout.uv.row(w[c]);
            const Eigen::Vector2d r = layout.uv.row(w[(c + 2) % 3]) - layout.uv.row(w[c]);
            q.angle_sum[mesh.triangles(t, c)] += std::atan2(std::abs(p.x() * r.y() - p.y() * r.x()), p.dot(r));
        }
    }
    double seam_length = 0;
    int seam_sides = 0;
    for (int e = 0; e < topology.num_edges(); ++e) {
        if (!layout.cut.cut[e]) continue;
        double length[2];
        for (int s = 0; s < 2; ++s) {
            const int t = topology.edge_triangles(e)[s];
            int wa = -1, wb = -1;
            for (int c = 0; c < 3; ++c) {
                if (mesh.triangles(t, c) == topology.edges()[e].v0) wa = wedge[3 * t + c];
                if (mesh.triangles(t, c) == topology.edges()[e].v1) wb = wedge[3 * t + c];
            }
            length[s] = (layout.uv.row(wa) - layout.uv.row(wb)).norm();
        }
        q.seam_mismatch = std::max(q.seam_mismatch, std::abs(length[0] - length[1]));
        seam_length += length[0] + length[1];
        seam_sides += 2;
    }
    if (seam_sides > 0) q.seam_mismatch /= seam_length / seam_sides;
    return q;
}

}  // namespace madcones::problems
