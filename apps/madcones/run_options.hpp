#pragma once
// Everything the madcones command line can set, after parsing and before validation
// against the mesh.
#include <optional>
#include <string>
#include <vector>

#include "problems/cones/cone_merging.hpp"

namespace madcones::app {

struct RunOptions {
    std::string input;
    std::string output_prefix;  // empty: no files
    std::string variant = "auto";
    std::string backend = "auto";  // auto: lowrank, or eigen where the problem needs it
    double lambda = 0.5;
    bool lambda_given = false;  // --lambda on the command line (a budget run starts its λ path there)
    // Cone budgets (doc/cone-budgets.md): at most one of the two.
    std::optional<double> max_rms_u;  // --max-rms-u R
    std::optional<int> max_cones;     // --cones N
    double budget_batch = 0.1;        // greedy batch fraction (problems::BudgetOptions)
    double budget_lambda_factor = 4;  // λ path step
    bool budget_cold = false;
    double budget_rich = 8;           // problems::BudgetOptions::rich_factor
    double budget_rich_rms = 1.0;     // problems::BudgetOptions::rich_rms_factor
    bool budget_no_reweight = false;  // no iteratively reweighted rounds (problems::BudgetOptions::reweight_rounds = 0)
    double budget_reweight_epsilon = 0.1;  // problems::BudgetOptions::reweight_epsilon
    int budget_reweight_rounds = 3;        // problems::BudgetOptions::reweight_rounds
    int budget_exchange_passes = 3;        // problems::ExchangeOptions::passes
    int budget_exchange_sites = 4;         // problems::SiteScreening::top
    int budget_exchange_peaks = 16;        // problems::SiteScreening::peaks
    bool budget_weakest = false;           // greedy by smallest |angle| instead of the exact removal model
    int steps = 10;               // γ = 10⁰ … 10⁻ˢᵗᵉᵖˢ
    bool stage2_only = false;
    double intermediate_tolerance = 1e-3;  // control::SolverOptions::intermediate_tolerance
    bool multires = false; int multires_levels = 4;  // coarse-to-fine warm start (doc/multires.md)
    double cone_tolerance = 1e-12;
    double merge_radius = problems::MergeOptions{}.radius;
    double merge_energy_tolerance = problems::MergeOptions{}.energy_tolerance;
    bool reoptimize = true;
    bool allow_cones = true;
    std::string cone_weight_file, distortion_weight_file, no_cone_file, no_distortion_file, free_cones_file;
    std::vector<int> free_cones;
    bool feature_size_weights = false;
    double feature_size_epsilon = 1.0;
    std::optional<double> angle_lower, angle_upper;
    double boundary_lambda = -1.0;
    bool one_based = false;
    bool json = false;
    bool quiet = false;
    bool pictures = true;
    std::string command_line;
};

}  // namespace madcones::app
