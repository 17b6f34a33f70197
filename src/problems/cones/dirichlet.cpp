#include "problems/cones/dirichlet.hpp"

#include <stdexcept>

namespace madcones::problems {

DirichletCones::DirichletCones(const fem::MeshGeometry& geometry, ConeSettings settings, fem::Vector boundary_values)
    : ConeProblem(geometry, std::move(settings)), partition_(geometry.topology()) {
    if (partition_.num_boundary() == 0) throw std::invalid_argument("the Dirichlet variant needs a mesh with boundary");
    const int n = geometry.mesh().num_vertices();
    if (boundary_values.size() && boundary_values.size() != n)
        throw std::invalid_argument("boundary values need one entry per vertex");
    b_ = boundary_values.size() ? partition_.restrict_boundary(boundary_values) : fem::Vector::Zero(partition_.num_boundary());
    const auto L = partition_.blocks(geometry.cotan_laplacian());
    const fem::Vector W = geometry.lumped_mass().cwiseProduct(distortion_weight());
    problem_.A = L.II;
    problem_.W = partition_.restrict_interior(W);
    problem_.f = partition_.restrict_interior(geometry.angle_defect()) - L.IB * b_;
    problem_.regularizer = cone_regularizer(partition_.interior());
    M_B_ = partition_.restrict_boundary(W);
}

ConeFields DirichletCones::fields(const control::SolveResult& r) const {
    ConeFields out;
    const int nb = partition_.num_boundary();
    out.u = partition_.assemble(r.u, b_);
    out.log_scale = -out.u;
    out.phi = partition_.assemble(r.phi, fem::Vector::Zero(nb));
    out.mu = partition_.assemble(r.mu, fem::Vector::Zero(nb));
    // Boundary curvature of the flattening: k − (L u)_B (the Neumann data the cones induce).
    const auto L = partition_.blocks(geometry_.cotan_laplacian());
    const fem::Vector kB = partition_.restrict_boundary(geometry_.geodesic_curvature()) - (L.BI * r.u + L.BB * b_);
    out.boundary_curvature = partition_.assemble(fem::Vector::Zero(partition_.num_interior()), kB);
    out.energy = 0.5 * r.u.dot(problem_.W.cwiseProduct(r.u)) + 0.5 * b_.dot(M_B_.cwiseProduct(b_));
    return out;
}

}  // namespace madcones::problems
