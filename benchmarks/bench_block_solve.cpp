// Cost of a solve with the state operator's Cholesky factor (control::StateOperator, the
// cotan Laplacian of the mesh with its constant kernel) per right-hand side, against the
// width of the block of right-hand sides solved at once. The active-point solver solves its
// new atoms as blocks (atom_responses.hpp); doc/performance.md has the table and what it
// means for the block width. Each width is solved twice: the first solve also pays for
// touching fresh memory (CHOLMOD allocates its workspace and result per call), the second
// is the steady state the solver sees.
//
// glibc hands blocks above 32 MB back to the kernel on free, and every new one then costs a
// page fault per 4 kB (on this project's virtual machines 5 s instead of 0.85 s for a
// 64-column block on a 600k-vertex mesh). The apps initialise Open MPI (PETSc), whose
// malloc hooks keep freed memory; the benchmark keeps it the same way (mallopt below) so
// that it measures what the apps see.
#include <malloc.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/state_operator.hpp"
#include "fem/geometry.hpp"
#include "fem/topology.hpp"
#include "io/read_mesh.hpp"

using namespace madcones;

int main(int argc, char** argv) {
    if (argc < 2 || std::string(argv[1]) == "--help") {
        std::printf("usage: %s MESH [WIDTH...]\n"
                    "  milliseconds per right-hand side of block solves with the Cholesky factor of the\n"
                    "  cotan Laplacian (default widths 1 4 8 16 32 64 128)\n",
                    argv[0]);
        return argc < 2 ? 2 : 0;
    }
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
    try {
        const fem::SurfaceMesh mesh = io::read_mesh(argv[1]);
        const int n = mesh.num_vertices();
        const fem::Topology topology(mesh.triangles, n);
        const fem::MeshGeometry geometry(mesh, topology);
        const control::StateOperator op(geometry.cotan_laplacian(), control::Vector::Ones(n));
        std::vector<int> widths;
        for (int i = 2; i < argc; ++i) widths.push_back(std::max(1, std::atoi(argv[i])));
        if (widths.empty()) widths = {1, 4, 8, 16, 32, 64, 128};
        std::printf("%s: %d vertices, factor nonzeros %.3g\n\n", argv[1], n, op.factor_nonzeros());
        std::printf("| block width | first solve: ms per column | steady state: ms per column |\n|---:|---:|---:|\n");
        std::mt19937 rng(1);
        for (int w : widths) {
            Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, w);
            for (int j = 0; j < w; ++j) R(static_cast<int>(rng() % n), j) = 1;
            double ms[2];
            for (double& t : ms) {
                const auto t0 = std::chrono::steady_clock::now();
                const Eigen::MatrixXd X = op.solve_block(R);
                t = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / w;
                if (!X.allFinite()) throw std::runtime_error("the solve gave non-finite values");
            }
            std::printf("| %d | %.2f | %.2f |\n", w, ms[0], ms[1]);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_block_solve: %s: %s\n", argv[1], e.what());
        return 1;
    }
}
