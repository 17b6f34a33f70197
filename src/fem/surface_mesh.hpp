#pragma once
// The mesh container every module shares: vertex positions (n×3) and triangles (m×3,
// 0-based vertex indices, counter-clockwise seen from outside). Plain data on purpose:
// derived quantities live in Topology and Geometry so that they can be cached and
// recomputed independently of the container.
#include <Eigen/Core>

namespace madcones::fem {

using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct SurfaceMesh {
    Positions positions;
    Triangles triangles;

    int num_vertices() const { return static_cast<int>(positions.rows()); }
    int num_triangles() const { return static_cast<int>(triangles.rows()); }
};

}  // namespace madcones::fem
