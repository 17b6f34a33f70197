#include "apps/madcones/distributed_run.hpp"

#include <petscsys.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "apps/common/interrupts.hpp"
#include "apps/madcones/progress.hpp"
#include "control/petsc_state_factor.hpp"
#include "control/distributed_layout.hpp"
#include "control/graph_partition.hpp"
#include "control/natural_order.hpp"
#include "control/petsc_session.hpp"
#include "fem/mesh_distribution.hpp"
#include "io/read_mesh.hpp"
#include "problems/cones/distributed_cone_solver.hpp"

namespace madcones::app {

namespace {

// Rank 0's failure, on the other ranks: they stop too, and only rank 0's message is seen.
struct FailedOnRankZero : std::runtime_error {
    FailedOnRankZero() : std::runtime_error("stopped: rank 0 failed (its message says why)") {}
};

int world_rank() { return control::PetscSession::rank(); }

// Every rank's entries of a vertex field (local vertices < owned), on rank 0 in the whole
// mesh's numbering; empty elsewhere. `input_of_all` is rank 0's gathered d.input of owned vertices.
class VertexGather {
public:
    explicit VertexGather(const fem::DistributedMesh& d) : d_(d), counts_(d.ranks()), displs_(d.ranks()) {
        for (int r = 0; r < d.ranks(); ++r) counts_[r] = d.offsets[r + 1] - d.offsets[r], displs_[r] = d.offsets[r];
        if (d.rank == 0) input_.resize(d.global_vertices());
        MPI_Gatherv(d.input.data(), d.owned, MPI_INT, input_.data(), counts_.data(), displs_.data(), MPI_INT, 0, PETSC_COMM_WORLD);
    }
    fem::Vector operator()(const fem::Vector& owned) const {
        std::vector<double> packed(d_.rank == 0 ? d_.global_vertices() : 0);
        MPI_Gatherv(owned.data(), d_.owned, MPI_DOUBLE, packed.data(), counts_.data(), displs_.data(), MPI_DOUBLE, 0, PETSC_COMM_WORLD);
        fem::Vector out;
        if (d_.rank != 0) return out;
        out.resize(d_.global_vertices());
        for (size_t k = 0; k < packed.size(); ++k) out[input_[k]] = packed[k];
        return out;
    }

private:
    const fem::DistributedMesh& d_;
    std::vector<int> counts_, displs_, input_;
};

// A per-vertex field of cones (0 elsewhere), in the whole mesh's numbering: at vertices
// first .. first + count − 1 of it (by default all n).
fem::Vector cone_field(const std::vector<problems::Cone>& cones, int count, int first = 0) {
    fem::Vector mu = fem::Vector::Zero(count);
    for (const auto& c : cones)
        if (c.vertex >= first && c.vertex < first + count) mu[c.vertex - first] = c.angle;
    return mu;
}

problems::ConeConfiguration configuration(std::vector<problems::Cone> cones, double energy) {
    problems::ConeConfiguration c;
    c.energy = energy;
    c.fields.energy = energy;
    c.absolute_angle = problems::absolute_angle(cones);
    c.signed_angle = problems::signed_angle(cones);
    c.cones = std::move(cones);
    return c;
}

}  // namespace

bool distributed_requested(const RunOptions& o) {
    return o.solver == "pdap" && o.backend == "petsc" && control::PetscSession::is_initialized() && control::PetscSession::size() > 1;
}

std::string distributed_unsupported(const RunOptions& o) {
    if (o.max_rms_u || o.max_cones) return "the cone budgets are not distributed";
    if (o.multires) return "--multires is not distributed";
    if (o.variant == "l1-foil") return "the distributed solver does not have the l1-foil variant";
    if (o.feature_size_weights || !o.cone_weight_file.empty() || !o.distortion_weight_file.empty())
        return "per-vertex weights are not distributed";
    if (!o.no_cone_file.empty() || !o.no_distortion_file.empty()) return "vertex masks are not distributed";
    if (!o.free_cones.empty() || !o.free_cones_file.empty()) return "free cones are not distributed";
    return {};
}

namespace {
DistributedRun solve_on_ranks(const RunOptions& o);
}

DistributedRun solve_distributed(const RunOptions& o) {
    // An exception every rank meets alike (bad options or mesh, an infeasible problem, a
    // factorisation or support problem that fails) stops them together, each as a serial run
    // would. Any other may be one rank's alone, while the others wait in a collective call for
    // it: then the only way out is to abort them all.
    try {
        return solve_on_ranks(o);
    } catch (const std::invalid_argument&) {
        throw;
    } catch (const control::CollectiveFailure&) {
        throw;
    } catch (const control::PetscStateFactorFailure&) {
        throw;
    } catch (const FailedOnRankZero&) {
        throw;
    } catch (const Interrupted&) {
        throw;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "madcones: error: %s (on rank %d of the distributed run: stopping every rank)\n", e.what(), world_rank());
        std::fflush(stderr);
        MPI_Abort(PETSC_COMM_WORLD, 1);
        throw;
    }
}

