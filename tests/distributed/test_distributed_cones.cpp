// The distributed active-point solver (control::solve_active_point_distributed on the cone
// problem of a distributed mesh, problems::make_distributed_cone_problem) against the serial
// one (control::solve_active_point on problems::make_cone_problem) on libcgal-demo meshes:
// the same objective to 1e-9 relative, a certified optimum, and the same atoms with the same
// weights. Serially and under mpirun -n 2.
#include <map>

#include "control/active_point.hpp"
#include "control/backend_factory.hpp"
#include "distributed_fixtures.hpp"
#include "problems/cones/distributed_cone_solver.hpp"
#include "problems/cones/distributed_cones.hpp"
#include "problems/cones/variant_factory.hpp"

using namespace madcones;
using namespace madcones::test;

TEST_CASE("the distributed active-point solver finds the serial optimum", "[distributed][cones]") {
    const std::map<std::string, std::string> expected_variant = {
        {"cow.off", "closed"}, {"elephant.off", "closed"}, {"mushroom.off", "dirichlet"}, {"lion-head.off", "dirichlet"}};
    for (const auto& [name, variant] : expected_variant) {
        INFO(name);
        const fem::SurfaceMesh whole = unit_area_cgal_mesh(name);
        const problems::ConeSettings settings;

        // Serial, on every rank (the reference).
        const fem::Topology top(whole.triangles, whole.num_vertices());
        const fem::MeshGeometry geo(whole, top);
        const auto serial_problem = problems::make_cone_problem("auto", geo, settings);
        REQUIRE(serial_problem->variant() == variant);
        const control::SolveResult serial = control::solve_active_point(serial_problem->control_problem());
        REQUIRE(serial.converged);
        const fem::Vector serial_mu = serial_problem->fields(serial).mu;  // per vertex

        // Distributed.
        const fem::DistributedMesh d = distribute(whole);
        const fem::Topology local_top(d.local.triangles, d.local.num_vertices());
        const fem::MeshGeometry local_geo(d.local, local_top);
        const problems::DistributedConeProblem dp = problems::make_distributed_cone_problem("auto", d, local_geo, settings);
        CHECK(dp.variant == variant);
        const control::DistributedSolveResult dist = control::solve_active_point_distributed(dp.control);
        REQUIRE(dist.converged);
        CHECK(dist.certificate.primal == Approx(serial.certificate.primal).epsilon(1e-9));
        CHECK(std::abs(dist.certificate.relative_gap()) < 1e-9);
        CHECK(dist.backend.find("over the MPI ranks") != std::string::npos);

        // The atoms, as vertices of the whole mesh: each owner names its own.
        fem::Vector input_of_control(dp.vertex_of_control.size());
        for (size_t c = 0; c < dp.vertex_of_control.size(); ++c) input_of_control[c] = d.input[dp.vertex_of_control[c]];
        const fem::Vector atom_vertices = dp.control.layout.values_at(dist.atoms, input_of_control);
        fem::Vector dist_mu = fem::Vector::Zero(whole.num_vertices());
        for (size_t a = 0; a < dist.atoms.size(); ++a) dist_mu[static_cast<int>(atom_vertices[a])] = dist.weights[a];
        const double scale = serial_mu.cwiseAbs().maxCoeff();
        CHECK((dist_mu - serial_mu).cwiseAbs().maxCoeff() <= 1e-7 * scale);
        int serial_atoms = 0;
        for (int v = 0; v < whole.num_vertices(); ++v) serial_atoms += serial_mu[v] != 0.0;
        CHECK(static_cast<int>(dist.atoms.size()) == serial_atoms);

        // Every rank's entries of μ agree with the atoms list.
        double owned_sum = 0;
        for (int i = 0; i < dist.mu.size(); ++i) owned_sum += dist.mu[i];
        CHECK(dp.control.layout.sum(owned_sum) == Approx(dist.weights.sum()).epsilon(1e-12));
    }
}

