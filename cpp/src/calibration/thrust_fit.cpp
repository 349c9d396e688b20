#include "mvp/calibration/thrust_fit.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <tuple>

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include "fit_support.hpp"
#include "mvp/core/error.hpp"

namespace mvp {
namespace {

constexpr int kMinBranchPoints = 4;  // a branch (and each voltage of it) needs this many samples
constexpr double kProfileLimit = 0.2;  // dead-band candidates only below 20 % of full thrust
constexpr int kProfileDegree = 8;
constexpr int kMinPieceSamples = 1;  // samples beyond the dead band in each piece
constexpr int kKnotWorst = 4;        // knot candidates: next to the 4 worst residuals,
constexpr int kKnotReach = 2;        // within 2 samples either side
constexpr double kKnotGain = 0.1;    // a knot must lower the max error by 10 %

double binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

// B_k^n(s), valid (as a polynomial) for any s.
double bernstein(int n, int k, double s) {
  return binomial(n, k) * std::pow(s, k) * std::pow(1.0 - s, n - k);
}

std::string count_text(std::size_t n, const char* what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

// One branch's samples in branch coordinates.
struct Samples {
  std::vector<double> a;  // σu ≥ 0
  std::vector<double> g;  // σF / F_s
  std::vector<double> t;  // normalised voltage
  std::vector<int> group; // index of the sample's voltage
};

// r = √w · (row · δ − y): the model is linear in the Bernstein increments.
class LinearResidual final : public ceres::CostFunction {
 public:
  LinearResidual(const double* row, int size, double target, double weight)
      : row_(row), size_(size), target_(target), scale_(std::sqrt(weight)) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(size);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    double v = -target_;
    for (int i = 0; i < size_; ++i) v += row_[i] * parameters[0][i];
    residuals[0] = scale_ * v;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      for (int i = 0; i < size_; ++i) jacobians[0][i] = scale_ * row_[i];
    }
    return true;
  }

 private:
  const double* row_;  // a row of the caller's design matrix (row-major), outlives the problem
  int size_;
  double target_;
  double scale_;
};

// All the rows in one block: r = √w ⊙ (X δ − y). For the solves without a robust loss (one
// block instead of thousands makes each Ceres iteration cheap).
class LinearBlock final : public ceres::CostFunction {
 public:
  LinearBlock(const double* x, int rows, int size, const double* y, const double* w)
      : x_(x), rows_(rows), size_(size), y_(y), w_(w) {
    set_num_residuals(rows);
    mutable_parameter_block_sizes()->push_back(size);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    for (int r = 0; r < rows_; ++r) {
      const double* row = x_ + static_cast<std::ptrdiff_t>(r) * size_;
      const double scale = std::sqrt(w_[r]);
      double v = -y_[r];
      for (int i = 0; i < size_; ++i) v += row[i] * parameters[0][i];
      residuals[r] = scale * v;
      if (jacobians != nullptr && jacobians[0] != nullptr) {
        for (int i = 0; i < size_; ++i) jacobians[0][static_cast<std::ptrdiff_t>(r) * size_ + i] = scale * row[i];
      }
    }
    return true;
  }

