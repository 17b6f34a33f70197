#include "corpus.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "io/read_mesh.hpp"

namespace madcones::io::test {

TempDir::TempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("madcones-test-io-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
}

const char* name_of(Format f) {
    switch (f) {
        case Format::off: return "OFF";
        case Format::obj: return "OBJ";
        case Format::ply_ascii: return "PLY ascii";
        case Format::ply_binary: return "PLY binary";
        case Format::stl_ascii: return "STL ascii";
        case Format::stl_binary: return "STL binary";
        case Format::msh: return "MSH";
    }
    return "?";
}

std::string stem_of(Format f) {
    std::string s = name_of(f);
    std::replace(s.begin(), s.end(), ' ', '_');
    return s;
}

const char* extension_of(Format f) {
    switch (f) {
        case Format::off: return ".off";
        case Format::obj: return ".obj";
        case Format::ply_ascii:
        case Format::ply_binary: return ".ply";
        case Format::stl_ascii:
        case Format::stl_binary: return ".stl";
        case Format::msh: return ".msh";
    }
    return "";
}

namespace {

template <class T>
void put_binary(std::string& out, T value) {  // little-endian host (x86-64, as the image)
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out.append(bytes, sizeof(T));
}

std::string number(double x) {
    std::ostringstream s;
    s.precision(17);
    s << x;
    return s.str();
}

std::array<double, 3> at(const Soup& s, int v) {
    // STL stores coordinates, not indices: an index that does not exist cannot be encoded.
    return v >= 0 && v < static_cast<int>(s.vertices.size()) ? s.vertices[v] : std::array<double, 3>{0, 0, 0};
}

std::string ply_header(const Soup& s, const char* format, const char* scalar) {
    std::ostringstream h;
    h << "ply\nformat " << format << " 1.0\nelement vertex " << s.vertices.size() << "\nproperty " << scalar
      << " x\nproperty " << scalar << " y\nproperty " << scalar << " z\nelement face " << s.faces.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
    return h.str();
}

}  // namespace

std::string encode(const Soup& s, Format f) {
    std::ostringstream out;
    std::string bin;
    switch (f) {
        case Format::off:
            out << "OFF\n" << s.vertices.size() << ' ' << s.faces.size() << " 0\n";
            for (auto& p : s.vertices) out << number(p[0]) << ' ' << number(p[1]) << ' ' << number(p[2]) << '\n';
            for (auto& face : s.faces) {
                out << face.size();
                for (int v : face) out << ' ' << v;
                out << '\n';
            }
            return out.str();
        case Format::obj:
            for (auto& p : s.vertices) out << "v " << number(p[0]) << ' ' << number(p[1]) << ' ' << number(p[2]) << '\n';
            for (auto& face : s.faces) {
                out << 'f';
                for (int v : face) out << ' ' << v + 1;
                out << '\n';
            }
            return out.str();
        case Format::ply_ascii:
            out << ply_header(s, "ascii", "float");
            for (auto& p : s.vertices) out << number(p[0]) << ' ' << number(p[1]) << ' ' << number(p[2]) << '\n';
            for (auto& face : s.faces) {
                out << face.size();
                for (int v : face) out << ' ' << v;
                out << '\n';
            }
            return out.str();
        case Format::ply_binary:
            bin = ply_header(s, "binary_little_endian", "float");
            for (auto& p : s.vertices)
                for (double x : p) put_binary(bin, static_cast<float>(x));
            for (auto& face : s.faces) {
                put_binary(bin, static_cast<std::uint8_t>(face.size()));
                for (int v : face) put_binary(bin, static_cast<std::int32_t>(v));
            }
            return bin;
        case Format::stl_ascii:
            out << "solid test\n";
            for (auto& face : s.faces) {
                out << "facet normal 0 0 0\nouter loop\n";
                for (int v : face) {
                    auto p = at(s, v);
                    out << "vertex " << number(p[0]) << ' ' << number(p[1]) << ' ' << number(p[2]) << '\n';
                }
                out << "endloop\nendfacet\n";
            }
            out << "endsolid test\n";
            return out.str();
        case Format::stl_binary:
            bin.assign(80, ' ');
            bin.replace(0, 11, "binary test");
            put_binary(bin, static_cast<std::uint32_t>(s.faces.size()));
            for (auto& face : s.faces) {
                for (int k = 0; k < 3; ++k) put_binary(bin, 0.0f);
                for (int v : face)
                    for (double x : at(s, v)) put_binary(bin, static_cast<float>(x));
                put_binary(bin, std::uint16_t{0});
            }
            return bin;
        case Format::msh:  // MSH 2.2 ASCII: one element line "tag type ntags phys elem nodes..."
            out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" << s.vertices.size() << '\n';
            for (size_t i = 0; i < s.vertices.size(); ++i)
                out << 10 * i + 7 << ' ' << number(s.vertices[i][0]) << ' ' << number(s.vertices[i][1]) << ' '
                    << number(s.vertices[i][2]) << '\n';
            out << "$EndNodes\n$Elements\n" << s.faces.size() << '\n';
            for (size_t t = 0; t < s.faces.size(); ++t) {
                out << t + 1 << ' ' << (s.faces[t].size() == 4 ? 3 : 2) << " 2 0 1";
                for (int v : s.faces[t]) out << ' ' << 10 * v + 7;
                out << '\n';
            }
            out << "$EndElements\n";
            return out.str();
    }
    return {};
}

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

Soup tetrahedron() {
    return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
}

Soup square() { return {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}}}; }

Soup to_soup(const fem::SurfaceMesh& mesh) {
    Soup s;
    for (int v = 0; v < mesh.num_vertices(); ++v) s.vertices.push_back({mesh.positions(v, 0), mesh.positions(v, 1), mesh.positions(v, 2)});
    for (int t = 0; t < mesh.num_triangles(); ++t) s.faces.push_back({mesh.triangles(t, 0), mesh.triangles(t, 1), mesh.triangles(t, 2)});
    return s;
}

std::string read_error(const std::filesystem::path& path) {
    try {
        MeshReadReport report;
        read_mesh(path, &report);
        return "";
    } catch (const MeshInputError& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("unexpected exception: ") + e.what();
    }
}

std::vector<std::array<double, 9>> canonical_triangles(const fem::SurfaceMesh& mesh) {
    std::vector<std::array<double, 9>> out;
    for (int t = 0; t < mesh.num_triangles(); ++t) {
        std::array<std::array<double, 3>, 3> corner;
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k) corner[c][k] = mesh.positions(mesh.triangles(t, c), k);
        // rotate (keeping orientation) so the lexicographically smallest corner is first
        const int first = static_cast<int>(std::min_element(corner.begin(), corner.end()) - corner.begin());
        std::array<double, 9> key;
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k) key[3 * c + k] = corner[(first + c) % 3][k];
        out.push_back(key);
    }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace madcones::io::test
