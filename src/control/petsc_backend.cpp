#include "control/petsc_backend.hpp"

#include <petscksp.h>

#include <algorithm>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "control/petsc_ksp_defaults.hpp"
#include "control/petsc_session.hpp"

namespace madcones::control {

static_assert(std::is_same_v<PetscScalar, double>, "the PETSc backend needs a real double-precision PETSc");
static_assert(std::is_same_v<PetscInt, int>, "the PETSc backend assumes 32-bit PetscInt (Eigen's index type)");

struct PetscBackend::Impl {
    Mat matrix = nullptr;
    Vec rhs = nullptr, solution = nullptr, gathered = nullptr;
    VecScatter to_all = nullptr;
    KSP ksp = nullptr;
    PetscInt n = 0, row_begin = 0, row_end = 0;
    int ranks = 1;
    // Owned rows in CSR form with global column indices; value_source[k] is the position in
    // the Eigen (column-major) value array the k-th entry is copied from. Entry (i, j) takes
    // the stored value of (max(i,j), min(i,j)): the lower triangle, i.e. exactly the numbers
    // CHOLMOD factors, so the PETSc matrix is symmetric bit for bit.
    std::vector<PetscInt> row_start, columns;
    std::vector<int> value_source;
    std::vector<PetscScalar> values;
    bool assembled_once = false;
    int last_iterations = 0;
    long total_iterations = 0;
    int solves = 0;

    ~Impl() { destroy(); }

