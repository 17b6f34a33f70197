#pragma once
// PLY (ASCII and binary) and STL (ASCII and binary) through OpenMesh's readers, recorded
// by RawImporter without building a halfedge mesh. Both formats carry single-precision
// coordinates in practice, and OpenMesh delivers PLY positions as floats even when the file
// declares doubles; see doc/mesh-io.md.
#include <filesystem>

#include "io/mesh_format.hpp"
#include "io/raw_mesh.hpp"

namespace madcones::io {

// format must be MeshFormat::ply or MeshFormat::stl. Throws MeshInputError if OpenMesh
// cannot parse the file or delivers fewer elements than the file declares.
RawMesh read_with_openmesh(const std::filesystem::path& path, MeshFormat format);

}  // namespace madcones::io
