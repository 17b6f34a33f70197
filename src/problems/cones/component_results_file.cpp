#include "problems/cones/component_results_file.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unistd.h>

#include "problems/cones/results_file_parts.hpp"
#include "problems/flattening/flattening_file.hpp"

namespace madcones::problems {

namespace {

// Each component's own file is written where a single surface's would be, then copied in
// whole (H5Ocopy) below /components/<k>: one writer for both layouts, so they cannot drift.
void copy_component(io::Hdf5File& f, const ResultsFileContent& content, int k, const std::filesystem::path& beside) {
    std::string name = ".";  // hidden, beside the results file (same file system, removed below)
    name += beside.stem().string();
    name += ".component-" + std::to_string(k) + "-" + std::to_string(::getpid()) + ".h5";
    const std::filesystem::path part = beside.parent_path() / name;
    struct Remove {
        std::filesystem::path p;
        ~Remove() {
            std::error_code ignored;
            std::filesystem::remove(p, ignored);
        }
    } remove{part};
    write_results_h5(part, content);
    const auto source = io::Hdf5File::open_read(part);
    f.copy_from(source, "/", "/components/" + std::to_string(k));
}

std::vector<Cone> in_mesh(const std::vector<Cone>& cones, const std::vector<int>& vertex_in_mesh) {
    std::vector<Cone> out = cones;
    for (auto& c : out) c.vertex = vertex_in_mesh[c.vertex];
    return out;
}

}  // namespace

void write_component_results_h5(const std::filesystem::path& path, const CombinedResultsContent& c) {
    auto f = io::Hdf5File::create(path);
    const int count = static_cast<int>(c.components.size());
    write_provenance(f, c.provenance);
    f.set_attribute("/", "components", static_cast<std::int64_t>(count));
    f.set_attribute("/", "components_in_file", static_cast<std::int64_t>(c.components_in_file));

    // /mesh: the solved mesh; which component every vertex and triangle belongs to.
    const int n = c.mesh.num_vertices();
    std::vector<int> vertex_component(n, -1), triangle_component;
    for (int k = 0; k < count; ++k)
        for (int v : c.components[k].vertex_in_mesh) vertex_component[v] = k;
    for (int t = 0; t < c.mesh.num_triangles(); ++t) triangle_component.push_back(vertex_component[c.mesh.triangles(t, 0)]);
    f.write_dataset("/mesh/positions", c.mesh.positions);
    f.write_dataset("/mesh/triangles", c.mesh.triangles);
    f.write_dataset("/mesh/file_vertex", c.file_vertex);
    f.write_dataset("/mesh/component", vertex_component);
    f.write_dataset("/mesh/triangle_component", triangle_component);
    f.set_attribute("/mesh", "vertices", static_cast<std::int64_t>(n));
    f.set_attribute("/mesh", "triangles", static_cast<std::int64_t>(c.mesh.num_triangles()));
    f.set_attribute("/mesh", "components", static_cast<std::int64_t>(count));
    f.set_attribute("/mesh", "index_base", static_cast<std::int64_t>(0));
    bool renumbered = static_cast<int>(c.file_vertex.size()) != n;
    for (int v = 0; v < n && !renumbered; ++v) renumbered = c.file_vertex[v] != v;
    f.set_attribute("/mesh", "renumbered", static_cast<std::int64_t>(renumbered));
    f.set_attribute("/mesh", "description",
                    "every solved component (each posed on its own unit area: /components/<k>/mesh/positions_unit_area); "
                    "component[v], triangle_component[t]: row of /components/summary");

    f.create_group("/parameters");
    for (const auto& p : c.parameters)
        std::visit([&](const auto& v) { f.set_attribute("/parameters", p.name, v); }, p.value);

    // /fields: each component's fields placed on its vertices.
    std::vector<std::vector<ResultField>> fields;
    for (const auto& part : c.components) fields.push_back(result_fields(part.content));
    for (size_t j = 0; j < fields.front().size(); ++j) {
        fem::Vector whole = fem::Vector::Constant(n, std::nan(""));
        for (int k = 0; k < count; ++k) {
            const auto& map = c.components[k].vertex_in_mesh;
            for (size_t v = 0; v < map.size(); ++v) whole[map[v]] = fields[k][j].values[static_cast<Eigen::Index>(v)];
        }
        const std::string p = "/fields/" + fields.front()[j].name;
        f.write_dataset(p, whole);
        f.set_attribute(p, "description", fields.front()[j].description + " (each component's own solve)");
    }

    // /flattening: the per-face distortions of every component's layout, over /mesh.
    bool all_flattened = true;
    for (const auto& part : c.components) all_flattened &= part.content.flattening != nullptr && !part.triangle_in_mesh.empty();
    if (all_flattened) {
        for (const auto& [name, pick] : {std::pair{kLogAreaDistortion, &Flattening::log_area},
                                         std::pair{kConformalDistortion, &Flattening::conformal}}) {
            fem::Vector whole = fem::Vector::Constant(c.mesh.num_triangles(), std::nan(""));
            for (const auto& part : c.components) {
                const fem::Vector& values = part.content.flattening->*pick;
                for (size_t t = 0; t < part.triangle_in_mesh.size(); ++t)
                    whole[part.triangle_in_mesh[t]] = values[static_cast<Eigen::Index>(t)];
            }
            f.write_dataset(name, whole);
            f.set_attribute(name, "description", "per face of /mesh, from each component's layout (/components/<k>/flattening)");
        }
    }

    // /cones: every component's cones in the numbering of /mesh, with a component column.
    const std::pair<const char*, const char*> tables[] = {
        {"raw", "cones of the convex optimum of each component"},
        {"merged", "each component's merged cones"},
        {"final", "each component's final cones (re-optimised on the merged support where that succeeded)"}};
    for (const auto& [name, what] : tables) {
        std::vector<Cone> cones;
        std::vector<int> component;
        for (int k = 0; k < count; ++k) {
            const ConeResult& r = c.components[k].content.result;
            const auto& list = std::string(name) == "raw"      ? r.raw.cones
                               : std::string(name) == "merged" ? r.merged.cones
                                                               : r.final_configuration().cones;
            for (const auto& cone : in_mesh(list, c.components[k].vertex_in_mesh)) {
                cones.push_back(cone);
                component.push_back(k);
            }
        }
        write_cone_table(f, std::string("/cones/") + name, cones, what, c.file_vertex, &component);
    }

    // Sums over the components (each on its own unit area) and the weakest certificate.
    double objective = 0, optimum = 0, merged = 0, final_energy = 0, primal = 0, dual = 0, gap = 0, naive = 0, kkt = 0;
    double solve_seconds = 0, linear_seconds = 0;
    std::int64_t solves = 0, converged = 1;
    std::vector<control::IterationRecord> history;
    std::vector<int> history_component;
    std::vector<int> triangles, vertices, chi, genus, loops, cones_raw, cones_final, conv, linear;
    std::vector<double> energy_optimum, energy_final, c_objective, c_gap, c_rel_gap, scale;
    for (int k = 0; k < count; ++k) {
        const ResultsFileContent& part = c.components[k].content;
        const ConeResult& r = part.result;
        const auto& cert = r.solve.certificate;
        objective += r.objective();
        optimum += r.raw.energy;
        merged += r.merged.energy;
        final_energy += r.final_configuration().energy;
        primal += cert.primal;
        dual += cert.dual;
        gap += cert.gap;
        naive += cert.gap_naive;
        kkt = std::max(kkt, cert.kkt_residual());
        converged &= r.solve.converged ? 1 : 0;
        solve_seconds += r.solve.seconds;
        linear_seconds += r.solve.solve_seconds;
        solves += r.solve.linear_solves;
        history.insert(history.end(), r.solve.history.begin(), r.solve.history.end());
        history_component.insert(history_component.end(), r.solve.history.size(), k);
        triangles.push_back(part.original_mesh.num_triangles());
        vertices.push_back(part.original_mesh.num_vertices());
        chi.push_back(part.topology.euler_characteristic());
        genus.push_back(part.topology.genus());
        loops.push_back(static_cast<int>(part.topology.boundary_loops().size()));
        cones_raw.push_back(static_cast<int>(r.raw.cones.size()));
        cones_final.push_back(static_cast<int>(r.final_configuration().cones.size()));
        energy_optimum.push_back(r.raw.energy);
        energy_final.push_back(r.final_configuration().energy);
        c_objective.push_back(cert.primal);
        c_gap.push_back(cert.gap);
        c_rel_gap.push_back(cert.relative_gap());
        conv.push_back(r.solve.converged ? 1 : 0);
        linear.push_back(r.solve.linear_solves);
        scale.push_back(part.length_scale);
    }
    f.create_group("/energies");
    f.set_attribute("/energies", "objective", objective);
    f.set_attribute("/energies", "optimum", optimum);
    f.set_attribute("/energies", "merged", merged);
    f.set_attribute("/energies", "final", final_energy);
    f.set_attribute("/energies", "description", "sums over the components of ½ uᵀ M_E u, each component on its own unit area");
    f.create_group("/certificate");
    f.set_attribute("/certificate", "primal", primal);
    f.set_attribute("/certificate", "dual", dual);
    f.set_attribute("/certificate", "duality_gap", gap);
    f.set_attribute("/certificate", "duality_gap_naive", naive);
    f.set_attribute("/certificate", "relative_duality_gap", gap / std::max(std::abs(primal), 1e-300));
    f.set_attribute("/certificate", "kkt_residual", kkt);
    f.set_attribute("/certificate", "converged", converged);
    f.set_attribute("/certificate", "description",
                    "sums over the components (their problems are independent, so the gaps add up); kkt_residual: the "
                    "largest; converged: all of them; each component's own in /components/<k>/certificate");
    write_history(f, history, &history_component);
    f.create_group("/timings");
    f.set_attribute("/timings", "total_seconds", c.total_seconds);
    f.set_attribute("/timings", "solve_seconds", solve_seconds);
    f.set_attribute("/timings", "linear_solver_seconds", linear_seconds);
    f.set_attribute("/timings", "linear_solves", solves);

    f.write_table("/components/summary", {{"component", [&] {
                                               std::vector<int> ids(count);
                                               for (int k = 0; k < count; ++k) ids[k] = k;
                                               return ids;
                                           }()},
                                          {"triangles", triangles},
                                          {"vertices", vertices},
                                          {"euler_characteristic", chi},
                                          {"genus", genus},
                                          {"boundary_loops", loops},
                                          {"cones_raw", cones_raw},
                                          {"cones_final", cones_final},
                                          {"energy_optimum", energy_optimum},
                                          {"energy_final", energy_final},
                                          {"objective", c_objective},
                                          {"duality_gap", c_gap},
                                          {"relative_duality_gap", c_rel_gap},
                                          {"converged", conv},
                                          {"linear_solves", linear},
                                          {"length_scale_to_unit_area", scale}});
    f.set_attribute("/components/summary", "description",
                    "one row per solved component, largest first; its whole results in /components/<component>");
    for (int k = 0; k < count; ++k) {
        copy_component(f, c.components[k].content, k, path);
        f.write_dataset("/components/" + std::to_string(k) + "/vertex_in_mesh", c.components[k].vertex_in_mesh);
        f.set_attribute("/components/" + std::to_string(k), "variant", c.components[k].content.result.variant);
    }
    f.close();
}

}  // namespace madcones::problems
