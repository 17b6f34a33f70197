#include "problems/cones/cone_budget_file.hpp"

#include <numbers>

#include "io/hdf5_file.hpp"

namespace madcones::problems {

void write_budget_group(io::Hdf5File& f, const BudgetResult& b) {
    const double pi = std::numbers::pi;
    f.create_group("/budget");
    const bool rms = b.kind == BudgetOptions::Kind::max_rms_u;
    f.set_attribute("/budget", "kind", rms ? "max_rms_u" : "max_cones");
    f.set_attribute("/budget", "bound", b.bound);
    f.set_attribute("/budget", "met", static_cast<std::int64_t>(b.met));
    f.set_attribute("/budget", "winner", static_cast<std::int64_t>(b.winner));
    f.set_attribute("/budget", "winner_from_greedy", static_cast<std::int64_t>(b.winner_greedy));
    f.set_attribute("/budget", "winner_from_raw_support", static_cast<std::int64_t>(b.winner_raw_start));
    f.set_attribute("/budget", "winner_origin", b.winner >= 0 ? b.path[b.winner].origin : std::string());
    f.set_attribute("/budget", "winner_lambda", b.winner >= 0 ? b.path[b.winner].lambda : 0.0);
    f.set_attribute("/budget", "final_cones", static_cast<std::int64_t>(b.result.final_configuration().cones.size()));
    f.set_attribute("/budget", "final_rms_u", b.final_rms_u);
    f.set_attribute("/budget", "reason", b.reason);
    f.set_attribute("/budget", "seconds", b.seconds);

    std::vector<int> origin, raw, fin, conv, warm, solves, factorizations, meets;
    std::vector<double> lambda, energy, rms_u, raw_rms, angle, obj, gap, rgap, secs;
    for (const auto& c : b.path) {
        origin.push_back(c.origin == "path" ? 0 : c.origin == "bisection" ? 1 : c.origin == "deep" ? 2 : 3);
        lambda.push_back(c.lambda);
        raw.push_back(c.raw_cones);
        fin.push_back(c.final_cones);
        energy.push_back(c.energy);
        rms_u.push_back(c.rms_u);
        raw_rms.push_back(c.raw_rms_u);
        angle.push_back(c.absolute_angle / pi);
        obj.push_back(c.objective);
        gap.push_back(c.duality_gap);
        rgap.push_back(c.relative_gap);
        conv.push_back(c.converged);
        warm.push_back(c.warm);
        solves.push_back(c.linear_solves);
        factorizations.push_back(c.factorizations);
        secs.push_back(c.seconds);
        meets.push_back(c.meets);
    }
    f.write_table("/budget/path", {{"origin", origin},
                                   {"lambda", lambda},
                                   {"raw_cones", raw},
                                   {"final_cones", fin},
                                   {"energy", energy},
                                   {"rms_u", rms_u},
                                   {"raw_rms_u", raw_rms},
                                   {"abs_angle_sum_over_pi", angle},
                                   {"objective", obj},
                                   {"duality_gap", gap},
                                   {"relative_duality_gap", rgap},
                                   {"converged", conv},
                                   {"warm_start", warm},
                                   {"linear_solves", solves},
                                   {"factorizations", factorizations},
                                   {"seconds", secs},
                                   {"meets_budget", meets}});
    f.set_attribute("/budget/path", "description",
                    "one row per candidate in the order computed; origin 0 = λ path, 1 = bisection, 2 = deep (richer support below the path for --cones), 3 = reweighted "
                    "(iteratively reweighted measure norm at the rich start's λ; rounds in order, attribute "
                    "reweighted_from, ε in reweight_epsilon); cones, energy, "
                    "rms_u and total angle of the final (merged + re-optimised) configuration; objective and duality "
                    "gap of its certified convex solve");
    // Reweighted rounds: which candidate's μ gave the weights (−1: not reweighted) and their ε.
    std::vector<double> from, eps;
    for (const auto& c : b.path) from.push_back(c.reweighted_from), eps.push_back(c.reweight_epsilon);
    f.set_attribute("/budget/path", "reweighted_from", from);
    f.set_attribute("/budget/path", "reweight_epsilon", eps);

    std::vector<int> start, start_raw, removed_count, vertex, cones, acc;
    std::vector<double> removed, genergy, grms, gangle, gsecs;
    for (const auto& s : b.greedy) {
        start.push_back(s.start_candidate);
        start_raw.push_back(s.start_raw);
        removed_count.push_back(s.removed);
        vertex.push_back(s.removed_vertex);
        removed.push_back(s.removed_angle);
        cones.push_back(s.cones);
        genergy.push_back(s.energy);
        grms.push_back(s.rms_u);
        gangle.push_back(s.absolute_angle / pi);
        acc.push_back(s.accepted);
        gsecs.push_back(s.seconds);
    }
    f.write_table("/budget/greedy", {{"start_candidate", start},
                                     {"start_raw", start_raw},
                                     {"removed", removed_count},
                                     {"removed_vertex", vertex},
                                     {"removed_angle", removed},
                                     {"cones", cones},
                                     {"energy", genergy},
                                     {"rms_u", grms},
                                     {"abs_angle_sum_over_pi", gangle},
                                     {"accepted", acc},
                                     {"seconds", gsecs}});
    f.set_attribute("/budget/greedy", "description",
                    "weakest-cone removals in order, each re-optimised; start_candidate indexes /budget/path, start_raw "
                    "= 1 if the run started from its raw support (a row with removed = 0 is that start); removed = "
                    "cones taken out in the step (removed_vertex/angle: the weakest of them); accepted = 0 marks a "
                    "step that broke the rule (a batch is then retried one cone at a time; a single one ends the run)");
}

}  // namespace madcones::problems
