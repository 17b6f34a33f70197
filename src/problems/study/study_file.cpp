#include "problems/study/study_file.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "io/hdf5_file.hpp"

namespace madcones::problems::study {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;
using I = std::int64_t;

void write_common_attributes(io::Hdf5File& f, const std::string& mode, const StudySolverOptions& o,
                             const StudyProvenance& p) {
    f.set_attribute("/", "format", "madcones-study");
    f.set_attribute("/", "format_version", I(kStudyFormatVersion));
    f.set_attribute("/", "mode", mode);
    f.set_attribute("/", "madcones_version", p.version);
    f.set_attribute("/", "git_hash", p.git_hash);
    f.set_attribute("/", "command_line", p.command_line);
    f.set_attribute("/", "created", p.created);
    f.set_attribute("/", "source_kind", p.source_kind);
    f.set_attribute("/", "source", p.source);
    f.set_attribute("/", "source_description", p.source_description);
    f.set_attribute("/", "projection", p.projection);
    f.set_attribute("/", "variant_requested", o.variant);
    f.set_attribute("/", "backend_requested", o.backend);
    f.set_attribute("/", "lambda", o.lambda);
    f.set_attribute("/", "steps", I(o.steps));
    f.set_attribute("/", "stage2_only", I(o.stage2_only));
    f.set_attribute("/", "intermediate_tolerance", o.intermediate_tolerance);
    f.set_attribute("/", "solver", o.solver);
    f.set_attribute("/", "multires", I(o.multires));
    f.set_attribute("/", "multires_levels", I(o.multires_levels));
    f.set_attribute("/", "cone_tolerance", o.cone_tolerance);
    f.set_attribute("/", "reoptimize", I(o.reoptimize));
    f.set_attribute("/", "energy_normalisation", "unit total area");
}

void write_cones(io::Hdf5File& f, const std::string& path, const std::vector<LocatedCone>& cones,
                 const std::vector<ConeMatch>* matches) {
    std::vector<int> vertex, nearest;
    std::vector<double> angle, x, y, z, distance;
    for (size_t i = 0; i < cones.size(); ++i) {
        vertex.push_back(cones[i].vertex);
        angle.push_back(cones[i].angle);
        x.push_back(cones[i].position.x());
        y.push_back(cones[i].position.y());
        z.push_back(cones[i].position.z());
        const bool has = matches && i < matches->size() && (*matches)[i].nearest >= 0;
        nearest.push_back(has ? (*matches)[i].nearest : -1);
        distance.push_back(has ? (*matches)[i].distance : kNaN);
    }
    std::vector<io::Column> columns{{"vertex", vertex}, {"angle", angle}, {"x", x}, {"y", y}, {"z", z}};
    if (matches) {
        columns.push_back({"matched", nearest});
        columns.push_back({"match_distance", distance});
    }
    f.write_table(path, columns);
    f.set_attribute(path, "count", I(cones.size()));
}

double max_match_distance(const SolveRecord& r) {
    double d = kNaN;
    for (const auto& m : r.matches)
        if (m.nearest >= 0) d = std::isnan(d) ? m.distance : std::max(d, m.distance);
    return d;
}

void write_record(io::Hdf5File& f, const std::string& g, const SolveRecord& r) {
    f.create_group(g);
    f.set_attribute(g, "h_mean", r.h_mean);
    f.set_attribute(g, "target_h", r.target_h);
    f.set_attribute(g, "vertices", I(r.unit_mesh.num_vertices()));
    f.set_attribute(g, "faces", I(r.unit_mesh.num_triangles()));
    f.set_attribute(g, "length_scale_to_unit_area", r.length_scale);
    f.set_attribute(g, "lambda", r.lambda);
    f.set_attribute(g, "variant", r.variant);
    f.set_attribute(g, "backend", r.backend);
    f.set_attribute(g, "objective", r.objective);
    f.set_attribute(g, "energy_raw", r.energy_raw);
    f.set_attribute(g, "energy_final", r.energy_final);
    f.set_attribute(g, "abs_angle_sum_raw_over_pi", r.absolute_angle_raw / kPi);
    f.set_attribute(g, "abs_angle_sum_final_over_pi", r.absolute_angle_final / kPi);
    f.set_attribute(g, "cones_raw", I(r.raw_cones.size()));
    f.set_attribute(g, "cones_final", I(r.final_cones.size()));
    f.set_attribute(g, "duality_gap", r.duality_gap);
    f.set_attribute(g, "relative_duality_gap", r.relative_gap);
    f.set_attribute(g, "kkt_residual", r.kkt_residual);
    f.set_attribute(g, "converged", I(r.converged));
    f.set_attribute(g, "linear_solves", I(r.linear_solves));
    f.set_attribute(g, "solver", r.solver);
    f.set_attribute(g, "outer_iterations", I(r.outer_iterations));
    f.set_attribute(g, "factorizations", I(r.factorizations));
    f.set_attribute(g, "rhs_solves", I(r.rhs_solves));
    f.set_attribute(g, "reoptimization_linear_solves", I(r.reoptimization_linear_solves));
    f.set_attribute(g, "stage2_iterations", I(r.stage2_iterations));
    f.set_attribute(g, "max_newton_per_gamma", I(r.max_newton_per_gamma));
    f.set_attribute(g, "rejected_gammas", I(r.rejected_gammas));
    f.set_attribute(g, "schedule_extensions", I(r.schedule_extensions));
    f.set_attribute(g, "seconds", r.seconds);
    f.write_dataset(g + "/mesh/positions", r.unit_mesh.positions);
    f.write_dataset(g + "/mesh/triangles", r.unit_mesh.triangles);
    std::vector<int> stage, steps;
    std::vector<double> gamma;
    for (const auto& p : r.per_gamma) {
        stage.push_back(p.stage);
        gamma.push_back(p.gamma);
        steps.push_back(p.newton_steps);
    }
    f.write_table(g + "/newton_per_gamma", {{"stage", stage}, {"gamma", gamma}, {"newton_steps", steps}});
    write_cones(f, g + "/cones_raw", r.raw_cones, nullptr);
    write_cones(f, g + "/cones_final", r.final_cones, &r.matches);
}

void set_rate(io::Hdf5File& f, const std::string& what, const RateFit& fit) {
    f.set_attribute("/summary", what + "_rate", fit.rate);
    f.set_attribute("/summary", what + "_rate_constant", fit.constant);
    f.set_attribute("/summary", what + "_rate_points", I(fit.points));
}

}  // namespace

