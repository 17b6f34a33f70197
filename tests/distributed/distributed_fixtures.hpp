#pragma once
// What the distributed tests share: libcgal-demo meshes, the ranks, and a mesh distributed
// by PT-Scotch's partition as the applications do it.
#include <catch2/catch.hpp>
#include <mpi.h>

#include <filesystem>
#include <string>

#include "control/graph_partition.hpp"
#include "fem/geometry.hpp"
#include "fem/mesh_distribution.hpp"
#include "io/read_mesh.hpp"

namespace madcones::test {

inline fem::SurfaceMesh cgal_mesh(const std::string& name) {
    const std::filesystem::path path = std::filesystem::path(MADCONES_CGAL_MESHES) / name;
    if (std::string(MADCONES_CGAL_MESHES).empty() || !std::filesystem::exists(path))
        FAIL("libcgal-demo meshes not configured: run scripts/setup.sh (MADCONES_CGAL_MESHES)");
    return io::read_mesh(path);
}

inline fem::SurfaceMesh unit_area_cgal_mesh(const std::string& name) {
    fem::SurfaceMesh mesh = cgal_mesh(name);
    fem::normalize_to_unit_area(mesh);
    return mesh;
}

inline int world_rank() {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}

inline int world_size() {
    int s = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &s);
    return s;
}

// Rank 0's `whole` distributed by control::partition_graph; `partitioner`, if given, gets
// the partitioner's name.
inline fem::DistributedMesh distribute(const fem::SurfaceMesh& whole, std::string* partitioner = nullptr) {
    return fem::distribute_mesh(world_rank() == 0 ? &whole : nullptr,
                                [partitioner](int first, int rows, std::span<const int> start, std::span<const int> adjacent) {
                                    auto p = control::partition_graph(first, rows, start, adjacent);
                                    if (partitioner) *partitioner = p.partitioner;
                                    return p.target;
                                },
                                MPI_COMM_WORLD);
}

}  // namespace madcones::test
