#pragma once
// Test helpers: a temporary directory, and writers that put an arbitrary (possibly
// invalid) vertex/face list into each supported file format byte by byte -- independent of
// the OpenMesh and Gmsh code under test, so the tests check the readers, not themselves.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "fem/surface_mesh.hpp"

namespace madcones::io::test {

struct Soup {
    std::vector<std::array<double, 3>> vertices;
    std::vector<std::vector<int>> faces;  // 0-based, unchecked
};

class TempDir {
public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

enum class Format { off, obj, ply_ascii, ply_binary, stl_ascii, stl_binary, msh };
const char* name_of(Format f);     // "PLY binary"
std::string stem_of(Format f);     // "PLY_binary", for file names
const char* extension_of(Format f);
// Writes soup in format f; MSH uses node tags 10*i+7 (non-contiguous on purpose).
std::string encode(const Soup& soup, Format f);
void write_bytes(const std::filesystem::path& path, const std::string& bytes);

// Valid meshes: a tetrahedron with outward orientation, a unit square of two triangles.
Soup tetrahedron();
Soup square();
Soup to_soup(const fem::SurfaceMesh& mesh);

// Message of the MeshInputError read_mesh(path) throws; "" if it does not throw, and
// "unexpected exception: ..." for any other exception type.
std::string read_error(const std::filesystem::path& path);

// Sorted list of triangles as coordinate triples, each rotated to start at its smallest
// corner: equal for meshes that differ only by a vertex permutation.
std::vector<std::array<double, 9>> canonical_triangles(const fem::SurfaceMesh& mesh);

}  // namespace madcones::io::test
