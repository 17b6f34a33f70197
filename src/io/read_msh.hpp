#pragma once
// Gmsh .msh reader (any version Gmsh 4.8 reads: MSH 2.2 and 4.x, ASCII or binary) via the
// Gmsh API; collects every 3-node triangle of every entity.
#include <filesystem>

#include "io/raw_mesh.hpp"

namespace madcones::io {

RawMesh read_msh(const std::filesystem::path& path);

}  // namespace madcones::io
