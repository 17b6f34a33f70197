// The cone layout (problems/flattening/cone_layout.hpp) on closed libcgal-demo meshes of
// genus 0–3 with cones that satisfy Gauss–Bonnet. What the construction guarantees is tested
// on all of them: seams of equal length on both sides, and the prescribed angle sums (2π − φ at
// cones, 2π elsewhere) at every vertex whose triangles are not flipped. Where u is moderate
// and the cones few (homer, a torus without cones) there is no flipped triangle at all, and
// the log area ratio has the spread of 2u. The flips elsewhere are the open part of issue 19
// (doc/flattening.md).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "../problems_cones/cgal_mesh.hpp"
#include "problems/flattening/cone_layout.hpp"
#include "problems/flattening/scale_factor.hpp"

using namespace madcones;

namespace {

double weighted_std(const fem::Vector& x, const fem::Vector& w) {
    const double mean = x.dot(w) / w.sum();
    return std::sqrt((x.array() - mean).square().matrix().dot(w) / w.sum());
}

struct Layout {
    std::unique_ptr<test::LoadedMesh> mesh;
    fem::Vector phi, u;
    problems::ConeLayout layout;
    problems::LayoutQuality quality;
};

// `count` cones of equal curvature 2πχ / count at vertices spread over the index range.
Layout layout_with_equal_cones(const std::string& name, int count) {
    Layout l;
    l.mesh = test::load_cgal(name);
    const int n = l.mesh->mesh.num_vertices();
    l.phi = fem::Vector::Zero(n);
    std::vector<int> cones;
    for (int k = 0; k < count; ++k) {
        const int v = static_cast<int>((static_cast<long>(2 * k + 1) * n) / (2 * count));
        cones.push_back(v);
        l.phi[v] = 2 * std::numbers::pi * l.mesh->topology->euler_characteristic() / count;
    }
    l.u = problems::closed_surface_scale_factor(*l.mesh->geometry, l.phi);
    l.layout = problems::layout_with_scale_factor(*l.mesh->geometry, l.u, cones);
    l.quality = problems::measure_layout(*l.mesh->geometry, l.layout);
    return l;
}

}  // namespace

TEST_CASE("cone layouts have matching seams and the prescribed angle sums wherever nothing is flipped", "[flattening]") {
    struct Case {
        const char* name;
        int cones;
    };
    for (const Case c : {Case{"cow.off", 8}, Case{"bull.off", 8}, Case{"homer.off", 6}, Case{"knot1.off", 0},
                         Case{"eight.off", 4}, Case{"elephant.off", 8}}) {
        INFO(c.name);
        const Layout l = layout_with_equal_cones(c.name, c.cones);
        const fem::SurfaceMesh& mesh = l.mesh->mesh;
        CHECK(l.quality.seam_mismatch <= 1e-9);
        CHECK(l.layout.closing_correction <= 0.05);
        std::vector<char> near_flip(mesh.num_vertices(), 0);
        for (int t = 0; t < mesh.num_triangles(); ++t) {
            const auto w = [&](int k) { return l.layout.cut.corner_wedge[3 * t + k]; };
            const Eigen::Vector2d p = l.layout.uv.row(w(1)) - l.layout.uv.row(w(0)), q = l.layout.uv.row(w(2)) - l.layout.uv.row(w(0));
            if (p.x() * q.y() - p.y() * q.x() <= 0)
                for (int k = 0; k < 3; ++k) near_flip[mesh.triangles(t, k)] = 1;
        }
        int checked = 0;
        double worst = 0;
        for (int v = 0; v < mesh.num_vertices(); ++v) {
            if (near_flip[v]) continue;
            ++checked;
            worst = std::max(worst, std::abs(l.quality.angle_sum[v] - (2 * std::numbers::pi - l.phi[v])));
        }
        CHECK(worst <= 1e-8);
        CHECK(checked >= 0.9 * mesh.num_vertices());
    }
}

TEST_CASE("with moderate u the cone layout flips nothing and its area distortion is e^{2u}", "[flattening]") {
    for (const auto& [name, cones] : {std::pair{"homer.off", 6}, std::pair{"knot1.off", 0}}) {
        INFO(name);
        const Layout l = layout_with_equal_cones(name, cones);
        const fem::SurfaceMesh& mesh = l.mesh->mesh;
        CHECK(l.quality.flipped == 0);
        double worst = 0;
        for (int v = 0; v < mesh.num_vertices(); ++v)
            worst = std::max(worst, std::abs(l.quality.angle_sum[v] - (2 * std::numbers::pi - l.phi[v])));
        CHECK(worst <= 1e-8);
        fem::Vector two_u(mesh.num_triangles());
        for (int t = 0; t < mesh.num_triangles(); ++t)
            two_u[t] = 2.0 / 3.0 * (l.u[mesh.triangles(t, 0)] + l.u[mesh.triangles(t, 1)] + l.u[mesh.triangles(t, 2)]);
        const fem::Vector& area = l.mesh->geometry->triangle_areas();
        const double measured = weighted_std(l.quality.log_area, area), predicted = weighted_std(two_u, area);
        CHECK(predicted > 0.1);
        CHECK(std::abs(measured - predicted) <= 0.1 * predicted);
    }
}

TEST_CASE("a closed genus-0 surface with fewer than two cones cannot be laid out", "[flattening]") {
    const auto m = test::load_cgal("cow.off");
    fem::Vector phi = fem::Vector::Zero(m->mesh.num_vertices());
    phi[0] = 4 * std::numbers::pi;
    const fem::Vector u = problems::closed_surface_scale_factor(*m->geometry, phi);
    CHECK_THROWS_AS(problems::layout_with_scale_factor(*m->geometry, u, {0}), std::invalid_argument);
}
