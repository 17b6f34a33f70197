#pragma once
// Cones with prescribed boundary scale factor u|_B = b (b = 0: isometric boundary, Fig. 10b):
// A = L_II, W = M_II, f = Ω_I − L_IB b; cone sites at interior vertices only.
#include "problems/cones/cone_problem.hpp"

namespace madcones::problems {

class DirichletCones : public ConeProblem {
public:
    // `boundary_values` indexed by vertex (entries at interior vertices ignored); empty: b = 0.
    // b is in the paper's sign convention (u = −log scale factor).
    DirichletCones(const fem::MeshGeometry& geometry, ConeSettings settings, fem::Vector boundary_values = {});
    std::string variant() const override { return "dirichlet"; }
    using ConeProblem::fields;
    ConeFields fields(const fem::Vector& u, const fem::Vector& phi, const fem::Vector& mu) const override;

private:
    fem::VertexPartition partition_;
    fem::VertexPartition::Blocks L_;
    fem::Vector b_;    // on boundary vertices, in partition order
    fem::Vector W_B_;  // distortion weight × mass on the boundary
};

}  // namespace madcones::problems