 private:
  const double* x_;  // the caller's row-major design matrix, y and w outlive the problem
  int rows_, size_;
  const double* y_;
  const double* w_;
};

using fit_support::make_loss;

double robust(const ceres::LossFunction* loss, double r) {
  if (loss == nullptr) return r * r;
  double rho[3];
  loss->Evaluate(r * r, rho);
  return rho[0];
}

// The surface structure a solve works on.
struct Layout {
  int n = 1, p = 0;
  double base = 0.0, extent = 1.0;
  /// Interior knots (|command|, increasing, p = 0 only) and each piece's degree; empty: one piece.
  std::vector<double> knots;
  std::vector<int> degrees;
  int pieces() const { return static_cast<int>(knots.size()) + 1; }
  int size() const {
    if (knots.empty()) return (n + 1) * (p + 1);
    return 1 + std::accumulate(degrees.begin(), degrees.end(), 0);
  }
  int index(int l, int j) const { return l * (p + 1) + j; }
  /// δ_0j: the force at the dead-band edge (≥ 0), the others are increments (≥ kMinIncrement).
  bool offset(int i) const { return knots.empty() ? i < p + 1 : i == 0; }
  double piece_lo(int q) const { return q == 0 ? base : knots[static_cast<std::size_t>(q - 1)]; }
  double piece_hi(int q) const { return q + 1 < pieces() ? knots[static_cast<std::size_t>(q)] : extent; }
};

using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void design_row(const Layout& L, double a, double t, double* row) {
  if (!L.knots.empty()) {
    // Pieces: δ₀ always counts; the increments of the pieces before a's count in full, those of
    // a's piece by the cumulative Bernstein basis at its s, later ones not at all.
    std::fill(row, row + L.size(), 0.0);
    row[0] = 1.0;
    int off = 1;
    for (int q = 0; q < L.pieces(); ++q) {
      const int d = L.degrees[static_cast<std::size_t>(q)];
      const double lo = L.piece_lo(q), hi = L.piece_hi(q);
      if (a > hi && q + 1 < L.pieces()) {
        std::fill(row + off, row + off + d, 1.0);
        off += d;
        continue;
      }
      const double s = std::clamp((a - lo) / (hi - lo), 0.0, 1.0);
      double cum = 0.0;
      for (int l = d; l >= 1; --l) {
        cum += bernstein(d, l, s);
        row[off + l - 1] = cum;
      }
      break;
    }
    return;
  }
  const double s = (a - L.base) / (L.extent - L.base);
  // Cumulative Bernstein basis Σ_{k ≥ l} B_k^n(s) (rising in s) times B_j^p(t).
  double cum = 0.0;
  for (int l = L.n; l >= 0; --l) {
    cum += bernstein(L.n, l, s);
    for (int j = 0; j <= L.p; ++j) row[L.index(l, j)] = cum * bernstein(L.p, j, t);
  }
}

Rows design(const Layout& L, const Samples& S, const std::vector<int>& idx) {
  Rows X(static_cast<Eigen::Index>(idx.size()), L.size());
  for (std::size_t r = 0; r < idx.size(); ++r) {
    const auto k = static_cast<std::size_t>(idx[r]);
    design_row(L, S.a[k], S.t[k], X.row(static_cast<Eigen::Index>(r)).data());
  }
  return X;
}

struct SolveResult {
  Eigen::VectorXd delta;
  int iterations = 0;
  std::string termination;
};

// Bounded (weighted, robust) linear least squares min Σ ρ(w_i (X δ − y)_i²), δ ≥ lower bounds.
// Ceres' projected trust-region steps crawl when many bounds are active, so the solve runs in
// active-set rounds: the increments resting on their bound with the gradient pushing into it are
// held there by a SubsetManifold and the rest re-solved, until the set no longer changes.
SolveResult solve(const Layout& L, const Rows& X, const Eigen::VectorXd& y,
                  const Eigen::VectorXd& w, const ThrustFitOptions& opt,
                  const ceres::LossFunction* loss, const Eigen::VectorXd* start = nullptr,
                  int max_rounds = 12, int max_iterations = 0) {
  if (max_iterations <= 0) max_iterations = opt.max_iterations;
  const int N = L.size();
  SolveResult out;
  Eigen::VectorXd lower(N);
  for (int i = 0; i < N; ++i) lower[i] = L.offset(i) ? 0.0 : kMinIncrement;
  if (start != nullptr) {
    out.delta = start->cwiseMax(lower);
  } else {
    out.delta = Eigen::VectorXd::Constant(N, L.knots.empty() ? 1.0 / L.n : 1.0 / (N - 1));
    for (int i = 0; i < N; ++i)
      if (L.offset(i)) out.delta[i] = 0.0;
  }
  std::vector<bool> always(static_cast<std::size_t>(N), false);  // held by the options
  if (opt.continuous_at_dead_band) {
    for (int i = 0; i < N; ++i) {
      if (!L.offset(i)) continue;
      always[static_cast<std::size_t>(i)] = true;
      out.delta[i] = 0.0;
    }
  }
  std::vector<bool> held = always;
  if (X.rows() == 0) return out;

  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = opt.max_iterations;
  so.function_tolerance = 1e-15;
  so.gradient_tolerance = 1e-15;
  so.parameter_tolerance = 1e-13;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;

  for (int round = 0; round < max_rounds; ++round) {
    ceres::Problem problem(po);
    double* x = out.delta.data();
    if (loss == nullptr) {
      if (X.rows() > 0)
        problem.AddResidualBlock(new LinearBlock(X.data(), static_cast<int>(X.rows()), N, y.data(), w.data()),
                                 nullptr, x);
    } else {
      for (Eigen::Index i = 0; i < X.rows(); ++i) {
        problem.AddResidualBlock(new LinearResidual(X.row(i).data(), N, y[i], w[i]),
                                 const_cast<ceres::LossFunction*>(loss), x);
      }
    }
    for (int i = 0; i < N; ++i) problem.SetParameterLowerBound(x, i, lower[i]);
    std::vector<int> fixed;
    for (int i = 0; i < N; ++i)
      if (held[static_cast<std::size_t>(i)]) fixed.push_back(i);
    std::unique_ptr<ceres::Manifold> subset;
    if (static_cast<int>(fixed.size()) == N) {
      problem.SetParameterBlockConstant(x);
    } else if (!fixed.empty()) {
      subset = std::make_unique<ceres::SubsetManifold>(N, fixed);
      problem.SetManifold(x, subset.get());
    }
    so.max_num_iterations = round == 0 ? std::min(max_iterations, 40) : max_iterations;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    out.iterations += static_cast<int>(summary.iterations.size());
    out.termination = summary.message;

    // Gradient of the full cost (nothing held) at the solution: the KKT test of the active set.
    problem.SetParameterBlockVariable(x);
    problem.SetManifold(x, nullptr);
    double cost = 0.0;
    std::vector<double> gradient;
    ceres::Problem::EvaluateOptions eo;
    eo.apply_loss_function = true;
    problem.Evaluate(eo, &cost, nullptr, &gradient, nullptr);
    const double gscale = 1e-12 * (1.0 + std::abs(cost));
    std::vector<bool> next = always;
    for (int i = 0; i < N; ++i) {
      const bool at_bound = out.delta[i] <= lower[i] * (1.0 + 1e-9) + 1e-15;
      if (at_bound && gradient[static_cast<std::size_t>(i)] >= -gscale) next[static_cast<std::size_t>(i)] = true;
    }
    if (next == held) break;
    held = next;
  }
  return out;
}

double robust_cost(const ceres::LossFunction* loss, const Eigen::VectorXd& r) {
  double c = 0.0;
  for (Eigen::Index i = 0; i < r.size(); ++i) c += robust(loss, r[i]);
  return c;
}

// Fit over samples idx with the dead-band edge of each sample given; the total robust cost
// includes the samples inside the dead band (model 0 there).
struct Evaluated {
  double cost = 0.0;
  SolveResult result;
};

Evaluated fit_with_dead_band(const Layout& L, const Samples& S, const std::vector<int>& idx,
                             const std::vector<double>& edge, const ThrustFitOptions& opt,
                             const ceres::LossFunction* loss, int max_rounds = 12,
                             int max_iterations = 0) {
  std::vector<int> out_idx;
  double inside = 0.0;
  for (int i : idx) {
    const auto k = static_cast<std::size_t>(i);
    if (S.a[k] <= edge[k]) inside += robust(loss, S.g[k]); else out_idx.push_back(i);
  }
  const Rows X = design(L, S, out_idx);
  Eigen::VectorXd y(static_cast<Eigen::Index>(out_idx.size()));
  for (std::size_t r = 0; r < out_idx.size(); ++r) y[static_cast<Eigen::Index>(r)] = S.g[static_cast<std::size_t>(out_idx[r])];
  Evaluated ev;
  ev.result = solve(L, X, y, Eigen::VectorXd::Ones(y.size()), opt, loss, nullptr, max_rounds,
                    max_iterations);
  ev.cost = inside + robust_cost(loss, X * ev.result.delta - y);
  return ev;
}

double eval_dead_band(const Eigen::VectorXd& c, double t, double extent) {
  double v = 0.0;
  for (Eigen::Index i = c.size() - 1; i >= 0; --i) v = v * t + c[i];
  return std::clamp(v, 0.0, extent * (1.0 - 1e-9));
}

double eval_branch(const ThrustBranchFit& b, double a, double t) {
  if (!b.present) return 0.0;
  const double d = eval_dead_band(b.dead_band_coefficients, t, b.extent);
  if (a <= d) return 0.0;
  if (b.pieces.size() > 1) {
    std::size_t q = 0;
    while (q + 1 < b.pieces.size() && a > b.knots[q + 1]) ++q;
    const double s = std::clamp((a - b.knots[q]) / (b.knots[q + 1] - b.knots[q]), 0.0, 1.0);
    const auto& c = b.pieces[q];
    const int n = static_cast<int>(c.size()) - 1;
    double v = 0.0;
    for (int k = 0; k <= n; ++k) v += c[static_cast<std::size_t>(k)] * bernstein(n, k, s);
    return v;
  }
  const double s = (a - b.base) / (b.extent - b.base);
  double v = 0.0;
  for (int k = 0; k <= b.degree; ++k) {
    const double bk = bernstein(b.degree, k, s);
    for (int j = 0; j <= b.degree_voltage; ++j)
      v += b.coefficients_N(k, j) * bk * bernstein(b.degree_voltage, j, t);
  }
  return v;
}

// The final fit of one layout: robust least squares over all samples, then (minimax) Lawson's
// iteratively reweighted least squares over the inliers beyond the dead band, which drives the
// weights to the Chebyshev (least max error) fit. `worst`: the largest |residual| over the
// inliers beyond the dead band (units of F_s).
struct FinalFit {
  SolveResult result;
  int outliers = 0;
  double worst = 0.0;
  std::vector<bool> inlier;  // by sample index
};

FinalFit final_fit(const Layout& L, const Samples& N, const std::vector<int>& all,
                   const std::vector<int>& outside, const std::vector<double>& edge,
                   const ThrustFitOptions& opt, const ceres::LossFunction* loss, int iterations,
                   bool quick = false) {
  FinalFit out;
  // quick (ranking knot candidates): a plain least-squares start (one residual block) instead of
  // the robust one (a block per sample).
  Evaluated ev = quick ? fit_with_dead_band(L, N, all, edge, opt, nullptr, 2, 30)
                       : fit_with_dead_band(L, N, all, edge, opt, loss);
  const Rows X = design(L, N, outside);
  Eigen::VectorXd y(X.rows());
  for (std::size_t r = 0; r < outside.size(); ++r) y[static_cast<Eigen::Index>(r)] = N.g[static_cast<std::size_t>(outside[r])];
  const Eigen::VectorXd r0 = X * ev.result.delta - y;
  Eigen::VectorXd inlier = Eigen::VectorXd::Ones(X.rows());
  if (opt.objective == ThrustObjective::minimax) {
    // Tolerance of each sample (units of F_s): relative where the force is large, absolute near
    // the dead band; the refinement minimises max |r_i| / σ_i.
    Eigen::VectorXd sigma(X.rows());
    for (Eigen::Index i = 0; i < sigma.size(); ++i)
      sigma[i] = std::clamp(opt.minimax_relative * std::abs(y[i]), 0.25 * opt.minimax_absolute,
                            opt.minimax_absolute);
    Eigen::VectorXd w(X.rows());
    for (Eigen::Index i = 0; i < w.size(); ++i) w[i] = std::abs(r0[i]) > opt.outlier_threshold ? 0.0 : 1.0;
    inlier = w;
    out.outliers = static_cast<int>((w.array() == 0.0).count());
    auto worst_of = [&](const Eigen::VectorXd& r) {
      return (r.array().abs() / sigma.array() * inlier.array()).maxCoeff();
    };
    double best = worst_of(r0);
    SolveResult best_result = ev.result;
    SolveResult cur = ev.result;
    for (int it = 0; it < iterations; ++it) {
      const Eigen::VectorXd e = ((X * cur.delta - y).array() / sigma.array()).matrix();
      Eigen::VectorXd nw = (w.array() * e.array().abs()).matrix();
      const double total = nw.sum();
      if (!(total > 0.0)) break;
      w = nw * (static_cast<double>(nw.size()) / total);
      const Eigen::VectorXd ws = (w.array() / sigma.array().square()).matrix();
      cur = solve(L, X, y, ws, opt, nullptr, &cur.delta, 2, 30);
      const double worst = worst_of(X * cur.delta - y);
      if (worst < best) {
        best = worst;
        best_result = cur;
      }
    }
    best_result.iterations += ev.result.iterations;
    ev.result = best_result;
  }
  out.result = ev.result;
  out.inlier.assign(N.a.size(), false);
  for (std::size_t r = 0; r < outside.size(); ++r)
    out.inlier[static_cast<std::size_t>(outside[r])] = inlier[static_cast<Eigen::Index>(r)] > 0.0;
  out.worst = X.rows() > 0 ? ((X * out.result.delta - y).array().abs() * inlier.array()).maxCoeff() : 0.0;
  return out;
}

// Fits one branch. `voltages` are the distinct voltages (t of group g = tg[g]).
ThrustBranchFit fit_branch(const Samples& S, double sign, double extent, int p,
                           const std::vector<double>& voltages, const std::vector<double>& tg,
                           const ThrustFitOptions& opt, const std::string& side) {
  ThrustBranchFit B;
  B.sign = sign;
  B.present = true;
  B.extent = extent;
  B.degree_voltage = p;
  B.samples = static_cast<int>(S.a.size());
  const std::size_t m = S.a.size();
  const int groups = static_cast<int>(tg.size());

  double fs = 0.0;
  for (double g : S.g) fs = std::max(fs, g);
  if (!(fs > 0.0)) {
    throw InputError("force_N (" + side + ")", "max " + format_short(fs * sign) + " N",
                     std::string("expected the force to grow away from neutral: ") +
                         (sign > 0 ? "positive for command > 0" : "negative for command < 0") +
                         " (is the force's sign, or the PWM direction, reversed?)");
  }
  B.force_scale_N = fs;
  Samples N = S;
  for (double& g : N.g) g /= fs;
  const auto loss = make_loss(opt.loss, opt.loss_scale);

  std::vector<std::vector<int>> members(static_cast<std::size_t>(groups));
  for (std::size_t i = 0; i < m; ++i) members[static_cast<std::size_t>(S.group[i])].push_back(static_cast<int>(i));

  // --- dead-band edge of each voltage: profile the robust cost over candidate edges -------------
  std::vector<double> edges(static_cast<std::size_t>(groups), 0.0);
  for (int g = 0; g < groups; ++g) {
    const auto& idx = members[static_cast<std::size_t>(g)];
    if (!opt.fit_dead_band) {
      edges[static_cast<std::size_t>(g)] = sign > 0 ? opt.dead_band_max : -opt.dead_band_min;
      continue;
    }
    std::vector<double> a_sorted;
    for (int i : idx) a_sorted.push_back(N.a[static_cast<std::size_t>(i)]);
    std::sort(a_sorted.begin(), a_sorted.end());
    a_sorted.erase(std::unique(a_sorted.begin(), a_sorted.end()), a_sorted.end());
    double a_big = extent;
    for (int i : idx)
      if (N.g[static_cast<std::size_t>(i)] >= kProfileLimit) a_big = std::min(a_big, N.a[static_cast<std::size_t>(i)]);
    std::vector<double> candidates{0.0};
    for (std::size_t k = 1; k < a_sorted.size() && a_sorted[k - 1] < a_big; ++k) {
      // Keep enough samples beyond the edge for the profile degree.
      if (a_sorted.size() - k < static_cast<std::size_t>(kMinBranchPoints)) break;
      candidates.push_back(0.5 * (a_sorted[k - 1] + a_sorted[k]));
    }
    const int n_out = static_cast<int>(a_sorted.size());
    Layout L;
    L.n = std::max(1, std::min(opt.degree > 0 ? opt.degree : kProfileDegree, n_out - 2));
    L.p = 0;
    L.extent = extent;
    double best = std::numeric_limits<double>::infinity();
    Samples one = N;
    for (std::size_t i = 0; i < m; ++i) one.t[i] = 0.0;
    for (double c : candidates) {
      L.base = c;
      std::vector<double> e(m, c);
      // Ranking the candidates needs no tight solve.
      const Evaluated ev = fit_with_dead_band(L, one, idx, e, opt, loss.get(), 2, 30);
      if (ev.cost < best * (1.0 - 1e-9)) {
        best = ev.cost;
        edges[static_cast<std::size_t>(g)] = c;
      }
    }
  }
  B.dead_band_voltages_V = voltages;
  B.dead_band_estimates = edges;

  // --- d(t): least squares over the voltages -----------------------------------------------------
  const int q = std::max(0, std::min(opt.dead_band_degree_voltage, groups - 1));
  {
    Eigen::MatrixXd A(groups, q + 1);
    Eigen::VectorXd y(groups);
    for (int g = 0; g < groups; ++g) {
      for (int i = 0; i <= q; ++i) A(g, i) = std::pow(tg[static_cast<std::size_t>(g)], i);
      y[g] = edges[static_cast<std::size_t>(g)];
    }
    B.dead_band_coefficients = A.colPivHouseholderQr().solve(y);
  }
  double base = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 100; ++k) base = std::min(base, eval_dead_band(B.dead_band_coefficients, k / 100.0, extent));
  for (int g = 0; g < groups; ++g)
    base = std::min(base, eval_dead_band(B.dead_band_coefficients, tg[static_cast<std::size_t>(g)], extent));
  const double from = sign > 0 ? opt.monotone_from_forward : opt.monotone_from_reverse;
  if (std::isfinite(from)) base = std::min(base, from);
  B.base = std::max(0.0, base);