TEST_CASE("solve_cones_distributed gives solve_cones' raw, merged and final cones", "[distributed][cones]") {
    // elephant: 40 atoms in clusters that merge; cow: 8 final cones; lion-head: a cluster of
    // three on the Dirichlet disc; the free-boundary variants on mushroom and lion-head (their
    // boundary controls stay through the merges and the re-optimisation).
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"cow.off", "auto"},          {"elephant.off", "auto"},       {"lion-head.off", "auto"},
        {"mushroom.off", "auto"},     {"mushroom.off", "neumann"},    {"lion-head.off", "optimal-dirichlet"},
        {"lion-head.off", "polygonal"}, {"mushroom.off", "convex"}};
    for (const auto& [name, variant] : cases) {
        INFO(name << " --variant " << variant);
        const fem::SurfaceMesh whole = unit_area_cgal_mesh(name);
        const fem::Topology top(whole.triangles, whole.num_vertices());
        const fem::MeshGeometry geo(whole, top);
        const auto serial_problem = problems::make_cone_problem(variant, geo, {});
        auto backend = control::make_backend("cholmod");
        problems::ConeSolveOptions opt;
        opt.method = "pdap";
        const problems::ConeResult serial = problems::solve_cones(*serial_problem, *backend, opt);

        const fem::DistributedMesh d = distribute(whole);
        const fem::Topology local_top(d.local.triangles, d.local.num_vertices());
        const fem::MeshGeometry local_geo(d.local, local_top);
        const auto dp = problems::make_distributed_cone_problem(variant, d, local_geo, {});
        CHECK(dp.variant == serial_problem->variant());
        const problems::DistributedConeResult dist = problems::solve_cones_distributed(dp, d, opt);
        CHECK(dist.solve.certificate.primal == Approx(serial.solve.certificate.primal).epsilon(1e-9));

        auto same_cones = [](const std::vector<problems::Cone>& a, const std::vector<problems::Cone>& b) {
            if (a.size() != b.size()) return false;
            for (size_t k = 0; k < a.size(); ++k)
                if (a[k].vertex != b[k].vertex || std::abs(a[k].angle - b[k].angle) > 1e-8 * (1 + std::abs(b[k].angle))) return false;
            return true;
        };
        CHECK(same_cones(dist.raw, serial.raw.cones));
        CHECK(same_cones(dist.merged, serial.merged.cones));
        REQUIRE(serial.reoptimized.has_value());
        CHECK(dist.reoptimized);
        CHECK(same_cones(dist.final_cones, serial.reoptimized->cones));
        CHECK(dist.raw_energy == Approx(serial.raw.energy).epsilon(1e-9));
        CHECK(dist.merged_energy == Approx(serial.merged.energy).epsilon(1e-9));
        CHECK(dist.final_energy == Approx(serial.reoptimized->energy).epsilon(1e-9));
        REQUIRE(dist.clusters.size() == serial.clusters.size());
        for (size_t k = 0; k < dist.clusters.size(); ++k) {
            CHECK(dist.clusters[k].members == serial.clusters[k].members);
            CHECK(dist.clusters[k].merge == serial.clusters[k].merge);
            CHECK(dist.clusters[k].merged.vertex == serial.clusters[k].merged.vertex);
        }
        UNSCOPED_INFO(name << ": " << dist.raw.size() << " raw, " << dist.merged.size() << " merged, " << dist.final_cones.size() << " final cones");
    }
}

TEST_CASE("the distributed cone problem refuses what it does not support, on every rank", "[distributed][cones]") {
    const fem::SurfaceMesh whole = unit_area_cgal_mesh("cow.off");
    const fem::DistributedMesh d = distribute(whole);
    const fem::Topology local_top(d.local.triangles, d.local.num_vertices());
    const fem::MeshGeometry local_geo(d.local, local_top);
    problems::ConeSettings s;
    CHECK_THROWS_WITH(problems::make_distributed_cone_problem("l1-foil", d, local_geo, s), Catch::Contains("does not have the l1-foil"));
    CHECK_THROWS_WITH(problems::make_distributed_cone_problem("dirichlet", d, local_geo, s), Catch::Contains("needs a mesh with boundary"));
    CHECK_THROWS_WITH(problems::make_distributed_cone_problem("neumann", d, local_geo, s), Catch::Contains("needs a mesh with boundary"));
    s.free_cones = {3};
    CHECK_THROWS_WITH(problems::make_distributed_cone_problem("closed", d, local_geo, s), Catch::Contains("no free cones"));
    // Gauss–Bonnet cannot be met: refused before any solve (not a runaway search for atoms).
    problems::ConeSettings none;
    none.allow_cones = false;
    CHECK_THROWS_WITH(problems::make_distributed_cone_problem("closed", d, local_geo, none),
                      Catch::Contains("infeasible: Gauss–Bonnet needs the cones to total 2πχ = 4π (χ = 2)"));
    const fem::SurfaceMesh genus3 = unit_area_cgal_mesh("elephant.off");
    const fem::DistributedMesh e = distribute(genus3);
    const fem::Topology e_top(e.local.triangles, e.local.num_vertices());
    const fem::MeshGeometry e_geo(e.local, e_top);
    problems::ConeSettings positive;
    positive.angle_lower = 0.0;
    CHECK_THROWS_WITH(problems::make_distributed_cone_problem("closed", e, e_geo, positive), Catch::Contains("χ = -4"));
}
