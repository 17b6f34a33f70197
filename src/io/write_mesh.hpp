#pragma once
// Writing a surface mesh, format chosen by extension: .obj .off .ply (text, shortest
// exact representation of every double) or .msh (binary MSH 4.1 through the Gmsh API;
// binary because Gmsh's ASCII output keeps only 16 significant digits). The file appears
// complete or not at all.
#include <filesystem>

#include "fem/surface_mesh.hpp"

namespace madcones::io {

// Throws MeshOutputError for an unknown extension, a mesh with out-of-range indices, or
// an I/O failure.
void write_mesh(const fem::SurfaceMesh& mesh, const std::filesystem::path& path);

}  // namespace madcones::io