void write_level_study(const std::filesystem::path& path, const LevelStudy& study, const StudySolverOptions& o,
                       const StudyProvenance& p) {
    io::Hdf5File f = io::Hdf5File::create(path);
    write_common_attributes(f, "levels", o, p);
    f.set_attribute("/", "levels", I(study.levels.size()));
    if (!study.levels.empty()) {
        f.set_attribute("/", "variant", study.levels.front().variant);
        f.set_attribute("/", "backend", study.levels.front().backend);
    }
    std::vector<int> level, vertices, faces, stage2, solves, outer, rhs, newton, cones_raw, cones_final, converged;
    std::vector<double> h, target, objective, dobj, energy, denergy, energy_final, angle_raw, angle_final, match, gap,
        rgap, seconds;
    const auto& L = study.levels;
    for (size_t k = 0; k < L.size(); ++k) {
        const auto& r = L[k];
        write_record(f, "/level_" + std::to_string(k), r);
        level.push_back(static_cast<int>(k));
        h.push_back(r.h_mean);
        target.push_back(r.target_h);
        vertices.push_back(r.unit_mesh.num_vertices());
        faces.push_back(r.unit_mesh.num_triangles());
        stage2.push_back(r.stage2_iterations);
        solves.push_back(r.linear_solves);
        outer.push_back(r.outer_iterations);
        rhs.push_back(r.rhs_solves);
        newton.push_back(r.max_newton_per_gamma);
        objective.push_back(r.objective);
        dobj.push_back(k + 1 < L.size() ? std::abs(r.objective - L[k + 1].objective) : kNaN);
        energy.push_back(r.energy_raw);
        denergy.push_back(k + 1 < L.size() ? std::abs(r.energy_raw - L[k + 1].energy_raw) : kNaN);
        energy_final.push_back(r.energy_final);
        angle_raw.push_back(r.absolute_angle_raw / kPi);
        angle_final.push_back(r.absolute_angle_final / kPi);
        cones_raw.push_back(static_cast<int>(r.raw_cones.size()));
        cones_final.push_back(static_cast<int>(r.final_cones.size()));
        match.push_back(max_match_distance(r));
        gap.push_back(r.duality_gap);
        rgap.push_back(r.relative_gap);
        converged.push_back(r.converged);
        seconds.push_back(r.seconds);
    }
    f.write_table("/summary", {{"level", level},
                               {"h_mean", h},
                               {"target_h", target},
                               {"vertices", vertices},
                               {"faces", faces},
                               {"stage2_iterations", stage2},
                               {"linear_solves", solves},
                               {"outer_iterations", outer},
                               {"rhs_solves", rhs},
                               {"max_newton_per_gamma", newton},
                               {"objective", objective},
                               {"objective_difference", dobj},
                               {"energy_raw", energy},
                               {"energy_difference", denergy},
                               {"energy_final", energy_final},
                               {"abs_angle_sum_raw_over_pi", angle_raw},
                               {"abs_angle_sum_final_over_pi", angle_final},
                               {"cones_raw", cones_raw},
                               {"cones_final", cones_final},
                               {"max_match_distance", match},
                               {"duality_gap", gap},
                               {"relative_duality_gap", rgap},
                               {"converged", converged},
                               {"seconds", seconds}});
    const auto& s = study.summary;
    set_rate(f, "objective", s.objective_rate);
    set_rate(f, "energy", s.energy_rate);
    set_rate(f, "energy_final", s.energy_final_rate);
    f.set_attribute("/summary", "stage2_iterations_spread", s.stage2_spread);
    f.set_attribute("/summary", "linear_solves_spread", s.linear_solves_spread);
    f.set_attribute("/summary", "outer_iterations_spread", s.outer_iterations_spread);
    f.set_attribute("/summary", "max_newton_per_gamma_spread", s.max_newton_spread);
    f.set_attribute("/summary", "objective_differences_decrease", I(s.objective_differences_decrease));
    f.set_attribute("/summary", "all_converged", I(s.all_converged));
    f.set_attribute("/summary", "description",
                    "one row per level, coarsest first; *_difference = |x_k − x_{k+1}| (NaN on the last level); "
                    "rates p fit |x_k − x_{k+1}| ≈ C h_mean_k^p; spreads are (max − min)/min over the levels");
    f.close();
}