  std::vector<double> edge(m);
  std::vector<int> outside;
  for (std::size_t i = 0; i < m; ++i) {
    edge[i] = eval_dead_band(B.dead_band_coefficients, N.t[i], extent);
    if (N.a[i] > edge[i]) outside.push_back(static_cast<int>(i));
  }
  const int n_outside = static_cast<int>(outside.size());
  if (n_outside < kMinBranchPoints) {
    throw InputError("data (" + side + ")", count_text(static_cast<std::size_t>(n_outside), "point") +
                         " beyond the dead band",
                     "expected at least " + std::to_string(kMinBranchPoints));
  }
  // Largest degree the data can carry: parameters ≤ points − 1 (per voltage, as p + 1 slices).
  const int per_voltage = n_outside / (p + 1);
  const int cap = std::min(kMaxCurveDegree, per_voltage - 2);

  Layout L;
  L.p = p;
  L.base = B.base;
  L.extent = extent;
  std::vector<int> all(m);
  std::iota(all.begin(), all.end(), 0);

  if (opt.degree > 0) {
    if (opt.degree > cap) {
      throw InputError("options.degree", std::to_string(opt.degree),
                       "expected at most " + std::to_string(std::max(cap, 0)) + " for " +
                           count_text(static_cast<std::size_t>(n_outside), "point") + " on the " +
                           side + " branch beyond its dead band");
    }
    L.n = opt.degree;
  } else {
    // --- K-fold cross-validation of the degree (interleaved folds over the sorted samples) -------
    std::vector<int> order = outside;
    std::sort(order.begin(), order.end(), [&](int x, int y) {
      const auto a = static_cast<std::size_t>(x), b = static_cast<std::size_t>(y);
      return N.t[a] != N.t[b] ? N.t[a] < N.t[b] : N.a[a] < N.a[b];
    });
    const int folds = std::min(opt.folds, n_outside);
    const int hi = std::min(opt.max_degree, std::max(1, (per_voltage * (folds - 1)) / folds - 2));
    const int lo = std::min(std::max(1, opt.min_degree), hi);
    double best = std::numeric_limits<double>::infinity();
    for (int n = lo; n <= hi; ++n) {
      L.n = n;
      double score = 0.0;
      for (int f = 0; f < folds; ++f) {
        std::vector<int> train, held;
        for (std::size_t r = 0; r < order.size(); ++r)
          (static_cast<int>(r % static_cast<std::size_t>(folds)) == f ? held : train).push_back(order[r]);
        const Rows X = design(L, N, train);
        Eigen::VectorXd y(X.rows());
        for (std::size_t r = 0; r < train.size(); ++r) y[static_cast<Eigen::Index>(r)] = N.g[static_cast<std::size_t>(train[r])];
        const SolveResult sr = solve(L, X, y, Eigen::VectorXd::Ones(y.size()), opt, loss.get(),
                                     nullptr, 3, 60);
        const Rows H = design(L, N, held);
        const Eigen::VectorXd pred = H * sr.delta;
        for (std::size_t r = 0; r < held.size(); ++r)
          score += robust(loss.get(), pred[static_cast<Eigen::Index>(r)] - N.g[static_cast<std::size_t>(held[r])]);
      }
      score /= n_outside;
      B.cv_degrees.push_back(n);
      B.cv_scores.push_back(score);
      best = std::min(best, score);
    }
    L.n = B.cv_degrees.back();
    for (std::size_t k = 0; k < B.cv_degrees.size(); ++k) {
      if (B.cv_scores[k] <= best * (1.0 + opt.degree_tolerance)) {
        L.n = B.cv_degrees[k];
        break;
      }
    }
  }

