#pragma once
// Variants whose flattened boundary is not prescribed: the state lives on every vertex,
// A = L (all vertices), W = M, f = (Ω_I, k_B), and the control at a boundary vertex is the
// geodesic curvature k̃_B of the flattened boundary (its Neumann data: (L u)_B = k_B − k̃_B).
// The variants differ only in how that boundary control is priced:
//   NeumannCones           free (zero cost): optimal Neumann data;
//   OptimalDirichletCones  the same optimum reached from jointly optimising Dirichlet data b
//                          (App. A.1.1): with b free the boundary rows of the state equation
//                          are unconstrained, which is exactly free Neumann data; kept as its
//                          own class and name because users ask for it by that name;
//   PolygonalBoundaryCones λ_B Σ|k̃_i|: sparse boundary curvature, few corners (Fig. 10d);
//   ConvexBoundaryCones    k̃_i ≥ 0, no cost: a convex flattened boundary (Fig. 10e).
// L is singular (constants), so the kernel is declared; Gauss–Bonnet Σμ + Σk̃ = 2πχ is the
// kernel balance.
#include "problems/cones/cone_problem.hpp"

namespace madcones::problems {

class FreeBoundaryConeProblem : public ConeProblem {
public:
    using ConeProblem::fields;
    ConeFields fields(const fem::Vector& u, const fem::Vector& phi, const fem::Vector& mu) const override;

protected:
    FreeBoundaryConeProblem(const fem::MeshGeometry& geometry, ConeSettings settings, Term boundary_term);
};

class NeumannCones : public FreeBoundaryConeProblem {
public:
    NeumannCones(const fem::MeshGeometry& g, ConeSettings s);
    std::string variant() const override { return "neumann"; }
};

class OptimalDirichletCones : public FreeBoundaryConeProblem {
public:
    OptimalDirichletCones(const fem::MeshGeometry& g, ConeSettings s);
    std::string variant() const override { return "optimal-dirichlet"; }
};

class PolygonalBoundaryCones : public FreeBoundaryConeProblem {
public:
    PolygonalBoundaryCones(const fem::MeshGeometry& g, ConeSettings s);
    std::string variant() const override { return "polygonal"; }
};

class ConvexBoundaryCones : public FreeBoundaryConeProblem {
public:
    ConvexBoundaryCones(const fem::MeshGeometry& g, ConeSettings s);
    std::string variant() const override { return "convex"; }
};

}  // namespace madcones::problems
