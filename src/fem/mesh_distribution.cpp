#include "fem/mesh_distribution.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace madcones::fem {

namespace {

constexpr int kTagSizes = 7101, kTagInts = 7102, kTagPositions = 7103;

// Rows of the vertex graph (each vertex's neighbours, sorted, no diagonal) in compressed form.
struct VertexGraph {
    std::vector<int> start, adjacent;
};

VertexGraph vertex_graph(const SurfaceMesh& mesh) {
    const int n = mesh.num_vertices(), m = mesh.num_triangles();
    VertexGraph g;
    g.start.assign(n + 1, 0);
    for (int t = 0; t < m; ++t)
        for (int c = 0; c < 3; ++c) g.start[mesh.triangles(t, c) + 1] += 2;
    std::partial_sum(g.start.begin(), g.start.end(), g.start.begin());
    std::vector<int> fill(g.start.begin(), g.start.end() - 1);
    g.adjacent.resize(g.start.back());
    for (int t = 0; t < m; ++t)
        for (int c = 0; c < 3; ++c) {
            const int v = mesh.triangles(t, c);
            g.adjacent[fill[v]++] = mesh.triangles(t, (c + 1) % 3);
            g.adjacent[fill[v]++] = mesh.triangles(t, (c + 2) % 3);
        }
    // Each interior edge was listed twice (once per triangle): sort and compact in place.
    int write = 0;
    for (int v = 0; v < n; ++v) {
        const auto first = g.adjacent.begin() + g.start[v], last = g.adjacent.begin() + g.start[v + 1];
        std::sort(first, last);
        const int kept = static_cast<int>(std::unique(first, last) - first);
        std::copy(first, first + kept, g.adjacent.begin() + write);
        g.start[v] = write;
        write += kept;
    }
    g.start[n] = write;
    g.adjacent.resize(write);
    g.adjacent.shrink_to_fit();
    return g;
}

// Rows of the even split of n over `ranks` given to the partitioner: rank r holds
// block[r] .. block[r+1] − 1 (the input numbering).
std::vector<int> even_blocks(int n, int ranks) {
    std::vector<int> block(ranks + 1);
    for (int r = 0; r <= ranks; ++r) block[r] = static_cast<int>(static_cast<long long>(n) * r / ranks);
    return block;
}

// One rank's part, as rank 0 packs it: sizes, then triangles (local indices), partition and
// input indices, then positions.
struct Part {
    int owned = 0;
    std::vector<int> triangles, global, input;
    std::vector<double> positions;
};

// `owned_in_order`: the rank's vertices; `triangles`: those touching one of them, in
// increasing order. `local_of` is all −1 on entry and on return.
Part pack_part(const SurfaceMesh& whole, const std::vector<int>& partition_index, const std::vector<int>& owned_in_order,
               std::span<const int> triangles, std::vector<int>& local_of) {
    Part p;
    p.owned = static_cast<int>(owned_in_order.size());
    for (int v : owned_in_order) {
        local_of[v] = static_cast<int>(p.input.size());
        p.input.push_back(v);
    }
    std::vector<int> ghosts;
    for (int t : triangles) {
        const int a = whole.triangles(t, 0), b = whole.triangles(t, 1), c = whole.triangles(t, 2);
        for (int v : {a, b, c})
            if (local_of[v] == -1) {
                local_of[v] = -2;  // a ghost, numbered below
                ghosts.push_back(v);
            }
    }
    std::sort(ghosts.begin(), ghosts.end(), [&](int a, int b) { return partition_index[a] < partition_index[b]; });
    for (int v : ghosts) {
        local_of[v] = static_cast<int>(p.input.size());
        p.input.push_back(v);
    }
    for (int t : triangles) {
        const int a = whole.triangles(t, 0), b = whole.triangles(t, 1), c = whole.triangles(t, 2);
        p.triangles.insert(p.triangles.end(), {local_of[a], local_of[b], local_of[c]});
    }
    p.global.resize(p.input.size());
    p.positions.resize(3 * p.input.size());
    for (size_t k = 0; k < p.input.size(); ++k) {
        const int v = p.input[k];
        p.global[k] = partition_index[v];
        for (int d = 0; d < 3; ++d) p.positions[3 * k + d] = whole.positions(v, d);
        local_of[v] = -1;  // reset for the next rank
    }
    return p;
}

DistributedMesh unpack(Part p, const std::vector<int>& offsets, int rank) {
    DistributedMesh d;
    d.rank = rank;
    d.offsets = offsets;
    d.owned = p.owned;
    const int n = static_cast<int>(p.input.size()), m = static_cast<int>(p.triangles.size() / 3);
    d.local.positions = Eigen::Map<const Positions>(p.positions.data(), n, 3);
    d.local.triangles = Eigen::Map<const Triangles>(p.triangles.data(), m, 3);
    d.global = std::move(p.global);
    d.input = std::move(p.input);
    return d;
}

}  // namespace