  // --- final fit, then (single voltage) pieces where one polynomial misses the target ----------
  FinalFit best = final_fit(L, N, all, outside, edge, opt, loss.get(), opt.minimax_iterations);
  if (p == 0 && opt.max_pieces > 1) {
    std::vector<int> order = outside;  // outside samples by increasing a
    std::sort(order.begin(), order.end(), [&](int x, int y) {
      return N.a[static_cast<std::size_t>(x)] < N.a[static_cast<std::size_t>(y)];
    });
    auto degrees_for = [&](Layout& C) {  // each piece: the CV degree, capped by its samples
      C.degrees.clear();
      for (int pc = 0; pc < C.pieces(); ++pc) {
        int count = 0;
        for (int i : order) {
          const double a = N.a[static_cast<std::size_t>(i)];
          if (a > C.piece_lo(pc) && a <= C.piece_hi(pc)) ++count;
        }
        if (count < kMinPieceSamples) return false;
        C.degrees.push_back(std::clamp(count - 1, 1, L.n));
      }
      return true;
    };
    while (best.worst > opt.piece_target && L.pieces() < opt.max_pieces) {
      // Candidate knots: the midpoints between neighbouring samples next to the worst residuals.
      const Rows X = design(L, N, order);
      Eigen::VectorXd r(X.rows());
      for (Eigen::Index k = 0; k < r.size(); ++k) {
        const auto i = static_cast<std::size_t>(order[static_cast<std::size_t>(k)]);
        r[k] = best.inlier[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])]
                   ? std::abs((X.row(k) * best.result.delta)(0) - N.g[i]) : 0.0;
      }
      std::vector<int> rank(static_cast<std::size_t>(r.size()));
      std::iota(rank.begin(), rank.end(), 0);
      std::sort(rank.begin(), rank.end(), [&](int x, int y) { return r[x] > r[y]; });
      std::vector<double> candidates;
      for (std::size_t w = 0; w < rank.size() && w < static_cast<std::size_t>(kKnotWorst); ++w) {
        for (int d = -kKnotReach; d < kKnotReach; ++d) {
          const int k = rank[w] + d;
          if (k < 0 || k + 1 >= static_cast<int>(order.size())) continue;
          const double c = 0.5 * (N.a[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] +
                                  N.a[static_cast<std::size_t>(order[static_cast<std::size_t>(k + 1)])]);
          if (std::find(candidates.begin(), candidates.end(), c) == candidates.end()) candidates.push_back(c);
        }
      }
      std::sort(candidates.begin(), candidates.end());
      // Rank the candidates with a short refinement, then refine the best one fully.
      double best_score = best.worst;
      Layout chosen;
      for (double c : candidates) {
        Layout C = L;
        if (!(c > C.base && c < C.extent) ||
            std::find(C.knots.begin(), C.knots.end(), c) != C.knots.end())
          continue;
        C.knots.insert(std::upper_bound(C.knots.begin(), C.knots.end(), c), c);
        if (!degrees_for(C)) continue;
        const FinalFit f = final_fit(C, N, all, outside, edge, opt, loss.get(),
                                     opt.minimax_iterations / 8, true);
        if (f.worst < best_score) {
          best_score = f.worst;
          chosen = C;
        }
      }
      if (chosen.knots.empty()) break;
      FinalFit f = final_fit(chosen, N, all, outside, edge, opt, loss.get(), opt.minimax_iterations);
      if (!(f.worst < best.worst * (1.0 - kKnotGain))) break;  // a knot must earn its place
      L = chosen;
      best = std::move(f);
    }
  }
  Evaluated ev;
  ev.result = best.result;
  B.outliers = best.outliers;
  B.degree = L.knots.empty() ? L.n : L.degrees.front();
  B.iterations = ev.result.iterations;
  B.termination = ev.result.termination;
  if (L.knots.empty()) {
    B.coefficients_N.setZero(L.n + 1, L.p + 1);
    for (int j = 0; j <= L.p; ++j) {
      double c = 0.0;
      for (int k = 0; k <= L.n; ++k) {
        c += ev.result.delta[static_cast<std::size_t>(L.index(k, j))];
        B.coefficients_N(k, j) = c * fs;
      }
    }
    B.knots = {L.base, L.extent};
    if (L.p == 0) B.pieces = {std::vector<double>(B.coefficients_N.data(), B.coefficients_N.data() + L.n + 1)};
  } else {
    B.knots.assign(1, L.base);
    B.knots.insert(B.knots.end(), L.knots.begin(), L.knots.end());
    B.knots.push_back(L.extent);
    double c = ev.result.delta[0];
    int off = 1;
    for (int pc = 0; pc < L.pieces(); ++pc) {
      const int d = L.degrees[static_cast<std::size_t>(pc)];
      std::vector<double> piece{c * fs};
      for (int l = 0; l < d; ++l) {
        c += ev.result.delta[off + l];
        piece.push_back(c * fs);
      }
      off += d;
      B.pieces.push_back(std::move(piece));
    }
    B.coefficients_N = Eigen::Map<const Eigen::MatrixXd>(B.pieces.front().data(),
                                                         static_cast<Eigen::Index>(B.pieces.front().size()), 1);
  }
  double ss = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const double r = eval_branch(B, S.a[i], S.t[i]) - S.g[i];
    ss += r * r;
    B.max_abs_N = std::max(B.max_abs_N, std::abs(r));
  }
  B.rms_N = std::sqrt(ss / static_cast<double>(m));
  return B;
}