    // Releases the PETSc objects. After PetscFinalize they are gone with PETSc itself.
    void destroy() noexcept {
        if (PetscSession::is_initialized()) {
            KSPDestroy(&ksp);
            VecScatterDestroy(&to_all);
            VecDestroy(&gathered);
            VecDestroy(&solution);
            VecDestroy(&rhs);
            MatDestroy(&matrix);
        }
        ksp = nullptr;
        to_all = nullptr;
        gathered = solution = rhs = nullptr;
        matrix = nullptr;
    }
};

namespace {

// Position of entry (row, col) in a compressed column-major matrix, or -1.
int find_entry(const SparseMatrix& m, int row, int col) {
    const int* begin = m.innerIndexPtr() + m.outerIndexPtr()[col];
    const int* end = m.innerIndexPtr() + m.outerIndexPtr()[col + 1];
    const int* it = std::lower_bound(begin, end, row);
    return (it != end && *it == row) ? static_cast<int>(it - m.innerIndexPtr()) : -1;
}

}  // namespace

PetscBackend::PetscBackend(std::string options_prefix) : prefix_(std::move(options_prefix)) {}

PetscBackend::~PetscBackend() = default;

void PetscBackend::setup(const ControlProblem& problem) {
    PetscSession::ensure_initialized();
    impl_.reset();
    reduced_ = std::make_unique<ReducedSystem>(problem);
    const SparseMatrix& pattern = reduced_->pattern();
    if (!pattern.isCompressed()) throw std::logic_error("petsc backend: the reduced pattern must be compressed");

    auto impl = std::make_unique<Impl>();
    Impl& s = *impl;
    const MPI_Comm comm = PETSC_COMM_WORLD;
    s.n = static_cast<PetscInt>(pattern.rows());
    s.ranks = PetscSession::size();

    // Row distribution: PETSC_DECIDE local sizes, resolved here so preallocation can use them.
    PetscLayout layout = nullptr;
    MADCONES_PETSC_CHECK(PetscLayoutCreate(comm, &layout));
    MADCONES_PETSC_CHECK(PetscLayoutSetLocalSize(layout, PETSC_DECIDE));
    MADCONES_PETSC_CHECK(PetscLayoutSetSize(layout, s.n));
    MADCONES_PETSC_CHECK(PetscLayoutSetBlockSize(layout, 1));
    MADCONES_PETSC_CHECK(PetscLayoutSetUp(layout));
    MADCONES_PETSC_CHECK(PetscLayoutGetRange(layout, &s.row_begin, &s.row_end));
    MADCONES_PETSC_CHECK(PetscLayoutDestroy(&layout));
    const PetscInt local = s.row_end - s.row_begin;

    // CSR of the owned rows. K's pattern is symmetric, so row i's columns are column i's rows
    // (already sorted in Eigen's compressed storage).
    s.row_start.assign(1, 0);
    std::vector<PetscInt> diag_nnz(local), off_nnz(local), diag_upper(local), off_upper(local);
    for (PetscInt i = s.row_begin; i < s.row_end; ++i) {
        const PetscInt li = i - s.row_begin;
        for (int p = pattern.outerIndexPtr()[i]; p < pattern.outerIndexPtr()[i + 1]; ++p) {
            const int j = pattern.innerIndexPtr()[p];
            int source = p;  // (j, i) with j ≥ i: the lower-triangle entry itself
            if (j < i) {
                source = find_entry(pattern, i, j);  // (i, j) lives in column j
                if (source < 0) source = p;          // structurally unsymmetric: keep own value
            }
            s.columns.push_back(j);
            s.value_source.push_back(source);
            const bool in_diagonal_block = j >= s.row_begin && j < s.row_end;
            (in_diagonal_block ? diag_nnz : off_nnz)[li]++;
            if (j >= i) (in_diagonal_block ? diag_upper : off_upper)[li]++;
        }
        s.row_start.push_back(static_cast<PetscInt>(s.columns.size()));
    }
    s.values.resize(s.columns.size());

    MADCONES_PETSC_CHECK(MatCreate(comm, &s.matrix));
    MADCONES_PETSC_CHECK(MatSetSizes(s.matrix, local, local, s.n, s.n));
    MADCONES_PETSC_CHECK(MatSetOptionsPrefix(s.matrix, prefix_.c_str()));
    MADCONES_PETSC_CHECK(MatSetType(s.matrix, MATAIJ));  // MPIAIJ on several ranks, SeqAIJ on one
    MADCONES_PETSC_CHECK(MatSetFromOptions(s.matrix));    // -madcones_mat_type may override
    MADCONES_PETSC_CHECK(
        MatXAIJSetPreallocation(s.matrix, 1, diag_nnz.data(), off_nnz.data(), diag_upper.data(), off_upper.data()));
    MADCONES_PETSC_CHECK(MatSetOption(s.matrix, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
    MADCONES_PETSC_CHECK(MatSetOption(s.matrix, MAT_NO_OFF_PROC_ENTRIES, PETSC_TRUE));  // owned rows only
    PetscBool symmetric_storage = PETSC_FALSE;  // -madcones_mat_type sbaij: upper triangle only
    MADCONES_PETSC_CHECK(PetscObjectTypeCompareAny(reinterpret_cast<PetscObject>(s.matrix), &symmetric_storage,
                                                   MATSEQSBAIJ, MATMPISBAIJ, ""));
    if (symmetric_storage) MADCONES_PETSC_CHECK(MatSetOption(s.matrix, MAT_IGNORE_LOWER_TRIANGULAR, PETSC_TRUE));
    MADCONES_PETSC_CHECK(MatSetOption(s.matrix, MAT_SYMMETRIC, PETSC_TRUE));
    MADCONES_PETSC_CHECK(MatSetOption(s.matrix, MAT_SYMMETRY_ETERNAL, PETSC_TRUE));
    MADCONES_PETSC_CHECK(MatSetOption(s.matrix, MAT_SPD, PETSC_TRUE));
    MADCONES_PETSC_CHECK(MatSetOption(s.matrix, MAT_SPD_ETERNAL, PETSC_TRUE));

    MADCONES_PETSC_CHECK(MatCreateVecs(s.matrix, &s.solution, &s.rhs));
    MADCONES_PETSC_CHECK(VecScatterCreateToAll(s.solution, &s.to_all, &s.gathered));

    // Defaults first, then the options database: a direct Cholesky by MUMPS, which handles
    // both SeqAIJ and MPIAIJ; tight tolerances in case an iterative method is chosen.
    MADCONES_PETSC_CHECK(KSPCreate(comm, &s.ksp));
    configure_ksp_from_options(s.ksp, prefix_, true);
    impl_ = std::move(impl);
}

NewtonStep PetscBackend::solve(const NewtonSystem& system) {
    if (!impl_) throw std::logic_error("petsc backend: solve() before setup()");
    Impl& s = *impl_;
    const ReducedSystem::Reduced reduced = reduced_->reduce(system);
    const double* source = reduced.matrix.valuePtr();
    for (std::size_t k = 0; k < s.values.size(); ++k) s.values[k] = source[s.value_source[k]];

    // Values only, on the preallocated pattern: the nonzero state does not change, so the PC
    // sees SAME_NONZERO_PATTERN and keeps its symbolic factorisation.
    for (PetscInt i = s.row_begin; i < s.row_end; ++i) {
        const PetscInt li = i - s.row_begin;
        const PetscInt count = s.row_start[li + 1] - s.row_start[li];
        MADCONES_PETSC_CHECK(MatSetValues(s.matrix, 1, &i, count, s.columns.data() + s.row_start[li],
                                          s.values.data() + s.row_start[li], INSERT_VALUES));
    }
    MADCONES_PETSC_CHECK(MatAssemblyBegin(s.matrix, MAT_FINAL_ASSEMBLY));
    MADCONES_PETSC_CHECK(MatAssemblyEnd(s.matrix, MAT_FINAL_ASSEMBLY));
    if (!s.assembled_once) {
        MADCONES_PETSC_CHECK(MatSetOption(s.matrix, MAT_NEW_NONZERO_LOCATION_ERR, PETSC_TRUE));
        s.assembled_once = true;
    }

    PetscScalar* b = nullptr;
    MADCONES_PETSC_CHECK(VecGetArrayWrite(s.rhs, &b));
    std::copy(reduced.rhs.data() + s.row_begin, reduced.rhs.data() + s.row_end, b);
    MADCONES_PETSC_CHECK(VecRestoreArrayWrite(s.rhs, &b));

    MADCONES_PETSC_CHECK(KSPSetOperators(s.ksp, s.matrix, s.matrix));
    MADCONES_PETSC_CHECK(KSPSolve(s.ksp, s.rhs, s.solution));
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    MADCONES_PETSC_CHECK(KSPGetConvergedReason(s.ksp, &reason));
    PetscInt iterations = 0;
    MADCONES_PETSC_CHECK(KSPGetIterationNumber(s.ksp, &iterations));
    if (reason < 0) {  // the same on every rank (KSP decides from global quantities)
        const char* text = nullptr;
        MADCONES_PETSC_CHECK(KSPGetConvergedReasonString(s.ksp, &text));
        std::string what = std::string("petsc backend: the KSP solve of the reduced Newton system failed (") +
                           (text ? text : "?") + " after " + std::to_string(iterations) + " iterations";
        PC pc = nullptr;
        MADCONES_PETSC_CHECK(KSPGetPC(s.ksp, &pc));
        PCFailedReason pc_reason = PC_NOERROR;
        MADCONES_PETSC_CHECK(PCGetFailedReason(pc, &pc_reason));
        if (pc_reason != PC_NOERROR) what += std::string("; preconditioner: ") + PCFailedReasons[pc_reason];
        what += "; " + solver_description() + ")";
        throw std::runtime_error(what);
    }
    s.last_iterations = static_cast<int>(iterations);
    s.total_iterations += iterations;
    ++s.solves;

    // Every rank needs the whole δφ: the engine is replicated.
    MADCONES_PETSC_CHECK(VecScatterBegin(s.to_all, s.solution, s.gathered, INSERT_VALUES, SCATTER_FORWARD));
    MADCONES_PETSC_CHECK(VecScatterEnd(s.to_all, s.solution, s.gathered, INSERT_VALUES, SCATTER_FORWARD));
    Vector dphi(s.n);
    const PetscScalar* x = nullptr;
    MADCONES_PETSC_CHECK(VecGetArrayRead(s.gathered, &x));
    std::copy(x, x + s.n, dphi.data());
    MADCONES_PETSC_CHECK(VecRestoreArrayRead(s.gathered, &x));
    return reduced_->recover(system, dphi);
}

std::string PetscBackend::solver_description() const {
    if (!impl_) return "petsc (not set up)";
    KSPType ksp_type = nullptr;
    MADCONES_PETSC_CHECK(KSPGetType(impl_->ksp, &ksp_type));
    PC pc = nullptr;
    MADCONES_PETSC_CHECK(KSPGetPC(impl_->ksp, &pc));
    PCType pc_type = nullptr;
    MADCONES_PETSC_CHECK(PCGetType(pc, &pc_type));
    MatType mat_type = nullptr;
    MADCONES_PETSC_CHECK(MatGetType(impl_->matrix, &mat_type));
    std::string d = std::string("ksp ") + (ksp_type ? ksp_type : "?") + ", pc " + (pc_type ? pc_type : "?");
    if (is_factor_pc(pc)) {
        MatSolverType solver = nullptr;
        MADCONES_PETSC_CHECK(PCFactorGetMatSolverType(pc, &solver));
        d += std::string(" (") + (solver ? solver : "petsc") + ")";
    }
    d += std::string(", mat ") + (mat_type ? mat_type : "?") + ", " + std::to_string(impl_->ranks) +
         (impl_->ranks == 1 ? " rank" : " ranks");
    return d;
}

int PetscBackend::ranks() const { return impl_ ? impl_->ranks : 0; }
int PetscBackend::first_owned_row() const { return impl_ ? impl_->row_begin : 0; }
int PetscBackend::end_owned_row() const { return impl_ ? impl_->row_end : 0; }
int PetscBackend::last_iterations() const { return impl_ ? impl_->last_iterations : 0; }
long PetscBackend::total_iterations() const { return impl_ ? impl_->total_iterations : 0; }
int PetscBackend::solves() const { return impl_ ? impl_->solves : 0; }

LinearSolverBackend::SolveCounts PetscBackend::solve_counts() const {
    if (!impl_) return {0, 0};
    PC pc = nullptr;
    MADCONES_PETSC_CHECK(KSPGetPC(impl_->ksp, &pc));
    if (is_factor_pc(pc)) return {impl_->solves, impl_->solves};
    return {0, -1};
}

}  // namespace madcones::control
