#pragma once
// Everything the madcones command line can set, after parsing and before validation
// against the mesh.
#include <optional>
#include <string>
#include <vector>

#include "problems/cones/cone_budget.hpp"
#include "problems/cones/cone_merging.hpp"

namespace madcones::app {

struct RunOptions {
    // This process writes the result files: false on the MPI ranks other than 0 of an
    // `mpirun -n N madcones …` (every rank computes the same result, rank 0 writes it; the
    // others still check the prefix and the input, so they fail exactly as rank 0 does and
    // none waits alone in a collective call).
    bool writes_files = true;
    std::string input;
    std::string output_prefix;  // empty: no files
    std::string variant = "auto";
    std::string backend = "auto";  // auto: lowrank, or eigen where the problem needs it
    std::string solver = "ssn";    // ssn (semismooth Newton) or pdap (active point): problems::ConeSolveOptions::method
    double lambda = 0.5;
    bool lambda_given = false;  // --lambda on the command line (a budget run starts its λ path there)
    // Cone budgets (doc/cone-budgets.md): at most one of the two.
    std::optional<double> max_rms_u;  // --max-rms-u R
    std::optional<int> max_cones;     // --cones N
    // Defaults are the library's own (one declaration each).
    double budget_batch = problems::BudgetOptions{}.batch_fraction;
    double budget_lambda_factor = problems::BudgetOptions{}.lambda_factor;  // λ path step
    bool budget_cold = !problems::BudgetOptions{}.warm_start;
    double budget_rich = problems::BudgetOptions{}.rich_factor;
    double budget_rich_rms = problems::BudgetOptions{}.rich_rms_factor;
    bool budget_no_reweight = false;  // no iteratively reweighted rounds (reweight_rounds = 0)
    double budget_reweight_epsilon = problems::BudgetOptions{}.reweight_epsilon;
    int budget_reweight_rounds = problems::BudgetOptions{}.reweight_rounds;
    int budget_exchange_passes = problems::ExchangeOptions{}.passes;
    int budget_exchange_sites = problems::SiteScreening{}.top;
    int budget_exchange_peaks = problems::SiteScreening{}.peaks;
    bool budget_weakest = !problems::BudgetOptions{}.exact_removal;  // greedy by smallest |angle|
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
    bool msh = true;  // PREFIX.msh, the Gmsh views (--no-msh)
    bool flatten = true;  // the UV layout of the final cones (doc/flattening.md)
    // Meshes of several connected components (doc/components.md): each is solved on its own.
    bool largest_component = false;  // keep only the largest (by triangles)
    int min_component_faces = 1;     // drop components with fewer triangles
    std::string command_line;
};

// The budget search as the command line configures it (--max-rms-u / --cones and --budget-*).
inline problems::BudgetOptions budget_options(const RunOptions& o) {
    problems::BudgetOptions bo;
    bo.kind = o.max_rms_u ? problems::BudgetOptions::Kind::max_rms_u : problems::BudgetOptions::Kind::max_cones;
    if (o.max_rms_u) bo.max_rms_u = *o.max_rms_u;
    if (o.max_cones) bo.max_cones = *o.max_cones;
    bo.lambda_start = o.lambda;
    bo.batch_fraction = o.budget_batch;
    bo.lambda_factor = o.budget_lambda_factor;
    bo.warm_start = !o.budget_cold;
    bo.exact_removal = !o.budget_weakest;
    bo.rich_factor = o.budget_rich;
    bo.rich_rms_factor = o.budget_rich_rms;
    bo.reweight_rounds = o.budget_no_reweight ? 0 : o.budget_reweight_rounds;
    bo.reweight_epsilon = o.budget_reweight_epsilon;
    bo.exchange.passes = o.budget_exchange_passes;
    bo.exchange.sites.top = o.budget_exchange_sites;
    bo.exchange.sites.peaks = o.budget_exchange_peaks;
    return bo;
}

}  // namespace madcones::app
