#include "io/atomic_output.hpp"

#include <atomic>
#include <string>
#include <system_error>

#include <unistd.h>

#include "io/mesh_error.hpp"

namespace madcones::io {

void write_atomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write_to) {
    // Hidden, unique per process and call: concurrent writers never share a temporary.
    static std::atomic<unsigned> counter{0};
    const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    std::string name = ".";  // appended piecewise: GCC 12 warns (-Wrestrict) on "." + string
    name += path.stem().string();
    name += ".partial-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    name += path.extension().string();
    const std::filesystem::path temporary = dir / name;
    try {
        write_to(temporary);
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw;
    }
    std::error_code ec;
    std::filesystem::rename(temporary, path, ec);
    if (ec) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw MeshOutputError(path, "cannot move the written file into place: " + ec.message());
    }
}

}  // namespace madcones::io
