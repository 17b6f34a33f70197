#include "control/lowrank_backend.hpp"
#include "control/cholmod_quiet.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace madcones::control {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Exact equality of the operators behind a factor (LowRankBackend::setup reuses it then).
bool same_matrix(const SparseMatrix& a, const SparseMatrix& b) {
    if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros()) return false;
    if (!a.isCompressed() || !b.isCompressed()) return false;
    const auto n = a.nonZeros();
    return std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1, b.outerIndexPtr()) &&
           std::equal(a.innerIndexPtr(), a.innerIndexPtr() + n, b.innerIndexPtr()) &&
           std::equal(a.valuePtr(), a.valuePtr() + n, b.valuePtr());
}
bool same_vector(const Vector& a, const Vector& b) {
    return a.size() == b.size() && std::equal(a.data(), a.data() + a.size(), b.data());
}
}  // namespace

bool LowRankBackend::same_operators(const ControlProblem& problem) const {
    if (!problem_ || !has_factor_) return false;
    const Vector no_kernel;
    return same_matrix(problem.A, factored_A_) && same_vector(problem.W, factored_W_) &&
           same_vector(problem.kernel ? *problem.kernel : no_kernel, z_);
}

void LowRankBackend::setup(const ControlProblem& problem) {
    // Everything this backend caches (A's factor, the columns G e_i, K's analysis) depends only
    // on A, W and the kernel. A second solve with the same operators — the re-optimisation on
    // the merged support, every candidate of a cone budget's λ path — keeps all of it: no
    // refactorisation, and the columns of the support are already there.
    const bool reuse = same_operators(problem);
    problem_ = &problem;
    reduced_ = std::make_unique<ReducedSystem>(problem);  // refuses B ≠ I and zero weights
    bordered_steps_ = factorized_steps_ = columns_computed_ = refinement_rounds_ = 0;
    column_total_seconds_ = factor_total_seconds_ = 0;
    reused_setup_ = reuse;
    a_factorizations_since_setup_ = 0;
    a_rhs_solves_at_setup_ = reuse && a_operator_ ? a_operator_->rhs_solves() : 0;
    if (reuse) return;

    const SparseMatrix& A = problem.A;
    if ((A - SparseMatrix(A.transpose())).cwiseAbs().sum() > 1e-12 * A.cwiseAbs().sum())
        throw std::invalid_argument("lowrank backend: the state operator A must be symmetric (K⁻¹ = A⁻¹ W A⁻¹)");
    has_factor_ = false;
    z_.resize(0);
    if (problem.kernel) {
        z_ = *problem.kernel;
        Wz_ = problem.W.cwiseProduct(z_);
        zWz_ = z_.dot(Wz_);
    }
    // Grounding (a singular A) and the factorisation are StateOperator's, shared with the
    // active-point solver and the state solves.
    a_operator_ = std::make_unique<StateOperator>(A, problem.kernel);
    a_factorizations_since_setup_ = a_operator_->factorizations();
    if (!a_operator_->has_cholesky())
        throw std::runtime_error("lowrank backend: the Cholesky factorisation of A failed (A not positive definite?)");
    a_factor_nonzeros_ = a_operator_->factor_nonzeros();
    a_factor_flops_ = a_operator_->factor_flops();
    k_analysed_ = false;
    columns_.clear();
    const double bytes = 8.0 * std::max(1, problem.size());
    max_columns_ = static_cast<size_t>(options_.cache_megabytes * 1048576.0 / bytes);
    factored_A_ = A;
    factored_A_.makeCompressed();
    factored_W_ = problem.W;
    has_factor_ = true;
}

LinearSolverBackend::SolveCounts LowRankBackend::solve_counts() const {
    const int a_solves = a_operator_ ? a_operator_->rhs_solves() - a_rhs_solves_at_setup_ : 0;
    return {a_factorizations_since_setup_ + factorized_steps_, a_solves + factorized_steps_};
}

std::vector<std::pair<std::string, double>> LowRankBackend::counters() const {
    return {{"bordered_steps", bordered_steps_},
            {"factorized_steps", factorized_steps_},
            {"columns_computed", columns_computed_},
            {"refinement_rounds", refinement_rounds_},
            {"column_seconds", column_total_seconds_},
            {"factorized_seconds", factor_total_seconds_},
            {"reused_setup", reused_setup_ ? 1.0 : 0.0}};
}

Eigen::MatrixXd LowRankBackend::apply_A_inverse(const Eigen::MatrixXd& y) const {
    Eigen::MatrixXd x = a_operator_->solve_block(y);
    if (z_.size() == 0) return x;
    // W-orthogonal to z, so that W x ∈ z⊥ = range(A).
    x -= z_ * ((Wz_.transpose() * x) / zWz_);
    return x;
}

