#include "apps/madcones/distributed_fields.hpp"

#include <petscsys.h>

#include <cstdio>
#include <exception>
#include <optional>
#include <system_error>
#include <string>

#include "control/distributed_layout.hpp"
#include "control/petsc_session.hpp"
#include "io/hdf5_file.hpp"

namespace madcones::app {

DistributedFieldRows::DistributedFieldRows(int first_row, std::vector<problems::ResultField> block)
    : first_row_(first_row), block_(std::move(block)) {}

DistributedFieldRows::~DistributedFieldRows() {
    if (control::PetscSession::rank() == 0 && !word_sent_) release();
}

void DistributedFieldRows::release() {
    if (word_sent_) return;
    word_sent_ = true;
    control::DistributedLayout::broadcast({});
}

void DistributedFieldRows::write_on_every_rank(const std::filesystem::path& h5) {
    // Absolute, so that it names the same file whatever directory each rank was started in.
    // (Made before the word counts as sent: if this throws, the destructor still sends one.)
    std::string word = std::filesystem::absolute(h5).string();
    word_sent_ = true;
    write_rows(control::DistributedLayout::broadcast(std::move(word)));
}

void DistributedFieldRows::serve() {
    word_sent_ = true;
    const std::string h5 = control::DistributedLayout::broadcast({});
    if (!h5.empty()) write_rows(h5);
}

void DistributedFieldRows::write_rows(const std::filesystem::path& h5) const {
    // The writes are collective: a rank that failed alone would leave the others inside
    // HDF5's collective calls, so a failure stops every rank. The file stays open meanwhile
    // (closing it is collective too, and would wait for the others), and the failing rank
    // removes the staged file, which no rank can commit any more.
    std::optional<io::Hdf5File> f;
    try {
        f.emplace(io::Hdf5File::open_parallel(h5, PETSC_COMM_WORLD));
        problems::write_result_field_rows(*f, first_row_, block_);
        f->close();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "madcones: error: %s (on rank %d, writing its rows of the results fields: stopping every rank)\n",
                     e.what(), control::PetscSession::rank());
        std::fflush(stderr);
        std::error_code ignored;
        std::filesystem::remove(h5, ignored);
        MPI_Abort(PETSC_COMM_WORLD, 1);
    }
}

}  // namespace madcones::app
