#pragma once
// Which process of an `mpirun -n N madcones …` this is, before (and without) MPI: the rank
// the launcher put in the environment (Open MPI's OMPI_COMM_WORLD_RANK; PMI_RANK and
// PMIX_RANK for MPICH/Hydra and other PMIx launchers), 0 outside a launcher. Known before
// the command line is parsed, so that an option error, like everything else a rank prints
// or writes, appears once: every rank computes the same result and rank 0 alone reports it
// (doc/distributed.md). A process started by a program that itself runs on rank k > 0
// inherits the variable and counts as rank k: run such helpers with it unset.
#include <cstdio>
#include <cstdlib>
#include <string>

namespace madcones::app {

inline int launcher_rank() {
    for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
        if (const char* v = std::getenv(name)) {
            try {
                return std::stoi(v);
            } catch (const std::exception&) {
                return 0;
            }
        }
    return 0;
}

// On a rank other than 0: standard output and error go to /dev/null. Returns whether this
// process reports (rank 0).
inline bool report_from_rank_zero_only() {
    if (launcher_rank() == 0) return true;
    // If /dev/null cannot be opened the rank keeps its streams: duplicated lines, not lost ones.
    std::FILE* out = std::freopen("/dev/null", "w", stdout);
    std::FILE* err = std::freopen("/dev/null", "w", stderr);
    (void)out;
    (void)err;
    return false;
}

}  // namespace madcones::app
