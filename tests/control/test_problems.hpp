#pragma once
// Small hand-made control problems and an independent dense pre-dual solver for the engine
// tests. Everything here is deliberately written without the engine's own helpers.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "control/cholmod_backend.hpp"
#include "control/control_problem.hpp"
#include "control/eigen_backend.hpp"
#include "control/regularizer.hpp"
#include "control/semismooth_newton.hpp"

namespace madcones::control::testing {

inline Vector random_vector(std::mt19937& rng, int n, double lo, double hi) {
    std::uniform_real_distribution<double> d(lo, hi);
    Vector v(n);
    for (int i = 0; i < n; ++i) v[i] = d(rng);
    return v;
}

// 1-D Dirichlet Laplacian tridiag(−1, 2, −1), n×n, SPD.
inline SparseMatrix dirichlet_laplacian(int n) {
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < n; ++i) {
        t.emplace_back(i, i, 2.0);
        if (i > 0) t.emplace_back(i, i - 1, -1.0);
        if (i + 1 < n) t.emplace_back(i, i + 1, -1.0);
    }
    SparseMatrix A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    return A;
}

// Closed ring Laplacian with edge weights c_e (edge e joins e and e+1 mod n); kernel = constants.
inline SparseMatrix ring_laplacian(const Vector& edge_weight) {
    const int n = static_cast<int>(edge_weight.size());
    std::vector<Eigen::Triplet<double>> t;
    for (int e = 0; e < n; ++e) {
        const int i = e, j = (e + 1) % n;
        const double c = edge_weight[e];
        t.emplace_back(i, i, c);
        t.emplace_back(j, j, c);
        t.emplace_back(i, j, -c);
        t.emplace_back(j, i, -c);
    }
    SparseMatrix A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    return A;
}

// The small SPD test problem of the certificate tests: A = Dirichlet Laplacian (n = 50),
// W ∈ [0.5, 1.5], f ∈ [−1, 1], y_d ∈ [−1, 1], measure norm with weights ∈ [0.5, 1.5].
struct SpdData {
    SparseMatrix A;
    Vector W, f, y_d, weights;
};

inline SpdData spd_data(unsigned seed, int n = 50) {
    std::mt19937 rng(seed);
    SpdData d;
    d.A = dirichlet_laplacian(n);
    d.W = random_vector(rng, n, 0.5, 1.5);
    d.f = random_vector(rng, n, -1.0, 1.0);
    d.y_d = random_vector(rng, n, -1.0, 1.0);
    d.weights = random_vector(rng, n, 0.5, 1.5);
    return d;
}

inline ControlProblem make_problem(const SparseMatrix& A, const Vector& W, const Vector& f, const Vector& y_d,
                                   std::shared_ptr<const Regularizer> R) {
    ControlProblem p;
    p.A = A;
    p.W = W;
    p.f = f;
    p.y_target = y_d;
    p.regularizer = std::move(R);
    return p;
}

inline double objective(const ControlProblem& p, const Vector& u, const Vector& mu) {
    const Vector e = u - p.target();
    return 0.5 * e.dot(p.W.cwiseProduct(e)) + p.regularizer->total_value(mu);
}

// Independent solve of the pre-dual  max gᵀφ − ½φᵀKφ  s.t.  lo_i ≤ φ_i ≤ hi_i  (a box; for the
// plain measure norm lo = −λw, hi = λw) by FISTA with gradient-based adaptive restart on the
// dense K = A W⁻¹ Aᵀ. Returns φ; μ = g − Kφ, u = y_d + W⁻¹Aᵀφ.
struct DenseDualSolution {
    Vector phi, mu, u;
    int iterations = 0;
    double projected_gradient = 0;
};

inline DenseDualSolution fista_box_qp(const ControlProblem& p, const Vector& lo, const Vector& hi, int max_iter = 400000,
                                      double tol = 1e-13) {
    const int n = p.size();
    const Eigen::MatrixXd A = Eigen::MatrixXd(p.A);
    const Eigen::MatrixXd K = A * p.W.cwiseInverse().asDiagonal() * A.transpose();
    const Vector g = p.f - A * p.target();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(K, Eigen::EigenvaluesOnly);
    const double Lip = es.eigenvalues().maxCoeff();
    auto project = [&](Vector x) {
        for (int i = 0; i < n; ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
        return x;
    };
    Vector x = project(Vector::Zero(n)), y = x, x_old = x;
    double t = 1.0;
    DenseDualSolution out;
    int k = 0;
    for (; k < max_iter; ++k) {
        const Vector grad = K * y - g;  // gradient of the minimised ½φᵀKφ − gᵀφ
        x_old = x;
        x = project(y - grad / Lip);
        // adaptive restart (O'Donoghue–Candès): momentum only while it helps
        if ((y - x).dot(x - x_old) > 0) {
            t = 1.0;
            y = x;
            continue;
        }
        const double t_new = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * t * t));
        y = x + ((t - 1.0) / t_new) * (x - x_old);
        t = t_new;
        if (k % 1000 == 0) {
            const Vector gx = K * x - g;
            const double pg = (x - project(x - gx)).lpNorm<Eigen::Infinity>();
            if (pg < tol) break;
        }
    }
    out.phi = x;
    out.mu = g - K * x;
    out.u = p.target() + p.W.cwiseInverse().cwiseProduct(A.transpose() * x);
    out.iterations = k;
    const Vector gx = K * x - g;
    out.projected_gradient = (x - project(x - gx)).lpNorm<Eigen::Infinity>();
    return out;
}

}  // namespace madcones::control::testing
