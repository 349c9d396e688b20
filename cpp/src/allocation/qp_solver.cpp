#include "mvp/allocation/qp_solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "mvp/core/error.hpp"

namespace mvp {
namespace {

// A new normal whose component outside the span of the working set is below this fraction of its
// norm is treated as dependent: adding it would put a rounding-noise pivot into R.
constexpr double kDependencyTolerance = 1e-10;
// Entries of the dual direction r below this (relative to its largest entry) are rounding noise; a
// ratio test on them would produce absurd step lengths.
constexpr double kDualDirectionTolerance = 1e-14;
// A Cholesky pivot below this fraction of the diagonal entry means H is not numerically PD.
constexpr double kPivotTolerance = 1e-14;

// Four partial sums: a single accumulator makes every dot product a chain of dependent additions,
// which is what dominates at these sizes (no -ffast-math, so the compiler may not reassociate).
double dot(const double* a, const double* b, int n) noexcept {
  double s0 = 0.0;
  double s1 = 0.0;
  double s2 = 0.0;
  double s3 = 0.0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2];
    s3 += a[i + 3] * b[i + 3];
  }
  for (; i < n; ++i) s0 += a[i] * b[i];
  return (s0 + s1) + (s2 + s3);
}

// out = Mᵀ v for a column-major block M (rows × cols, leading dimension ld): four columns at a
// time, so that four independent sums share each load of v.
void multiply_transposed(const double* m, Eigen::Index ld, int rows, int cols, const double* v,
                         double* out) noexcept {
  int k = 0;
  for (; k + 4 <= cols; k += 4) {
    const double* c0 = m + k * ld;
    const double* c1 = c0 + ld;
    const double* c2 = c1 + ld;
    const double* c3 = c2 + ld;
    double s0 = 0.0;
    double s1 = 0.0;
    double s2 = 0.0;
    double s3 = 0.0;
    for (int i = 0; i < rows; ++i) {
      const double vi = v[i];
      s0 += c0[i] * vi;
      s1 += c1[i] * vi;
      s2 += c2[i] * vi;
      s3 += c3[i] * vi;
    }
    out[k] = s0;
    out[k + 1] = s1;
    out[k + 2] = s2;
    out[k + 3] = s3;
  }
  for (; k < cols; ++k) out[k] = dot(m + k * ld, v, rows);
}

// out = M v for a column-major block M: four columns per pass over out.
void multiply(const double* m, Eigen::Index ld, int rows, int cols, const double* v,
              double* out) noexcept {
  for (int i = 0; i < rows; ++i) out[i] = 0.0;
  int k = 0;
  for (; k + 4 <= cols; k += 4) {
    const double* c0 = m + k * ld;
    const double* c1 = c0 + ld;
    const double* c2 = c1 + ld;
    const double* c3 = c2 + ld;
    const double v0 = v[k];
    const double v1 = v[k + 1];
    const double v2 = v[k + 2];
    const double v3 = v[k + 3];
    for (int i = 0; i < rows; ++i) out[i] += (c0[i] * v0 + c1[i] * v1) + (c2[i] * v2 + c3[i] * v3);
  }
  for (; k < cols; ++k) {
    const double* c = m + k * ld;
    const double vk = v[k];
    for (int i = 0; i < rows; ++i) out[i] += c[i] * vk;
  }
}

double clip(double value, double lower, double upper) noexcept {
  return std::min(std::max(value, lower), upper);
}

}  // namespace

const char* to_string(QpStatus status) noexcept {
  switch (status) {
    case QpStatus::optimal:
      return "optimal";
    case QpStatus::iteration_limit:
      return "iteration_limit";
    case QpStatus::infeasible:
      return "infeasible";
    case QpStatus::invalid_input:
      return "invalid_input";
  }
  return "unknown";
}

