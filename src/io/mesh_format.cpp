#include "io/mesh_format.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <utility>

namespace madcones::io {

std::optional<MeshFormat> format_from_extension(const std::filesystem::path& path) {
    static constexpr std::array<std::pair<const char*, MeshFormat>, 5> formats{{
        {".obj", MeshFormat::obj},
        {".off", MeshFormat::off},
        {".ply", MeshFormat::ply},
        {".stl", MeshFormat::stl},
        {".msh", MeshFormat::msh},
    }};
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    for (const auto& [name, format] : formats)
        if (ext == name) return format;
    return std::nullopt;
}

std::string unsupported_extension_message(const std::filesystem::path& path, const char* supported) {
    const std::string ext = path.extension().string();
    return (ext.empty() ? std::string("no file extension") : "unknown file extension '" + ext + "'") + " (supported: " + supported + ")";
}

}  // namespace madcones::io
