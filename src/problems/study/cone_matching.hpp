#pragma once
// Cones of one level against those of the next coarser one. The meshes of a study are not
// nested in general (Gmsh levels), so cones are compared by position: each cone goes to the
// nearest cone of the other level, whatever its angle (a moving or splitting cone shows up as
// a large distance, a vanished one as several cones sharing a partner).
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace madcones::problems::study {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct ConeMatch {
    int nearest = -1;  // row of `targets`; −1 if there are no targets
    double distance = std::numeric_limits<double>::infinity();
};

// For every row of `points`, the nearest row of `targets` (Euclidean; ties: lowest index).
std::vector<ConeMatch> match_nearest(const Points& points, const Points& targets);

}  // namespace madcones::problems::study
