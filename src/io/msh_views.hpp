#pragma once
// A surface mesh plus per-vertex fields as one Gmsh .msh file (MSH 4.1, ASCII): the mesh
// (one discrete surface, node tags 1..n in vertex order, triangles 1..m) followed by one
// $NodeData (or, per triangle, $ElementData) block per view, so `gmsh file.msh` shows every field. The file appears
// complete or not at all.
//
// ASCII because Gmsh writes it that way reliably when appending views; Gmsh prints 16
// significant digits, so values (and coordinates) round-trip to ~1e-16 relative, not
// bit-exactly -- keep exact results in HDF5 (Hdf5File); this file is for viewing.
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fem/surface_mesh.hpp"

namespace madcones::io {

struct NodeView {
    std::string name;        // the view's name in Gmsh (no '"' or line breaks)
    Eigen::VectorXd values;  // one value per vertex, or per triangle with on_triangles
    bool on_triangles = false;  // an $ElementData view (element tags 1..m in triangle order)
};

// Throws MeshOutputError for a mesh with out-of-range triangle indices, a view of the wrong
// length or with an unusable name, or a Gmsh/I-O failure. Uses the shared GmshSession;
// Gmsh's current model is cleared afterwards (and before), as with every Gmsh use here.
void write_msh_with_views(const std::filesystem::path& path, const fem::SurfaceMesh& mesh,
                          const std::vector<NodeView>& views);

}  // namespace madcones::io
