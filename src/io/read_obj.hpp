#pragma once
// Wavefront OBJ reader: 'v' and 'f' lines; everything else (vt, vn, groups, materials,
// lines, points) is ignored.
//
// Why not OpenMesh's OBJ reader: it stores positions as single-precision floats, silently
// skips a 'v' line it cannot parse (shifting every later index), and silently drops
// repeated indices inside a face -- exactly the defects madcones should report.
#include <filesystem>

#include "io/raw_mesh.hpp"

namespace madcones::io {

// Vertices and faces are named as in the file: vertices from 1, faces by line number.
RawMesh read_obj(const std::filesystem::path& path);

}  // namespace madcones::io
