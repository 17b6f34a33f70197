// A mesh distributed over the ranks (fem::distribute_mesh with PT-Scotch's partition,
// control::partition_graph) against the serial assembly of the whole mesh: every vertex owned
// once, every triangle where its vertices' owners need it, and each rank's rows of L, the
// lumped mass, the angle defect and the boundary flags equal to the whole mesh's rows. Runs
// serially and under mpirun -n 2 (every rank reads the mesh to compare; rank 0's copy is
// the one distributed).
#include <catch2/catch.hpp>
#include <mpi.h>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <random>
#include <set>

#include "distributed_fixtures.hpp"

using namespace madcones;
using namespace madcones::test;

namespace {

// The owner of every vertex of the whole mesh, on every rank.
std::vector<int> owners(const fem::DistributedMesh& d, int n) {
    std::vector<int> owner(n, -1);
    for (int k = 0; k < d.owned; ++k) owner[d.input[k]] = d.rank;
    MPI_Allreduce(MPI_IN_PLACE, owner.data(), n, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return owner;
}

int sum_over_ranks(int v) {
    MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    return v;
}

}  // namespace

TEST_CASE("a distributed mesh's owned rows equal the whole mesh's", "[distributed][fem]") {
    for (const std::string name : {"cow.off", "mushroom.off", "elephant.off", "lion-head.off"}) {
        INFO(name);
        const fem::SurfaceMesh whole = cgal_mesh(name);
        const int n = whole.num_vertices();
        std::string used_partitioner;
        const fem::DistributedMesh d = distribute(whole, &used_partitioner);
        CHECK(used_partitioner == "ptscotch");
        REQUIRE(d.ranks() == world_size());
        REQUIRE(d.global_vertices() == n);
        REQUIRE(d.owned == d.offsets[d.rank + 1] - d.offsets[d.rank]);
        REQUIRE(static_cast<int>(d.global.size()) == d.local.num_vertices());
        REQUIRE(static_cast<int>(d.input.size()) == d.local.num_vertices());

        // Ownership: every vertex exactly once; owned vertices in input order, partition
        // indices contiguous; ghosts owned elsewhere and sorted by partition index.
        std::vector<int> count(n, 0);
        for (int k = 0; k < d.owned; ++k) count[d.input[k]] = 1;
        MPI_Allreduce(MPI_IN_PLACE, count.data(), n, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
        CHECK(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; }));
        const std::vector<int> owner = owners(d, n);
        for (int k = 0; k < d.local.num_vertices(); ++k) {
            if (k < d.owned) {
                REQUIRE(d.global[k] == d.first_owned() + k);
                if (k > 0) REQUIRE(d.input[k] > d.input[k - 1]);
            } else {
                REQUIRE(owner[d.input[k]] != d.rank);
                if (k > d.owned) REQUIRE(d.global[k] > d.global[k - 1]);
            }
            REQUIRE(d.local.positions.row(k) == whole.positions.row(d.input[k]));
        }

        // Triangles: each on every rank that owns one of its vertices, and only there.
        std::set<std::array<int, 3>> mine;
        for (int t = 0; t < d.local.num_triangles(); ++t)
            mine.insert({d.input[d.local.triangles(t, 0)], d.input[d.local.triangles(t, 1)], d.input[d.local.triangles(t, 2)]});
        int expected = 0;
        for (int t = 0; t < whole.num_triangles(); ++t) {
            const std::array<int, 3> tri{whole.triangles(t, 0), whole.triangles(t, 1), whole.triangles(t, 2)};
            const bool needed = owner[tri[0]] == d.rank || owner[tri[1]] == d.rank || owner[tri[2]] == d.rank;
            expected += needed;
            if (needed) REQUIRE(mine.count(tri) == 1);
        }
        CHECK(d.local.num_triangles() == expected);

        // The owned rows of the local assembly are the whole mesh's rows.
        const fem::Topology whole_top(whole.triangles, n), local_top(d.local.triangles, d.local.num_vertices());
        const fem::MeshGeometry whole_geo(whole, whole_top), local_geo(d.local, local_top);
        const Eigen::SparseMatrix<double, Eigen::RowMajor> L = whole_geo.cotan_laplacian();
        const auto rows = fem::owned_rows(local_geo.cotan_laplacian(), d);
        REQUIRE(rows.rows() == d.owned);
        REQUIRE(rows.cols() == n);
        std::vector<int> input_of_global(n, -1);
        for (int k = 0; k < d.local.num_vertices(); ++k) input_of_global[d.global[k]] = d.input[k];
        const double scale = L.cwiseAbs().sum() / n;
        double worst = 0;
        for (int k = 0; k < d.owned; ++k) {
            const int v = d.input[k];
            REQUIRE(rows.row(k).nonZeros() == L.row(v).nonZeros());
            for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rows, k); it; ++it)
                worst = std::max(worst, std::abs(it.value() - L.coeff(v, input_of_global[it.col()])));
            CHECK(local_geo.lumped_mass()[k] == Approx(whole_geo.lumped_mass()[v]).epsilon(1e-14));
            CHECK(std::abs(local_geo.angle_defect()[k] - whole_geo.angle_defect()[v]) < 1e-13);
            CHECK(local_top.is_boundary_vertex(k) == whole_top.is_boundary_vertex(v));
        }
        CHECK(worst < 1e-13 * scale);
    }
}

