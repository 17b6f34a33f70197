#pragma once
// A textured OBJ of a flattening (doc/flattening.md, "The OBJ file"): the mesh's vertices
// (`v`, in the given order), one texture coordinate per UV vertex (`vt`), the triangles in
// the given order as `f v/vt` with 1-based indices, and the seams as `l` lines of vertex
// indices after the faces. Written by hand rather than through OpenMesh's writer, which
// would not keep the vertex numbering of the input, write the seams, or write doubles
// exactly; OpenMesh reads the file back (the tests do).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fem/surface_mesh.hpp"

namespace madcones::io {

struct UvObjContent {
    const fem::SurfaceMesh& mesh;          // positions and triangles, as they are to be numbered
    const std::vector<int>& corner_uv;     // 3 per triangle: row of `uv` at that corner
    const Eigen::MatrixX2d& uv;
    std::vector<std::array<int, 2>> seams;  // mesh vertex pairs, 0-based
    std::string comment;                    // header line(s) after '#'
};

// Throws MeshOutputError for an index out of range or an I/O failure. The file appears
// complete or not at all.
void write_uv_obj(const std::filesystem::path& path, const UvObjContent& content);

}  // namespace madcones::io
