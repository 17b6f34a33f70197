// Source placement (doc/source-placement.md) on a sequence of mesh levels: a Gmsh mesh of
// the square [-1/2, 1/2]² (or the unit disc) with target edge length h, then uniform
// refinements. Prints one Markdown table row per level (the tables of
// doc/source-placement.md), with the active-point solver's counts and objective beside SSN's; --verbose adds the snapped truth and every recovered cluster,
// --history every Newton iteration.
//
//   source_placement_levels [--shape square|disc] [--h 0.1] [--levels 3] [--alpha 1e-4]
//                           [--noise 0] [--gamma-ratio 10] [--saddle-ratio 0.1] [--verbose] [--history]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "control/active_point.hpp"
#include "control/cholmod_backend.hpp"
#include "control/semismooth_newton.hpp"
#include "fem/refinement.hpp"
#include "io/gmsh_shapes.hpp"
#include "problems/source_placement.hpp"

using namespace madcones;

namespace {

// The configuration of doc/source-placement.md and tests/problems_source.
const std::vector<problems::PointSource> kTruth = {
    {{-0.2, -0.15}, 1.0},
    {{0.2, 0.1}, 0.8},
    {{-0.05, 0.25}, -0.6},
};

double max_edge_length(const fem::MeshGeometry& geo) {
    double h = 0;
    const auto& P = geo.mesh().positions;
    for (const fem::Edge& e : geo.topology().edges()) h = std::max(h, (P.row(e.v0) - P.row(e.v1)).norm());
    return h;
}

int usage(const char* argv0) {
    std::fprintf(stderr,
                 "usage: %s [--shape square|disc] [--h H] [--levels N] [--alpha A] [--noise S] [--gamma-ratio R] "
                 "[--saddle-ratio Q] [--density-regularization] [--verbose] [--history]\n",
                 argv0);
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    std::string shape = "square";
    double h0 = 0.1, alpha = 1e-4, noise = 0, ratio = 10, saddle = 0.1;
    int levels = 3;
    bool verbose = false, history = false, density = false;
    for (int i = 1; i < argc; ++i) {
        const bool has_value = i + 1 < argc;
        if (!std::strcmp(argv[i], "--verbose")) verbose = true;
        else if (!std::strcmp(argv[i], "--density-regularization")) density = true;
        else if (!std::strcmp(argv[i], "--history")) history = true;
        else if (!has_value) return usage(argv[0]);
        else if (!std::strcmp(argv[i], "--shape")) shape = argv[++i];
        else if (!std::strcmp(argv[i], "--h")) h0 = std::atof(argv[++i]);
        else if (!std::strcmp(argv[i], "--levels")) levels = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--alpha")) alpha = std::atof(argv[++i]);
        else if (!std::strcmp(argv[i], "--noise")) noise = std::atof(argv[++i]);
        else if (!std::strcmp(argv[i], "--gamma-ratio")) ratio = std::atof(argv[++i]);
        else if (!std::strcmp(argv[i], "--saddle-ratio")) saddle = std::atof(argv[++i]);
        else return usage(argv[0]);
    }
    if ((shape != "square" && shape != "disc") || !(h0 > 0) || levels < 1 || !(alpha > 0) || !(ratio > 1))
        return usage(argv[0]);
    const bool disc = shape == "disc";
    fem::SurfaceMesh mesh = disc ? io::generate_disk(1.0, h0) : io::generate_rectangle(1.0, 1.0, h0);
    const auto project = disc ? fem::disk_boundary_projection(1.0) : fem::SurfaceProjection{};

    control::SolverOptions options;  // the engine's defaults, except for --gamma-ratio
    if (ratio != 10) {
        options.gammas.clear();
        for (double g = 1.0; g >= 1e-10 * (1 - 1e-9); g /= ratio) options.gammas.push_back(g);
    }

    std::printf("%s (Gmsh h = %g), alpha = %g, noise = %g, gamma = 1 ... 1e-10 by factors of %g; truth:", shape.c_str(),
                h0, alpha, noise, ratio);
    for (const auto& s : kTruth) std::printf(" %+.1f at (%.2f, %.2f)", s.weight, s.position.x(), s.position.y());
    std::printf("\n\n| level | h (max edge) | vertices (interior) | Newton steps per γ + Stage II | max per γ | linear solves "
                "| objective | rel. gap | KKT residual | recovered: mass @ centroid [distance to truth] | extra clusters (mass) "
                "| pdap: outer it., right-hand sides, rel. objective diff. |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int level = 0; level < levels; ++level) {
        const fem::Topology top(mesh.triangles, mesh.num_vertices());
        const fem::MeshGeometry geo(mesh, top);
        const fem::Vector y_d = problems::SourcePlacement::target_from_sources(geo, kTruth, noise);
        const problems::SourcePlacement sp(geo, y_d, alpha);
        control::CholmodBackend backend;
        // --density-regularization: Moreau–Yosida term on the density μ/M (mesh-independent γ).
        control::ControlProblem cp = sp.control_problem();
        if (density) cp.regularization_weight = cp.W.cwiseInverse();
        const control::SolveResult r = control::solve(cp, backend, options);
        // The active-point solver on the same problem (engine.md §10): the same optimum.
        const control::SolveResult ap = control::solve_active_point(cp);
        const double ap_diff = std::abs(ap.certificate.primal - r.certificate.primal) / std::abs(r.certificate.primal);

        std::string steps;
        int max_steps = 0;
        const auto per_stage = problems::newton_steps_per_stage(r);
        for (size_t k = 0; k < per_stage.size(); ++k) {
            const auto& s = per_stage[k];
            // A Stage II attempt followed by more stages failed (the safeguard then added a γ).
            const bool failed_attempt = s.stage == 2 && k + 1 < per_stage.size();
            if (failed_attempt) steps += " (II: " + std::to_string(s.steps) + "✗)";
            else {
                steps += s.stage == 2 ? " + " : steps.empty() ? "" : " ";
                steps += std::to_string(s.steps);
            }
            if (s.stage == 1) max_steps = std::max(max_steps, s.steps);
        }
        // Each true source takes the nearest unclaimed cluster of its sign; the rest are extra.
        auto clusters = sp.recovered_sources(r, 0.0, saddle);
        std::vector<char> used(clusters.size(), 0);
        std::string found;
        for (const auto& t : kTruth) {
            int best = -1;
            double d = INFINITY;
            for (size_t k = 0; k < clusters.size(); ++k)
                if (!used[k] && (clusters[k].weight > 0) == (t.weight > 0) && (clusters[k].position - t.position).norm() < d) {
                    d = (clusters[k].position - t.position).norm();
                    best = static_cast<int>(k);
                }
            char buf[128];
            if (best < 0) std::snprintf(buf, sizeof buf, "%snone", found.empty() ? "" : "; ");
            else {
                used[best] = 1;
                const auto& c = clusters[best];
                std::snprintf(buf, sizeof buf, "%s%+.4f @ (%.3f, %.3f) [%.3f]", found.empty() ? "" : "; ", c.weight,
                              c.position.x(), c.position.y(), d);
            }
            found += buf;
        }
        int extra = 0;
        double extra_mass = 0;
        for (size_t k = 0; k < clusters.size(); ++k)
            if (!used[k]) ++extra, extra_mass += std::abs(clusters[k].weight);
        const auto& c = r.certificate;
        std::printf("| %d | %.4f | %d (%d) | %s | %d | %d | %.6e | %.1e | %.1e | %s | %d (%.1e) | %d, %d, %.1e%s |\n", level,
                    max_edge_length(geo), mesh.num_vertices(), sp.partition().num_interior(), steps.c_str(), max_steps,
                    r.linear_solves, c.primal, c.relative_gap(), c.kkt_residual(), found.c_str(), extra, extra_mass,
                    ap.outer_iterations, ap.rhs_solves, ap_diff, ap.converged ? "" : " NOT CONVERGED");
        if (verbose) {
            std::printf("    converged %d, %.3f s (%.3f s in the backend), tracking %.6e, total variation %.6f\n",
                        int(r.converged), r.seconds, r.solve_seconds, sp.tracking_error(r), sp.total_variation(r));
            // With the support fixed at the snapped vertices, optimality gives the masses
            // w − α Γ⁻¹ sign(w), Γ_jk = ⟨G_j, G_k⟩_M the Gram matrix of the sources' states.
            const auto snapped = problems::SourcePlacement::snap(geo, kTruth);
            const int k = static_cast<int>(snapped.size());
            std::vector<fem::Vector> G;
            for (auto s : snapped) {
                s.weight = 1.0;
                G.push_back(problems::SourcePlacement::state_of(geo, {s}));
            }
            Eigen::MatrixXd gram(k, k);
            Eigen::VectorXd sign(k);
            for (int i = 0; i < k; ++i) {
                sign[i] = snapped[i].weight > 0 ? 1 : -1;
                for (int j = 0; j < k; ++j) gram(i, j) = G[i].dot(geo.lumped_mass().cwiseProduct(G[j]));
            }
            const Eigen::VectorXd loss = alpha * gram.ldlt().solve(sign);
            for (int i = 0; i < k; ++i) {
                const auto& s = snapped[i];
                std::printf("    truth %+.2f snapped to vertex %d at (%.4f, %.4f), %.4f away; ‖G‖² = %.3e, "
                            "fixed-support mass %+.4f\n",
                            s.weight, s.vertex, s.position.x(), s.position.y(), s.snap_distance, gram(i, i),
                            s.weight - loss[i]);
            }
            for (const auto& k : clusters)
                std::printf("    cluster %+.6f @ (%.4f, %.4f), peak %+.6f at vertex %d, %zu vertices\n", k.weight,
                            k.position.x(), k.position.y(), k.peak_weight, k.vertex, k.vertices.size());
        }
        if (history)
            for (const auto& h : r.history)
                std::printf("    stage %d γ %.0e it %2d  r_state %.2e r_adj %.2e r_ctrl %.2e  |A+| %d |A-| %d changes %d  "
                            "step %.2e length %.3g\n",
                            h.stage, h.gamma, h.iteration, h.r_state, h.r_adjoint, h.r_control, h.num_positive,
                            h.num_negative, h.changes, h.step_norm, h.step_length);
        if (level + 1 < levels) mesh = fem::refine_uniformly(mesh, top, project).mesh;
    }
    return 0;
}
