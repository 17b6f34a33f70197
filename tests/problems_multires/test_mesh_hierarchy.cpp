// The multiresolution mesh hierarchy (src/problems/cones/mesh_hierarchy.hpp): decimated
// levels are valid coarsenings, and the closest-point prolongation is a P1 interpolation.
#include <catch2/catch.hpp>
#include <cmath>

#include "problems/cones/mesh_hierarchy.hpp"
#include "problems_cones/cgal_mesh.hpp"

using namespace madcones;
using Catch::Matchers::WithinAbs;

namespace {

double mean_edge(const fem::SurfaceMesh& m) {
    double s = 0;
    for (int t = 0; t < m.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c)
            s += (m.positions.row(m.triangles(t, c)) - m.positions.row(m.triangles(t, (c + 1) % 3))).norm();
    return s / (3.0 * m.num_triangles());
}

void check_hierarchy(const std::string& name, int expected_loops) {
    const auto input = test::load_cgal(name);
    const fem::Topology& ref = *input->topology;
    REQUIRE(static_cast<int>(ref.boundary_loops().size()) == expected_loops);
    problems::HierarchyOptions opt;  // default: 4 levels, each with half the vertices
    const problems::MeshHierarchy h = problems::build_mesh_hierarchy(input->mesh, opt);
    std::string notes;
    for (const auto& n : h.notes) notes += n + "; ";
    INFO(name << ": " << notes);
    REQUIRE(h.num_levels() == 4);
    CHECK(h.finest().mesh.num_vertices() == input->mesh.num_vertices());
    CHECK(h.finest().prolongation.size() == 0);
    for (int l = 0; l < h.num_levels(); ++l) {
        const problems::MeshLevel& level = *h.levels[l];
        INFO("level " << l << ": " << level.mesh.num_vertices() << " vertices");
        CHECK(problems::validate_coarse_mesh(level.mesh, ref).empty());
        CHECK(level.topology->euler_characteristic() == ref.euler_characteristic());
        CHECK(static_cast<int>(level.topology->boundary_loops().size()) == expected_loops);
        CHECK(level.topology->num_components() == 1);
        CHECK(level.topology->is_manifold());
        CHECK_THAT(level.geometry->total_area(), WithinAbs(1.0, 1e-12));
        CHECK(level.geometry->min_corner_angle() > 1e-3);
        if (l + 1 < h.num_levels()) {
            const int nf = h.levels[l + 1]->mesh.num_vertices(), nc = level.mesh.num_vertices();
            const double ratio = static_cast<double>(nc) / nf;
            CHECK(ratio > 0.45);
            CHECK(ratio < 0.55);
            CHECK(level.prolongation.rows() == nf);
            CHECK(level.prolongation.cols() == nc);
            CHECK(static_cast<int>(level.nearest_finer.size()) == nc);
            CHECK(static_cast<int>(level.nearest_coarser_of_finer.size()) == nf);
            // Constants are reproduced exactly (rows are convex weights).
            const fem::Vector ones = level.prolongation * fem::Vector::Ones(nc);
            CHECK((ones.array() - 1.0).abs().maxCoeff() < 1e-14);
            CHECK(level.prolongation.coeffs().minCoeff() >= 0.0);
            // Edge collapses keep the surviving vertices' positions: the coarse vertices are
            // fine vertices (up to the unit-area rescaling), found exactly by nearest_finer.
            for (int v = 0; v < nc; ++v) {
                const int f = level.nearest_finer[v];
                REQUIRE(level.nearest_coarser_of_finer[f] == v);
                CHECK(level.topology->is_boundary_vertex(v) == h.levels[l + 1]->topology->is_boundary_vertex(f));
                // Its row of the prolongation is the identity.
                CHECK_THAT(level.prolongation.coeff(f, v), WithinAbs(1.0, 1e-12));
            }
        }
    }
}

}  // namespace

TEST_CASE("hierarchy of a closed mesh: valid levels of ~1/2 the vertices", "[multires][hierarchy]") {
    check_hierarchy("bull.off", 0);
}

TEST_CASE("hierarchy of a disc: valid levels, boundary kept as one loop", "[multires][hierarchy]") {
    check_hierarchy("lion-head.off", 1);
}