DenseQpSolver::DenseQpSolver(int max_variables, int max_inequalities, QpSettings settings)
    : n_max_(max_variables), m_max_(max_inequalities), settings_(settings) {
  if (max_variables < 1) {
    throw InputError("max_variables", std::to_string(max_variables), "must be >= 1");
  }
  if (max_inequalities < 0) {
    throw InputError("max_inequalities", std::to_string(max_inequalities), "must be >= 0");
  }
  if (settings.max_iterations < 1) {
    throw InputError("settings.max_iterations", std::to_string(settings.max_iterations),
                     "must be >= 1");
  }
  if (!std::isfinite(settings.primal_tolerance) || settings.primal_tolerance < 0.0) {
    throw InputError("settings.primal_tolerance", format_number(settings.primal_tolerance),
                     "must be finite and >= 0");
  }
  if (!std::isfinite(settings.dual_tolerance) || settings.dual_tolerance < 0.0) {
    throw InputError("settings.dual_tolerance", format_number(settings.dual_tolerance),
                     "must be finite and >= 0");
  }
  const Eigen::Index n = n_max_;
  const Eigen::Index m = m_max_;
  h_.setZero(n, n);
  at_.setZero(n, std::max<Eigen::Index>(m, 1));
  l_.setZero(n, n);
  j0_.setZero(n, n);
  j_.setZero(n, n);
  r_.setZero(n, n);
  inv_row_norm_.setOnes(std::max<Eigen::Index>(m, 1));
  f_.setZero(n);
  lb_.setZero(n);
  ub_.setZero(n);
  b_.setZero(std::max<Eigen::Index>(m, 1));
  ax_.setZero(std::max<Eigen::Index>(m, 1));
  x_.setZero(n);
  u_.setZero(n + 1);
  d_.setZero(n);
  z_.setZero(n);
  rdir_.setZero(n);
  y_.setZero(n);
  lambda_.setZero(std::max<Eigen::Index>(m, 1));
  mu_.setZero(n);
  active_.assign(static_cast<std::size_t>(n_max_), ActiveConstraint{});
  saved_.assign(static_cast<std::size_t>(n_max_), ActiveConstraint{});
  bound_state_.assign(static_cast<std::size_t>(n_max_), ConstraintKind::none);
  row_active_.assign(static_cast<std::size_t>(std::max(m_max_, 1)), 0);
}

void DenseQpSolver::reset_warm_start() noexcept {
  reset_working_set();
  working_valid_ = false;
}

void DenseQpSolver::reset_working_set() noexcept {
  q_ = 0;
  std::fill(bound_state_.begin(), bound_state_.end(), ConstraintKind::none);
  std::fill(row_active_.begin(), row_active_.end(), std::uint8_t{0});
}

QpStatus DenseQpSolver::solve(const QpProblemView& problem, bool warm_start) noexcept {
  iterations_ = 0;
  reused_factorization_ = false;
  data_valid_ = false;
  const Eigen::Index n = problem.H.rows();
  const Eigen::Index m = problem.A.rows();
  const bool sizes_ok = n >= 1 && n <= n_max_ && problem.H.cols() == n && problem.f.size() == n &&
                        problem.lb.size() == n && problem.ub.size() == n && m <= m_max_ &&
                        problem.b.size() == m && (m == 0 || problem.A.cols() == n);
  if (!sizes_ok) {
    n_ = static_cast<int>(std::clamp<Eigen::Index>(n, 0, n_max_));
    m_ = static_cast<int>(std::clamp<Eigen::Index>(m, 0, m_max_));
    status_ = QpStatus::invalid_input;
    finish_fallback(problem, problem.lb.size() == n_ && problem.ub.size() == n_);
    return status_;
  }
  n_ = static_cast<int>(n);
  m_ = static_cast<int>(m);

  bool h_changed = false;
  bool a_changed = false;
  if (!load_problem(problem, h_changed, a_changed)) {
    status_ = QpStatus::invalid_input;
    finish_fallback(problem, true);
    return status_;
  }
  data_valid_ = true;
  for (int i = 0; i < n_; ++i) {
    if (lb_[i] > ub_[i]) {
      status_ = QpStatus::infeasible;
      finish_fallback(problem, true);
      return status_;
    }
  }
  if (h_changed || !factor_valid_) {
    if (!factorize()) {
      status_ = QpStatus::invalid_input;
      finish_fallback(problem, true);
      return status_;
    }
  } else {
    reused_factorization_ = true;
  }

  build_working_set(warm_start);
  status_ = run_dual_iterations();
  if (status_ == QpStatus::infeasible) {
    finish_fallback(problem, true);
  } else {
    finish();
  }
  return status_;
}

