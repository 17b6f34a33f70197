#include "problems/cones/closed_surface.hpp"

#include <numeric>
#include <stdexcept>

namespace madcones::problems {

ClosedSurfaceCones::ClosedSurfaceCones(const fem::MeshGeometry& geometry, ConeSettings settings)
    : ConeProblem(geometry, std::move(settings)) {
    if (!geometry.topology().is_closed()) throw std::invalid_argument("the closed-surface variant needs a mesh without boundary");
    const int n = geometry.mesh().num_vertices();
    std::vector<int> all(n);
    std::iota(all.begin(), all.end(), 0);
    problem_.A = geometry.cotan_laplacian();
    problem_.W = geometry.lumped_mass().cwiseProduct(distortion_weight());
    problem_.f = geometry.angle_defect();
    problem_.kernel = fem::Vector::Ones(n);
    problem_.regularizer = cone_regularizer(all);
}

ConeFields ClosedSurfaceCones::fields(const control::SolveResult& r) const {
    ConeFields out;
    out.u = r.u;
    out.log_scale = -r.u;
    out.phi = r.phi;
    out.mu = r.mu;
    out.boundary_curvature = fem::Vector::Zero(r.u.size());
    out.energy = 0.5 * r.u.dot(problem_.W.cwiseProduct(r.u));
    return out;
}

}  // namespace madcones::problems
