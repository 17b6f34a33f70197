#pragma once
#include "apps/madcones/run_options.hpp"

namespace madcones::app {

// Reads, solves, reports and writes; returns the exit code. Throws on errors (the caller
// prints them as one line "madcones: error: ...").
int run(const RunOptions& options);

}  // namespace madcones::app
