#pragma once
// ASCII OFF reader (the format of the CGAL reference meshes).
//
// Why not OpenMesh's OFF reader: it parses coordinates into single-precision floats
// (losing digits the reference objectives depend on), rejects the '#' comment lines CGAL
// itself writes, and does not check the stream after the header, so a truncated file
// silently repeats its last face. OFF is a few lines of grammar; this reader keeps full
// double precision and names the line of every problem.
#include <filesystem>

#include "io/raw_mesh.hpp"

namespace madcones::io {

// Throws MeshInputError for anything that is not a complete ASCII OFF file.
RawMesh read_off(const std::filesystem::path& path);

}  // namespace madcones::io
