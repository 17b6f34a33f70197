#pragma once
// The log scale factor ũ of the conformal flattening with prescribed cones, for cones that
// come from elsewhere (a cone file) rather than from the cone solver, which returns its own
// (doc/flattening.md §1). The curvature changes by L ũ under e^{2ũ}g, so:
//   closed surface:       L ũ = φ − Ω, mean zero (one grounded solve; needs Σφ = 2πχ);
//   isometric boundary:   ũ = 0 on the boundary, L_II ũ_I = φ_I − Ω_I (the Dirichlet variant;
//                         cones must be interior).
#include <vector>

#include "fem/geometry.hpp"
#include "problems/cones/cone_extraction.hpp"

namespace madcones::problems {

fem::Vector closed_surface_scale_factor(const fem::MeshGeometry& geometry, const fem::Vector& phi);
fem::Vector isometric_boundary_scale_factor(const fem::MeshGeometry& geometry, const fem::Vector& phi);

// The one of the two the mesh calls for. Throws std::invalid_argument (one line) if the cones
// do not suit it: on a closed surface Σφ must be 2πχ to within `gauss_bonnet_tolerance`
// (within it, the difference is spread evenly over the cones, which `cones` then carries);
// with a boundary no cone may lie on it.
fem::Vector scale_factor_for_cones(const fem::MeshGeometry& geometry, std::vector<Cone>& cones,
                                   double gauss_bonnet_tolerance = 1e-6);

}  // namespace madcones::problems
