#pragma once
// Mesh-independence study: the same cone problem solved on every level of a hierarchy, with
// what changes with h summarised (iteration spreads, observed convergence rates).
#include <functional>
#include <string>

#include "problems/study/convergence_rate.hpp"
#include "problems/study/level_hierarchy.hpp"
#include "problems/study/solve_mesh.hpp"

namespace madcones::problems::study {

struct LevelStudySummary {
    RateFit objective_rate, energy_rate, energy_final_rate;  // against h_mean
    double stage2_spread = 0, linear_solves_spread = 0, max_newton_spread = 0;  // relative_spread
    double outer_iterations_spread = 0;
    bool objective_differences_decrease = false;  // strictly, over all consecutive pairs
    bool all_converged = false;
};

struct LevelStudy {
    std::vector<SolveRecord> levels;  // coarsest first
    LevelStudySummary summary;
};

// Called before level k is solved (record == nullptr) and after it (with its record).
using LevelProgress = std::function<void(int k, const StudyLevel& level, const SolveRecord* record)>;

LevelStudy run_level_study(const std::vector<StudyLevel>& levels, const StudySolverOptions& options,
                           const LevelProgress& progress = {});

LevelStudySummary summarize_levels(const std::vector<SolveRecord>& levels);

}  // namespace madcones::problems::study
