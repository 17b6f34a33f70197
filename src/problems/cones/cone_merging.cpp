#include "problems/cones/cone_merging.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "control/state_solve.hpp"

namespace madcones::problems {

fem::Vector control_with_cones(const ConeProblem& p, const std::vector<Cone>& cones, const fem::Vector& reference) {
    fem::Vector mu = reference;
    for (int k = 0; k < p.num_sites(); ++k)
        if (p.site_kind(k) == SiteKind::cone) mu[k] = 0.0;
    for (const Cone& c : cones) {
        const int k = p.site_of_vertex(c.vertex);
        if (k < 0) throw std::logic_error("cone at a vertex without a site");
        mu[k] += c.angle;
    }
    return mu;
}

namespace {

std::string rise_text(double rise, double base) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "merging raises the energy by %.3g (%.2g%% of %.6g)", rise,
                  base > 0 ? 100 * rise / base : 0.0, base);
    return buf;
}

bool several(const ConeCluster& c) { return c.members.size() > 1; }

}  // namespace

MergedState decide_merges(const ConeProblem& problem, const fem::Vector& raw_mu, double raw_energy,
                          std::vector<ConeCluster>& clusters, const MergeOptions& o,
                          const control::StateOperator* state_operator) {
    const control::StateSolver state = state_operator ? control::StateSolver(problem.control_problem(), *state_operator)
                                                      : control::StateSolver(problem.control_problem());
    return decide_merges(
        [&](const std::vector<Cone>& cones, fem::Vector* mu_out, fem::Vector* u_out) {
            fem::Vector mu = control_with_cones(problem, cones, raw_mu);
            fem::Vector u = state.solve(mu);
            const double e = problem.fields(u, fem::Vector::Zero(mu.size()), mu).energy;
            if (mu_out) *mu_out = std::move(mu);
            if (u_out) *u_out = std::move(u);
            return e;
        },
        raw_energy, clusters, o);
}

MergedState decide_merges(const ConfigurationEnergy& energy_of, double raw_energy, std::vector<ConeCluster>& clusters,
                          const MergeOptions& o) {
    const double allowance = o.energy_tolerance * std::max(raw_energy, 0.0) + o.energy_floor;
    // Every cluster apart first: the raw cones, re-solved, as the baseline of the rises.
    for (auto& c : clusters) c.merge = !several(c);
    const double baseline = energy_of(merged_cones(clusters), nullptr, nullptr);

    std::vector<double> rise(clusters.size(), 0.0);
    for (size_t k = 0; k < clusters.size(); ++k) {
        ConeCluster& c = clusters[k];
        if (!several(c)) continue;
        const bool had_unusable = std::any_of(c.angles.begin(), c.angles.end(), [](double a) { return !has_cone_angle(a); });
        if (!has_cone_angle(c.merged.angle) && !had_unusable) {
            c.kept_apart = "the summed angle defect is ≥ 2π (no cone angle left)";
            continue;
        }
        c.merge = true;
        rise[k] = energy_of(merged_cones(clusters), nullptr, nullptr) - baseline;
        c.merge = false;
        if (rise[k] > allowance) c.kept_apart = rise_text(rise[k], raw_energy);
        else rise[k] = std::max(rise[k], 0.0);
    }
    for (size_t k = 0; k < clusters.size(); ++k)
        if (several(clusters[k]) && clusters[k].kept_apart.empty()) clusters[k].merge = true;

    // Rises of separate merges need not add up (their fields overlap): check them together and
    // undo the costliest until the whole configuration is within the allowance.
    MergedState out;
    for (;;) {
        out.cones = merged_cones(clusters);
        const double e = energy_of(out.cones, &out.mu, &out.u);
        if (e - raw_energy <= allowance) break;
        int worst = -1;
        for (size_t k = 0; k < clusters.size(); ++k)
            if (several(clusters[k]) && clusters[k].merge && (worst < 0 || rise[k] > rise[worst])) worst = static_cast<int>(k);
        if (worst < 0) break;  // nothing merged: the raw cones themselves
        clusters[worst].merge = false;
        clusters[worst].kept_apart = "merged together with the others, the energy rises by more than the tolerance";
    }
    return out;
}

}  // namespace madcones::problems