TEST_CASE("closest-point prolongation interpolates linear functions", "[multires][hierarchy]") {
    for (const char* name : {"bull.off", "lion-head.off"}) {
        INFO(name);
        const auto input = test::load_cgal(name);
        const fem::SurfaceMesh& fine = input->mesh;
        std::vector<int> original;
        const fem::SurfaceMesh coarse =
            problems::decimate(fine, fine.num_vertices() / 4, problems::HierarchyOptions{}, {}, &original);
        const fem::Topology ctop(coarse.triangles, coarse.num_vertices());
        REQUIRE(problems::validate_coarse_mesh(coarse, *input->topology).empty());
        const fem::SparseMatrix P = problems::closest_point_prolongation(fine, *input->topology, coarse, ctop);
        REQUIRE(P.rows() == fine.num_vertices());
        REQUIRE(P.cols() == coarse.num_vertices());
        // P x_coarse is the closest point on the coarse mesh: within a fraction of the coarse
        // edge length of the fine vertex, and much closer on average.
        const double h = mean_edge(coarse);
        double max_err = 0, sum_err = 0;
        for (int a = 0; a < 3; ++a) {
            const fem::Vector xc = coarse.positions.col(a), xf = fine.positions.col(a);
            const fem::Vector e = P * xc - xf;
            max_err = std::max(max_err, e.cwiseAbs().maxCoeff());
            sum_err += e.cwiseAbs().sum();
        }
        const double mean_err = sum_err / (3.0 * fine.num_vertices());
        INFO("coarse edge " << h << ", max error " << max_err << ", mean error " << mean_err);
        CHECK(max_err < 0.5 * h);
        CHECK(mean_err < 0.05 * h);
        // A linear function a·x + b is reproduced to the same accuracy.
        const Eigen::Vector3d dir(0.3, -0.5, 0.8);
        const fem::Vector fc = coarse.positions * dir + fem::Vector::Constant(coarse.num_vertices(), 2.0);
        const fem::Vector ff = fine.positions * dir + fem::Vector::Constant(fine.num_vertices(), 2.0);
        CHECK((P * fc - ff).cwiseAbs().maxCoeff() < 0.5 * h * dir.norm() * std::sqrt(3.0));
        // Surviving vertices are reproduced exactly; boundary vertices only see the coarse boundary.
        for (int v = 0; v < coarse.num_vertices(); ++v) CHECK_THAT(P.coeff(original[v], v), WithinAbs(1.0, 1e-12));
        for (int k = 0; k < P.outerSize(); ++k)
            for (fem::SparseMatrix::InnerIterator it(P, k); it; ++it)
                if (input->topology->is_boundary_vertex(static_cast<int>(it.row()))) CHECK(ctop.is_boundary_vertex(k));
    }
}

TEST_CASE("nearest_points finds coinciding points", "[multires][hierarchy]") {
    const auto input = test::load_cgal("bull.off");
    const fem::SurfaceMesh& m = input->mesh;
    fem::Positions sub(50, 3);
    for (int i = 0; i < 50; ++i) sub.row(i) = m.positions.row(97 * i);
    const std::vector<int> near = problems::nearest_points(sub, m.positions);
    for (int i = 0; i < 50; ++i) CHECK(near[i] == 97 * i);
    // And the brute-force answer for points off the surface.
    fem::Positions q = sub;
    q.array() += 0.013;
    const std::vector<int> nq = problems::nearest_points(q, m.positions);
    for (int i = 0; i < 50; ++i) {
        int best = 0;
        for (int v = 1; v < m.num_vertices(); ++v)
            if ((m.positions.row(v) - q.row(i)).squaredNorm() < (m.positions.row(best) - q.row(i)).squaredNorm()) best = v;
        CHECK((m.positions.row(nq[i]) - q.row(i)).squaredNorm() == (m.positions.row(best) - q.row(i)).squaredNorm());
    }
}

TEST_CASE("a hierarchy that cannot be as deep as asked says why", "[multires][hierarchy]") {
    const auto input = test::load_cgal("cow.off");  // 2904 vertices
    problems::HierarchyOptions opt;
    opt.levels = 5;
    opt.reduction = 0.25;
    opt.min_vertices = 500;
    const problems::MeshHierarchy h = problems::build_mesh_hierarchy(input->mesh, opt);
    CHECK(h.num_levels() == 2);  // 2904 → 726; 182 < 500
    REQUIRE(!h.notes.empty());
    CHECK(h.notes.front().find("stopped at 2 level") != std::string::npos);
    opt.levels = 1;
    const problems::MeshHierarchy one = problems::build_mesh_hierarchy(input->mesh, opt);
    CHECK(one.num_levels() == 1);
    CHECK(one.notes.empty());
}
