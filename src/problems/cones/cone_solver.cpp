#include "problems/cones/cone_solver.hpp"

#include "control/active_point.hpp"

#include <numbers>
#include <stdexcept>

#include "control/semismooth_newton.hpp"

namespace madcones::problems {

namespace {

ConeConfiguration configuration(const ConeProblem& p, std::vector<Cone> cones, const fem::Vector& u,
                                const fem::Vector& phi, const fem::Vector& mu) {
    ConeConfiguration c;
    c.fields = p.fields(u, phi, mu);
    c.energy = c.fields.energy;
    c.absolute_angle = absolute_angle(cones);
    c.signed_angle = signed_angle(cones);
    c.cones = std::move(cones);
    return c;
}

}  // namespace

Reoptimized reoptimize_on_support(const ConeProblem& problem, control::LinearSolverBackend& backend,
                                  const std::vector<int>& support, const control::InitialGuess& start,
                                  const control::SolverOptions& solver, control::ActivePointSession* session) {
    // On a fixed support the problem is a linear one in disguise (support sites free,
    // others pinned at 0): Stage II alone from a nearby state finishes in a step or two.
    control::SolverOptions opt = solver;
    opt.monitor = nullptr;
    opt.gammas.clear();
    auto solve_on = [&](const std::vector<int>& capped) {
        Reoptimized out;
        const control::ControlProblem restricted = problem.restricted_to_support(support, capped, kUsableAngleCap);
        out.solve = session ? control::solve_active_point(restricted, {}, start, session) : control::solve(restricted, backend, opt, start);
        if (!out.solve.converged) throw std::runtime_error("re-optimisation did not converge");
        const fem::Vector cone_angles = problem.fields(out.solve).mu;
        std::vector<Cone> cones;
        for (int v : support) cones.push_back({v, cone_angles[v]});
        out.configuration = configuration(problem, cones, out.solve.u, out.solve.phi, out.solve.mu);
        return out;
    };
    Reoptimized out = solve_on({});
    // Dropping the λ-shrinkage can push a cone's angle defect past 2π (corner_tris_with_hole.off:
    // 6.42), leaving no cone angle. Such cones that started below 2π are capped just below it
    // and the angles re-optimised again; the start (a feasible point of the capped problem when
    // its angles are the configuration's) bounds the energy as before.
    std::vector<int> capped;
    for (const Cone& c : unusable_cones(out.configuration.cones)) {
        const int k = problem.site_of_vertex(c.vertex);
        if (start.mu.size() == 0 || has_cone_angle(start.mu[k])) capped.push_back(c.vertex);
    }
    if (!capped.empty()) out = solve_on(capped);
    return out;
}

ConeResult solve_cones(const ConeProblem& problem, control::LinearSolverBackend& backend, const ConeSolveOptions& options) {
    ConeResult r;
    r.variant = problem.variant();
    r.lambda = problem.settings().lambda;
    control::SolverOptions solver = options.solver;
    // With face densities (the L¹ foil) the exact Stage II system constrains Bᵀδφ on the
    // active faces, whose columns of B become linearly dependent as the active set moves:
    // PDAS breaks down. The foil stops at the smallest γ; its certificate says how close that is.
    if (problem.control_problem().has_control_operator()) solver.stage2 = false;
    std::shared_ptr<control::ActivePointSession> session;
    if (options.method == "pdap") {
        session = options.session && options.session->serves(problem.control_problem())
                      ? options.session
                      : std::make_shared<control::ActivePointSession>(problem.control_problem(), control::kDefaultGramMemoryBytes,
                                                                                 options.factorization);
        control::ActivePointOptions ap;
        ap.monitor = options.solver.monitor;
        r.solve = control::solve_active_point(problem.control_problem(), ap, options.initial, session.get());
        if (r.solve.stopped_early) {
            // Not a sparse optimum: SSN from the active-point iterate (its cost does not grow
            // with the support). The counts are summed, the note says what happened.
            const control::SolveResult first = std::move(r.solve);
            r.solve = control::solve(problem.control_problem(), backend, solver, control::InitialGuess{first.u, first.phi, first.mu});
            r.solve.note = "pdap stopped after " + std::to_string(first.outer_iterations) + " iterations (" + first.note +
                           "); ssn finished from its iterate";
            r.solve.outer_iterations += first.outer_iterations;
            r.solve.seconds += first.seconds;
            r.solve.linear_solves += first.linear_solves;
            if (r.solve.factorizations >= 0) r.solve.factorizations += first.factorizations;
            if (r.solve.rhs_solves >= 0) r.solve.rhs_solves += first.rhs_solves;
            r.solve.solver = "pdap+ssn";
            session.reset();  // the post-processing below uses the backend
        }
    } else {
        r.solve = control::solve(problem.control_problem(), backend, solver, options.initial);
    }

    const fem::Vector cone_mu = problem.fields(r.solve).mu;  // cone sites only, per vertex
    r.raw = configuration(problem, extract_cones(cone_mu, options.cone_tolerance), r.solve.u, r.solve.phi, r.solve.mu);
    r.clusters = cluster_cones(r.raw.cones, problem.geometry(), options.merge.radius);
    if (!r.solve.converged) {
        // No optimum to post-process: the merged state would be solved with a μ that does not
        // satisfy the state equation (on closed surfaces it may not even balance the kernel).
        // Report the raw iterate as it is; front ends flag the run as not converged.
        r.merged = r.raw;
        r.reoptimization_note = "the convex solve did not converge";
        for (auto& c : r.clusters) c.merge = c.members.size() == 1;
        return r;
    }
    if (problem.num_sites() == 0) {
        // Controls that are not vertex measures (the L¹ foil): merged = raw, nothing to re-optimise.
        r.merged = r.raw;
        r.reoptimization_note = "controls are not cone sites";
        return r;
    }

    // Merged cones: the clusters whose merge costs (almost) nothing, state re-solved with the
    // same boundary data (no optimisation).
    MergedState merged = decide_merges(problem, r.solve.mu, r.raw.energy, r.clusters, options.merge,
                                       session ? &session->state_operator() : nullptr);
    const fem::Vector mu_merged = merged.mu;
    r.merged = configuration(problem, merged.cones, merged.u, fem::Vector::Zero(mu_merged.size()), mu_merged);

    if (!options.reoptimize) {
        r.reoptimization_note = "disabled";
        return r;
    }
    // Even with nothing merged re-optimising lowers the energy: it drops the λ-shrinkage of
    // the angles, keeping the support the convex problem chose.
    std::vector<int> support;
    for (const Cone& c : r.merged.cones) support.push_back(c.vertex);
    try {
        Reoptimized re = reoptimize_on_support(problem, backend, support,
                                               control::InitialGuess{r.solve.u, r.solve.phi, mu_merged}, options.solver,
                                               session.get());
        r.reoptimized = std::move(re.configuration);
        r.reoptimization_linear_solves = re.solve.linear_solves;
        r.reoptimized_state = control::InitialGuess{re.solve.u, re.solve.phi, re.solve.mu};
    } catch (const std::exception& e) {
        r.reoptimization_note = e.what();
    }
    return r;
}

}  // namespace madcones::problems
