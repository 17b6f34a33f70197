#include "problems/flattening/scale_factor.hpp"
#include "control/cholmod_quiet.hpp"

#include <Eigen/CholmodSupport>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "control/state_operator.hpp"
#include "fem/partition.hpp"

namespace madcones::problems {

fem::Vector closed_surface_scale_factor(const fem::MeshGeometry& geometry, const fem::Vector& phi) {
    const int n = geometry.mesh().num_vertices();
    const control::StateOperator op(geometry.cotan_laplacian(), fem::Vector::Ones(n));
    fem::Vector u = op.solve(phi - geometry.angle_defect());
    u.array() -= u.mean();
    return u;
}

fem::Vector isometric_boundary_scale_factor(const fem::MeshGeometry& geometry, const fem::Vector& phi) {
    const fem::VertexPartition partition(geometry.topology());
    const fem::Vector zero = fem::Vector::Zero(static_cast<Eigen::Index>(partition.boundary().size()));
    if (partition.num_interior() == 0) return partition.assemble(fem::Vector(), zero);
    const auto blocks = partition.blocks(geometry.cotan_laplacian());
    Eigen::CholmodDecomposition<fem::SparseMatrix, Eigen::Lower> interior;
    control::quiet_cholmod(interior);
    interior.compute(blocks.II);
    if (interior.info() != Eigen::Success) throw std::runtime_error("the interior block of the cotan Laplacian is not positive definite");
    const fem::Vector ui = interior.solve(partition.restrict_interior(phi - geometry.angle_defect()));
    return partition.assemble(ui, zero);
}

fem::Vector scale_factor_for_cones(const fem::MeshGeometry& geometry, std::vector<Cone>& cones, double tolerance) {
    const fem::Topology& topology = geometry.topology();
    const int n = geometry.mesh().num_vertices();
    if (topology.is_closed()) {
        const double target = 2 * std::numbers::pi * topology.euler_characteristic();
        double sum = 0;
        for (const auto& c : cones) sum += c.angle;
        if (!(std::abs(sum - target) <= tolerance) || (cones.empty() && target != 0)) {
            char buf[200];
            std::snprintf(buf, sizeof buf,
                          "the cone angle defects sum to %.12g; on a closed surface of Euler characteristic %d they must sum "
                          "to 2πχ = %.12g (Gauss–Bonnet)",
                          sum, topology.euler_characteristic(), target);
            throw std::invalid_argument(buf);
        }
        for (auto& c : cones) c.angle += (target - sum) / static_cast<double>(cones.size());
    }
    fem::Vector phi = fem::Vector::Zero(n);
    for (const auto& c : cones) {
        if (!topology.is_closed() && topology.is_boundary_vertex(c.vertex))
            throw std::invalid_argument("cone at boundary vertex " + std::to_string(c.vertex) +
                                        ": with an isometric boundary (u = 0 there) cones must be interior vertices");
        phi[c.vertex] += c.angle;
    }
    return topology.is_closed() ? closed_surface_scale_factor(geometry, phi) : isometric_boundary_scale_factor(geometry, phi);
}

}  // namespace madcones::problems
