// madcones: globally optimal cone singularities for conformal flattening (MAD, Soliman,
// Slepčev & Crane 2018) on a triangle mesh. Thin front end: parses options, then run().
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>

#include "apps/common/cli_util.hpp"
#include "apps/common/version_text.hpp"
#include "apps/common/interrupts.hpp"
#include "apps/common/mpi_rank.hpp"
#include "apps/madcones/option_table.hpp"
#include "apps/madcones/run.hpp"
#include "control/backend_factory.hpp"
#include "control/petsc_session.hpp"
#include "problems/cones/cone_budget.hpp"
#include "problems/cones/variant_factory.hpp"

using namespace madcones;

using app::join;
using app::PositiveFinite;

int main(int argc, char** argv) {
    app::RunOptions o;
    o.writes_files = app::report_from_rank_zero_only();
    for (int i = 0; i < argc; ++i) {
        if (i) o.command_line += ' ';
        o.command_line += argv[i];
    }

    CLI::App cli{"madcones: globally optimal cone singularities for conformal flattening.\n"
                 "Places cones minimising area distortion (Soliman, Slepčev & Crane 2018) and\n"
                 "certifies global optimality with the duality gap of the convex problem.",
                 "madcones"};
    cli.footer(
        "Examples:\n"
        "  madcones cow.off                          closed surface, λ = 0.5, summary only\n"
        "  madcones cow.off --output results/cow     also write .h5 .xdmf .msh .cones.txt .png\n"
        "  madcones lion-head.off --variant optimal-dirichlet --lambda 0.2 --json\n"
        "  madcones lion-head.off --variant convex --positive-cones --output out/lion\n"
        "  madcones sphere.ply --free-cones 0 --angle-bounds 0,1.5708 --backend eigen\n"
        "  madcones mushroom.off --max-rms-u 0.2     fewest cones with RMS log scale factor ≤ 0.2\n"
        "  madcones mushroom.off --cones 16 --output out/mushroom   least distortion with at most 16 cones\n"
        "  madcones bones.off --min-component-faces 100   each connected component of ≥ 100 triangles on its own\n"
        "λ is posed on the mesh scaled to unit area; energies are reported there too.\n"
        "Cone angles are angle defects φ in radians (positive: the flattening's cone angle 2π − φ).\n"
        "Vertex indices (cone file, JSON, --free-cones, per-vertex files) are those of the mesh file.\n"
        "Exit status: 0 success; 1 error (unreadable or invalid mesh or file, infeasible constraints, …);\n"
        "2 invalid options; 3 the solver did not converge (results still written, flagged);\n"
        "4 a budget could not be met (the closest candidate written); 130/143 interrupted by\n"
        "SIGINT/SIGTERM (no output files left).");
    cli.set_version_flag("--version", app::version_text("madcones"), "print madcones' version, git commit and library versions");
    cli.add_option("input", o.input, "mesh file (.obj .off .ply .stl .msh)")->required();
    auto* lambda_opt =
        cli.add_option("-l,--lambda", o.lambda,
                       "sparsity weight λ > 0 on the unit-area mesh (fewer cones when larger); with a budget: the λ "
                       "path's start (default " + CLI::detail::to_string(problems::BudgetOptions{}.lambda_start) + ")")
            ->check(PositiveFinite)
            ->capture_default_str();
    double max_rms_u = 0;
    int max_cones = 0;
    auto* rms_opt = cli.add_option("--max-rms-u", max_rms_u,
                                   "budget: the fewest final cones with RMS log scale factor √(∫u² dA) ≤ R (unit-area "
                                   "mesh; MovingCones' default 0.2)")
                        ->check(PositiveFinite);
    auto* cones_opt = cli.add_option("--cones", max_cones, "budget: the lowest RMS log scale factor with at most N final cones")
        ->check(CLI::Range(0, 1000000))
        ->excludes(rms_opt);
    add_table_options(cli, o);  // every plain option: option_table.cpp
    cli.get_option("--min-component-faces")->excludes(cli.get_option("--largest-component"));
    cli.add_option("--free-cones", o.free_cones, "vertex indices of prescribed cones with free angles (§8.1)")->delimiter(',');
    auto* bounds = cli.add_option_function<std::vector<double>>(
        "--angle-bounds",
        [&o](const std::vector<double>& v) {
            if (v.size() != 2 || !(v[0] <= 0 && v[1] >= 0) || std::isnan(v[0]) || std::isnan(v[1]))
                throw CLI::ValidationError("--angle-bounds", "need LO,HI with LO ≤ 0 ≤ HI (radians)");
            o.angle_lower = v[0];
            o.angle_upper = v[1];
        },
        "LO,HI bounds on every cone angle in radians (§8.2)");
    bounds->delimiter(',')->expected(2);
    cli.add_flag_callback("--positive-cones", [&o] { o.angle_lower = 0.0; }, "only positive cones (angle defect ≥ 0)")
        ->excludes(bounds);
    auto* nocones = cli.get_option("--no-cones");
    cli.add_option("--boundary-lambda", o.boundary_lambda, "corner penalty of the polygonal variant (default: λ)")->check(PositiveFinite);
    auto* noreopt = cli.get_option("--no-reoptimize");
    std::vector<std::string> petsc_extra;
    cli.add_option("petsc_options", petsc_extra, "after --: PETSc options for --backend petsc (e.g. -- -madcones_ksp_type cg)");
    try {
        cli.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return cli.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return cli.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return cli.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "madcones: error: " << e.what() << " (see madcones --help)\n";
        return 2;
    }
    o.lambda_given = lambda_opt->count() > 0;
    if (rms_opt->count()) o.max_rms_u = max_rms_u;
    if (cones_opt->count()) o.max_cones = max_cones;
    if ((o.max_rms_u || o.max_cones) && (noreopt->count() || nocones->count())) {
        // The budgets are defined on the merged, re-optimised cones; without cones there is nothing to budget.
        std::cerr << "madcones: error: " << (o.max_rms_u ? "--max-rms-u" : "--cones") << " excludes "
                  << (noreopt->count() ? "--no-reoptimize" : "--no-cones") << " (see madcones --help)\n";
        return 2;
    }
    if (!o.lambda_given && (o.max_rms_u || o.max_cones)) o.lambda = problems::BudgetOptions{}.lambda_start;
    if (!petsc_extra.empty() && o.backend != "petsc") {
        std::cerr << "madcones: error: unexpected argument '" << petsc_extra.front()
                  << "' (options after -- are for --backend petsc)\n";
        return 2;
    }
    try {
        // PETSc reads its options database (e.g. -madcones_ksp_type cg) from the arguments
        // after "--" and from PETSC_OPTIONS; the session finalises PETSc (and MPI) at exit.
        std::vector<char*> petsc_args{argv[0]};
        for (const auto& a : petsc_extra) petsc_args.push_back(const_cast<char*>(a.c_str()));
        int petsc_argc = static_cast<int>(petsc_args.size());
        petsc_args.push_back(nullptr);  // MPI_Init walks argv up to its null terminator
        char** petsc_argv = petsc_args.data();
        std::unique_ptr<control::PetscSession> petsc;
        if (o.backend == "petsc") petsc = std::make_unique<control::PetscSession>(petsc_argc, petsc_argv);
        return app::run(o);
    } catch (const app::Interrupted& e) {
        std::cerr << "madcones: " << e.what() << ": no output written\n";
        app::exit_by_signal(e.signal);
    } catch (const app::UsageError& e) {
        std::cerr << "madcones: error: " << e.what() << " (see madcones --help)\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "madcones: error: " << e.what() << "\n";
        return 1;
    }
}
