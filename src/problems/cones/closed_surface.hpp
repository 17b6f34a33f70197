#pragma once
// Cones on a closed surface of any genus: A = L (singular, kernel = constants, declared to
// the engine), W = M, f = Ω, a cone site at every vertex. Gauss–Bonnet Σμ = 2πχ is the
// kernel balance the engine enforces explicitly (conventions.md §3).
#include "problems/cones/cone_problem.hpp"

namespace madcones::problems {

class ClosedSurfaceCones : public ConeProblem {
public:
    ClosedSurfaceCones(const fem::MeshGeometry& geometry, ConeSettings settings);
    std::string variant() const override { return "closed"; }
    using ConeProblem::fields;
    ConeFields fields(const fem::Vector& u, const fem::Vector& phi, const fem::Vector& mu) const override;
};

}  // namespace madcones::problems