void check_options(const ThrustFitOptions& o) {
  auto bad = [](const std::string& key, const std::string& value, const std::string& what) {
    throw InputError("options." + key, value, what);
  };
  if (o.degree < 0 || o.degree > kMaxCurveDegree)
    bad("degree", std::to_string(o.degree), "expected 0 (cross-validation) or 1.." + std::to_string(kMaxCurveDegree));
  if (o.min_degree < 1 || o.min_degree > o.max_degree)
    bad("min_degree", std::to_string(o.min_degree), "expected 1 <= min_degree <= max_degree (" + std::to_string(o.max_degree) + ")");
  if (o.max_degree > kMaxCurveDegree)
    bad("max_degree", std::to_string(o.max_degree), "expected at most " + std::to_string(kMaxCurveDegree));
  if (o.folds < 2) bad("folds", std::to_string(o.folds), "expected at least 2");
  if (!(o.degree_tolerance >= 0.0)) bad("degree_tolerance", format_number(o.degree_tolerance), "expected >= 0");
  if (o.degree_voltage < -1 || o.degree_voltage > 6)
    bad("degree_voltage", std::to_string(o.degree_voltage), "expected -1 (automatic) or 0..6");
  if (o.dead_band_degree_voltage < 0 || o.dead_band_degree_voltage > 1)
    bad("dead_band_degree_voltage", std::to_string(o.dead_band_degree_voltage), "expected 0 or 1");
  if (!(o.loss_scale > 0.0) || !std::isfinite(o.loss_scale))
    bad("loss_scale", format_number(o.loss_scale), "expected a fraction of full thrust > 0");
  if (!(std::isfinite(o.command_min) && std::isfinite(o.command_max) && o.command_min <= 0.0 &&
        o.command_max > 0.0))
    bad("command_range", "[" + format_number(o.command_min) + ", " + format_number(o.command_max) + "]",
        "expected finite [min, max] with min <= 0 < max");
  if (!(o.outlier_threshold > 0.0)) bad("outlier_threshold", format_number(o.outlier_threshold), "expected a fraction of full thrust > 0");
  if (!(o.minimax_absolute > 0.0)) bad("minimax_absolute", format_number(o.minimax_absolute), "expected a fraction of full thrust > 0");
  if (!(o.minimax_relative > 0.0)) bad("minimax_relative", format_number(o.minimax_relative), "expected a fraction > 0");
  if (o.minimax_iterations < 0) bad("minimax_iterations", std::to_string(o.minimax_iterations), "expected >= 0");
  if (o.max_iterations < 1) bad("max_iterations", std::to_string(o.max_iterations), "expected >= 1");
  if (o.max_pieces < 1 || o.max_pieces > kMaxCurvePieces)
    bad("max_pieces", std::to_string(o.max_pieces), "expected 1.." + std::to_string(kMaxCurvePieces));
  if (!(o.piece_target > 0.0)) bad("piece_target", format_number(o.piece_target), "expected a fraction of full thrust > 0");
  for (const auto& [key, v, e] : {std::tuple<const char*, double, double>{"monotone_from_forward", o.monotone_from_forward, o.command_max},
                                   {"monotone_from_reverse", o.monotone_from_reverse, -o.command_min}}) {
    if (!std::isnan(v) && !(v >= 0.0 && v < e))
      bad(key, format_number(v), "expected NaN (the dead-band edge) or a |command| in [0, " + format_number(e) + ")");
  }
  if (!o.fit_dead_band &&
      !(o.dead_band_min <= 0.0 && o.dead_band_min > o.command_min - 1e-15 &&
        o.dead_band_max >= 0.0 && o.dead_band_max < o.command_max))
    bad("dead_band", "[" + format_number(o.dead_band_min) + ", " + format_number(o.dead_band_max) + "]",
        "expected command_min <= min <= 0 <= max < command_max");
}

}  // namespace

