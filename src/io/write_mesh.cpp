#include "io/write_mesh.hpp"

#include "io/gmsh_triangles.hpp"

#include <charconv>
#include <cstddef>
#include <fstream>
#include <numeric>
#include <vector>

#include <gmsh.h>

#include "io/atomic_output.hpp"
#include "io/gmsh_session.hpp"
#include "io/mesh_error.hpp"
#include "io/mesh_format.hpp"
#include "io/shortest_double.hpp"

namespace madcones::io {

namespace {

void put(std::ostream& out, double x) { write_shortest(out, x); }

// The three text formats are a header plus one line per vertex and per triangle; writing
// them directly (rather than through an OpenMesh TriMesh) keeps double precision --
// OpenMesh's PLY writer, for one, always writes float coordinates.
void write_text(const fem::SurfaceMesh& mesh, MeshFormat format, const std::filesystem::path& file) {
    std::ofstream out(file, std::ios::binary);
    if (!out) throw MeshOutputError(file, "cannot create file");
    const int nv = mesh.num_vertices(), nt = mesh.num_triangles();
    const int base = format == MeshFormat::obj ? 1 : 0;
    const char* vertex_prefix = format == MeshFormat::obj ? "v " : "";
    const char* face_prefix = format == MeshFormat::obj ? "f " : "3 ";
    if (format == MeshFormat::off) out << "OFF\n" << nv << ' ' << nt << " 0\n";
    if (format == MeshFormat::obj) out << "# written by madcones\n";
    if (format == MeshFormat::ply)
        out << "ply\nformat ascii 1.0\ncomment written by madcones\nelement vertex " << nv
            << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << nt
            << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (int v = 0; v < nv; ++v) {
        out << vertex_prefix;
        put(out, mesh.positions(v, 0));
        out << ' ';
        put(out, mesh.positions(v, 1));
        out << ' ';
        put(out, mesh.positions(v, 2));
        out << '\n';
    }
    for (int t = 0; t < nt; ++t)
        out << face_prefix << mesh.triangles(t, 0) + base << ' ' << mesh.triangles(t, 1) + base << ' '
            << mesh.triangles(t, 2) + base << '\n';
    out.close();
    if (!out) throw MeshOutputError(file, "write failed (disk full?)");
}

// One discrete surface holding all nodes (tags 1..n in vertex order) and triangles.
void write_msh(const fem::SurfaceMesh& mesh, const std::filesystem::path& file) {
    const std::string name = file.string();
    GmshSession::get().run(name, [&] {
        add_gmsh_surface(mesh);
        gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
        gmsh::option::setNumber("Mesh.Binary", 1);  // ASCII .msh prints 16 digits: not exact
        gmsh::write(name);
    });
    gmsh::clear();
    if (!std::filesystem::exists(file)) throw MeshOutputError(file, "Gmsh did not write the file");
}

void check_indices(const fem::SurfaceMesh& mesh, const std::filesystem::path& path) {
    for (int t = 0; t < mesh.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c)
            if (mesh.triangles(t, c) < 0 || mesh.triangles(t, c) >= mesh.num_vertices())
                throw MeshOutputError(path, "triangle " + std::to_string(t) + " refers to vertex " +
                                                std::to_string(mesh.triangles(t, c)) + " of " +
                                                std::to_string(mesh.num_vertices()));
}

}  // namespace

void write_mesh(const fem::SurfaceMesh& mesh, const std::filesystem::path& path) {
    const auto format = format_from_extension(path);
    if (!format || *format == MeshFormat::stl)
        throw MeshOutputError(path, unsupported_extension_message(path, ".obj .off .ply .msh"));
    check_indices(mesh, path);
    write_atomically(path, [&](const std::filesystem::path& temporary) {
        if (*format == MeshFormat::msh) {
            try {
                write_msh(mesh, temporary);
            } catch (const MeshInputError& e) {  // GmshSession reports as input errors
                throw MeshOutputError(path, e.problem());
            }
        } else {
            write_text(mesh, *format, temporary);
        }
    });
}

}  // namespace madcones::io
