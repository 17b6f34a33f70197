// Closed surfaces of genus 0–3, the sphere of §9, invariance under rigid motion, scaling
// and vertex permutation, and robustness to noise and re-tessellation (§7.2).
#include <Eigen/Geometry>
#include <numbers>
#include <map>
#include <numeric>
#include <random>

#include "cgal_mesh.hpp"
#include "control/cholmod_backend.hpp"
#include "fem/refinement.hpp"
#include "io/gmsh_shapes.hpp"
#include "problems/cones/cone_solver.hpp"
#include "problems/cones/variant_factory.hpp"

using namespace madcones;

namespace {
problems::ConeResult solve(const test::LoadedMesh& m, problems::ConeSettings s = {}) {
    auto problem = problems::make_cone_problem("auto", *m.geometry, s);
    control::CholmodBackend backend;
    auto r = problems::solve_cones(*problem, backend);
    CHECK(r.solve.converged);
    CHECK(r.solve.certificate.relative_gap() <= 1e-9);
    CHECK(r.solve.certificate.kkt_residual() <= 1e-10);
    return r;
}
}  // namespace

TEST_CASE("closed surfaces of genus 0, 1, 2 and 3 solve", "[cones][closed]") {
    const std::pair<const char*, int> cases[] = {{"cow.off", 0}, {"knot.off", 1}, {"eight.off", 2}, {"elephant.off", 3}};
    for (const auto& [name, genus] : cases) {
        INFO(name);
        auto m = test::load_cgal(name);
        REQUIRE(m->topology->genus() == genus);
        const auto r = solve(*m);
        double sum = 0;
        for (const auto& c : r.raw.cones) sum += c.angle;
        CHECK(sum == Approx(2 * std::numbers::pi * (2 - 2 * genus)).margin(1e-9));
    }
}

TEST_CASE("a sphere puts a cone at every vertex, unless one cone is free (§9)", "[cones][closed]") {
    auto m = test::load_unit_area(io::generate_sphere(1.0, 0.2));
    const int n = m->mesh.num_vertices();
    const auto every = solve(*m);
    // The optimum is the curvature measure itself: zero distortion, total angle 4π.
    CHECK(static_cast<int>(every.raw.cones.size()) >= n * 9 / 10);
    CHECK(every.raw.energy < 1e-6);
    CHECK(every.raw.absolute_angle == Approx(4 * std::numbers::pi).margin(1e-9));
    problems::ConeSettings s;
    s.free_cones = {0};
    const auto one_free = solve(*m, s);
    INFO("cones with one free cone: " << one_free.raw.cones.size());
    CHECK(one_free.raw.cones.size() < every.raw.cones.size() / 4);
    CHECK(one_free.objective() < every.objective());
}

TEST_CASE("rigid motion, uniform scaling and vertex permutation change nothing", "[cones][invariance]") {
    io::MeshReadReport report;
    const fem::SurfaceMesh original = io::read_mesh(test::cgal_mesh_path("bull.off"), &report);
    auto reference_mesh = test::load_unit_area(original);
    const auto reference = solve(*reference_mesh);

    fem::SurfaceMesh moved = original;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    moved.positions = ((original.positions * R.transpose() * 3.7).rowwise() + Eigen::RowVector3d(5, -2, 11)).eval();
    const auto moved_result = solve(*test::load_unit_area(moved));
    CHECK(moved_result.objective() == Approx(reference.objective()).epsilon(1e-9));
    REQUIRE(moved_result.raw.cones.size() == reference.raw.cones.size());
    for (size_t k = 0; k < reference.raw.cones.size(); ++k) {
        CHECK(moved_result.raw.cones[k].vertex == reference.raw.cones[k].vertex);
        CHECK(moved_result.raw.cones[k].angle == Approx(reference.raw.cones[k].angle).margin(1e-9));
    }

    // Permute the vertices: new index p[v] for old vertex v.
    const int n = original.num_vertices();
    std::vector<int> p(n);
    std::iota(p.begin(), p.end(), 0);
    std::shuffle(p.begin(), p.end(), std::mt19937(42));
    fem::SurfaceMesh permuted = original;
    for (int v = 0; v < n; ++v) permuted.positions.row(p[v]) = original.positions.row(v);
    for (int t = 0; t < original.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c) permuted.triangles(t, c) = p[original.triangles(t, c)];
    const auto perm_result = solve(*test::load_unit_area(permuted));
    CHECK(perm_result.objective() == Approx(reference.objective()).epsilon(1e-9));
    REQUIRE(perm_result.raw.cones.size() == reference.raw.cones.size());
    std::map<int, double> expected, got;
    for (const auto& c : reference.raw.cones) expected[p[c.vertex]] = c.angle;
    for (const auto& c : perm_result.raw.cones) got[c.vertex] = c.angle;
    for (const auto& [v, a] : expected) {
        REQUIRE(got.count(v) == 1);
        CHECK(got[v] == Approx(a).margin(1e-9));
    }
}

TEST_CASE("noise and re-tessellation change cone count and energy by less than 10% (§7.2)", "[cones][robustness]") {
    io::MeshReadReport report;
    const fem::SurfaceMesh original = io::read_mesh(test::cgal_mesh_path("bull.off"), &report);
    auto base_mesh = test::load_unit_area(original);
    const auto base = solve(*base_mesh);
    const auto& fin = base.final_configuration();

    // Noise: each vertex moved along a random direction by 1% of the mean edge length.
    fem::SurfaceMesh noisy = base_mesh->mesh;
    std::mt19937 rng(7);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const double h = base_mesh->geometry->mean_edge_length();
    for (int v = 0; v < noisy.num_vertices(); ++v)
        noisy.positions.row(v) += 0.01 * h * Eigen::RowVector3d(gauss(rng), gauss(rng), gauss(rng));
    // Re-tessellation: one uniform 1→4 split (same surface, four times the triangles).
    fem::SurfaceMesh refined = fem::refine_uniformly(base_mesh->mesh, *base_mesh->topology).mesh;

    for (const auto& [what, mesh] : {std::pair<const char*, const fem::SurfaceMesh*>{"noisy", &noisy}, {"refined", &refined}}) {
        INFO(what);
        const auto r = solve(*test::load_unit_area(*mesh));
        const auto& f = r.final_configuration();
        INFO("cones " << f.cones.size() << " vs " << fin.cones.size() << ", energy " << f.energy << " vs " << fin.energy);
        CHECK(std::abs(double(f.cones.size()) - double(fin.cones.size())) <= 0.1 * fin.cones.size());
        CHECK(f.energy == Approx(fin.energy).epsilon(0.1));
    }
}
