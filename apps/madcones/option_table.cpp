#include "apps/madcones/option_table.hpp"

#include "apps/common/cli_util.hpp"
#include "control/backend_factory.hpp"
#include "problems/cones/variant_factory.hpp"

namespace madcones::app {

namespace {

using K = OptionSpec::Kind;
using O = RunOptions;

std::vector<std::string> backend_choices() {
    std::vector<std::string> b = control::backend_names();
    b.insert(b.begin(), "auto");
    return b;
}

std::vector<OptionSpec> make_table() {
    const auto backends = backend_choices();
    return {
        {"--budget-batch", "budget: fraction of cones greedy removes per step before single removals (0: one at a time)",
         &O::budget_batch, "budget_batch", K::value, CLI::Range(0.0, 0.9)},
        {"--budget-lambda-factor", "budget: ratio between consecutive λ on the path", &O::budget_lambda_factor,
         "budget_lambda_factor", K::value, CLI::Range(1.01, 100.0)},
        {"--budget-rich", "budget --cones: greedy also starts from a raw support of ≥ F·N cones", &O::budget_rich, "budget_rich",
         K::value, CLI::Range(1.0, 100.0)},
        {"--budget-rich-rms", "budget --max-rms-u: greedy also starts from a raw optimum with RMS u ≤ F·R", &O::budget_rich_rms,
         "budget_rich_rms", K::value, CLI::Range(0.01, 1.0)},
        {"--budget-cold", "budget: solve every candidate from zero (no λ warm start)", &O::budget_cold, "budget_cold", K::flag},
        {"--budget-no-reweight", "budget: no iteratively reweighted measure-norm rounds as extra greedy starts",
         &O::budget_no_reweight, "budget_no_reweight", K::flag},
        {"--budget-reweight-epsilon", "budget: ε of the reweighted rounds' w = 1/(|μ| + ε), relative to the mean raw cone angle",
         &O::budget_reweight_epsilon, "budget_reweight_epsilon", K::value, CLI::Range(1e-6, 100.0)},
        {"--budget-reweight-rounds", "budget: number of reweighted convex solves", &O::budget_reweight_rounds,
         "budget_reweight_rounds", K::value, CLI::Range(0, 20)},
        {"--budget-exchange-sites", "budget: sites of largest first-order gain evaluated exactly per exchange move or added cone",
         &O::budget_exchange_sites, "budget_exchange_sites", K::value, CLI::Range(1, 1000)},
        {"--budget-exchange-peaks",
         "budget: also evaluated exactly: the largest local maxima of the first-order gain (distinct places; 0: none)",
         &O::budget_exchange_peaks, "budget_exchange_peaks", K::value, CLI::Range(0, 1000)},
        {"--budget-exchange-passes",
         "budget: passes of exchange moves (each cone moved to where it lowers the energy most) in the exact greedy; 0: cones "
         "keep the candidates' positions",
         &O::budget_exchange_passes, "budget_exchange_passes", K::value, CLI::Range(0, 20)},
        {"--budget-weakest", "budget: greedy removes the smallest |angle| (not the exact cheapest removal)", &O::budget_weakest,
         "budget_weakest", K::flag},
        {"-v,--variant", "boundary treatment: " + join(problems::variant_names()), &O::variant, "variant_requested", K::value,
         CLI::IsMember(problems::variant_names())},
        {"-s,--steps", "Moreau–Yosida steps N: γ = 10⁰ … 10⁻ᴺ", &O::steps, "steps", K::value, CLI::Range(0, 30)},
        {"--intermediate-tolerance",
         "continuation: stop each γ but the last once its residual is below this fraction of the next γ's (0: solve every γ "
         "exactly, as the paper's Algorithm 1)",
         &O::intermediate_tolerance, "intermediate_tolerance", K::value, CLI::Range(0.0, 1.0)},
        {"--stage2-only", "skip the Moreau–Yosida continuation (to measure what it buys)", &O::stage2_only, "stage2_only",
         K::flag},
        {"--multires", "start the continuation on decimated copies of the mesh (§6.3; same optimum)", &O::multires, "multires",
         K::flag},
        {"--multires-levels", "meshes in the --multires hierarchy, the input included", &O::multires_levels, "multires_levels",
         K::value, CLI::Range(1, 10)},
        {"--solver",
         "convex solver: ssn (the paper's semismooth Newton with Moreau–Yosida continuation) or pdap (active-point "
         "method: one factorisation of A, a few solves per cone; experimental)",
         &O::solver, "solver", K::value, CLI::IsMember({"ssn", "pdap"})},
        {"-b,--backend", "linear solver: " + join(backends) + " (auto: lowrank, or eigen for --no-distortion-mask and l1-foil)",
         &O::backend, "backend", K::value, CLI::IsMember(backends)},
        {"-o,--output", "write PREFIX.h5 .xdmf .msh .cones.txt .uv.obj and pictures", &O::output_prefix, ""},
        {"--cone-weight", "file: per-vertex cost w_R of a cone (§8.1)", &O::cone_weight_file, "cone_weight_file"},
        {"--distortion-weight", "file: per-vertex weight w_E of the distortion", &O::distortion_weight_file,
         "distortion_weight_file"},
        {"--feature-size-weights", "w_E = r, w_R = 1/r from the local feature size (§8.1)", &O::feature_size_weights,
         "feature_size_weights", K::flag},
        {"--no-cone-mask", "file: per-vertex 0/1, 1 = no cone allowed here (complement of U_R)", &O::no_cone_file,
         "no_cone_mask_file"},
        {"--no-distortion-mask", "file: per-vertex 0/1, 1 = distortion not measured here (complement of U_E)",
         &O::no_distortion_file, "no_distortion_mask_file"},
        {"--free-cones-file", "file with vertex indices of free cones", &O::free_cones_file, "free_cones_file"},
        {"--no-cones", "the no-cone reference (Fig. 10a): optimise the boundary only", &O::allow_cones, "allow_cones",
         K::clear_flag},
        {"--cone-tolerance", "|φ| above this is a cone", &O::cone_tolerance, "cone_tolerance", K::value, PositiveFinite},
        {"--merge-radius",
         "largest radius of a cluster of raw cones merged into one (edge-path length, unit-area mesh; 0: never merge)",
         &O::merge_radius, "merge_radius", K::value, CLI::Range(0.0, 10.0)},
        {"--merge-energy-tolerance", "a merge is made only if the energy rises by at most this fraction of the optimum's (+1e-6)",
         &O::merge_energy_tolerance, "merge_energy_tolerance", K::value, CLI::Range(0.0, 10.0)},
        {"--no-reoptimize", "do not re-optimise angles on the merged cones", &O::reoptimize, "reoptimize", K::clear_flag},
        {"--one-based", "1-based vertex indices in .cones.txt, the JSON, --free-cones and --free-cones-file", &O::one_based,
         "one_based_output", K::flag},
        {"--largest-component",
         "a mesh of several connected components: solve only the largest (default: each on its own)", &O::largest_component,
         "largest_component", K::flag},
        {"--min-component-faces",
         "a mesh of several connected components: drop those with fewer triangles (floating scan fragments)",
         &O::min_component_faces, "min_component_faces", K::value, CLI::Range(1, 1000000000)},
        {"--no-flatten", "do not flatten the mesh with the final cones (no PREFIX.uv.obj, no uv_* keys)", &O::flatten,
         "flatten", K::clear_flag},
        {"--no-pictures", "do not render PNG pictures with --output", &O::pictures, "pictures", K::clear_flag},
        {"--no-msh", "do not write PREFIX.msh, the Gmsh views (PREFIX.xdmf shows the same fields in ParaView)", &O::msh, "msh",
         K::clear_flag},
        {"--json", "stdout is one JSON document (the summary goes to stderr, or nowhere with --quiet)", &O::json, "", K::flag},
        {"-q,--quiet", "no progress output on stderr", &O::quiet, "", K::flag},
    };
}

}  // namespace

const std::vector<OptionSpec>& option_table() {
    static const std::vector<OptionSpec> table = make_table();
    return table;
}

void add_table_options(CLI::App& cli, RunOptions& o) {
    for (const OptionSpec& spec : option_table())
        std::visit(
            [&](auto member) {
                auto& target = o.*member;
                using T = std::decay_t<decltype(target)>;
                CLI::Option* opt = nullptr;
                if constexpr (std::is_same_v<T, bool>) {
                    if (spec.kind == K::clear_flag)
                        opt = cli.add_flag_callback(spec.flags, [&target] { target = false; }, spec.help);
                    else
                        opt = cli.add_flag(spec.flags, target, spec.help);
                } else {
                    opt = cli.add_option(spec.flags, target, spec.help);
                    // A default is shown where there is one (a file option's empty string is not).
                    if constexpr (!std::is_same_v<T, std::string>) opt->capture_default_str();
                    else if (!target.empty()) opt->capture_default_str();
                }
                if (spec.check) opt->check(*spec.check);
            },
            spec.field);
}

std::vector<problems::Parameter> run_parameters(const RunOptions& o, const problems::ConeResult& r) {
    std::vector<problems::Parameter> out;
    for (const OptionSpec& spec : option_table()) {
        if (spec.record.empty()) continue;
        std::visit(
            [&](auto member) {
                const auto& value = o.*member;
                using T = std::decay_t<decltype(value)>;
                if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::string>)
                    out.push_back({spec.record, value});
                else
                    out.push_back({spec.record, static_cast<std::int64_t>(value)});
            },
            spec.field);
    }
    using I = std::int64_t;
    std::string free;
    for (int v : o.free_cones) free += (free.empty() ? "" : ",") + std::to_string(v);
    const std::vector<problems::Parameter> extra = {
        {"lambda", r.lambda},  // as solved: a budget's winner has its own
        {"variant", r.variant},
        {"angle_lower", o.angle_lower.value_or(-INFINITY)},
        {"angle_upper", o.angle_upper.value_or(INFINITY)},
        {"boundary_lambda", o.boundary_lambda < 0 ? r.lambda : o.boundary_lambda},
        {"budget_kind", std::string(o.max_rms_u ? "max_rms_u" : o.max_cones ? "max_cones" : "none")},
        {"budget_max_rms_u", o.max_rms_u.value_or(NAN)},
        {"budget_max_cones", I(o.max_cones.value_or(-1))},
        {"free_cones", free},
        {"feature_size_epsilon", o.feature_size_epsilon},
        {"energy_normalisation", std::string("unit total area")},
    };
    out.insert(out.end(), extra.begin(), extra.end());
    return out;
}

}  // namespace madcones::app
