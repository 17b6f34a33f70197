#pragma once
// A triangle mesh spread over the ranks of an MPI communicator, so that each rank assembles
// and holds only its rows of the P1 matrices and its part of every vertex vector
// (doc/distributed.md).
//
// Every vertex is owned by exactly one rank. A rank holds the triangles that touch a vertex
// it owns, with their other vertices as ghosts. Those are exactly the triangles that
// contribute to its vertices' rows of the cotan Laplacian and the mass matrices, to their
// angle sums and lumped masses, and to whether they lie on the boundary; so each rank's
// owned rows come out of the serial assembly (MeshGeometry) applied to its local mesh,
// unchanged, and nothing has to be summed across ranks. Ghost rows of that local assembly
// are incomplete and must not be used.
//
// Numbering. The partition numbering is global and contiguous per rank: rank r owns the
// partition indices offsets[r] .. offsets[r+1] − 1, in the order the vertices have in the
// mesh given. Local vertex k < owned is the owned vertex offsets[rank] + k; the ghosts follow,
// ordered by partition index. input[k] is the vertex's index in the whole mesh, so results go
// back to the caller's (and the file's) numbering.
#include <mpi.h>

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "fem/geometry.hpp"
#include "fem/surface_mesh.hpp"

namespace madcones::fem {

struct DistributedMesh {
    SurfaceMesh local;         // owned vertices first, then ghosts; positions as given
    int owned = 0;
    std::vector<int> global;   // partition index of each local vertex
    std::vector<int> input;    // index of each local vertex in the whole mesh
    std::vector<int> offsets;  // first partition index of each rank, and the total last
    int rank = 0;

    int ranks() const { return static_cast<int>(offsets.size()) - 1; }
    int global_vertices() const { return offsets.back(); }
    int first_owned() const { return offsets[rank]; }
    int ghosts() const { return local.num_vertices() - owned; }
};

// Assigns this rank's contiguous block of the vertex graph's rows (rows first ..
// first + start.size() − 2 of global_rows, neighbours adjacent[start[k] .. start[k+1])) to
// ranks: one target rank per row. Collective. control::partition_graph (PT-Scotch) is the
// one the applications use; a test may pass its own.
using VertexPartitioner =
    std::function<std::vector<int>(int first, int global_rows, std::span<const int> start, std::span<const int> adjacent)>;

// Collective over `comm`. `whole` is read on rank 0 only (others may pass nullptr); it must be
// a valid mesh (io::read_mesh's checks) with every vertex referenced. Rank 0 sends each rank
// its part; the returned DistributedMesh is this rank's. Throws std::runtime_error on every
// rank alike if the partitioner returns a rank out of range.
DistributedMesh distribute_mesh(const SurfaceMesh* whole, const VertexPartitioner& partitioner, MPI_Comm comm);

// This rank's rows of a matrix assembled on its local mesh (local × local), with columns in
// the partition numbering: owned × global_vertices, row k for local vertex k.
Eigen::SparseMatrix<double, Eigen::RowMajor> owned_rows(const SparseMatrix& local_matrix, const DistributedMesh& mesh);

}  // namespace madcones::fem
