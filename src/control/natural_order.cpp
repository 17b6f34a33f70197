#include "control/natural_order.hpp"

#include <petscvec.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "control/petsc_session.hpp"

namespace madcones::control {

struct NaturalOrder::Impl {
    Vec owned = nullptr, blocks = nullptr;
    VecScatter scatter = nullptr;
    ~Impl() {
        if (!PetscSession::is_initialized()) return;
        VecScatterDestroy(&scatter);
        VecDestroy(&owned);
        VecDestroy(&blocks);
    }
};

NaturalOrder::NaturalOrder(const DistributedLayout& layout, const std::vector<int>& application)
    : impl_(std::make_unique<Impl>()) {
    PetscSession::ensure_initialized();
    const int owned = layout.owned();
    MADCONES_PETSC_CHECK(VecCreateMPI(PETSC_COMM_WORLD, owned, layout.size(), &impl_->owned));
    MADCONES_PETSC_CHECK(VecCreateMPI(PETSC_COMM_WORLD, PETSC_DECIDE, layout.size(), &impl_->blocks));
    PetscInt low = 0, high = 0;
    MADCONES_PETSC_CHECK(VecGetOwnershipRange(impl_->blocks, &low, &high));
    first_ = static_cast<int>(low);
    count_ = static_cast<int>(high - low);
    // The scatter is PETSc's: it finds which rank holds each application index and moves the
    // values in one exchange (a hand-written MPI_Alltoallv would do the same, less tested).
    std::vector<PetscInt> from(owned), to(application.begin(), application.end());
    std::iota(from.begin(), from.end(), static_cast<PetscInt>(layout.first()));
    IS is_from = nullptr, is_to = nullptr;
    MADCONES_PETSC_CHECK(ISCreateGeneral(PETSC_COMM_SELF, owned, from.data(), PETSC_COPY_VALUES, &is_from));
    MADCONES_PETSC_CHECK(ISCreateGeneral(PETSC_COMM_SELF, owned, to.data(), PETSC_COPY_VALUES, &is_to));
    const PetscErrorCode status = VecScatterCreate(impl_->owned, is_from, impl_->blocks, is_to, &impl_->scatter);
    ISDestroy(&is_from);
    ISDestroy(&is_to);
    MADCONES_PETSC_CHECK(status);
}

NaturalOrder::~NaturalOrder() = default;

Vector NaturalOrder::to_blocks(const Vector& owned_values) const {
    PetscInt owned = 0;
    MADCONES_PETSC_CHECK(VecGetLocalSize(impl_->owned, &owned));
    if (owned_values.size() != owned)
        throw std::logic_error("NaturalOrder::to_blocks: " + std::to_string(owned_values.size()) + " values for " +
                               std::to_string(owned) + " owned entries");
    double* a = nullptr;
    MADCONES_PETSC_CHECK(VecGetArray(impl_->owned, &a));
    std::copy(owned_values.data(), owned_values.data() + owned, a);
    MADCONES_PETSC_CHECK(VecRestoreArray(impl_->owned, &a));
    MADCONES_PETSC_CHECK(VecScatterBegin(impl_->scatter, impl_->owned, impl_->blocks, INSERT_VALUES, SCATTER_FORWARD));
    MADCONES_PETSC_CHECK(VecScatterEnd(impl_->scatter, impl_->owned, impl_->blocks, INSERT_VALUES, SCATTER_FORWARD));
    Vector out(count_);
    const double* b = nullptr;
    MADCONES_PETSC_CHECK(VecGetArrayRead(impl_->blocks, &b));
    std::copy(b, b + count_, out.data());
    MADCONES_PETSC_CHECK(VecRestoreArrayRead(impl_->blocks, &b));
    return out;
}

}  // namespace madcones::control
