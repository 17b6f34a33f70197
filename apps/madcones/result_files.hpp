#pragma once
// The files a run with --output PREFIX writes, all or nothing (io::OutputSet). One surface:
// the results of its solve. Several components: one combined set over the solved mesh, each
// component's own results inside the HDF5 file (doc/components.md).
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "apps/madcones/component_run.hpp"
#include "apps/madcones/run_options.hpp"
#include "io/vertex_numbering.hpp"

namespace madcones::app {

struct ResultFilesInput {
    const RunOptions& options;
    const fem::SurfaceMesh& mesh;          // the solved mesh (every component), positions as read
    const io::VertexNumbering& numbering;  // its vertices' indices in the mesh file
    const std::vector<std::unique_ptr<ComponentRun>>& runs;  // one per component, largest first
    double total_seconds;
    int components_in_file = 1;  // before --largest-component / --min-component-faces
    // A distributed run (distributed_fields.hpp): the HDF5 file is written with /fields
    // reserved, and this fills them from every rank, given the staged file once it is closed.
    std::function<void(const std::filesystem::path& staged_h5)> fill_fields_on_ranks = {};
};

std::vector<std::filesystem::path> write_result_files(const ResultFilesInput& in);

}  // namespace madcones::app
