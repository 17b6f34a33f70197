#pragma once
// The exact discretely conformal flat metric with prescribed angle sums (Springborn,
// Schröder & Pinkall, "Conformal equivalence of triangle meshes", 2008; doc/flattening.md §4b):
// edge lengths ℓ̃_ij = e^{(u_i + u_j)/2} ℓ_ij whose triangle angles sum to Θ_v at every free
// vertex. It is the minimiser of a convex energy whose gradient is Θ − (angle sums) and
// whose Hessian is the cotan Laplacian of the current lengths, so Newton's method with a line
// search converges from any start; from the linear u of the cone solver it takes a few steps.
// A triangle whose lengths violate the triangle inequality counts with angles (0, 0, π)
// (the energy's convex extension): the metric then exists but that triangle is degenerate.
//
// Used when the harmonic extension of the boundary-first layout folds (flattening.hpp): in
// this metric every triangle keeps positive angles, so a layout by unfolding has no flip.
#include <vector>

#include "fem/geometry.hpp"

namespace madcones::problems {

struct DiscreteConformalOptions {
    double tolerance = 1e-11;  // on max |Θ_v − angle sum| over the free vertices, radians
    int max_iterations = 60;
};

struct DiscreteConformalResult {
    fem::Vector u;             // log scale factor per vertex
    fem::Vector edge_length;   // ℓ̃ per edge of the Topology
    int iterations = 0;        // Newton steps
    double angle_error = 0;    // max |Θ_v − angle sum| over the free vertices at the end
    int degenerate = 0;        // triangles violating the triangle inequality at the end
    bool converged = false;
};

// `u0`: the start (and the values kept at `fixed` vertices); `target`: Θ_v per vertex (read
// only at free vertices). On a closed mesh with nothing fixed, one vertex is held (the
// metric's scale is free) and Σ_v Θ_v must equal Σ of the input's angle sums (Gauss–Bonnet).
DiscreteConformalResult discrete_conformal_metric(const fem::MeshGeometry& geometry, const fem::Vector& u0,
                                                  const fem::Vector& target, const std::vector<char>& fixed,
                                                  const DiscreteConformalOptions& options = {});

// The corner angles of a triangle with side lengths a, b, c (a opposite corner 0, …), by the
// half-angle formula (accurate for needles); (π, 0, 0)-type for a violated triangle inequality.
void triangle_angles(double a, double b, double c, double angle[3]);

}  // namespace madcones::problems
