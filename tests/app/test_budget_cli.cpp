// madcones --max-rms-u / --cones as users meet them: the budget in the summary, JSON and
// results file, the trade-off plot, and refusal of invalid or conflicting budget options.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "../run_command.hpp"
#include "json_number.hpp"

namespace fs = std::filesystem;

namespace {

using Run = madcones::test::CommandRun;
Run run(const std::string& args) { return madcones::test::run_command(MADCONES_APP, args); }
std::string mesh(const char* name) { return std::string(MADCONES_CGAL_MESHES) + "/" + name; }

fs::path fresh_dir(const std::string& name) { return madcones::test::fresh_directory(name); }

using madcones::test::json_number;

}  // namespace

TEST_CASE("max-rms-u run: summary, JSON budget fields, /budget group and the trade-off plot", "[app]") {
    const fs::path dir = fresh_dir("madcones_cli_budget");
    const std::string prefix = (dir / "cow").string();
    const Run r = run(mesh("cow.off") + " --max-rms-u 0.3 --output " + prefix + " --json");
    INFO(r.err);
    REQUIRE(r.status == 0);
    // One progress line per candidate on stderr, the winner and its reason in the summary.
    CHECK(r.err.find("  budget  path") != std::string::npos);
    CHECK(r.err.find("  budget      RMS u ≤ 0.3") != std::string::npos);  // the summary: stderr with --json
    CHECK(r.err.find("  winner      ") != std::string::npos);
    const auto& last = r.out;  // with --json, stdout is the JSON document alone
    CHECK(last.find("\"budget_kind\": \"max_rms_u\"") != std::string::npos);
    CHECK(last.find("\"budget_met\": true") != std::string::npos);
    CHECK(json_number(last, "budget_rms_u") <= 0.3);
    CHECK(json_number(last, "budget_final_cones") == json_number(last, "cones_final"));
    CHECK(json_number(last, "rms_u_final") == Approx(json_number(last, "budget_rms_u")).epsilon(1e-12));
    CHECK(last.find("\"budget_path\": [{") != std::string::npos);
    for (const char* ext : {".h5", ".xdmf", ".msh", ".cones.txt", ".mesh.png", ".convergence.png", ".budget.png"})
        CHECK(fs::exists(prefix + ext));
    const std::string check = "/usr/bin/python3 " MADCONES_TESTS_DIR "/check_results.py " + prefix + ".h5 " + prefix + ".xdmf";
    CHECK(std::system(check.c_str()) == 0);
    // The inspector shows the budget, its verdict and winner, and the cluster decisions.
    const Run inspect = madcones::test::run_command(MADCONES_INSPECT, prefix + ".h5 --no-history");
    REQUIRE(inspect.status == 0);
    for (const char* s : {"\nbudget\n", "  kind                         max_rms_u", "  met                          1", "  reason ", "  winner ",
                          "  candidates (", "clusters: "})
        CHECK(inspect.out.find(s) != std::string::npos);
    // The cone file holds the budget's answer.
    std::ifstream cones(prefix + ".cones.txt");
    std::string line;
    int count = 0;
    while (std::getline(cones, line))
        if (!line.empty() && line[0] != '#') ++count;
    CHECK(count == static_cast<int>(json_number(last, "budget_final_cones")));
}

TEST_CASE("cones run: at most N final cones, quiet means no progress lines", "[app]") {
    const Run r = run(mesh("mushroom.off") + " --cones 5 --json -q");
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(r.err.empty());
    const auto& last = r.out;  // with --json, stdout is the JSON document alone
    CHECK(json_number(last, "budget_final_cones") <= 5);
    CHECK(last.find("\"budget_kind\": \"max_cones\"") != std::string::npos);
}

TEST_CASE("cones runs: every final cone keeps a cone angle (defect < 2π)", "[app]") {
    // Thinning 40 raw cones of a genus-3 surface to 8 once left a cone of defect 6.33: the greedy
    // (exact model and engine alike) now refuses removals that push a cone to 2π. On cow, a
    // reweighted round's optimum itself held a cone of 2.07π, and won --cones 16: such
    // configurations no longer count as meeting a budget.
    for (const char* args : {"elephant.off --cones 8", "elephant.off --cones 8 --budget-weakest", "cow.off --cones 16"}) {
        INFO(args);
        const Run r = run(std::string(MADCONES_CGAL_MESHES) + "/" + args + " --json -q");
        INFO(r.err);
        REQUIRE(r.status == 0);
        CHECK(json_number(r.out, "budget_final_cones") <= std::stoi(std::string(args).substr(std::string(args).find("--cones ") + 8)));
        const auto start = r.out.find("\"final_cones\": [");
        REQUIRE(start != std::string::npos);
        const std::string list = r.out.substr(start, r.out.find(']', start) - start);
        int cones = 0;
        for (size_t p = list.find("\"angle\": "); p != std::string::npos; p = list.find("\"angle\": ", p + 1), ++cones)
            CHECK(std::stod(list.substr(p + 9)) < 2 * 3.141592653589793);
        CHECK(cones == static_cast<int>(json_number(r.out, "budget_final_cones")));
    }
}

