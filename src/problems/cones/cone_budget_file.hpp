#pragma once
// The /budget group of the results file (doc/results-file.md): the whole trade-off a cone
// budget search explored, not only its winner.
#include "problems/cones/cone_budget.hpp"

namespace madcones::io {
class Hdf5File;
}

namespace madcones::problems {

void write_budget_group(io::Hdf5File& file, const BudgetResult& budget);

}  // namespace madcones::problems
