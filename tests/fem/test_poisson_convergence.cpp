// P1 Poisson problems with known exact solutions converge at O(h²) in L² under uniform
// refinement (with the new vertices projected onto the exact geometry).
#include <Eigen/SparseCholesky>
#include <catch2/catch.hpp>
#include <functional>

#include "fem/partition.hpp"
#include "fem/refinement.hpp"
#include "io/gmsh_shapes.hpp"

using namespace madcones;

namespace {
using Field = std::function<double(const Eigen::Vector3d&)>;

fem::Vector sample(const fem::SurfaceMesh& m, const Field& f) {
    fem::Vector v(m.num_vertices());
    for (int i = 0; i < m.num_vertices(); ++i) v[i] = f(m.positions.row(i).transpose());
    return v;
}

double l2_error(const fem::MeshGeometry& geo, const fem::Vector& uh, const fem::Vector& u) {
    const fem::Vector e = uh - u;
    return std::sqrt(e.dot(geo.consistent_mass() * e));
}

// Observed orders log2(e_k / e_{k+1}) over successive refinement levels.
std::vector<double> observed_rates(const std::vector<double>& errors) {
    std::vector<double> r;
    for (size_t k = 1; k < errors.size(); ++k) r.push_back(std::log2(errors[k - 1] / errors[k]));
    return r;
}
}  // namespace

TEST_CASE("Poisson on a Gmsh sphere converges at O(h^2) in L2", "[fem][convergence]") {
    // -Δu + u = g on the unit sphere with u = xy (a degree-2 spherical harmonic, Δu = -6u),
    // so g = 7xy. The +u term makes the closed-surface problem non-singular.
    const Field u = [](const Eigen::Vector3d& p) { return p.x() * p.y(); };
    const Field g = [&](const Eigen::Vector3d& p) { return 7.0 * u(p); };
    fem::SurfaceMesh mesh = io::generate_sphere(1.0, 0.5);
    const auto project = fem::sphere_projection(Eigen::Vector3d::Zero(), 1.0);
    std::vector<double> errors;
    for (int level = 0; level < 5; ++level) {
        fem::Topology top(mesh.triangles, mesh.num_vertices());
        fem::MeshGeometry geo(mesh, top);
        const fem::SparseMatrix A = geo.cotan_laplacian() + geo.consistent_mass();
        Eigen::SimplicialLDLT<fem::SparseMatrix> solver(A);
        REQUIRE(solver.info() == Eigen::Success);
        const fem::Vector uh = solver.solve(geo.consistent_mass() * sample(mesh, g));
        errors.push_back(l2_error(geo, uh, sample(mesh, u)));
        if (level < 4) mesh = fem::refine_uniformly(mesh, top, project).mesh;
    }
    const auto rates = observed_rates(errors);
    for (size_t k = 0; k < rates.size(); ++k) {
        INFO("level " << k + 1 << " error " << errors[k + 1] << " rate " << rates[k]);
        CHECK(rates[k] > 1.8);
        CHECK(rates[k] < 2.3);
    }
}

TEST_CASE("Dirichlet Poisson on a Gmsh disc converges at O(h^2) in L2", "[fem][convergence]") {
    // -Δu = f on the unit disc, u = (1 - r²)(1 + x) vanishes on the circle, f = 4 + 8x.
    const Field u = [](const Eigen::Vector3d& p) { return (1 - p.x() * p.x() - p.y() * p.y()) * (1 + p.x()); };
    const Field f = [](const Eigen::Vector3d& p) { return 4.0 + 8.0 * p.x(); };
    fem::SurfaceMesh mesh = io::generate_disk(1.0, 0.3);
    const auto project = fem::disk_boundary_projection(1.0);
    std::vector<double> errors;
    for (int level = 0; level < 5; ++level) {
        fem::Topology top(mesh.triangles, mesh.num_vertices());
        fem::MeshGeometry geo(mesh, top);
        fem::VertexPartition part(top);
        const auto L = part.blocks(geo.cotan_laplacian());
        const auto M = part.blocks(geo.consistent_mass());
        const fem::Vector fv = sample(mesh, f), uv = sample(mesh, u);
        // Boundary nodes lie on the circle, where u = 0 exactly.
        Eigen::SimplicialLDLT<fem::SparseMatrix> solver(L.II);
        REQUIRE(solver.info() == Eigen::Success);
        const fem::Vector rhs = M.II * part.restrict_interior(fv) + M.IB * part.restrict_boundary(fv);
        const fem::Vector uh = part.assemble(solver.solve(rhs), fem::Vector::Zero(part.num_boundary()));
        errors.push_back(l2_error(geo, uh, uv));
        if (level < 4) mesh = fem::refine_uniformly(mesh, top, project).mesh;
    }
    const auto rates = observed_rates(errors);
    for (size_t k = 0; k < rates.size(); ++k) {
        INFO("level " << k + 1 << " error " << errors[k + 1] << " rate " << rates[k]);
        CHECK(rates[k] > 1.8);
        CHECK(rates[k] < 2.3);
    }
}
