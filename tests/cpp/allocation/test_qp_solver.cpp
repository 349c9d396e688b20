// Tests of the dense dual active-set QP solver (mvp/allocation/qp_solver.hpp).
//
// Property tests over seeded random feasible problems check the KKT conditions of every solution and
// compare its objective with two independent references written here: a Mehrotra primal-dual
// interior-point method (all sizes) and an enumeration of all active sets (tiny sizes).

#include "mvp/allocation/qp_solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Problem {
  MatrixXd H;
  VectorXd f;
  VectorXd lb;
  VectorXd ub;
  MatrixXd A;
  VectorXd b;
  QpProblemView view() const { return QpProblemView{H, f, lb, ub, A, b}; }
  int n() const { return static_cast<int>(H.rows()); }
  int m() const { return static_cast<int>(A.rows()); }
};

// What a random problem looks like. Every problem is feasible by construction: the box and the rows
// are built around a point x0 that satisfies them all.
struct Shape {
  int n = 4;
  int m = 0;
  double ridge = 1e-3;           // H = QᵀQ + ridge·I
  int rank = -1;                 // rows of Q (-1: n); < n makes H only PD thanks to the ridge
  bool duplicate_columns = false;  // pairs of identical columns in Q (twin thrusters)
  double p_fixed = 0.05;         // probability that lb_i = ub_i
  double p_infinite = 0.1;       // probability of each infinite bound
  double p_tight_bound = 0.1;    // probability that a bound passes through x0 (degenerate)
  double p_tight_row = 0.2;      // probability that a row passes through x0 (degenerate)
  double p_duplicate_row = 0.1;  // probability that a row copies (a multiple of) an earlier one
  double f_scale = 3.0;
};

class Generator {
 public:
  explicit Generator(unsigned seed) : rng_(seed) {}

  double normal() { return normal_(rng_); }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }

  Problem make(const Shape& shape) {
    const int n = shape.n;
    const int m = shape.m;
    const int rank = shape.rank < 0 ? n : shape.rank;
    Problem p;
    MatrixXd q(rank, n);
    for (int i = 0; i < rank; ++i) {
      for (int j = 0; j < n; ++j) q(i, j) = normal();
    }
    if (shape.duplicate_columns) {
      for (int j = 1; j < n; j += 2) q.col(j) = q.col(j - 1);
    }
    p.H = q.transpose() * q + shape.ridge * MatrixXd::Identity(n, n);
    p.f.resize(n);
    for (int i = 0; i < n; ++i) p.f[i] = shape.f_scale * normal();
    VectorXd x0(n);
    for (int i = 0; i < n; ++i) x0[i] = uniform(-1.0, 1.0);
    p.lb.resize(n);
    p.ub.resize(n);
    for (int i = 0; i < n; ++i) {
      if (chance(shape.p_fixed)) {
        p.lb[i] = p.ub[i] = x0[i];
        continue;
      }
      p.lb[i] = chance(shape.p_infinite) ? -kInf
                : chance(shape.p_tight_bound) ? x0[i]
                                              : x0[i] - uniform(0.0, 1.0);
      p.ub[i] = chance(shape.p_infinite) ? kInf
                : chance(shape.p_tight_bound) ? x0[i]
                                              : x0[i] + uniform(0.0, 1.0);
      if (p.lb[i] == p.ub[i]) p.ub[i] += 0.5;  // keep the fixed share as asked
    }
    p.A.resize(m, n);
    p.b.resize(m);
    for (int j = 0; j < m; ++j) {
      if (j > 0 && chance(shape.p_duplicate_row)) {
        const int k = static_cast<int>(uniform(0.0, static_cast<double>(j)));
        const double scale = chance(0.5) ? 1.0 : uniform(0.5, 2.0);
        p.A.row(j) = scale * p.A.row(k);
        p.b[j] = chance(0.5) ? scale * p.b[k] : p.A.row(j).dot(x0) + uniform(0.0, 0.5);
        continue;
      }
      for (int i = 0; i < n; ++i) p.A(j, i) = normal();
      p.b[j] = p.A.row(j).dot(x0) + (chance(shape.p_tight_row) ? 0.0 : uniform(0.0, 1.0));
    }
    return p;
  }

 private:
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

double objective_of(const Problem& p, const VectorXd& x) {
  return 0.5 * x.dot(p.H * x) + p.f.dot(x);
}

double max_violation_of(const Problem& p, const VectorXd& x) {
  double v = 0.0;
  for (int i = 0; i < p.n(); ++i) v = std::max({v, p.lb[i] - x[i], x[i] - p.ub[i]});
  if (p.m() > 0) v = std::max(v, (p.A * x - p.b).maxCoeff());
  return v;
}

bool within_box(const Problem& p, const VectorXd& x) {
  for (int i = 0; i < p.n(); ++i) {
    if (!(x[i] >= p.lb[i] && x[i] <= p.ub[i])) return false;
  }
  return true;
}

// ---- reference 1: Mehrotra predictor-corrector interior point ---------------------------------------
// Fixed variables are substituted out; every finite bound of a free variable becomes a row of G x ≤ h.
struct Reference {
  bool converged = false;
  double objective = 0.0;
  VectorXd x;
};