void write_lambda_sweep(const std::filesystem::path& path, const LambdaSweep& sweep, const StudySolverOptions& o,
                        const StudyProvenance& p) {
    io::Hdf5File f = io::Hdf5File::create(path);
    write_common_attributes(f, "lambda", o, p);
    f.set_attribute("/", "solves", I(sweep.solves.size()));
    if (!sweep.solves.empty()) {
        f.set_attribute("/", "variant", sweep.solves.front().variant);
        f.set_attribute("/", "backend", sweep.solves.front().backend);
        f.set_attribute("/", "vertices", I(sweep.solves.front().unit_mesh.num_vertices()));
    }
    std::vector<int> index, cones_raw, cones_final, solves, stage2, converged;
    std::vector<double> lambda, objective, energy, energy_final, angle_raw, angle_final, match, gap, seconds;
    for (size_t k = 0; k < sweep.solves.size(); ++k) {
        const auto& r = sweep.solves[k];
        write_record(f, "/lambda_" + std::to_string(k), r);
        index.push_back(static_cast<int>(k));
        lambda.push_back(r.lambda);
        cones_raw.push_back(static_cast<int>(r.raw_cones.size()));
        cones_final.push_back(static_cast<int>(r.final_cones.size()));
        objective.push_back(r.objective);
        energy.push_back(r.energy_raw);
        energy_final.push_back(r.energy_final);
        angle_raw.push_back(r.absolute_angle_raw / kPi);
        angle_final.push_back(r.absolute_angle_final / kPi);
        match.push_back(max_match_distance(r));
        solves.push_back(r.linear_solves);
        stage2.push_back(r.stage2_iterations);
        gap.push_back(r.duality_gap);
        converged.push_back(r.converged);
        seconds.push_back(r.seconds);
    }
    f.write_table("/summary", {{"index", index},
                               {"lambda", lambda},
                               {"cones_raw", cones_raw},
                               {"cones_final", cones_final},
                               {"objective", objective},
                               {"energy_raw", energy},
                               {"energy_final", energy_final},
                               {"abs_angle_sum_raw_over_pi", angle_raw},
                               {"abs_angle_sum_final_over_pi", angle_final},
                               {"max_match_distance", match},
                               {"linear_solves", solves},
                               {"stage2_iterations", stage2},
                               {"duality_gap", gap},
                               {"converged", converged},
                               {"seconds", seconds}});
    f.set_attribute("/summary", "description",
                    "one row per λ (increasing); max_match_distance: largest distance from a final cone to the "
                    "nearest final cone of the previous λ (unit-area mesh)");
    f.close();
}

