#pragma once
// Cones with prescribed boundary scale factor u|_B = b (b = 0: isometric boundary, Fig. 10b):
// A = L_II, W = M_II, f = Ω_I − L_IB b; cones at interior vertices only.
#include "problems/cones/cone_problem.hpp"

namespace madcones::problems {

class DirichletCones : public ConeProblem {
public:
    // `boundary_values` indexed by vertex (entries at interior vertices ignored); empty: b = 0.
    DirichletCones(const fem::MeshGeometry& geometry, ConeSettings settings, fem::Vector boundary_values = {});
    std::string variant() const override { return "dirichlet"; }
    ConeFields fields(const control::SolveResult& result) const override;

private:
    fem::VertexPartition partition_;
    fem::Vector b_;  // on boundary vertices, in partition order
    fem::Vector M_B_;
};

}  // namespace madcones::problems
