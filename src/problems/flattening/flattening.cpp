#include "problems/flattening/flattening.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "problems/flattening/discrete_conformal.hpp"
#include "problems/flattening/untangle.hpp"

namespace madcones::problems {

namespace {

// Singular values σ₁ ≥ σ₂ of the linear map taking triangle t of the mesh to its UV image,
// as (σ₁σ₂ signed by orientation, σ₁/σ₂). With J = [[a, b], [c, d]] in an orthonormal frame
// of the triangle's plane, σ₁,₂ = |q ± r| with q = ½|(a + d, c − b)|, r = ½|(a − d, c + b)|.
std::pair<double, double> stretch(const fem::SurfaceMesh& mesh, const Eigen::MatrixX2d& uv, int t, const int w[3]) {
    const Eigen::Vector3d p0 = mesh.positions.row(mesh.triangles(t, 0)), p1 = mesh.positions.row(mesh.triangles(t, 1)),
                          p2 = mesh.positions.row(mesh.triangles(t, 2));
    const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0;
    const double l1 = e1.norm();
    // Triangle in its own frame: (l1, 0) and (bx, by), by > 0.
    const double bx = e2.dot(e1) / l1, by = e1.cross(e2).norm() / l1;
    const Eigen::Vector2d q1 = uv.row(w[1]) - uv.row(w[0]), q2 = uv.row(w[2]) - uv.row(w[0]);
    // J maps (l1, 0) → q1 and (bx, by) → q2.
    const Eigen::Vector2d col0 = q1 / l1, col1 = (q2 - bx * col0) / by;
    const double a = col0.x(), b = col1.x(), c = col0.y(), d = col1.y();
    const double q = 0.5 * std::hypot(a + d, c - b), r = 0.5 * std::hypot(a - d, c + b);
    const double det = a * d - b * c;
    const double ratio = std::abs(q - r) > 0 ? (q + r) / std::abs(q - r) : std::numeric_limits<double>::infinity();
    return {det, ratio};
}

// Scales `layout` to the mesh's area and measures it.
Flattening measured(const fem::MeshGeometry& geometry, const std::vector<Cone>& cones, ConeLayout layout) {
    const fem::SurfaceMesh& mesh = geometry.mesh();
    const fem::Topology& topology = geometry.topology();
    Flattening out;
    out.layout = std::move(layout);

    // Scale to the mesh's area: the layout then measures distortion against the mesh as is
    // (unit area for the cone problem's mesh), whatever constant u carries.
    const auto& wedge = out.layout.cut.corner_wedge;
    const int f = mesh.num_triangles();
    double uv_area = 0;
    for (int t = 0; t < f; ++t) uv_area += std::abs(out.layout.signed_area(t));
    if (uv_area > 0) out.layout.uv *= std::sqrt(geometry.total_area() / uv_area);
    // In the first quadrant, touching both axes, as texture coordinates usually are.
    const Eigen::RowVector2d corner = out.layout.uv.colwise().minCoeff();
    out.layout.uv.rowwise() -= corner;

    const LayoutQuality quality = measure_layout(geometry, out.layout);
    FlatteningStats& s = out.stats;
    s.flipped = quality.flipped;
    s.seam_mismatch = quality.seam_mismatch;
    s.closing_correction = out.layout.closing_correction;
    s.wedges = out.layout.cut.num_wedges();
    s.seam_edges = out.layout.cut.num_cut_edges;

    out.log_area.resize(f);
    out.conformal.resize(f);
    const fem::Vector& area = geometry.triangle_areas();
    const double total = geometry.total_area();
    double mean = 0, sq = 0, qc_sq = 0;
    for (int t = 0; t < f; ++t) {
        const int w[3] = {wedge[3 * t], wedge[3 * t + 1], wedge[3 * t + 2]};
        const auto [det, ratio] = stretch(mesh, out.layout.uv, t, w);
        out.log_area[t] = std::log(std::abs(det));
        out.conformal[t] = ratio;
        const double a = area[t] / total;
        mean += a * out.log_area[t];
        sq += a * out.log_area[t] * out.log_area[t];
        s.log_area_max = std::max(s.log_area_max, std::abs(out.log_area[t]));
        s.qc_mean += a * ratio;
        qc_sq += a * ratio * ratio;
        s.qc_max = std::max(s.qc_max, ratio);
    }
    s.log_area_rms = std::sqrt(sq);
    s.log_area_std = std::sqrt(std::max(0.0, sq - mean * mean));
    s.qc_rms = std::sqrt(qc_sq);

    fem::Vector target = fem::Vector::Constant(mesh.num_vertices(), 2 * std::numbers::pi);
    std::vector<char> is_cone(mesh.num_vertices(), 0);
    for (const auto& c : cones) {
        target[c.vertex] -= c.angle;
        is_cone[c.vertex] = 1;
    }
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (topology.is_boundary_vertex(v)) continue;  // the boundary's angles are free (its curve)
        const double e = std::abs(quality.angle_sum[v] - target[v]);
        s.angle_error = std::max(s.angle_error, e);
        if (is_cone[v]) s.cone_angle_error = std::max(s.cone_angle_error, e);
    }
    s.valid = s.flipped == 0 && s.angle_error <= kMaxAngleError;
    if (!s.valid) {
        char buf[160];
        if (s.flipped > 0)
            std::snprintf(buf, sizeof buf, "%d of %d triangles flipped in the layout (worst angle-sum error %.2g rad)", s.flipped, f,
                          s.angle_error);
        else
            std::snprintf(buf, sizeof buf, "angle sums off by up to %.2g rad (more than %g)", s.angle_error, kMaxAngleError);
        s.problem = buf;
    }
    return out;
}

}  // namespace

