#pragma once
// The naive L¹-function discretisation that Fig. 8 of the paper uses as a foil: the curvature
// change is a function f, piecewise constant on triangles, entering through the mass it
// carries to the vertices (a third of q_t = A_t f_t to each corner), penalised by its L¹ norm
// λ Σ_t A_t |f_t| = λ Σ_t |q_t|, on a closed surface:
//     min ½ uᵀM u + λ Σ_t |q_t|   s.t.   L u = Ω − B q,   B_it = 1/3 for i ∈ t.
// Since Σ_i |(Bf)_i| ≤ Σ_t A_t |f_t|, every foil solution is feasible for the measure problem
// at no higher cost: the measure norm's optimum is never worse (tests check it). It shows
// that the engine takes a control operator B ≠ I; it needs the unreduced backend (eigen).
#include "problems/cones/cone_problem.hpp"

namespace madcones::problems {

class NaiveL1FunctionCones : public ConeProblem {
public:
    NaiveL1FunctionCones(const fem::MeshGeometry& geometry, ConeSettings settings);
    std::string variant() const override { return "l1-foil"; }
    using ConeProblem::fields;
    // `mu` here is the triangle curvature mass q; the fields report the vertex measure B q.
    ConeFields fields(const fem::Vector& u, const fem::Vector& phi, const fem::Vector& q) const override;
};

}  // namespace madcones::problems