Eigen::MatrixXd LowRankBackend::apply_G(const Eigen::MatrixXd& y) const {
    return apply_A_inverse(problem_->W.asDiagonal() * apply_A_inverse(y));
}

void LowRankBackend::compute_columns(const std::vector<int>& indices) {
    std::vector<int> missing;
    for (int i : indices)
        if (!columns_.count(i)) missing.push_back(i);
    if (missing.empty()) return;
    // One block solve for all new columns: CHOLMOD's supernodal solve with many right-hand
    // sides runs at BLAS-3 speed, several times faster per column than one at a time.
    const auto t0 = Clock::now();
    const int n = problem_->size(), k = static_cast<int>(missing.size());
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, k);
    for (int c = 0; c < k; ++c) E(missing[c], c) = 1.0;
    const Eigen::MatrixXd Y = apply_G(E);
    for (int c = 0; c < k; ++c) columns_.emplace(missing[c], Y.col(c));
    column_total_seconds_ += seconds_since(t0);
    columns_computed_ += k;
}

void LowRankBackend::analyse_K() {
    if (k_analysed_) return;
    quiet_cholmod(k_factor_);
    k_factor_.analyzePattern(reduced_->pattern());
    if (k_factor_.info() != Eigen::Success) throw std::runtime_error("lowrank backend: symbolic analysis of K failed");
    k_factor_flops_ = k_factor_.cholmod().fl;
    k_factor_nonzeros_ = k_factor_.cholmod().lnz;
    k_analysed_ = true;
}

NewtonStep LowRankBackend::solve_factorized(const NewtonSystem& system) {
    const auto t0 = Clock::now();
    auto reduced = reduced_->reduce(system);
    analyse_K();
    k_factor_.factorize(reduced.matrix);
    if (k_factor_.info() != Eigen::Success)
        throw std::runtime_error("lowrank backend: the reduced Newton matrix is not positive definite");
    const Vector dphi = k_factor_.solve(reduced.rhs);
    factor_total_seconds_ += seconds_since(t0);
    ++factorized_steps_;
    return reduced_->recover(system, dphi);
}