bool DenseQpSolver::load_problem(const QpProblemView& problem, bool& h_changed,
                                 bool& a_changed) noexcept {
  // Copy and compare in one pass: an unchanged H (or A) keeps its factorisation.
  h_changed = !factor_valid_ || cache_n_ != n_;
  const Eigen::Index ld = n_max_;
  double poison = 0.0;  // v * 0 is NaN exactly when v is NaN or ±inf: no branch per entry
  // The stored copy is finite, so a bitwise-equal column needs neither a check nor a copy.
  for (int j = 0; j < n_; ++j) {
    const double* src = problem.H.data() + j * problem.H.outerStride();
    double* dst = h_.data() + j * ld;
    const auto bytes = static_cast<std::size_t>(n_ - j) * sizeof(double);
    if (!h_changed && std::memcmp(src + j, dst + j, bytes) == 0) continue;
    h_changed = true;
    for (int i = j; i < n_; ++i) {
      poison += src[i] * 0.0;
      dst[i] = src[i];
    }
  }
  if (poison != 0.0) {
    factor_valid_ = false;
    working_valid_ = false;
    return false;
  }
  if (h_changed) {
    // j0_ no longer matches h_ until factorize() succeeds.
    factor_valid_ = false;
    working_valid_ = false;
  }
  a_changed = !a_valid_ || cache_n_ != n_ || cache_m_ != m_;
  bool differs = false;
  for (int i = 0; i < n_ && m_ > 0; ++i) {
    const double* src = problem.A.data() + i * problem.A.outerStride();
    double* dst = at_.data() + i;
    for (int j = 0; j < m_; ++j) {
      const double v = src[j];
      differs |= v != dst[j * ld];
      poison += v * 0.0;
      dst[j * ld] = v;
    }
  }
  if (poison != 0.0) {
    a_valid_ = false;
    working_valid_ = false;
    return false;
  }
  a_changed = a_changed || differs;
  cache_n_ = n_;
  cache_m_ = m_;
  if (a_changed) {
    for (int j = 0; j < m_; ++j) {
      const double* column = at_.data() + static_cast<Eigen::Index>(j) * n_max_;
      const double norm2 = dot(column, column, n_);
      // A zero row keeps the raw slack: it is then either always satisfied or infeasible.
      inv_row_norm_[j] = norm2 > 0.0 ? 1.0 / std::sqrt(norm2) : 1.0;
    }
    a_valid_ = true;
    for (int k = 0; k < q_; ++k) {
      if (active_[static_cast<std::size_t>(k)].kind == ConstraintKind::row) working_valid_ = false;
    }
  }
  bool bounds_ok = true;
  for (int i = 0; i < n_; ++i) {
    const double fi = problem.f[i];
    const double lo = problem.lb[i];
    const double hi = problem.ub[i];
    poison += fi * 0.0;
    bounds_ok = bounds_ok && !std::isnan(lo) && !std::isnan(hi) && lo != kInf && hi != -kInf;
    f_[i] = fi;
    lb_[i] = lo;
    ub_[i] = hi;
  }
  for (int j = 0; j < m_; ++j) {
    const double bj = problem.b[j];
    poison += bj * 0.0;
    b_[j] = bj;
  }
  return bounds_ok && poison == 0.0;
}

bool DenseQpSolver::factorize() noexcept {
  const Eigen::Index ld = n_max_;
  double* l = l_.data();
  for (int j = 0; j < n_; ++j) {
    for (int i = j; i < n_; ++i) l[i + j * ld] = h_(i, j);
  }
  // Right-looking Cholesky H = L Lᵀ on contiguous columns.
  for (int j = 0; j < n_; ++j) {
    double* cj = l + j * ld;
    const double pivot = cj[j];
    if (!(pivot > kPivotTolerance * std::abs(h_(j, j))) || !(pivot > 0.0)) return false;
    const double root = std::sqrt(pivot);
    cj[j] = root;
    const double inv = 1.0 / root;
    for (int i = j + 1; i < n_; ++i) cj[i] *= inv;
    for (int k = j + 1; k < n_; ++k) {
      double* ck = l + k * ld;
      const double lkj = cj[k];
      for (int i = k; i < n_; ++i) ck[i] -= cj[i] * lkj;
    }
  }
  // J0 = L⁻ᵀ (upper triangular), column by column from Lᵀ J0 = I. The n reciprocal pivots are
  // formed once: a division inside the substitution would sit on its dependency chain n²/2 times.
  double* inv_diag = y_.data();  // scratch, free until build_working_set()
  for (int i = 0; i < n_; ++i) inv_diag[i] = 1.0 / l[i + i * ld];
  double* j0 = j0_.data();
  for (int k = 0; k < n_; ++k) {
    double* ck = j0 + k * ld;
    for (int i = k + 1; i < n_; ++i) ck[i] = 0.0;
    ck[k] = inv_diag[k];
    for (int i = k - 1; i >= 0; --i) {
      const double* li = l + i * ld;
      double sum = 0.0;
      for (int t = i + 1; t <= k; ++t) sum -= li[t] * ck[t];
      ck[i] = sum * inv_diag[i];
    }
  }
  factor_valid_ = true;
  working_valid_ = false;
  return true;
}

