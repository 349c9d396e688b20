#pragma once
// Dense, allocation-free, warm-startable QP solver for the small strictly convex problems of thruster
// allocation.
//
// Problem (n variables, m general inequalities):
//
//     minimise    ½ xᵀ H x + fᵀ x
//     subject to  lb ≤ x ≤ ub          box; lb_i = ub_i fixes x_i; lb_i = -inf / ub_i = +inf allowed
//                 A x ≤ b              m rows, m may be 0
//
// H must be symmetric positive definite (the caller adds a small ridge to a semidefinite H); only its
// lower triangle (i >= j) is read, checked and compared. Solution x* with multipliers λ ≥ 0 (rows)
// and μ (box, signed) satisfies
//
//     H x* + f + Aᵀ λ + μ = 0,   λ_j (b - A x*)_j = 0,   μ_i > 0 only at x_i = ub_i, μ_i < 0 only at lb_i.
//
// Algorithm: the dual active-set method of Goldfarb and Idnani [GI]. With H = L Lᵀ (Cholesky) and the
// active normals N (one column per active constraint, written nᵀx ≤ c), the solver keeps
//     J = L⁻ᵀ Q  and  R upper triangular,  with  L⁻¹ N = Q [R; 0],   so  Jᵀ H J = I,  Nᵀ J = [Rᵀ 0].
// Each iteration starts from a point that is optimal for its working set with multipliers u ≥ 0 (dual
// feasible), picks the most violated constraint p (slack scaled by the row norm), and moves along
//     d = Jᵀ n_p,  primal direction z = -J₂ d₂,  dual direction r = R⁻¹ d₁,
// with step t = min(full step -s_p/|d₂|², largest step keeping u - t r ≥ 0). A full step adds p: one
// Householder reflection maps d₂ onto its first axis and is applied to J₂ as a rank-one update
// (J₂ v is J₂ d₂ = -z, already computed for the step, plus one column: O(2 n (n-q))); a partial step
// drops the blocking constraint (Givens rotations restore R to triangular: O(n (q-k))) and retries p.
// If p is linearly dependent on the working set (|d₂| ≤ 1e-10 |d|) the step is dual only; if then
// nothing blocks, the dual is unbounded and the problem is infeasible. When no constraint is violated,
// x and u are recomputed in closed form from J, R (below) to remove the drift of the accumulated
// steps, and checked once more. The dual objective grows monotonically, so the method is finite in
// exact arithmetic; every iterate is dual feasible and the first primal-feasible one is optimal.
//
// Box constraints are native, not 2n general rows: their normals are ±e_i, so d = ±(row i of J) is a
// copy instead of an O(n²) product, their slacks cost O(1), and an active bound simply pins x_i to the
// bound. A fixed variable (lb_i = ub_i) is an equality constraint that enters the working set first
// and is never dropped (its multiplier has free sign).
//
// Factorisation reuse: the solver keeps a copy of H and A. A solve whose H equals (exactly) the stored
// one reuses L⁻ᵀ (no Cholesky); one whose H and A both equal the stored ones also reuses J and R for
// the previous working set, so a warm start costs O(n²) before the first iteration. Changing only
// f, b, lb, ub (the common allocation case: a new desired wrench each cycle) therefore never
// refactorises. No flag is needed: the comparison (bitwise, lower triangle of H and all of A) costs
// O(n²/2 + m n).
//
// Warm start (solve(..., warm_start = true)), as in DAQP [ADA] and qpOASES: the working set of the
// previous solve (fixed variables first, then its inequalities, skipping any that became invalid or
// linearly dependent) is taken as the initial working set; the equality-constrained problem on it is
// solved in closed form,
//     x = J [R⁻ᵀ c_W ; -J₂ᵀ f],   u = -R⁻¹ (R⁻ᵀ c_W + J₁ᵀ f),
// and constraints with negative multipliers are dropped one at a time (each drop counted as an
// iteration) until u ≥ 0; the GI iteration then continues from that dual-feasible point. If the old
// working set is useless it degenerates into a cold start; it is never wrong, only slower.
//
// Complexity: Cholesky + triangular inverse n³/3 flops (only when H changes); per iteration
// O(n² + m n) (the scan of all m rows dominates once m > n); memory O(n_max² + n_max m_max), all
// allocated in the constructor. solve() allocates nothing and throws nothing.
//
// Guarantees on return (every status; solution() always belongs to this call):
//   optimal          KKT conditions hold to the tolerances; x satisfies the box exactly (x is clipped
//                    to it, active bounds hold with equality) and A x ≤ b + primal_tolerance·|a_j|.
//                    After pinning the active bounds, one step of iterative refinement on the
//                    working set keeps the active rows exact even on ill-conditioned H (κ ~ 1e9).
//   iteration_limit  x is the last (dual-feasible) iterate clipped to the box: lb ≤ x ≤ ub holds
//                    exactly, but the general rows A x ≤ b may be violated (max_violation() says by
//                    how much). The working set is kept, so a warm-started next call continues.
//   infeasible       lb_i > ub_i for some i, or the dual is unbounded (contradictory constraints).
//                    x_i = min(max(0, lb_i), ub_i) (the box projection of 0 when the box is not
//                    empty); multipliers are zero; the warm-start set is cleared.
//   invalid_input    sizes out of capacity or inconsistent, NaN/Inf in H, f, A, b, NaN in lb/ub,
//                    lb_i = +inf or ub_i = -inf, or H not numerically positive definite. x is the box
//                    projection of 0 (only the finite bounds are used), or 0 (of length H.rows()
//                    clamped to [0, max_variables]) when the sizes are wrong;
//                    objective() and max_violation() are NaN; warm-start and factor caches are cleared.
//
// References:
//   [GI]  D. Goldfarb, A. Idnani, "A numerically stable dual method for solving strictly convex
//         quadratic programs", Mathematical Programming 27 (1983) 1–33.
//   [ADA] D. Arnström, A. Bemporad, D. Axehill, "A dual active-set solver for embedded quadratic
//         programming using recursive LDLᵀ updates", IEEE Trans. Automatic Control 67(8) (2022).
//   [NW]  J. Nocedal, S. J. Wright, Numerical Optimization, 2nd ed., Springer 2006, ch. 16.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "mvp/core/types.hpp"