DistributedMesh distribute_mesh(const SurfaceMesh* whole, const VertexPartitioner& partitioner, MPI_Comm comm) {
    int rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    // Rank 0 must have the mesh; its vertex graph (6 entries per triangle before merging)
    // must fit int offsets. Either failing is told to every rank.
    int n = rank != 0 ? 0 : !whole ? -1 : whole->num_triangles() > std::numeric_limits<int>::max() / 6 ? -2 : whole->num_vertices();
    MPI_Bcast(&n, 1, MPI_INT, 0, comm);
    if (n == -1) throw std::invalid_argument("distribute_mesh: rank 0 has no mesh to distribute");
    if (n == -2) throw std::invalid_argument("distribute_mesh: more than 357 million triangles (the vertex graph's offsets are 32-bit)");
    const std::vector<int> block = even_blocks(n, ranks);

    // 1. The vertex graph, in even blocks of the input numbering, to the partitioner.
    std::vector<int> degrees(block[rank + 1] - block[rank]), adjacent;
    std::vector<int> row_counts(ranks), entry_counts(ranks), row_displs(ranks), entry_displs(ranks);
    VertexGraph graph;
    if (rank == 0) {
        graph = vertex_graph(*whole);
        for (int r = 0; r < ranks; ++r) {
            row_counts[r] = block[r + 1] - block[r];
            row_displs[r] = block[r];
            entry_displs[r] = graph.start[block[r]];
            entry_counts[r] = graph.start[block[r + 1]] - graph.start[block[r]];
        }
        std::vector<int> all_degrees(n);
        for (int v = 0; v < n; ++v) all_degrees[v] = graph.start[v + 1] - graph.start[v];
        MPI_Scatterv(all_degrees.data(), row_counts.data(), row_displs.data(), MPI_INT, degrees.data(),
                     static_cast<int>(degrees.size()), MPI_INT, 0, comm);
    } else {
        MPI_Scatterv(nullptr, nullptr, nullptr, MPI_INT, degrees.data(), static_cast<int>(degrees.size()), MPI_INT, 0, comm);
    }
    std::vector<int> start(degrees.size() + 1, 0);
    std::partial_sum(degrees.begin(), degrees.end(), start.begin() + 1);
    adjacent.resize(start.back());
    MPI_Scatterv(rank == 0 ? graph.adjacent.data() : nullptr, entry_counts.data(), entry_displs.data(), MPI_INT, adjacent.data(),
                 static_cast<int>(adjacent.size()), MPI_INT, 0, comm);
    graph = VertexGraph{};
    const std::vector<int> target = partitioner(block[rank], n, start, adjacent);
    adjacent = {};

    // 2. Every vertex's owner on rank 0, checked there and the verdict shared.
    std::vector<int> owner(rank == 0 ? n : 0);
    int bad = static_cast<int>(target.size()) != block[rank + 1] - block[rank];
    MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT, MPI_MAX, comm);
    if (bad) throw std::runtime_error("distribute_mesh: the partitioner returned the wrong number of targets");
    MPI_Gatherv(target.data(), static_cast<int>(target.size()), MPI_INT, owner.data(), row_counts.data(), row_displs.data(),
                MPI_INT, 0, comm);
    std::vector<int> offsets(ranks + 1, 0);
    if (rank == 0)
        for (int v = 0; v < n && !bad; ++v) {
            if (owner[v] < 0 || owner[v] >= ranks) bad = 1;
            else ++offsets[owner[v] + 1];
        }
    MPI_Bcast(&bad, 1, MPI_INT, 0, comm);
    if (bad) throw std::runtime_error("distribute_mesh: the partitioner assigned a vertex to a rank that does not exist");
    std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
    MPI_Bcast(offsets.data(), ranks + 1, MPI_INT, 0, comm);

    // 3. Rank 0 packs and sends every other rank its part, then keeps its own.
    if (rank == 0) {
        std::vector<int> partition_index(n), next(offsets.begin(), offsets.end() - 1);
        std::vector<std::vector<int>> owned_in_order(ranks);
        for (int v = 0; v < n; ++v) {
            partition_index[v] = next[owner[v]]++;
            owned_in_order[owner[v]].push_back(v);
        }
        // Each rank's triangles (those touching a vertex it owns), bucketed once: a triangle
        // goes to the one to three ranks owning its vertices.
        const int m = whole->num_triangles();
        std::vector<int> tri_start(ranks + 1, 0), tri_list;
        auto owners_of = [&](int t, int* out) {
            int k = 0;
            for (int c = 0; c < 3; ++c) {
                const int r = owner[whole->triangles(t, c)];
                if (std::find(out, out + k, r) == out + k) out[k++] = r;
            }
            return k;
        };
        int seen[3];
        for (int t = 0; t < m; ++t)
            for (int k = 0, count = owners_of(t, seen); k < count; ++k) ++tri_start[seen[k] + 1];
        std::partial_sum(tri_start.begin(), tri_start.end(), tri_start.begin());
        tri_list.resize(tri_start.back());
        std::vector<int> fill(tri_start.begin(), tri_start.end() - 1);
        for (int t = 0; t < m; ++t)
            for (int k = 0, count = owners_of(t, seen); k < count; ++k) tri_list[fill[seen[k]]++] = t;
        auto triangles_of = [&](int r) { return std::span<const int>(tri_list.data() + tri_start[r], tri_start[r + 1] - tri_start[r]); };
        std::vector<int> local_of(n, -1);
        for (int r = 1; r < ranks; ++r) {
            const Part p = pack_part(*whole, partition_index, owned_in_order[r], triangles_of(r), local_of);
            std::vector<int>().swap(owned_in_order[r]);
            const int sizes[3] = {p.owned, static_cast<int>(p.input.size()), static_cast<int>(p.triangles.size() / 3)};
            MPI_Send(sizes, 3, MPI_INT, r, kTagSizes, comm);
            MPI_Send(p.triangles.data(), static_cast<int>(p.triangles.size()), MPI_INT, r, kTagInts, comm);
            MPI_Send(p.global.data(), static_cast<int>(p.global.size()), MPI_INT, r, kTagInts, comm);
            MPI_Send(p.input.data(), static_cast<int>(p.input.size()), MPI_INT, r, kTagInts, comm);
            MPI_Send(p.positions.data(), static_cast<int>(p.positions.size()), MPI_DOUBLE, r, kTagPositions, comm);
        }
        return unpack(pack_part(*whole, partition_index, owned_in_order[0], triangles_of(0), local_of), offsets, 0);
    }
    int sizes[3] = {0, 0, 0};
    MPI_Recv(sizes, 3, MPI_INT, 0, kTagSizes, comm, MPI_STATUS_IGNORE);
    Part p;
    p.owned = sizes[0];
    p.triangles.resize(3 * static_cast<size_t>(sizes[2]));
    p.global.resize(sizes[1]);
    p.input.resize(sizes[1]);
    p.positions.resize(3 * static_cast<size_t>(sizes[1]));
    MPI_Recv(p.triangles.data(), static_cast<int>(p.triangles.size()), MPI_INT, 0, kTagInts, comm, MPI_STATUS_IGNORE);
    MPI_Recv(p.global.data(), sizes[1], MPI_INT, 0, kTagInts, comm, MPI_STATUS_IGNORE);
    MPI_Recv(p.input.data(), sizes[1], MPI_INT, 0, kTagInts, comm, MPI_STATUS_IGNORE);
    MPI_Recv(p.positions.data(), static_cast<int>(p.positions.size()), MPI_DOUBLE, 0, kTagPositions, comm, MPI_STATUS_IGNORE);
    return unpack(std::move(p), offsets, rank);
}

Eigen::SparseMatrix<double, Eigen::RowMajor> owned_rows(const SparseMatrix& local_matrix, const DistributedMesh& mesh) {
    std::vector<Eigen::Triplet<double>> entries;
    for (int j = 0; j < local_matrix.outerSize(); ++j)
        for (SparseMatrix::InnerIterator it(local_matrix, j); it; ++it)
            if (it.row() < mesh.owned) entries.emplace_back(static_cast<int>(it.row()), mesh.global[j], it.value());
    Eigen::SparseMatrix<double, Eigen::RowMajor> rows(mesh.owned, mesh.global_vertices());
    rows.setFromTriplets(entries.begin(), entries.end());
    return rows;
}

}  // namespace madcones::fem
