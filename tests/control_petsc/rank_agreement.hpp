#pragma once
// Whether every MPI rank holds the same bits: the replicated engine's ranks must, or their
// collective PETSc calls fall out of step. Shared by the PETSc tests.
#include <petscsys.h>

#include <cstddef>
#include <cstdint>

namespace madcones::test {

// FNV-1a over `count` doubles, continuing from `h`.
inline std::uint64_t fnv1a(const double* data, std::size_t count, std::uint64_t h = 1469598103934665603ull) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < sizeof(double) * count; ++k) h = (h ^ bytes[k]) * 1099511628211ull;
    return h;
}

inline bool same_on_all_ranks(std::uint64_t value) {
    std::uint64_t lo = 0, hi = 0;
    MPI_Allreduce(&value, &lo, 1, MPI_UINT64_T, MPI_MIN, PETSC_COMM_WORLD);
    MPI_Allreduce(&value, &hi, 1, MPI_UINT64_T, MPI_MAX, PETSC_COMM_WORLD);
    return lo == hi;
}

}  // namespace madcones::test
