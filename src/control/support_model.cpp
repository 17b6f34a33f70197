#include "control/support_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>

namespace madcones::control {

namespace {

// Fixes the variable in row k at 0 in the KKT inverse `inv` and its solution `x` (rank-one
// downdate; row and column k become zero). Needs inv(k, k) > 0.
void downdate(Eigen::MatrixXd& inv, Vector& x, int k) {
    const double pkk = inv(k, k);
    const Vector col = inv.col(k);
    x -= col * (x[k] / pkk);
    inv -= col * col.transpose() / pkk;
    x[k] = 0;
    inv.row(k).setZero();
    inv.col(k).setZero();
}

}  // namespace

SupportModel::SupportModel(ActivePointSession& session, const ControlProblem& problem, const std::vector<int>& removable,
                           const std::vector<int>& fixed, std::vector<char> addable, Admissible admissible)
    : session_(&session) {
    if (!session.serves(problem)) throw std::invalid_argument("SupportModel: the session was made for another problem");
    const int n = problem.size();
    if (!addable.empty() && static_cast<int>(addable.size()) != n) throw std::invalid_argument("SupportModel: addable has the wrong size");
    std::vector<char> seen(n, 0);
    auto take = [&](int i) {
        if (i < 0 || i >= n) throw std::invalid_argument("SupportModel: atom out of range");
        if (seen[i]++) throw std::invalid_argument("SupportModel: atom " + std::to_string(i) + " listed twice");
        atom_.push_back(i);
    };
    for (int i : removable) {
        removable_slot_.push_back(static_cast<int>(atom_.size()));
        take(i);
    }
    for (int i : fixed) take(i);
    alive_.assign(atom_.size(), 1);
    offset_ = session.state_operator().has_kernel() ? 1 : 0;

    auto shared = std::make_shared<Shared>();
    shared->problem = &problem;
    shared->addable = std::move(addable);
    shared->admissible = std::move(admissible);
    shared_ = shared;
    refit();
}

std::vector<int> SupportModel::removable_atoms() const {
    std::vector<int> out;
    for (int s : removable_slot_) out.push_back(atom_[s]);
    return out;
}

Vector SupportModel::controls(const Vector& x) const {
    Vector mu = Vector::Zero(shared_->problem->size());
    for (size_t s = 0; s < atom_.size(); ++s) mu[atom_[s]] = x[row(static_cast<int>(s))];
    return mu;
}

Vector SupportModel::state_of(const Vector& mu) const { return session_->responses().state(mu); }

// From the state, not from ½xᵀHx − bᵀx: at an optimum J is far below the two terms (mushroom,
// 139 cones: 6e-5 against O(1)), and their difference carried 4e-11 of round-off — enough to
// flip moves whose gain is near the 1e-10 acceptance threshold. One solve.
double SupportModel::energy_of(const Vector& x) const {
    const ControlProblem& p = *shared_->problem;
    const Vector r = state_of(controls(x)) - p.target();
    return 0.5 * r.dot(p.W.cwiseProduct(r));
}

void SupportModel::refit() {
    drop_removed();
    AtomResponses& h = session_->responses();
    h.require(atom_);
    const int m = static_cast<int>(atom_.size());
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m + offset_, m + offset_);
    K.bottomRightCorner(m, m) = h.gram(atom_);
    Vector rhs(m + offset_);
    for (int a = 0; a < m; ++a) rhs[row(a)] = b()[atom_[a]];
    if (offset_) {
        const StateOperator& op = session_->state_operator();
        for (int a = 0; a < m; ++a) K(0, row(a)) = K(row(a), 0) = op.kernel()[atom_[a]];
        rhs[0] = op.kernel().dot(shared_->problem->f);
        if (K.row(0).isZero()) throw std::runtime_error("SupportModel: no atom of the support can carry the kernel balance");
    }
    inv_ = K.partialPivLu().inverse();
    downdated_ = false;
    x_ = inv_ * rhs;
    if (!x_.allFinite()) throw std::runtime_error("SupportModel: the support's KKT matrix is singular");
    energy_ = energy_of(x_);
}

std::vector<int> SupportModel::cheapest_removals(int count) const {
    std::vector<double> rises(removable_slot_.size());
    std::vector<int> order;
    for (size_t i = 0; i < removable_slot_.size(); ++i) {
        const int k = row(removable_slot_[i]);
        if (!(inv_(k, k) > 0)) continue;  // the balance needs this atom
        rises[i] = rise(k);
        order.push_back(static_cast<int>(i));
    }
    std::sort(order.begin(), order.end(), [&](int a, int c) { return rises[a] < rises[c]; });
    std::vector<int> out;
    for (int i : order) {
        if (static_cast<int>(out.size()) >= count) break;
        const int k = row(removable_slot_[i]);
        const double step = x_[k] / inv_(k, k);
        bool usable = true;
        for (int c : removable_slot_)
            if (row(c) != k && !admissible(x_[row(c)] - inv_(row(c), k) * step, x_[row(c)])) usable = false;
        if (usable) out.push_back(i);
    }
    return out;
}

