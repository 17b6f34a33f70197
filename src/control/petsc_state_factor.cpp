#include "control/petsc_state_factor.hpp"

#include <petscksp.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "control/petsc_ksp_defaults.hpp"
#include "control/petsc_session.hpp"

namespace madcones::control {

namespace {
constexpr const char* kOptionsPrefix = "madcones_state_";

// Destroys a PETSc Mat or Vec when leaving scope, also when a PETSc call throws.
struct MatGuard {
    Mat m = nullptr;
    ~MatGuard() {
        if (PetscSession::is_initialized()) MatDestroy(&m);
    }
};
struct VecGuard {
    Vec v = nullptr;
    ~VecGuard() {
        if (PetscSession::is_initialized()) VecDestroy(&v);
    }
};
}  // namespace

static_assert(std::is_same_v<PetscScalar, double> && std::is_same_v<PetscInt, int>,
              "the PETSc state factorisation needs real double PETSc with 32-bit PetscInt");

struct PetscStateFactor::Impl {
    Mat matrix = nullptr;
    KSP ksp = nullptr;
    Mat factor = nullptr;  // the PC's factor when the KSP is preonly + a factorisation (not owned)
    PetscInt n = 0, row_begin = 0, row_end = 0;
    std::vector<int> counts, offsets;  // owned rows per rank, and where they start

    ~Impl() {
        if (PetscSession::is_initialized()) {
            KSPDestroy(&ksp);
            MatDestroy(&matrix);
        }
    }