void write_regularizer_comparison(const std::filesystem::path& path, const RegularizerComparison& c,
                                  const StudySolverOptions& o, const StudyProvenance& p) {
    io::Hdf5File f = io::Hdf5File::create(path);
    write_common_attributes(f, "regularizers", o, p);
    f.set_attribute("/", "tessellations", I(c.tessellations.size()));
    f.set_attribute("/", "variant", "closed (measure norm), l1-foil (L¹ function)");
    if (!c.runs.empty()) f.set_attribute("/", "backend", c.runs.front()[0].record.backend);
    f.set_attribute("/", "concentration_k", I(c.concentration_k));
    std::vector<int> tess, reg, vertices, support, clusters, cones_final, converged;
    std::vector<double> h, angle, conc, top1, radius, energy, energy_final, objective, max_match, mean_match, max_dangle,
        gap, rgap, seconds;
    for (size_t t = 0; t < c.runs.size(); ++t) {
        const std::string tg = "/tessellation_" + std::to_string(t);
        f.create_group(tg);
        f.set_attribute(tg, "target_h", c.tessellations[t].target_h);
        f.set_attribute(tg, "refinements", I(c.tessellations[t].refinements));
        for (size_t k = 0; k < kComparedRegularizers.size(); ++k) {
            const RegularizerRun& run = c.runs[t][k];
            const SolveRecord& r = run.record;
            const std::string g = tg + "/" + regularizer_key(run.regularizer);
            write_record(f, g, r);
            const SupportSummary& s = run.support;
            f.set_attribute(g, "regularizer", regularizer_key(run.regularizer));
            f.set_attribute(g, "support", I(s.support));
            f.set_attribute(g, "clusters", I(s.clusters));
            f.set_attribute(g, "abs_angle_sum_over_pi", s.absolute_angle / kPi);
            f.set_attribute(g, "concentration", top_fraction(s, c.concentration_k));
            f.set_attribute(g, "max_cluster_radius", s.max_cluster_radius);
            f.set_attribute(g, "max_cluster_radius_over_h", s.max_cluster_radius / r.h_mean);
            f.write_dataset(g + "/top_fraction", s.top_fraction);
            double dmax = kNaN, dsum = 0, amax = kNaN;
            int matched = 0;
            if (!run.raw_matches.empty()) {
                std::vector<int> vertex, nearest;
                std::vector<double> distance, over_h;
                for (size_t i = 0; i < run.raw_matches.size(); ++i) {
                    const ConeMatch& m = run.raw_matches[i];
                    vertex.push_back(r.raw_cones[i].vertex);
                    nearest.push_back(m.nearest);
                    distance.push_back(m.nearest >= 0 ? m.distance : kNaN);
                    over_h.push_back(m.nearest >= 0 ? m.distance / r.h_mean : kNaN);
                    if (m.nearest < 0) continue;
                    ++matched;
                    dsum += m.distance;
                    dmax = std::isnan(dmax) ? m.distance : std::max(dmax, m.distance);
                    const double da = std::abs(run.angle_differences[i]);
                    amax = std::isnan(amax) ? da : std::max(amax, da);
                }
                f.write_table(g + "/raw_matching", {{"vertex", vertex},
                                                    {"matched", nearest},
                                                    {"match_distance", distance},
                                                    {"match_distance_over_h", over_h},
                                                    {"angle_difference", run.angle_differences}});
            }
            tess.push_back(static_cast<int>(t));
            reg.push_back(static_cast<int>(run.regularizer));
            vertices.push_back(r.unit_mesh.num_vertices());
            h.push_back(r.h_mean);
            support.push_back(s.support);
            clusters.push_back(s.clusters);
            cones_final.push_back(static_cast<int>(r.final_cones.size()));
            angle.push_back(s.absolute_angle / kPi);
            conc.push_back(top_fraction(s, c.concentration_k));
            top1.push_back(top_fraction(s, 1));
            radius.push_back(s.max_cluster_radius / r.h_mean);
            energy.push_back(r.energy_raw);
            energy_final.push_back(r.energy_final);
            objective.push_back(r.objective);
            max_match.push_back(std::isnan(dmax) ? kNaN : dmax / r.h_mean);
            mean_match.push_back(matched ? dsum / matched / r.h_mean : kNaN);
            max_dangle.push_back(amax);
            gap.push_back(r.duality_gap);
            rgap.push_back(r.relative_gap);
            converged.push_back(r.converged);
            seconds.push_back(r.seconds);
        }
    }
    f.write_table("/summary", {{"tessellation", tess},
                               {"regularizer", reg},
                               {"vertices", vertices},
                               {"h_mean", h},
                               {"support", support},
                               {"clusters", clusters},
                               {"cones_final", cones_final},
                               {"abs_angle_sum_over_pi", angle},
                               {"concentration", conc},
                               {"top1_fraction", top1},
                               {"max_cluster_radius_over_h", radius},
                               {"energy_raw", energy},
                               {"energy_final", energy_final},
                               {"objective", objective},
                               {"max_match_distance_over_h", max_match},
                               {"mean_match_distance_over_h", mean_match},
                               {"max_angle_difference", max_dangle},
                               {"duality_gap", gap},
                               {"relative_duality_gap", rgap},
                               {"converged", converged},
                               {"seconds", seconds}});
    f.set_attribute("/summary", "regularizer_names", "0 = measure_norm (variant closed), 1 = l1_function (variant l1-foil)");
    f.set_attribute("/summary", "concentration_k", I(c.concentration_k));
    f.set_attribute("/summary", "description",
                    "one row per (tessellation, regularizer); support: vertices with |mu| > cone_tolerance in the "
                    "convex optimum; concentration: share of sum |mu| in the concentration_k largest entries; "
                    "*_over_h: in mean edge lengths of that tessellation; match columns: raw cones of tessellation 1 "
                    "against those of tessellation 0 for the same regularizer (NaN on tessellation 0)");
    f.close();
}

}  // namespace madcones::problems::study