TEST_CASE("PT-Scotch's partition cuts far fewer edges than blocks of a scrambled numbering", "[distributed][fem]") {
    // A scrambled vertex order (as a midpoint refinement or a scanner leaves it): contiguous
    // blocks of it cut most edges, the graph partitioner a few.
    fem::SurfaceMesh whole = cgal_mesh("elephant.off");
    const int n = whole.num_vertices();
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), std::mt19937(7));
    fem::SurfaceMesh scrambled = whole;
    for (int v = 0; v < n; ++v) scrambled.positions.row(perm[v]) = whole.positions.row(v);
    for (int t = 0; t < whole.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c) scrambled.triangles(t, c) = perm[whole.triangles(t, c)];

    const fem::DistributedMesh by_scotch = distribute(scrambled);
    const fem::DistributedMesh by_blocks = fem::distribute_mesh(
        world_rank() == 0 ? &scrambled : nullptr,
        [](int first, int rows, std::span<const int> start, std::span<const int>) {
            std::vector<int> target(start.size() - 1);
            const int ranks = world_size();
            for (size_t k = 0; k < target.size(); ++k)
                target[k] = static_cast<int>(static_cast<long long>(first + static_cast<int>(k)) * ranks / rows);
            return target;
        },
        MPI_COMM_WORLD);
    const int scotch_ghosts = sum_over_ranks(by_scotch.ghosts()), block_ghosts = sum_over_ranks(by_blocks.ghosts());
    INFO("ghosts: PT-Scotch " << scotch_ghosts << ", blocks " << block_ghosts << " of " << n << " vertices");
    if (world_size() == 1) {
        CHECK(scotch_ghosts == 0);
        CHECK(block_ghosts == 0);
    } else {
        CHECK(scotch_ghosts < n / 20);
        CHECK(block_ghosts > n / 2);
        // Balanced within PT-Scotch's default imbalance tolerance.
        CHECK(by_scotch.owned > n / world_size() * 0.9);
    }
}

TEST_CASE("a partitioner that names a rank that does not exist is refused on every rank", "[distributed][fem]") {
    const fem::SurfaceMesh whole = cgal_mesh("cow.off");
    auto bad = [](int, int, std::span<const int> start, std::span<const int>) {
        std::vector<int> target(start.size() - 1, 0);
        if (!target.empty()) target.back() = world_size();  // one past the last rank
        return target;
    };
    CHECK_THROWS_WITH(fem::distribute_mesh(world_rank() == 0 ? &whole : nullptr, bad, MPI_COMM_WORLD),
                      Catch::Contains("a rank that does not exist"));
}
