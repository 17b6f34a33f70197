#pragma once
// madcones on several MPI ranks with --solver pdap --backend petsc: the mesh read by rank 0
// and partitioned (PT-Scotch), each rank holding its part of the mesh, its rows of the
// problem and its entries of every vector, the cones solved and post-processed over the ranks
// (problems/cones/distributed_cone_solver.hpp). Rank 0 writes the results files as a serial
// run would, except that every rank writes its own rows of the HDF5 file's fields through
// MPI-IO (distributed_fields.hpp); rank 0 gathers only the three fields of the Gmsh views
// (doc/distributed.md).
//
// What it does not do (yet) is refused with a one-line reason, and the run is then the
// replicated one (every rank the whole problem, only the factorisation distributed): the
// budgets, --multires, the l1-foil variant, per-vertex weights, masks
// and free cones, and meshes of several components. The flattening is not distributed:
// madcones-flatten makes it from the cone file, serially.
#include <memory>
#include <string>

#include "apps/madcones/component_run.hpp"
#include "apps/madcones/distributed_fields.hpp"
#include "apps/madcones/run_options.hpp"

namespace madcones::app {

// Whether this run is on several ranks with the active-point solver and the PETSc backend.
bool distributed_requested(const RunOptions& options);
// Empty if the distributed path can run `options`, else why not (one line).
std::string distributed_unsupported(const RunOptions& options);

struct DistributedRun {
    bool taken = false;  // false: the mesh is not one surface (`why`); run the replicated path
    std::string why;
    bool converged = false;  // every rank
    // Every rank: its rows of the results fields, for the HDF5 file.
    std::unique_ptr<DistributedFieldRows> fields;
    // Rank 0 only: the mesh's file numbering, and the solved component (holding the mesh as
    // read) with the fields the views need (as solve_component leaves it, without
    // boundary_curvature), ready for the results files.
    std::unique_ptr<io::VertexNumbering> numbering;
    std::unique_ptr<ComponentRun> run;
};

// Collective. Throws (on every rank: rank 0 with the reason, the others with a short note)
// what a serial run would for a bad mesh or a problem that does not suit it.
DistributedRun solve_distributed(const RunOptions& options);

}  // namespace madcones::app
