#include "mvp/tuning/identification.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include <ceres/ceres.h>
#include <ceres/covariance.h>
#include <ceres/manifold.h>

#include "mvp/core/error.hpp"
#include "mvp/simulation/simulator.hpp"

namespace mvp {
namespace {

constexpr int kMaxDofs = 3;
constexpr int kParamsPerDof = 4;  // M_ii, D_l,ii, D_q,ii, b_i
constexpr int kMinSegment = 4;
constexpr double kDivergence = 1e6;  // |state| above this (m/s, rad/s, N): the integration diverged

using std::abs;
using std::log;
using std::sqrt;

// What every residual needs: the vehicle's fixed matrices and the log, with S's indices.
struct Context {
  int k = 1;                 // |S|
  int idx[kMaxDofs] = {0, 0, 0};  // velocity index 0..5 of each DOF of S
  double mass = 0.0;
  Matrix3 inertia = Matrix3::Zero();
  Matrix6 m_rb = Matrix6::Zero();
  Matrix6 added = Matrix6::Zero();  // sym(M_A) from the vehicle
  Matrix6 d_lin = Matrix6::Zero(), d_quad = Matrix6::Zero();
  // The same with the identified DOFs' diagonal entries zeroed (those are parameters).
  Matrix6 added_off = Matrix6::Zero(), d_lin_off = Matrix6::Zero(), d_quad_off = Matrix6::Zero();
  double dt = 0.05;
  int n = 0;
  const Eigen::MatrixXd* velocity = nullptr;
  const Eigen::MatrixXd* wrench = nullptr;
  Eigen::MatrixXd restoring;  // N×6, −g(η) at the logged pose (the simulator's)
  int substeps = 1;
  RobustLoss loss = RobustLoss::huber;
  double loss_scale = 3.0;
  double sigma[kMaxDofs] = {1.0, 1.0, 1.0};
  double tau_scale[kMaxDofs] = {1.0, 1.0, 1.0};
  double continuity = 10.0;
};

template <typename T>
double scalar(const T& x) {
  if constexpr (std::is_same_v<T, double>) return x;
  else return x.a;
}

// τ*(t) by linear interpolation between samples (t in s from sample 0; clamped at the ends).
template <typename T>
T input_at(const Context& c, int row, const T& t) {
  const T pos = t / c.dt;
  double p = scalar(pos);
  int i = static_cast<int>(std::floor(p));
  if (i < 0) return T((*c.wrench)(0, row));
  if (i >= c.n - 1) return T((*c.wrench)(c.n - 1, row));
  const T frac = pos - double(i);
  const double a = (*c.wrench)(i, row), b = (*c.wrench)(i + 1, row);
  return a + frac * (b - a);
}

// A logged (double) signal at a fractional sample position.
inline double logged_at(const Eigen::MatrixXd& m, int row, double pos) {
  const int n = static_cast<int>(m.rows());
  if (pos <= 0.0) return m(0, row);
  int i = static_cast<int>(std::floor(pos));
  if (i >= n - 1) return m(n - 1, row);
  const double f = pos - i;
  return m(i, row) + f * (m(i + 1, row) - m(i, row));
}

// ν̇_S and τ̇_f,S at sample position `pos` (fractional), the simulator's equations (header).
// theta: kParamsPerDof per DOF; act: (T, d); x: (ν_S, τ_f,S). The fixed matrices are applied as
// doubles (their S diagonals zeroed in the context); only the S entries carry the parameters.
template <typename T>
void derivative(const Context& c, const T* theta, const T* act, const T* x, double pos, T* dx) {
  T nu[6];
  for (int j = 0; j < 6; ++j) nu[j] = T(logged_at(*c.velocity, j, pos));
  for (int s = 0; s < c.k; ++s) nu[c.idx[s]] = x[s];
  // a = sym(M_A) ν, split a = (a₁, a₂).
  T a[6];
  for (int r = 0; r < 6; ++r) {
    a[r] = T(0.0);
    for (int j = 0; j < 6; ++j)
      if (c.added_off(r, j) != 0.0) a[r] += c.added_off(r, j) * nu[j];
  }
  for (int s = 0; s < c.k; ++s) {
    const int i = c.idx[s];
    a[i] += (theta[kParamsPerDof * s] - c.m_rb(i, i)) * nu[i];
  }
  const T* v = nu;
  const T* w = nu + 3;
  T iw[3];
  for (int r = 0; r < 3; ++r) iw[r] = c.inertia(r, 0) * w[0] + c.inertia(r, 1) * w[1] + c.inertia(r, 2) * w[2];
  auto cross = [](const T* p, const T* q, int r) {
    switch (r) {
      case 0: return p[1] * q[2] - p[2] * q[1];
      case 1: return p[2] * q[0] - p[0] * q[2];
      default: return p[0] * q[1] - p[1] * q[0];
    }
  };
  const T lag = act[0];
  const T t = T(pos * c.dt) - act[1];
  T rhs[kMaxDofs];
  for (int s = 0; s < c.k; ++s) {
    const int i = c.idx[s];
    // C_RB(ν)ν + C_A(ν)ν, row i: [m ω×v + ω×a₁;  ω×I_g ω + v×a₁ + ω×a₂].
    const T cor = i < 3 ? c.mass * cross(w, v, i) + cross(w, a, i)
                        : cross(w, iw, i - 3) + cross(v, a, i - 3) + cross(w, a + 3, i - 3);
    T damping = theta[kParamsPerDof * s + 1] * nu[i] + theta[kParamsPerDof * s + 2] * abs(nu[i]) * nu[i];
    for (int j = 0; j < 6; ++j) {
      if (c.d_lin_off(i, j) != 0.0) damping += c.d_lin_off(i, j) * nu[j];
      if (c.d_quad_off(i, j) != 0.0) damping += c.d_quad_off(i, j) * abs(nu[j]) * nu[j];
    }
    rhs[s] = x[c.k + s] + theta[kParamsPerDof * s + 3] - cor - damping + logged_at(c.restoring, i, pos);
    dx[c.k + s] = (input_at(c, i, t) - x[c.k + s]) / lag;
  }
  // M_SS ν̇_S = rhs (Gaussian elimination; M_SS is symmetric positive definite).
  T m[kMaxDofs][kMaxDofs];
  for (int p = 0; p < c.k; ++p) {
    for (int q = 0; q < c.k; ++q) {
      const int i = c.idx[p], j = c.idx[q];
      m[p][q] = p == q ? theta[kParamsPerDof * p] : T(c.m_rb(i, j) + c.added(i, j));
    }
  }
  for (int p = 0; p < c.k; ++p) {
    for (int r = p + 1; r < c.k; ++r) {
      const T f = m[r][p] / m[p][p];
      for (int q = p; q < c.k; ++q) m[r][q] -= f * m[p][q];
      rhs[r] -= f * rhs[p];
    }
  }
  for (int p = c.k - 1; p >= 0; --p) {
    T acc = rhs[p];
    for (int q = p + 1; q < c.k; ++q) acc -= m[p][q] * dx[q];
    dx[p] = acc / m[p][p];
  }
}

// One RK4 step of h samples (h fractional) from position pos.
template <typename T>
void rk4(const Context& c, const T* theta, const T* act, T* x, double pos, double h) {
  const int n = 2 * c.k;
  T k1[2 * kMaxDofs]{}, k2[2 * kMaxDofs]{}, k3[2 * kMaxDofs]{}, k4[2 * kMaxDofs]{}, y[2 * kMaxDofs]{};
  const double hs = h * c.dt;
  derivative(c, theta, act, x, pos, k1);
  for (int i = 0; i < n; ++i) y[i] = x[i] + (0.5 * hs) * k1[i];
  derivative(c, theta, act, y, pos + 0.5 * h, k2);
  for (int i = 0; i < n; ++i) y[i] = x[i] + (0.5 * hs) * k2[i];
  derivative(c, theta, act, y, pos + 0.5 * h, k3);
  for (int i = 0; i < n; ++i) y[i] = x[i] + hs * k3[i];
  derivative(c, theta, act, y, pos + h, k4);
  for (int i = 0; i < n; ++i) x[i] += (hs / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

// r ↦ sign(r) √ρ(r²): the robust loss applied per sample (Ceres applies a loss per block).
template <typename T>
T robustify(const Context& c, const T& r) {
  const double a = c.loss_scale;
  const double rv = scalar(r);
  const double s = rv * rv;
  switch (c.loss) {
    case RobustLoss::huber:
      if (s <= a * a) return r;
      return (rv > 0 ? 1.0 : -1.0) * sqrt(2.0 * a * abs(r) - a * a);
    case RobustLoss::cauchy:
      if (rv == 0.0) return r;
      return (rv > 0 ? 1.0 : -1.0) * a * sqrt(log(1.0 + r * r / (a * a)));
    case RobustLoss::soft_l1:
      if (rv == 0.0) return r;
      return (rv > 0 ? 1.0 : -1.0) * sqrt(2.0 * a * a * (sqrt(1.0 + r * r / (a * a)) - 1.0));
    case RobustLoss::none: break;
  }
  return r;
}

// One shooting interval [s, e]: residuals at samples s..e−1 (and e when last), then (not last) the
// continuity residual between the state reached at e and the next interval's initial state.
// Returns false when the integration diverged (a trial step far outside the physical range): Ceres
// then rejects the step instead of receiving non-finite residuals.
template <typename T>
bool shoot_residuals(const Context& c, int s, int e, bool last, const T* theta, const T* act,
                     const T* x0, const T* next, T* res) {
  T x[2 * kMaxDofs];
  for (int i = 0; i < 2 * c.k; ++i) x[i] = x0[i];
  int out = 0;
  const int n_sub = c.substeps;
  for (int sample = s;; ++sample) {
    if (sample < e || last) {
      for (int q = 0; q < c.k; ++q)
        res[out++] = robustify(c, (x[q] - (*c.velocity)(sample, c.idx[q])) / c.sigma[q]);
    }
    if (sample == e) break;
    for (int j = 0; j < n_sub; ++j) rk4(c, theta, act, x, sample + double(j) / n_sub, 1.0 / n_sub);
    for (int q = 0; q < 2 * c.k; ++q)
      if (!std::isfinite(scalar(x[q])) || std::abs(scalar(x[q])) > kDivergence) return false;
  }
  if (!last) {
    for (int q = 0; q < c.k; ++q) res[out++] = c.continuity * (x[q] - next[q]) / c.sigma[q];
    for (int q = 0; q < c.k; ++q)
      res[out++] = c.continuity * (x[c.k + q] - next[c.k + q]) / c.tau_scale[q];
  }
  return true;
}

struct ShootCost {
  const Context* c;
  int s, e;
  template <typename T>
  bool operator()(const T* theta, const T* act, const T* x0, const T* next, T* res) const {
    return shoot_residuals(*c, s, e, false, theta, act, x0, next, res);
  }
};

struct LastShootCost {
  const Context* c;
  int s, e;
  template <typename T>
  bool operator()(const T* theta, const T* act, const T* x0, T* res) const {
    return shoot_residuals<T>(*c, s, e, true, theta, act, x0, nullptr, res);
  }
};

int shoot_residual_count(int k, int s, int e, bool last) {
  return (e - s + (last ? 1 : 0)) * k + (last ? 0 : 2 * k);
}

// Static parameter-block sizes per |S| (Jets of one pass).
template <int K>
ceres::CostFunction* make_shoot_cost(const Context* c, int s, int e, bool last) {
  const int n = shoot_residual_count(K, s, e, last);
  if (last)
    return new ceres::AutoDiffCostFunction<LastShootCost, ceres::DYNAMIC, kParamsPerDof * K, 2, 2 * K>(
        new LastShootCost{c, s, e}, n);
  return new ceres::AutoDiffCostFunction<ShootCost, ceres::DYNAMIC, kParamsPerDof * K, 2, 2 * K, 2 * K>(
      new ShootCost{c, s, e}, n);
}

ceres::CostFunction* shoot_cost(const Context* c, int s, int e, bool last) {
  switch (c->k) {
    case 1: return make_shoot_cost<1>(c, s, e, last);
    case 2: return make_shoot_cost<2>(c, s, e, last);
    default: return make_shoot_cost<3>(c, s, e, last);
  }
}

std::string dof_list(const std::vector<Dof>& dofs) {
  std::string out = "[";
  for (std::size_t i = 0; i < dofs.size(); ++i) out += (i ? ", " : "") + std::string(to_string(dofs[i]));
  return out + "]";
}

Context make_context(const Vehicle& vehicle, const IdentificationData& data,
                     const std::vector<Dof>& dofs) {
  Context c;
  if (dofs.empty() || dofs.size() > static_cast<std::size_t>(kMaxDofs))
    throw InputError("options.dofs", dof_list(dofs), "expected 1 to 3 velocity DOFs (u v w p q r)");
  c.k = static_cast<int>(dofs.size());
  for (int s = 0; s < c.k; ++s) {
    const int i = index(dofs[static_cast<std::size_t>(s)]) - 6;
    if (i < 0) throw InputError("options.dofs", dof_list(dofs), "expected velocity DOFs (u v w p q r)");
    for (int t = 0; t < s; ++t)
      if (c.idx[t] == i) throw InputError("options.dofs", dof_list(dofs), "expected distinct DOFs");
    c.idx[s] = i;
  }
  const int n = static_cast<int>(data.velocity.rows());
  if (!(data.dt_s > 0.0) || !std::isfinite(data.dt_s))
    throw InputError("data.dt_s", format_number(data.dt_s), "must be > 0 and finite");
  auto check = [n](const Eigen::MatrixXd& m, const char* name) {
    if (m.rows() != n || m.cols() != 6)
      throw InputError(std::string("data.") + name,
                       "shape (" + std::to_string(m.rows()) + ", " + std::to_string(m.cols()) + ")",
                       "expected shape (" + std::to_string(n) + ", 6)");
    for (int r = 0; r < m.rows(); ++r)
      for (int j = 0; j < 6; ++j)
        if (!std::isfinite(m(r, j)))
          throw InputError(std::string("data.") + name + "[" + std::to_string(r) + ", " +
                               std::to_string(j) + "]",
                           format_number(m(r, j)), "must be finite");
  };
  if (n < kMinSegment)
    throw InputError("data.velocity", std::to_string(n) + " samples", "expected at least 4");
  check(data.velocity, "velocity");
  check(data.wrench, "wrench");
  check(data.pose, "pose");
  c.mass = vehicle.body.mass_kg;
  c.inertia = vehicle.body.inertia_kg_m2;
  c.m_rb.topLeftCorner<3, 3>() = c.mass * Matrix3::Identity();
  c.m_rb.bottomRightCorner<3, 3>() = c.inertia;
  c.added = 0.5 * (vehicle.hydrodynamics.added_mass + vehicle.hydrodynamics.added_mass.transpose());
  c.d_lin = vehicle.hydrodynamics.linear_damping;
  c.d_quad = vehicle.hydrodynamics.quadratic_damping;
  c.added_off = c.added;
  c.d_lin_off = c.d_lin;
  c.d_quad_off = c.d_quad;
  for (int s = 0; s < c.k; ++s) {
    const int i = c.idx[s];
    c.added_off(i, i) = c.d_lin_off(i, i) = c.d_quad_off(i, i) = 0.0;
  }
  c.dt = data.dt_s;
  c.n = n;
  c.velocity = &data.velocity;
  c.wrench = &data.wrench;
  // g(η) is the simulator's own, at each logged pose.
  Simulator sim(vehicle);
  c.restoring.resize(n, 6);
  for (int r = 0; r < n; ++r) {
    Vector12 state = Vector12::Zero();
    state.head<6>() = data.pose.row(r).transpose();
    sim.reset(state);
    c.restoring.row(r) = sim.restoring_wrench_body().transpose();
  }
  return c;
}

// Measurement noise from second differences within the segments: var(Δ²ν) = 6σ² for white noise.
double noise_level(const Eigen::MatrixXd& v, int j, const std::vector<std::pair<int, int>>& segs) {
  double sum = 0.0, mean = 0.0, sq = 0.0;
  int count = 0, m = 0;
  for (const auto& [b, e] : segs) {
    for (int r = b + 1; r + 1 < e; ++r) {
      const double d2 = v(r + 1, j) - 2.0 * v(r, j) + v(r - 1, j);
      sum += d2 * d2;
      ++count;
    }
    for (int r = b; r < e; ++r) { mean += v(r, j); sq += v(r, j) * v(r, j); ++m; }
  }
  const double sd = m > 1 ? std::sqrt(std::max(0.0, sq / m - (mean / m) * (mean / m))) : 0.0;
  const double sigma = count > 0 ? std::sqrt(sum / count / 6.0) : 0.0;
  return std::max({sigma, 1e-3 * sd, 1e-6});
}

std::vector<double> lagged_wrench(const Context& c, int row, int b, int e, double lag, double delay) {
  // τ_f over [b, e] by exact exponential steps of the delayed (linearly interpolated) input.
  std::vector<double> out(static_cast<std::size_t>(e - b + 1));
  double f = input_at(c, row, b * c.dt - delay);
  out[0] = f;
  const double a = std::exp(-c.dt / lag);
  for (int r = b + 1; r <= e; ++r) {
    const double u = input_at(c, row, r * c.dt - delay);
    f = u + (f - u) * a;
    out[static_cast<std::size_t>(r - b)] = f;
  }
  return out;
}

}  // namespace

IdentificationResult identify_model(const Vehicle& vehicle, const IdentificationData& data,
                                    const IdentificationOptions& o) {
  Context c = make_context(vehicle, data, o.dofs);
  const int k = c.k;
  if (data.segments.empty()) throw InputError("data.segments", "[]", "expected at least one segment");
  for (std::size_t i = 0; i < data.segments.size(); ++i) {
    const auto [b, e] = data.segments[i];
    if (b < 0 || e > c.n || e - b < kMinSegment)
      throw InputError("data.segments[" + std::to_string(i) + "]",
                       "[" + std::to_string(b) + ", " + std::to_string(e) + ")",
                       "expected 0 <= begin, begin + 4 <= end <= " + std::to_string(c.n));
  }
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(std::string("options.") + name, format_number(v), "must be > 0 and finite");
  };
  positive(o.shoot_s, "shoot_s");
  positive(o.substep_s, "substep_s");
  positive(o.min_lag_s, "min_lag_s");
  positive(o.loss_scale, "loss_scale");
  if (!(o.max_lag_s > o.min_lag_s))
    throw InputError("options.max_lag_s", format_number(o.max_lag_s), "must be > options.min_lag_s");
  if (!(o.lag_s >= o.min_lag_s && o.lag_s <= o.max_lag_s))
    throw InputError("options.lag_s", format_number(o.lag_s),
                     "must be in [min_lag_s, max_lag_s] = [" + format_number(o.min_lag_s) + ", " +
                         format_number(o.max_lag_s) + "]");
  if (!(o.delay_s >= 0.0 && o.delay_s <= o.max_delay_s))
    throw InputError("options.delay_s", format_number(o.delay_s), "must be in [0, max_delay_s]");
  c.substeps = std::max(1, static_cast<int>(std::ceil(c.dt / o.substep_s - 1e-9)));
  c.loss = o.loss;
  c.loss_scale = o.loss_scale;
  c.continuity = o.continuity_weight;
  for (int s = 0; s < k; ++s) {
    c.sigma[s] = noise_level(data.velocity, c.idx[s], data.segments);
    double sq = 0.0;
    int m = 0;
    for (const auto& [b, e] : data.segments)
      for (int r = b; r < e; ++r) { sq += data.wrench(r, c.idx[s]) * data.wrench(r, c.idx[s]); ++m; }
    const double rms = std::sqrt(sq / std::max(1, m));
    if (rms == 0.0)
      throw InputError("data.wrench." + std::string(to_string(o.dofs[static_cast<std::size_t>(s)])),
                       "0 over every segment", "expected an input that excites the DOF");
    c.tau_scale[s] = 0.01 * rms;
  }

  // Parameters, started from the vehicle file.
  std::vector<double> theta(static_cast<std::size_t>(kParamsPerDof * k));
  for (int s = 0; s < k; ++s) {
    const int i = c.idx[s];
    theta[kParamsPerDof * s] = c.m_rb(i, i) + c.added(i, i);
    theta[kParamsPerDof * s + 1] = c.d_lin(i, i);
    theta[kParamsPerDof * s + 2] = c.d_quad(i, i);
    theta[kParamsPerDof * s + 3] = 0.0;
  }
  std::vector<double> act = {o.lag_s, o.delay_s};

  ceres::Problem::Options po;
  po.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  const int shoot = std::max(2, static_cast<int>(std::lround(o.shoot_s / c.dt)));
  std::vector<std::unique_ptr<std::vector<double>>> states;
  int residual_count = 0;
  for (const auto& [b, e_excl] : data.segments) {
    const int e = e_excl - 1;  // last sample
    std::vector<int> starts;
    for (int s = b; s < e; s += shoot) starts.push_back(s);
    if (starts.size() > 1 && e - starts.back() < shoot / 2) starts.pop_back();  // no stub interval
    std::vector<std::vector<double>> lagged(static_cast<std::size_t>(k));
    for (int q = 0; q < k; ++q) lagged[static_cast<std::size_t>(q)] = lagged_wrench(c, c.idx[q], b, e, o.lag_s, o.delay_s);
    const std::size_t first = states.size();
    for (int s : starts) {
      auto x = std::make_unique<std::vector<double>>(static_cast<std::size_t>(2 * k));
      for (int q = 0; q < k; ++q) {
        (*x)[static_cast<std::size_t>(q)] = data.velocity(s, c.idx[q]);
        (*x)[static_cast<std::size_t>(k + q)] = lagged[static_cast<std::size_t>(q)][static_cast<std::size_t>(s - b)];
      }
      states.push_back(std::move(x));
    }
    for (std::size_t j = 0; j < starts.size(); ++j) {
      const bool last = j + 1 == starts.size();
      const int end = last ? e : starts[j + 1];
      ceres::CostFunction* cost = shoot_cost(&c, starts[j], end, last);
      std::vector<double*> blocks = {theta.data(), act.data(), states[first + j]->data()};
      if (!last) blocks.push_back(states[first + j + 1]->data());
      residual_count += shoot_residual_count(k, starts[j], end, last);
      problem.AddResidualBlock(cost, nullptr, blocks);
    }
  }

  // Fixed parameters and bounds.
  std::vector<int> fixed;
  for (int s = 0; s < k; ++s) {
    const int i = c.idx[s];
    const int base = kParamsPerDof * s;
    if (!o.fit_inertia) fixed.push_back(base);
    if (!o.fit_linear_damping) fixed.push_back(base + 1);
    if (!o.fit_quadratic_damping) fixed.push_back(base + 2);
    if (!o.fit_bias) fixed.push_back(base + 3);
    problem.SetParameterLowerBound(theta.data(), base, 0.05 * c.m_rb(i, i));
    problem.SetParameterUpperBound(theta.data(), base, 100.0 * theta[static_cast<std::size_t>(base)] + 100.0 * c.m_rb(i, i));
    problem.SetParameterLowerBound(theta.data(), base + 1, 0.0);
    problem.SetParameterLowerBound(theta.data(), base + 2, 0.0);
  }
  if (static_cast<int>(fixed.size()) == kParamsPerDof * k) problem.SetParameterBlockConstant(theta.data());
  else if (!fixed.empty()) problem.SetManifold(theta.data(), new ceres::SubsetManifold(kParamsPerDof * k, fixed));
  std::vector<int> act_fixed;
  if (!o.fit_lag) act_fixed.push_back(0);
  if (!o.fit_delay) act_fixed.push_back(1);
  if (act_fixed.size() == 2) problem.SetParameterBlockConstant(act.data());
  else if (!act_fixed.empty()) problem.SetManifold(act.data(), new ceres::SubsetManifold(2, act_fixed));
  problem.SetParameterLowerBound(act.data(), 0, o.min_lag_s);
  problem.SetParameterUpperBound(act.data(), 0, o.max_lag_s);
  problem.SetParameterLowerBound(act.data(), 1, 0.0);
  problem.SetParameterUpperBound(act.data(), 1, std::max(o.max_delay_s, 1e-9));

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_SCHUR;
  so.max_num_iterations = o.max_iterations;
  so.num_threads = 2;
  so.function_tolerance = 1e-10;
  so.parameter_tolerance = 1e-10;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  IdentificationResult res;
  res.model.dofs = o.dofs;
  res.model.inertia.resize(k);
  res.model.linear_damping.resize(k);
  res.model.quadratic_damping.resize(k);
  res.model.bias.resize(k);
  res.noise_std.resize(k);
  for (int s = 0; s < k; ++s) {
    res.model.inertia[s] = theta[static_cast<std::size_t>(kParamsPerDof * s)];
    res.model.linear_damping[s] = theta[static_cast<std::size_t>(kParamsPerDof * s + 1)];
    res.model.quadratic_damping[s] = theta[static_cast<std::size_t>(kParamsPerDof * s + 2)];
    res.model.bias[s] = theta[static_cast<std::size_t>(kParamsPerDof * s + 3)];
    res.noise_std[s] = c.sigma[s];
  }
  res.model.lag_s = act[0];
  res.model.delay_s = act[1];
  res.iterations = static_cast<int>(summary.iterations.size());
  res.termination = summary.BriefReport();
  res.residuals = residual_count;
  res.rms_normalised = std::sqrt(2.0 * summary.final_cost / std::max(1, residual_count));

  const int np = kParamsPerDof * k + 2;
  res.values.resize(np);
  res.sigma = Eigen::VectorXd::Constant(np, std::nan(""));
  res.correlation = Eigen::MatrixXd::Constant(np, np, std::nan(""));
  const char* pname[kParamsPerDof] = {"M_", "Dl_", "Dq_", "b_"};
  for (int s = 0; s < k; ++s)
    for (int j = 0; j < kParamsPerDof; ++j) {
      res.names.push_back(pname[j] + std::string(to_string(o.dofs[static_cast<std::size_t>(s)])));
      res.values[kParamsPerDof * s + j] = theta[static_cast<std::size_t>(kParamsPerDof * s + j)];
    }
  res.names.push_back("lag_s");
  res.names.push_back("delay_s");
  res.values[np - 2] = act[0];
  res.values[np - 1] = act[1];

  std::vector<bool> free(static_cast<std::size_t>(np), true);
  for (int f : fixed) free[static_cast<std::size_t>(f)] = false;
  for (int f : act_fixed) free[static_cast<std::size_t>(kParamsPerDof * k + f)] = false;
  ceres::Covariance::Options co;
  co.num_threads = 2;
  co.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  const bool theta_free = !problem.IsParameterBlockConstant(theta.data());
  const bool act_free = !problem.IsParameterBlockConstant(act.data());
  if (theta_free) pairs.emplace_back(theta.data(), theta.data());
  if (act_free) pairs.emplace_back(act.data(), act.data());
  if (theta_free && act_free) pairs.emplace_back(theta.data(), act.data());
  if (!pairs.empty() && cov.Compute(pairs, &problem)) {
    Eigen::MatrixXd full = Eigen::MatrixXd::Zero(np, np);
    const int nt = kParamsPerDof * k;
    if (theta_free) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> b(nt, nt);
      cov.GetCovarianceBlock(theta.data(), theta.data(), b.data());
      full.topLeftCorner(nt, nt) = b;
    }
    if (act_free) {
      Eigen::Matrix<double, 2, 2, Eigen::RowMajor> b;
      cov.GetCovarianceBlock(act.data(), act.data(), b.data());
      full.bottomRightCorner(2, 2) = b;
    }
    if (theta_free && act_free) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> b(nt, 2);
      cov.GetCovarianceBlock(theta.data(), act.data(), b.data());
      full.topRightCorner(nt, 2) = b;
      full.bottomLeftCorner(2, nt) = b.transpose();
    }
    // Residuals are in units of the estimated noise; scale by the fit's own residual variance so a
    // model error (coloured residuals) widens σ instead of hiding behind an optimistic noise level.
    const int dof_free = static_cast<int>(std::count(free.begin(), free.end(), true));
    const double s2 = std::max(1.0, 2.0 * summary.final_cost / std::max(1, residual_count - dof_free));
    full *= s2;
    res.covariance_ok = true;
    for (int a = 0; a < np; ++a) {
      if (!free[static_cast<std::size_t>(a)]) continue;
      res.sigma[a] = std::sqrt(std::max(0.0, full(a, a)));
    }
    for (int a = 0; a < np; ++a)
      for (int b = 0; b < np; ++b) {
        if (!free[static_cast<std::size_t>(a)] || !free[static_cast<std::size_t>(b)]) continue;
        const double d = res.sigma[a] * res.sigma[b];
        res.correlation(a, b) = d > 0 ? full(a, b) / d : (a == b ? 1.0 : 0.0);
      }
    for (int a = 0; a < np; ++a)
      for (int b = a + 1; b < np; ++b) {
        const double r = res.correlation(a, b);
        if (std::isfinite(r) && std::abs(r) > o.correlation_threshold)
          res.not_separable.push_back("|corr(" + res.names[static_cast<std::size_t>(a)] + ", " +
                                      res.names[static_cast<std::size_t>(b)] + ")| = " +
                                      format_short(std::abs(r)) +
                                      ": the data do not separate these (more varied excitation "
                                      "needed)");
      }
  } else if (!pairs.empty()) {
    res.not_separable.push_back("covariance = rank deficient: some parameters are not determined "
                                "by the data (fix them or excite the DOF more)");
  }
  return res;
}

