// control::NaturalOrder: a vector held in the partition numbering of a distributed mesh,
// moved to even blocks of the mesh's own vertex order — every entry arrives once, at its
// input index. Runs serially and under mpirun -n 2.
#include <catch2/catch.hpp>

#include "control/natural_order.hpp"
#include "distributed_fixtures.hpp"

using namespace madcones;
using namespace madcones::test;

TEST_CASE("a distributed vector reaches even blocks of the input order", "[distributed][control]") {
    const fem::SurfaceMesh whole = cgal_mesh("elephant.off");
    const int n = whole.num_vertices();
    const fem::DistributedMesh d = distribute(whole);
    const control::DistributedLayout layout{d.offsets, d.rank};
    const std::vector<int> input(d.input.begin(), d.input.begin() + d.owned);
    const control::NaturalOrder order(layout, input);

    // The blocks tile 0 .. n − 1 in rank order, as evenly as they can.
    CHECK(layout.sum(order.count()) == n);
    const std::vector<int> firsts = control::DistributedLayout::all_gather(std::vector<int>{order.first()});
    REQUIRE(static_cast<int>(firsts.size()) == world_size());
    CHECK(firsts.front() == 0);
    CHECK(std::abs(order.count() - n / world_size()) <= 1);
    if (d.rank + 1 < world_size()) CHECK(firsts[d.rank + 1] == order.first() + order.count());

    // Each owned entry carries a value made from its input index; after the move, entry k of
    // the block must be the value of input index first + k.
    fem::Vector owned(d.owned);
    for (int k = 0; k < d.owned; ++k) owned[k] = 0.25 * d.input[k] - 7.0;
    const fem::Vector block = order.to_blocks(owned);
    REQUIRE(block.size() == order.count());
    int wrong = 0;
    for (int k = 0; k < order.count(); ++k) wrong += block[k] != 0.25 * (order.first() + k) - 7.0;
    CHECK(wrong == 0);
    // A second vector through the same scatter.
    const fem::Vector twice = order.to_blocks(2 * owned);
    CHECK(twice == 2 * block);
    // A vector of another length is refused (on every rank here, before any message).
    CHECK_THROWS_AS(order.to_blocks(fem::Vector::Zero(d.owned + 1)), std::logic_error);
}