TEST_CASE("reweighted rounds appear in the budget path and --budget-no-reweight removes them", "[app]") {
    const Run with = run(mesh("cow.off") + " --max-rms-u 0.3 --json -q");
    const Run without = run(mesh("cow.off") + " --max-rms-u 0.3 --json -q --budget-no-reweight");
    INFO(with.err << without.err);
    REQUIRE(with.status == 0);
    REQUIRE(without.status == 0);
    const auto &lw = with.out, &ln = without.out;
    CHECK(lw.find("\"origin\": \"reweighted\"") != std::string::npos);
    CHECK(ln.find("\"origin\": \"reweighted\"") == std::string::npos);
    // Reweighting only adds greedy starts: never more cones than without it.
    CHECK(json_number(lw, "budget_final_cones") <= json_number(ln, "budget_final_cones"));
}

TEST_CASE("exchange moves show in the greedy's progress and --budget-exchange-passes 0 turns them off", "[app]") {
    const Run with = run(mesh("cow.off") + " --max-rms-u 0.3 --json");
    const Run without = run(mesh("cow.off") + " --max-rms-u 0.3 --json --budget-exchange-passes 0");
    INFO(with.err << without.err);
    REQUIRE(with.status == 0);
    REQUIRE(without.status == 0);
    CHECK(with.err.find("exchange moves") != std::string::npos);
    CHECK(without.err.find("exchange moves") == std::string::npos);
    const auto &lw = with.out, &ln = without.out;
    // Moves are kept only where they lower the energy: never more cones, and at the same count
    // never a higher RMS u.
    const double cw = json_number(lw, "budget_final_cones"), cn = json_number(ln, "budget_final_cones");
    CHECK(cw <= cn);
    if (cw == cn) CHECK(json_number(lw, "budget_rms_u") <= json_number(ln, "budget_rms_u") + 1e-12);
    CHECK(json_number(lw, "budget_rms_u") <= 0.3);
}

TEST_CASE("an unmet budget exits 4 and still writes the closest candidate, flagged as not met", "[app]") {
    // RMS u ≤ 1e-4 needs a cone at almost every vertex: the λ path ends before reaching it.
    const fs::path dir = fresh_dir("madcones_cli_budget_unmet");
    const std::string prefix = (dir / "mushroom").string();
    const Run r = run(mesh("mushroom.off") + " --max-rms-u 1e-4 --output " + prefix + " --json -q --no-pictures");
    INFO(r.err);
    CHECK(r.status == 4);
    const auto& last = r.out;  // with --json, stdout is the JSON document alone
    CHECK(last.find("\"budget_met\": false") != std::string::npos);
    CHECK(last.find("budget NOT met") != std::string::npos);
    CHECK(json_number(last, "budget_rms_u") > 1e-4);
    for (const char* ext : {".h5", ".xdmf", ".msh", ".cones.txt"}) CHECK(fs::exists(prefix + ext));
    const std::string met = "/usr/bin/python3 -c \"import h5py,sys; sys.exit(int(h5py.File('" + prefix +
                            ".h5')['/budget'].attrs['met']))\"";
    CHECK(std::system(met.c_str()) == 0);  // exit status = the attribute: 0 = not met
}

TEST_CASE("invalid or conflicting budget options are refused with one line and exit 2", "[app]") {
    const fs::path dir = fresh_dir("madcones_cli_budget_bad");
    const std::string out = " --output " + (dir / "r").string();
    const std::string cow = mesh("cow.off");
    for (const auto& [args, message] : {std::pair{" --max-rms-u 0", "--max-rms-u"}, std::pair{" --max-rms-u -0.1", "--max-rms-u"},
                                        std::pair{" --max-rms-u nan", "--max-rms-u"}, std::pair{" --cones -1", "--cones"},
                                        std::pair{" --cones 2.5", "--cones"},
                                        std::pair{" --cones 8 --budget-exchange-passes -1", "--budget-exchange-passes"},
                                        std::pair{" --cones 8 --budget-exchange-sites 0", "--budget-exchange-sites"},
                                        std::pair{" --cones 8 --budget-exchange-peaks -1", "--budget-exchange-peaks"},
                                        std::pair{" --max-rms-u 0.2 --cones 8", "excludes"},
                                        std::pair{" --cones 8 --no-reoptimize", "--no-reoptimize"},
                                        std::pair{" --max-rms-u 0.2 --no-cones", "--no-cones"}}) {
        INFO("madcones cow.off" << args);
        const Run r = run(cow + args + out);
        INFO(r.err);
        CHECK(r.status == 2);
        CHECK(r.err.rfind("madcones: error: ", 0) == 0);
        CHECK(r.err.find(message) != std::string::npos);
        CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
        CHECK(fs::is_empty(dir));
    }
}
