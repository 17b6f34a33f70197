#include "problems/study/cone_matching.hpp"

namespace madcones::problems::study {

std::vector<ConeMatch> match_nearest(const Points& points, const Points& targets) {
    // Cone counts are small (tens to hundreds): all pairs is cheaper than building a tree.
    std::vector<ConeMatch> out(points.rows());
    if (targets.rows() == 0) return out;
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
        Eigen::Index best = 0;
        const double d2 = (targets.rowwise() - points.row(i)).rowwise().squaredNorm().minCoeff(&best);
        out[i] = {static_cast<int>(best), std::sqrt(d2)};
    }
    return out;
}

}  // namespace madcones::problems::study