double DenseQpSolver::rhs(ActiveConstraint c) const noexcept {
  switch (c.kind) {
    case ConstraintKind::row:
      return b_[c.index];
    case ConstraintKind::lower:
      return -lb_[c.index];
    case ConstraintKind::upper:
      return ub_[c.index];
    case ConstraintKind::fixed:
      return lb_[c.index];
    case ConstraintKind::none:
      break;
  }
  return 0.0;
}

double DenseQpSolver::normal_dot_x(ActiveConstraint c) const noexcept {
  switch (c.kind) {
    case ConstraintKind::row: {
      const double* a = at_.data() + static_cast<Eigen::Index>(c.index) * n_max_;
      return dot(a, x_.data(), n_);
    }
    case ConstraintKind::lower:
      return -x_[c.index];
    case ConstraintKind::upper:
    case ConstraintKind::fixed:
      return x_[c.index];
    case ConstraintKind::none:
      break;
  }
  return 0.0;
}

void DenseQpSolver::compute_d(ActiveConstraint c) noexcept {
  const Eigen::Index ld = n_max_;
  const double* j = j_.data();
  double* d = d_.data();
  if (c.kind == ConstraintKind::row) {
    const double* a = at_.data() + static_cast<Eigen::Index>(c.index) * ld;
    multiply_transposed(j, ld, n_, n_, a, d);
    return;
  }
  // Bound normals are ±e_i: d is a signed row of J, no product needed.
  const double sign = c.kind == ConstraintKind::lower ? -1.0 : 1.0;
  const double* row = j + c.index;
  for (int k = 0; k < n_; ++k) d[k] = sign * row[k * ld];
}

bool DenseQpSolver::add_constraint(ActiveConstraint c, double multiplier, bool check_dependency,
                                   const double* j2_d2) noexcept {
  const Eigen::Index ld = n_max_;
  double* d = d_.data();
  const double d2_norm2 = dot(d + q_, d + q_, n_ - q_);
  if (check_dependency) {
    const double d1_norm2 = dot(d, d, q_);
    if (!(d2_norm2 > kDependencyTolerance * kDependencyTolerance * (d1_norm2 + d2_norm2))) {
      return false;
    }
  }
  // One Householder reflection P = I - 2 v vᵀ / vᵀv with P d₂ = β e₁ (β of opposite sign to d_q,
  // so that v₁ = d_q - β does not cancel), applied to J₂ from the right as a rank-one update:
  // J₂ ← J₂ - (2 / vᵀv) (J₂ v) vᵀ, where J₂ v = J₂ d₂ - β J_q.
  double* j = j_.data();
  const double alpha = d[q_];
  const double sigma = std::sqrt(d2_norm2);
  const double beta = alpha >= 0.0 ? -sigma : sigma;
  const double v1 = alpha - beta;
  const double scale = 1.0 / (sigma * (sigma + std::abs(alpha)));  // 2 / vᵀv
  double* w = y_.data();
  const double* jq = j + static_cast<Eigen::Index>(q_) * ld;
  if (j2_d2 != nullptr) {
    for (int i = 0; i < n_; ++i) w[i] = j2_d2[i] - beta * jq[i];
  } else {
    for (int i = 0; i < n_; ++i) w[i] = v1 * jq[i];
    for (int k = q_ + 1; k < n_; ++k) {
      const double* jk = j + k * ld;
      const double dk = d[k];
      for (int i = 0; i < n_; ++i) w[i] += dk * jk[i];
    }
  }
  for (int k = q_; k < n_; ++k) {
    double* jk = j + k * ld;
    const double factor = scale * (k == q_ ? v1 : d[k]);
    for (int i = 0; i < n_; ++i) jk[i] -= factor * w[i];
  }
  double* rq = r_.data() + static_cast<Eigen::Index>(q_) * ld;
  for (int k = 0; k < q_; ++k) rq[k] = d[k];
  rq[q_] = beta;
  active_[static_cast<std::size_t>(q_)] = c;
  u_[q_] = multiplier;
  if (c.kind == ConstraintKind::row) {
    row_active_[static_cast<std::size_t>(c.index)] = 1;
  } else {
    bound_state_[static_cast<std::size_t>(c.index)] = c.kind;
  }
  ++q_;
  return true;
}

