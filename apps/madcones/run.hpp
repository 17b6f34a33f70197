#pragma once
#include <stdexcept>

#include "apps/madcones/run_options.hpp"

namespace madcones::app {

// Options that cannot work for this input, found before any computation (exit status 2, as
// for options CLI11 refuses).
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Reads, solves, reports and writes; returns the exit code. Throws on errors (the caller
// prints them as one line "madcones: error: ...").
int run(const RunOptions& options);

}  // namespace madcones::app
