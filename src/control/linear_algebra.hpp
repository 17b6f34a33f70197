#pragma once
// The engine's vocabulary types. The control module depends on no other project module,
// so it names its Eigen types itself (they coincide with fem's by construction).
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <vector>

namespace madcones::control {

using Vector = Eigen::VectorXd;
using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major, int indices
using Mask = std::vector<char>;                     // per-index yes/no flags

}  // namespace madcones::control
