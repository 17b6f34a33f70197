// io::Hdf5File's parallel output: one rank creates the file and reserves its datasets, then
// every rank opens it with the MPI-IO driver and writes its block of rows. Read back, the
// datasets hold exactly the rows written (compressed ones included), whatever the number of
// ranks and whether a rank has no rows. Runs serially and under mpirun -n 2.
#include <catch2/catch.hpp>
#include <mpi.h>

#include <filesystem>
#include <numeric>
#include <unistd.h>
#include <string>
#include <vector>

#include "distributed_fixtures.hpp"
#include "control/distributed_layout.hpp"
#include "io/hdf5_file.hpp"

using namespace madcones;
using namespace madcones::test;

namespace {

// A fresh directory made by rank 0, the same path on every rank.
std::filesystem::path shared_directory(const std::string& name) {
    std::string path;
    if (world_rank() == 0) {
        const auto dir = std::filesystem::temp_directory_path() / ("madcones-parallel-h5-" + std::to_string(::getpid()) + "-" + name);
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
        path = dir.string();
    }
    return control::DistributedLayout::broadcast(path);
}

// Rows first .. first + count − 1 of `rows` rows split evenly over the ranks.
std::pair<int, int> block_of(int rows) {
    const int r = world_rank(), p = world_size();
    const int first = rows / p * r + std::min(r, rows % p);
    return {first, rows / p + (r < rows % p ? 1 : 0)};
}

double value_at(int row, int column) { return 0.5 * row - 3.25 * column + 1e-7 * row * row; }

}  // namespace

TEST_CASE("every rank writes its rows of reserved datasets through MPI-IO", "[distributed][io]") {
    const auto dir = shared_directory("rows");
    const auto path = dir / "rows.h5";
    const int n = 5003, m = 7001;  // not multiples of the chunk or rank counts
    if (world_rank() == 0) {
        auto f = io::Hdf5File::create(path);
        f.reserve_dataset("/fields/a", io::Hdf5Element::float64, {static_cast<size_t>(n)});
        f.reserve_dataset("/mesh/triangles", io::Hdf5Element::int32, {static_cast<size_t>(m), 3});
        f.reserve_dataset("/small", io::Hdf5Element::float64, {4});
        f.reserve_dataset("/one_rank", io::Hdf5Element::float64, {100});  // compressed, rank 0's rows only
        f.set_attribute("/fields/a", "description", "written by every rank");
        f.close();
    }
    MPI_Barrier(MPI_COMM_WORLD);
    {
        auto f = io::Hdf5File::open_parallel(path, MPI_COMM_WORLD);
        const auto [first_v, count_v] = block_of(n);
        std::vector<double> a(count_v);
        for (int k = 0; k < count_v; ++k) a[k] = value_at(first_v + k, 0);
        f.write_rows("/fields/a", first_v, a);
        const auto [first_t, count_t] = block_of(m);
        std::vector<int> t(3 * static_cast<size_t>(count_t));
        for (int k = 0; k < count_t; ++k)
            for (int c = 0; c < 3; ++c) t[3 * k + c] = 3 * (first_t + k) + c;
        f.write_rows("/mesh/triangles", first_t, t);
        // Rank 0 alone writes the small one and a compressed one; the others take part with no rows.
        const std::vector<double> small = {1, 2, 3, 4};
        f.write_rows("/small", 0, world_rank() == 0 ? std::span<const double>(small) : std::span<const double>());
        std::vector<double> hundred(100);
        std::iota(hundred.begin(), hundred.end(), 1.0);
        f.write_rows("/one_rank", 0, world_rank() == 0 ? std::span<const double>(hundred) : std::span<const double>());
        // Nothing but rows can be written into a parallel open; every rank is refused alike.
        CHECK_THROWS_WITH(f.write_dataset("/other", std::vector<double>{1.0}),
                          Catch::Contains("parallel row writes only"));
        CHECK_THROWS_WITH(f.write_rows("/fields/a", n - 1, std::vector<double>{1.0, 2.0}), Catch::Contains("do not fit"));
        CHECK_THROWS_WITH(f.write_rows("/mesh/triangles", 0, std::vector<int>{1, 2}), Catch::Contains("not whole rows"));
        CHECK_THROWS_WITH(f.write_rows("/mesh/triangles", 0, std::vector<double>{1, 2, 3}),
                          Catch::Contains("does not hold floating-point"));
        f.close();
    }
    if (world_rank() == 0) {
        auto f = io::Hdf5File::open_read(path);
        const Eigen::VectorXd a = f.read_vector("/fields/a");
        REQUIRE(a.size() == n);
        int wrong = 0;
        for (int v = 0; v < n; ++v) wrong += a[v] != value_at(v, 0);
        CHECK(wrong == 0);
        CHECK(f.is_compressed("/fields/a"));
        CHECK(f.read_string_attribute("/fields/a", "description") == "written by every rank");
        const io::RowMatrixXi t = f.read_matrix_int("/mesh/triangles");
        REQUIRE(t.rows() == m);
        REQUIRE(t.cols() == 3);
        wrong = 0;
        for (int k = 0; k < m; ++k)
            for (int c = 0; c < 3; ++c) wrong += t(k, c) != 3 * k + c;
        CHECK(wrong == 0);
        CHECK(f.is_compressed("/mesh/triangles"));
        const Eigen::VectorXd small = f.read_vector("/small");
        CHECK(small == Eigen::Vector4d(1, 2, 3, 4));
        CHECK_FALSE(f.is_compressed("/small"));
        const Eigen::VectorXd hundred = f.read_vector("/one_rank");
        CHECK(hundred == Eigen::VectorXd::LinSpaced(100, 1.0, 100.0));
        CHECK(f.is_compressed("/one_rank"));
    }
    MPI_Barrier(MPI_COMM_WORLD);
    if (world_rank() == 0) std::filesystem::remove_all(dir);
}

TEST_CASE("rows cannot be written into a file that is not opened in parallel", "[distributed][io]") {
    const auto dir = shared_directory("serial");
    if (world_rank() == 0) {
        auto f = io::Hdf5File::create(dir / "serial.h5");
        f.reserve_dataset("/a", io::Hdf5Element::float64, {10});
        CHECK_THROWS_WITH(f.write_rows("/a", 0, std::vector<double>{1.0}), Catch::Contains("needs a file opened by open_parallel"));
        f.close();
        auto r = io::Hdf5File::open_read(dir / "serial.h5");
        CHECK(r.read_vector("/a") == Eigen::VectorXd::Zero(10));  // reserved, unwritten: zeros
        CHECK_THROWS_WITH(io::Hdf5File::open_read(dir / "serial.h5").write_dataset("/b", std::vector<double>{1.0}),
                          Catch::Contains("read-only"));
        std::filesystem::remove_all(dir);
    }
    MPI_Barrier(MPI_COMM_WORLD);
}
