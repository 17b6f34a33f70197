#include "problems/cones/distributed_cones.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace madcones::problems {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Term {
    double cost, lower, upper;
};

bool free_boundary(const std::string& v) {
    return v == "neumann" || v == "optimal-dirichlet" || v == "polygonal" || v == "convex";
}

// The regularizer's term at a boundary vertex of the free-boundary variants (free_boundary.cpp).
Term boundary_term(const std::string& v, const ConeSettings& s) {
    if (v == "polygonal") return {s.boundary_lambda < 0 ? s.lambda : s.boundary_lambda, -kInf, kInf};
    if (v == "convex") return {0.0, 0.0, kInf};
    return {0.0, -kInf, kInf};  // neumann, optimal-dirichlet: the boundary's curvature is free
}

std::string pi_text(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4gπ", x / std::numbers::pi);
    return buf;
}

}  // namespace

std::string unsupported_distributed(const std::string& variant, const ConeSettings& s) {
    if (variant != "auto" && variant != "closed" && variant != "dirichlet" && !free_boundary(variant))
        return "the distributed solver does not have the " + variant + " variant";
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
    if (variant != "closed" && !total_boundary) throw std::invalid_argument("the " + variant + " variant needs a mesh with boundary");

    // Controls: every vertex, except the boundary's under Dirichlet data (u = 0 there). Under
    // a free boundary the boundary vertices' controls are the flattened boundary's curvature.
    DistributedConeProblem out;
    out.variant = variant;
    const bool dirichlet = variant == "dirichlet";
    for (int k = 0; k < owned; ++k)
        if (!dirichlet || !top.is_boundary_vertex(k)) {
            out.vertex_of_control.push_back(k);
            out.boundary_site.push_back(!dirichlet && top.is_boundary_vertex(k));
        }
    const int controls = static_cast<int>(out.vertex_of_control.size());
    if (dirichlet && vertices.sum(controls) == 0)
        throw std::invalid_argument("every vertex lies on the boundary: with u fixed there (variant dirichlet) there is nothing to optimise");
    control::DistributedControlProblem& p = out.control;
    p.layout = control::DistributedLayout::from_owned(controls);

    // The control index of every local vertex (−1 on a Dirichlet boundary): owned ones numbered
    // here, ghosts' from their owners through the vertex rows' ghost exchange.
    const auto L_rows = fem::owned_rows(geometry.cotan_laplacian(), mesh);
    fem::Vector control_of;
    {
        const control::GhostValues vertex_ghosts(vertices, L_rows);
        fem::Vector control_of_owned = fem::Vector::Constant(owned, -1.0);
        for (int c = 0; c < controls; ++c) control_of_owned[out.vertex_of_control[c]] = p.layout.first() + c;
        control_of = vertex_ghosts.with_ghosts(control_of_owned);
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
    }
    p.W.resize(controls);
    p.f.resize(controls);
    p.cost.resize(controls);
    p.lower.resize(controls);
    p.upper.resize(controls);
    const Term cone = settings.allow_cones ? Term{settings.lambda, settings.angle_lower, settings.angle_upper} : Term{0.0, 0.0, 0.0};
    const Term edge = boundary_term(variant, settings);
    for (int c = 0; c < controls; ++c) {
        const int k = out.vertex_of_control[c];
        p.W[c] = geometry.lumped_mass()[k];
        // Ω inside; on a free boundary also its geodesic curvature k (FreeBoundaryConeProblem).
        p.f[c] = geometry.angle_defect()[k] + (dirichlet ? 0.0 : geometry.geodesic_curvature()[k]);
        const Term& t = out.boundary_site[c] ? edge : cone;
        p.cost[c] = t.cost;
        p.lower[c] = t.lower;
        p.upper[c] = t.upper;
    }
    if (!dirichlet) {
        p.kernel = fem::Vector::Ones(controls);
        // Gauss–Bonnet: the cones (and the boundary's turning) must total 2πχ = Σ f within
        // their bounds (ConeProblem::check_gauss_bonnet_feasible, said the same on every rank).
        const double total = p.layout.sum(p.f.sum()), lo = p.layout.sum(p.lower.sum()), hi = p.layout.sum(p.upper.sum());
        const double tol = 1e-9 * (1 + std::abs(total));
        if (total < lo - tol || total > hi + tol)
            throw std::invalid_argument("infeasible: Gauss–Bonnet needs the cones" +
                                        std::string(variant == "closed" ? "" : " and the boundary turning") + " to total 2πχ = " +
                                        pi_text(total) + " (χ = " + std::to_string(std::lround(total / (2 * std::numbers::pi))) +
                                        "), but the angle bounds and masks allow only [" + pi_text(lo) + ", " + pi_text(hi) + "]");
    }
    return out;
}

}  // namespace madcones::problems
