// A cone problem solved distributed from end to end, with the time and memory of each phase
// per rank: the mesh distributed over the MPI ranks (fem::distribute_mesh, PT-Scotch through
// control::partition_graph), each rank's rows assembled, and the distributed active-point
// solver (control::solve_active_point_distributed), then the solve's fields written the way
// madcones writes its results file's (every rank its rows, through HDF5's MPI-IO driver).
//
//   mpirun -n P bench_distribution MESH [--lambda 0.5] [--no-solve] [--write-dir DIR]
//
// Phases: read (rank 0 reads and checks the file and scales it to unit area; the others
// wait), distribute (graph, partition, parts sent), drop (rank 0 frees the whole mesh),
// problem (local topology and geometry, the owned rows of L, the lumped mass and the angle
// defect: the cone problem's rows), solve (factorisation and the active-point iterations),
// write (rank 0 creates a file with four n-row datasets reserved, chunked and compressed; every
// rank moves its entries of u, φ, μ and the angle defect to its block of the file's vertex
// order, control::NaturalOrder, and writes them: io::Hdf5File::write_rows). The file is made
// in --write-dir (default ".", which a run over several nodes needs to be a shared file
// system) and removed.
// One JSON line per rank and phase: seconds, the resident memory after it and the peak so far
// (MiB); the solve's line has the objective, the gap and the atoms.
#include <mpi.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "bench_common.hpp"
#include "control/graph_partition.hpp"
#include "control/natural_order.hpp"
#include "control/petsc_session.hpp"
#include "fem/geometry.hpp"
#include "fem/mesh_distribution.hpp"
#include "io/hdf5_file.hpp"
#include "io/read_mesh.hpp"
#include "problems/cones/distributed_cones.hpp"

using namespace madcones;

int main(int argc, char** argv) {
    std::string path;
    problems::ConeSettings settings;
    bool solve = true;
    std::filesystem::path write_dir = ".";
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--lambda" && i + 1 < argc) settings.lambda = std::stod(argv[++i]);
        else if (a == "--no-solve") solve = false;
        else if (a == "--write-dir" && i + 1 < argc) write_dir = argv[++i];
        else if (path.empty() && a[0] != '-') path = a;
        else path.clear(), i = argc;
    }
    if (path.empty()) {
        std::fprintf(stderr, "usage: mpirun -n P bench_distribution MESH [--lambda 0.5] [--no-solve] [--write-dir DIR]\n");
        return 2;
    }
    control::PetscSession petsc;
    int rank = 0, ranks = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    std::vector<std::string> lines;
    std::string partitioner;
    auto record = [&](const char* phase, double seconds, bench::JsonLine extra = {}) {
        extra.add("rank", rank).add("ranks", ranks).add("phase", phase).add("seconds", seconds);
        extra.add("rss_mib", bench::current_rss_mib()).add("peak_mib", bench::peak_rss_mib());
        lines.push_back(extra.str());
    };
    try {
        auto t = bench::Clock::now();
        std::unique_ptr<fem::SurfaceMesh> whole;
        if (rank == 0) {
            whole = std::make_unique<fem::SurfaceMesh>(io::read_mesh(path));
            fem::normalize_to_unit_area(*whole);
        }
        MPI_Barrier(MPI_COMM_WORLD);
        record("read", bench::seconds_since(t));
        t = bench::Clock::now();
        fem::DistributedMesh d = fem::distribute_mesh(
            whole.get(),
            [&](int first, int rows, std::span<const int> start, std::span<const int> adjacent) {
                auto p = control::partition_graph(first, rows, start, adjacent);
                partitioner = p.partitioner;
                return p.target;
            },
            MPI_COMM_WORLD);
        record("distribute", bench::seconds_since(t),
               bench::JsonLine()
                   .add("partitioner", partitioner)
                   .add("vertices", d.global_vertices())
                   .add("owned", d.owned)
                   .add("ghosts", d.ghosts())
                   .add("local_triangles", d.local.num_triangles()));
        t = bench::Clock::now();
        whole.reset();
        record("drop", bench::seconds_since(t));
        t = bench::Clock::now();
        const fem::Topology top(d.local.triangles, d.local.num_vertices());
        const fem::MeshGeometry geo(d.local, top);
        const problems::DistributedConeProblem problem = problems::make_distributed_cone_problem("auto", d, geo, settings);
        record("problem", bench::seconds_since(t),
               bench::JsonLine().add("variant", problem.variant).add("A_nonzeros", static_cast<long>(problem.control.A->nonZeros())));
        if (solve) {
            t = bench::Clock::now();
            const control::DistributedSolveResult r = control::solve_active_point_distributed(problem.control);
            record("solve", bench::seconds_since(t),
                   bench::JsonLine()
                       .add("converged", r.converged)
                       .add("objective", r.certificate.primal)
                       .add("relative_gap", r.certificate.relative_gap())
                       .add("atoms", static_cast<int>(r.atoms.size()))
                       .add("rhs_solves", r.rhs_solves)
                       .add("backend", r.backend));

            t = bench::Clock::now();
            const control::DistributedLayout layout{d.offsets, d.rank};
            const control::NaturalOrder order(layout, std::vector<int>(d.input.begin(), d.input.begin() + d.owned));
            // The solve's vectors are per control; a vertex without one (a Dirichlet boundary) gets 0.
            auto on_vertices = [&](const fem::Vector& per_control) { return problem.on_owned_vertices(per_control, d.owned); };
            const std::vector<std::pair<const char*, fem::Vector>> fields = {
                {"u", on_vertices(r.u)}, {"phi", on_vertices(r.phi)}, {"mu", on_vertices(r.mu)},
                {"angle_defect", geo.angle_defect().head(d.owned)}};
            const auto file = std::filesystem::absolute(write_dir / (".bench_distribution-" + std::to_string(::getpid()) + ".h5"));
            const std::string name = control::DistributedLayout::broadcast(file.string());  // rank 0's
            if (rank == 0) {
                auto h5 = io::Hdf5File::create(name);
                for (const auto& [field, values] : fields)
                    h5.reserve_dataset(std::string("/fields/") + field, io::Hdf5Element::float64,
                                       {static_cast<size_t>(d.global_vertices())});
                h5.close();
            }
            MPI_Barrier(MPI_COMM_WORLD);
            {
                auto h5 = io::Hdf5File::open_parallel(name, MPI_COMM_WORLD);
                for (const auto& [field, values] : fields) {
                    const fem::Vector rows = order.to_blocks(values);
                    h5.write_rows(std::string("/fields/") + field, order.first(),
                                  std::span<const double>(rows.data(), static_cast<size_t>(rows.size())));
                }
                h5.close();
            }
            MPI_Barrier(MPI_COMM_WORLD);
            const double seconds = bench::seconds_since(t);
            long bytes = 0;
            if (rank == 0) {
                bytes = static_cast<long>(std::filesystem::file_size(name));
                std::filesystem::remove(name);
            }
            record("write", seconds, bench::JsonLine().add("fields", static_cast<int>(fields.size())).add("rows", order.count()).add("file_bytes", bytes));
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_distribution (rank %d): %s\n", rank, e.what());
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    // Rank by rank, so that the lines do not interleave.
    for (int r = 0; r < ranks; ++r) {
        MPI_Barrier(MPI_COMM_WORLD);
        if (r == rank)
            for (const auto& l : lines) std::printf("%s\n", l.c_str()), std::fflush(stdout);
    }
    return 0;
}
