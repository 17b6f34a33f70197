// Indices that leave madcones refer to the mesh file, whatever reading repaired, and --json
// output is one JSON document on stdout.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "../run_command.hpp"
#include "plain_off.hpp"

namespace fs = std::filesystem;

namespace {

using Run = madcones::test::CommandRun;
Run run(const std::string& args) { return madcones::test::run_command(MADCONES_APP, args); }
std::string mesh(const char* name) { return std::string(MADCONES_CGAL_MESHES) + "/" + name; }

using Soup = madcones::test::PlainOff;
using madcones::test::read_plain_off;

std::string encode(const Soup& s, const std::string& ext) {
    std::ostringstream o;
    o.precision(17);
    if (ext == ".off") {
        o << "OFF\n" << s.vertices.size() << ' ' << s.faces.size() << " 0\n";
        for (const auto& v : s.vertices) o << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
        for (const auto& f : s.faces) o << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
    } else if (ext == ".obj") {
        for (const auto& v : s.vertices) o << "v " << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
        for (const auto& f : s.faces) o << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
    } else {
        o << "ply\nformat ascii 1.0\nelement vertex " << s.vertices.size()
          << "\nproperty float64 x\nproperty float64 y\nproperty float64 z\nelement face " << s.faces.size()
          << "\nproperty list uchar int vertex_indices\nend_header\n";
        for (const auto& v : s.vertices) o << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
        for (const auto& f : s.faces) o << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
    }
    return o.str();
}

// (vertex, angle) pairs of the JSON document's final_cones.
std::vector<std::pair<int, double>> final_cones(const std::string& json) {
    const auto start = json.find("\"final_cones\": [");
    REQUIRE(start != std::string::npos);
    const std::string list = json.substr(start, json.find(']', start) - start);
    std::vector<std::pair<int, double>> out;
    const std::regex item("\\{\"vertex\": (-?[0-9]+), \"angle\": ([-+0-9.eE]+)\\}");
    for (auto it = std::sregex_iterator(list.begin(), list.end(), item); it != std::sregex_iterator(); ++it)
        out.push_back({std::stoi((*it)[1]), std::stod((*it)[2])});
    return out;
}

// Data lines "vertex angle" of a cone file.
std::vector<int> cone_file_vertices(const fs::path& path) {
    std::ifstream in(path);
    std::vector<int> out;
    for (std::string line; std::getline(in, line);)
        if (!line.empty() && line[0] != '#') out.push_back(std::stoi(line));
    return out;
}

}  // namespace

TEST_CASE("JSON output: stdout is exactly one JSON document listing the final cones and the index base", "[app]") {
    const Run r = run(mesh("cow.off") + " --json -q");
    INFO(r.err);
    REQUIRE(r.status == 0);
    // The whole of stdout parses as JSON (Debian's Python, the same check as `| jq .`).
    const fs::path dir = madcones::test::fresh_directory("madcones_cli_json");
    std::ofstream(dir / "out.json") << r.out;
    const std::string check = "/usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); "
                              "assert d[\"index_base\"] == 0 and len(d[\"final_cones\"]) == d[\"cones_final\"]' " +
                              (dir / "out.json").string();
    CHECK(std::system(check.c_str()) == 0);
    CHECK(r.out.find("madcones: ") == std::string::npos);  // no human summary on stdout
    CHECK(final_cones(r.out).size() == 8);
    // Without --quiet the summary goes to stderr, stdout stays the document.
    const Run loud = run(mesh("cow.off") + " --json");
    REQUIRE(loud.status == 0);
    CHECK(loud.out.find('{') == 0);
    CHECK(loud.err.find("  optimality  ") != std::string::npos);
    CHECK(loud.err.find("  final       8 cones") != std::string::npos);
}

TEST_CASE("cone indices refer to the input file after unreferenced vertices are removed or duplicates merged", "[app]") {
    // bull.off: read without any repair (cow.off has a duplicate that cannot be merged).
    const Soup bull = read_plain_off(mesh("bull.off"));
    const fs::path dir = madcones::test::fresh_directory("madcones_cli_indices");
    const Run plain = run(mesh("bull.off") + " --json -q --no-flatten");  // only the cone indices matter here
    REQUIRE(plain.status == 0);
    REQUIRE(plain.err.empty());
    const auto reference = final_cones(plain.out);
    REQUIRE(reference.size() == 8);

    // One unreferenced vertex at the top of the file: every file index shifts by one.
    Soup extra = bull;
    extra.vertices.insert(extra.vertices.begin(), {9.0, 9.0, 9.0});
    for (auto& f : extra.faces)
        for (int& v : f) ++v;
    // An exact duplicate of a vertex appended and used by one face: it is merged back into
    // the first, whose file index the cones keep.
    Soup duplicate = bull;
    const int copied = bull.faces[0][0];
    duplicate.vertices.push_back(bull.vertices[copied]);
    duplicate.faces[0][0] = static_cast<int>(bull.vertices.size());

    for (const std::string ext : {".off", ".obj", ".ply"}) {
        for (const bool shifted : {true, false}) {
            const std::string name = std::string(shifted ? "extra" : "duplicate") + ext;
            INFO(name);
            std::ofstream(dir / name) << encode(shifted ? extra : duplicate, ext);
            const std::string prefix = (dir / (name + ".out")).string();
            const Run r = run((dir / name).string() + " --json -q --no-pictures --output " + prefix);
            INFO(r.err);
            REQUIRE(r.status == 0);
            CHECK(r.err.find(shifted ? "removed 1 unreferenced vertex" : "merged 1 vertex at the same position") !=
                  std::string::npos);
            const auto cones = final_cones(r.out);
            REQUIRE(cones.size() == reference.size());
            std::vector<int> expected;
            for (size_t k = 0; k < cones.size(); ++k) {
                expected.push_back(reference[k].first + (shifted ? 1 : 0));
                CHECK(cones[k].first == expected.back());
                // PLY coordinates go through OpenMesh's single-precision points: angles agree to 1e-5 only.
                CHECK(cones[k].second == Approx(reference[k].second).epsilon(ext == ".ply" ? 1e-5 : 1e-8));
            }
            CHECK(cone_file_vertices(prefix + ".cones.txt") == expected);
            // The HDF5 file says both: /cones/final/vertex refers to /mesh, file_vertex to the file.
            const std::string h5 = "/usr/bin/python3 -c 'import h5py,sys; f=h5py.File(sys.argv[1]); t=f[\"/cones/final\"][...]; "
                                   "m=f[\"/mesh/file_vertex\"][...]; assert (m[t[\"vertex\"]] == t[\"file_vertex\"]).all(); "
                                   "assert f[\"/mesh\"].attrs[\"renumbered\"] == int(sys.argv[2]); print(\" \".join(map(str, t[\"file_vertex\"])))' " +
                                   prefix + ".h5 " + (shifted ? "1" : "0") + " > " + prefix + ".fv";
            REQUIRE(std::system(h5.c_str()) == 0);
            std::ifstream fv(prefix + ".fv");
            std::vector<int> from_h5;
            for (int v; fv >> v;) from_h5.push_back(v);
            CHECK(from_h5 == expected);
        }
    }
    // --free-cones takes file indices too: file vertex 0 of `extra` was removed on reading.
    const Run removed = run((dir / "extra.off").string() + " -q --free-cones 0");
    CHECK(removed.status == 1);
    CHECK(removed.err.find("--free-cones: vertex 0 is referenced by no triangle of the mesh file") != std::string::npos);
}