Reference interior_point(const Problem& p) {
  const int n = p.n();
  std::vector<int> free_vars;
  VectorXd x_full = VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    if (p.lb[i] == p.ub[i]) {
      x_full[i] = p.lb[i];
    } else {
      free_vars.push_back(i);
    }
  }
  const int nf = static_cast<int>(free_vars.size());
  Reference ref;
  if (nf == 0) {
    ref.converged = true;
    ref.x = x_full;
    ref.objective = objective_of(p, x_full);
    return ref;
  }
  MatrixXd P(nf, nf);
  VectorXd q(nf);
  const VectorXd hx_fixed = p.H * x_full;  // only the fixed entries are nonzero
  for (int a = 0; a < nf; ++a) {
    q[a] = p.f[free_vars[a]] + hx_fixed[free_vars[a]];
    for (int c = 0; c < nf; ++c) P(a, c) = p.H(free_vars[a], free_vars[c]);
  }
  std::vector<VectorXd> rows;
  std::vector<double> rhs;
  for (int j = 0; j < p.m(); ++j) {
    VectorXd g(nf);
    for (int a = 0; a < nf; ++a) g[a] = p.A(j, free_vars[a]);
    rows.push_back(g);
    rhs.push_back(p.b[j] - p.A.row(j).dot(x_full));
  }
  for (int a = 0; a < nf; ++a) {
    const int i = free_vars[a];
    if (std::isfinite(p.ub[i])) {
      rows.push_back(VectorXd::Unit(nf, a));
      rhs.push_back(p.ub[i]);
    }
    if (std::isfinite(p.lb[i])) {
      rows.push_back(-VectorXd::Unit(nf, a));
      rhs.push_back(-p.lb[i]);
    }
  }
  const int nc = static_cast<int>(rows.size());
  VectorXd x = VectorXd::Zero(nf);
  if (nc == 0) {
    x = P.ldlt().solve(-q);
    ref.converged = true;
  } else {
    MatrixXd G(nc, nf);
    VectorXd h(nc);
    for (int k = 0; k < nc; ++k) {
      G.row(k) = rows[k].transpose();
      h[k] = rhs[k];
    }
    VectorXd s = (h - G * x).cwiseMax(1.0);
    VectorXd z = VectorXd::Ones(nc);
    const double scale = 1.0 + P.cwiseAbs().maxCoeff() + q.cwiseAbs().maxCoeff() +
                         h.cwiseAbs().maxCoeff();
    auto max_step = [](const VectorXd& v, const VectorXd& dv) {
      double alpha = 1.0;
      for (Eigen::Index k = 0; k < v.size(); ++k) {
        if (dv[k] < 0.0) alpha = std::min(alpha, -v[k] / dv[k]);
      }
      return alpha;
    };
    for (int it = 0; it < 100; ++it) {
      const VectorXd rd = P * x + q + G.transpose() * z;
      const VectorXd rp = G * x + s - h;
      const double mu = s.dot(z) / nc;
      // The dual residual stalls at rounding level on ill-conditioned H: stop on the gap.
      if (rd.lpNorm<Eigen::Infinity>() < 1e-9 * scale &&
          rp.lpNorm<Eigen::Infinity>() < 1e-12 * scale && mu < 1e-14 * scale) {
        break;
      }
      const VectorXd w = z.cwiseQuotient(s);
      const MatrixXd K = P + G.transpose() * w.asDiagonal() * G;
      const Eigen::LDLT<MatrixXd> ldlt(K);
      auto newton = [&](const VectorXd& rc, VectorXd& dx, VectorXd& ds, VectorXd& dz) {
        const VectorXd rhs_x =
            -rd + G.transpose() * (rc - z.cwiseProduct(rp)).cwiseQuotient(s);
        dx = ldlt.solve(rhs_x);
        ds = -rp - G * dx;
        dz = (-rc - z.cwiseProduct(ds)).cwiseQuotient(s);
      };
      VectorXd dx, ds, dz;
      newton(s.cwiseProduct(z), dx, ds, dz);
      const double alpha_aff = std::min(max_step(s, ds), max_step(z, dz));
      const double mu_aff = (s + alpha_aff * ds).dot(z + alpha_aff * dz) / nc;
      const double sigma = std::pow(mu_aff / mu, 3.0);
      const VectorXd rc =
          s.cwiseProduct(z) + ds.cwiseProduct(dz) - VectorXd::Constant(nc, sigma * mu);
      newton(rc, dx, ds, dz);
      const double alpha = std::min(1.0, 0.99 * std::min(max_step(s, ds), max_step(z, dz)));
      x += alpha * dx;
      s += alpha * ds;
      z += alpha * dz;
    }
    // Polish: the constraints the interior point sees as active (z > s) define an equality
    // problem whose exact solution, if primal and dual feasible, is the optimum to rounding.
    std::vector<int> active;
    for (int k = 0; k < nc; ++k) {
      if (z[k] > s[k]) active.push_back(k);
    }
    const int na = static_cast<int>(active.size());
    MatrixXd K = MatrixXd::Zero(nf + na, nf + na);
    VectorXd r(nf + na);
    K.topLeftCorner(nf, nf) = P;
    r.head(nf) = -q;
    for (int a = 0; a < na; ++a) {
      K.block(0, nf + a, nf, 1) = G.row(active[a]).transpose();
      K.block(nf + a, 0, 1, nf) = G.row(active[a]);
      r[nf + a] = h[active[a]];
    }
    const VectorXd sol = K.completeOrthogonalDecomposition().solve(r);
    const VectorXd xp = sol.head(nf);
    const bool polished_ok = (G * xp - h).maxCoeff() <= 1e-10 * scale &&
                             (na == 0 || sol.tail(na).minCoeff() >= -1e-8 * scale) &&
                             (K * sol - r).lpNorm<Eigen::Infinity>() <= 1e-9 * scale;
    const double mu = s.dot(z) / nc;
    const bool ipm_ok = mu < 1e-12 * scale &&
                        (G * x + s - h).lpNorm<Eigen::Infinity>() < 1e-10 * scale &&
                        (P * x + q + G.transpose() * z).lpNorm<Eigen::Infinity>() < 1e-8 * scale;
    if (polished_ok) x = xp;
    ref.converged = polished_ok || ipm_ok;
  }
  for (int a = 0; a < nf; ++a) x_full[free_vars[a]] = x[a];
  ref.x = x_full;
  ref.objective = objective_of(p, x_full);
  return ref;
}