namespace mvp {

/// Solver settings, validated by the DenseQpSolver constructor.
struct QpSettings {
  /// Cap on active-set changes (additions + drops) per solve; >= 1.
  int max_iterations = 200;
  /// A constraint is violated when its slack, divided by the norm of its row, is below
  /// -primal_tolerance (bounds: row norm 1). Finite, >= 0.
  double primal_tolerance = 1e-10;
  /// Warm start: an inherited multiplier below -dual_tolerance is dropped. Finite, >= 0.
  double dual_tolerance = 1e-12;
};

/// Outcome of DenseQpSolver::solve (see the guarantees at the top of this header).
enum class QpStatus : std::uint8_t { optimal, iteration_limit, infeasible, invalid_input };

/// "optimal", "iteration_limit", "infeasible", "invalid_input".
const char* to_string(QpStatus status) noexcept;

/// Views of one problem: n = H.rows() variables, m = A.rows() inequalities. Binding a column-major
/// Eigen matrix / vector (or a block of one, or a fixed-size one) copies nothing; an expression of
/// another layout makes Ref copy it when the view is built (outside solve()). With m = 0, A may be
/// 0×n or 0×0 and b empty.
struct QpProblemView {
  Eigen::Ref<const Eigen::MatrixXd> H;   ///< n×n, symmetric positive definite (lower triangle read)
  Eigen::Ref<const Eigen::VectorXd> f;   ///< n
  Eigen::Ref<const Eigen::VectorXd> lb;  ///< n, -inf allowed
  Eigen::Ref<const Eigen::VectorXd> ub;  ///< n, +inf allowed, lb_i <= ub_i
  Eigen::Ref<const Eigen::MatrixXd> A;   ///< m×n
  Eigen::Ref<const Eigen::VectorXd> b;   ///< m
};

/// Dense Goldfarb–Idnani dual active-set QP solver with native box constraints and warm start.
/// All workspace is sized in the constructor for up to max_variables and max_inequalities;
/// solve() then allocates nothing. Not thread-safe: one solver per thread.
class DenseQpSolver {
 public:
  /// Throws InputError (a std::invalid_argument), e.g. "max_variables = -1: must be >= 1".
  DenseQpSolver(int max_variables, int max_inequalities, QpSettings settings = {});

  /// Solves the problem; warm_start = true starts from the previous working set. Never throws,
  /// never allocates; the result is read through the accessors below.
  QpStatus solve(const QpProblemView& problem, bool warm_start = true) noexcept;

  /// Forgets the working set (the next solve is a cold start); keeps the factorisation of H.
  void reset_warm_start() noexcept;

