// The madcones command line as users meet it: outputs, JSON, and refusal of bad options
// with one clear line, a non-zero exit and no files left behind.
#include <array>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "../run_command.hpp"
#include "io/hdf5_file.hpp"
#include "json_number.hpp"

namespace fs = std::filesystem;

namespace {

using Run = madcones::test::CommandRun;
Run run(const std::string& args) { return madcones::test::run_command(MADCONES_APP, args); }

std::string mesh(const char* name) { return std::string(MADCONES_CGAL_MESHES) + "/" + name; }

fs::path fresh_dir(const std::string& name) { return madcones::test::fresh_directory(name); }

bool empty_dir(const fs::path& d) { return fs::is_empty(d); }

void expect_refusal(const std::string& args, const std::string& message, const fs::path& dir) {
    INFO("madcones " << args);
    const Run r = run(args);
    INFO(r.err);
    CHECK(r.status != 0);
    // Exactly one error line, the last one (announced repairs may precede it as warnings).
    const auto start = r.err.rfind('\n', r.err.size() - 2);
    const std::string last = r.err.substr(start == std::string::npos ? 0 : start + 1);
    CHECK(last.rfind("madcones: error: ", 0) == 0);
    CHECK(last.find(message) != std::string::npos);
    size_t errors = 0;
    for (size_t p = r.err.find("madcones: error:"); p != std::string::npos; p = r.err.find("madcones: error:", p + 1)) ++errors;
    CHECK(errors == 1);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') <= 2);
    CHECK(empty_dir(dir));
}

}  // namespace

TEST_CASE("main job writes every result file and a JSON summary", "[app]") {
    const fs::path dir = fresh_dir("madcones_cli_ok");
    const std::string prefix = (dir / "lion").string();
    const Run r = run(mesh("lion-head.off") + " --output " + prefix + " --json -q");
    INFO(r.err);
    REQUIRE(r.status == 0);
    for (const char* ext : {".h5", ".xdmf", ".msh", ".cones.txt", ".uv.obj", ".mesh.png", ".convergence.png", ".uv.png",
                            ".checker.png"})
        CHECK(fs::exists(prefix + ext));
    // No temporaries left beside the results.
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
    CHECK(files == 9);
    // Last line of stdout is one JSON object with the documented keys.
    const auto& last = r.out;  // with --json, stdout is the JSON document alone
    for (const char* key : {"vertices", "faces", "variant", "lambda", "objective", "energy", "abs_angle_sum_over_pi", "cones",
                            "duality_gap", "kkt_residual", "linear_solves", "inexact_gammas", "seconds", "cones_final", "energy_final",
                            "abs_angle_sum_final_over_pi", "uv_valid", "uv_flipped", "uv_log_area_rms", "uv_log_area_std",
                            "uv_log_area_max", "uv_qc_mean", "uv_qc_max", "uv_seam_edges", "uv_seconds"})
        CHECK(last.find(std::string("\"") + key + "\":") != std::string::npos);
    CHECK(last.find("\"variant\": \"dirichlet\"") != std::string::npos);
    CHECK(last.find("\"uv_valid\": true") != std::string::npos);  // lion-head's default cones flatten without a flip
    // h5py reads every documented dataset; the XDMF names existing datasets with the right shapes.
    const std::string check = "/usr/bin/python3 " MADCONES_TESTS_DIR "/check_results.py " + prefix + ".h5 " + prefix + ".xdmf";
    CHECK(std::system(check.c_str()) == 0);
    // The inspector reads it back.
    const std::string inspect = std::string(MADCONES_INSPECT) + " " + prefix + ".h5 > /dev/null";
    CHECK(std::system(inspect.c_str()) == 0);
    // Cone file: base stated, one "vertex angle" per line.
    std::ifstream cones(prefix + ".cones.txt");
    std::string text((std::istreambuf_iterator<char>(cones)), {});
    CHECK(text.find("# index base 0") != std::string::npos);
    CHECK(text.find("lion-head.off") != std::string::npos);
}

TEST_CASE("one-based output shifts the cone file's indices by one", "[app]") {
    const fs::path dir = fresh_dir("madcones_cli_base");
    for (const char* base : {"0", "1"}) {
        const std::string prefix = (dir / (std::string("cow") + base)).string();
        const Run r = run(mesh("cow.off") + " -q --no-pictures --output " + prefix + (base[0] == '1' ? " --one-based" : ""));
        REQUIRE(r.status == 0);
    }
    auto first_cone = [](const std::string& path) {
        std::ifstream in(path);
        std::string line;
        while (std::getline(in, line))
            if (!line.empty() && line[0] != '#') return std::stoi(line);
        return -1;
    };
    CHECK(first_cone((dir / "cow1.cones.txt").string()) == first_cone((dir / "cow0.cones.txt").string()) + 1);
}