void DenseQpSolver::drop_constraint(int position) noexcept {
  const Eigen::Index ld = n_max_;
  const ActiveConstraint c = active_[static_cast<std::size_t>(position)];
  if (c.kind == ConstraintKind::row) {
    row_active_[static_cast<std::size_t>(c.index)] = 0;
  } else {
    bound_state_[static_cast<std::size_t>(c.index)] = ConstraintKind::none;
  }
  double* r = r_.data();
  for (int k = position; k + 1 < q_; ++k) {
    double* dst = r + k * ld;
    const double* src = dst + ld;
    for (int i = 0; i <= k + 1; ++i) dst[i] = src[i];
    active_[static_cast<std::size_t>(k)] = active_[static_cast<std::size_t>(k + 1)];
    u_[k] = u_[k + 1];
  }
  u_[q_ - 1] = u_[q_];  // keep the pending multiplier right after the working set
  --q_;
  // R is now upper Hessenberg from column `position`: restore it with Givens on rows (k, k+1),
  // applied to columns k, k+1 of J so that Nᵀ J = [Rᵀ 0] still holds.
  double* j = j_.data();
  for (int k = position; k < q_; ++k) {
    double* rk = r + k * ld;
    const double a = rk[k];
    const double b = rk[k + 1];
    if (b == 0.0) continue;
    const double h = std::sqrt(a * a + b * b);
    const double cs = a / h;
    const double sn = b / h;
    rk[k] = h;
    rk[k + 1] = 0.0;
    for (int col = k + 1; col < q_; ++col) {
      double* rc = r + col * ld;
      const double va = rc[k];
      const double vb = rc[k + 1];
      rc[k] = cs * va + sn * vb;
      rc[k + 1] = cs * vb - sn * va;
    }
    double* ja = j + k * ld;
    double* jb = j + (k + 1) * ld;
    for (int i = 0; i < n_; ++i) {
      const double va = ja[i];
      const double vb = jb[i];
      ja[i] = cs * va + sn * vb;
      jb[i] = cs * vb - sn * va;
    }
  }
}

