#pragma once
// The distortion measure of cone budgets (MovingCones' bound, Li et al. 2023): the RMS of the
// log scale factor over the unit-area mesh, √(∫u² dA) with the lumped mass. The sign of u
// does not matter (the paper's u is minus the usual log scale factor). Where the variant
// leaves the additive constant of u free (closed surfaces and the free-boundary family:
// the engine problem has the constants in its kernel), the constant is the optimal one, i.e.
// the area-weighted mean is subtracted; with Dirichlet data u is taken as it is (u = b = 0
// on the boundary by default).
#include "problems/cones/cone_problem.hpp"

namespace madcones::problems {

double rms_log_scale(const ConeProblem& problem, const ConeFields& fields);

}  // namespace madcones::problems
