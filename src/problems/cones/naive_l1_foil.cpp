#include "problems/cones/naive_l1_foil.hpp"

#include <stdexcept>

namespace madcones::problems {

NaiveL1FunctionCones::NaiveL1FunctionCones(const fem::MeshGeometry& g, ConeSettings settings)
    : ConeProblem(g, std::move(settings)) {
    if (!g.topology().is_closed()) throw std::invalid_argument("the L¹ foil is implemented for closed surfaces");
    if (settings_.distortion_weight.size() || settings_.cone_weight.size() || !settings_.no_cone.empty() || !settings_.no_distortion.empty() ||
        !settings_.free_cones.empty() || !settings_.allow_cones)
        throw std::invalid_argument("the L¹ foil takes λ (and angle bounds) only");
    const auto& mesh = g.mesh();
    const int n = mesh.num_vertices(), m = mesh.num_triangles();
    // The control is the curvature mass q_t = A_t f_t of each triangle (better scaled than the
    // density f_t for the Moreau–Yosida path), spread equally to its corners: B_it = 1/3, and
    // the L¹ norm of f is Σ_t |q_t|.
    std::vector<Eigen::Triplet<double>> trip;
    for (int t = 0; t < m; ++t)
        for (int c = 0; c < 3; ++c) trip.emplace_back(mesh.triangles(t, c), t, 1.0 / 3.0);
    problem_.B.resize(n, m);
    problem_.B.setFromTriplets(trip.begin(), trip.end());
    problem_.A = g.cotan_laplacian();
    problem_.W = g.lumped_mass();
    problem_.f = g.angle_defect();
    problem_.kernel = fem::Vector::Ones(n);
    // Angle bounds act on each triangle's contribution q_t/3 to a vertex, the closest
    // separable analogue of bounds on the vertex measure.
    problem_.regularizer = std::make_shared<control::WeightedL1WithBounds>(
        fem::Vector::Constant(m, settings_.lambda), fem::Vector::Constant(m, 3 * settings_.angle_lower),
        fem::Vector::Constant(m, 3 * settings_.angle_upper), "naive L¹ function norm");
    // No cone sites: the controls are face densities, not vertex measures.
    set_sites({}, {});
    check_gauss_bonnet_feasible();
}

ConeFields NaiveL1FunctionCones::fields(const fem::Vector& u, const fem::Vector& phi, const fem::Vector& q) const {
    return fields_on_all_vertices(u, phi, problem_.B * q);
}

}  // namespace madcones::problems
