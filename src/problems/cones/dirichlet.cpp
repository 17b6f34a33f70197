#include "problems/cones/dirichlet.hpp"

#include <stdexcept>

namespace madcones::problems {

DirichletCones::DirichletCones(const fem::MeshGeometry& geometry, ConeSettings settings, fem::Vector boundary_values)
    : ConeProblem(geometry, std::move(settings)), partition_(geometry.topology()) {
    if (partition_.num_boundary() == 0) throw std::invalid_argument("the Dirichlet variant needs a mesh with boundary");
    // With u fixed on the boundary and no vertex inside, nothing is left to optimise (the
    // optimum is trivially u = b, no cones); the free-boundary variants still have a problem.
    if (partition_.num_interior() == 0)
        throw std::invalid_argument("every vertex lies on the boundary: with u fixed there (variant dirichlet) there is nothing "
                                    "to optimise and no place for a cone; use --variant neumann or optimal-dirichlet to "
                                    "optimise the boundary's shape instead");
    const int n = geometry.mesh().num_vertices();
    if (boundary_values.size() && boundary_values.size() != n)
        throw std::invalid_argument("boundary values need one entry per vertex");
    b_ = boundary_values.size() ? partition_.restrict_boundary(boundary_values) : fem::Vector::Zero(partition_.num_boundary());
    L_ = partition_.blocks(geometry.cotan_laplacian());
    const fem::Vector W = geometry.lumped_mass().cwiseProduct(distortion_weight());
    set_sites(partition_.interior(), std::vector<SiteKind>(partition_.num_interior(), SiteKind::cone));
    problem_.A = L_.II;
    problem_.W = partition_.restrict_interior(W);
    problem_.f = partition_.restrict_interior(geometry.angle_defect()) - L_.IB * b_;
    problem_.regularizer = site_regularizer();
    W_B_ = partition_.restrict_boundary(W);
}

ConeFields DirichletCones::fields(const fem::Vector& u, const fem::Vector& phi, const fem::Vector& mu) const {
    ConeFields out;
    const int nb = partition_.num_boundary();
    out.u = partition_.assemble(u, b_);
    out.log_scale = -out.u;
    out.phi = partition_.assemble(phi, fem::Vector::Zero(nb));
    out.mu = partition_.assemble(mu, fem::Vector::Zero(nb));
    // Geodesic curvature of the flattened boundary: k − (L u)_B (conventions.md §1 sign convention).
    const fem::Vector kB = partition_.restrict_boundary(geometry_.geodesic_curvature()) - (L_.BI * u + L_.BB * b_);
    out.boundary_curvature = partition_.assemble(fem::Vector::Zero(partition_.num_interior()), kB);
    out.energy = 0.5 * u.dot(problem_.W.cwiseProduct(u)) + 0.5 * b_.dot(W_B_.cwiseProduct(b_));
    return out;
}

}  // namespace madcones::problems