    // Every rank's rows of the local column-major block `local` (rows × k) into all of X.
    Eigen::MatrixXd gather(const double* local, PetscInt lda, int k) const {
        const int mine = row_end - row_begin;
        std::vector<double> packed(static_cast<size_t>(mine) * k);
        for (int c = 0; c < k; ++c)
            for (int i = 0; i < mine; ++i) packed[static_cast<size_t>(c) * mine + i] = local[static_cast<size_t>(c) * lda + i];
        const int ranks = static_cast<int>(counts.size());
        std::vector<int> recv_counts(ranks), displs(ranks);
        for (int r = 0; r < ranks; ++r) recv_counts[r] = counts[r] * k, displs[r] = offsets[r] * k;
        std::vector<double> all(static_cast<size_t>(n) * k);
        MPI_Allgatherv(packed.data(), mine * k, MPI_DOUBLE, all.data(), recv_counts.data(), displs.data(), MPI_DOUBLE,
                       PETSC_COMM_WORLD);
        Eigen::MatrixXd X(n, k);
        for (int r = 0; r < ranks; ++r)
            for (int c = 0; c < k; ++c)
                for (int i = 0; i < counts[r]; ++i) X(offsets[r] + i, c) = all[static_cast<size_t>(displs[r]) + c * counts[r] + i];
        return X;
    }
};

namespace {
// The rows PETSc's default layout (PETSC_DECIDE) gives this rank, of a replicated matrix.
Eigen::SparseMatrix<double, Eigen::RowMajor> default_owned_rows(const SparseMatrix& A) {
    PetscSession::ensure_initialized();
    PetscInt n = static_cast<PetscInt>(A.rows()), local = PETSC_DECIDE;
    MADCONES_PETSC_CHECK(PetscSplitOwnership(PETSC_COMM_WORLD, &local, &n));
    PetscInt end = 0;
    MPI_Scan(&local, &end, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD);
    const Eigen::SparseMatrix<double, Eigen::RowMajor> rows = A;
    return rows.middleRows(end - local, local);
}
}  // namespace

PetscStateFactor::PetscStateFactor(const SparseMatrix& A, bool symmetric) : PetscStateFactor(default_owned_rows(A), symmetric) {}

PetscStateFactor::PetscStateFactor(const Eigen::SparseMatrix<double, Eigen::RowMajor>& rows, bool symmetric, int ground)
    : impl_(std::make_unique<Impl>()) {
    PetscSession::ensure_initialized();
    Impl& s = *impl_;
    const MPI_Comm comm = PETSC_COMM_WORLD;
    s.n = static_cast<PetscInt>(rows.cols());
    const int mine = static_cast<int>(rows.rows());
    MADCONES_PETSC_CHECK(MatCreate(comm, &s.matrix));
    MADCONES_PETSC_CHECK(MatSetSizes(s.matrix, mine, mine, s.n, s.n));
    MADCONES_PETSC_CHECK(MatSetType(s.matrix, MATAIJ));
    MADCONES_PETSC_CHECK(MatSetUp(s.matrix));
    MADCONES_PETSC_CHECK(MatGetOwnershipRange(s.matrix, &s.row_begin, &s.row_end));
    int ranks = 1;
    MPI_Comm_size(comm, &ranks);
    s.counts.resize(ranks);
    s.offsets.resize(ranks);
    MPI_Allgather(&mine, 1, MPI_INT, s.counts.data(), 1, MPI_INT, comm);
    for (int r = 1; r < ranks; ++r) s.offsets[r] = s.offsets[r - 1] + s.counts[r - 1];

    // Owned rows with exact preallocation (entries in the owned column block, and outside).
    std::vector<PetscInt> diag(mine, 0), off(mine, 0);
    for (int i = 0; i < mine; ++i)
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rows, i); it; ++it)
            ++((it.col() >= s.row_begin && it.col() < s.row_end) ? diag : off)[i];
    MADCONES_PETSC_CHECK(MatXAIJSetPreallocation(s.matrix, 1, diag.data(), off.data(), nullptr, nullptr));
    MADCONES_PETSC_CHECK(MatSetOption(s.matrix, MAT_NO_OFF_PROC_ENTRIES, PETSC_TRUE));
    std::vector<double> grounded_row;  // a row with the ground's column (or the ground's own row), as inserted
    for (int i = 0; i < mine; ++i) {
        const PetscInt row = s.row_begin + i;
        const int begin = rows.outerIndexPtr()[i], count = rows.outerIndexPtr()[i + 1] - begin;
        const int* columns = rows.innerIndexPtr() + begin;
        const double* values = rows.valuePtr() + begin;
        if (ground >= 0 && (row == ground || std::find(columns, columns + count, ground) != columns + count)) {
            grounded_row.assign(values, values + count);
            for (int e = 0; e < count; ++e)
                if (row == ground || columns[e] == ground) grounded_row[e] = columns[e] == row ? 1.0 : 0.0;
            values = grounded_row.data();
        }
        MADCONES_PETSC_CHECK(MatSetValues(s.matrix, 1, &row, count, columns, values, INSERT_VALUES));
    }
    MADCONES_PETSC_CHECK(MatAssemblyBegin(s.matrix, MAT_FINAL_ASSEMBLY));
    MADCONES_PETSC_CHECK(MatAssemblyEnd(s.matrix, MAT_FINAL_ASSEMBLY));

    symmetric_ = symmetric;
    if (symmetric) {
        MADCONES_PETSC_CHECK(MatSetOption(s.matrix, MAT_SYMMETRIC, PETSC_TRUE));
        MADCONES_PETSC_CHECK(MatSetOption(s.matrix, MAT_SPD, PETSC_TRUE));
    }
    // MUMPS's Cholesky (LU) by default; -madcones_state_ksp_type cg -madcones_state_pc_type
    // gamg and any other choice from the options database instead (petsc_ksp_defaults.hpp).
    MADCONES_PETSC_CHECK(KSPCreate(comm, &s.ksp));
    MADCONES_PETSC_CHECK(KSPSetOperators(s.ksp, s.matrix, s.matrix));
    configure_ksp_from_options(s.ksp, kOptionsPrefix, symmetric);
    MADCONES_PETSC_CHECK(KSPSetUp(s.ksp));
    PC pc = nullptr;
    MADCONES_PETSC_CHECK(KSPGetPC(s.ksp, &pc));
    KSPType ksp_type = nullptr;
    MADCONES_PETSC_CHECK(KSPGetType(s.ksp, &ksp_type));
    const char* pc_type = nullptr;
    MADCONES_PETSC_CHECK(PCGetType(pc, &pc_type));
    PetscBool preonly = PETSC_FALSE, lu = PETSC_FALSE;
    MADCONES_PETSC_CHECK(PetscStrcmp(ksp_type, KSPPREONLY, &preonly));
    MADCONES_PETSC_CHECK(PetscStrcmp(pc_type, PCLU, &lu));
    const bool factorisation = is_factor_pc(pc);
    if (preonly && !factorisation)
        throw std::runtime_error(std::string("-") + kOptionsPrefix + "ksp_type preonly needs a factorisation as its preconditioner (" +
                                 pc_type + " would give approximate solves): choose -" + kOptionsPrefix +
                                 "pc_type cholesky or lu, or an iterative -" + kOptionsPrefix + "ksp_type such as cg");
    description_ = std::string(ksp_type) + " + " + pc_type;
    // PETSc reports a failed set-up per rank; every rank must take the same branch (a rank
    // that threw alone would leave the others waiting in the next collective call).
    PCFailedReason local_failed = PC_NOERROR;
    MADCONES_PETSC_CHECK(PCGetFailedReason(pc, &local_failed));
    int failed = static_cast<int>(local_failed);
    MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, comm);
    if (failed != PC_NOERROR)
        throw PetscStateFactorFailure(std::string("PETSc could not set up the state operator's solver (") + description_ +
                                      "; preconditioner: " + PCFailedReasons[failed] + ")");
    if (preonly && factorisation) {
        MADCONES_PETSC_CHECK(PCFactorGetMatrix(pc, &s.factor));
        MatSolverType solver = nullptr;
        MADCONES_PETSC_CHECK(PCFactorGetMatSolverType(pc, &solver));
        description_ = std::string(solver) + (lu ? " LU" : " Cholesky");
        PetscBool mumps = PETSC_FALSE;
        MADCONES_PETSC_CHECK(PetscStrcmp(solver, MATSOLVERMUMPS, &mumps));
        if (mumps) {
            description_ = lu ? "MUMPS LU" : "MUMPS Cholesky";
            PetscInt entries = 0;
            MADCONES_PETSC_CHECK(MatMumpsGetInfog(s.factor, 29, &entries));
            // MUMPS gives INFOG(29) in millions, negated, once it exceeds what an int holds.
            factor_nonzeros_ = entries >= 0 ? static_cast<double>(entries) : -1e6 * static_cast<double>(entries);
        }
    }
}