void DenseQpSolver::build_working_set(bool warm_start) noexcept {
  const double* lb = lb_.data();
  const double* ub = ub_.data();
  bool reuse = warm_start && working_valid_;
  if (reuse) {
    for (int i = 0; i < n_; ++i) {
      const bool fixed_now = lb[i] == ub[i];
      if (fixed_now != (bound_state_[static_cast<std::size_t>(i)] == ConstraintKind::fixed)) {
        reuse = false;
        break;
      }
    }
  }
  if (reuse) {
    // J and R already belong to this working set; only bounds that became infinite must go.
    for (int k = q_ - 1; k >= 0; --k) {
      const ActiveConstraint c = active_[static_cast<std::size_t>(k)];
      if ((c.kind == ConstraintKind::lower && lb[c.index] == -kInf) ||
          (c.kind == ConstraintKind::upper && ub[c.index] == kInf)) {
        drop_constraint(k);
      }
    }
    return;
  }
  const int old_q = warm_start ? q_ : 0;
  std::copy(active_.begin(), active_.begin() + old_q, saved_.begin());
  reset_working_set();
  const Eigen::Index ld = n_max_;
  for (int k = 0; k < n_; ++k) {
    const double* src = j0_.data() + k * ld;
    double* dst = j_.data() + k * ld;
    for (int i = 0; i < n_; ++i) dst[i] = src[i];
  }
  // Fixed variables first: equalities, never dropped, and always independent of each other.
  for (int i = 0; i < n_; ++i) {
    if (lb[i] == ub[i]) {
      const ActiveConstraint c{i, ConstraintKind::fixed};
      compute_d(c);
      add_constraint(c, 0.0, true, nullptr);
    }
  }
  for (int k = 0; k < old_q && q_ < n_; ++k) {
    const ActiveConstraint c = saved_[static_cast<std::size_t>(k)];
    const auto free_bound = [&](int i) {
      return i < n_ && lb[i] != ub[i] &&
             bound_state_[static_cast<std::size_t>(i)] == ConstraintKind::none;
    };
    bool usable = false;
    switch (c.kind) {
      case ConstraintKind::row:
        usable = c.index < m_ && row_active_[static_cast<std::size_t>(c.index)] == 0;
        break;
      case ConstraintKind::lower:
        usable = free_bound(c.index) && lb[c.index] != -kInf;
        break;
      case ConstraintKind::upper:
        usable = free_bound(c.index) && ub[c.index] != kInf;
        break;
      case ConstraintKind::fixed:
      case ConstraintKind::none:
        break;
    }
    if (!usable) continue;
    compute_d(c);
    add_constraint(c, 0.0, true, nullptr);  // skipped if now dependent
  }
  working_valid_ = true;
}

void DenseQpSolver::solve_working_set() noexcept {
  // Closed-form minimiser on the working set: x = J [R⁻ᵀ c_W; -J₂ᵀ f], u = -R⁻¹ (R⁻ᵀ c_W + J₁ᵀ f).
  const Eigen::Index ld = n_max_;
  const double* j = j_.data();
  const double* r = r_.data();
  const double* f = f_.data();
  double* y = y_.data();
  double* w = d_.data();  // scratch: Jᵀ f
  multiply_transposed(j, ld, n_, n_, f, w);
  for (int i = 0; i < q_; ++i) {
    const double* ri = r + i * ld;
    double sum = rhs(active_[static_cast<std::size_t>(i)]);
    for (int k = 0; k < i; ++k) sum -= ri[k] * y[k];
    y[i] = sum / ri[i];
  }
  for (int k = q_; k < n_; ++k) y[k] = -w[k];
  multiply(j, ld, n_, n_, y, x_.data());
  // One step of iterative refinement on the working set: on an ill-conditioned H (κ ~ 1e9 from the
  // allocator's small ridge) the active constraints hold only to ~ε κ |x|, and finish() pins active
  // bounds exactly, which would move that error onto the active rows. Correct x by the minimum-norm
  // step J₁ R⁻ᵀ r_W, r_W = c_W - N_Wᵀ x (it leaves the stationarity part J₂ᵀ(Hx + f) unchanged).
  if (q_ > 0) {
    double* res = rdir_.data();  // scratch, free here
    double worst = 0.0;
    for (int i = 0; i < q_; ++i) {
      const ActiveConstraint c = active_[static_cast<std::size_t>(i)];
      res[i] = rhs(c) - normal_dot_x(c);
      worst = std::max(worst, std::abs(res[i]));
    }
    if (worst > 0.0) {
      for (int i = 0; i < q_; ++i) {
        const double* ri = r + i * ld;
        double sum = res[i];
        for (int k = 0; k < i; ++k) sum -= ri[k] * res[k];
        res[i] = sum / ri[i];
      }
      multiply(j, ld, n_, q_, res, z_.data());
      double* x = x_.data();
      const double* dx = z_.data();
      for (int i = 0; i < n_; ++i) x[i] += dx[i];
    }
  }
  double* u = u_.data();
  for (int i = q_ - 1; i >= 0; --i) {
    double sum = -(y[i] + w[i]);
    for (int k = i + 1; k < q_; ++k) sum -= r[i + k * ld] * u[k];
    u[i] = sum / r[i + i * ld];
  }
}

