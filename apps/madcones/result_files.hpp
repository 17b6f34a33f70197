#pragma once
// The files a run with --output PREFIX writes, all or nothing (io::OutputSet).
#include <filesystem>
#include <vector>

#include "apps/madcones/run_options.hpp"
#include "io/vertex_numbering.hpp"
#include "problems/cones/cone_budget.hpp"

namespace madcones::app {

struct ResultFilesInput {
    const RunOptions& options;
    const fem::SurfaceMesh& original_mesh;  // as read (before unit-area scaling)
    const fem::SurfaceMesh& unit_mesh;
    double length_scale;                     // unit_mesh = (original − centroid) · scale
    const fem::Topology& topology;
    const problems::ConeProblem& problem;
    const problems::ConeResult& result;
    double total_seconds;
    const io::VertexNumbering& numbering;  // cone files refer to the mesh file's vertices
    const problems::BudgetResult* budget = nullptr;  // --max-rms-u / --cones: /budget and PREFIX.budget.png
};

std::vector<std::filesystem::path> write_result_files(const ResultFilesInput& in);

}  // namespace madcones::app
