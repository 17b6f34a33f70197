#pragma once
// File formats madcones reads and writes, chosen by file extension (case-insensitive).
#include <filesystem>
#include <optional>
#include <string>

namespace madcones::io {

enum class MeshFormat { obj, off, ply, stl, msh };

// nullopt unless the extension is one of .obj .off .ply .stl .msh (any case).
std::optional<MeshFormat> format_from_extension(const std::filesystem::path& path);

// "unknown file extension '.txt' (supported: ...)", for the error the caller throws.
std::string unsupported_extension_message(const std::filesystem::path& path, const char* supported = ".obj .off .ply .stl .msh");

}  // namespace madcones::io
