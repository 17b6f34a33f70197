#pragma once
// Observed convergence of a quantity over the levels of a study.
#include <limits>
#include <vector>

namespace madcones::problems::study {

struct RateFit {
    double rate = std::numeric_limits<double>::quiet_NaN();      // p in |x_k − x_{k+1}| ≈ C h_k^p
    double constant = std::numeric_limits<double>::quiet_NaN();  // C
    int points = 0;  // differences used (those with both values finite and a nonzero difference)
};

// Least-squares fit of log|x_k − x_{k+1}| = log C + p log h_k over consecutive levels k. The
// difference to the next level stands in for the unknown error of level k; for a rate p the
// two agree up to the factor 1 − (h_{k+1}/h_k)^p. Needs at least two differences (else NaN).
RateFit successive_difference_rate(const std::vector<double>& h, const std::vector<double>& x);

// |x_k − x_{k+1}| for k = 0 … n−2.
std::vector<double> successive_differences(const std::vector<double>& x);

// (max − min) / min of positive values: "varies by at most 25 %" means ≤ 0.25. NaN if empty.
double relative_spread(const std::vector<double>& x);

}  // namespace madcones::problems::study
