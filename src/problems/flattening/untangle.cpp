#include "problems/flattening/untangle.hpp"

#include "problems/flattening/discrete_conformal.hpp"

#include <Eigen/LU>
#include <Eigen/SparseLU>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

namespace madcones::problems {

namespace {

int count_flips(const ConeLayout& layout, int faces, std::vector<int>* which = nullptr) {
    int flips = 0;
    for (int t = 0; t < faces; ++t) {
        if (!(layout.signed_area(t) > 0)) {
            ++flips;
            if (which) which->push_back(t);
        }
    }
    return flips;
}

// The Chebyshev centre of the kernel of wedge w's star: max s subject to, for every
// triangle (w, a, b) in counter-clockwise order, cross(a − x, b − x) ≥ s |b − a|, i.e. x at
// least s to the left of the line a → b. A 3-variable LP with a few constraints, solved by
// trying every triple of them as the active set. Empty if the best s is not positive.
std::optional<Eigen::RowVector2d> kernel_centre(const ConeLayout& layout, const std::vector<int>& wedge,
                                               const std::vector<int>& star, int w) {
    struct HalfPlane {
        Eigen::Vector2d n;  // unit inward normal
        double c;           // n·x ≥ c + s
    };
    std::vector<HalfPlane> planes;
    for (int t : star) {
        int k = 0;
        while (wedge[3 * t + k] != w) ++k;
        const Eigen::Vector2d a = layout.uv.row(wedge[3 * t + (k + 1) % 3]), b = layout.uv.row(wedge[3 * t + (k + 2) % 3]);
        const Eigen::Vector2d e = b - a;
        const double len = e.norm();
        if (!(len > 0)) return std::nullopt;
        const Eigen::Vector2d n(-e.y() / len, e.x() / len);  // left of a → b
        planes.push_back({n, n.dot(a)});
    }
    std::optional<Eigen::RowVector2d> best;
    double best_s = 0;
    const int m = static_cast<int>(planes.size());
    for (int i = 0; i < m; ++i)
        for (int j = i + 1; j < m; ++j)
            for (int k = j + 1; k < m; ++k) {
                Eigen::Matrix3d A;
                Eigen::Vector3d rhs;
                const int idx[3] = {i, j, k};
                for (int r = 0; r < 3; ++r) {
                    A.row(r) << planes[idx[r]].n.x(), planes[idx[r]].n.y(), -1.0;
                    rhs[r] = planes[idx[r]].c;
                }
                const Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
                if (!lu.isInvertible()) continue;
                const Eigen::Vector3d z = lu.solve(rhs);  // (x, y, s)
                if (!(z[2] > best_s)) continue;
                bool feasible = true;
                for (const auto& p : planes) feasible &= p.n.dot(z.head<2>()) >= p.c + z[2] - 1e-12 * (1 + std::abs(p.c));
                if (feasible) {
                    best_s = z[2];
                    best = z.head<2>().transpose();
                }
            }
    return best;
}

}  // namespace

UntangleReport untangle_flips(const fem::MeshGeometry& geometry, const fem::Vector& log_scale, ConeLayout& layout, int max_rings) {
    const fem::SurfaceMesh& mesh = geometry.mesh();
    const int f = mesh.num_triangles(), n = mesh.num_vertices();
    const auto& wedge = layout.cut.corner_wedge;
    const int nw = layout.cut.num_wedges();
    UntangleReport report;
    std::vector<int> flipped;
    report.flipped_before = report.flipped_after = count_flips(layout, f, &flipped);
    if (flipped.empty()) return report;

    std::vector<std::vector<int>> vertex_triangles(n);
    for (int t = 0; t < f; ++t)
        for (int c = 0; c < 3; ++c) vertex_triangles[mesh.triangles(t, c)].push_back(t);
    std::vector<char> on_boundary(nw, 0);
    for (int w : layout.boundary_wedges) on_boundary[w] = 1;
    const auto& angle = geometry.corner_angles();

    // Rings of mesh vertices around the flips, grown breadth first: ring[v] = distance.
    std::vector<int> ring(n, -1), frontier;
    for (int t : flipped)
        for (int c = 0; c < 3; ++c)
            if (ring[mesh.triangles(t, c)] < 0) {
                ring[mesh.triangles(t, c)] = 0;
                frontier.push_back(mesh.triangles(t, c));
            }
    int reached = 0;
    const Eigen::MatrixX2d original = layout.uv;
    Eigen::MatrixX2d best = layout.uv;
    for (int rings = 1; rings <= max_rings; rings *= 2) {
        while (reached < rings) {  // grow the rings up to `rings`
            std::vector<int> next;
            for (int v : frontier)
                for (int t : vertex_triangles[v])
                    for (int c = 0; c < 3; ++c)
                        if (ring[mesh.triangles(t, c)] < 0) {
                            ring[mesh.triangles(t, c)] = reached + 1;
                            next.push_back(mesh.triangles(t, c));
                        }
            frontier = std::move(next);
            ++reached;
        }
        // Free: the UV vertices of the region's mesh vertices that are not on the layout's boundary.
        std::vector<int> index(nw, -1), free;
        for (int t = 0; t < f; ++t)
            for (int c = 0; c < 3; ++c) {
                const int v = mesh.triangles(t, c), w = wedge[3 * t + c];
                if (ring[v] >= 0 && ring[v] < rings && !on_boundary[w] && index[w] < 0) {
                    index[w] = static_cast<int>(free.size());
                    free.push_back(w);
                }
            }
        if (free.empty()) break;
        // Σ_j w_ij (x_i − x_j) = 0 with mean-value weights w_ij = Σ tan(θ_i/2) / r_ij over the
        // triangles at i that hold the edge ij (θ_i the angle at i, r_ij the length, both of the
        // scaled metric).
        std::vector<Eigen::Triplet<double>> entries;
        Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(static_cast<Eigen::Index>(free.size()), 2);
        for (int t = 0; t < f; ++t)
            for (int c = 0; c < 3; ++c) {
                const int i = index[wedge[3 * t + c]];
                if (i < 0) continue;
                // The angle at i in the scaled metric (the mesh's where its lengths degenerate).
                double length[3], scaled_angle[3];
                for (int e = 0; e < 3; ++e) {
                    const int a = mesh.triangles(t, (e + 1) % 3), b = mesh.triangles(t, (e + 2) % 3);
                    length[e] = scaled_length(mesh, log_scale, a, b);
                }
                triangle_angles(length[0], length[1], length[2], scaled_angle);
                const double theta = scaled_angle[c] > 0 && scaled_angle[c] < std::numbers::pi ? scaled_angle[c] : angle(t, c);
                const double half = std::tan(0.5 * theta);
                const int vi = mesh.triangles(t, c);
                for (int k : {1, 2}) {
                    const int cj = (c + k) % 3, vj = mesh.triangles(t, cj), wj = wedge[3 * t + cj];
                    const double r = scaled_length(mesh, log_scale, vi, vj);
                    const double weight = half / r;
                    entries.emplace_back(i, i, weight);
                    if (index[wj] >= 0)
                        entries.emplace_back(i, index[wj], -weight);
                    else
                        rhs.row(i) += weight * layout.uv.row(wj);
                }
            }
        fem::SparseMatrix A(static_cast<Eigen::Index>(free.size()), static_cast<Eigen::Index>(free.size()));
        A.setFromTriplets(entries.begin(), entries.end());
        Eigen::SparseLU<fem::SparseMatrix> lu(A);
        if (lu.info() != Eigen::Success) break;
        const Eigen::MatrixX2d x = lu.solve(rhs);
        for (size_t k = 0; k < free.size(); ++k) layout.uv.row(free[k]) = x.row(static_cast<Eigen::Index>(k));
        const int flips = count_flips(layout, f);
        report.rings = rings;
        if (flips < report.flipped_after) {
            report.flipped_after = flips;
            best = layout.uv;
        }
        if (flips == 0) break;
        layout.uv = original;  // each region starts from the layout as it was
    }
    layout.uv = best;

    // Last, one vertex at a time: an interior UV vertex of a triangle that is still flipped
    // goes to the point of its star's kernel farthest from the kernel's edges (the Chebyshev
    // centre of the half-planes in which each of its triangles keeps a positive area), when
    // the kernel is not empty. Its neighbours stay, so nothing else can flip.
    std::vector<std::vector<int>> wedge_triangles(nw);
    for (int t = 0; t < f; ++t)
        for (int c = 0; c < 3; ++c) wedge_triangles[wedge[3 * t + c]].push_back(t);
    for (int round = 0; round < 3 && report.flipped_after > 0; ++round) {
        std::vector<int> still;
        count_flips(layout, f, &still);
        bool moved = false;
        for (int t : still)
            for (int c = 0; c < 3; ++c) {
                const int w = wedge[3 * t + c];
                if (on_boundary[w]) continue;
                if (const auto x = kernel_centre(layout, wedge, wedge_triangles[w], w)) {
                    layout.uv.row(w) = *x;
                    moved = true;
                    break;
                }
            }
        report.flipped_after = count_flips(layout, f);
        if (!moved) break;
    }
    report.moved = 0;
    for (int w = 0; w < nw; ++w) report.moved += layout.uv.row(w) != original.row(w);
    return report;
}

}  // namespace madcones::problems