bool DenseQpSolver::most_violated(ActiveConstraint& violated) noexcept {
  double worst = settings_.primal_tolerance;
  bool found = false;
  const double* x = x_.data();
  const double* lb = lb_.data();
  const double* ub = ub_.data();
  for (int i = 0; i < n_; ++i) {
    if (bound_state_[static_cast<std::size_t>(i)] != ConstraintKind::none) continue;
    const double below = lb[i] - x[i];
    const double above = x[i] - ub[i];
    if (below > worst) {
      worst = below;
      violated = ActiveConstraint{i, ConstraintKind::lower};
      found = true;
    } else if (above > worst) {
      worst = above;
      violated = ActiveConstraint{i, ConstraintKind::upper};
      found = true;
    }
  }
  const double* b = b_.data();
  double* ax = ax_.data();
  multiply_transposed(at_.data(), n_max_, n_, m_, x, ax);
  for (int j = 0; j < m_; ++j) {
    if (row_active_[static_cast<std::size_t>(j)] != 0) continue;
    const double excess = (ax[j] - b[j]) * inv_row_norm_[j];
    if (excess > worst) {
      worst = excess;
      violated = ActiveConstraint{j, ConstraintKind::row};
      found = true;
    }
  }
  return found;
}

QpStatus DenseQpSolver::run_dual_iterations() noexcept {
  const int max_iterations = settings_.max_iterations;
  // Start from a dual-feasible point: drop inherited constraints with negative multipliers.
  for (;;) {
    solve_working_set();
    int worst = -1;
    double most_negative = -settings_.dual_tolerance;
    for (int k = 0; k < q_; ++k) {
      if (active_[static_cast<std::size_t>(k)].kind == ConstraintKind::fixed) continue;
      if (u_[k] < most_negative) {
        most_negative = u_[k];
        worst = k;
      }
    }
    if (worst < 0) break;
    if (iterations_ >= max_iterations) return QpStatus::iteration_limit;
    drop_constraint(worst);
    ++iterations_;
  }
  for (int k = 0; k < q_; ++k) {
    if (active_[static_cast<std::size_t>(k)].kind != ConstraintKind::fixed) {
      u_[k] = std::max(u_[k], 0.0);
    }
  }

  const Eigen::Index ld = n_max_;
  ActiveConstraint p;
  bool closed_form = true;  // x and u were just computed from the working set, not accumulated
  for (;;) {
    if (!most_violated(p)) {
      if (closed_form) return QpStatus::optimal;
      // The accumulated steps drift (active rows stop holding exactly, stationarity degrades on
      // ill-conditioned H): recompute x and u from the final working set and check once more.
      solve_working_set();
      for (int k = 0; k < q_; ++k) {
        if (active_[static_cast<std::size_t>(k)].kind != ConstraintKind::fixed) {
          u_[k] = std::max(u_[k], 0.0);
        }
      }
      closed_form = true;
      continue;
    }
    closed_form = false;
    u_[q_] = 0.0;  // multiplier of p, grows with the step
    const double c_p = rhs(p);
    for (;;) {
      if (iterations_ >= max_iterations) return QpStatus::iteration_limit;
      compute_d(p);
      const double* d = d_.data();
      const double d1_norm2 = dot(d, d, q_);
      const double d2_norm2 = dot(d + q_, d + q_, n_ - q_);
      const bool dependent = !(d2_norm2 > kDependencyTolerance * kDependencyTolerance *
                                              (d1_norm2 + d2_norm2));
      // Dual direction r = R⁻¹ d₁ (back substitution).
      double* rd = rdir_.data();
      const double* r = r_.data();
      double r_max = 0.0;
      for (int i = q_ - 1; i >= 0; --i) {
        double sum = d[i];
        for (int k = i + 1; k < q_; ++k) sum -= r[i + k * ld] * rd[k];
        rd[i] = sum / r[i + i * ld];
        r_max = std::max(r_max, std::abs(rd[i]));
      }
      double t1 = kInf;
      int blocking = -1;
      const double r_floor = kDualDirectionTolerance * r_max;
      for (int k = 0; k < q_; ++k) {
        const bool fixed = active_[static_cast<std::size_t>(k)].kind == ConstraintKind::fixed;
        if (fixed || rd[k] <= r_floor) continue;
        const double ratio = u_[k] / rd[k];
        if (ratio < t1) {
          t1 = ratio;
          blocking = k;
        }
      }
      const double slack = c_p - normal_dot_x(p);
      if (slack >= 0.0) break;  // rounding in partial steps satisfied p: pick again
      const double t2 = dependent ? kInf : -slack / d2_norm2;
      const double t = std::min(t1, t2);
      if (t == kInf) return QpStatus::infeasible;
      ++iterations_;
      double* j2d2 = z_.data();  // J₂ d₂ = -z, reused by the Householder update
      if (!dependent) {
        multiply(j_.data() + q_ * ld, ld, n_, n_ - q_, d + q_, j2d2);
        double* x = x_.data();
        for (int i = 0; i < n_; ++i) x[i] -= t * j2d2[i];
      }
      for (int k = 0; k < q_; ++k) u_[k] -= t * rd[k];
      u_[q_] += t;
      if (t2 <= t1) {
        add_constraint(p, u_[q_], false, j2d2);
        if (p.kind == ConstraintKind::lower) x_[p.index] = lb_[p.index];
        if (p.kind == ConstraintKind::upper) x_[p.index] = ub_[p.index];
        break;
      }
      u_[blocking] = 0.0;
      drop_constraint(blocking);
    }
  }
}

