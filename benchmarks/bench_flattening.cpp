// bench_flattening MESH [--refine K] [--cones FILE] [--lambda L]: what the flattening of the
// final cones costs (problems/flattening/flattening.hpp: cut, boundary curve, harmonic x and
// y, measurements) against one Cholesky factorisation and solve of the cotan Laplacian L of
// the same mesh, the yardstick of issue 19 (at most 3×). The cones come from FILE (0-based
// "vertex angle" lines, madcones' .cones.txt), or from the active-point cone solver at λ
// (default 0.5) on the unit-area mesh — not timed. --refine K refines the mesh K times by
// midpoints first (1→4 triangles each time). One JSON line per run (doc/benchmarks.md).
#include <malloc.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

#include "benchmarks/bench_common.hpp"
#include "control/cholmod_backend.hpp"
#include "control/state_operator.hpp"
#include "fem/geometry.hpp"
#include "fem/refinement.hpp"
#include "io/read_mesh.hpp"
#include "problems/cones/cone_file.hpp"
#include "problems/cones/cone_solver.hpp"
#include "problems/cones/variant_factory.hpp"
#include "problems/flattening/flattening.hpp"
#include "problems/flattening/scale_factor.hpp"

using namespace madcones;

int main(int argc, char** argv) {
    if (argc < 2 || !std::strcmp(argv[1], "--help")) {
        std::fprintf(argc < 2 ? stderr : stdout, "usage: %s MESH [--refine K] [--cones FILE] [--lambda L]\n", argv[0]);
        return argc < 2 ? 2 : 0;
    }
    // As the apps run (Open MPI's malloc hooks keep freed memory; bench_block_solve.cpp).
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
    int refine = 0;
    std::string cone_file;
    double lambda = 0.5;
    for (int i = 2; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--refine")) refine = std::atoi(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--cones")) cone_file = argv[i + 1];
        else if (!std::strcmp(argv[i], "--lambda")) lambda = std::atof(argv[i + 1]);
        else {
            std::fprintf(stderr, "bench_flattening: unknown option %s\n", argv[i]);
            return 2;
        }
    }
    try {
        fem::SurfaceMesh mesh = io::read_mesh(argv[1]);
        for (int k = 0; k < refine; ++k) {
            const fem::Topology t(mesh.triangles, mesh.num_vertices());
            mesh = fem::refine_uniformly(mesh, t).mesh;
        }
        fem::normalize_to_unit_area(mesh);
        const int n = mesh.num_vertices();
        const fem::Topology topology(mesh.triangles, n);
        const fem::MeshGeometry geometry(mesh, topology);
        geometry.cotan_laplacian();  // assembled once, as the cone solver has it

        // The cones and their u: as madcones hands them to the flattening.
        std::vector<problems::Cone> cones;
        fem::Vector u;
        double cone_seconds = 0;
        if (!cone_file.empty()) {
            cones = problems::read_cone_file(cone_file);
            u = problems::scale_factor_for_cones(geometry, cones);
        } else {
            cone_seconds = bench::time_once([&] {
                problems::ConeSettings s;
                s.lambda = lambda;
                auto problem = problems::make_cone_problem("auto", geometry, s);
                control::CholmodBackend backend;
                problems::ConeSolveOptions o;
                o.method = "pdap";
                const auto r = problems::solve_cones(*problem, backend, o);
                cones = r.final_configuration().cones;
                u = r.final_configuration().fields.log_scale;
            });
        }

        // The yardstick: one factorisation of L (grounded as the cone solver's) and one solve.
        const fem::Vector rhs = geometry.angle_defect();
        double factor_seconds = 0;
        const double cholesky_seconds = bench::time_once([&] {
            const auto t0 = bench::Clock::now();
            const control::StateOperator op(geometry.cotan_laplacian(), fem::Vector::Ones(n));
            factor_seconds = bench::seconds_since(t0);
            volatile double sink = op.solve(rhs)[0];
            (void)sink;
        });

        problems::Flattening f;
        const double flatten_seconds = bench::time_once([&] { f = problems::flatten_with_cones(geometry, u, cones); });
        bench::JsonLine j;
        j.add("benchmark", "flattening")
            .add("mesh", std::string(argv[1]))
            .add("refine", refine)
            .add("vertices", n)
            .add("faces", mesh.num_triangles())
            .add("cones", static_cast<int>(cones.size()))
            .add("cone_seconds", cone_seconds)
            .add("cholesky_seconds", cholesky_seconds)
            .add("factorization_seconds", factor_seconds)
            .add("flatten_seconds", flatten_seconds)
            .add("ratio", flatten_seconds / cholesky_seconds)
            .add("method", f.stats.method)
            .add("valid", f.stats.valid)
            .add("flipped", f.stats.flipped)
            .add("seam_edges", f.stats.seam_edges)
            .add("log_area_std", f.stats.log_area_std)
            .add("peak_rss_mib", bench::peak_rss_mib());
        std::printf("%s\n", j.str().c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_flattening: %s\n", e.what());
        return 1;
    }
}