// ---- reference 2: enumeration of active sets (tiny problems) ----------------------------------------
// The optimum solves the equality-constrained problem on its own active set, so it is the best
// feasible point among the minimisers of all equality-constrained subproblems.
Reference enumerate_active_sets(const Problem& p) {
  const int n = p.n();
  std::vector<VectorXd> normals;
  std::vector<double> rhs;
  std::vector<bool> equality;
  for (int i = 0; i < n; ++i) {
    if (p.lb[i] == p.ub[i]) {
      normals.push_back(VectorXd::Unit(n, i));
      rhs.push_back(p.lb[i]);
      equality.push_back(true);
      continue;
    }
    if (std::isfinite(p.ub[i])) {
      normals.push_back(VectorXd::Unit(n, i));
      rhs.push_back(p.ub[i]);
      equality.push_back(false);
    }
    if (std::isfinite(p.lb[i])) {
      normals.push_back(-VectorXd::Unit(n, i));
      rhs.push_back(-p.lb[i]);
      equality.push_back(false);
    }
  }
  for (int j = 0; j < p.m(); ++j) {
    normals.push_back(p.A.row(j).transpose());
    rhs.push_back(p.b[j]);
    equality.push_back(false);
  }
  const int nc = static_cast<int>(normals.size());
  Reference ref;
  ref.objective = kInf;
  for (long mask = 0; mask < (1L << nc); ++mask) {
    bool skip = false;
    std::vector<int> set;
    for (int k = 0; k < nc; ++k) {
      const bool in = ((mask >> k) & 1L) != 0;
      if (equality[k] && !in) skip = true;
      if (in) set.push_back(k);
    }
    if (skip || static_cast<int>(set.size()) > n + 2) continue;
    const int q = static_cast<int>(set.size());
    MatrixXd K = MatrixXd::Zero(n + q, n + q);
    VectorXd r(n + q);
    K.topLeftCorner(n, n) = p.H;
    r.head(n) = -p.f;
    for (int a = 0; a < q; ++a) {
      K.block(0, n + a, n, 1) = normals[set[a]];
      K.block(n + a, 0, 1, n) = normals[set[a]].transpose();
      r[n + a] = rhs[set[a]];
    }
    const VectorXd sol = K.completeOrthogonalDecomposition().solve(r);
    if ((K * sol - r).lpNorm<Eigen::Infinity>() > 1e-9 * (1.0 + r.lpNorm<Eigen::Infinity>())) {
      continue;  // inconsistent equality system
    }
    const VectorXd x = sol.head(n);
    if (max_violation_of(p, x) > 1e-9) continue;
    const double value = objective_of(p, x);
    if (value < ref.objective) {
      ref.objective = value;
      ref.x = x;
      ref.converged = true;
    }
  }
  return ref;
}

