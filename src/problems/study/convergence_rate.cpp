#include "problems/study/convergence_rate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace madcones::problems::study {

std::vector<double> successive_differences(const std::vector<double>& x) {
    std::vector<double> d;
    for (size_t k = 0; k + 1 < x.size(); ++k) d.push_back(std::abs(x[k] - x[k + 1]));
    return d;
}

RateFit successive_difference_rate(const std::vector<double>& h, const std::vector<double>& x) {
    if (h.size() != x.size()) throw std::invalid_argument("successive_difference_rate: h and x differ in length");
    const std::vector<double> d = successive_differences(x);
    std::vector<double> lx, ly;
    for (size_t k = 0; k < d.size(); ++k)
        if (std::isfinite(d[k]) && d[k] > 0 && std::isfinite(h[k]) && h[k] > 0) {
            lx.push_back(std::log(h[k]));
            ly.push_back(std::log(d[k]));
        }
    RateFit fit;
    fit.points = static_cast<int>(lx.size());
    if (fit.points < 2) return fit;
    Eigen::MatrixXd A(fit.points, 2);
    Eigen::VectorXd b(fit.points);
    for (int k = 0; k < fit.points; ++k) {
        A(k, 0) = 1.0;
        A(k, 1) = lx[k];
        b[k] = ly[k];
    }
    const Eigen::Vector2d c = A.colPivHouseholderQr().solve(b);
    fit.constant = std::exp(c[0]);
    fit.rate = c[1];
    return fit;
}

double relative_spread(const std::vector<double>& x) {
    if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    return (*hi - *lo) / *lo;
}

}  // namespace madcones::problems::study