void DenseQpSolver::finish() noexcept {
  // Never beyond the box, whatever the status: clip, and pin active bounds exactly.
  for (int i = 0; i < n_; ++i) {
    const double lo = lb_[i];
    const double hi = ub_[i];
    switch (bound_state_[static_cast<std::size_t>(i)]) {
      case ConstraintKind::lower:
      case ConstraintKind::fixed:
        x_[i] = lo;
        break;
      case ConstraintKind::upper:
        x_[i] = hi;
        break;
      default:
        x_[i] = clip(x_[i], lo, hi);
        break;
    }
    mu_[i] = 0.0;
  }
  for (int j = 0; j < m_; ++j) lambda_[j] = 0.0;
  for (int k = 0; k < q_; ++k) {
    const ActiveConstraint c = active_[static_cast<std::size_t>(k)];
    const double u = u_[k];
    switch (c.kind) {
      case ConstraintKind::row:
        lambda_[c.index] = std::max(u, 0.0);
        break;
      case ConstraintKind::lower:
        mu_[c.index] = -std::max(u, 0.0);
        break;
      case ConstraintKind::upper:
        mu_[c.index] = std::max(u, 0.0);
        break;
      case ConstraintKind::fixed:
        mu_[c.index] = u;
        break;
      case ConstraintKind::none:
        break;
    }
  }
}

void DenseQpSolver::finish_fallback(const QpProblemView& problem, bool box_usable) noexcept {
  for (int i = 0; i < n_; ++i) {
    double v = 0.0;
    if (box_usable) {
      const double lo = problem.lb[i];
      const double hi = problem.ub[i];
      if (std::isfinite(lo)) v = std::max(v, lo);
      if (std::isfinite(hi)) v = std::min(v, hi);
    }
    x_[i] = v;
    mu_[i] = 0.0;
  }
  for (int j = 0; j < m_; ++j) lambda_[j] = 0.0;
  reset_working_set();
  working_valid_ = false;
  if (status_ == QpStatus::invalid_input) {
    data_valid_ = false;
    factor_valid_ = false;
    a_valid_ = false;
  }
}

double DenseQpSolver::objective() const noexcept {
  if (!data_valid_) return kNaN;
  const Eigen::Index ld = n_max_;
  const double* x = x_.data();
  double objective = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double* hi = h_.data() + i * ld;
    double sum = 0.5 * hi[i] * x[i];
    for (int k = i + 1; k < n_; ++k) sum += hi[k] * x[k];
    objective += x[i] * (sum + f_[i]);
  }
  return objective;
}

double DenseQpSolver::max_violation() const noexcept {
  if (!data_valid_) return kNaN;
  const Eigen::Index ld = n_max_;
  const double* x = x_.data();
  double violation = 0.0;
  for (int i = 0; i < n_; ++i) {
    violation = std::max(violation, lb_[i] - x[i]);
    violation = std::max(violation, x[i] - ub_[i]);
  }
  for (int j = 0; j < m_; ++j) {
    const double ax = dot(at_.data() + j * ld, x, n_);
    violation = std::max(violation, ax - b_[j]);
  }
  return violation;
}

}  // namespace mvp