Eigen::MatrixXd simulate_model(const Vehicle& vehicle, const IdentificationData& data,
                               const IdentifiedModel& model, int begin, int end, double substep_s) {
  Context c = make_context(vehicle, data, model.dofs);
  if (begin < 0 || end > c.n || end - begin < 1)
    throw InputError("range", "[" + std::to_string(begin) + ", " + std::to_string(end) + ")",
                     "expected 0 <= begin < end <= " + std::to_string(c.n));
  if (!(substep_s > 0.0)) throw InputError("substep_s", format_number(substep_s), "must be > 0");
  const int k = c.k;
  if (model.inertia.size() != k || model.linear_damping.size() != k ||
      model.quadratic_damping.size() != k || model.bias.size() != k)
    throw InputError("model", std::to_string(model.inertia.size()) + " values per parameter",
                     "expected one per DOF (" + std::to_string(k) + ")");
  c.substeps = std::max(1, static_cast<int>(std::ceil(c.dt / substep_s - 1e-9)));
  double theta[kParamsPerDof * kMaxDofs]{};
  for (int s = 0; s < k; ++s) {
    theta[kParamsPerDof * s] = model.inertia[s];
    theta[kParamsPerDof * s + 1] = model.linear_damping[s];
    theta[kParamsPerDof * s + 2] = model.quadratic_damping[s];
    theta[kParamsPerDof * s + 3] = model.bias[s];
  }
  const double act[2] = {std::max(model.lag_s, 1e-6), model.delay_s};
  double x[2 * kMaxDofs]{};
  for (int q = 0; q < k; ++q) {
    x[q] = data.velocity(begin, c.idx[q]);
    x[k + q] = input_at(c, c.idx[q], begin * c.dt - model.delay_s);
  }
  Eigen::MatrixXd out(end - begin, k);
  for (int sample = begin; sample < end; ++sample) {
    for (int q = 0; q < k; ++q) out(sample - begin, q) = x[q];
    for (int j = 0; j < c.substeps; ++j)
      rk4(c, theta, act, x, sample + double(j) / c.substeps, 1.0 / c.substeps);
  }
  return out;
}

