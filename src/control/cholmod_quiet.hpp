#pragma once
// CHOLMOD prints its warnings ("not positive definite", …) on stdout by default, which would
// break the apps' stdout (a --json document alone). Every caller checks info() and reports
// a failure in its own words, so the library's printing is switched off on each factor.
#include <Eigen/CholmodSupport>

namespace madcones::control {

template <class Decomposition>
void quiet_cholmod(Decomposition& d) {
    d.cholmod().print = 0;
}

}  // namespace madcones::control
