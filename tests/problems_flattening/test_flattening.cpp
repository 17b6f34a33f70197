// The flattening of the cone solver's final cones (problems/flattening/flattening.hpp), as
// madcones writes it: every boundary variant on mushroom.off, the meshes of other
// topologies, a Gmsh sphere with a free cone, and the plain conformal map of a disc. Checked:
// a valid layout (no flip, angle sums 2π − φ inside), seams of equal length, the boundary's
// turning angles the variant optimised (straight sides for polygonal, convex for convex), and
// the spread of the log area distortion against 2u.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "../problems_cones/cgal_mesh.hpp"
#include "control/cholmod_backend.hpp"
#include "io/gmsh_shapes.hpp"
#include "problems/cones/cone_solver.hpp"
#include "problems/cones/variant_factory.hpp"
#include "problems/flattening/discrete_conformal.hpp"
#include "problems/flattening/flattening.hpp"
#include "problems/flattening/untangle.hpp"

using namespace madcones;

namespace {

const double pi = std::numbers::pi;

struct Solved {
    std::unique_ptr<test::LoadedMesh> mesh;
    std::unique_ptr<problems::ConeProblem> problem;
    problems::ConeResult result;
    problems::Flattening flattening;
};

Solved solve_and_flatten(std::unique_ptr<test::LoadedMesh> mesh, const std::string& variant, problems::ConeSettings s = {}) {
    Solved out;
    out.mesh = std::move(mesh);
    out.problem = problems::make_cone_problem(variant, *out.mesh->geometry, s);
    control::CholmodBackend backend;
    out.result = problems::solve_cones(*out.problem, backend);
    REQUIRE(out.result.solve.converged);
    const auto& fin = out.result.final_configuration();
    out.flattening = problems::flatten_with_cones(*out.mesh->geometry, fin.fields.log_scale, fin.cones);
    return out;
}

// Area-weighted standard deviation of the per-face mean of u against that of log area.
double face_std(const fem::MeshGeometry& g, const fem::Vector& per_face) {
    const fem::Vector& a = g.triangle_areas();
    const double mean = per_face.dot(a) / a.sum();
    return std::sqrt((per_face.array() - mean).square().matrix().dot(a) / a.sum());
}
double two_std_u(const fem::MeshGeometry& g, const fem::Vector& u) {
    fem::Vector f(g.mesh().num_triangles());
    for (int t = 0; t < f.size(); ++t) f[t] = (u[g.mesh().triangles(t, 0)] + u[g.mesh().triangles(t, 1)] + u[g.mesh().triangles(t, 2)]) / 3;
    return 2 * face_std(g, f);
}

// What every valid flattening must show.
void check_valid(const Solved& s) {
    const auto& st = s.flattening.stats;
    INFO("method " << st.method << ", problem: " << st.problem);
    CHECK(st.valid);
    CHECK(st.flipped == 0);
    CHECK(st.seam_mismatch <= 1e-9);
    CHECK(st.angle_error <= 1e-8);
    CHECK(st.cone_angle_error <= 1e-8);
    const double spread = st.log_area_std, expected = two_std_u(*s.mesh->geometry, s.result.final_configuration().fields.log_scale);
    INFO("std log area " << spread << ", 2 std u " << expected);
    CHECK(std::abs(spread - expected) <= 0.1 * expected + 1e-12);
    // The layout's area is the unit-area mesh's.
    double area = 0;
    const auto& w = s.flattening.layout.cut.corner_wedge;
    const auto& uv = s.flattening.layout.uv;
    for (int t = 0; t < s.mesh->mesh.num_triangles(); ++t) {
        const Eigen::Vector2d p = uv.row(w[3 * t + 1]) - uv.row(w[3 * t]), q = uv.row(w[3 * t + 2]) - uv.row(w[3 * t]);
        area += 0.5 * (p.x() * q.y() - p.y() * q.x());
    }
    CHECK(area == Approx(1.0).epsilon(1e-9));
}

// Per mesh vertex: the sum of the layout's corner angles there.
fem::Vector layout_angle_sums(const Solved& s) {
    const auto& m = s.mesh->mesh;
    const auto& w = s.flattening.layout.cut.corner_wedge;
    const auto& uv = s.flattening.layout.uv;
    fem::Vector sum = fem::Vector::Zero(m.num_vertices());
    for (int t = 0; t < m.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c) {
            const Eigen::Vector2d p = uv.row(w[3 * t + (c + 1) % 3]) - uv.row(w[3 * t + c]);
            const Eigen::Vector2d q = uv.row(w[3 * t + (c + 2) % 3]) - uv.row(w[3 * t + c]);
            sum[m.triangles(t, c)] += std::atan2(std::abs(p.x() * q.y() - p.y() * q.x()), p.dot(q));
        }
    return sum;
}

}  // namespace