  /// x of the last solve (length n of that call).
  Eigen::VectorBlock<const Eigen::VectorXd> solution() const noexcept { return x_.head(n_); }
  /// λ ≥ 0 of the rows of A (length m); zero unless optimal or iteration_limit.
  Eigen::VectorBlock<const Eigen::VectorXd> inequality_multipliers() const noexcept {
    return lambda_.head(m_);
  }
  /// μ of the box (length n): μ_i > 0 at an active upper bound, < 0 at an active lower bound, any
  /// sign for a fixed variable; so that H x + f + Aᵀλ + μ = 0 at the optimum.
  Eigen::VectorBlock<const Eigen::VectorXd> bound_multipliers() const noexcept {
    return mu_.head(n_);
  }
  QpStatus status() const noexcept { return status_; }
  /// Active-set changes made by the last solve (0: the warm-start working set was already optimal).
  int iterations() const noexcept { return iterations_; }
  /// ½ xᵀHx + fᵀx at solution() (NaN after invalid_input). Computed on request, O(n²).
  double objective() const noexcept;
  /// max(0, max_j (A x - b)_j, max_i (lb - x)_i, max_i (x - ub)_i) at solution() (NaN after
  /// invalid_input). Computed on request, O(m n).
  double max_violation() const noexcept;
  /// Size of the final working set (active bounds, fixed variables and rows).
  int active_set_size() const noexcept { return q_; }
  /// Whether the last solve reused the stored factorisation of H (H unchanged since the last solve).
  bool reused_factorization() const noexcept { return reused_factorization_; }
  int num_variables() const noexcept { return n_; }
  int num_inequalities() const noexcept { return m_; }
  int max_variables() const noexcept { return n_max_; }
  int max_inequalities() const noexcept { return m_max_; }
  const QpSettings& settings() const noexcept { return settings_; }

 private:
  enum class ConstraintKind : std::uint8_t { none, row, lower, upper, fixed };
  struct ActiveConstraint {
    int index = 0;
    ConstraintKind kind = ConstraintKind::none;
  };

  bool load_problem(const QpProblemView& problem, bool& h_changed, bool& a_changed) noexcept;
  bool factorize() noexcept;
  void build_working_set(bool warm_start) noexcept;
  void reset_working_set() noexcept;
  double rhs(ActiveConstraint c) const noexcept;
  double normal_dot_x(ActiveConstraint c) const noexcept;
  void compute_d(ActiveConstraint c) noexcept;
  bool add_constraint(ActiveConstraint c, double multiplier, bool check_dependency,
                      const double* j2_d2) noexcept;
  void drop_constraint(int position) noexcept;
  void solve_working_set() noexcept;
  bool most_violated(ActiveConstraint& violated) noexcept;
  QpStatus run_dual_iterations() noexcept;
  void finish() noexcept;
  void finish_fallback(const QpProblemView& problem, bool box_usable) noexcept;

  int n_max_;
  int m_max_;
  QpSettings settings_;

  // Last call.
  int n_ = 0;
  int m_ = 0;
  QpStatus status_ = QpStatus::invalid_input;
  int iterations_ = 0;
  bool reused_factorization_ = false;
  bool data_valid_ = false;  // h_, at_, f_, lb_, ub_, b_ hold this call's problem

  // Caches: copies of H and Aᵀ, the factor L⁻ᵀ of the copy, and J, R of the working set.
  int cache_n_ = -1;
  int cache_m_ = -1;
  bool factor_valid_ = false;   // h_, j0_ hold H and L⁻ᵀ for cache_n_
  bool a_valid_ = false;        // at_, inv_row_norm_ hold Aᵀ for cache_n_, cache_m_
  bool working_valid_ = false;  // j_, r_, active_ are consistent with h_, at_ and warm-startable

  Eigen::MatrixXd h_;   // n_max × n_max, copy of H
  Eigen::MatrixXd at_;  // n_max × m_max, column j = row j of A (contiguous for dot products)
  Eigen::MatrixXd l_;   // n_max × n_max, Cholesky scratch
  Eigen::MatrixXd j0_;  // n_max × n_max, L⁻ᵀ (upper triangular)
  Eigen::MatrixXd j_;   // n_max × n_max, J for the working set
  Eigen::MatrixXd r_;   // n_max × n_max, R (q × q upper triangular used)
  Eigen::VectorXd inv_row_norm_;  // m_max
  Eigen::VectorXd f_;       // n_max, copies of this call's f, lb, ub, b (contiguous, unaliased)
  Eigen::VectorXd lb_;      // n_max
  Eigen::VectorXd ub_;      // n_max
  Eigen::VectorXd b_;       // m_max
  Eigen::VectorXd ax_;      // m_max, A x during the scan
  Eigen::VectorXd x_;       // n_max
  Eigen::VectorXd u_;       // n_max + 1, multipliers of the working set
  Eigen::VectorXd d_;       // n_max
  Eigen::VectorXd z_;       // n_max
  Eigen::VectorXd rdir_;    // n_max, r = R⁻¹ d₁
  Eigen::VectorXd y_;       // n_max
  Eigen::VectorXd lambda_;  // m_max
  Eigen::VectorXd mu_;      // n_max
  std::vector<ActiveConstraint> active_;  // n_max, working set in order of R's columns
  std::vector<ActiveConstraint> saved_;   // n_max, previous working set while rebuilding
  std::vector<ConstraintKind> bound_state_;  // n_max, active bound of each variable
  std::vector<std::uint8_t> row_active_;     // m_max
  int q_ = 0;  // working-set size
};

}  // namespace mvp