int SupportModel::cheapest() const {
    const std::vector<int> c = cheapest_removals(1);
    return c.empty() ? -1 : c[0];
}

double SupportModel::energy_after(int index) const {
    const int k = row(removable_slot_.at(index));
    if (!(inv_(k, k) > 0)) return std::numeric_limits<double>::infinity();
    return energy_ + rise(k);
}

Vector SupportModel::controls_after(int index) const {
    const int k = row(removable_slot_.at(index));
    const double pkk = inv_(k, k);
    if (!(pkk > 0)) throw std::runtime_error("SupportModel: the balance needs this atom");
    Vector x = x_ - inv_.col(k) * (x_[k] / pkk);
    x[k] = 0;
    return controls(x);
}

void SupportModel::remove(int index) {
    const int s = removable_slot_.at(index);
    const int k = row(s);
    if (!(inv_(k, k) > 0)) throw std::runtime_error("SupportModel: the balance needs this atom");
    energy_ += rise(k);  // exact; the state would cost a solve per removal
    downdate(inv_, x_, k);
    downdated_ = true;
    alive_[s] = 0;
    removable_slot_.erase(removable_slot_.begin() + index);
    // Each downdate touches the whole stored inverse, dead rows included: shrink it once a fifth
    // is dead (thinning 1 344 raw cones to 8 on the torus: half the run was in remove()).
    const auto live = std::count(alive_.begin(), alive_.end(), 1);
    if (5 * live < 4 * static_cast<long>(atom_.size())) drop_removed();
}

int SupportModel::exchange_pass(const AtomScreening& screening) {
    // A fresh inverse of the live support: downdates from a large raw support (nearly
    // dependent responses of neighbouring atoms) leave too little accuracy for the bordering
    // (hand_lowres, 298 → 32 cones: predicted drops that raised the true energy).
    refit();
    int moved = 0;
    for (int i = 0; i < removable_count(); ++i) moved += exchange(i, screening);
    return moved;
}

bool SupportModel::add_atom(const AtomScreening& screening) {
    // Refit only after downdates: a bordering keeps the inverse accurate, and a refit per
    // addition (O(|F|³)) was 19 of boot's 29 s when a forward start grew 206 cones to 724.
    if (downdated_) refit();
    const Addition a = best_addition(inv_, x_, -1, screening);
    const int slot = apply_addition(inv_, x_, a, energy_ * (1 - 1e-10));
    if (slot < 0) return false;
    removable_slot_.push_back(slot);
    return true;
}

bool SupportModel::exchange(int index, const AtomScreening& screening) {
    const int s = removable_slot_.at(index);
    const int k = row(s);
    if (!(inv_(k, k) > 0)) return false;
    const double energy = energy_ + rise(k);
    Eigen::MatrixXd inv = inv_;
    Vector x = x_;
    downdate(inv, x, k);
    const Addition a = best_addition(inv, x, s, screening);
    if (a.atom < 0 || !(energy - a.drop < energy_ * (1 - 1e-10))) return false;
    const int slot = apply_addition(std::move(inv), std::move(x), a, energy_ * (1 - 1e-10));
    if (slot < 0) return false;
    alive_[s] = 0;
    removable_slot_[index] = slot;
    downdated_ = true;
    return true;
}

