#include "problems/study/solve_record.hpp"

#include <algorithm>

#include "fem/topology.hpp"

namespace madcones::problems::study {

std::vector<GammaIterations> newton_steps_per_gamma(const std::vector<control::IterationRecord>& history) {
    std::vector<GammaIterations> out;
    for (size_t k = 0; k < history.size(); ++k) {
        const auto& r = history[k];
        const bool starts = k == 0 || r.iteration == 0 || r.stage != history[k - 1].stage ||
                            r.gamma != history[k - 1].gamma;
        if (starts) out.push_back({r.stage, r.stage == 2 ? 0.0 : r.gamma, 0});
        out.back().newton_steps += r.step_length > 0;
    }
    return out;
}

Points cone_positions(const std::vector<LocatedCone>& cones) {
    Points p(static_cast<Eigen::Index>(cones.size()), 3);
    for (size_t i = 0; i < cones.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = cones[i].position.transpose();
    return p;
}

namespace {

std::vector<LocatedCone> locate(const std::vector<Cone>& cones, const fem::SurfaceMesh& mesh) {
    std::vector<LocatedCone> out;
    for (const auto& c : cones) out.push_back({c.vertex, c.angle, mesh.positions.row(c.vertex).transpose()});
    return out;
}

}  // namespace

SolveRecord make_solve_record(fem::SurfaceMesh unit_mesh, double length_scale, const ConeResult& r, double seconds) {
    SolveRecord s;
    {
        const fem::Topology top(unit_mesh.triangles, unit_mesh.num_vertices());
        s.h_mean = fem::MeshGeometry(unit_mesh, top).mean_edge_length();
    }
    s.length_scale = length_scale;
    s.lambda = r.lambda;
    s.variant = r.variant;
    s.backend = r.solve.backend;
    s.per_gamma = newton_steps_per_gamma(r.solve.history);
    for (const auto& g : s.per_gamma) {
        if (g.stage == 2)
            s.stage2_iterations += g.newton_steps;
        else
            s.max_newton_per_gamma = std::max(s.max_newton_per_gamma, g.newton_steps);
    }
    s.linear_solves = r.solve.linear_solves;
    s.solver = r.solve.solver;
    s.outer_iterations = r.solve.outer_iterations;
    s.factorizations = r.solve.factorizations;
    s.rhs_solves = r.solve.rhs_solves;
    s.reoptimization_linear_solves = r.reoptimization_linear_solves;
    s.rejected_gammas = r.solve.rejected_gammas;
    s.schedule_extensions = r.solve.schedule_extensions;
    const auto& c = r.solve.certificate;
    s.objective = c.primal;
    s.duality_gap = c.gap;
    s.relative_gap = c.relative_gap();
    s.kkt_residual = c.kkt_residual();
    s.converged = r.solve.converged;
    s.energy_raw = r.raw.energy;
    s.absolute_angle_raw = r.raw.absolute_angle;
    const auto& fin = r.final_configuration();
    s.energy_final = fin.energy;
    s.absolute_angle_final = fin.absolute_angle;
    s.raw_cones = locate(r.raw.cones, unit_mesh);
    s.final_cones = locate(fin.cones, unit_mesh);
    s.seconds = seconds;
    s.unit_mesh = std::move(unit_mesh);
    return s;
}

void match_consecutive(std::vector<SolveRecord>& records) {
    for (size_t k = 1; k < records.size(); ++k)
        records[k].matches = match_nearest(cone_positions(records[k].final_cones), cone_positions(records[k - 1].final_cones));
}

}  // namespace madcones::problems::study
