#pragma once
// Turns the mesh of Gmsh's current model into a RawMesh: every 3-node triangle (element
// type 2) of every entity, and the nodes those triangles use. Node tags may be
// non-contiguous (STL import, partitioned or edited meshes), so they are remapped to
// 0-based indices in increasing tag order; messages name nodes and elements by tag.
#include <string>

#include "fem/surface_mesh.hpp"
#include "io/raw_mesh.hpp"

namespace madcones::io {

// Throws MeshInputError(source, ...) if the model holds 2D elements other than 3-node
// triangles (quadrangles, curved triangles): dropping them would silently punch holes.
RawMesh collect_gmsh_triangles(const std::string& source);

// The inverse: adds `mesh` to Gmsh's current model as one discrete surface (node tag v + 1
// for vertex v, element tag t + 1 for triangle t) and returns the surface's entity tag.
int add_gmsh_surface(const fem::SurfaceMesh& mesh);

}  // namespace madcones::io
