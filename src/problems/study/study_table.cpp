#include "problems/study/study_table.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace madcones::problems::study {

namespace {

template <class... Args>
std::string format(const char* fmt, Args... args) {
    const int n = std::snprintf(nullptr, 0, fmt, args...);
    std::string s(static_cast<size_t>(n) + 1, '\0');
    std::snprintf(s.data(), s.size(), fmt, args...);
    s.pop_back();
    return s;
}

double max_distance(const SolveRecord& r) {
    double d = NAN;
    for (const auto& m : r.matches)
        if (m.nearest >= 0) d = std::isnan(d) ? m.distance : std::max(d, m.distance);
    return d;
}

std::string rate(const RateFit& f) {
    return std::isnan(f.rate) ? std::string("n/a (needs 2 nonzero differences)")
                              : format("%.2f (%d differences)", f.rate, f.points);
}

}  // namespace

std::string format_level_line(int k, const SolveRecord& r) {
    return format("  level %d  %7d vertices  h %.4f  Stage II %d  solves %d  max Newton/γ %d  objective %.10g  cones %zu → %zu"
                  "  gap %.1e  %.2f s%s",
                  k, r.unit_mesh.num_vertices(), r.h_mean, r.stage2_iterations, r.linear_solves, r.max_newton_per_gamma,
                  r.objective, r.raw_cones.size(), r.final_cones.size(), r.duality_gap, r.seconds,
                  r.converged ? "" : "  NOT CONVERGED");
}

std::string format_level_table(const LevelStudy& study) {
    const auto& L = study.levels;
    std::string s = format("%5s %9s %8s %8s %8s %7s %6s %9s %16s %9s %14s %11s %9s %9s %8s\n", "level", "h", "V", "F",
                           "StageII", "solves", "outer", "maxN/γ", "objective", "|ΔO|", "energy_final", "cones", "max_move", "gap",
                           "seconds");
    for (size_t k = 0; k < L.size(); ++k) {
        const auto& r = L[k];
        const double d = k > 0 ? std::abs(r.objective - L[k - 1].objective) : NAN;
        s += format("%5zu %9.5f %8d %8d %8d %7d %6d %9d %16.10f %9.2e %14.10f %5zu/%-5zu %9.2e %9.1e %8.2f%s\n", k, r.h_mean,
                    r.unit_mesh.num_vertices(), r.unit_mesh.num_triangles(), r.stage2_iterations, r.linear_solves,
                    r.outer_iterations, r.max_newton_per_gamma, r.objective, d, r.energy_final, r.raw_cones.size(), r.final_cones.size(),
                    max_distance(r), r.duality_gap, r.seconds, r.converged ? "" : "  NOT CONVERGED");
    }
    const auto& m = study.summary;
    s += "  |ΔO| = |O_k − O_{k−1}|; cones raw/final; max_move: largest distance from a final cone to the nearest\n"
         "  final cone of the previous level (unit-area mesh)\n";
    s += "  observed rate p (|x_k − x_{k+1}| ≈ C h_k^p): objective " + rate(m.objective_rate) + ", energy " +
         rate(m.energy_rate) + ", final energy " + rate(m.energy_final_rate) + "\n";
    s += format("  spread (max − min)/min over the levels: Stage II %.0f%%, linear solves %.0f%%, outer iterations %.0f%%, "
                "max Newton/γ %.0f%%\n",
                100 * m.stage2_spread, 100 * m.linear_solves_spread, 100 * m.outer_iterations_spread, 100 * m.max_newton_spread);
    s += std::string("  successive objective differences ") +
         (m.objective_differences_decrease ? "decrease" : "do NOT decrease") + "\n";
    return s;
}