SupportModel::Addition SupportModel::best_addition(const Eigen::MatrixXd& inv, const Vector& x, int free_slot,
                                                   const AtomScreening& screening) const {
    const ControlProblem& p = *shared_->problem;
    AtomResponses& h = session_->responses();
    const StateOperator& op = session_->state_operator();
    const double nu = offset_ ? x[0] : 0.0;
    // The gain of every control at once: φ of the current optimum (from the session's kept
    // response columns, or one state and one adjoint solve).
    Vector values(static_cast<Eigen::Index>(atom_.size()));
    for (size_t s = 0; s < atom_.size(); ++s) values[static_cast<Eigen::Index>(s)] = x[row(static_cast<int>(s))];
    Vector gain = h.adjoint_of(atom_, values);
    if (offset_) gain -= nu * op.kernel();
    const int n = p.size();
    std::vector<char> taken(n, 0);
    for (size_t s = 0; s < atom_.size(); ++s)
        if (alive_[s] && static_cast<int>(s) != free_slot) taken[atom_[s]] = 1;
    std::vector<int> order;
    for (int j = 0; j < n; ++j)
        if (!taken[j] && (shared_->addable.empty() || shared_->addable[j])) order.push_back(j);
    // Screened: the largest |g_j| (a cluster around the strongest peak) and the largest local
    // maxima of |g| over A's graph (one atom per peak: distinct places). Either alone was worse
    // somewhere (doc/cone-budgets.md, "Exchange moves").
    const auto by_gain = [&](int a, int b) { return std::abs(gain[a]) > std::abs(gain[b]); };
    std::vector<int> local_maxima;
    if (screening.peaks > 0) {
        for (int j : order) {
            bool peak = true;
            for (SparseMatrix::InnerIterator it(p.A, j); it && peak; ++it)
                if (it.row() != j && std::abs(gain[it.row()]) > std::abs(gain[j])) peak = false;
            if (peak) local_maxima.push_back(j);
        }
        const int tp = std::min<int>(screening.peaks, static_cast<int>(local_maxima.size()));
        std::partial_sort(local_maxima.begin(), local_maxima.begin() + tp, local_maxima.end(), by_gain);
        local_maxima.resize(tp);
    }
    const int top = std::min<int>(std::max(screening.top, 0), static_cast<int>(order.size()));
    std::partial_sort(order.begin(), order.begin() + top, order.end(), by_gain);
    order.resize(top);
    for (int j : local_maxima)
        if (std::find(order.begin(), order.end(), j) == order.end()) order.push_back(j);
    if (order.empty()) return {};
    const int m = static_cast<int>(atom_.size());
    // A screened atom's row against the support: from the support atoms' kept response columns
    // when all are kept (then only its diagonal needs a solve, one instead of the two of
    // meeting it), else from the Gram matrix. Removed slots and the atom being moved have zero
    // rows in the inverse and zero values: they need no entry.
    std::vector<const Vector*> column(m, nullptr);
    bool from_columns = true;
    for (int a = 0; a < m && from_columns; ++a)
        if (alive_[a] && a != free_slot && !(column[a] = h.kept_column(atom_[a]))) from_columns = false;
    if (from_columns) {
        h.require_diagonal(order);
    } else {
        std::vector<int> needed = atom_;
        needed.insert(needed.end(), order.begin(), order.end());
        h.require(needed);
    }
    auto entry = [&](int a, int j) {
        if (!from_columns) return h.gram(atom_[a], j);
        return column[a] ? (*column[a])[j] : 0.0;
    };

    Addition best;
    for (int j : order) {
        // The bordering column and the gain from the same entries (consistent with the model).
        Vector c(m + offset_);
        if (offset_) c[0] = op.kernel()[j];
        double g = b()[j] - nu * (offset_ ? op.kernel()[j] : 0.0);
        for (int a = 0; a < m; ++a) {
            c[row(a)] = entry(a, j);
            g -= c[row(a)] * x[row(a)];
        }
        const Vector v = inv * c;
        const double hjj = from_columns ? h.diagonal(j) : h.gram(j, j);
        const double s = hjj - c.dot(v);
        if (!(s > 1e-12 * hjj)) continue;
        const double drop = g * g / (2 * s), value = g / s;
        if (!(drop > best.drop)) continue;
        bool usable = admissible(value, 0.0);
        for (int r : removable_slot_)
            if (r != free_slot && !admissible(x[row(r)] - v[row(r)] * value, x_[row(r)])) usable = false;
        if (usable) best = Addition{j, drop, value, s, v};
    }
    return best;
}

// Applies `a` to (inv, x) if J of the result (from the state, exact whatever the inverse's
// accuracy) is below `below`; returns the new atom's slot (−1: not applied).
int SupportModel::apply_addition(Eigen::MatrixXd inv, Vector x, const Addition& a, double below) {
    if (a.atom < 0) return -1;
    x -= a.v * a.value;
    Vector grown_x(x.size() + 1);
    grown_x << x, a.value;
    atom_.push_back(a.atom);
    alive_.push_back(1);
    const double j = energy_of(grown_x);  // exact whatever the inverse's accuracy
    if (!(j < below)) {
        atom_.pop_back();
        alive_.pop_back();
        return -1;
    }
    Eigen::MatrixXd grown(inv.rows() + 1, inv.cols() + 1);
    grown.topLeftCorner(inv.rows(), inv.cols()) = inv + a.v * a.v.transpose() / a.s;
    grown.topRightCorner(inv.rows(), 1) = -a.v / a.s;
    grown.bottomLeftCorner(1, inv.cols()) = -a.v.transpose() / a.s;
    grown(inv.rows(), inv.cols()) = 1 / a.s;
    inv_ = std::move(grown);
    x_ = std::move(grown_x);
    energy_ = j;
    return static_cast<int>(atom_.size()) - 1;
}

void SupportModel::drop_removed() {
    std::vector<int> keep, slot_of(atom_.size(), -1), rows;
    for (int r = 0; r < offset_; ++r) rows.push_back(r);
    for (size_t j = 0; j < atom_.size(); ++j)
        if (alive_[j]) slot_of[j] = static_cast<int>(keep.size()), keep.push_back(static_cast<int>(j)), rows.push_back(row(static_cast<int>(j)));
    if (keep.size() == atom_.size()) return;
    if (inv_.size()) {
        inv_ = Eigen::MatrixXd(inv_(rows, rows));
        x_ = Vector(x_(rows));
    }
    std::vector<int> atoms;
    for (int j : keep) atoms.push_back(atom_[j]);
    atom_ = std::move(atoms);
    alive_.assign(atom_.size(), 1);
    for (int& c : removable_slot_) c = slot_of[c];
}

}  // namespace madcones::control
