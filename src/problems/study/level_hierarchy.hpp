#pragma once
// The meshes of a mesh-independence study, coarsest first: either one geometry meshed by Gmsh
// at decreasing target sizes (independent, non-nested meshes), or one mesh refined by 1→4
// midpoint subdivision (nested meshes). Without a projection the refined meshes keep the
// piecewise-flat input geometry, so every level discretises the same continuous surface —
// which is what a mesh-independence study of an arbitrary input mesh should compare.
#include <vector>

#include "fem/refinement.hpp"
#include "problems/study/study_geometry.hpp"

namespace madcones::problems::study {

struct StudyLevel {
    fem::SurfaceMesh mesh;  // as generated/refined (not yet scaled to unit area)
    double target_h = 0;    // Gmsh's target size (the base mesh's for refined levels)
    int refinements = 0;    // midpoint subdivisions applied to the base mesh
};

// One level per size; sizes must be positive and strictly decreasing (else invalid_argument).
std::vector<StudyLevel> gmsh_levels(const StudyGeometry& geometry, const std::vector<double>& sizes);

// The base mesh and `refinements` ≥ 0 successive midpoint refinements of it.
std::vector<StudyLevel> refined_levels(const fem::SurfaceMesh& base, int refinements,
                                       const fem::SurfaceProjection& projection = {}, double base_target_h = 0);

}  // namespace madcones::problems::study
