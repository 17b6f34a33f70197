#include "problems/cones/distributed_cones.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace madcones::problems {

std::string unsupported_distributed(const std::string& variant, const ConeSettings& s) {
    if (variant != "auto" && variant != "closed" && variant != "dirichlet")
        return "the distributed solver has the closed and dirichlet variants, not " + variant;
    if (s.distortion_weight.size() || s.cone_weight.size()) return "the distributed solver has no per-vertex weights yet";
    if (!s.no_cone.empty() || !s.no_distortion.empty()) return "the distributed solver has no vertex masks yet";
    if (!s.free_cones.empty()) return "the distributed solver has no free cones yet";
    return {};
}

DistributedConeProblem make_distributed_cone_problem(const std::string& requested, const fem::DistributedMesh& mesh,
                                                     const fem::MeshGeometry& geometry, const ConeSettings& settings) {
    if (const std::string why = unsupported_distributed(requested, settings); !why.empty()) throw std::invalid_argument(why);
    const fem::Topology& top = geometry.topology();
    const int owned = mesh.owned;
    // Boundary vertices anywhere decide the variant; the decision must be the same on every rank.
    int boundary = 0;
    for (int k = 0; k < owned; ++k) boundary += top.is_boundary_vertex(k);
    const control::DistributedLayout vertices{mesh.offsets, mesh.rank};
    const int total_boundary = vertices.sum(boundary);
    const std::string variant = requested == "auto" ? (total_boundary ? "dirichlet" : "closed") : requested;
    if (variant == "closed" && total_boundary) throw std::invalid_argument("the closed-surface variant needs a mesh without boundary");
    if (variant == "dirichlet" && !total_boundary) throw std::invalid_argument("the Dirichlet variant needs a mesh with boundary");

    DistributedConeProblem out;
    out.variant = variant;
    for (int k = 0; k < owned; ++k)
        if (variant == "closed" || !top.is_boundary_vertex(k)) out.vertex_of_control.push_back(k);
    const int controls = static_cast<int>(out.vertex_of_control.size());
    if (variant == "dirichlet" && vertices.sum(controls) == 0)
        throw std::invalid_argument("every vertex lies on the boundary: with u fixed there (variant dirichlet) there is nothing to optimise");
    control::DistributedControlProblem& p = out.control;
    p.layout = control::DistributedLayout::from_owned(controls);

    // The control index of every local vertex (−1 on the boundary): owned ones numbered here,
    // ghosts' from their owners through the vertex rows' ghost exchange.
    const auto L_rows = fem::owned_rows(geometry.cotan_laplacian(), mesh);
    const control::GhostValues vertex_ghosts(vertices, L_rows);
    fem::Vector control_of_owned = fem::Vector::Constant(owned, -1.0);
    for (int c = 0; c < controls; ++c) control_of_owned[out.vertex_of_control[c]] = p.layout.first() + c;
    const fem::Vector control_of = vertex_ghosts.with_ghosts(control_of_owned);
    // L's rows in the partition numbering, restricted to the controls (L_II for Dirichlet).
    std::vector<Eigen::Triplet<double>> entries;
    for (int c = 0; c < controls; ++c)
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(L_rows, out.vertex_of_control[c]); it; ++it) {
            const int col = static_cast<int>(control_of[vertex_ghosts.local_index(static_cast<int>(it.col()))]);
            if (col >= 0) entries.emplace_back(c, col, it.value());
        }
    auto A = std::make_shared<Eigen::SparseMatrix<double, Eigen::RowMajor>>(controls, p.layout.size());
    A->setFromTriplets(entries.begin(), entries.end());
    p.A = std::move(A);
    p.W.resize(controls);
    p.f.resize(controls);
    for (int c = 0; c < controls; ++c) {
        const int k = out.vertex_of_control[c];
        p.W[c] = geometry.lumped_mass()[k];
        p.f[c] = geometry.angle_defect()[k];
    }
    if (variant == "closed") p.kernel = fem::Vector::Ones(controls);
    const double cost = settings.allow_cones ? settings.lambda : 0.0;
    p.cost = fem::Vector::Constant(controls, cost);
    p.lower = fem::Vector::Constant(controls, settings.allow_cones ? settings.angle_lower : 0.0);
    p.upper = fem::Vector::Constant(controls, settings.allow_cones ? settings.angle_upper : 0.0);
    if (variant == "closed") {
        // Gauss–Bonnet: the cones must total 2πχ = Σ Ω within their bounds (as
        // ConeProblem::check_gauss_bonnet_feasible says it, on every rank).
        const double total = p.layout.sum(p.f.sum()), tol = 1e-9 * (1 + std::abs(total));
        const int n = p.layout.size();
        const double lo = settings.allow_cones ? n * settings.angle_lower : 0.0, hi = settings.allow_cones ? n * settings.angle_upper : 0.0;
        if (total < lo - tol || total > hi + tol) {
            auto fmt = [](double x) {
                char buf[32];
                std::snprintf(buf, sizeof buf, "%.4gπ", x / std::numbers::pi);
                return std::string(buf);
            };
            const int chi = static_cast<int>(std::lround(total / (2 * std::numbers::pi)));
            throw std::invalid_argument("infeasible: Gauss–Bonnet needs the cones to total 2πχ = " + fmt(total) + " (χ = " +
                                        std::to_string(chi) + "), but the angle bounds and masks allow only [" + fmt(lo) + ", " +
                                        fmt(hi) + "]");
        }
    }
    return out;
}

}  // namespace madcones::problems