PetscStateFactor::~PetscStateFactor() = default;

bool PetscStateFactor::is_factorization() const { return impl_->factor != nullptr; }

void PetscStateFactor::check_converged() const {
    KSPConvergedReason local_reason = KSP_CONVERGED_ITERATING;
    MADCONES_PETSC_CHECK(KSPGetConvergedReason(impl_->ksp, &local_reason));
    PetscInt iterations = 0;
    MADCONES_PETSC_CHECK(KSPGetIterationNumber(impl_->ksp, &iterations));
    // Krylov methods decide from global quantities, but preonly takes its reason from the
    // rank's own preconditioner: reduce, so that every rank throws or none does.
    int reason = static_cast<int>(local_reason);
    MPI_Allreduce(MPI_IN_PLACE, &reason, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
    if (reason >= 0) return;
    throw PetscStateFactorFailure(std::string("the state operator's solve (") + description_ + ") did not converge: " +
                                  KSPConvergedReasons[reason] + " after " + std::to_string(iterations) + " iterations");
}

Eigen::MatrixXd PetscStateFactor::solve(const Eigen::MatrixXd& R, bool transposed) const {
    const Impl& s = *impl_;
    const int k = static_cast<int>(R.cols());
    if (k == 0) return Eigen::MatrixXd(s.n, 0);
    const Eigen::MatrixXd X = solve_owned(R.middleRows(s.row_begin, s.row_end - s.row_begin), transposed);
    return s.gather(X.data(), X.rows(), k);
}

Eigen::MatrixXd PetscStateFactor::solve_owned(const Eigen::MatrixXd& R, bool transposed) const {
    const Impl& s = *impl_;
    const int k = static_cast<int>(R.cols());
    const int mine = s.row_end - s.row_begin;
    // Every rank must take the same branch: a block of the wrong rows (a caller's error) is
    // refused by all, and an empty block skipped by all (MUMPS refuses one).
    int shape[2] = {k, R.rows() != mine ? 1 : 0};
    MPI_Allreduce(MPI_IN_PLACE, shape, 2, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
    if (shape[1]) throw std::invalid_argument("PetscStateFactor::solve_owned: a rank's block does not have its rows");
    if (shape[0] == 0) return Eigen::MatrixXd(mine, 0);
    const MPI_Comm comm = PETSC_COMM_WORLD;
    Eigen::MatrixXd out(mine, k);
    if (s.factor && (symmetric_ || !transposed)) {
        // A factorisation: one MatMatSolve for the block (Aᵀ = A when symmetric).
        MatGuard B, X;
        MADCONES_PETSC_CHECK(MatCreateDense(comm, mine, PETSC_DECIDE, s.n, k, nullptr, &B.m));
        double* b = nullptr;
        PetscInt lda = 0;
        MADCONES_PETSC_CHECK(MatDenseGetArrayWrite(B.m, &b));
        MADCONES_PETSC_CHECK(MatDenseGetLDA(B.m, &lda));
        for (int c = 0; c < k; ++c)
            for (int i = 0; i < mine; ++i) b[static_cast<size_t>(c) * lda + i] = R(i, c);
        MADCONES_PETSC_CHECK(MatDenseRestoreArrayWrite(B.m, &b));
        MADCONES_PETSC_CHECK(MatDuplicate(B.m, MAT_DO_NOT_COPY_VALUES, &X.m));
        MADCONES_PETSC_CHECK(MatMatSolve(s.factor, B.m, X.m));
        const double* x = nullptr;
        MADCONES_PETSC_CHECK(MatDenseGetArrayRead(X.m, &x));
        MADCONES_PETSC_CHECK(MatDenseGetLDA(X.m, &lda));
        for (int c = 0; c < k; ++c)
            for (int i = 0; i < mine; ++i) out(i, c) = x[static_cast<size_t>(c) * lda + i];
        MADCONES_PETSC_CHECK(MatDenseRestoreArrayRead(X.m, &x));
        return out;
    }
    // Column by column: an iterative KSP (each solve checked for convergence), or an LU's
    // transposed solves.
    VecGuard b, x;
    MADCONES_PETSC_CHECK(MatCreateVecs(s.matrix, &x.v, &b.v));
    for (int c = 0; c < k; ++c) {
        double* bb = nullptr;
        MADCONES_PETSC_CHECK(VecGetArrayWrite(b.v, &bb));
        for (int i = 0; i < mine; ++i) bb[i] = R(i, c);
        MADCONES_PETSC_CHECK(VecRestoreArrayWrite(b.v, &bb));
        if (transposed && !symmetric_)
            MADCONES_PETSC_CHECK(KSPSolveTranspose(s.ksp, b.v, x.v));
        else
            MADCONES_PETSC_CHECK(KSPSolve(s.ksp, b.v, x.v));
        check_converged();
        const double* xx = nullptr;
        MADCONES_PETSC_CHECK(VecGetArrayRead(x.v, &xx));
        for (int i = 0; i < mine; ++i) out(i, c) = xx[i];
        MADCONES_PETSC_CHECK(VecRestoreArrayRead(x.v, &xx));
    }
    return out;
}

}  // namespace madcones::control
