// The madcones-study command line: a small levels study writes its file and plots; bad
// options and inputs are refused with one line, a non-zero exit and no files.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "../run_command.hpp"

namespace fs = std::filesystem;

namespace {

using Run = madcones::test::CommandRun;
Run run(const std::string& args) { return madcones::test::run_command(MADCONES_STUDY_APP, args); }

fs::path fresh_dir(const std::string& name) { return madcones::test::fresh_directory(name); }

void expect_refusal(const std::string& args, const std::string& message, const fs::path& dir, int status = -1) {
    INFO("madcones-study " << args);
    const Run r = run(args);
    INFO(r.err);
    CHECK(r.status != 0);
    if (status >= 0) CHECK(r.status == status);
    const auto start = r.err.rfind('\n', r.err.size() - 2);
    const std::string last = r.err.substr(start == std::string::npos ? 0 : start + 1);
    CHECK(last.rfind("madcones-study: error: ", 0) == 0);
    CHECK(last.find(message) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(fs::is_empty(dir));
}

}  // namespace

TEST_CASE("a small levels study writes the study file and both plots", "[app][study]") {
    const fs::path dir = fresh_dir("madcones_study_ok");
    const std::string prefix = (dir / "cap").string();
    const Run r = run("levels --geometry sphere-cap --sizes 0.4,0.28,0.2 --variant dirichlet --output " + prefix);
    INFO(r.err);
    REQUIRE(r.status == 0);
    for (const char* ext : {".h5", ".iterations.png", ".energy.png"}) CHECK(fs::exists(prefix + ext));
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
    CHECK(files == 3);
    // Progress: one line before and one after each level.
    for (const char* s : {"level 0", "level 1", "level 2", "solving"}) CHECK(r.err.find(s) != std::string::npos);
    // Summary table on stdout, with the rates.
    for (const char* s : {"StageII", "solves", "objective", "observed rate", "spread", "wrote"})
        CHECK(r.out.find(s) != std::string::npos);
    // h5py reads it (the documented summary columns and one level group).
    const std::string check = "/usr/bin/python3 -c \"import h5py, sys; f = h5py.File(sys.argv[1], 'r'); "
                              "s = f['/summary'][...]; assert len(s) == 3; "
                              "assert all(s['vertices'][1:] > s['vertices'][:-1]); "
                              "assert f['/level_2/cones_final'].attrs['count'] == len(f['/level_2/cones_final']); "
                              "assert f.attrs['format'] == 'madcones-study'\" " +
                              prefix + ".h5";
    CHECK(std::system(check.c_str()) == 0);
    fs::remove_all(dir);
}

TEST_CASE("an input mesh refined by midpoint subdivision, without pictures", "[app][study]") {
    const fs::path dir = fresh_dir("madcones_study_mesh");
    // A small closed mesh: an octahedron written by hand.
    const fs::path mesh = dir / "octa.off";
    {
        std::ofstream m(mesh);
        m << "OFF\n6 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
             "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";
    }
    const fs::path out = dir / "out";
    fs::create_directories(out);
    const Run r = run("levels --mesh " + mesh.string() + " --refinements 2 --no-pictures -q --output " + (out / "s").string());
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(r.err.empty());
    CHECK(fs::exists(out / "s.h5"));
    CHECK(!fs::exists(out / "s.energy.png"));
    // 6 → 18 → 66 vertices.
    CHECK(r.out.find("      66 ") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("bad study options and inputs: one line, non-zero exit, nothing written", "[app][study]") {
    const fs::path dir = fresh_dir("madcones_study_bad");
    const std::string out = " --output " + (dir / "s").string();
    const std::string cap = "levels --geometry sphere-cap";
    expect_refusal(cap + " --sizes 0.2,0.1 --lambda 0" + out, "--lambda", dir, 2);
    expect_refusal(cap + " --sizes 0.2,0.1 --variant spherical" + out, "--variant", dir, 2);
    expect_refusal(cap + " --sizes 0.2,0.1 --backend magma" + out, "--backend", dir, 2);
    expect_refusal(cap + " --sizes 0.1,0.2" + out, "strictly decreasing", dir, 2);
    expect_refusal(cap + " --sizes 0.2,-0.1" + out, "--sizes", dir, 2);
    expect_refusal(cap + " --sizes 0.2" + out, "at least two sizes", dir, 2);
    expect_refusal(cap + out, "--sizes", dir, 2);
    expect_refusal("levels --geometry klein" + out, "--geometry", dir, 2);
    expect_refusal("levels --sizes 0.2,0.1" + out, "exactly one of --geometry and --mesh", dir, 2);
    expect_refusal("levels --mesh x.off --geometry torus --sizes 0.2,0.1" + out, "exactly one", dir, 2);
    expect_refusal("levels --mesh x.off" + out, "--refinements", dir, 2);
    expect_refusal("frobnicate" + out, "frobnicate", dir, 2);
    // Problems found after parsing: a closed variant on a disc, an unreadable mesh.
    expect_refusal(cap + " --sizes 0.5,0.4 --variant closed" + out, "variant closed needs a closed surface", dir, 1);
    expect_refusal("levels --mesh /nonexistent/m.off --refinements 1" + out, "/nonexistent/m.off", dir, 1);
    // An output path below a plain file: refused before any work.
    { std::ofstream(dir / "plain") << "x"; }
    const Run r = run(cap + " --sizes 0.5,0.4 --output " + (dir / "plain" / "s").string());
    CHECK(r.status == 1);
    CHECK(r.err.find("plain: not a directory") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("help of the app and of each mode", "[app][study]") {
    const Run top = run("--help");
    CHECK(top.status == 0);
    CHECK(top.out.find("levels") != std::string::npos);
    CHECK(top.out.find("lambda") != std::string::npos);
    const Run sweep = run("lambda --help");
    CHECK(sweep.status == 0);
    for (const char* s : {"--lambdas", "--geometry", "--size", "--mesh", "--variant", "--output", "Examples"})
        CHECK(sweep.out.find(s) != std::string::npos);
    CHECK(sweep.out.find("--lambda ") == std::string::npos);
    const Run r = run("levels --help");
    CHECK(r.status == 0);
    for (const char* s : {"--geometry", "--mesh", "--sizes", "--refinements", "--lambda", "--variant", "--steps",
                          "--backend", "--multires", "--output", "--no-pictures", "Examples"})
        CHECK(r.out.find(s) != std::string::npos);
}

TEST_CASE("a small lambda sweep writes its file and plot, with fewer cones for larger lambda", "[app][study]") {
    const fs::path dir = fresh_dir("madcones_study_lambda");
    const std::string prefix = (dir / "sweep").string();
    const Run r = run("lambda --geometry sphere-cap --size 0.3 --lambdas 0.01,0.1,1 --variant dirichlet --output " + prefix);
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(fs::exists(prefix + ".h5"));
    CHECK(fs::exists(prefix + ".cones.png"));
    // Raw cone counts do not grow with λ, and the largest λ leaves none (the cap flattens with
    // its boundary alone); read back with h5py.
    const std::string check = "/usr/bin/python3 -c \"import h5py, sys; f = h5py.File(sys.argv[1], 'r'); "
                              "s = f['/summary'][...]; assert f.attrs['mode'] == 'lambda'; "
                              "assert list(s['lambda']) == [0.01, 0.1, 1.0]; "
                              "c = s['cones_raw']; assert c[0] >= c[1] >= c[2] and c[0] > c[2], c; "
                              "assert c[2] == 0 and len(f['/lambda_2/cones_final']) == 0\" " +
                              prefix + ".h5";
    CHECK(std::system(check.c_str()) == 0);
    const fs::path bad = dir / "bad";
    fs::create_directories(bad);
    const std::string out = " --output " + (bad / "s").string();
    expect_refusal("lambda --geometry sphere-cap --size 0.3 --lambdas 0.1,0.05" + out, "strictly increasing", bad, 2);
    expect_refusal("lambda --geometry sphere-cap --lambdas 0.1" + out, "--size", bad, 2);
    expect_refusal("lambda --mesh x.off --size 0.3 --lambdas 0.1" + out, "--size needs --geometry", bad, 2);
    expect_refusal("lambda --geometry torus --size 0.3" + out, "--lambdas", bad, 2);
    expect_refusal("lambda --geometry torus --size 0.3 --lambdas 0.1 --lambda 0.2" + out, "--lambda", bad, 2);
    fs::remove_all(dir);
}

TEST_CASE("the regularizers mode (Fig. 8) writes its file and picture, the measure norm sparser than L1", "[app][study][fig8]") {
    const fs::path dir = fresh_dir("madcones_study_fig8");
    const std::string prefix = (dir / "cube").string();
    const Run r = run("regularizers --geometry cube --sizes 0.3,0.2 --output " + prefix);
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(fs::exists(prefix + ".h5"));
    CHECK(fs::exists(prefix + ".regularizers.png"));
    for (const char* s : {"tessellation 0", "tessellation 1", "measure_norm", "l1_function", "solving"})
        CHECK(r.err.find(s) != std::string::npos);
    for (const char* s : {"support", "clusters", "top8", "radius/h", "max_d/h", "wrote"}) CHECK(r.out.find(s) != std::string::npos);
    // The documented layout, read back with h5py: 8 isolated corner cones on both meshes, the
    // L¹ function on several times as many vertices (measured 7×).
    const std::string check = "/usr/bin/python3 -c \"import h5py, sys, numpy as np; f = h5py.File(sys.argv[1], 'r'); "
                              "assert f.attrs['mode'] == 'regularizers' and f.attrs['tessellations'] == 2; "
                              "s = f['/summary'][...]; assert len(s) == 4; "
                              "m = s[s['regularizer'] == 0]; l = s[s['regularizer'] == 1]; "
                              "assert list(m['support']) == [8, 8], m['support']; "
                              "assert all(l['support'] >= 4 * m['support']), l['support']; "
                              "assert m['max_match_distance_over_h'][1] < 0.5; "
                              "g = f['/tessellation_1/measure_norm']; assert g.attrs['support'] == len(g['cones_raw']); "
                              "assert len(g['raw_matching']) == 8; assert len(g['top_fraction']) == 8; "
                              "assert g['mesh/positions'].shape[1] == 3\" " +
                              prefix + ".h5";
    CHECK(std::system(check.c_str()) == 0);
    const fs::path bad = dir / "bad";
    fs::create_directories(bad);
    const std::string out = " --output " + (bad / "s").string();
    expect_refusal("regularizers --geometry cube --sizes 0.3" + out, "two sizes", bad, 2);
    expect_refusal("regularizers --geometry cube --sizes 0.2,0.3" + out, "two sizes", bad, 2);
    expect_refusal("regularizers --geometry cube" + out, "--sizes", bad, 2);
    expect_refusal("regularizers --sizes 0.3,0.2" + out, "exactly one of --geometry and --mesh", bad, 2);
    expect_refusal("regularizers --geometry sphere-cap --sizes 0.5,0.4" + out, "closed", bad, 1);
    fs::remove_all(dir);
}