const char* to_string(RobustLoss loss) noexcept {
  switch (loss) {
    case RobustLoss::none: return "none";
    case RobustLoss::huber: return "huber";
    case RobustLoss::cauchy: return "cauchy";
    case RobustLoss::soft_l1: return "soft_l1";
  }
  return "?";
}

const char* to_string(ThrustObjective objective) noexcept {
  return objective == ThrustObjective::minimax ? "minimax" : "least_squares";
}

RobustLoss robust_loss_from_string(const std::string& name, const std::string& path) {
  for (RobustLoss l : {RobustLoss::none, RobustLoss::huber, RobustLoss::cauchy, RobustLoss::soft_l1})
    if (name == to_string(l)) return l;
  throw InputError(path, name, "expected one of none, huber, cauchy, soft_l1");
}

std::vector<double> bernstein_to_monomial(const std::vector<double>& b) {
  const int n = static_cast<int>(b.size()) - 1;
  std::vector<double> a(b.size(), 0.0);
  for (int m = 0; m <= n; ++m) {
    double s = 0.0;
    for (int k = 0; k <= m; ++k)
      s += ((m - k) % 2 ? -1.0 : 1.0) * binomial(m, k) * b[static_cast<std::size_t>(k)];
    a[static_cast<std::size_t>(m)] = binomial(n, m) * s;
  }
  return a;
}

