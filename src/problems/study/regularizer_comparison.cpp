#include "problems/study/regularizer_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fem/topology.hpp"
#include "problems/cones/cone_extraction.hpp"

namespace madcones::problems::study {

std::string regularizer_key(ComparedRegularizer r) {
    return r == ComparedRegularizer::measure_norm ? "measure_norm" : "l1_function";
}

std::string regularizer_variant(ComparedRegularizer r) {
    return r == ComparedRegularizer::measure_norm ? "closed" : "l1-foil";
}

StudySolverOptions options_for(ComparedRegularizer r, const StudySolverOptions& options) {
    StudySolverOptions o = options;
    o.variant = regularizer_variant(r);
    // The reduced backends assume B = I; "auto" resolves to the unreduced one for the foil.
    if (r == ComparedRegularizer::l1_function) o.backend = "auto";
    return o;
}

double top_fraction(const SupportSummary& s, int k) {
    if (s.top_fraction.empty() || k < 1) return std::numeric_limits<double>::quiet_NaN();
    return s.top_fraction[static_cast<size_t>(std::min<int>(k, static_cast<int>(s.top_fraction.size())) - 1)];
}

SupportSummary summarize_support(const SolveRecord& r) {
    SupportSummary s;
    s.support = static_cast<int>(r.raw_cones.size());
    std::vector<double> magnitude;
    std::vector<Cone> cones;
    for (const auto& c : r.raw_cones) {
        magnitude.push_back(std::abs(c.angle));
        cones.push_back({c.vertex, c.angle});
    }
    std::sort(magnitude.begin(), magnitude.end(), std::greater<>());
    for (double m : magnitude) s.absolute_angle += m;
    double running = 0;
    for (double m : magnitude) {
        running += m;
        s.top_fraction.push_back(s.absolute_angle > 0 ? running / s.absolute_angle : 1.0);
    }
    const fem::Topology top(r.unit_mesh.triangles, r.unit_mesh.num_vertices());
    const fem::MeshGeometry geo(r.unit_mesh, top);
    const auto clusters = cluster_cones(cones, geo);
    s.clusters = static_cast<int>(clusters.size());
    for (const auto& cl : clusters) {
        const Eigen::Vector3d centre = r.unit_mesh.positions.row(cl.merged.vertex).transpose();
        for (int v : cl.members)
            s.max_cluster_radius =
                std::max(s.max_cluster_radius, (r.unit_mesh.positions.row(v).transpose() - centre).norm());
    }
    return s;
}

RegularizerComparison run_regularizer_comparison(std::vector<StudyLevel> tessellations, const StudySolverOptions& options,
                                                 const ComparisonProgress& progress) {
    if (tessellations.size() != 2) throw std::invalid_argument("the regularizer comparison needs exactly two tessellations");
    RegularizerComparison out;
    out.tessellations = std::move(tessellations);
    out.runs.resize(2);
    for (int t = 0; t < 2; ++t) {
        if (!fem::Topology(out.tessellations[t].mesh.triangles, out.tessellations[t].mesh.num_vertices()).is_closed())
            throw std::invalid_argument("the regularizer comparison needs a closed surface (the L¹-function foil is closed only)");
        for (size_t k = 0; k < kComparedRegularizers.size(); ++k) {
            const ComparedRegularizer reg = kComparedRegularizers[k];
            if (progress) progress(t, reg, nullptr);
            RegularizerRun& run = out.runs[t][k];
            run.regularizer = reg;
            run.record = solve_mesh(out.tessellations[t].mesh, options_for(reg, options));
            run.record.target_h = out.tessellations[t].target_h;
            run.support = summarize_support(run.record);
            if (progress) progress(t, reg, &run.record);
        }
    }
    // Raw cones (the convex optimum's support) of tessellation 1 against tessellation 0: for the
    // measure norm these are the cones; for the L¹ function, how far its regions moved.
    for (size_t k = 0; k < kComparedRegularizers.size(); ++k) {
        RegularizerRun& fine = out.runs[1][k];
        const RegularizerRun& coarse = out.runs[0][k];
        fine.raw_matches = match_nearest(cone_positions(fine.record.raw_cones), cone_positions(coarse.record.raw_cones));
        fine.record.matches =
            match_nearest(cone_positions(fine.record.final_cones), cone_positions(coarse.record.final_cones));
        for (size_t i = 0; i < fine.record.raw_cones.size(); ++i) {
            const int j = fine.raw_matches[i].nearest;
            fine.angle_differences.push_back(j < 0 ? std::numeric_limits<double>::quiet_NaN()
                                                   : fine.record.raw_cones[i].angle - coarse.record.raw_cones[j].angle);
        }
    }
    out.concentration_k = std::max(1, out.runs[0][0].support.clusters);
    return out;
}

}  // namespace madcones::problems::study
