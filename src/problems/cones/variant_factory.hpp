#pragma once
// Cone problem variants by name (the command line's --variant).
#include <memory>
#include <string>
#include <vector>

#include "problems/cones/cone_problem.hpp"

namespace madcones::problems {

// "auto" picks "closed" for closed meshes and "dirichlet" (b = 0) otherwise. Throws
// std::invalid_argument for unknown names or a variant that does not fit the mesh.
std::unique_ptr<ConeProblem> make_cone_problem(const std::string& variant, const fem::MeshGeometry& geometry,
                                               ConeSettings settings);
std::vector<std::string> variant_names();  // including "auto"

}  // namespace madcones::problems
