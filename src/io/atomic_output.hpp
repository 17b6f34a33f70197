#pragma once
// Write-then-rename, so that a failed or interrupted write never leaves a partial mesh
// file under the requested name (and never clobbers an existing good one).
#include <filesystem>
#include <functional>

namespace madcones::io {

// Calls write_to(temporary) for a new file in path's directory whose name keeps path's
// extension (Gmsh picks its output format from it), then renames it to path. If write_to
// throws, the temporary is removed and the exception propagates; rename failures throw
// MeshOutputError.
void write_atomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write_to);

}  // namespace madcones::io