std::vector<double> compose_affine(const std::vector<double>& c, double alpha, double beta) {
  std::vector<double> out{0.0};
  for (auto it = c.rbegin(); it != c.rend(); ++it) {
    // out = out · (α + β u) + c_m
    std::vector<double> next(out.size() + 1, 0.0);
    for (std::size_t i = 0; i < out.size(); ++i) {
      next[i] += alpha * out[i];
      next[i + 1] += beta * out[i];
    }
    next[0] += *it;
    out = std::move(next);
  }
  out.resize(c.empty() ? 1 : c.size());  // the leading term is exactly 0 (one multiply too many)
  return out;
}

double ThrustFit::force(double command, double voltage_V) const {
  if (!std::isfinite(command)) return 0.0;
  const double u = std::clamp(command, command_min, command_max);
  double t = 0.0;
  if (voltage_aware()) t = (voltage_V - voltage_min_V) / (voltage_max_V - voltage_min_V);
  if (u > 0.0) return eval_branch(forward, u, t);
  if (u < 0.0) return -eval_branch(reverse, -u, t);
  return 0.0;
}

std::pair<double, double> ThrustFit::dead_band(double voltage_V) const {
  double t = 0.0;
  if (voltage_aware()) t = (voltage_V - voltage_min_V) / (voltage_max_V - voltage_min_V);
  const double hi = forward.present ? eval_dead_band(forward.dead_band_coefficients, t, forward.extent) : 0.0;
  const double lo = reverse.present ? eval_dead_band(reverse.dead_band_coefficients, t, reverse.extent) : 0.0;
  return {-lo, hi};
}

ThrustCurveShape ThrustFit::shape(double voltage_V) const {
  ThrustCurveShape out;
  double t = 0.0;
  if (voltage_aware()) t = (voltage_V - voltage_min_V) / (voltage_max_V - voltage_min_V);
  // Each branch as written: its Bernstein coefficients (N) on [base, extent], the fit's own basis.
  // One piece is the slice at V, Σ_j c_kj B_j^p(t); several are the single-voltage fit's pieces.
  // Bernstein coefficients are forces that rise from the dead-band edge to full thrust, and since
  // the basis is non-negative and sums to 1, rounding each by δ moves the curve by at most max |δ|.
  auto pieces = [&](const ThrustBranchFit& b) {
    ThrustCurvePieces pc;
    if (b.pieces.size() > 1) {
      for (double k : b.knots) pc.knots.push_back(b.sign * k);
      for (const auto& piece : b.pieces) {
        pc.bernstein.emplace_back();
        for (double c : piece) pc.bernstein.back().push_back(b.sign * c);
      }
      return pc;
    }
    std::vector<double> bs(static_cast<std::size_t>(b.degree + 1), 0.0);
    for (int k = 0; k <= b.degree; ++k)
      for (int j = 0; j <= b.degree_voltage; ++j)
        bs[static_cast<std::size_t>(k)] += b.coefficients_N(k, j) * bernstein(b.degree_voltage, j, t);
    for (double& v : bs) v *= b.sign;
    pc.knots = {b.sign * b.base, b.sign * b.extent};
    pc.bernstein = {std::move(bs)};
    return pc;
  };
  if (forward.present) out.forward_pieces = pieces(forward);
  if (reverse.present) out.reverse_pieces = pieces(reverse);
  const auto db = dead_band(voltage_V);
  out.dead_band_min = db.first;
  out.dead_band_max = db.second;
  out.voltage_V = voltages_V.empty() ? kNaN : voltage_V;
  return out;
}

