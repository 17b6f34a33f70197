#include "problems/cones/distributed_cone_solver.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include "control/distributed_responses.hpp"

namespace madcones::problems {

namespace {

using control::DistributedLayout;

// The cone vertices' positions and the edges among them, from the ranks that own them.
// `control_of_vertex` maps each cone vertex (input numbering) to its control (global).
ConeGraph gather_cone_graph(const std::vector<Cone>& cones, const std::unordered_map<int, int>& control_of_vertex,
                            const DistributedConeProblem& problem, const fem::DistributedMesh& mesh) {
    const DistributedLayout& layout = problem.control.layout;
    std::unordered_map<int, int> local_cone;  // local vertex → its cone vertex (input), owned cones only
    for (const Cone& c : cones) {
        const int g = control_of_vertex.at(c.vertex);
        if (layout.owns(g)) local_cone[problem.vertex_of_control[g - layout.first()]] = c.vertex;
    }
    std::unordered_map<int, std::vector<int>> ring;  // owned cone vertex (input) → cone neighbours (input)
    std::unordered_map<int, char> is_cone;
    for (const Cone& c : cones) is_cone[c.vertex] = 1;
    // One pass over the local triangles: the edges at owned cone vertices (all of theirs are here).
    for (int t = 0; t < mesh.local.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c) {
            const auto it = local_cone.find(mesh.local.triangles(t, c));
            if (it == local_cone.end()) continue;
            for (int w : {mesh.local.triangles(t, (c + 1) % 3), mesh.local.triangles(t, (c + 2) % 3)})
                if (is_cone.count(mesh.input[w])) ring[it->second].push_back(mesh.input[w]);
        }
    std::vector<int> ints;        // per owned cone: vertex, count, neighbours…
    std::vector<double> doubles;  // per owned cone: x, y, z
    for (const auto& [k, v] : local_cone) {
        auto& r = ring[v];
        std::sort(r.begin(), r.end());
        r.erase(std::unique(r.begin(), r.end()), r.end());
        ints.push_back(v);
        ints.push_back(static_cast<int>(r.size()));
        ints.insert(ints.end(), r.begin(), r.end());
        for (int d = 0; d < 3; ++d) doubles.push_back(mesh.local.positions(k, d));
    }
    const std::vector<int> all_ints = DistributedLayout::all_gather(ints);
    const std::vector<double> all_doubles = DistributedLayout::all_gather(doubles);
    std::map<int, std::pair<Eigen::RowVector3d, std::vector<int>>> by_vertex;
    for (size_t i = 0, j = 0; i < all_ints.size(); j += 3) {
        const int v = all_ints[i], count = all_ints[i + 1];
        by_vertex[v] = {Eigen::RowVector3d(all_doubles[j], all_doubles[j + 1], all_doubles[j + 2]),
                        std::vector<int>(all_ints.begin() + static_cast<long>(i) + 2, all_ints.begin() + static_cast<long>(i) + 2 + count)};
        i += 2 + static_cast<size_t>(count);
    }
    ConeGraph g;
    std::unordered_map<int, int> entry;
    for (const auto& [v, data] : by_vertex) {
        entry[v] = static_cast<int>(g.vertex.size());
        g.vertex.push_back(v);
    }
    g.positions.resize(static_cast<Eigen::Index>(g.vertex.size()), 3);
    g.ring.resize(g.vertex.size());
    int k = 0;
    for (const auto& [v, data] : by_vertex) {
        g.positions.row(k) = data.first;
        for (int w : data.second) g.ring[k].push_back(entry.at(w));
        ++k;
    }
    return g;
}

}  // namespace

DistributedConeResult solve_cones_distributed(const DistributedConeProblem& problem, const fem::DistributedMesh& mesh,
                                              const ConeSolveOptions& options) {
    const control::DistributedControlProblem& cp = problem.control;
    const DistributedLayout& layout = cp.layout;
    DistributedConeResult r;
    r.variant = problem.variant;
    control::DistributedResponses responses(layout, *cp.A, cp.W, cp.f, cp.kernel);
    control::ActivePointOptions ap;
    ap.monitor = options.solver.monitor;
    r.solve = control::solve_active_point_distributed(cp, ap, &responses);
    auto energy = [&](const fem::Vector& u) { return 0.5 * layout.sum(u.dot(cp.W.cwiseProduct(u))); };

    // The controls' vertices in the whole mesh's numbering, for the atoms (every rank); the
    // atoms at boundary sites (a free boundary's curvature) are not cones.
    fem::Vector input_of_control(layout.owned()), is_boundary_site(layout.owned());
    for (int c = 0; c < layout.owned(); ++c) {
        input_of_control[c] = mesh.input[problem.vertex_of_control[c]];
        is_boundary_site[c] = problem.boundary_site[c];
    }
    const fem::Vector atom_vertex = layout.values_at(r.solve.atoms, input_of_control);
    const fem::Vector atom_on_boundary = layout.values_at(r.solve.atoms, is_boundary_site);
    std::unordered_map<int, int> control_of_vertex;
    std::vector<int> boundary_atoms;
    for (size_t a = 0; a < r.solve.atoms.size(); ++a) {
        if (atom_on_boundary[static_cast<Eigen::Index>(a)] != 0.0) {
            boundary_atoms.push_back(r.solve.atoms[a]);
            continue;
        }
        const int v = static_cast<int>(atom_vertex[static_cast<Eigen::Index>(a)]);
        control_of_vertex[v] = r.solve.atoms[a];
        if (std::abs(r.solve.weights[static_cast<Eigen::Index>(a)]) > options.cone_tolerance)
            r.raw.push_back({v, r.solve.weights[static_cast<Eigen::Index>(a)]});
    }
    std::sort(r.raw.begin(), r.raw.end(), [](const Cone& a, const Cone& b) { return a.vertex < b.vertex; });
    r.raw_energy = energy(r.solve.u);
    r.clusters = cluster_cones(r.raw, gather_cone_graph(r.raw, control_of_vertex, problem, mesh), options.merge.radius);
    r.final_u = r.solve.u;
    if (!r.solve.converged) {
        r.merged = r.raw;
        r.merged_energy = r.raw_energy;
        r.reoptimization_note = "the convex solve did not converge";
        for (auto& c : r.clusters) c.merge = c.members.size() == 1;
        return r;
    }

    // Merged cones: every cone site at its cones' summed angle, the boundary's curvature as
    // the optimum had it (control_with_cones), the state re-solved.
    auto control_of = [&](const std::vector<Cone>& cones) {
        fem::Vector mu = fem::Vector::Zero(layout.owned());
        for (int i = 0; i < layout.owned(); ++i)
            if (problem.boundary_site[i]) mu[i] = r.solve.mu[i];
        for (const Cone& c : cones) {
            const int g = control_of_vertex.at(c.vertex);
            if (layout.owns(g)) mu[g - layout.first()] += c.angle;
        }
        return mu;
    };
    const MergedState merged = decide_merges(
        [&](const std::vector<Cone>& cones, fem::Vector* mu_out, fem::Vector* u_out) {
            fem::Vector mu = control_of(cones);
            fem::Vector u = responses.state(mu);
            const double e = energy(u);
            if (mu_out) *mu_out = std::move(mu);
            if (u_out) *u_out = std::move(u);
            return e;
        },
        r.raw_energy, r.clusters, options.merge);
    r.merged = merged.cones;
    r.merged_energy = energy(merged.u);
    r.final_u = merged.u;
    if (!options.reoptimize) {
        r.reoptimization_note = "disabled";
        return r;
    }

    // Re-optimised angles on the merged support: no cost there, every other cone site pinned
    // at 0, the boundary's terms as posed (ConeProblem::restricted_to_support), on the same
    // factorisation.
    std::vector<int> support;
    for (const Cone& c : r.merged) support.push_back(control_of_vertex.at(c.vertex));
    auto solve_on = [&](const std::vector<int>& capped) {
        control::DistributedControlProblem restricted = cp;
        std::vector<char> keep(layout.owned(), 0), cap(layout.owned(), 0);
        for (int g : support)
            if (layout.owns(g)) keep[g - layout.first()] = 1;
        for (int g : capped)
            if (layout.owns(g)) cap[g - layout.first()] = 1;
        for (int i = 0; i < layout.owned(); ++i) {
            if (problem.boundary_site[i]) continue;
            restricted.cost[i] = 0.0;
            if (!keep[i]) restricted.lower[i] = restricted.upper[i] = 0.0;
            if (cap[i]) {
                restricted.upper[i] = std::min(restricted.upper[i], kUsableAngleCap);
                restricted.lower[i] = std::min(restricted.lower[i], restricted.upper[i]);
            }
        }
        std::vector<int> start = support;
        start.insert(start.end(), boundary_atoms.begin(), boundary_atoms.end());
        control::DistributedSolveResult s = control::solve_active_point_distributed(restricted, {}, &responses, start);
        if (!s.converged) throw control::CollectiveFailure("re-optimisation did not converge");
        return s;
    };
    try {
        control::DistributedSolveResult s = solve_on({});
        auto cones_of = [&](const control::DistributedSolveResult& sol) {
            const fem::Vector angles = layout.values_at(support, sol.mu);
            std::vector<Cone> cones;
            for (size_t k = 0; k < support.size(); ++k) cones.push_back({r.merged[k].vertex, angles[static_cast<Eigen::Index>(k)]});
            return cones;
        };
        std::vector<Cone> cones = cones_of(s);
        // Cones pushed past 2π by dropping the λ-shrinkage, that started below it: capped.
        std::vector<int> capped;
        for (const Cone& c : unusable_cones(cones)) {
            const auto it = std::find_if(r.merged.begin(), r.merged.end(), [&](const Cone& m) { return m.vertex == c.vertex; });
            if (it != r.merged.end() && has_cone_angle(it->angle)) capped.push_back(control_of_vertex.at(c.vertex));
        }
        int solves = s.rhs_solves;
        if (!capped.empty()) {
            s = solve_on(capped);
            solves += s.rhs_solves;
            cones = cones_of(s);
        }
        r.final_cones = std::move(cones);
        r.final_energy = energy(s.u);
        r.final_u = s.u;
        r.reoptimized = true;
        r.reoptimization_rhs_solves = solves;
    } catch (const control::CollectiveFailure& e) {  // only what every rank meets alike: they go on together
        r.reoptimization_note = e.what();
    }
    return r;
}

}  // namespace madcones::problems
