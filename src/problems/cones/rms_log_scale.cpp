#include "problems/cones/rms_log_scale.hpp"

#include <cmath>

namespace madcones::problems {

double rms_log_scale(const ConeProblem& problem, const ConeFields& fields) {
    const fem::Vector& m = problem.geometry().lumped_mass();
    const double area = m.sum();  // 1 on the unit-area mesh; dividing keeps other scalings honest
    fem::Vector u = fields.u;
    if (problem.control_problem().kernel) u.array() -= m.dot(u) / area;
    return std::sqrt(m.dot(u.cwiseProduct(u)) / area);
}

}  // namespace madcones::problems
