#pragma once
// The HDF5 results file of a cone run (layout version 1, documented in doc/results-file.md)
// and the XDMF file beside it that lets ParaView open the mesh and fields directly.
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "problems/cones/cone_solver.hpp"

namespace madcones::io {
class Hdf5File;
}

namespace madcones::problems {
struct BudgetResult;
struct Flattening;
}

namespace madcones::problems {

inline constexpr int kResultsFormatVersion = 2;  // 2: angle sums signed and absolute, file_vertex, cluster decisions

using ParameterValue = std::variant<double, std::int64_t, std::string>;
struct Parameter {
    std::string name;
    ParameterValue value;
};

struct Provenance {
    std::string version, git_hash, command_line, input_path, input_hash, created;
};

struct ResultsFileContent {
    const fem::SurfaceMesh& original_mesh;  // positions as read
    const fem::SurfaceMesh& unit_mesh;      // the mesh the problem was posed on
    double length_scale;
    const fem::Topology& topology;
    // Ω + k: the unit-area mesh's angle defect plus its boundary's geodesic curvature
    // (MeshGeometry; the field "curvature").
    fem::Vector curvature;
    const ConeResult& result;
    std::vector<Parameter> parameters;  // every option of the run, as /parameters attributes
    Provenance provenance;
    double total_seconds = 0;
    const BudgetResult* budget = nullptr;  // a cone-budget run: written as /budget
    // 0-based position in the mesh file of every vertex of /mesh (io::VertexNumbering; empty:
    // the identity). Vertex indices in the results file refer to /mesh, the mesh as solved
    // (after any repair on reading); /mesh/file_vertex and the cone tables' file_vertex
    // column translate them to the file.
    std::vector<int> file_vertex = {};
    const Flattening* flattening = nullptr;  // the layout of the final cones: written as /flattening
    // A distributed run: no process holds the fields of every vertex. /fields/* are reserved
    // (one row per vertex) and every rank writes its rows afterwards with
    // write_result_field_rows; the result's per-vertex fields and `curvature` are not read.
    bool fields_by_ranks = false;
};

void write_results_h5(const std::filesystem::path& path, const ResultsFileContent& content);

struct ResultField;
// Collective over `parallel_file`'s communicator (io::Hdf5File::open_parallel of a file that
// write_results_h5 wrote with fields_by_ranks): this rank's rows first_row .. of every field,
// `block` being result_fields() of its rows.
void write_result_field_rows(io::Hdf5File& parallel_file, int first_row, const std::vector<ResultField>& block);
// `h5_name` is the results file's name as seen from the XDMF file's directory.
// `with_flattening`: the file has /flattening's per-face distortions, shown as cell fields.
void write_results_xdmf(const std::filesystem::path& path, const std::string& h5_name, int num_vertices,
                        int num_triangles, bool with_flattening = false);

// Hex FNV-1a 64-bit hash of a file's bytes (provenance: "did this run use that file?";
// not a cryptographic digest).
std::string file_hash_fnv1a64(const std::filesystem::path& path);

}  // namespace madcones::problems
