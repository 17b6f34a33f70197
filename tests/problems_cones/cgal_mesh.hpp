#pragma once
// Loading libcgal-demo meshes for the cone tests: the mesh on unit area with its topology
// and geometry kept alive together.
#include <catch2/catch.hpp>
#include <filesystem>
#include <memory>

#include "fem/geometry.hpp"
#include "io/read_mesh.hpp"

namespace madcones::test {

struct LoadedMesh {
    fem::SurfaceMesh mesh;
    std::unique_ptr<fem::Topology> topology;
    std::unique_ptr<fem::MeshGeometry> geometry;
};

inline std::filesystem::path cgal_mesh_path(const std::string& name) {
    const std::filesystem::path dir(MADCONES_CGAL_MESHES);
    if (dir.empty() || !std::filesystem::is_directory(dir))
        FAIL("libcgal-demo meshes not configured: run scripts/setup.sh (MADCONES_CGAL_MESHES)");
    return dir / name;
}

inline std::unique_ptr<LoadedMesh> load_unit_area(fem::SurfaceMesh mesh) {
    auto m = std::make_unique<LoadedMesh>();
    m->mesh = std::move(mesh);
    fem::normalize_to_unit_area(m->mesh);
    m->topology = std::make_unique<fem::Topology>(m->mesh.triangles, m->mesh.num_vertices());
    m->geometry = std::make_unique<fem::MeshGeometry>(m->mesh, *m->topology);
    return m;
}

inline std::unique_ptr<LoadedMesh> load_cgal(const std::string& name) {
    io::MeshReadReport report;
    return load_unit_area(io::read_mesh(cgal_mesh_path(name), &report));
}

}  // namespace madcones::test
