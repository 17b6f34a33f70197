// Hdf5File: write -> read round trips for every dataset and attribute kind, tables,
// structure queries, atomic creation and error messages.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "fem/surface_mesh.hpp"
#include "io/hdf5_file.hpp"
#include "scratch_dir.hpp"

using namespace madcones;
using io::Hdf5File;
using io::test::ScratchDir;

namespace {

Eigen::VectorXd test_doubles(int n) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = std::sin(0.37 * i) * std::pow(10.0, (i % 41) - 20);
    return v;
}

// Catches the exception a statement throws and returns its message ("" if none).
template <class F>
std::string message_of(F&& f) {
    try {
        f();
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("Hdf5File numeric datasets round-trip exactly", "[hdf5]") {
    ScratchDir dir;
    const auto file = dir / "numbers.h5";

    Eigen::VectorXd big = test_doubles(1000);
    big[3] = std::numeric_limits<double>::infinity();
    big[4] = -0.0;
    big[5] = std::numeric_limits<double>::denorm_min();
    big[6] = std::numeric_limits<double>::quiet_NaN();
    Eigen::VectorXi ints(500);
    for (int i = 0; i < ints.size(); ++i) ints[i] = (i * 7919) % 1000 - 500;
    ints[0] = std::numeric_limits<int>::min();
    ints[1] = std::numeric_limits<int>::max();
    io::RowMatrixXd rm(40, 5);
    for (int i = 0; i < rm.size(); ++i) rm.data()[i] = 0.1 * i - 3.0;
    io::RowMatrixXi rmi(7, 3);
    for (int i = 0; i < rmi.size(); ++i) rmi.data()[i] = i * i;
    fem::Positions positions(30, 3);
    for (int i = 0; i < positions.size(); ++i) positions.data()[i] = 1.0 / (i + 1);
    fem::Triangles triangles(10, 3);
    for (int i = 0; i < triangles.size(); ++i) triangles.data()[i] = i % 30;
    Eigen::MatrixXd column_major(3, 4);  // storage order must not matter: (i, j) is [i][j]
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j) column_major(i, j) = 10 * i + j;
    const std::vector<double> small{1.5, -2.25, 3.0};
    const std::vector<int> small_ints{4, -5, 6};
    const std::vector<double> empty;

    {
        Hdf5File h5 = Hdf5File::create(file);
        h5.write_dataset("/big", big);
        h5.write_dataset("ints", ints);  // relative paths are from the root
        h5.write_dataset("/m/rm", rm);   // intermediate groups are created
        h5.write_dataset("/m/rmi", rmi);
        h5.write_dataset("/mesh/positions", positions);
        h5.write_dataset("/mesh/triangles", triangles);
        h5.write_dataset("/m/column_major", column_major);
        h5.write_dataset("/m/block", rm.block(2, 1, 3, 2));  // an expression
        h5.write_dataset("/m/column", rm.col(2));            // a vector expression: 1-D
        h5.write_dataset("/v/small", small);
        h5.write_dataset("/v/small_ints", small_ints);
        h5.write_dataset("/v/empty", empty);
        h5.write_dataset("/v/empty_matrix", fem::Positions(0, 3));
        h5.close();
    }
    REQUIRE(std::filesystem::exists(file));

    const Hdf5File h5 = Hdf5File::open_read(file);
    const Eigen::VectorXd big_back = h5.read_vector("/big");
    REQUIRE(big_back.size() == big.size());
    for (int i = 0; i < big.size(); ++i) {
        if (std::isnan(big[i]))
            CHECK(std::isnan(big_back[i]));
        else
            CHECK(big_back[i] == big[i]);
    }
    CHECK(std::signbit(big_back[4]));
    CHECK(h5.read_vector_int("/ints") == ints);
    CHECK(h5.read_matrix("/m/rm") == rm);
    CHECK(h5.read_matrix_int("/m/rmi") == rmi);
    CHECK(h5.read_matrix("/mesh/positions") == positions);
    CHECK(h5.read_matrix_int("/mesh/triangles") == triangles);
    CHECK(h5.read_matrix("/m/column_major") == column_major);
    CHECK(h5.read_matrix("/m/block") == rm.block(2, 1, 3, 2));
    CHECK(h5.read_vector("/m/column") == rm.col(2));
    CHECK(h5.read_vector("/v/small") == Eigen::Map<const Eigen::VectorXd>(small.data(), 3));
    CHECK(h5.read_vector_int("/v/small_ints") == Eigen::Map<const Eigen::VectorXi>(small_ints.data(), 3));
    CHECK(h5.read_vector("/v/empty").size() == 0);
    CHECK(h5.read_matrix("/v/empty_matrix").rows() == 0);
    CHECK(h5.read_matrix("/v/empty_matrix").cols() == 3);
    // Integer datasets read as double on request.
    CHECK(h5.read_vector("/v/small_ints") == Eigen::Vector3d(4, -5, 6));

    CHECK(h5.dataset_shape("/big") == std::vector<std::size_t>{1000});
    CHECK(h5.dataset_shape("/m/rm") == std::vector<std::size_t>{40, 5});
    CHECK(h5.dataset_shape("/m/column_major") == std::vector<std::size_t>{3, 4});
    CHECK(h5.dataset_shape("/v/empty") == std::vector<std::size_t>{0});
    // Compression: anything with more than a few values, and nothing tiny.
    CHECK(h5.is_compressed("/big"));
    CHECK(h5.is_compressed("/ints"));
    CHECK(h5.is_compressed("/mesh/positions"));
    CHECK_FALSE(h5.is_compressed("/v/small"));
    CHECK_FALSE(h5.is_compressed("/v/empty"));

    // Structure.
    CHECK(h5.list("/") == std::vector<std::string>{"big", "ints", "m", "mesh", "v"});
    CHECK(h5.list("/mesh") == std::vector<std::string>{"positions", "triangles"});
    CHECK(h5.exists("/m/rm"));
    CHECK(h5.exists("m/rm/"));
    CHECK_FALSE(h5.exists("/m/nothing"));
    CHECK_FALSE(h5.exists("/nothing/at/all"));
    CHECK_FALSE(h5.exists("/big/below_a_dataset"));
    CHECK(h5.is_group("/m"));
    CHECK_FALSE(h5.is_group("/big"));
    CHECK(h5.is_dataset("/big"));
    CHECK_FALSE(h5.is_dataset("/m"));
}

TEST_CASE("Hdf5File strings and attributes round-trip", "[hdf5]") {
    ScratchDir dir;
    const auto file = dir / "attributes.h5";
    const std::string utf8 = "λ = ½, Ω — naïve ü";
    {
        Hdf5File h5 = Hdf5File::create(file);
        h5.create_group("/results/stage_one");  // intermediate groups
        h5.create_group("/results");            // existing: fine
        h5.write_dataset("/results/u", test_doubles(100));
        h5.write_string("/info/name", utf8);
        h5.write_string("/info/empty", "");
        h5.write_strings("/info/list", {"a", "", utf8, "last"});
        h5.write_strings("/info/none", {});

        h5.set_attribute("/", "program", "madcones");  // const char*: a string, not a bool
        h5.set_attribute("/", "title", utf8);
        h5.set_attribute("/results", "lambda", 0.5);
        h5.set_attribute("/results", "iterations", std::int64_t{1} << 40);
        h5.set_attribute("/results", "cones", 9);                  // int
        h5.set_attribute("/results", "vertices", std::size_t{2904});  // size_t
        h5.set_attribute("/results", "negative", -3L);
        h5.set_attribute("/results/u", "unit", "1");
        h5.set_attribute("/results/u", "range", std::vector<double>{-1.5, 2.5, 1e-300});
        h5.set_attribute("/results/u", "nothing", std::vector<double>{});
        h5.set_attribute("/results/u", "replaced", 1.0);
        h5.set_attribute("/results/u", "replaced", "now a string");  // replaced, other type
    }  // the destructor commits (no exception)

    const Hdf5File h5 = Hdf5File::open_read(file);
    CHECK(h5.read_string("/info/name") == utf8);
    CHECK(h5.read_string("/info/empty") == "");
    CHECK(h5.read_strings("/info/list") == std::vector<std::string>{"a", "", utf8, "last"});
    CHECK(h5.read_strings("/info/none").empty());
    CHECK(h5.dataset_shape("/info/name").empty());  // scalar
    CHECK(h5.read_string_attribute("/", "program") == "madcones");
    CHECK(h5.read_string_attribute("/", "title") == utf8);
    CHECK(h5.read_double_attribute("/results", "lambda") == 0.5);
    CHECK(h5.read_int_attribute("/results", "iterations") == (std::int64_t{1} << 40));
    CHECK(h5.read_int_attribute("/results", "cones") == 9);
    CHECK(h5.read_int_attribute("/results", "vertices") == 2904);
    CHECK(h5.read_int_attribute("/results", "negative") == -3);
    CHECK(h5.read_double_attribute("/results", "cones") == 9.0);  // int read as double
    CHECK(h5.read_string_attribute("/results/u", "unit") == "1");
    CHECK(h5.read_doubles_attribute("/results/u", "range") == std::vector<double>{-1.5, 2.5, 1e-300});
    CHECK(h5.read_doubles_attribute("/results/u", "nothing").empty());
    CHECK(h5.read_string_attribute("/results/u", "replaced") == "now a string");
    CHECK(h5.has_attribute("/results", "lambda"));
    CHECK_FALSE(h5.has_attribute("/results", "mu"));
    CHECK_FALSE(h5.has_attribute("/nowhere", "mu"));
    CHECK(h5.attribute_names("/results") ==
          std::vector<std::string>{"cones", "iterations", "lambda", "negative", "vertices"});
    CHECK(h5.list("/results") == std::vector<std::string>{"stage_one", "u"});

    // Type and shape mismatches are errors that name the file and the object.
    CHECK_THAT(message_of([&] { h5.read_int_attribute("/results", "lambda"); }),
               Catch::Contains("attributes.h5") && Catch::Contains("/results attribute 'lambda'") &&
                   Catch::Contains("not an integer"));
    CHECK_THAT(message_of([&] { h5.read_string_attribute("/results", "lambda"); }), Catch::Contains("not a string"));
    CHECK_THAT(message_of([&] { h5.read_double_attribute("/results/u", "range"); }), Catch::Contains("not one"));
    CHECK_THAT(message_of([&] { h5.read_double_attribute("/results", "mu"); }),
               Catch::Contains("no such attribute"));
    CHECK_THAT(message_of([&] { h5.read_string("/info/list"); }), Catch::Contains("expected one string"));
}

TEST_CASE("Hdf5File tables are compound datasets", "[hdf5]") {
    ScratchDir dir;
    const auto file = dir / "table.h5";
    std::vector<double> energy;
    std::vector<int> iteration, active;
    for (int i = 0; i < 50; ++i) {
        energy.push_back(1.0 / (i + 1));
        iteration.push_back(i);
        active.push_back(-i * 3);
    }
    {
        Hdf5File h5 = Hdf5File::create(file);
        h5.write_table("/log/solver", {{"iteration", iteration}, {"energy", energy}, {"active set", active}});
        h5.write_table("/log/short", {{"x", std::vector<double>{1.0, 2.0}}, {"n", std::vector<int>{3, 4}}});
        h5.write_table("/log/empty", {{"x", std::vector<double>{}}});

        CHECK_THAT(message_of([&] {
                       h5.write_table("/bad", {{"a", std::vector<double>{1}}, {"b", std::vector<int>{1, 2}}});
                   }),
                   Catch::Contains("table.h5: table column 'b' has 2 rows, column 'a' has 1 (/bad)"));
        CHECK_THAT(message_of([&] {
                       h5.write_table("/bad", {{"a", std::vector<double>{1}}, {"a", std::vector<int>{1}}});
                   }),
                   Catch::Contains("two columns named 'a'"));
        CHECK_THAT(message_of([&] { h5.write_table("/bad", {}); }), Catch::Contains("no columns"));
        CHECK_FALSE(h5.exists("/bad"));
        h5.close();
    }
    const Hdf5File h5 = Hdf5File::open_read(file);
    CHECK(h5.table_columns("/log/solver") == std::vector<std::string>{"iteration", "energy", "active set"});
    CHECK(h5.read_table_column("/log/solver", "energy") == energy);
    CHECK(h5.read_table_column_int("/log/solver", "iteration") == iteration);
    CHECK(h5.read_table_column_int("/log/solver", "active set") == active);
    CHECK(h5.read_table_column("/log/solver", "iteration") == std::vector<double>(iteration.begin(), iteration.end()));
    CHECK(h5.dataset_shape("/log/solver") == std::vector<std::size_t>{50});
    CHECK(h5.is_compressed("/log/solver"));
    CHECK_FALSE(h5.is_compressed("/log/short"));

    const auto table = h5.read_table("/log/short");
    REQUIRE(table.size() == 2);
    CHECK(table[0].name == "x");
    CHECK(std::get<std::vector<double>>(table[0].values) == std::vector<double>{1.0, 2.0});
    CHECK(table[1].name == "n");
    CHECK(std::get<std::vector<int>>(table[1].values) == std::vector<int>{3, 4});
    CHECK(h5.read_table_column("/log/empty", "x").empty());

    CHECK_THAT(message_of([&] { h5.read_table_column("/log/solver", "time"); }),
               Catch::Contains("table.h5: no such column (/log/solver column 'time')"));
    CHECK_THAT(message_of([&] { h5.read_table_column_int("/log/solver", "energy"); }),
               Catch::Contains("not an integer column"));
    CHECK_THAT(message_of([&] { h5.table_columns("/log"); }), Catch::Contains("table.h5: not a dataset (/log)"));
}

TEST_CASE("Hdf5File errors name the file, the operation and the object", "[hdf5]") {
    ScratchDir dir;
    const auto file = dir / "errors.h5";
    {
        Hdf5File h5 = Hdf5File::create(file);
        h5.write_dataset("/x", std::vector<double>{1, 2, 3});
        h5.write_dataset("/m", io::RowMatrixXd::Zero(2, 2));
        CHECK_THAT(message_of([&] { h5.write_dataset("/x", std::vector<double>{1}); }),
                   Catch::Contains("errors.h5: cannot create dataset (/x): name already exists"));
        CHECK_THAT(message_of([&] { h5.write_dataset("/x/y", std::vector<double>{1}); }),
                   Catch::Contains("cannot create dataset (/x/y)"));
        CHECK_THAT(message_of([&] { h5.create_group("/x"); }), Catch::Contains("a dataset has that name (/x)"));
        CHECK_THAT(message_of([&] { h5.write_dataset("/s", std::span<const double>(), {2, 2}); }),
                   Catch::Contains("0 values do not fill shape (2, 2) (/s)"));
        CHECK_THAT(message_of([&] { h5.set_attribute("/nothing", "a", 1.0); }),
                   Catch::Contains("no such object (/nothing)"));
        CHECK_THAT(message_of([&] { h5.write_string("/s", std::string("a\0b", 3)); }), Catch::Contains("NUL"));
        h5.close();
        CHECK_THAT(message_of([&] { h5.write_dataset("/y", std::vector<double>{1}); }),
                   Catch::Contains("closed"));
    }
    const Hdf5File h5 = Hdf5File::open_read(file);
    CHECK_THAT(message_of([&] { h5.read_vector("/nothing"); }),
               Catch::Contains("errors.h5: no such dataset (/nothing)"));
    CHECK_THAT(message_of([&] { h5.read_matrix("/x"); }),
               Catch::Contains("expected a 2-D dataset, found shape (3,) (/x)"));
    CHECK_THAT(message_of([&] { h5.read_vector("/m"); }), Catch::Contains("expected a 1-D dataset"));
    CHECK_THAT(message_of([&] { h5.read_vector_int("/x"); }), Catch::Contains("not an integer dataset (/x)"));
    CHECK_THAT(message_of([&] { h5.list("/x"); }), Catch::Contains("no such group (/x)"));
    CHECK_THAT(message_of([&] { h5.read_string("/x"); }), Catch::Contains("not a string dataset"));
    Hdf5File& writable = const_cast<Hdf5File&>(h5);
    CHECK_THAT(message_of([&] { writable.write_dataset("/z", std::vector<double>{1}); }),
               Catch::Contains("read-only"));

    CHECK_THAT(message_of([&] { Hdf5File::open_read(dir / "missing.h5"); }),
               Catch::Contains("missing.h5: cannot open file"));
    {
        std::ofstream(dir / "text.h5") << "not hdf5\n";
    }
    CHECK_THAT(message_of([&] { Hdf5File::open_read(dir / "text.h5"); }),
               Catch::Contains("text.h5: not an HDF5 file"));
}

TEST_CASE("Hdf5File::create writes atomically", "[hdf5]") {
    ScratchDir dir;
    const auto file = dir / "atomic.h5";

    SECTION("nothing appears before close()") {
        Hdf5File h5 = Hdf5File::create(file);
        h5.write_dataset("/x", test_doubles(100));
        CHECK_FALSE(std::filesystem::exists(file));
        h5.close();
        CHECK(std::filesystem::exists(file));
        CHECK(dir.files() == std::set<std::string>{"atomic.h5"});
    }
    SECTION("an exception discards the file and keeps an existing one") {
        {
            Hdf5File old = Hdf5File::create(file);
            old.set_attribute("/", "version", "old");
        }
        try {
            Hdf5File h5 = Hdf5File::create(file);
            h5.set_attribute("/", "version", "new");
            throw std::runtime_error("computation failed");
        } catch (const std::runtime_error&) {
        }
        CHECK(dir.files() == std::set<std::string>{"atomic.h5"});
        CHECK(Hdf5File::open_read(file).read_string_attribute("/", "version") == "old");
    }
    SECTION("a completed file replaces an existing one") {
        { Hdf5File::create(file).set_attribute("/", "version", "old"); }
        { Hdf5File::create(file).set_attribute("/", "version", "new"); }
        CHECK(Hdf5File::open_read(file).read_string_attribute("/", "version") == "new");
        CHECK(dir.files() == std::set<std::string>{"atomic.h5"});
    }
    SECTION("move keeps the file open") {
        Hdf5File a = Hdf5File::create(file);
        Hdf5File b = std::move(a);
        b.write_dataset("/x", std::vector<int>{1, 2});
        b.close();
        CHECK(Hdf5File::open_read(file).read_vector_int("/x") == Eigen::Vector2i(1, 2));
    }
}

TEST_CASE("Hdf5File::create in an unwritable place fails cleanly", "[hdf5]") {
    ScratchDir dir;
    {
        std::ofstream(dir / "plain_file") << "x";
    }
    for (const auto& target : {dir / "no_such_dir" / "out.h5", dir / "plain_file" / "out.h5"}) {
        CAPTURE(target);
        const std::string message = message_of([&] { Hdf5File::create(target); });
        CHECK_THAT(message, Catch::StartsWith(target.string() + ": cannot create file"));
        CHECK(dir.files() == std::set<std::string>{"plain_file"});
    }
    if (::geteuid() != 0) {  // root ignores directory permissions
        std::filesystem::create_directory(dir / "read_only");
        std::filesystem::permissions(dir / "read_only", std::filesystem::perms::owner_read |
                                                            std::filesystem::perms::owner_exec);
        CHECK_THAT(message_of([&] { Hdf5File::create(dir / "read_only" / "out.h5"); }),
                   Catch::Contains("Permission denied"));
        CHECK(std::filesystem::is_empty(dir / "read_only"));
        std::filesystem::permissions(dir / "read_only", std::filesystem::perms::owner_all);
    }
}