Vehicle apply_model(const Vehicle& vehicle, const IdentifiedModel& model) {
  const int k = static_cast<int>(model.dofs.size());
  if (model.inertia.size() != k || model.linear_damping.size() != k || model.quadratic_damping.size() != k)
    throw InputError("model", std::to_string(model.inertia.size()) + " values per parameter",
                     "expected one per DOF (" + std::to_string(k) + ")");
  Vehicle out = vehicle;
  for (int s = 0; s < k; ++s) {
    const int i = index(model.dofs[static_cast<std::size_t>(s)]) - 6;
    if (i < 0) throw InputError("model.dofs", to_string(model.dofs[static_cast<std::size_t>(s)]), "expected a velocity DOF");
    const double rb = i < 3 ? vehicle.body.mass_kg : vehicle.body.inertia_kg_m2(i - 3, i - 3);
    out.hydrodynamics.added_mass(i, i) = model.inertia[s] - rb;
    out.hydrodynamics.linear_damping(i, i) = model.linear_damping[s];
    out.hydrodynamics.quadratic_damping(i, i) = model.quadratic_damping[s];
  }
  return out;
}

Eigen::VectorXd model_acceleration(const Vehicle& vehicle, const IdentifiedModel& model,
                                   const Vector6& velocity, const Vector6& pose,
                                   const Vector6& wrench) {
  IdentificationData data;
  data.dt_s = 1.0;
  data.velocity = velocity.transpose().replicate(4, 1);
  data.pose = pose.transpose().replicate(4, 1);
  data.wrench = wrench.transpose().replicate(4, 1);
  Context c = make_context(vehicle, data, model.dofs);
  const int k = c.k;
  double theta[kParamsPerDof * kMaxDofs]{};
  for (int s = 0; s < k; ++s) {
    theta[kParamsPerDof * s] = model.inertia[s];
    theta[kParamsPerDof * s + 1] = model.linear_damping[s];
    theta[kParamsPerDof * s + 2] = model.quadratic_damping[s];
    theta[kParamsPerDof * s + 3] = model.bias[s];
  }
  const double act[2] = {std::max(model.lag_s, 1e-6), 0.0};
  double x[2 * kMaxDofs]{}, dx[2 * kMaxDofs]{};
  for (int q = 0; q < k; ++q) {
    x[q] = velocity[c.idx[q]];
    x[k + q] = wrench[c.idx[q]];
  }
  derivative(c, theta, act, x, 1.0, dx);
  Eigen::VectorXd out(k);
  for (int q = 0; q < k; ++q) out[q] = dx[q];
  return out;
}

}  // namespace mvp