// ---- KKT check ---------------------------------------------------------------------------------------
::testing::AssertionResult satisfies_kkt(const Problem& p, const DenseQpSolver& solver) {
  const VectorXd x = solver.solution();
  const VectorXd lambda = solver.inequality_multipliers();
  const VectorXd mu = solver.bound_multipliers();
  if (x.size() != p.n() || lambda.size() != p.m() || mu.size() != p.n()) {
    return ::testing::AssertionFailure() << "wrong result sizes";
  }
  if (!within_box(p, x)) return ::testing::AssertionFailure() << "x outside the box";
  const double violation = max_violation_of(p, x);
  if (violation > 1e-9) return ::testing::AssertionFailure() << "primal violation " << violation;
  VectorXd residual = p.H * x + p.f + mu;
  if (p.m() > 0) residual += p.A.transpose() * lambda;
  double scale = 1.0 + p.H.cwiseAbs().maxCoeff() * x.lpNorm<Eigen::Infinity>() +
                 p.f.lpNorm<Eigen::Infinity>() + mu.lpNorm<Eigen::Infinity>();
  if (p.m() > 0) {
    scale += p.A.cwiseAbs().maxCoeff() * lambda.lpNorm<Eigen::Infinity>();
  }
  const double stationarity = residual.lpNorm<Eigen::Infinity>();
  if (stationarity > 1e-9 * scale) {
    return ::testing::AssertionFailure() << "stationarity residual " << stationarity
                                         << " (scale " << scale << ")";
  }
  for (int j = 0; j < p.m(); ++j) {
    if (lambda[j] < 0.0) return ::testing::AssertionFailure() << "lambda[" << j << "] < 0";
    const double slack = p.b[j] - p.A.row(j).dot(x);
    if (std::abs(lambda[j] * slack) > 1e-9 * scale) {
      return ::testing::AssertionFailure()
             << "complementarity row " << j << ": lambda " << lambda[j] << " slack " << slack;
    }
  }
  for (int i = 0; i < p.n(); ++i) {
    if (p.lb[i] == p.ub[i]) continue;
    if (mu[i] > 0.0 && x[i] != p.ub[i]) {
      return ::testing::AssertionFailure() << "mu[" << i << "] > 0 off the upper bound";
    }
    if (mu[i] < 0.0 && x[i] != p.lb[i]) {
      return ::testing::AssertionFailure() << "mu[" << i << "] < 0 off the lower bound";
    }
  }
  if (std::abs(solver.objective() - objective_of(p, x)) > 1e-9 * (1.0 + std::abs(solver.objective()))) {
    return ::testing::AssertionFailure() << "objective() does not match x";
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult matches_reference(const DenseQpSolver& solver, const Reference& ref) {
  if (!ref.converged) return ::testing::AssertionFailure() << "reference did not converge";
  const double tol = 1e-7 * std::max(1.0, std::abs(ref.objective));
  if (std::abs(solver.objective() - ref.objective) > tol) {
    return ::testing::AssertionFailure() << "objective " << solver.objective() << " vs reference "
                                         << ref.objective;
  }
  return ::testing::AssertionSuccess();
}

// ---- construction, names -------------------------------------------------------------------------

TEST(QpSolver, ConstructorRejectsBadSizesWithFieldNamedMessage) {
  try {
    DenseQpSolver solver(-1, 4);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "max_variables = -1: must be >= 1");
  }
  try {
    DenseQpSolver solver(4, -3);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "max_inequalities = -3: must be >= 0");
  }
  QpSettings bad;
  bad.max_iterations = 0;
  EXPECT_THROW(DenseQpSolver(4, 4, bad), std::invalid_argument);
  bad = QpSettings{};
  bad.primal_tolerance = kNaN;
  EXPECT_THROW(DenseQpSolver(4, 4, bad), std::invalid_argument);
  bad = QpSettings{};
  bad.dual_tolerance = -1.0;
  EXPECT_THROW(DenseQpSolver(4, 4, bad), std::invalid_argument);
  EXPECT_NO_THROW(DenseQpSolver(1, 0));
}

TEST(QpSolver, StatusNames) {
  EXPECT_STREQ(to_string(QpStatus::optimal), "optimal");
  EXPECT_STREQ(to_string(QpStatus::iteration_limit), "iteration_limit");
  EXPECT_STREQ(to_string(QpStatus::infeasible), "infeasible");
  EXPECT_STREQ(to_string(QpStatus::invalid_input), "invalid_input");
}

