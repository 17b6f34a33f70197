// An end-to-end level study on three small sphere-cap meshes: the study file holds what an
// independent solve of the same meshes gives, the summary agrees with the levels, and a write
// that fails leaves no file.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "control/backend_factory.hpp"
#include "fem/topology.hpp"
#include "io/hdf5_file.hpp"
#include "problems/cones/cone_solver.hpp"
#include "problems/cones/variant_factory.hpp"
#include "problems/study/level_study.hpp"
#include "problems/study/study_file.hpp"

using namespace madcones;
using namespace madcones::problems::study;
namespace fs = std::filesystem;

namespace {

const LevelStudy& small_study(const std::vector<StudyLevel>** levels_out = nullptr) {
    static const std::vector<StudyLevel> levels = gmsh_levels(study_geometry("sphere-cap"), {0.4, 0.28, 0.2});
    static const LevelStudy study = [] {
        StudySolverOptions o;
        o.variant = "dirichlet";
        return run_level_study(levels, o);
    }();
    if (levels_out) *levels_out = &levels;
    return study;
}

StudyProvenance provenance() {
    return {"0.test", "abc", "madcones-study levels --test", "2000-01-01T00:00:00Z", "gmsh", "sphere-cap", "cap", "none"};
}

}  // namespace

TEST_CASE("a level study records each level as an independent solve_cones would", "[study]") {
    const std::vector<StudyLevel>* levels = nullptr;
    const LevelStudy& s = small_study(&levels);
    REQUIRE(s.levels.size() == 3);
    CHECK(s.summary.all_converged);
    for (size_t k = 0; k < 3; ++k) {
        INFO("level " << k);
        const SolveRecord& r = s.levels[k];
        // The same solve, done here directly.
        fem::SurfaceMesh unit = (*levels)[k].mesh;
        fem::normalize_to_unit_area(unit);
        const fem::Topology top(unit.triangles, unit.num_vertices());
        const fem::MeshGeometry geo(unit, top);
        problems::ConeSettings settings;
        const auto problem = problems::make_cone_problem("dirichlet", geo, settings);
        auto backend = control::make_backend("lowrank");
        const problems::ConeResult direct = problems::solve_cones(*problem, *backend);
        CHECK(r.objective == Approx(direct.objective()).epsilon(1e-12));
        CHECK(r.energy_raw == Approx(direct.raw.energy).epsilon(1e-12));
        CHECK(r.energy_final == Approx(direct.final_configuration().energy).epsilon(1e-10));
        CHECK(r.linear_solves == direct.solve.linear_solves);
        CHECK(r.solver == "ssn");
        CHECK(r.outer_iterations == direct.solve.outer_iterations);
        CHECK(r.factorizations == direct.solve.factorizations);
        CHECK(r.rhs_solves == direct.solve.rhs_solves);
        CHECK(r.raw_cones.size() == direct.raw.cones.size());
        CHECK(r.final_cones.size() == direct.final_configuration().cones.size());
        CHECK(r.unit_mesh.num_vertices() == unit.num_vertices());
        CHECK(r.variant == "dirichlet");
        CHECK(r.backend == "lowrank");
        // Per-γ steps add up to the linear solves of the convex solve.
        int steps = 0;
        for (const auto& g : r.per_gamma) steps += g.newton_steps;
        CHECK(steps == r.linear_solves);
        CHECK(r.stage2_iterations >= 1);
        CHECK(std::abs(r.duality_gap) <= 1e-9 * std::abs(r.objective));
        if (k > 0) {
            CHECK(r.h_mean < s.levels[k - 1].h_mean);
            CHECK(r.matches.size() == r.final_cones.size());
        }
    }
}

TEST_CASE("the study file holds the levels and the summary", "[study]") {
    const LevelStudy& s = small_study();
    const fs::path dir = fs::temp_directory_path() / ("madcones_study_file_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path path = dir / "study.h5";
    StudySolverOptions o;
    o.variant = "dirichlet";
    write_level_study(path, s, o, provenance());
    {
        const auto f = io::Hdf5File::open_read(path);
        CHECK(f.read_string_attribute("/", "format") == "madcones-study");
        CHECK(f.read_int_attribute("/", "format_version") == 2);
        CHECK(f.read_string_attribute("/", "mode") == "levels");
        CHECK(f.read_string_attribute("/", "variant") == "dirichlet");
        CHECK(f.read_int_attribute("/", "levels") == 3);
        const auto objective = f.read_table_column("/summary", "objective");
        const auto diff = f.read_table_column("/summary", "objective_difference");
        const auto vertices = f.read_table_column_int("/summary", "vertices");
        REQUIRE(objective.size() == 3);
        CHECK(diff[0] == Approx(std::abs(objective[0] - objective[1])));
        CHECK(std::isnan(diff[2]));
        for (int k = 0; k < 3; ++k) {
            const std::string g = "/level_" + std::to_string(k);
            const SolveRecord& r = s.levels[k];
            CHECK(objective[k] == r.objective);
            CHECK(f.read_double_attribute(g, "objective") == r.objective);
            CHECK(f.read_int_attribute(g, "vertices") == r.unit_mesh.num_vertices());
            CHECK(vertices[k] == r.unit_mesh.num_vertices());
            CHECK(f.read_int_attribute(g, "stage2_iterations") == r.stage2_iterations);
            CHECK(f.read_int_attribute(g, "outer_iterations") == r.outer_iterations);
            CHECK(f.read_int_attribute(g, "rhs_solves") == r.rhs_solves);
            CHECK(f.read_table_column_int("/summary", "outer_iterations")[k] == r.outer_iterations);
            CHECK(f.read_matrix(g + "/mesh/positions").rows() == r.unit_mesh.num_vertices());
            CHECK(f.read_matrix_int(g + "/mesh/triangles").rows() == r.unit_mesh.num_triangles());
            const auto steps = f.read_table_column_int(g + "/newton_per_gamma", "newton_steps");
            int total = 0;
            for (int n : steps) total += n;
            CHECK(total == r.linear_solves);
            const auto matched = f.read_table_column_int(g + "/cones_final", "matched");
            REQUIRE(matched.size() == r.final_cones.size());
            const int previous = k ? static_cast<int>(s.levels[k - 1].final_cones.size()) : 0;
            for (int m : matched) CHECK((k == 0 ? m == -1 : (m >= 0 && m < previous)));
            // Cone positions are the unit-area mesh's vertex positions.
            const auto x = f.read_table_column(g + "/cones_final", "x");
            const auto v = f.read_table_column_int(g + "/cones_final", "vertex");
            for (size_t i = 0; i < v.size(); ++i) CHECK(x[i] == r.unit_mesh.positions(v[i], 0));
        }
        CHECK(f.read_double_attribute("/summary", "linear_solves_spread") == s.summary.linear_solves_spread);
        CHECK(f.read_double_attribute("/summary", "outer_iterations_spread") == s.summary.outer_iterations_spread);
        CHECK(f.has_attribute("/summary", "energy_rate"));
    }
    // A directory that does not exist: the write fails and leaves nothing anywhere.
    CHECK_THROWS(write_level_study(dir / "missing" / "study.h5", s, o, provenance()));
    int files = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir)) files += e.is_regular_file();
    CHECK(files == 1);
    fs::remove_all(dir);
}