TEST_CASE("every boundary variant on mushroom.off flattens validly along the boundary it optimised", "[flattening]") {
    for (const char* variant : {"dirichlet", "optimal-dirichlet", "neumann", "polygonal", "convex"}) {
        INFO(variant);
        const Solved s = solve_and_flatten(test::load_cgal("mushroom.off"), variant);
        check_valid(s);
        // At each boundary vertex the layout turns by the flattened boundary's curvature k̃ = k + (L u)_v
        // (over all of the vertex's sectors when a cut reaches it): the boundary data of the variant.
        const auto& g = *s.mesh->geometry;
        const fem::Vector& u = s.result.final_configuration().fields.log_scale;
        const fem::Vector turning = g.geodesic_curvature() + g.cotan_laplacian() * u;
        const fem::Vector sums = layout_angle_sums(s);
        int corners = 0, boundary = 0, concave = 0;
        for (int v = 0; v < s.mesh->mesh.num_vertices(); ++v) {
            if (!s.mesh->topology->is_boundary_vertex(v)) continue;
            ++boundary;
            CHECK(std::abs(sums[v] - (pi - turning[v])) <= 1e-8);
            corners += std::abs(turning[v]) > 1e-6;
            concave += turning[v] < -1e-9;
        }
        if (std::string(variant) == "polygonal") {
            CHECK(corners >= 3);               // a polygon …
            CHECK(corners <= boundary / 10);   // … with straight sides between a few corners
        }
        if (std::string(variant) == "convex") CHECK(concave == 0);
        if (std::string(variant) == "dirichlet") {
            // u = 0 on the boundary: the layout's boundary edges keep their lengths (up to the
            // one factor that scales the layout to unit area, and the small correction that
            // closes the boundary curve: 3e-5 here).
            CHECK(u.cwiseAbs().maxCoeff() > 0.1);
            const auto& loop = s.flattening.layout.boundary_wedges;
            const auto& wv = s.flattening.layout.cut.wedge_vertex;
            const auto& uv = s.flattening.layout.uv;
            double ratio_lo = 1e300, ratio_hi = 0;
            for (size_t k = 0; k < loop.size(); ++k) {
                const int a = loop[k], b = loop[(k + 1) % loop.size()];
                const double l = (s.mesh->mesh.positions.row(wv[a]) - s.mesh->mesh.positions.row(wv[b])).norm();
                const double r = (uv.row(a) - uv.row(b)).norm() / l;
                ratio_lo = std::min(ratio_lo, r);
                ratio_hi = std::max(ratio_hi, r);
            }
            CHECK(s.flattening.stats.closing_correction < 1e-4);
            CHECK(ratio_hi / ratio_lo == Approx(1.0).epsilon(1e-3));
        }
    }
}

TEST_CASE("a disc without cones gets the plain conformal map: isometric boundary, nearly conformal inside", "[flattening]") {
    problems::ConeSettings s;
    s.allow_cones = false;
    for (const char* name : {"mushroom.off", "lion-head.off"}) {
        INFO(name);
        const Solved solved = solve_and_flatten(test::load_cgal(name), "dirichlet", s);
        REQUIRE(solved.result.final_configuration().cones.empty());
        check_valid(solved);
        CHECK(solved.flattening.stats.seam_edges == 0);  // a disc is not cut
        CHECK(solved.flattening.stats.qc_mean < 1.1);    // conformal up to the discretisation
    }
}