namespace {

DistributedRun solve_on_ranks(const RunOptions& o) {
    const int rank = world_rank();
    DistributedRun out;

    // 1. Rank 0 reads and checks the mesh; every rank learns how that went before any
    // collective call that depends on it (no rank is left waiting).
    io::MeshReadReport report;
    std::optional<fem::SurfaceMesh> mesh;
    std::exception_ptr failure;
    int status = 0;  // 0 read, 1 failed, 2 not one surface
    if (rank == 0) {
        try {
            io::MeshReadOptions read_options;
            read_options.several_components = true;
            mesh = io::read_mesh(o.input, &report, read_options);
            if (fem::Topology(mesh->triangles, mesh->num_vertices()).num_components() > 1) status = 2;
            // (the replicated run a mesh of several components falls back to reads it again, and warns)
            if (status == 0)
                for (const auto& w : report.warnings) std::fprintf(stderr, "madcones: warning: %s\n", w.c_str());
        } catch (...) {
            failure = std::current_exception();
            status = 1;
        }
    }
    MPI_Bcast(&status, 1, MPI_INT, 0, PETSC_COMM_WORLD);
    if (status == 1) {
        if (rank == 0) std::rethrow_exception(failure);
        throw FailedOnRankZero();
    }
    if (status == 2) {
        out.why = "the mesh has several connected components";
        return out;
    }
    out.taken = true;

    // 2. The unit-area mesh, partitioned; rank 0 keeps the mesh as read for the results.
    fem::DistributedMesh d;
    std::string partitioner;
    {
        std::optional<fem::SurfaceMesh> unit;
        if (rank == 0) {
            unit = *mesh;
            fem::normalize_to_unit_area(*unit);
        }
        d = fem::distribute_mesh(
            unit ? &*unit : nullptr,
            [&](int first, int rows, std::span<const int> start, std::span<const int> adjacent) {
                auto p = control::partition_graph(first, rows, start, adjacent);
                partitioner = p.partitioner;
                return p.target;
            },
            PETSC_COMM_WORLD);
    }

    // Whether rank 0 writes PREFIX.msh, the only output that needs fields of every vertex
    // (the same on every rank: it decides collective gathers; writes_files is rank 0's alone).
    const bool views = o.msh && !o.output_prefix.empty();
    problems::DistributedConeResult result;
    fem::Vector raw_u, raw_phi, final_u;
    double rms_u = 0;
    {
        const int owned = d.owned;
        // The problem's rows, and what the results fields need of the local geometry (its
        // owned entries, and L's rows at Dirichlet boundary vertices); the geometry itself
        // (local L, corner angles and cotangents, areas, topology) is freed before the solve.
        problems::DistributedConeProblem problem;
        fem::Vector mass, geodesic, curvature;
        std::vector<char> on_boundary(owned);
        Eigen::SparseMatrix<double, Eigen::RowMajor> L_boundary;
        {
            const fem::Topology top(d.local.triangles, d.local.num_vertices());
            const fem::MeshGeometry geo(d.local, top);
            problems::ConeSettings settings;
            settings.lambda = o.lambda;
            if (o.angle_lower) settings.angle_lower = *o.angle_lower;
            if (o.angle_upper) settings.angle_upper = *o.angle_upper;
            settings.allow_cones = o.allow_cones;
            settings.boundary_lambda = o.boundary_lambda;
            try {
                problem = problems::make_distributed_cone_problem(o.variant, d, geo, settings);
            } catch (const std::invalid_argument& e) {
                throw std::invalid_argument(o.input + ": " + e.what());  // the same on every rank
            }
            mass = geo.lumped_mass().head(owned);
            geodesic = geo.geodesic_curvature().head(owned);
            curvature = geo.angle_defect().head(owned) + geodesic;  // the field "angle_defect" (Ω + k)
            for (int k = 0; k < owned; ++k) on_boundary[k] = top.is_boundary_vertex(k);
            if (problem.variant == "dirichlet") {
                L_boundary = fem::owned_rows(geo.cotan_laplacian(), d);
                L_boundary.prune([&](Eigen::Index row, Eigen::Index, double) { return on_boundary[row] != 0; });
            }
        }
        if (!o.quiet && rank == 0)
            std::fprintf(stderr, "madcones: %s: %d vertices, variant %s, λ = %g, solver pdap distributed over %d ranks (%s partition)\n",
                         o.input.c_str(), d.global_vertices(), problem.variant.c_str(), o.lambda, d.ranks(), partitioner.c_str());
        problems::ConeSolveOptions opt;
        opt.cone_tolerance = o.cone_tolerance;
        opt.merge.radius = o.merge_radius;
        opt.merge.energy_tolerance = o.merge_energy_tolerance;
        opt.reoptimize = o.reoptimize;
        if (!o.quiet) opt.solver.monitor = print_progress;
        result = problems::solve_cones_distributed(problem, d, opt);

        // 3. The fields the results files hold, on every rank's vertices: u, φ (0 on a
        // Dirichlet boundary) and the flattened boundary's curvature (k − (L u) on a Dirichlet
        // boundary, the boundary controls on a free one).
        auto on_vertices = [&](const fem::Vector& per_control) { return problem.on_owned_vertices(per_control, owned); };
        const fem::Vector u = on_vertices(result.solve.u);
        fem::Vector boundary_curvature = fem::Vector::Zero(owned);
        for (size_t c = 0; c < problem.vertex_of_control.size(); ++c)  // a free boundary's: its controls
            if (problem.boundary_site[c]) boundary_curvature[problem.vertex_of_control[c]] = result.solve.mu[static_cast<Eigen::Index>(c)];
        if (problem.variant == "dirichlet") {
            const control::DistributedLayout vertices{d.offsets, d.rank};
            const fem::Vector Lu = control::GhostValues(vertices, L_boundary).apply(u);
            for (int k = 0; k < owned; ++k)
                if (on_boundary[k]) boundary_curvature[k] = geodesic[k] - Lu[k];
        }
        const fem::Vector u_final = on_vertices(result.final_u);
        const fem::Vector phi = on_vertices(result.solve.phi);

        // 4. Every rank's rows of the results fields, in the file's vertex order.
        const control::NaturalOrder order(control::DistributedLayout{d.offsets, d.rank},
                                          std::vector<int>(d.input.begin(), d.input.begin() + owned));
        problems::ConeFields optimum_rows, final_rows;
        optimum_rows.u = order.to_blocks(u);
        optimum_rows.log_scale = -optimum_rows.u;
        optimum_rows.phi = order.to_blocks(phi);
        optimum_rows.mu = cone_field(result.raw, order.count(), order.first());
        optimum_rows.boundary_curvature = order.to_blocks(boundary_curvature);
        final_rows.log_scale = -order.to_blocks(u_final);
        final_rows.mu = cone_field(result.final_configuration(), order.count(), order.first());
        // Rank 0 gathers what the Gmsh views show besides the cones (u, φ and the final u),
        // unless there are none (--no-msh, or no files).
        if (views) {
            const VertexGather gather(d);
            raw_u = gather(u);
            raw_phi = gather(phi);
            final_u = gather(u_final);
        }
        // RMS log scale factor of the final configuration (rms_log_scale.hpp), over the ranks.
        const fem::Vector& m = mass;
        const control::DistributedLayout vertices{d.offsets, d.rank};
        const double area = vertices.sum(m.sum());
        const double mean = problem.control.kernel ? vertices.sum(m.dot(u_final)) / area : 0.0;
        const fem::Vector centred = u_final.array() - mean;
        rms_u = std::sqrt(vertices.sum(m.dot(centred.cwiseProduct(centred))) / area);
        // Last: from here on rank 0 owes the others one word (distributed_fields.hpp), which an
        // exception on rank 0 alone must not send while they wait in another collective.
        out.fields = std::make_unique<DistributedFieldRows>(
            order.first(), problems::result_fields(optimum_rows, final_rows, order.to_blocks(curvature)));
    }  // the factorisation, the local mesh's geometry and the problem are freed here
    out.converged = result.solve.converged;
    if (rank != 0) return out;

    // 5. Rank 0: the component as solve_component leaves it, from the gathered fields.
    const int n = mesh->num_vertices(), m = mesh->num_triangles();
    out.numbering = std::make_unique<io::VertexNumbering>(report, o.one_based ? 1 : 0);
    std::vector<int> vertex(n), triangle(m);
    std::iota(vertex.begin(), vertex.end(), 0);
    std::iota(triangle.begin(), triangle.end(), 0);
    out.run = std::make_unique<ComponentRun>(std::move(*mesh), *out.numbering, std::move(vertex), std::move(triangle));
    mesh.reset();
    problems::ConeResult& r = out.run->direct;
    r.variant = result.variant;
    r.lambda = o.lambda;
    control::SolveResult& s = r.solve;
    s.solver = "pdap";
    s.converged = result.solve.converged;
    s.stopped_early = result.solve.stopped_early;
    s.note = result.solve.note;
    s.certificate = result.solve.certificate;
    s.history = result.solve.history;
    s.outer_iterations = static_cast<int>(result.solve.history.size());
    s.factorizations = 1;
    s.rhs_solves = s.linear_solves = result.solve.rhs_solves;
    s.seconds = result.solve.seconds;
    s.backend = result.solve.backend;
    s.backend_counters = {{"factorizations", 1}, {"rhs_solves", result.solve.rhs_solves}, {"ranks", d.ranks()}};
    r.raw = configuration(result.raw, result.raw_energy);
    r.raw.fields.u = raw_u;
    r.raw.fields.log_scale = -raw_u;
    r.raw.fields.phi = raw_phi;
    const int view_size = views ? n : 0;  // the per-vertex fields are the views' alone
    r.raw.fields.mu = cone_field(result.raw, view_size);
    r.clusters = result.clusters;
    r.merged = configuration(result.merged, result.merged_energy);
    r.merged.fields.mu = cone_field(result.merged, view_size);
    r.reoptimization_note = result.reoptimization_note;
    r.reoptimization_linear_solves = result.reoptimization_rhs_solves;
    problems::ConeConfiguration& fin = result.reoptimized ? r.reoptimized.emplace(configuration(result.final_cones, result.final_energy))
                                                          : r.merged;
    fin.fields.u = final_u;
    fin.fields.log_scale = -final_u;
    fin.fields.mu = cone_field(fin.cones, view_size);
    out.run->distributed_rms_u = rms_u;
    return out;
}

}  // namespace

}  // namespace madcones::app