NewtonStep LowRankBackend::solve(const NewtonSystem& s) {
    const int n = problem_->size();
    // The reduced system's parts (reduced_system.hpp); the row of a fixed index is free (its
    // multiplier λ_i), so its right-hand side is 0 there.
    const ReducedSystem::Split parts = reduced_->split(s);
    const Vector &r = parts.rhs, &fixed = parts.fixed_value, &D = parts.D;
    std::vector<int> S, X;
    for (int i = 0; i < n; ++i) {
        if (parts.fixed[i]) X.push_back(i);
        else if (D[i] != 0.0) S.push_back(i);
    }
    const int nS = static_cast<int>(S.size()), nX = static_cast<int>(X.size());
    const int nT = nS + nX, kernel = z_.size() ? 1 : 0;
    int new_columns = 0;
    for (int i : S) new_columns += !columns_.count(i);
    for (int i : X) new_columns += !columns_.count(i);
    // Cost model in flops from CHOLMOD's own counts (deterministic, unlike measured times, so a
    // run's iterates do not depend on the machine's load): a bordered step computes its new
    // columns (two solve pairs with A's factor each), applies G to the right-hand side and to
    // the refinement residuals, and factors a dense (|T|+1)² matrix; the alternative factorises
    // K + D. Measured on camel.off, a block column solve and CHOLMOD's factorisation of K run at
    // the same flop rate (≈1.2 GFlop/s here), a dense LU about four times faster.
    const bool fits = nT <= options_.max_bordered && columns_.size() + new_columns <= max_columns_;
    bool bordered = fits;
    if (fits && new_columns > options_.max_new_columns / 4) {
        const double N = nT + kernel, rounds = options_.refinement_rounds;
        const double column = 8.0 * a_factor_nonzeros_;
        const double dense = (2.0 / 3.0) * N * N * N / 4.0;
        const double estimate = (new_columns + 1 + rounds) * column + dense + 2.0 * n * nT * (1 + rounds);
        // New columns are an investment: they serve the following steps too. K = A W⁻¹ A
        // contains A's pattern and fills more, so factorising A is a lower bound on factorising
        // K: below it the bordered step wins without paying for K's product and analysis (a
        // tenth of a small solve's time), and the choice is the same as with K's own count.
        const double factorized_lower_bound = a_factor_flops_ + 4.0 * a_factor_nonzeros_;
        if (estimate > options_.column_investment * factorized_lower_bound) {
            analyse_K();
            const double factorized = k_factor_flops_ + 4.0 * k_factor_nonzeros_;
            bordered = estimate <= options_.column_investment * factorized;
        }
    }
    if (!bordered) return solve_factorized(s);
    if (nT + kernel == 0) {
        ++bordered_steps_;
        return reduced_->recover(s, apply_G(r).col(0));
    }

    std::vector<int> T = S;
    T.insert(T.end(), X.begin(), X.end());
    compute_columns(T);
    std::vector<const Vector*> cols(nT);
    for (int k = 0; k < nT; ++k) cols[k] = &columns_.at(T[k]);
    const Vector Gr = apply_G(r).col(0);
    const int N = nT + kernel;
    Eigen::MatrixXd H(N, N);
    Vector rhs(N);
    // Rows S: (D⁻¹ + G_SS) w − G_SX λ − c z_S = (G r)_S;  rows X: −G_XS w + G_XX λ + c z_X = q̂ − (G r)_X.
    for (int a = 0; a < nT; ++a) {
        const int i = T[a];
        const bool row_in_S = a < nS;
        for (int b = 0; b < nT; ++b) {
            const double g = (*cols[b])[i];  // G_{i, T[b]}
            const bool col_in_S = b < nS;
            H(a, b) = (row_in_S == col_in_S) ? g : -g;
        }
        if (row_in_S) H(a, a) += 1.0 / D[i];
        rhs[a] = row_in_S ? Gr[i] : fixed[i] - Gr[i];
        if (kernel) H(a, nT) = row_in_S ? -z_[i] : z_[i];
    }
    if (kernel) {
        // zᵀ(r − E_S w + E_X λ) = 0: −z_Sᵀ w + z_Xᵀ λ = −zᵀ r.
        for (int b = 0; b < nT; ++b) H(nT, b) = b < nS ? -z_[T[b]] : z_[T[b]];
        H(nT, nT) = 0.0;
        rhs[nT] = -z_.dot(r);
    }
    // The bordered system is ill-conditioned when D⁻¹ is tiny (small γ: H ≈ G_SS, whose columns
    // are smooth Green's functions of neighbouring vertices), so the step is polished by
    // iterative refinement against the sparse system itself: residual with K (a sparse product),
    // correction from the same dense LU, while the residual exceeds refinement_tolerance |r|.
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(H);
    // q = G (right − E_S w + E_X λ) + c z. With a Stage II fixed set X (no D to regularise) the
    // multipliers λ are large and nearly cancel, and applying G to that sum loses digits that
    // the cached columns keep (triceratops.off: final KKT residual 1.5e-8 instead of 2e-10), so
    // there q is combined from the columns. In Stage I (X empty) the cheaper of the two: the
    // combination reads n·|T| numbers (the largest single cost of a --multires solve on
    // bunny00.off, 14%, when |T| is in the hundreds), one more application of G costs four
    // triangular solves with A's factor (≈ 8 lnz flops) — the combination wins below
    // |T| ≈ 4 lnz / n, about 100 on these meshes, which is most late steps.
    const bool combine = nX > 0 || 2.0 * n * nT <= 8.0 * a_factor_nonzeros_;
    auto bordered_solution = [&](const Vector& right, const Vector& Gright, const Vector& sol_rhs) {
        const Vector sol = lu.solve(sol_rhs);
        Vector q;
        if (combine) {
            q = Gright;
            for (int b = 0; b < nT; ++b) q += (b < nS ? -sol[b] : sol[b]) * *cols[b];
        } else {
            Vector y = right;
            for (int b = 0; b < nT; ++b) y[T[b]] -= sol[b];
            q = apply_G(y).col(0);
        }
        if (kernel) q += sol[nT] * z_;
        return q;
    };
    Vector q = bordered_solution(r, Gr, rhs);
    if (!q.allFinite()) return solve_factorized(s);
    for (int i : X) q[i] = fixed[i];  // exact, not up to round-off
    const double r_norm = r.lpNorm<Eigen::Infinity>() + 1e-300;
    double previous = std::numeric_limits<double>::infinity();
    for (int round = 0; round < options_.refinement_rounds; ++round) {
        Vector res = r - reduced_->apply_K(q) - D.cwiseProduct(q);
        for (int i : X) res[i] = 0.0;  // rows of fixed indices carry their multipliers
        const double size = res.lpNorm<Eigen::Infinity>();
        if (size <= options_.refinement_tolerance * r_norm || size >= previous) break;
        previous = size;
        const Vector Gres = apply_G(res).col(0);
        Vector correction_rhs(N);
        for (int a = 0; a < nT; ++a) correction_rhs[a] = a < nS ? Gres[T[a]] : -Gres[T[a]];
        if (kernel) correction_rhs[nT] = -z_.dot(res);
        Vector dq = bordered_solution(res, Gres, correction_rhs);
        for (int i : X) dq[i] = 0.0;
        q += dq;
        ++refinement_rounds_;
    }
    ++bordered_steps_;
    return reduced_->recover(s, q);
}

}  // namespace madcones::control