TEST_CASE("closed meshes of genus 0 to 3 and discs with several holes flatten with their default cones", "[flattening]") {
    // The meshes of the issue whose default final cones (λ = 0.5) give a valid layout (cow
    // only after the repair of its folded legs; elephant only with its strongest cone's fan
    // split into five wedges and their angles relieved, cone_layout.hpp); pig does not
    // (doc/flattening.md §5 explains why), and is not claimed.
    for (const char* name :
         {"homer.off", "knot1.off", "eight.off", "lion-head.off", "mushroom.off", "head.off", "cow.off", "elephant.off"}) {
        INFO(name);
        check_valid(solve_and_flatten(test::load_cgal(name), "auto"));
    }
    // bull: valid too, its angle sums within 1e-8 in the Release build (1e-7 asserted: its
    // legs are shrunk by e^-24 in area, where the layout's round-off is a larger part of each
    // triangle, and other builds round differently).
    const Solved bull = solve_and_flatten(test::load_cgal("bull.off"), "auto");
    CHECK(bull.flattening.stats.valid);
    CHECK(bull.flattening.stats.flipped == 0);
    CHECK(bull.flattening.stats.angle_error <= 1e-7);
    CHECK(bull.flattening.stats.seam_mismatch <= 1e-9);
}

TEST_CASE("a Gmsh sphere with one free cone bounded below 2π flattens without a flip", "[flattening]") {
    // Unbounded, the free cone takes all 4π (no cone angle left: nothing can flatten it);
    // bounded by π, the rest of the curvature goes to a few more cones.
    auto sphere = test::load_unit_area(io::generate_sphere(1.0, 0.12));
    problems::ConeSettings s;
    s.free_cones = {0};
    s.angle_lower = 0;
    s.angle_upper = pi;
    const Solved solved = solve_and_flatten(std::move(sphere), "closed", s);
    INFO(solved.result.final_configuration().cones.size() << " cones");
    REQUIRE(solved.result.final_configuration().cones.size() >= 2);
    check_valid(solved);
}

TEST_CASE("the exact discrete conformal metric: angle sums to round-off, unfolded without a flip", "[flattening]") {
    // lion-head with its default cone (isometric boundary) and knot1 without cones (a flat torus).
    for (const char* name : {"lion-head.off", "knot1.off"}) {
        INFO(name);
        const Solved s = solve_and_flatten(test::load_cgal(name), "auto");
        const auto& g = *s.mesh->geometry;
        const auto& fin = s.result.final_configuration();
        const int n = s.mesh->mesh.num_vertices();
        fem::Vector target = fem::Vector::Constant(n, 2 * pi);
        for (const auto& c : fin.cones) target[c.vertex] -= c.angle;
        std::vector<char> fixed(n, 0);
        for (int v = 0; v < n; ++v) fixed[v] = s.mesh->topology->is_boundary_vertex(v);
        const auto metric = problems::discrete_conformal_metric(g, fin.fields.log_scale, target, fixed);
        CHECK(metric.converged);
        CHECK(metric.iterations <= 20);
        CHECK(metric.angle_error <= 1e-11);
        CHECK(metric.degenerate == 0);
        for (int v = 0; v < n; ++v)
            if (fixed[v]) CHECK(metric.u[v] == fin.fields.log_scale[v]);  // the boundary keeps its lengths
        const auto layout = problems::layout_in_metric(g, s.flattening.layout.cut, metric.edge_length);
        const auto quality = problems::measure_layout(g, layout);
        CHECK(quality.flipped == 0);
        CHECK(quality.seam_mismatch <= 1e-9);
        for (int v = 0; v < n; ++v)
            if (!fixed[v]) CHECK(std::abs(quality.angle_sum[v] - target[v]) <= 1e-8);
        // Every edge of the layout has the metric's length (unfolding is exact; relative to the
        // mean edge, as near lion-head's strong cone edges are 1e-6 of it).
        const auto& top = *s.mesh->topology;
        const double mean = metric.edge_length.mean();
        double worst = 0;
        for (int t = 0; t < top.num_triangles(); ++t)
            for (int c = 0; c < 3; ++c) {
                const int a = layout.cut.corner_wedge[3 * t + (c + 1) % 3], b = layout.cut.corner_wedge[3 * t + (c + 2) % 3];
                const double l = metric.edge_length[top.triangle_edge(t, c)];
                worst = std::max(worst, std::abs((layout.uv.row(a) - layout.uv.row(b)).norm() - l) / mean);
            }
        CHECK(worst <= 1e-8);  // round-off accumulated over ≈ 100 unfolding steps
    }
}

