#pragma once
// One connected surface solved as madcones solves it: posed on its own unit area, with its
// own variant, certificate, merging and (with a budget) its own budget search. A mesh of
// several components is several of these (run.cpp); the results files combine them
// (result_files.hpp, doc/components.md).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/common/flattening_report.hpp"
#include "apps/madcones/run_options.hpp"
#include "fem/geometry.hpp"
#include "fem/topology.hpp"
#include "io/vertex_numbering.hpp"
#include "problems/cones/cone_budget.hpp"
#include "problems/cones/multires.hpp"
#include "problems/flattening/flattening.hpp"

namespace madcones::app {

struct ComponentRun {
    // Where this component sits in the mesh madcones solved (after repairs and dropping
    // fragments): vertex[v] and triangle[t] of that mesh. Identity for a single surface.
    std::vector<int> vertex, triangle;
    fem::SurfaceMesh original;  // positions as read
    fem::SurfaceMesh unit;      // scaled to unit area: the problem's mesh
    double scale = 1;
    io::VertexNumbering numbering;  // file indices of this component's vertices
    std::unique_ptr<fem::Topology> topology;
    std::unique_ptr<fem::MeshGeometry> geometry;  // refers to unit and *topology
    std::unique_ptr<problems::ConeProblem> problem;
    std::string backend;
    bool budget_mode = false;
    problems::BudgetResult budget;
    problems::ConeResult direct;
    problems::MultiresReport multires;
    // The flattening with the final cones (flatten_component); empty if not asked for or if
    // the mesh cannot be cut through them, then flattening_error says why.
    std::optional<problems::Flattening> flattening;
    std::string flattening_error;
    FlatteningOutcome flattening_outcome() const { return {flattening, flattening_error}; }

    // A distributed run (distributed_run.hpp) has no serial problem on any rank: it computes
    // the final configuration's RMS log scale factor over the ranks and sets it here.
    std::optional<double> distributed_rms_u;
    double final_rms_u() const;

    const problems::ConeResult& result() const { return budget_mode ? budget.result : direct; }
    const problems::ConeProblem& used_problem() const { return budget_mode ? *budget.problem : *problem; }
    const problems::BudgetResult* budget_result() const { return budget_mode ? &budget : nullptr; }

    ComponentRun(fem::SurfaceMesh original_mesh, io::VertexNumbering numbering_, std::vector<int> vertex_,
                 std::vector<int> triangle_);
    ComponentRun(const ComponentRun&) = delete;  // geometry refers into the object
    ComponentRun& operator=(const ComponentRun&) = delete;
};

// Poses and solves the cone problem of `run` (whose mesh, numbering and maps are set) with
// the command line's options. `label` prefixes the progress header ("" for a single surface,
// "component 2 of 5" otherwise). Free cones of the command line that lie on other components
// are left to those; `whole` is the numbering the indices are checked against.
void solve_component(ComponentRun& run, const RunOptions& options, const io::VertexNumbering& whole,
                     const std::string& label);

// The UV layout of the solved component with its final cones and their log scale factor,
// on the unit-area mesh (doc/flattening.md). A layout that cannot be made (the cut fails)
// leaves `flattening` empty and says why in `flattening_error`; one that is made but flips
// triangles is kept, its stats say so.
void flatten_component(ComponentRun& run);

}  // namespace madcones::app
