#include "problems/study/level_study.hpp"

#include <algorithm>

namespace madcones::problems::study {

LevelStudySummary summarize_levels(const std::vector<SolveRecord>& levels) {
    std::vector<double> h, objective, energy, energy_final, stage2, solves, newton, outer;
    LevelStudySummary s;
    s.all_converged = true;
    for (const auto& r : levels) {
        h.push_back(r.h_mean);
        objective.push_back(r.objective);
        energy.push_back(r.energy_raw);
        energy_final.push_back(r.energy_final);
        stage2.push_back(r.stage2_iterations);
        solves.push_back(r.linear_solves);
        outer.push_back(r.outer_iterations);
        newton.push_back(r.max_newton_per_gamma);
        s.all_converged = s.all_converged && r.converged;
    }
    s.objective_rate = successive_difference_rate(h, objective);
    s.energy_rate = successive_difference_rate(h, energy);
    s.energy_final_rate = successive_difference_rate(h, energy_final);
    s.stage2_spread = relative_spread(stage2);
    s.linear_solves_spread = relative_spread(solves);
    s.outer_iterations_spread = relative_spread(outer);
    s.max_newton_spread = relative_spread(newton);
    const auto d = successive_differences(objective);
    s.objective_differences_decrease = d.size() >= 2;
    for (size_t k = 1; k < d.size(); ++k) s.objective_differences_decrease = s.objective_differences_decrease && d[k] < d[k - 1];
    return s;
}

LevelStudy run_level_study(const std::vector<StudyLevel>& levels, const StudySolverOptions& options,
                           const LevelProgress& progress) {
    LevelStudy study;
    for (size_t k = 0; k < levels.size(); ++k) {
        if (progress) progress(static_cast<int>(k), levels[k], nullptr);
        SolveRecord r = solve_mesh(levels[k].mesh, options);
        r.target_h = levels[k].target_h;
        study.levels.push_back(std::move(r));
        match_consecutive(study.levels);  // only the new level's matches change
        if (progress) progress(static_cast<int>(k), levels[k], &study.levels.back());
    }
    study.summary = summarize_levels(study.levels);
    return study;
}

}  // namespace madcones::problems::study