TEST_CASE("multiresolution with the active-point solver: the same optimum, and a warning that it only adds time", "[app]") {
    const Run plain = run(mesh("cow.off") + " -q --json --solver pdap");
    const Run multires = run(mesh("cow.off") + " -q --json --solver pdap --multires");
    REQUIRE(plain.status == 0);
    REQUIRE(multires.status == 0);
    CHECK(multires.err.find("warning: --multires only adds time with --solver pdap") != std::string::npos);
    CHECK(plain.err.find("--multires only adds time") == std::string::npos);
    CHECK(madcones::test::json_number(multires.out, "objective") == Approx(madcones::test::json_number(plain.out, "objective")).epsilon(1e-12));
}

TEST_CASE("the no-distortion mask is solved with the unreduced backend, chosen automatically", "[app]") {
    const fs::path dir = fresh_dir("madcones_cli_mask");
    const fs::path mask = dir / "nodist.txt";
    {
        // lion-head's first 2000 vertices, boundary or not: fine for the Dirichlet variant.
        std::ofstream m(mask);
        for (int i = 0; i < 8356; ++i) m << (i < 2000 ? "1" : "0") << "\n";
    }
    const Run r = run(mesh("lion-head.off") + " --no-distortion-mask " + mask.string() + " --json -q");
    INFO(r.err);
    REQUIRE(r.status == 0);
    const auto& last = r.out;  // with --json, stdout is the JSON document alone
    CHECK(last.find("\"backend\": \"eigen\"") != std::string::npos);
    // An explicit reduced backend is refused with the reason.
    const fs::path out = dir / "out";
    fs::create_directories(out);
    const std::string o = " --output " + (out / "r").string();
    expect_refusal(mesh("lion-head.off") + " --no-distortion-mask " + mask.string() + " --backend cholmod" + o,
                   "--backend eigen", out);
    fs::remove(mask);
}

TEST_CASE("bad options and inputs: one line, non-zero exit, nothing written", "[app]") {
    const fs::path dir = fresh_dir("madcones_cli_bad");
    const std::string out = " --output " + (dir / "r").string();
    const std::string cow = mesh("cow.off");
    expect_refusal(cow + " --lambda 0" + out, "--lambda", dir);
    expect_refusal(cow + " --lambda -1" + out, "--lambda", dir);
    expect_refusal(cow + " --lambda nan" + out, "--lambda", dir);
    expect_refusal(cow + " --lambda inf" + out, "--lambda", dir);
    expect_refusal(cow + " --variant spherical" + out, "--variant", dir);
    expect_refusal(cow + " --backend magma" + out, "--backend", dir);
    expect_refusal(cow + " --steps -2" + out, "--steps", dir);
    expect_refusal(cow + " --angle-bounds 0.5,1" + out, "--angle-bounds", dir);
    expect_refusal(cow + " --variant dirichlet" + out, "variant dirichlet treats the boundary, but the mesh has 0 boundary loops (χ = 2, genus 0)", dir);
    expect_refusal(mesh("lion-head.off") + " --variant closed" + out,
                   "lion-head.off: variant closed needs a closed surface, but the mesh has 1 boundary loop", dir);
    expect_refusal(cow + " --variant polygonal" + out, "cow.off: variant polygonal treats the boundary, but the mesh has 0 boundary loops", dir);
    // Gauss–Bonnet rules out --cones 0 on a closed surface with χ ≠ 0: refused before solving, exit 2.
    expect_refusal(cow + " --cones 0" + out, "--cones 0: on a closed surface the cone angles must total 2πχ = 4π", dir);
    CHECK(run(cow + " --cones 0 -q").status == 2);
    expect_refusal(cow + " --free-cones 99999" + out, "out of range", dir);
    expect_refusal(cow + " --positive-cones --free-cones 1 --angle-bounds -1,1" + out, "", dir);
    // Weight and mask files: unreadable, wrong length, not numbers, not 0/1.
    const fs::path weights = fs::temp_directory_path() / "madcones_cli_weights.txt";
    { std::ofstream(weights) << "1 2 3\n"; }
    expect_refusal(cow + " --cone-weight " + weights.string() + out, "has 3 values but the mesh has 2904 vertices", dir);
    expect_refusal(cow + " --cone-weight /nonexistent/w.txt" + out, "cannot open", dir);
    { std::ofstream(weights) << std::string(2904 * 2, ' ') << "x\n"; }
    expect_refusal(cow + " --distortion-weight " + weights.string() + out, "has 1 values", dir);
    {
        std::ofstream w(weights);
        for (int i = 0; i < 2904; ++i) w << (i == 7 ? "2" : "0") << "\n";
    }
    expect_refusal(cow + " --no-cone-mask " + weights.string() + out, "is not 0 or 1", dir);
    // Mesh problems name the file.
    expect_refusal("/nonexistent/mesh.off" + out, "/nonexistent/mesh.off", dir);
    // Several components are each solved (components.md); asking for none of them is an error.
    expect_refusal(mesh("knot2.off") + " --min-component-faces 10000" + out,
                   "knot2.off: no connected component has at least 10000 triangles", dir);
    // Meshes with no interior vertex (a single triangle, a quad, …) have no Dirichlet problem.
    for (const char* flat : {"triangle.off", "quad.off", "in.off", "triangular_hole.off", "mesh_with_colors.off"})
        expect_refusal(mesh(flat) + out, std::string(flat) + ": every vertex lies on the boundary", dir);
    CHECK(run(mesh("triangle.off") + " -q --variant neumann").status == 0);
    // Output paths are checked before any work: a directory instead of a prefix is a usage
    // error (exit 2), a path below a plain file cannot be created (exit 1).
    expect_refusal(cow + " --output " + dir.string() + "/", "expected a file name prefix", dir);
    CHECK(run(cow + " -q --output " + dir.string()).status == 2);
    const fs::path plain = fs::temp_directory_path() / ("madcones_cli_plain_" + std::to_string(::getpid()));
    { std::ofstream(plain) << "x"; }
    const Run r = run(cow + " --output " + (plain / "r").string());
    CHECK(r.status == 1);
    CHECK(r.err.find(plain.string() + ": not a directory") != std::string::npos);
    fs::remove(plain);
    // Infeasible constraints are explained.
    expect_refusal(mesh("elephant.off") + " --positive-cones" + out, "infeasible: Gauss–Bonnet", dir);
    fs::remove(weights);
}

