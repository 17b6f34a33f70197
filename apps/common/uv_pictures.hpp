#pragma once
// The two pictures of a flattening, rendered from its UV OBJ by the Python helper
// madcones-render-uv beside the executables (Debian's numpy + matplotlib):
// PREFIX.uv.png, the layout with faces coloured by log area distortion and the seams drawn,
// and PREFIX.checker.png, the mesh from front and back with a checkerboard through the UVs.
// If the helper is missing or fails, the run goes on with a warning and no pictures.
#include <filesystem>
#include <string>

#include "io/output_set.hpp"

namespace madcones::app {

// `obj`: the staged (not yet committed) OBJ file; the pictures are staged in `out` too.
// `mesh_file`: the input mesh, for the title and the up axis (z for .stl and .msh, else y).
void render_uv_pictures(io::OutputSet& out, const std::filesystem::path& obj, const std::string& prefix, const std::string& app,
                        const std::filesystem::path& mesh_file);

}  // namespace madcones::app
