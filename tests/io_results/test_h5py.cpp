// The files are plain HDF5 for other tools: h5py reads datasets as arrays, string
// attributes as str, tables as structured arrays, and sees the compression settings.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "io/hdf5_file.hpp"
#include "scratch_dir.hpp"

using namespace madcones;
using io::test::ScratchDir;

namespace {

bool h5py_available() {
    return std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") == 0;
}

std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

const char* const kScript = R"PY(
import sys
import h5py
import numpy as np

with h5py.File(sys.argv[1], "r") as f:
    # numeric datasets: shape, dtype, values, compression
    u = f["/results/u"]
    assert u.shape == (100,), u.shape
    assert u.dtype == np.float64, u.dtype
    assert np.array_equal(u[()], np.arange(100) * 0.25 - 3), u[()]
    assert u.compression == "gzip" and u.compression_opts == 4 and u.shuffle, (u.compression, u.shuffle)
    p = f["/mesh/positions"]
    assert p.shape == (20, 3) and p.dtype == np.float64
    assert np.array_equal(p[()], np.arange(60, dtype=float).reshape(20, 3) / 8)
    t = f["/mesh/triangles"]
    assert t.shape == (4, 3) and t.dtype == np.int32, (t.shape, t.dtype)
    assert t[1, 2] == 5 and t[3, 0] == 9
    small = f["/small"]
    assert small.compression is None and list(small[()]) == [1, -2, 3]
    # strings: datasets are bytes by default in h5py 3, .asstr() gives str
    assert f["/info/name"].asstr()[()] == "λ = ½", f["/info/name"][()]
    assert list(f["/info/list"].asstr()[()]) == ["a", "bé", ""]
    # attributes: strings are str, numbers numpy scalars, vectors arrays
    a = f["/results"].attrs
    assert isinstance(a["solver"], str) and a["solver"] == "semismooth Newton ✓", repr(a["solver"])
    assert a["lambda"] == 0.5 and a["lambda"].dtype == np.float64
    assert a["cones"] == 9 and a["cones"].dtype == np.int64, a["cones"].dtype
    assert np.array_equal(a["bounds"], [-1.0, 2.5])
    assert isinstance(f.attrs["program"], str) and f.attrs["program"] == "madcones"
    # tables: structured arrays with the column names as fields
    log = f["/log/solver"][()]
    assert log.dtype.names == ("iteration", "energy", "active set"), log.dtype.names
    assert log["iteration"].dtype == np.int32 and log["energy"].dtype == np.float64
    assert list(log["iteration"]) == list(range(30))
    assert np.array_equal(log["energy"], 1.0 / (np.arange(30) + 1))
    assert list(log["active set"][:3]) == [0, -1, -2]
    # group listing
    assert sorted(f.keys()) == ["info", "log", "mesh", "results", "small"], list(f.keys())
print("ok")
)PY";

}  // namespace

TEST_CASE("h5py reads the datasets, attributes and tables", "[hdf5][h5py]") {
    if (!h5py_available()) {
        WARN("/usr/bin/python3 with h5py not available: skipping the h5py check");
        return;
    }
    ScratchDir dir;
    const auto file = dir / "for_python.h5";
    {
        io::Hdf5File h5 = io::Hdf5File::create(file);
        Eigen::VectorXd u(100);
        for (int i = 0; i < 100; ++i) u[i] = i * 0.25 - 3;
        h5.write_dataset("/results/u", u);
        io::RowMatrixXd positions(20, 3);
        for (int i = 0; i < 60; ++i) positions.data()[i] = i / 8.0;
        h5.write_dataset("/mesh/positions", positions);
        io::RowMatrixXi triangles(4, 3);
        for (int i = 0; i < 12; ++i) triangles.data()[i] = i;
        h5.write_dataset("/mesh/triangles", triangles);
        h5.write_dataset("/small", std::vector<int>{1, -2, 3});
        h5.write_string("/info/name", "λ = ½");
        h5.write_strings("/info/list", {"a", "bé", ""});
        h5.set_attribute("/results", "solver", "semismooth Newton ✓");
        h5.set_attribute("/results", "lambda", 0.5);
        h5.set_attribute("/results", "cones", 9);
        h5.set_attribute("/results", "bounds", std::vector<double>{-1.0, 2.5});
        h5.set_attribute("/", "program", "madcones");
        std::vector<int> iteration, active;
        std::vector<double> energy;
        for (int i = 0; i < 30; ++i) {
            iteration.push_back(i);
            energy.push_back(1.0 / (i + 1));
            active.push_back(-i);
        }
        h5.write_table("/log/solver", {{"iteration", iteration}, {"energy", energy}, {"active set", active}});
        h5.close();
    }
    const auto script = dir / "check.py";
    std::ofstream(script) << kScript;
    const auto log = dir / "python.log";
    const std::string command = "/usr/bin/python3 '" + script.string() + "' '" + file.string() + "' > '" +
                                log.string() + "' 2>&1";
    const int status = std::system(command.c_str());
    INFO(read_text(log));
    CHECK(status == 0);
}