TEST_CASE("meshes with inconsistently oriented faces are re-oriented and solved", "[app]") {
    // libcgal-demo ships shuffled copies of closed meshes and a CAD model (boeing.off) whose
    // faces disagree in orientation; all are orientable.
    for (const char* name : {"cube-shuffled.off", "tet-shuffled.off", "oblong-shuffled.off", "blobby-shuffled.off", "boeing.off"}) {
        INFO(name);
        const Run r = run(mesh(name) + " --json -q");
        INFO(r.err);
        REQUIRE(r.status == 0);
        CHECK(r.err.find(std::string(name) + ": re-oriented ") != std::string::npos);
        CHECK(r.out.find("\"converged\": true") != std::string::npos);
    }
    // The cube's optimum is unaffected by the shuffling: a cone of π/2 at each corner, energy 0.
    const Run cube = run(mesh("cube-shuffled.off") + " --json -q");
    CHECK(cube.out.find("\"cones_final\": 8") != std::string::npos);
}

TEST_CASE("an output prefix in directories that do not exist yet creates them, like mkdir -p", "[app]") {
    const fs::path dir = fresh_dir("madcones_cli_mkdir");
    const std::string prefix = (dir / "out" / "deeper" / "lion").string();
    const Run r = run(mesh("lion-head.off") + " -q --no-pictures --output " + prefix);
    INFO(r.err);
    REQUIRE(r.status == 0);
    for (const char* ext : {".h5", ".xdmf", ".msh", ".cones.txt"}) CHECK(fs::exists(prefix + ext));
}

TEST_CASE("without the Gmsh views (--no-msh) the other results files are written, with the same HDF5 fields", "[app]") {
    const fs::path dir = fresh_dir("madcones_cli_no_msh");
    const std::string with = (dir / "with").string(), without = (dir / "without").string();
    const Run a = run(mesh("lion-head.off") + " -q --no-pictures --no-flatten --output " + with);
    const Run b = run(mesh("lion-head.off") + " -q --no-pictures --no-flatten --no-msh --json --output " + without);
    INFO(a.err << b.err);
    REQUIRE(a.status == 0);
    REQUIRE(b.status == 0);
    CHECK(fs::exists(with + ".msh"));
    CHECK_FALSE(fs::exists(without + ".msh"));
    for (const char* ext : {".h5", ".xdmf", ".cones.txt"}) CHECK(fs::exists(without + ext));
    CHECK(b.out.find(".msh") == std::string::npos);  // not among the JSON's files either
    const auto f = madcones::io::Hdf5File::open_read(with + ".h5"), g = madcones::io::Hdf5File::open_read(without + ".h5");
    for (const std::string& field : f.list("/fields")) CHECK(f.read_vector("/fields/" + field) == g.read_vector("/fields/" + field));
    CHECK(g.read_int_attribute("/parameters", "msh") == 0);
}

TEST_CASE("help lists the options, examples and exit codes", "[app]") {
    const Run r = run("--help");
    CHECK(r.status == 0);
    for (const char* s : {"--lambda", "--variant", "--steps", "--backend", "--output", "--json", "--quiet", "--version", "Examples",
                          "Exit status: 0 success", "3 the solver did not converge", "130/143 interrupted"})
        CHECK(r.out.find(s) != std::string::npos);
}

TEST_CASE("every app answers --version with madcones' version, the git commit and its libraries", "[app]") {
    const fs::path bin = fs::path(MADCONES_APP).parent_path();
    for (const char* app : {"madcones", "madcones-inspect", "madcones-study", "madcones-render", "madcones-study-plot"}) {
        INFO(app);
        const Run r = madcones::test::run_command((bin / app).string(), "--version");
        CHECK(r.status == 0);
        CHECK(r.out.rfind(std::string(app) + " 0.", 0) == 0);
        CHECK(r.out.find("(git ") != std::string::npos);
        const bool python = std::string(app) == "madcones-render" || std::string(app) == "madcones-study-plot";
        CHECK(r.out.find(python ? "matplotlib " : "PETSc 3.") != std::string::npos);
        if (!python) CHECK(r.out.find("OpenMesh 9.") != std::string::npos);
    }
}
