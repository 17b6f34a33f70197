#include "io/write_uv_obj.hpp"

#include <fstream>
#include <sstream>

#include "io/atomic_output.hpp"
#include "io/mesh_error.hpp"
#include "io/shortest_double.hpp"

namespace madcones::io {

void write_uv_obj(const std::filesystem::path& path, const UvObjContent& c) {
    const int nv = c.mesh.num_vertices(), nt = c.mesh.num_triangles();
    const auto nuv = static_cast<int>(c.uv.rows());
    if (static_cast<int>(c.corner_uv.size()) != 3 * nt)
        throw MeshOutputError(path, "corner texture indices: " + std::to_string(c.corner_uv.size()) + " for " +
                                        std::to_string(nt) + " triangles");
    for (int t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) {
            if (c.mesh.triangles(t, k) < 0 || c.mesh.triangles(t, k) >= nv)
                throw MeshOutputError(path, "triangle " + std::to_string(t) + " refers to vertex " +
                                                std::to_string(c.mesh.triangles(t, k)) + " of " + std::to_string(nv));
            if (c.corner_uv[3 * t + k] < 0 || c.corner_uv[3 * t + k] >= nuv)
                throw MeshOutputError(path, "triangle " + std::to_string(t) + " refers to texture coordinate " +
                                                std::to_string(c.corner_uv[3 * t + k]) + " of " + std::to_string(nuv));
        }
    for (const auto& s : c.seams)
        if (s[0] < 0 || s[0] >= nv || s[1] < 0 || s[1] >= nv) throw MeshOutputError(path, "seam edge out of range");
    write_atomically(path, [&](const std::filesystem::path& file) {
        std::ofstream out(file, std::ios::binary);
        if (!out) throw MeshOutputError(file, "cannot create file");
        std::istringstream comment(c.comment);
        for (std::string line; std::getline(comment, line);) out << "# " << line << '\n';
        for (int v = 0; v < nv; ++v) {
            out << "v ";
            for (int d = 0; d < 3; ++d) {
                if (d) out << ' ';
                write_shortest(out, c.mesh.positions(v, d));
            }
            out << '\n';
        }
        for (int w = 0; w < nuv; ++w) {
            out << "vt ";
            write_shortest(out, c.uv(w, 0));
            out << ' ';
            write_shortest(out, c.uv(w, 1));
            out << '\n';
        }
        for (int t = 0; t < nt; ++t) {
            out << 'f';
            for (int k = 0; k < 3; ++k) out << ' ' << c.mesh.triangles(t, k) + 1 << '/' << c.corner_uv[3 * t + k] + 1;
            out << '\n';
        }
        for (const auto& s : c.seams) out << "l " << s[0] + 1 << ' ' << s[1] + 1 << '\n';
        out.close();
        if (!out) throw MeshOutputError(file, "write failed (disk full?)");
    });
}

}  // namespace madcones::io
