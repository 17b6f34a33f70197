// madcones-flatten: the conformal flattening of a mesh with a given cone list (madcones'
// .cones.txt or any "vertex angle" list), by the same code as madcones' own PREFIX.uv.obj,
// so that cone sets from different tools can be compared by the flattenings they give
// (doc/flattening.md). Thin front end: read, pose ũ, lay out, report, write.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <numbers>

#include "apps/common/cli_util.hpp"
#include "apps/common/flattening_report.hpp"
#include "apps/common/interrupts.hpp"
#include "apps/common/mpi_rank.hpp"
#include "apps/common/json_writer.hpp"
#include "apps/common/uv_pictures.hpp"
#include "apps/common/version_text.hpp"
#include "fem/geometry.hpp"
#include "fem/topology.hpp"
#include "io/output_set.hpp"
#include "io/read_mesh.hpp"
#include "io/vertex_numbering.hpp"
#include "io/write_uv_obj.hpp"
#include "madcones/version.hpp"
#include "problems/cones/cone_file.hpp"
#include "problems/flattening/scale_factor.hpp"

using namespace madcones;
using madcones::app::plural;

namespace {

// Angle defects at most this large (a cone file's zeros, or entries for one vertex that cancel)
// are not cones.
constexpr double kZeroAngle = 1e-12;

struct Options {
    std::string mesh, cones, output;
    bool one_based = false, json = false, quiet = false, pictures = true;
    bool writes_files = true;  // false on MPI ranks other than 0 (apps/common/mpi_rank.hpp)
};

int run(const Options& o, const std::string& command_line) {
    io::MeshReadReport report;
    fem::SurfaceMesh mesh = io::read_mesh(o.mesh, &report);  // one connected surface, or an error naming the file
    for (const auto& w : report.warnings) std::cerr << "madcones-flatten: warning: " << w << "\n";
    const io::VertexNumbering numbering(report, 0);
    const int base = o.one_based ? 1 : 0;

    // The cones in the solved mesh's numbering; a vertex listed twice gets the sum.
    std::map<int, double> by_vertex;
    for (const auto& c : problems::read_cone_file(o.cones, base))
        by_vertex[numbering.from_file(c.vertex, o.cones + ": cone vertex")] += c.angle;
    std::vector<problems::Cone> cones;
    int zero = 0;
    for (const auto& [v, a] : by_vertex) {
        if (std::abs(a) <= kZeroAngle) {  // no cone (or entries that cancel): it would only add a seam
            ++zero;
            continue;
        }
        cones.push_back({v, a});
        if (!problems::has_cone_angle(a))
            std::fprintf(stderr,
                         "madcones-flatten: warning: %s: the cone at vertex %d has angle defect %.5gπ ≥ 2π (cone angle ≤ 0), which "
                         "no flattening realises\n",
                         o.cones.c_str(), numbering.to_file(v) + base, a / std::numbers::pi);
    }
    if (zero)
        std::fprintf(stderr, "madcones-flatten: warning: %s: %d vertices with a total angle defect of 0 are not cones (left out)\n",
                     o.cones.c_str(), zero);

    fem::SurfaceMesh unit = mesh;
    fem::normalize_to_unit_area(unit);
    const fem::Topology topology(unit.triangles, unit.num_vertices());
    const fem::MeshGeometry geometry(unit, topology);
    if (!topology.is_closed())  // checked here to name the vertex as the cone file does
        for (const auto& c : cones)
            if (topology.is_boundary_vertex(c.vertex))
                throw std::invalid_argument(o.cones + ": cone at boundary vertex " + std::to_string(numbering.to_file(c.vertex) + base) +
                                            ": with an isometric boundary (u = 0 there) cones must be interior vertices");
    fem::Vector log_scale;
    try {
        log_scale = problems::scale_factor_for_cones(geometry, cones);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(o.cones + ": " + e.what());
    }
    std::optional<problems::Flattening> flattening;
    try {
        flattening = problems::flatten_with_cones(geometry, log_scale, cones);
    } catch (const std::invalid_argument& e) {  // no cut makes a disc: no layout at all
        throw std::invalid_argument(o.mesh + ": no flattening with the cones of " + o.cones + ": " + e.what());
    }
    const std::string no_error;
    const app::FlatteningOutcome outcome{flattening, no_error};
    if (!o.quiet) app::warn_invalid_flattening(outcome, "madcones-flatten", o.mesh);

    std::vector<std::filesystem::path> files;
    if (!o.output.empty() && o.writes_files) {
        const app::InterruptWatch interrupts;  // from here a Ctrl-C removes the staged files
        io::OutputSet out;
        const auto seams = flattening->layout.cut.seams(topology);
        const auto obj = out.stage(o.output + ".uv.obj");
        io::write_uv_obj(obj, {mesh, flattening->layout.cut.corner_wedge, flattening->layout.uv, seams,
                               "flattening of " + o.mesh + " with the cones of " + o.cones + ", written by madcones-flatten " +
                                   kVersion + "\nv: the mesh as read (file order); vt: one per UV vertex; f v/vt; l: the seams"});
        app::InterruptWatch::check();
        if (o.pictures) app::render_uv_pictures(out, obj, o.output, "madcones-flatten", o.mesh);
        app::InterruptWatch::check();
        out.commit();
        files = out.committed();
    }

    std::FILE* summary = o.json ? (o.quiet ? nullptr : stderr) : stdout;
    if (summary) {
        double sum = 0, abs_sum = 0;
        for (const auto& c : cones) {
            sum += c.angle;
            abs_sum += std::abs(c.angle);
        }
        std::fprintf(summary, "madcones-flatten: %s with the cones of %s\n", o.mesh.c_str(), o.cones.c_str());
        std::fprintf(summary, "  mesh        %s, %s, χ = %d, genus %d, %s\n", plural(mesh.num_vertices(), "vertex", "vertices").c_str(),
                     plural(mesh.num_triangles(), "triangle").c_str(), topology.euler_characteristic(), topology.genus(),
                     plural(topology.boundary_loops().size(), "boundary loop").c_str());
        std::fprintf(summary, "  cones       %s, angle sum %.5gπ, Σ|angle| %.5gπ; %s\n", plural(cones.size(), "cone").c_str(),
                     sum / std::numbers::pi, abs_sum / std::numbers::pi,
                     topology.is_closed() ? "closed surface: L ũ = φ − Ω" : "isometric boundary: ũ = 0 there");
        app::print_flattening_line(summary, outcome);
        for (const auto& f : files) std::fprintf(summary, "  wrote       %s\n", f.c_str());
    }
    if (o.json) {
        app::JsonObject j;
        j.add("mesh", o.mesh).add("cones_file", o.cones).add("vertices", mesh.num_vertices()).add("faces", mesh.num_triangles());
        j.add("cones", static_cast<int>(cones.size())).add("boundary", topology.is_closed() ? "closed" : "isometric");
        app::add_flattening_keys(j, outcome);
        std::string list = "[";
        for (size_t k = 0; k < files.size(); ++k) list += (k ? ", " : "") + app::JsonObject::quote(files[k].string());
        j.raw("files", list + "]").add("command_line", command_line);
        std::printf("%s\n", j.str().c_str());
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    o.writes_files = app::report_from_rank_zero_only();  // under mpirun: rank 0 reports
    std::string command_line;
    for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
    CLI::App cli{"madcones-flatten: the conformal flattening (UV layout) of a mesh with given cones.\n"
                 "Cuts the mesh open through the cones, lays it out with the log scale factor they imply\n"
                 "(closed surface: L ũ = φ − Ω; with a boundary: ũ = 0 there, an isometric boundary) and\n"
                 "measures the result. Same code as the PREFIX.uv.obj of madcones --output.",
                 "madcones-flatten"};
    cli.footer(
        "Examples:\n"
        "  madcones cow.off --output out/cow                  the cones (and madcones' own flattening)\n"
        "  madcones-flatten cow.off out/cow.cones.txt --output out/cow-again\n"
        "  madcones-flatten cow.off out/cow.cones.txt --json  the uv_* measurements as one JSON document\n"
        "  madcones-flatten MESH OTHER-TOOL-CONES --one-based --output out/mesh\n"
        "The cone file has one 'vertex angle_defect' pair per line ('#' comments); its '# index base N'\n"
        "header, if present, overrides --one-based. Angle defects in radians (cone angle 2π − φ).\n"
        "Exit status: 0 a layout was written or reported (also one that is not valid: uv_valid false);\n"
        "1 error (unreadable mesh or cone file, cones that do not suit the mesh or cannot cut it open);\n"
        "2 invalid options; 130/143 interrupted (no output files left).");
    cli.set_version_flag("--version", app::version_text("madcones-flatten"), "print the version, git commit and library versions");
    cli.add_option("mesh", o.mesh, "mesh file (.obj .off .ply .stl .msh), one connected surface")->required();
    cli.add_option("cones", o.cones, "cone file: 'vertex angle_defect' per line (madcones' PREFIX.cones.txt)")->required();
    cli.add_option("-o,--output", o.output, "write PREFIX.uv.obj (and PREFIX.uv.png, PREFIX.checker.png)");
    cli.add_flag("--one-based", o.one_based, "the cone file's indices count from 1 (unless its header says otherwise)");
    cli.add_flag_callback("--no-pictures", [&o] { o.pictures = false; }, "do not render the PNG pictures");
    cli.add_flag("--json", o.json, "stdout is one JSON document (the summary goes to stderr, or nowhere with --quiet)");
    cli.add_flag("-q,--quiet", o.quiet, "no summary or warnings on stderr");
    try {
        cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return cli.exit(e);  // --help, --version
        std::cerr << "madcones-flatten: error: " << e.what() << " (see madcones-flatten --help)\n";
        return 2;
    }
    try {
        if (!o.output.empty()) io::OutputSet::check_prefix(o.output);
    } catch (const std::invalid_argument& e) {
        std::cerr << "madcones-flatten: error: " << e.what() << " (see madcones-flatten --help)\n";
        return 2;
    }
    try {
        return run(o, command_line);
    } catch (const app::Interrupted& e) {
        std::cerr << "madcones-flatten: " << e.what() << ": no output written\n";
        app::exit_by_signal(e.signal);
    } catch (const std::invalid_argument& e) {
        std::cerr << "madcones-flatten: error: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "madcones-flatten: error: " << e.what() << "\n";
        return 1;
    }
}
