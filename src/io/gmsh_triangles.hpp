#pragma once
// Turns the mesh of Gmsh's current model into a RawMesh: every 3-node triangle (element
// type 2) of every entity, and the nodes those triangles use. Node tags may be
// non-contiguous (STL import, partitioned or edited meshes), so they are remapped to
// 0-based indices in increasing tag order; messages name nodes and elements by tag.
#include <string>

#include "io/raw_mesh.hpp"

namespace madcones::io {

// Throws MeshInputError(source, ...) if the model holds 2D elements other than 3-node
// triangles (quadrangles, curved triangles): dropping them would silently punch holes.
RawMesh collect_gmsh_triangles(const std::string& source);

}  // namespace madcones::io
