#pragma once
// Per-vertex input files for weights, masks and cone sites: plain text, numbers separated
// by white space or commas, '#' starts a comment. Every problem is a std::runtime_error
// whose message is one line "PATH: problem".
#include <filesystem>
#include <vector>

#include "fem/surface_mesh.hpp"

namespace madcones::io {

// Exactly `num_vertices` finite numbers.
Eigen::VectorXd read_vertex_values(const std::filesystem::path& path, int num_vertices);
// Exactly `num_vertices` entries, each 0 or 1.
std::vector<char> read_vertex_mask(const std::filesystem::path& path, int num_vertices);
// Any number of vertex indices in [base, num_vertices − 1 + base], returned 0-based.
std::vector<int> read_vertex_indices(const std::filesystem::path& path, int num_vertices, int base = 0);

}  // namespace madcones::io