ThrustCurveSpec ThrustFit::spec(const std::vector<double>& voltages, double nominal_voltage_V) const {
  ThrustCurveSpec s;
  s.command_min = command_min;
  s.command_max = command_max;
  std::vector<double> vs = voltages.empty() ? voltages_V : voltages;
  if (vs.size() <= 1) {
    const double v = vs.empty() ? kNaN : vs.front();
    s.shapes.push_back(shape(v));
    if (vs.empty()) s.shapes.back().voltage_V = kNaN;
    return s;
  }
  if (vs.size() > static_cast<std::size_t>(kMaxCurveVoltages)) {
    throw InputError("voltages", std::to_string(vs.size()) + " values",
                     "expected at most " + std::to_string(kMaxCurveVoltages));
  }
  for (std::size_t i = 0; i < vs.size(); ++i) {
    if (!(std::isfinite(vs[i]) && vs[i] > 0.0) || (i > 0 && !(vs[i] > vs[i - 1]))) {
      throw InputError("voltages[" + std::to_string(i) + "]", format_number(vs[i]),
                       "expected increasing voltages > 0 V");
    }
    s.shapes.push_back(shape(vs[i]));
  }
  s.nominal_voltage_V = nominal_voltage_V;
  return s;
}

ThrustFit fit_thrust_curve(const ThrustData& data, const ThrustFitOptions& options) {
  check_options(options);
  const Eigen::Index n = data.command.size();
  if (data.force_N.size() != n) {
    throw InputError("force_N", count_text(static_cast<std::size_t>(data.force_N.size()), "value"),
                     "expected as many as command (" + std::to_string(n) + ")");
  }
  const bool has_v = data.voltage_V.size() > 0 && !data.voltage_V.array().isNaN().all();
  if (data.voltage_V.size() > 0 && data.voltage_V.size() != n) {
    throw InputError("voltage_V", count_text(static_cast<std::size_t>(data.voltage_V.size()), "value"),
                     "expected as many as command (" + std::to_string(n) + "), or none");
  }
  if (n < 2 * kMinBranchPoints) {
    throw InputError("data", count_text(static_cast<std::size_t>(n), "point"),
                     "expected at least " + std::to_string(kMinBranchPoints) +
                         " points on each side of neutral");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    if (!std::isfinite(data.command[i]))
      throw InputError("command" + at, format_number(data.command[i]), "expected a finite number");
    if (!std::isfinite(data.force_N[i]))
      throw InputError("force_N" + at, format_number(data.force_N[i]), "expected a finite number");
    if (data.command[i] < options.command_min - 1e-9 || data.command[i] > options.command_max + 1e-9)
      throw InputError("command" + at, format_number(data.command[i]),
                       "expected within the command range [" + format_number(options.command_min) +
                           ", " + format_number(options.command_max) +
                           "] (PWM: are the neutral and half-range right?)");
    if (has_v && !(std::isfinite(data.voltage_V[i]) && data.voltage_V[i] > 0.0))
      throw InputError("voltage_V" + at, format_number(data.voltage_V[i]),
                       "expected a voltage > 0 V (give every sample's voltage, or none)");
  }

  ThrustFit fit;
  fit.command_min = options.command_min;
  fit.command_max = options.command_max;
  std::vector<double> volts;
  if (has_v) {
    volts.assign(data.voltage_V.data(), data.voltage_V.data() + n);
    std::sort(volts.begin(), volts.end());
    volts.erase(std::unique(volts.begin(), volts.end()), volts.end());
    fit.voltages_V = volts;
    fit.voltage_min_V = volts.front();
    fit.voltage_max_V = volts.back();
  }
  const int nv = std::max<int>(1, static_cast<int>(volts.size()));
  std::vector<double> tg(static_cast<std::size_t>(nv), 0.0);
  for (int g = 0; g < nv && nv > 1; ++g)
    tg[static_cast<std::size_t>(g)] = (volts[static_cast<std::size_t>(g)] - volts.front()) / (volts.back() - volts.front());
  int p = 0;
  if (nv > 1) {
    p = options.degree_voltage < 0 ? std::min(2, nv - 1) : options.degree_voltage;
    if (p > nv - 1)
      throw InputError("options.degree_voltage", std::to_string(p),
                       "expected at most voltages - 1 (" + std::to_string(nv - 1) + ")");
  }

  for (double sign : {1.0, -1.0}) {
    const std::string side = sign > 0 ? "forward" : "reverse";
    const double extent = sign > 0 ? options.command_max : -options.command_min;
    ThrustBranchFit& out = sign > 0 ? fit.forward : fit.reverse;
    out.sign = sign;
    out.extent = extent;
    Samples S;
    std::vector<int> per_group(static_cast<std::size_t>(nv), 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double a = sign * data.command[i];
      if (!(a > 0.0)) continue;
      int g = 0;
      if (has_v) g = static_cast<int>(std::lower_bound(volts.begin(), volts.end(), data.voltage_V[i]) - volts.begin());
      S.a.push_back(a);
      S.g.push_back(sign * data.force_N[i]);
      S.t.push_back(tg[static_cast<std::size_t>(g)]);
      S.group.push_back(g);
      ++per_group[static_cast<std::size_t>(g)];
    }
    if (extent == 0.0) {
      if (!S.a.empty())
        throw InputError("command", count_text(S.a.size(), "sample") + " below 0",
                         "expected none: command_min is 0");
      continue;  // a one-directional thruster: no reverse branch
    }
    for (int g = 0; g < nv; ++g) {
      const int c = per_group[static_cast<std::size_t>(g)];
      if (c < kMinBranchPoints) {
        const std::string where = has_v ? " at " + format_number(volts[static_cast<std::size_t>(g)]) + " V" : "";
        throw InputError("data (" + side + where + ")",
                         count_text(static_cast<std::size_t>(c), "point") +
                             (sign > 0 ? " with command > 0" : " with command < 0"),
                         "expected at least " + std::to_string(kMinBranchPoints) +
                             (sign > 0 ? "" : " (or command_min = 0 for a one-way thruster)"));
      }
    }
    out = fit_branch(S, sign, extent, p, volts, tg, options, side);
  }
  return fit;
}

}  // namespace mvp
