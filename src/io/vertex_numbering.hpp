#pragma once
// Vertex indices as the user knows them: positions in the mesh file. Repairs on reading
// (unreferenced vertices removed, duplicates merged: validate_mesh.hpp) renumber the mesh
// madcones solves on; every index read from the user (free cones, per-vertex files) or
// handed back (cone files, JSON, messages) goes through this map so that it refers to the
// file, whatever was repaired.
#include <filesystem>
#include <string>
#include <vector>

#include "fem/surface_mesh.hpp"
#include "io/mesh_read_report.hpp"

namespace madcones::io {

class VertexNumbering {
public:
    // From what reading the mesh reported; `base` is the index of the file's first vertex
    // in everything the user reads or writes (0, or 1 with --one-based).
    VertexNumbering(const MeshReadReport& report, int base = 0);

    int base() const { return base_; }
    int file_vertices() const { return static_cast<int>(solved_.size()); }
    bool renumbered() const { return renumbered_; }

    // The file index (with the base) of solved vertex v.
    int to_file(int v) const { return file_[v] + base_; }
    // The solved vertex of a file index given with the base; std::invalid_argument naming
    // `what` if it is out of range or names a vertex the repair removed.
    int from_file(long long index, const std::string& what) const;

    // Per-vertex values of the file (one per file vertex) as values of the solved vertices.
    Eigen::VectorXd pull_back(const Eigen::VectorXd& per_file_vertex) const;
    std::vector<char> pull_back(const std::vector<char>& per_file_vertex) const;

private:
    std::vector<int> file_, solved_;
    int base_ = 0;
    bool renumbered_ = false;
};

}  // namespace madcones::io
