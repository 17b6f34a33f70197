#pragma once
// The analytic surfaces a mesh-independence study can be run on: each one meshed by Gmsh at a
// target edge length h, and (where the exact surface is simple) a projection of new edge
// midpoints onto it, so that midpoint refinement converges to the same smooth surface.
#include <functional>
#include <string>
#include <vector>

#include "fem/refinement.hpp"

namespace madcones::problems::study {

struct StudyGeometry {
    std::string name;         // as on the command line, e.g. "sphere-cap"
    std::string description;  // one line with its dimensions
    std::function<fem::SurfaceMesh(double h)> generate;
    // Onto the exact surface; empty where none is offered (then refinement stays piecewise flat).
    fem::SurfaceProjection projection;
    bool closed = false;
};

std::vector<std::string> study_geometry_names();
// Throws std::invalid_argument naming the known geometries.
StudyGeometry study_geometry(const std::string& name);

// Nearest point on the torus about the z axis (tube centre radius R, tube radius r).
fem::SurfaceProjection torus_projection(double R, double r);

}  // namespace madcones::problems::study
