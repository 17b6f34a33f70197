#pragma once
// Partitioning of a sparse graph (the pattern of a state operator: vertices of a mesh, or any
// unknowns coupled by A) over the ranks of PETSC_COMM_WORLD, by PETSc's MatPartitioning.
//
// Why a graph partitioner and not PETSc's contiguous blocks of rows: the numbering a mesh
// file gives is arbitrary (a midpoint refinement appends every new vertex after the old
// ones), so contiguous blocks of it can cut almost every edge, and each cut edge is a ghost
// value every solve and every insertion round has to exchange. A partitioner minimises the
// cut.
//
// The partitioner is PETSc's MatPartitioning with the options prefix madcones_partition_:
// PT-Scotch by default (the one Debian's PETSc 3.18 is built with; it has no ParMETIS), any
// other type by -madcones_partition_mat_partitioning_type (e.g. "average" for contiguous
// blocks, to measure what the partitioner saves).
#include <span>
#include <string>
#include <vector>

namespace madcones::control {

struct GraphPartition {
    std::vector<int> target;  // the rank each of this block's rows goes to
    std::string partitioner;  // PETSc's name of the partitioner used ("ptscotch", ...)
};

// This rank's contiguous block of the graph's rows: rows first .. first + count − 1 of a graph
// with `global_rows` rows, where count = start.size() − 1 and row first + k's neighbours are
// adjacent[start[k] .. start[k+1]) (global indices; the diagonal, if present, is ignored).
// Collective over PETSC_COMM_WORLD (initialises PETSc if needed); the graph must be symmetric
// (j adjacent to i whenever i is to j). Throws std::runtime_error on PETSc errors, and on
// every rank alike for a block that does not fit the others.
GraphPartition partition_graph(int first, int global_rows, std::span<const int> start, std::span<const int> adjacent);

}  // namespace madcones::control