TEST_CASE("the local repair lowers the flips of a folded layout and leaves its boundary alone", "[flattening]") {
    // cow.off's default cones fold the harmonic layout in the legs (doc/flattening.md §5).
    auto m = test::load_cgal("cow.off");
    auto problem = problems::make_cone_problem("auto", *m->geometry, {});
    control::CholmodBackend backend;
    const auto r = problems::solve_cones(*problem, backend);
    const auto& fin = r.final_configuration();
    std::vector<int> cone_vertices;
    for (const auto& c : fin.cones) cone_vertices.push_back(c.vertex);
    problems::ConeLayout layout = problems::layout_with_scale_factor(*m->geometry, fin.fields.log_scale, cone_vertices);
    // The scaled metric's weights fold less near these strong cones, on the same boundary.
    const auto scaled = problems::layout_with_scale_factor(*m->geometry, fin.fields.log_scale, cone_vertices,
                                                           problems::HarmonicWeights::scaled_metric);
    const int flips_input = problems::measure_layout(*m->geometry, layout).flipped;
    const auto scaled_quality = problems::measure_layout(*m->geometry, scaled);
    INFO("flips: input weights " << flips_input << ", scaled metric " << scaled_quality.flipped);
    CHECK(scaled_quality.flipped < flips_input);
    CHECK(scaled_quality.seam_mismatch <= 1e-9);
    for (int w : layout.boundary_wedges) CHECK(scaled.uv.row(w) == layout.uv.row(w));
    const problems::ConeLayout before = layout;
    const auto report = problems::untangle_flips(*m->geometry, fin.fields.log_scale, layout);
    REQUIRE(report.flipped_before > 0);
    CHECK(report.flipped_after == 0);  // 10 flips: the Tutte patches and the kernel moves remove them all
    CHECK(problems::measure_layout(*m->geometry, layout).flipped == report.flipped_after);
    for (int w : layout.boundary_wedges) CHECK(layout.uv.row(w) == before.uv.row(w));
    int moved = 0;
    for (int w = 0; w < layout.cut.num_wedges(); ++w) moved += layout.uv.row(w) != before.uv.row(w);
    CHECK(moved == report.moved);
    CHECK(moved < layout.cut.num_wedges() / 4);  // local
}

TEST_CASE("a strong cone's layout is the exact discrete conformal one: conformal, not just unfolded", "[flattening]") {
    // lion-head's one cone has angle defect 1.81π: the linearised boundary curve needs a 24 %
    // correction to close, and that layout has σ₁/σ₂ ≈ 1.9 almost everywhere. The exact metric
    // closes by itself.
    const Solved s = solve_and_flatten(test::load_cgal("lion-head.off"), "auto");
    const auto& st = s.flattening.stats;
    CHECK(st.method == "discrete conformal");
    CHECK(st.valid);
    CHECK(st.qc_mean < 1.1);
    std::vector<int> cones;
    for (const auto& c : s.result.final_configuration().cones) cones.push_back(c.vertex);
    const auto linear = problems::layout_with_scale_factor(*s.mesh->geometry, s.result.final_configuration().fields.log_scale, cones);
    CHECK(linear.closing_correction > problems::kLargeClosingCorrection);
}
