#include "problems/cones/reweighting.hpp"

#include <cmath>
#include <stdexcept>

namespace madcones::problems {

Reweighting reweight_from(const ConeProblem& problem, const fem::Vector& mu, double epsilon_relative,
                          double cone_tolerance) {
    if (!(epsilon_relative > 0)) throw std::invalid_argument("reweighting: ε must be positive");
    if (mu.size() != problem.num_sites()) throw std::invalid_argument("reweighting: μ does not match the problem's sites");
    // Typical angle of the previous optimum: the mean over its cones (entries above the
    // extraction tolerance), not over all sites, so the mesh size does not enter.
    double sum = 0;
    int count = 0;
    for (int k = 0; k < problem.num_sites(); ++k)
        if (problem.site_kind(k) == SiteKind::cone && std::abs(mu[k]) > cone_tolerance) sum += std::abs(mu[k]), ++count;
    if (count == 0) throw std::invalid_argument("reweighting: the previous optimum has no cone");
    Reweighting r;
    r.epsilon = epsilon_relative * sum / count;
    // c from Σ c|μ|/(|μ|+ε) = Σ|μ| over every cone site (entries below the tolerance count too:
    // they are part of the previous penalty).
    double total = 0, weighted = 0;
    for (int k = 0; k < problem.num_sites(); ++k)
        if (problem.site_kind(k) == SiteKind::cone) {
            const double a = std::abs(mu[k]);
            total += a;
            weighted += a / (a + r.epsilon);
        }
    r.scale = total / weighted;
    r.factor = fem::Vector::Ones(problem.geometry().mesh().num_vertices());
    for (int k = 0; k < problem.num_sites(); ++k)
        if (problem.site_kind(k) == SiteKind::cone) r.factor[problem.site_vertex(k)] = r.scale / (std::abs(mu[k]) + r.epsilon);
    return r;
}

ConeSettings reweighted_settings(const ConeSettings& base, const fem::Vector& factor) {
    ConeSettings s = base;
    s.cone_weight = base.cone_weight.size() ? fem::Vector(base.cone_weight.cwiseProduct(factor)) : factor;
    return s;
}

}  // namespace madcones::problems
