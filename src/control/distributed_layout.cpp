#include "control/distributed_layout.hpp"

#include <petscvec.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "control/petsc_session.hpp"

namespace madcones::control {

int DistributedLayout::owner(int global) const {
    return static_cast<int>(std::upper_bound(offsets.begin(), offsets.end(), global) - offsets.begin()) - 1;
}

DistributedLayout DistributedLayout::from_owned(int owned) {
    PetscSession::ensure_initialized();
    DistributedLayout l;
    int ranks = 1;
    MPI_Comm_rank(PETSC_COMM_WORLD, &l.rank);
    MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
    std::vector<int> counts(ranks);
    MPI_Allgather(&owned, 1, MPI_INT, counts.data(), 1, MPI_INT, PETSC_COMM_WORLD);
    l.offsets.assign(ranks + 1, 0);
    for (int r = 0; r < ranks; ++r) l.offsets[r + 1] = l.offsets[r] + counts[r];
    return l;
}

double DistributedLayout::sum(double local) const {
    MPI_Allreduce(MPI_IN_PLACE, &local, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
    return local;
}
double DistributedLayout::max(double local) const {
    MPI_Allreduce(MPI_IN_PLACE, &local, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
    return local;
}
int DistributedLayout::sum(int local) const {
    MPI_Allreduce(MPI_IN_PLACE, &local, 1, MPI_INT, MPI_SUM, PETSC_COMM_WORLD);
    return local;
}
void DistributedLayout::sum_in_place(Eigen::MatrixXd& M) const {
    if (M.size()) MPI_Allreduce(MPI_IN_PLACE, M.data(), static_cast<int>(M.size()), MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
}

std::pair<double, int> DistributedLayout::max_location(double value, int global) const {
    // MPI_MAXLOC keeps the lower index among equal values; a rank without a candidate
    // passes −∞ with an index above every real one.
    struct {
        double v;
        int i;
    } in{global < 0 ? -std::numeric_limits<double>::infinity() : value, global < 0 ? std::numeric_limits<int>::max() : global},
        out{};
    MPI_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MAXLOC, PETSC_COMM_WORLD);
    if (out.i == std::numeric_limits<int>::max()) return {-std::numeric_limits<double>::infinity(), -1};
    return {out.v, out.i};
}

Vector DistributedLayout::values_at(const std::vector<int>& globals, const Vector& owned_values) const {
    Eigen::MatrixXd v = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(globals.size()), 1);
    for (size_t k = 0; k < globals.size(); ++k)
        if (owns(globals[k])) v(static_cast<Eigen::Index>(k), 0) = owned_values[globals[k] - first()];
    sum_in_place(v);
    return v.col(0);
}

namespace {
template <class T>
std::vector<T> all_gather_of(const std::vector<T>& mine, MPI_Datatype type) {
    int ranks = 1;
    MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
    const int count = static_cast<int>(mine.size());
    std::vector<int> counts(ranks), displs(ranks, 0);
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, PETSC_COMM_WORLD);
    for (int r = 1; r < ranks; ++r) displs[r] = displs[r - 1] + counts[r - 1];
    std::vector<T> all(static_cast<size_t>(displs.back() + counts.back()));
    MPI_Allgatherv(mine.data(), count, type, all.data(), counts.data(), displs.data(), type, PETSC_COMM_WORLD);
    return all;
}
}  // namespace

std::vector<int> DistributedLayout::all_gather(const std::vector<int>& mine) { return all_gather_of(mine, MPI_INT); }
std::vector<double> DistributedLayout::all_gather(const std::vector<double>& mine) { return all_gather_of(mine, MPI_DOUBLE); }

std::string DistributedLayout::broadcast(std::string value) {
    int length = static_cast<int>(value.size());
    MPI_Bcast(&length, 1, MPI_INT, 0, PETSC_COMM_WORLD);
    value.resize(static_cast<size_t>(length));
    MPI_Bcast(value.data(), length, MPI_CHAR, 0, PETSC_COMM_WORLD);
    return value;
}

struct GhostValues::Impl {
    Vec vector = nullptr;
    ~Impl() {
        if (PetscSession::is_initialized()) VecDestroy(&vector);
    }
};

GhostValues::GhostValues(const DistributedLayout& layout, const Eigen::SparseMatrix<double, Eigen::RowMajor>& rows)
    : impl_(std::make_unique<Impl>()), layout_(layout) {
    for (int k = 0; k < rows.nonZeros(); ++k) {
        const int c = rows.innerIndexPtr()[k];
        if (!layout.owns(c)) ghosts_.push_back(c);
    }
    std::sort(ghosts_.begin(), ghosts_.end());
    ghosts_.erase(std::unique(ghosts_.begin(), ghosts_.end()), ghosts_.end());
    const std::vector<PetscInt> ghosts(ghosts_.begin(), ghosts_.end());
    MADCONES_PETSC_CHECK(VecCreateGhost(PETSC_COMM_WORLD, layout.owned(), layout.size(), static_cast<PetscInt>(ghosts.size()),
                                        ghosts.data(), &impl_->vector));
    local_rows_ = Eigen::SparseMatrix<double, Eigen::RowMajor>(rows.rows(), layout.owned() + static_cast<int>(ghosts_.size()));
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(rows.nonZeros());
    for (int i = 0; i < rows.outerSize(); ++i)
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rows, i); it; ++it)
            entries.emplace_back(i, local_index(static_cast<int>(it.col())), it.value());
    local_rows_.setFromTriplets(entries.begin(), entries.end());
}

GhostValues::~GhostValues() = default;

Vector GhostValues::with_ghosts(const Vector& owned_values) const {
    const int owned = layout_.owned(), total = owned + static_cast<int>(ghosts_.size());
    Vec local = nullptr;
    MADCONES_PETSC_CHECK(VecGhostGetLocalForm(impl_->vector, &local));
    double* a = nullptr;
    MADCONES_PETSC_CHECK(VecGetArray(local, &a));
    std::copy(owned_values.data(), owned_values.data() + owned, a);
    MADCONES_PETSC_CHECK(VecRestoreArray(local, &a));
    MADCONES_PETSC_CHECK(VecGhostUpdateBegin(impl_->vector, INSERT_VALUES, SCATTER_FORWARD));
    MADCONES_PETSC_CHECK(VecGhostUpdateEnd(impl_->vector, INSERT_VALUES, SCATTER_FORWARD));
    Vector out(total);
    const double* b = nullptr;
    MADCONES_PETSC_CHECK(VecGetArrayRead(local, &b));
    std::copy(b, b + total, out.data());
    MADCONES_PETSC_CHECK(VecRestoreArrayRead(local, &b));
    MADCONES_PETSC_CHECK(VecGhostRestoreLocalForm(impl_->vector, &local));
    return out;
}

int GhostValues::local_index(int global) const {
    if (layout_.owns(global)) return global - layout_.first();
    const auto it = std::lower_bound(ghosts_.begin(), ghosts_.end(), global);
    return layout_.owned() + static_cast<int>(it - ghosts_.begin());
}

}  // namespace madcones::control
