#include "problems/study/level_hierarchy.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fem/topology.hpp"

namespace madcones::problems::study {

std::vector<StudyLevel> gmsh_levels(const StudyGeometry& geometry, const std::vector<double>& sizes) {
    if (sizes.empty()) throw std::invalid_argument("--sizes: need at least one size");
    for (size_t k = 0; k < sizes.size(); ++k) {
        if (!std::isfinite(sizes[k]) || sizes[k] <= 0)
            throw std::invalid_argument("--sizes: every size must be a finite number > 0");
        if (k > 0 && !(sizes[k] < sizes[k - 1]))
            throw std::invalid_argument("--sizes: sizes must be strictly decreasing (coarsest first)");
    }
    std::vector<StudyLevel> levels;
    for (double h : sizes) levels.push_back({geometry.generate(h), h, 0});
    return levels;
}

std::vector<StudyLevel> refined_levels(const fem::SurfaceMesh& base, int refinements,
                                       const fem::SurfaceProjection& projection, double base_target_h) {
    if (refinements < 0) throw std::invalid_argument("--refinements: must be ≥ 0");
    std::vector<StudyLevel> levels{{base, base_target_h, 0}};
    for (int k = 1; k <= refinements; ++k) {
        const fem::SurfaceMesh& coarse = levels.back().mesh;
        const fem::Topology top(coarse.triangles, coarse.num_vertices());
        levels.push_back({fem::refine_uniformly(coarse, top, projection).mesh, base_target_h, k});
    }
    return levels;
}

}  // namespace madcones::problems::study
