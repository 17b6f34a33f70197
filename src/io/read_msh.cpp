#include "io/read_msh.hpp"

#include <fstream>
#include <string>

#include <gmsh.h>

#include "io/gmsh_session.hpp"
#include "io/gmsh_triangles.hpp"
#include "io/mesh_error.hpp"

namespace madcones::io {

namespace {
// Gmsh falls back to its .geo script interpreter for a .msh file without a mesh header --
// garbage then yields pages of syntax errors, and a crafted file could run the script
// language's System commands. Only files that start like a mesh reach Gmsh.
void check_msh_header(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::string first;
    in >> first;
    if (first != "$MeshFormat" && first != "$NOD" && first != "$NOE")
        throw MeshInputError(path, "not a Gmsh mesh file (it does not start with $MeshFormat)");
}
}  // namespace

RawMesh read_msh(const std::filesystem::path& path) {
    check_msh_header(path);
    const std::string source = path.string();
    GmshSession::get().run(source, [&] { gmsh::open(source); });
    RawMesh raw;
    try {
        raw = collect_gmsh_triangles(source);
    } catch (...) {
        gmsh::clear();
        throw;
    }
    gmsh::clear();  // do not keep a copy of the mesh in Gmsh's global model
    return raw;
}

}  // namespace madcones::io
