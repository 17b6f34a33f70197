#include "apps/madcones/result_files.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <cstdlib>
#include <ctime>
#include <iostream>

#include "apps/common/interrupts.hpp"
#include "apps/madcones/option_table.hpp"
#include "apps/common/shell.hpp"
#include "apps/common/uv_pictures.hpp"
#include "io/msh_views.hpp"
#include "io/output_set.hpp"
#include "io/write_uv_obj.hpp"
#include "madcones/version.hpp"
#include "problems/cones/component_results_file.hpp"
#include "problems/cones/cone_file.hpp"
#include "problems/cones/results_file.hpp"

namespace madcones::app {

namespace {

// 0-based file positions of the vertices of a mesh numbered by `numbering`.
std::vector<int> file_vertices(const io::VertexNumbering& numbering, int n) {
    std::vector<int> out;
    for (int v = 0; v < n; ++v) out.push_back(numbering.to_file(v) - numbering.base());
    return out;
}

std::string now_iso8601() {
    const std::time_t t = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
    return buf;
}

problems::Provenance provenance_of(const RunOptions& o) {
    return {kVersion, kGitHash, o.command_line, o.input, problems::file_hash_fnv1a64(o.input), now_iso8601()};
}

// `fields_by_ranks`: the fields are not on this process (ResultsFileContent).
problems::ResultsFileContent content_of(const RunOptions& o, const ComponentRun& run, double total_seconds,
                                        bool fields_by_ranks = false) {
    return {run.original, run.unit, run.scale, *run.topology,
            fields_by_ranks ? fem::Vector() : fem::Vector(run.geometry->angle_defect() + run.geometry->geodesic_curvature()),
            run.result(), run_parameters(o, run.result()), provenance_of(o), total_seconds, run.budget_result(),
            file_vertices(run.numbering, run.unit.num_vertices()), run.flattening ? &*run.flattening : nullptr,
            fields_by_ranks};
}

// One field over the solved mesh: each component's values on its vertices.
fem::Vector combined(const ResultFilesInput& in, const fem::Vector& (*pick)(const problems::ConeResult&)) {
    if (in.runs.size() == 1) return pick(in.runs.front()->result());
    fem::Vector whole = fem::Vector::Zero(in.mesh.num_vertices());
    for (const auto& run : in.runs) {
        const fem::Vector& values = pick(run->result());
        for (size_t v = 0; v < run->vertex.size(); ++v) whole[run->vertex[v]] = values[static_cast<Eigen::Index>(v)];
    }
    return whole;
}

// The UV layouts of all components in one atlas over the solved mesh: each component's
// wedges after the previous ones', its layout (laid out on its own unit area) scaled by
// √(its share of the mesh's area), so that every chart has the same texel density and the
// atlas has area 1, and moved right of the previous ones with a gap of 5 % of the widest, so
// that the charts do not overlap. Empty if some component has no layout.
struct Atlas {
    std::vector<int> corner_uv;
    Eigen::MatrixX2d uv;
    std::vector<std::array<int, 2>> seams;
};
std::optional<Atlas> uv_atlas(const ResultFilesInput& in) {
    Atlas a;
    a.corner_uv.assign(3 * static_cast<size_t>(in.mesh.num_triangles()), -1);
    int wedges = 0;
    double widest = 0, total_area = 0;
    std::vector<double> share;
    for (const auto& run : in.runs) {
        if (!run->flattening) return std::nullopt;
        wedges += run->flattening->layout.cut.num_wedges();
        share.push_back(1 / (run->scale * run->scale));  // its area as read: the unit mesh is scaled by `scale`
        total_area += share.back();
    }
    for (size_t k = 0; k < in.runs.size(); ++k) {
        share[k] = std::sqrt(share[k] / total_area);  // now the length scale of chart k
        const auto& uv = in.runs[k]->flattening->layout.uv;
        widest = std::max(widest, share[k] * (uv.col(0).maxCoeff() - uv.col(0).minCoeff()));
    }
    a.uv.resize(wedges, 2);
    int offset = 0;
    double x = 0;
    for (size_t k = 0; k < in.runs.size(); ++k) {
        const auto& run = in.runs[k];
        const auto& layout = run->flattening->layout;
        const int nw = layout.cut.num_wedges();
        Eigen::MatrixX2d uv = share[k] * layout.uv;
        uv.col(0).array() += x - uv.col(0).minCoeff();
        uv.col(1).array() -= uv.col(1).minCoeff();
        x += uv.col(0).maxCoeff() - x + 0.05 * widest;
        a.uv.middleRows(offset, nw) = uv;
        for (size_t t = 0; t < run->triangle.size(); ++t)
            for (int k = 0; k < 3; ++k) a.corner_uv[3 * run->triangle[t] + k] = offset + layout.cut.corner_wedge[3 * t + k];
        for (const auto& [v0, v1] : layout.cut.seams(*run->topology)) a.seams.push_back({run->vertex[v0], run->vertex[v1]});
        offset += nw;
    }
    return a;
}

}  // namespace

std::vector<std::filesystem::path> write_result_files(const ResultFilesInput& in) {
    const RunOptions& o = in.options;
    const std::string prefix = o.output_prefix;
    const std::filesystem::path h5_final = prefix + ".h5";
    const bool several = in.runs.size() > 1;
    const InterruptWatch interrupts;  // from here a Ctrl-C removes the staged files (interrupts.hpp)
    io::OutputSet out;

    bool all_flattened = true;  // then the per-face distortions go into the XDMF and .msh views
    for (const auto& run : in.runs) all_flattened &= run->flattening.has_value();
    const auto h5 = out.stage(h5_final);
    if (several) {
        problems::CombinedResultsContent content{in.mesh, file_vertices(in.numbering, in.mesh.num_vertices()), {},
                                                 run_parameters(o, in.runs.front()->result()), provenance_of(o),
                                                 in.total_seconds, in.components_in_file};
        for (const auto& run : in.runs) content.components.push_back({content_of(o, *run, in.total_seconds), run->vertex, run->triangle});
        problems::write_component_results_h5(h5, content);
    } else {
        const bool by_ranks = static_cast<bool>(in.fill_fields_on_ranks);
        problems::write_results_h5(h5, content_of(o, *in.runs.front(), in.total_seconds, by_ranks));
        if (by_ranks) in.fill_fields_on_ranks(h5);
    }
    InterruptWatch::check();
    problems::write_results_xdmf(out.stage(prefix + ".xdmf"), h5_final.filename().string(), in.mesh.num_vertices(),
                                 in.mesh.num_triangles(), all_flattened);
    if (o.msh) {  // (a distributed run gathers these fields to rank 0 for it alone)
        using R = problems::ConeResult;
        std::vector<io::NodeView> views = {
            {"log scale factor", combined(in, [](const R& r) -> const fem::Vector& { return r.raw.fields.log_scale; })},
            {"cone measure mu", combined(in, [](const R& r) -> const fem::Vector& { return r.raw.fields.mu; })},
            {"pre-dual phi", combined(in, [](const R& r) -> const fem::Vector& { return r.raw.fields.phi; })},
            {"final log scale factor",
             combined(in, [](const R& r) -> const fem::Vector& { return r.final_configuration().fields.log_scale; })}};
        if (all_flattened) {
            // Per triangle, each component's own; ±1e30 for the infinite values of a degenerate UV
            // triangle, which Gmsh's text format would not read back.
            for (const auto& [name, pick] : {std::pair{"uv log area distortion", &problems::Flattening::log_area},
                                             std::pair{"uv conformal distortion", &problems::Flattening::conformal}}) {
                fem::Vector whole = fem::Vector::Zero(in.mesh.num_triangles());
                for (const auto& run : in.runs) {
                    const fem::Vector& values = (*run->flattening).*pick;
                    for (size_t t = 0; t < run->triangle.size(); ++t)
                        whole[run->triangle[t]] = std::clamp(values[static_cast<Eigen::Index>(t)], -1e30, 1e30);
                }
                views.push_back({name, whole, true});
            }
        }
        io::write_msh_with_views(out.stage(prefix + ".msh"), in.mesh, views);
    }
    const auto& first = in.runs.front()->result();
    std::string variants;
    for (const auto& run : in.runs)
        if (variants.find(run->result().variant) == std::string::npos) variants += (variants.empty() ? "" : ", ") + run->result().variant;
    problems::ConeFileHeader header{o.input, variants, first.lambda,
                                    std::string(first.reoptimized ? "merged cones, angles re-optimised on that support"
                                                                  : "merged cones (one per edge-connected cluster)") +
                                        (several ? "; " + std::to_string(in.runs.size()) + " components, each solved on its own" : "")};
    std::vector<problems::Cone> file_cones;  // indices of the mesh file, whatever reading repaired
    for (const auto& run : in.runs)
        for (const auto& c : run->result().final_configuration().cones)
            file_cones.push_back({run->numbering.to_file(c.vertex) - run->numbering.base(), c.angle});
    problems::write_cone_file(out.stage(prefix + ".cones.txt"), file_cones, header, in.numbering.base());
    InterruptWatch::check();
    if (o.flatten) {
        if (const auto atlas = uv_atlas(in)) {
            const auto obj = out.stage(prefix + ".uv.obj");
            io::write_uv_obj(obj, {in.mesh, atlas->corner_uv, atlas->uv, atlas->seams,
                                   "flattening of " + o.input + " with its final cones, written by madcones " + kVersion +
                                       "\nv: the mesh as solved (file order); vt: one per UV vertex; f v/vt; l: the seams"});
            if (o.pictures) render_uv_pictures(out, obj, prefix, "madcones", o.input);
        } else
            std::cerr << "madcones: warning: " << prefix << ".uv.obj not written: "
                      << (several ? "a component" : "the surface") << " could not be flattened with its final cones\n";
        InterruptWatch::check();
    }
    if (o.pictures) {
        // Pictures are rendered from the (staged) results file by the Python tool; if Python,
        // h5py or matplotlib is missing the run still succeeds, with a warning. Several
        // components: the budget picture is not drawn (each budget is in /components/<k>/budget).
        const auto* budget = several ? nullptr : in.runs.front()->budget_result();
        const auto mesh_png = out.stage(prefix + ".mesh.png"), conv_png = out.stage(prefix + ".convergence.png");
        const auto budget_png = budget ? out.stage(prefix + ".budget.png") : std::filesystem::path();
        const std::string render = render_tool_path();
        std::vector<std::string> cmd = {render, h5.string(), "--mesh-png", mesh_png.string(), "--convergence-png",
                                        conv_png.string()};
        if (budget) cmd.insert(cmd.end(), {"--budget-png", budget_png.string()});
        if (render.empty() || run_helper(cmd) != 0) {
            std::string shown;
            for (const auto& a : cmd) {
                if (!shown.empty()) shown += ' ';
                shown += shell_quote(a);
            }
            std::cerr << "madcones: warning: pictures not rendered (" << (render.empty() ? "madcones-render not found" : shown)
                      << "); use --no-pictures to skip them\n";
            out.unstage(mesh_png);
            out.unstage(conv_png);
            if (budget) out.unstage(budget_png);
        }
    }
    InterruptWatch::check();  // the last chance to leave nothing behind
    out.commit();
    return out.committed();
}

}  // namespace madcones::app