Flattening flatten_with_cones(const fem::MeshGeometry& geometry, const fem::Vector& log_scale, const std::vector<Cone>& cones) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<int> cone_vertices;
    for (const auto& c : cones) cone_vertices.push_back(c.vertex);
    Flattening out = measured(geometry, cones, layout_with_scale_factor(geometry, log_scale, cone_vertices));
    out.stats.method = "harmonic";
    if (!out.stats.valid) {
        // The same boundary, x and y harmonic for the scaled metric's weights instead. Its
        // Laplacian can be singular (degenerate scaled triangles cutting a vertex off): then
        // it is no better.
        try {
            Flattening scaled = measured(
                geometry, cones, layout_with_scale_factor(geometry, log_scale, cone_vertices, HarmonicWeights::scaled_metric));
            scaled.stats.method = "harmonic (scaled metric)";
            if (scaled.stats.valid || scaled.stats.flipped < out.stats.flipped) out = std::move(scaled);
        } catch (const std::runtime_error&) {
        }
    }
    if (!out.stats.valid && out.stats.flipped > 0) {
        // Then the cheap local repair around the flips (untangle.hpp).
        ConeLayout repaired = out.layout;
        const UntangleReport r = untangle_flips(geometry, log_scale, repaired);  // keeps the layout if its solve fails
        if (r.flipped_after < r.flipped_before) {
            Flattening local = measured(geometry, cones, std::move(repaired));
            local.stats.method = out.stats.method + ", untangled";
            local.stats.untangled = r.moved;
            if (local.stats.valid || local.stats.flipped < out.stats.flipped) out = std::move(local);
        }
    }
    if (!out.stats.valid || out.stats.closing_correction > kLargeClosingCorrection) {
        // The harmonic extension folds (near strong cones, or between boundary loops), or
        // the boundary curve of the linearised metric needed a large correction to close
        // (a strong cone: lion-head's 1.8π one needs 24 %, and the layout is then far from
        // conformal everywhere): lay the disc out in the exact discretely conformal metric
        // instead, which closes by itself and where no non-degenerate triangle can flip.
        // Same cut, same boundary values of u.
        const bool was_valid = out.stats.valid;
        const fem::Topology& topology = geometry.topology();
        const int n = geometry.mesh().num_vertices();
        fem::Vector target = fem::Vector::Constant(n, 2 * std::numbers::pi);
        for (const auto& c : cones) target[c.vertex] -= c.angle;
        std::vector<char> fixed(n, 0);
        for (int v = 0; v < n; ++v) fixed[v] = topology.is_boundary_vertex(v);
        const DiscreteConformalResult metric = discrete_conformal_metric(geometry, log_scale, target, fixed);
        Flattening exact = measured(geometry, cones, layout_in_metric(geometry, out.layout.cut, metric.edge_length));
        exact.stats.method = "discrete conformal";
        exact.stats.newton_iterations = metric.iterations;
        exact.stats.degenerate = metric.degenerate;
        if (metric.converged && exact.stats.valid) {
            if (!was_valid || exact.stats.qc_mean < out.stats.qc_mean) out = std::move(exact);
        } else if (!was_valid) {
            // The exact metric degenerates (some triangle cannot keep positive angles with
            // these cones on this mesh): keep the harmonic layout, whose distortion is
            // measured honestly, and say that the exact one was tried.
            out.stats.newton_iterations = metric.iterations;
            out.stats.degenerate = metric.degenerate;
            char buf[160];
            std::snprintf(buf, sizeof buf, "; the exact discrete conformal metric leaves %d degenerate triangles%s", metric.degenerate,
                          metric.converged ? "" : " (Newton stopped)");
            out.stats.problem += buf;
        }
    }
    out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

}  // namespace madcones::problems
