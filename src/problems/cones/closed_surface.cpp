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
    set_sites(all, std::vector<SiteKind>(n, SiteKind::cone));
    problem_.A = geometry.cotan_laplacian();
    problem_.W = geometry.lumped_mass().cwiseProduct(distortion_weight());
    problem_.f = geometry.angle_defect();
    problem_.kernel = fem::Vector::Ones(n);
    problem_.regularizer = site_regularizer();
    check_gauss_bonnet_feasible();
}

ConeFields ClosedSurfaceCones::fields(const fem::Vector& u, const fem::Vector& phi, const fem::Vector& mu) const {
    return fields_on_all_vertices(u, phi, mu);
}

}  // namespace madcones::problems
