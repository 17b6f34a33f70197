#pragma once
// The human-readable summary of a level study (the app prints it; doc/study.md's tables are
// made from the same columns).
#include <string>

#include "problems/study/lambda_sweep.hpp"
#include "problems/study/level_study.hpp"
#include "problems/study/regularizer_comparison.hpp"

namespace madcones::problems::study {

// One line per level (level, h, V, F, Stage II iterations, linear solves, max Newton per γ,
// objective, |O_k − O_{k−1}|, final energy, cones raw/final, max cone displacement, gap,
// seconds) and a few lines with the rates and spreads.
std::string format_level_table(const LevelStudy& study);

// The one-line progress report of a solved level.
std::string format_level_line(int k, const SolveRecord& r);

// One line per λ: cones raw/final, total angle, energies, objective, solves, seconds.
std::string format_sweep_table(const LambdaSweep& sweep);
std::string format_sweep_line(int k, const SolveRecord& r);

// One line per (tessellation, regularizer): V, support, clusters, concentration, cluster radius,
// energy, objective, matching across the tessellations; then the measure norm's verdict.
std::string format_comparison_table(const RegularizerComparison& comparison);
std::string format_comparison_line(int tessellation, ComparedRegularizer r, const SolveRecord& record);

}  // namespace madcones::problems::study