std::string format_sweep_line(int k, const SolveRecord& r) {
    return format("  λ %-8g (%d)  cones %zu → %zu  total angle %.4gπ  energy %.10g  objective %.10g  solves %d  %.2f s%s",
                  r.lambda, k, r.raw_cones.size(), r.final_cones.size(), r.absolute_angle_final / std::numbers::pi,
                  r.energy_final, r.objective, r.linear_solves, r.seconds, r.converged ? "" : "  NOT CONVERGED");
}

std::string format_sweep_table(const LambdaSweep& sweep) {
    std::string s = format("%10s %10s %11s %11s %14s %14s %16s %7s %9s %8s\n", "lambda", "cones_raw", "cones_final",
                           "angle/π", "energy_raw", "energy_final", "objective", "solves", "gap", "seconds");
    for (const auto& r : sweep.solves)
        s += format("%10g %10zu %11zu %11.5f %14.10f %14.10f %16.10f %7d %9.1e %8.2f%s\n", r.lambda, r.raw_cones.size(),
                    r.final_cones.size(), r.absolute_angle_final / std::numbers::pi, r.energy_raw, r.energy_final,
                    r.objective, r.linear_solves, r.duality_gap, r.seconds, r.converged ? "" : "  NOT CONVERGED");
    s += "  angle/π: total |angle| of the final cones over π\n";
    return s;
}

std::string format_comparison_line(int t, ComparedRegularizer reg, const SolveRecord& r) {
    return format("  tessellation %d  %-12s  %7d vertices  support %zu  energy %.8g  objective %.10g  gap %.1e  %.2f s%s", t,
                  regularizer_key(reg).c_str(), r.unit_mesh.num_vertices(), r.raw_cones.size(), r.energy_raw, r.objective,
                  r.duality_gap, r.seconds, r.converged ? "" : "  NOT CONVERGED");
}

std::string format_comparison_table(const RegularizerComparison& c) {
    const int k = c.concentration_k;
    std::string s = format("%4s %-12s %7s %8s %8s %8s %9s %9s %12s %14s %9s %9s %9s %9s\n", "tess", "regularizer", "V", "h",
                           "support", "clusters", format("top%d", k).c_str(), "radius/h", "energy_raw", "objective",
                           "max_d/h", "mean_d/h", "max_dφ", "gap");
    for (size_t t = 0; t < c.runs.size(); ++t)
        for (const auto& run : c.runs[t]) {
            const auto& r = run.record;
            double dmax = NAN, dsum = 0, amax = NAN;
            int n = 0;
            for (size_t i = 0; i < run.raw_matches.size(); ++i) {
                const auto& m = run.raw_matches[i];
                if (m.nearest < 0) continue;
                dmax = std::isnan(dmax) ? m.distance : std::max(dmax, m.distance);
                dsum += m.distance;
                ++n;
                const double da = std::abs(run.angle_differences[i]);
                amax = std::isnan(amax) ? da : std::max(amax, da);
            }
            s += format("%4zu %-12s %7d %8.5f %8d %8d %9.4f %9.2f %12.8f %14.10f %9.2f %9.2f %9.2e %9.1e%s\n", t,
                        regularizer_key(run.regularizer).c_str(), r.unit_mesh.num_vertices(), r.h_mean, run.support.support,
                        run.support.clusters, top_fraction(run.support, k), run.support.max_cluster_radius / r.h_mean,
                        r.energy_raw, r.objective, dmax / r.h_mean, n ? dsum / n / r.h_mean : NAN, amax, r.duality_gap,
                        r.converged ? "" : "  NOT CONVERGED");
        }
    s += format("  support: vertices with |μ| > tolerance; top%d: share of Σ|μ| in the %d largest entries (%d = the\n"
                "  measure norm's clusters on tessellation 0); radius/h: largest distance of a support vertex from its\n"
                "  cluster's merged cone; max_d/h, mean_d/h, max_dφ: support of tessellation 1 matched by nearest point to\n"
                "  that of tessellation 0 (distances in mean edge lengths of tessellation 1)\n",
                k, k, k);
    return s;
}

}  // namespace madcones::problems::study
