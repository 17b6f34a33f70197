#include "problems/cones/free_boundary.hpp"

#include <limits>
#include <stdexcept>

namespace madcones::problems {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

FreeBoundaryConeProblem::FreeBoundaryConeProblem(const fem::MeshGeometry& geometry, ConeSettings settings, Term boundary_term)
    : ConeProblem(geometry, std::move(settings)) {
    const fem::Topology& top = geometry.topology();
    if (top.is_closed()) throw std::invalid_argument("this variant needs a mesh with boundary");
    const int n = geometry.mesh().num_vertices();
    std::vector<int> vertices(n);
    std::vector<SiteKind> kinds(n);
    int nb = 0;
    for (int v = 0; v < n; ++v) {
        vertices[v] = v;
        kinds[v] = top.is_boundary_vertex(v) ? SiteKind::boundary_data : SiteKind::cone;
        nb += top.is_boundary_vertex(v);
    }
    set_sites(vertices, kinds);
    const fem::Vector w_E = distortion_weight();
    // A boundary vertex outside U_E would leave the scale factor near a free boundary to a
    // Cauchy problem for the Laplacian (u and its normal derivative continued from the measured
    // region): unique but unstable, and the discrete Newton systems become singular to round-off
    // (measured on mushroom.off: Stage II stalls with |F| ≈ 4e-6 and u ≈ 1e10).
    int masked_boundary = 0, example = -1;
    for (int v = 0; v < n; ++v)
        if (top.is_boundary_vertex(v) && w_E[v] == 0.0) {
            ++masked_boundary;
            if (example < 0) example = v;
        }
    if (masked_boundary)
        throw std::invalid_argument(
            "the distortion is not measured at " + std::to_string(masked_boundary) + " boundary vertices (e.g. vertex " +
            std::to_string(example) + "): with a free boundary the problem is then ill-posed; keep the boundary in U_E "
            "(distortion weight > 0) or use the dirichlet variant");
    problem_.A = geometry.cotan_laplacian();
    problem_.W = geometry.lumped_mass().cwiseProduct(w_E);
    problem_.f = geometry.angle_defect() + geometry.geodesic_curvature();
    problem_.kernel = fem::Vector::Ones(n);
    problem_.regularizer = site_regularizer(std::vector<Term>(nb, boundary_term));
    check_gauss_bonnet_feasible();
}

ConeFields FreeBoundaryConeProblem::fields(const fem::Vector& u, const fem::Vector& phi, const fem::Vector& mu) const {
    ConeFields out = fields_on_all_vertices(u, phi, mu);
    for (int v = 0; v < u.size(); ++v)
        if (site_kind(v) == SiteKind::boundary_data) {
            out.boundary_curvature[v] = mu[v];
            out.mu[v] = 0.0;
        }
    return out;
}

NeumannCones::NeumannCones(const fem::MeshGeometry& g, ConeSettings s)
    : FreeBoundaryConeProblem(g, std::move(s), Term{0.0, -kInf, kInf}) {}

OptimalDirichletCones::OptimalDirichletCones(const fem::MeshGeometry& g, ConeSettings s)
    : FreeBoundaryConeProblem(g, std::move(s), Term{0.0, -kInf, kInf}) {}

namespace {
double boundary_lambda(const ConeSettings& s) { return s.boundary_lambda < 0 ? s.lambda : s.boundary_lambda; }
}  // namespace

PolygonalBoundaryCones::PolygonalBoundaryCones(const fem::MeshGeometry& g, ConeSettings s)
    : FreeBoundaryConeProblem(g, s, Term{boundary_lambda(s), -kInf, kInf}) {}

ConvexBoundaryCones::ConvexBoundaryCones(const fem::MeshGeometry& g, ConeSettings s)
    : FreeBoundaryConeProblem(g, std::move(s), Term{0.0, 0.0, kInf}) {}

}  // namespace madcones::problems
