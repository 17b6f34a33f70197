#include "problems/cones/results_file.hpp"

#include <cstdio>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "io/hdf5_file.hpp"
#include "io/xdmf_writer.hpp"
#include "problems/cones/cone_budget_file.hpp"
#include "problems/cones/results_file_parts.hpp"
#include "problems/flattening/flattening_file.hpp"

namespace madcones::problems {

namespace {

// Per-vertex fields that go into /fields and, all of them, into the XDMF file.
struct NamedField {
    const char* name;
    const char* description;
};
constexpr NamedField kFields[] = {
    {"log_scale_factor", "usual log conformal scale factor ũ = −u of the convex optimum (metric e^{2ũ} g)"},
    {"u_paper", "the paper's u (= −log scale factor) of the convex optimum"},
    {"mu", "cone measure of the convex optimum: angle defect φ of the flattening at cones (radians), else 0"},
    {"phi", "pre-dual variable of the convex optimum (0 where not an unknown)"},
    {"boundary_curvature", "geodesic curvature of the flattened boundary, convex optimum (0 inside)"},
    {"angle_defect", "input curvature: Ω (interior), k (boundary) on the mesh"},
    {"final_log_scale_factor", "log scale factor of the final cone configuration (re-optimised or merged)"},
    {"final_mu", "cone angles of the final configuration per vertex"},
};

}  // namespace

std::vector<ResultField> result_fields(const ResultsFileContent& c) {
    return result_fields(c.result.raw.fields, c.result.final_configuration().fields, c.curvature);
}

std::vector<ResultField> result_fields(const ConeFields& opt, const ConeFields& fin, const fem::Vector& curvature) {
    const fem::Vector* values[] = {&opt.log_scale, &opt.u, &opt.mu, &opt.phi, &opt.boundary_curvature,
                                   &curvature, &fin.log_scale, &fin.mu};
    static_assert(std::size(values) == std::size(kFields));
    std::vector<ResultField> out;
    for (size_t k = 0; k < std::size(kFields); ++k) out.push_back({kFields[k].name, kFields[k].description, *values[k]});
    return out;
}

void write_cone_table(io::Hdf5File& f, const std::string& path, const std::vector<Cone>& cones, const std::string& what,
                      const std::vector<int>& file_vertex, const std::vector<int>* component) {
    std::vector<int> v, fv;
    std::vector<double> a;
    for (const auto& c : cones) {
        v.push_back(c.vertex);
        fv.push_back(file_vertex[c.vertex]);
        a.push_back(c.angle);
    }
    std::vector<io::Column> columns = {{"vertex", v}, {"angle", a}, {"file_vertex", fv}};
    if (component) columns.push_back({"component", *component});
    f.write_table(path, columns);
    f.set_attribute(path, "description", what);
    f.set_attribute(path, "count", static_cast<std::int64_t>(cones.size()));
    f.set_attribute(path, "angle_sum_over_pi", signed_angle(cones) / std::numbers::pi);
    f.set_attribute(path, "abs_angle_sum_over_pi", absolute_angle(cones) / std::numbers::pi);
}

void write_history(io::Hdf5File& f, const std::vector<control::IterationRecord>& h, const std::vector<int>* component) {
    std::vector<int> stage, it, pos, neg, changes;
    std::vector<double> gamma, rs, ra, rc, step, alpha, solve, elapsed;
    for (const auto& r : h) {
        stage.push_back(r.stage);
        gamma.push_back(r.gamma);
        it.push_back(r.iteration);
        rs.push_back(r.r_state);
        ra.push_back(r.r_adjoint);
        rc.push_back(r.r_control);
        pos.push_back(r.num_positive);
        neg.push_back(r.num_negative);
        changes.push_back(r.changes);
        step.push_back(r.step_norm);
        alpha.push_back(r.step_length);
        solve.push_back(r.solve_seconds);
        elapsed.push_back(r.elapsed);
    }
    std::vector<io::Column> columns = {{"stage", stage},
                               {"gamma", gamma},
                               {"iteration", it},
                               {"r_state", rs},
                               {"r_adjoint", ra},
                               {"r_control", rc},
                               {"num_positive", pos},
                               {"num_negative", neg},
                               {"changes", changes},
                               {"step_norm", step},
                               {"step_length", alpha},
                               {"solve_seconds", solve},
                               {"elapsed_seconds", elapsed}};
    if (component) columns.push_back({"component", *component});
    f.write_table("/history", columns);
    f.set_attribute("/history", "description",
                    std::string("one row per Newton iteration: stage 1 = Moreau–Yosida (gamma), 2 = exact; residual ∞-norms by "
                                "block; active-set sizes |A+|, |A-| and changes; step taken from that iterate") +
                        (component ? "; component: whose solve (the components' histories one after another)" : ""));
}

void write_provenance(io::Hdf5File& f, const Provenance& p) {
    f.set_attribute("/", "format", "madcones-results");
    f.set_attribute("/", "format_version", static_cast<std::int64_t>(kResultsFormatVersion));
    f.set_attribute("/", "madcones_version", p.version);
    f.set_attribute("/", "git_hash", p.git_hash);
    f.set_attribute("/", "command_line", p.command_line);
    f.set_attribute("/", "input_path", p.input_path);
    f.set_attribute("/", "input_hash_fnv1a64", p.input_hash);
    f.set_attribute("/", "created", p.created);
    f.set_attribute("/", "sign_convention",
                    "u_paper = -log_scale_factor; the flattened metric is exp(2*log_scale_factor) g; cone angles are "
                    "angle defects in radians");
}

void write_results_h5(const std::filesystem::path& path, const ResultsFileContent& c) {
    const ConeResult& r = c.result;
    auto f = io::Hdf5File::create(path);
    for (const char* g : {"/mesh", "/parameters", "/fields", "/cones", "/cones/clusters", "/energies", "/certificate", "/timings"})
        f.create_group(g);
    write_provenance(f, c.provenance);

    f.write_dataset("/mesh/positions", c.original_mesh.positions);
    f.write_dataset("/mesh/triangles", c.original_mesh.triangles);
    f.write_dataset("/mesh/positions_unit_area", c.unit_mesh.positions);
    f.set_attribute("/mesh", "vertices", static_cast<std::int64_t>(c.original_mesh.num_vertices()));
    f.set_attribute("/mesh", "triangles", static_cast<std::int64_t>(c.original_mesh.num_triangles()));
    f.set_attribute("/mesh", "euler_characteristic", static_cast<std::int64_t>(c.topology.euler_characteristic()));
    f.set_attribute("/mesh", "genus", static_cast<std::int64_t>(c.topology.genus()));
    f.set_attribute("/mesh", "boundary_loops", static_cast<std::int64_t>(c.topology.boundary_loops().size()));
    f.set_attribute("/mesh", "length_scale_to_unit_area", c.length_scale);
    f.set_attribute("/mesh", "index_base", static_cast<std::int64_t>(0));
    std::vector<int> file_vertex = c.file_vertex;
    if (file_vertex.empty())
        for (int v = 0; v < c.original_mesh.num_vertices(); ++v) file_vertex.push_back(v);
    f.write_dataset("/mesh/file_vertex", file_vertex);
    bool renumbered = false;  // by a repair on reading: /mesh is not the file's numbering
    for (size_t v = 0; v < file_vertex.size(); ++v) renumbered |= file_vertex[v] != static_cast<int>(v);
    f.set_attribute("/mesh", "renumbered", static_cast<std::int64_t>(renumbered));

    for (const auto& p : c.parameters)
        std::visit([&](const auto& v) { f.set_attribute("/parameters", p.name, v); }, p.value);

    if (c.fields_by_ranks) {
        for (const auto& [name, description] : kFields) {
            const std::string p = std::string("/fields/") + name;
            f.reserve_dataset(p, io::Hdf5Element::float64, {static_cast<size_t>(c.original_mesh.num_vertices())});
            f.set_attribute(p, "description", description);
        }
    } else {
        for (const auto& field : result_fields(c)) {
            const std::string p = "/fields/" + field.name;
            f.write_dataset(p, field.values);
            f.set_attribute(p, "description", field.description);
        }
    }

    write_cone_table(f, "/cones/raw", r.raw.cones, "cones of the convex optimum (|mu| > cone_tolerance)", file_vertex);
    write_cone_table(f, "/cones/merged", r.merged.cones,
                     "one cone per merged tiny cluster (at its Fréchet mean), the members of the others", file_vertex);
    write_cone_table(f, "/cones/final", r.final_configuration().cones,
                     r.reoptimized ? "merged cones with angles re-optimised on that support" : "merged cones", file_vertex);
    std::vector<int> members, offsets{0}, merged_vertex, merged_flag;
    std::vector<double> merged_angle, radius;
    for (const auto& cl : r.clusters) {
        members.insert(members.end(), cl.members.begin(), cl.members.end());
        offsets.push_back(static_cast<int>(members.size()));
        merged_vertex.push_back(cl.merged.vertex);
        merged_angle.push_back(cl.merged.angle);
        merged_flag.push_back(cl.merge ? 1 : 0);
        radius.push_back(cl.radius);
    }
    f.write_dataset("/cones/clusters/members", members);
    f.write_dataset("/cones/clusters/offsets", offsets);
    f.write_dataset("/cones/clusters/merged_vertex", merged_vertex);
    f.write_dataset("/cones/clusters/merged_angle", merged_angle);
    f.write_dataset("/cones/clusters/merged", merged_flag);
    f.write_dataset("/cones/clusters/radius", radius);
    f.set_attribute("/cones/clusters", "description",
                    "cluster k holds members[offsets[k]:offsets[k+1]] (raw cone vertices); merged[k] = 1: they became one "
                    "cone of merged_angle[k] at merged_vertex[k]; 0: they stay apart (doc/cones.md); radius[k] on the unit-area mesh");
    f.set_attribute("/cones", "reoptimized", static_cast<std::int64_t>(r.reoptimized.has_value()));
    f.set_attribute("/cones", "reoptimization_note", r.reoptimization_note);

    f.set_attribute("/energies", "objective", r.objective());
    f.set_attribute("/energies", "optimum", r.raw.energy);
    f.set_attribute("/energies", "merged", r.merged.energy);
    f.set_attribute("/energies", "final", r.final_configuration().energy);
    f.set_attribute("/energies", "description", "½ uᵀ M_E u on the unit-area mesh for each configuration");

    const auto& cert = r.solve.certificate;
    const std::pair<const char*, double> certificate[] = {
        {"primal", cert.primal},
        {"dual", cert.dual},
        {"duality_gap", cert.gap},
        {"duality_gap_naive", cert.gap_naive},
        {"relative_duality_gap", cert.relative_gap()},
        {"fenchel_young", cert.fenchel_young},
        {"state_residual", cert.state_residual},
        {"adjoint_residual", cert.adjoint_residual},
        {"control_residual", cert.control_residual},
        {"kkt_residual", cert.kkt_residual()},
    };
    for (const auto& [name, v] : certificate) f.set_attribute("/certificate", name, v);
    f.set_attribute("/certificate", "converged", static_cast<std::int64_t>(r.solve.converged));

    write_history(f, r.solve.history, nullptr);
    f.set_attribute("/timings", "total_seconds", c.total_seconds);
    f.set_attribute("/timings", "solve_seconds", r.solve.seconds);
    f.set_attribute("/timings", "linear_solver_seconds", r.solve.solve_seconds);
    f.set_attribute("/timings", "linear_solves", static_cast<std::int64_t>(r.solve.linear_solves));
    f.set_attribute("/timings", "solver", r.solve.solver);
    f.set_attribute("/timings", "outer_iterations", static_cast<std::int64_t>(r.solve.outer_iterations));
    f.set_attribute("/timings", "factorizations", static_cast<std::int64_t>(r.solve.factorizations));
    f.set_attribute("/timings", "rhs_solves", static_cast<std::int64_t>(r.solve.rhs_solves));
    f.set_attribute("/timings", "reoptimization_linear_solves", static_cast<std::int64_t>(r.reoptimization_linear_solves));
    f.set_attribute("/timings", "rejected_gammas", static_cast<std::int64_t>(r.solve.rejected_gammas));
    f.set_attribute("/timings", "inexact_gammas", static_cast<std::int64_t>(r.solve.inexact_gammas));
    f.set_attribute("/timings", "schedule_extensions", static_cast<std::int64_t>(r.solve.schedule_extensions));
    f.set_attribute("/timings", "backend", r.solve.backend);
    for (const auto& [name, v] : r.solve.backend_counters) f.set_attribute("/timings", "backend_" + name, v);
    if (c.budget) write_budget_group(f, *c.budget);
    if (c.flattening) write_flattening_group(f, *c.flattening, c.topology);
    f.close();
}

void write_result_field_rows(io::Hdf5File& f, int first_row, const std::vector<ResultField>& block) {
    if (block.size() != std::size(kFields)) throw std::logic_error("write_result_field_rows: not a block of result_fields()");
    for (size_t k = 0; k < block.size(); ++k) {
        if (block[k].name != kFields[k].name) throw std::logic_error("write_result_field_rows: fields out of order");
        f.write_rows(std::string("/fields/") + kFields[k].name, static_cast<size_t>(first_row),
                     std::span<const double>(block[k].values.data(), static_cast<size_t>(block[k].values.size())));
    }
}

void write_results_xdmf(const std::filesystem::path& path, const std::string& h5_name, int n, int m, bool with_flattening) {
    std::vector<io::XdmfField> fields;
    for (const auto& nf : kFields) fields.push_back({nf.name, std::string("/fields/") + nf.name});
    if (with_flattening) {
        fields.push_back({"uv_log_area_distortion", kLogAreaDistortion, io::XdmfCenter::Cell});
        fields.push_back({"uv_conformal_distortion", kConformalDistortion, io::XdmfCenter::Cell});
    }
    io::write_xdmf(path, h5_name, io::XdmfMesh{"/mesh/positions", "/mesh/triangles", n, m}, fields);
}

std::string file_hash_fnv1a64(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::uint64_t h = 1469598103934665603ull;
    char buf[1 << 16];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
        for (std::streamsize i = 0; i < in.gcount(); ++i) {
            h ^= static_cast<unsigned char>(buf[i]);
            h *= 1099511628211ull;
        }
    }
    char out[17];
    std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
    return out;
}

}  // namespace madcones::problems
