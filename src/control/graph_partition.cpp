#include "control/graph_partition.hpp"

#include <petscmat.h>

#include <stdexcept>

#include "control/petsc_session.hpp"

namespace madcones::control {

namespace {
constexpr const char* kOptionsPrefix = "madcones_partition_";

struct PartitionGuard {
    Mat adjacency = nullptr;
    MatPartitioning partitioning = nullptr;
    IS targets = nullptr;
    ~PartitionGuard() {
        if (!PetscSession::is_initialized()) return;
        ISDestroy(&targets);
        MatPartitioningDestroy(&partitioning);
        MatDestroy(&adjacency);
    }
};
}  // namespace

GraphPartition partition_graph(int first, int global_rows, std::span<const int> start, std::span<const int> adjacent) {
    PetscSession::ensure_initialized();
    const MPI_Comm comm = PETSC_COMM_WORLD;
    // The blocks must tile 0 .. global_rows − 1 in rank order; checked on every rank together
    // so that a bad block stops all of them instead of leaving some in PT-Scotch.
    int rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    int before = 0;
    const int count = static_cast<int>(start.size()) - 1;
    MPI_Exscan(&count, &before, 1, MPI_INT, MPI_SUM, comm);
    if (rank == 0) before = 0;
    int total = 0;
    MPI_Allreduce(&count, &total, 1, MPI_INT, MPI_SUM, comm);
    int bad = count < 0 || before != first || total != global_rows || static_cast<int>(adjacent.size()) != start.back();
    MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT, MPI_MAX, comm);
    if (bad) throw std::runtime_error("partition_graph: the ranks' blocks of rows do not tile the graph in rank order");

    // MatCreateMPIAdj takes ownership of PetscMalloc'ed arrays; PT-Scotch wants no diagonal.
    PetscInt *ia = nullptr, *ja = nullptr;
    MADCONES_PETSC_CHECK(PetscMalloc1(count + 1, &ia));
    MADCONES_PETSC_CHECK(PetscMalloc1(adjacent.size() + 1, &ja));
    PetscInt entries = 0;
    ia[0] = 0;
    for (int k = 0; k < count; ++k) {
        const int row = first + k;
        for (int e = start[k]; e < start[k + 1]; ++e)
            if (adjacent[e] != row) ja[entries++] = adjacent[e];
        ia[k + 1] = entries;
    }
    PartitionGuard g;
    MADCONES_PETSC_CHECK(MatCreateMPIAdj(comm, count, global_rows, ia, ja, nullptr, &g.adjacency));
    MADCONES_PETSC_CHECK(MatPartitioningCreate(comm, &g.partitioning));
    MADCONES_PETSC_CHECK(MatPartitioningSetAdjacency(g.partitioning, g.adjacency));
#if defined(PETSC_HAVE_PTSCOTCH)
    MADCONES_PETSC_CHECK(MatPartitioningSetType(g.partitioning, MATPARTITIONINGPTSCOTCH));
#endif
    MADCONES_PETSC_CHECK(PetscObjectSetOptionsPrefix(reinterpret_cast<PetscObject>(g.partitioning), kOptionsPrefix));
    MADCONES_PETSC_CHECK(MatPartitioningSetFromOptions(g.partitioning));
    MADCONES_PETSC_CHECK(MatPartitioningApply(g.partitioning, &g.targets));
    GraphPartition out;
    MatPartitioningType type = nullptr;
    MADCONES_PETSC_CHECK(MatPartitioningGetType(g.partitioning, &type));
    out.partitioner = type ? type : "";
    const PetscInt* t = nullptr;
    MADCONES_PETSC_CHECK(ISGetIndices(g.targets, &t));
    out.target.assign(t, t + count);
    MADCONES_PETSC_CHECK(ISRestoreIndices(g.targets, &t));
    return out;
}

}  // namespace madcones::control
