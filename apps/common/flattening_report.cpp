#include "apps/common/flattening_report.hpp"

namespace madcones::app {

void print_flattening_line(std::FILE* out, const FlatteningOutcome& f) {
    if (!f.attempted()) return;
    if (!f.flattening) {
        std::fprintf(out, "  flattening  NOT POSSIBLE: %s\n", f.error.c_str());
        return;
    }
    const auto& s = f.flattening->stats;
    std::fprintf(out,
                 "  flattening  %d UV vertices, %d seam edges, log area RMS %.4g (std %.4g, max %.4g), σ₁/σ₂ mean %.4g "
                 "(max %.4g), %.3f s\n",
                 s.wedges, s.seam_edges, s.log_area_rms, s.log_area_std, s.log_area_max, s.qc_mean, s.qc_max, s.seconds);
    if (!s.valid) std::fprintf(out, "              NOT VALID: %s\n", s.problem.c_str());
}

void warn_invalid_flattening(const FlatteningOutcome& f, const std::string& app, const std::string& where) {
    if (!f.error.empty())
        std::fprintf(stderr, "%s: warning: %s: no flattening with these cones: %s\n", app.c_str(), where.c_str(), f.error.c_str());
    else if (f.flattening && !f.flattening->stats.valid)
        std::fprintf(stderr, "%s: warning: %s: the flattening is not valid: %s (written anyway; uv_valid false)\n", app.c_str(),
                     where.c_str(), f.flattening->stats.problem.c_str());
}

void add_flattening_keys(JsonObject& j, const FlatteningOutcome& f) {
    if (!f.attempted()) return;
    if (!f.flattening) {
        j.add("uv_valid", false).add("uv_problem", f.error);
        return;
    }
    const auto& s = f.flattening->stats;
    j.add("uv_valid", s.valid)
        .add("uv_problem", s.problem)
        .add("uv_flipped", s.flipped)
        .add("uv_vertices", s.wedges)
        .add("uv_seam_edges", s.seam_edges)
        .add("uv_log_area_rms", s.log_area_rms)
        .add("uv_log_area_std", s.log_area_std)
        .add("uv_log_area_max", s.log_area_max)
        .add("uv_qc_rms", s.qc_rms)
        .add("uv_qc_mean", s.qc_mean)
        .add("uv_qc_max", s.qc_max)
        .add("uv_seam_mismatch", s.seam_mismatch)
        .add("uv_angle_error", s.angle_error)
        .add("uv_cone_angle_error", s.cone_angle_error)
        .add("uv_method", s.method)
        .add("uv_untangled", s.untangled)
        .add("uv_newton_iterations", s.newton_iterations)
        .add("uv_degenerate", s.degenerate)
        .add("uv_seconds", s.seconds);
}

void add_flattening_totals(JsonObject& j, const std::vector<FlatteningOutcome>& parts) {
    if (parts.empty() || !parts.front().attempted()) return;
    bool valid = true;
    int flipped = 0, seams = 0;
    double seconds = 0;
    for (const auto& p : parts) {
        valid &= p.flattening && p.flattening->stats.valid;
        if (!p.flattening) continue;
        flipped += p.flattening->stats.flipped;
        seams += p.flattening->stats.seam_edges;
        seconds += p.flattening->stats.seconds;
    }
    j.add("uv_valid", valid).add("uv_flipped", flipped).add("uv_seam_edges", seams).add("uv_seconds", seconds);
}

}  // namespace madcones::app