TEST(QpSolver, UnconstrainedIsNewtonStep) {
  Generator gen(7);
  Shape shape;
  shape.n = 6;
  shape.p_infinite = 1.0;
  shape.p_fixed = 0.0;
  const Problem p = gen.make(shape);
  DenseQpSolver solver(8, 0);
  ASSERT_EQ(solver.solve(p.view()), QpStatus::optimal);
  const VectorXd expected = p.H.ldlt().solve(-p.f);
  EXPECT_LT((solver.solution() - expected).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_EQ(solver.iterations(), 0);
  EXPECT_EQ(solver.active_set_size(), 0);
}

// ---- property tests over random problems -----------------------------------------------------------

struct SizeCase {
  int n;
  int m;
  int trials;
};

class QpSolverRandom : public ::testing::TestWithParam<SizeCase> {};

TEST_P(QpSolverRandom, KktHoldsAndObjectiveMatchesInteriorPoint) {
  const SizeCase size = GetParam();
  DenseQpSolver solver(size.n, std::max(size.m, 1));
  int failures = 0;
  for (int trial = 0; trial < size.trials && failures < 5; ++trial) {
    Generator gen(static_cast<unsigned>(1000 * size.n + 17 * size.m + trial));
    Shape shape;
    shape.n = size.n;
    shape.m = size.m;
    // Cycle through the degenerate variants: rank-deficient H with tiny ridge, twin columns.
    shape.ridge = (trial % 3 == 0) ? 1e-6 : (trial % 3 == 1 ? 1e-3 : 1.0);
    shape.rank = (trial % 4 == 0) ? std::max(1, size.n / 2) : -1;
    shape.duplicate_columns = (trial % 5 == 0);
    const Problem p = gen.make(shape);
    const QpStatus status = solver.solve(p.view(), trial % 2 == 0);
    const auto kkt = satisfies_kkt(p, solver);
    const auto ref = matches_reference(solver, interior_point(p));
    if (status != QpStatus::optimal || !kkt || !ref) {
      ++failures;
      ADD_FAILURE() << "n=" << size.n << " m=" << size.m << " trial " << trial << ": "
                    << to_string(status) << "; " << kkt.message() << "; " << ref.message();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Sizes, QpSolverRandom,
    ::testing::Values(SizeCase{1, 0, 200}, SizeCase{1, 2, 200}, SizeCase{2, 0, 200},
                      SizeCase{2, 3, 300}, SizeCase{4, 0, 300}, SizeCase{4, 6, 300},
                      SizeCase{6, 4, 300}, SizeCase{8, 0, 400}, SizeCase{8, 8, 400},
                      SizeCase{10, 8, 400}, SizeCase{12, 20, 300}, SizeCase{16, 16, 300},
                      SizeCase{16, 40, 200}, SizeCase{24, 10, 200}, SizeCase{32, 0, 100},
                      SizeCase{32, 64, 100}),
    [](const ::testing::TestParamInfo<SizeCase>& info) {
      return "n" + std::to_string(info.param.n) + "_m" + std::to_string(info.param.m);
    });

TEST(QpSolver, TinyProblemsMatchActiveSetEnumeration) {
  DenseQpSolver solver(3, 3);
  int failures = 0;
  int trials = 0;
  for (int n = 1; n <= 3; ++n) {
    for (int m = 0; m <= 3; ++m) {
      for (int trial = 0; trial < 150 && failures < 5; ++trial, ++trials) {
        Generator gen(static_cast<unsigned>(77 + 1000 * n + 100 * m + trial));
        Shape shape;
        shape.n = n;
        shape.m = m;
        shape.ridge = trial % 2 == 0 ? 1e-4 : 1.0;
        shape.rank = trial % 3 == 0 ? 1 : -1;
        shape.p_fixed = 0.15;
        shape.p_tight_bound = 0.2;
        shape.p_tight_row = 0.3;
        shape.p_duplicate_row = 0.2;
        const Problem p = gen.make(shape);
        const QpStatus status = solver.solve(p.view(), trial % 2 == 1);
        const auto kkt = satisfies_kkt(p, solver);
        const auto ref = matches_reference(solver, enumerate_active_sets(p));
        if (status != QpStatus::optimal || !kkt || !ref) {
          ++failures;
          ADD_FAILURE() << "n=" << n << " m=" << m << " trial " << trial << ": "
                        << to_string(status) << "; " << kkt.message() << "; " << ref.message();
        }
      }
    }
  }
  EXPECT_EQ(trials, 3 * 4 * 150);
}

// ---- degenerate structure ------------------------------------------------------------------------

// Allocation-like: H = Bᵀ W B + ridge with twin (identical) thruster columns in B, so H is PD only
// through the ridge.
TEST(QpSolver, TwinColumnsAllocationProblems) {
  DenseQpSolver solver(12, 24);
  for (int trial = 0; trial < 300; ++trial) {
    Generator gen(static_cast<unsigned>(5000 + trial));
    const int n = 4 + trial % 9;  // 4..12 thrusters
    MatrixXd B(6, n);
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < n; ++c) B(r, c) = gen.normal();
    }
    for (int c = 1; c < n; c += 3) B.col(c) = B.col(c - 1);
    const VectorXd tau = 5.0 * VectorXd::Random(6);
    Problem p;
    const double ridge = trial % 2 == 0 ? 1e-8 : 1e-4;
    p.H = B.transpose() * B + ridge * MatrixXd::Identity(n, n);
    p.f = -B.transpose() * tau;
    p.lb = VectorXd::Constant(n, -1.0);
    p.ub = VectorXd::Constant(n, 1.0);
    const int m = trial % 4 == 0 ? 0 : 2 * (trial % 7);
    p.A.resize(m, n);
    p.b.resize(m);
    for (int j = 0; j < m; ++j) {
      for (int c = 0; c < n; ++c) p.A(j, c) = gen.normal();
      if (j % 2 == 1) p.A.row(j) = p.A.row(j - 1);  // duplicate rows
      p.b[j] = gen.uniform(0.0, 1.0);               // x = 0 is feasible
    }
    ASSERT_EQ(solver.solve(p.view(), trial % 3 != 0), QpStatus::optimal) << "trial " << trial;
    EXPECT_TRUE(satisfies_kkt(p, solver)) << "trial " << trial;
    EXPECT_TRUE(matches_reference(solver, interior_point(p))) << "trial " << trial;
  }
}

TEST(QpSolver, AllBoundsActive) {
  DenseQpSolver solver(16, 8);
  for (int trial = 0; trial < 200; ++trial) {
    Generator gen(static_cast<unsigned>(9000 + trial));
    Shape shape;
    shape.n = 1 + trial % 16;
    shape.m = trial % 2 == 0 ? 0 : 4;
    shape.p_fixed = 0.0;
    shape.p_infinite = 0.0;
    shape.ridge = 1e-2;
    Problem p = gen.make(shape);
    // A gradient far larger than the curvature pushes every variable onto a bound; loosen the rows.
    for (int i = 0; i < shape.n; ++i) p.f[i] = (gen.chance(0.5) ? 1e4 : -1e4);
    if (shape.m > 0) p.b.array() += 1e3;
    ASSERT_EQ(solver.solve(p.view(), trial % 2 == 0), QpStatus::optimal);
    EXPECT_TRUE(satisfies_kkt(p, solver));
    EXPECT_EQ(solver.active_set_size(), shape.n);
    const VectorXd x = solver.solution();
    for (int i = 0; i < shape.n; ++i) EXPECT_EQ(x[i], p.f[i] > 0 ? p.lb[i] : p.ub[i]);
  }
}

TEST(QpSolver, AllVariablesFixed) {
  DenseQpSolver solver(8, 4);
  Generator gen(31);
  Shape shape;
  shape.n = 8;
  shape.m = 4;
  shape.p_fixed = 1.0;
  const Problem p = gen.make(shape);
  ASSERT_EQ(solver.solve(p.view()), QpStatus::optimal);
  EXPECT_TRUE(satisfies_kkt(p, solver));
  for (int i = 0; i < 8; ++i) EXPECT_EQ(solver.solution()[i], p.lb[i]);
  // μ of a fixed variable balances the gradient: H x + f + μ = 0 (rows inactive or zero-λ).
  EXPECT_EQ(solver.iterations(), 0);
}

TEST(QpSolver, RedundantAndDuplicateRows) {
  DenseQpSolver solver(6, 30);
  for (int trial = 0; trial < 300; ++trial) {
    Generator gen(static_cast<unsigned>(12000 + trial));
    Shape shape;
    shape.n = 2 + trial % 5;
    shape.m = 10;
    shape.p_duplicate_row = 0.5;
    shape.p_tight_row = 0.5;
    Problem p = gen.make(shape);
    // Append rows that are sums of earlier ones (with the summed b): redundant, often active.
    const int extra = 5;
    p.A.conservativeResize(shape.m + extra, shape.n);
    p.b.conservativeResize(shape.m + extra);
    for (int k = 0; k < extra; ++k) {
      const int a = k % shape.m;
      const int c = (3 * k + 1) % shape.m;
      p.A.row(shape.m + k) = p.A.row(a) + p.A.row(c);
      p.b[shape.m + k] = p.b[a] + p.b[c];
    }
    ASSERT_EQ(solver.solve(p.view(), true), QpStatus::optimal) << "trial " << trial;
    EXPECT_TRUE(satisfies_kkt(p, solver)) << "trial " << trial;
    EXPECT_TRUE(matches_reference(solver, interior_point(p))) << "trial " << trial;
  }
}

// ---- warm start ------------------------------------------------------------------------------------

TEST(QpSolver, WarmStartFollowsSlowlyVaryingGradientWithFewerIterations) {
  const SizeCase cases[] = {{8, 0, 0}, {10, 8, 0}, {16, 16, 0}, {6, 3, 0}};
  for (const SizeCase& size : cases) {
    for (int seed = 0; seed < 10; ++seed) {
      Generator gen(static_cast<unsigned>(300 + seed + 100 * size.n));
      Shape shape;
      shape.n = size.n;
      shape.m = size.m;
      shape.f_scale = 4.0;
      Problem p = gen.make(shape);
      const VectorXd f0 = p.f;
      VectorXd direction(size.n);
      for (int i = 0; i < size.n; ++i) direction[i] = gen.normal();
      DenseQpSolver warm(size.n, size.m);
      DenseQpSolver cold(size.n, size.m);
      long warm_iterations = 0;
      long cold_iterations = 0;
      for (int step = 0; step < 200; ++step) {
        const double t = 0.02 * step;
        for (int i = 0; i < size.n; ++i) p.f[i] = f0[i] + 3.0 * std::sin(t + i) * direction[i];
        ASSERT_EQ(warm.solve(p.view(), true), QpStatus::optimal);
        ASSERT_EQ(cold.solve(p.view(), false), QpStatus::optimal);
        EXPECT_LT((warm.solution() - cold.solution()).lpNorm<Eigen::Infinity>(), 1e-9)
            << "n=" << size.n << " seed " << seed << " step " << step;
        ASSERT_TRUE(satisfies_kkt(p, warm));
        if (step > 0) {
          EXPECT_TRUE(warm.reused_factorization());
        }
        warm_iterations += warm.iterations();
        cold_iterations += cold.iterations();
      }
      EXPECT_LT(warm_iterations, cold_iterations) << "n=" << size.n << " seed " << seed;
    }
  }
}

TEST(QpSolver, WarmStartSurvivesChangingMatricesBoundsAndSizes) {
  DenseQpSolver warm(12, 12);
  DenseQpSolver cold(12, 12);
  Generator gen(4242);
  for (int step = 0; step < 600; ++step) {
    Shape shape;
    // Sizes change now and then; H and A change every 3rd step; bounds flip between fixed/free.
    shape.n = 3 + (step / 50) % 10;
    shape.m = (step / 30) % 13;
    shape.p_fixed = 0.15;
    Generator local(static_cast<unsigned>(step / 3));
    Problem p = local.make(shape);
    for (int i = 0; i < shape.n; ++i) p.f[i] += 0.3 * gen.normal();
    ASSERT_EQ(warm.solve(p.view(), true), QpStatus::optimal) << "step " << step;
    ASSERT_EQ(cold.solve(p.view(), false), QpStatus::optimal) << "step " << step;
    EXPECT_TRUE(satisfies_kkt(p, warm)) << "step " << step;
    EXPECT_NEAR(warm.objective(), cold.objective(), 1e-9 * (1.0 + std::abs(cold.objective())));
  }
}

// ---- iteration cap, invalid input, infeasibility ---------------------------------------------------

TEST(QpSolver, IterationCapKeepsTheBoxExactly) {
  int capped = 0;
  for (int trial = 0; trial < 500; ++trial) {
    Generator gen(static_cast<unsigned>(700 + trial));
    Shape shape;
    shape.n = 2 + trial % 15;
    shape.m = trial % 9;
    shape.f_scale = 10.0;
    const Problem p = gen.make(shape);
    QpSettings settings;
    settings.max_iterations = 1 + trial % 3;
    DenseQpSolver solver(16, 8, settings);
    const QpStatus status = solver.solve(p.view(), false);
    ASSERT_TRUE(status == QpStatus::optimal || status == QpStatus::iteration_limit);
    EXPECT_LE(solver.iterations(), settings.max_iterations);
    EXPECT_TRUE(within_box(p, solver.solution())) << "trial " << trial;
    EXPECT_TRUE(std::isfinite(solver.objective()));
    EXPECT_NEAR(solver.max_violation(), max_violation_of(p, solver.solution()), 1e-12);
    if (status == QpStatus::iteration_limit) {
      ++capped;
      // The same problem is solvable with the normal cap.
      DenseQpSolver full(16, 8);
      ASSERT_EQ(full.solve(p.view(), false), QpStatus::optimal);
    }
  }
  EXPECT_GT(capped, 100);
}

TEST(QpSolver, IterationCapOfOneOnABoxProblem) {
  Problem p;
  p.H = MatrixXd::Identity(4, 4);
  p.f = VectorXd::Constant(4, -10.0);  // unconstrained optimum 10: all four upper bounds bind
  p.lb = VectorXd::Constant(4, -1.0);
  p.ub = VectorXd::Constant(4, 1.0);
  p.A.resize(0, 4);
  p.b.resize(0);
  QpSettings settings;
  settings.max_iterations = 1;
  DenseQpSolver solver(4, 0, settings);
  EXPECT_EQ(solver.solve(p.view(), false), QpStatus::iteration_limit);
  EXPECT_EQ(solver.iterations(), 1);
  EXPECT_TRUE(within_box(p, solver.solution()));
  EXPECT_EQ(solver.solution(), VectorXd::Ones(4));  // clipped iterate
}

TEST(QpSolver, InvalidInputGivesBoxProjectionOfZero) {
  Generator gen(99);
  Shape shape;
  shape.n = 5;
  shape.m = 3;
  shape.p_fixed = 0.0;
  shape.p_infinite = 0.0;
  const Problem good = gen.make(shape);
  DenseQpSolver solver(5, 3);
  const VectorXd projected = VectorXd::Zero(5).cwiseMax(good.lb).cwiseMin(good.ub);
  auto expect_invalid = [&](const Problem& p, const char* what) {
    EXPECT_EQ(solver.solve(p.view(), true), QpStatus::invalid_input) << what;
    EXPECT_EQ(solver.status(), QpStatus::invalid_input);
    ASSERT_EQ(solver.solution().size(), 5) << what;
    EXPECT_EQ(VectorXd(solver.solution()), projected) << what;
    EXPECT_TRUE(std::isnan(solver.objective())) << what;
    EXPECT_EQ(solver.bound_multipliers().norm(), 0.0) << what;
    // Nothing latched: the next good problem is solved.
    EXPECT_EQ(solver.solve(good.view(), true), QpStatus::optimal) << what;
    EXPECT_TRUE(satisfies_kkt(good, solver)) << what;
  };
  for (const double bad : {kNaN, kInf, -kInf}) {
    Problem p = good;
    p.H(2, 1) = bad;  // the lower triangle is the part that is read
    expect_invalid(p, "H");
    p = good;
    p.f[3] = bad;
    expect_invalid(p, "f");
    p = good;
    p.A(2, 0) = bad;
    expect_invalid(p, "A");
    p = good;
    p.b[1] = bad;
    expect_invalid(p, "b");
  }
  Problem p = good;
  p.lb[0] = kNaN;
  EXPECT_EQ(solver.solve(p.view(), true), QpStatus::invalid_input);
  EXPECT_TRUE(within_box(good, solver.solution()));
  p = good;
  p.H(0, 0) = -1.0;  // not positive definite
  expect_invalid(p, "indefinite H");
  // Wrong sizes: x is zero of the clamped size.
  DenseQpSolver small(3, 1);
  EXPECT_EQ(small.solve(good.view(), true), QpStatus::invalid_input);  // n > capacity
  EXPECT_EQ(small.solution().size(), 3);
  EXPECT_EQ(small.solution().norm(), 0.0);
  DenseQpSolver no_rows(5, 2);
  EXPECT_EQ(no_rows.solve(good.view(), true), QpStatus::invalid_input);  // m > capacity
  EXPECT_TRUE(within_box(good, no_rows.solution()));
  p = good;
  p.f.resize(4);
  EXPECT_EQ(solver.solve(p.view(), true), QpStatus::invalid_input);
}

TEST(QpSolver, InfeasibleProblems) {
  DenseQpSolver solver(3, 2);
  Problem p;
  p.H = MatrixXd::Identity(3, 3);
  p.f = VectorXd::Ones(3);
  p.lb = VectorXd::Constant(3, -1.0);
  p.ub = VectorXd::Constant(3, 1.0);
  p.lb[1] = 0.5;
  p.A = MatrixXd::Zero(0, 3);
  p.b.resize(0);
  // lb > ub
  Problem q = p;
  q.lb[2] = 2.0;
  EXPECT_EQ(solver.solve(q.view()), QpStatus::infeasible);
  EXPECT_EQ(VectorXd(solver.solution()), Eigen::Vector3d(0.0, 0.5, 1.0));
  // a row that the box cannot meet
  q = p;
  q.A = Eigen::RowVector3d(1.0, 1.0, 1.0);
  q.b = Eigen::VectorXd::Constant(1, -5.0);
  EXPECT_EQ(solver.solve(q.view()), QpStatus::infeasible);
  EXPECT_EQ(VectorXd(solver.solution()), Eigen::Vector3d(0.0, 0.5, 0.0));
  EXPECT_TRUE(within_box(q, solver.solution()));
  // two contradictory rows
  q = p;
  q.A.resize(2, 3);
  q.A << 1.0, -1.0, 0.0, -1.0, 1.0, 0.0;
  q.b = Eigen::Vector2d(-0.5, -0.5);
  EXPECT_EQ(solver.solve(q.view()), QpStatus::infeasible);
  EXPECT_GT(solver.max_violation(), 0.0);
  // nothing latched
  EXPECT_EQ(solver.solve(p.view()), QpStatus::optimal);
  EXPECT_TRUE(satisfies_kkt(p, solver));
}

// ---- real time: no allocation, factorisation reuse -------------------------------------------------

TEST(QpSolver, AllocationCounterSeesAllocations) {
  mvp::test::AllocationCounter counter;
  {
    std::vector<int> v(10);
    MatrixXd m(10, 10);  // std::malloc, via Eigen
    v[0] = static_cast<int>(m.size());
    EXPECT_GT(v[0], 0);
  }
  EXPECT_GE(counter.count(), 2);
}

TEST(QpSolver, SolveAllocatesNothing) {
  DenseQpSolver solver(16, 16);
  std::vector<Problem> problems;
  for (int k = 0; k < 20; ++k) {
    Generator gen(static_cast<unsigned>(60 + k));
    Shape shape;
    shape.n = 1 + k % 16;
    shape.m = (3 * k) % 17;
    problems.push_back(gen.make(shape));
  }
  Problem bad = problems[3];
  bad.H(0, 0) = kNaN;
  Problem infeasible = problems[4];
  infeasible.lb[0] = infeasible.ub[0] + 1.0;
  std::vector<QpProblemView> views;
  for (const Problem& p : problems) views.push_back(p.view());
  const QpProblemView bad_view = bad.view();
  const QpProblemView infeasible_view = infeasible.view();
  long allocations = 0;
  int optimal = 0;
  {
    mvp::test::AllocationCounter counter;
    for (int round = 0; round < 3; ++round) {
      for (const QpProblemView& view : views) {
        optimal += solver.solve(view, round % 2 == 0) == QpStatus::optimal ? 1 : 0;
        optimal += solver.solve(view, true) == QpStatus::optimal ? 1 : 0;  // reuse path
      }
      solver.solve(bad_view, true);
      solver.solve(infeasible_view, true);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(optimal, 3 * 2 * 20);
}

TEST(QpSolver, ReusedFactorizationGivesTheSameAnswerAsAFreshSolver) {
  Generator gen(555);
  Shape shape;
  shape.n = 10;
  shape.m = 8;
  Problem p = gen.make(shape);
  DenseQpSolver solver(10, 8);
  ASSERT_EQ(solver.solve(p.view()), QpStatus::optimal);
  EXPECT_FALSE(solver.reused_factorization());
  for (int k = 0; k < 20; ++k) {
    p.f = 3.0 * VectorXd::Random(10);
    p.b += 0.05 * VectorXd::Random(8);
    ASSERT_EQ(solver.solve(p.view()), QpStatus::optimal);
    EXPECT_TRUE(solver.reused_factorization());
    DenseQpSolver fresh(10, 8);
    ASSERT_EQ(fresh.solve(p.view()), QpStatus::optimal);
    EXPECT_LT((solver.solution() - fresh.solution()).lpNorm<Eigen::Infinity>(), 1e-9);
  }
  p.H(3, 3) += 0.5;
  ASSERT_EQ(solver.solve(p.view()), QpStatus::optimal);
  EXPECT_FALSE(solver.reused_factorization());
  EXPECT_TRUE(satisfies_kkt(p, solver));
  solver.reset_warm_start();
  ASSERT_EQ(solver.solve(p.view()), QpStatus::optimal);
  EXPECT_TRUE(satisfies_kkt(p, solver));
}

}  // namespace
}  // namespace mvp
