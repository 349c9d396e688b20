#include "mvp/reference/articulated_reference.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

// Ipopt's headers are not written for our warning set.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#pragma GCC diagnostic pop

#include "mvp/core/error.hpp"
#include "mvp/core/rotation.hpp"

namespace mvp {

const char* to_string(ReferenceThrust thrust) noexcept {
  switch (thrust) {
    case ReferenceThrust::as_configured: return "as_configured";
    case ReferenceThrust::forward_only: return "forward_only";
    case ReferenceThrust::reversible: return "reversible";
  }
  return "?";
}

ReferenceThrust reference_thrust_from_string(const std::string& name, const std::string& path) {
  for (ReferenceThrust t : {ReferenceThrust::as_configured, ReferenceThrust::forward_only,
                            ReferenceThrust::reversible}) {
    if (name == to_string(t)) return t;
  }
  throw InputError(path, name, "expected as_configured, forward_only or reversible");
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kFeasibilityTolerance = 1e-7;

// The thrusters as the reference sees them (thrust mode applied).
struct Model {
  struct Thruster {
    bool articulated = false;
    Vector3 r = Vector3::Zero();
    Matrix3 base = Matrix3::Identity();
    Vector3 axis = Vector3::UnitZ();
    Limits force{0.0, 0.0};
    Limits angle{0.0, 0.0};
    double speed = 0.0;
    double slew = kInf;
  };
  std::vector<Thruster> th;
  std::vector<int> col;  // first variable of thruster k within a cycle
  int n = 0;             // thrusters
  int nv = 0;            // variables per cycle

  Model(const Vehicle& vehicle, ReferenceThrust thrust) {
    n = static_cast<int>(vehicle.thrusters.size());
    for (const ThrusterConfig& cfg : vehicle.thrusters) {
      Thruster t;
      t.articulated = cfg.kind == ThrusterKind::articulated;
      t.r = cfg.pose.position_m;
      t.base = cfg.pose.rotation();
      t.slew = cfg.slew_N_per_s;
      t.force = cfg.effective_limits_N;
      if (t.articulated) {
        const Articulation& a = *cfg.articulation;
        t.axis = a.axis.normalized();
        t.angle = a.angle_limits_rad;
        t.speed = a.speed_rad_s;
        const bool reversible = thrust == ReferenceThrust::reversible ||
                                (thrust == ReferenceThrust::as_configured && a.reversible);
        const double tmax = std::max(std::abs(cfg.effective_limits_N.min), std::abs(cfg.effective_limits_N.max));
        t.force = reversible ? Limits{-tmax, tmax} : Limits{0.0, std::max(0.0, cfg.effective_limits_N.max)};
      }
      col.push_back(nv);
      nv += t.articulated ? 2 : 1;
      th.push_back(t);
    }
  }

  // Thrust direction at angle α and its first two derivatives in α (body frame).
  void directions(int k, double alpha, Vector3& d, Vector3* dp, Vector3* dpp) const {
    const Thruster& t = th[static_cast<std::size_t>(k)];
    if (!t.articulated) {
      d = t.base.col(0);
      return;
    }
    const Matrix3 rot = t.base * Eigen::AngleAxisd(alpha, t.axis).toRotationMatrix();
    const Vector3 x = Vector3::UnitX();
    d = rot * x;
    if (dp != nullptr) *dp = rot * t.axis.cross(x);
    if (dpp != nullptr) *dpp = rot * (t.axis * t.axis.dot(x) - x);
  }
};

// Paper Eq. 1: the 12 rows of a unit force along d at r.
Vector12 column12(const Vector3& d, const Vector3& r, const Matrix3& rot, const Matrix3& erate) {
  Vector12 c;
  const Vector3 m = r.cross(d);
  c.segment<3>(0) = rot * d;
  c.segment<3>(3) = erate * m;
  c.segment<3>(6) = d;
  c.segment<3>(9) = m;
  return c;
}

Vector12 wrench_of(const Model& model, const Vector3& rpy, const Eigen::VectorXd& forces,
                   const Eigen::VectorXd& angles) {
  const Matrix3 rot = rotation_from_euler(rpy);
  const Matrix3 erate = euler_rate_matrix(rpy);
  Vector12 w = Vector12::Zero();
  for (int k = 0; k < model.n; ++k) {
    Vector3 d;
    model.directions(k, angles[k], d, nullptr, nullptr);
    w += forces[k] * column12(d, model.th[static_cast<std::size_t>(k)].r, rot, erate);
  }
  return w;
}

// Everything one window's NLP needs.
struct Window {
  int h = 0;
  int ns = 0;
  std::vector<int> rows;  // controlled DOF indices
  Eigen::VectorXd w;      // their weights
  std::vector<Matrix3> rot, erate;
  Eigen::MatrixXd wtau;  // ns × h: W τ*_S per cycle
  double eps = 0.0;
  Eigen::VectorXd xl, xu;  // h · nv
  struct Link {
    int now, prev;
    double lo, hi;
  };
  std::vector<Link> links;  // linear constraints lo ≤ x_now − x_prev ≤ hi

  Eigen::VectorXd weighted_column(int t, const Vector3& d, const Vector3& r) const {
    const Vector12 c = column12(d, r, rot[static_cast<std::size_t>(t)], erate[static_cast<std::size_t>(t)]);
    Eigen::VectorXd out(ns);
    for (int i = 0; i < ns; ++i) out[i] = w[i] * c[rows[static_cast<std::size_t>(i)]];
    return out;
  }
};

// One cycle's residual r = W τ* − Σ F c(α), the Jacobian G = ∂(Σ F c)/∂x and the angle derivatives.
struct CycleTerms {
  Eigen::VectorXd res;
  Eigen::MatrixXd g;    // ns × nv
  Eigen::MatrixXd cp;   // ns × n: ∂c_k/∂α
  Eigen::MatrixXd cpp;  // ns × n: ∂²c_k/∂α²
};

void cycle_terms(const Model& model, const Window& win, int t, const double* xt, bool second,
                 CycleTerms& out) {
  out.res = win.wtau.col(t);
  out.g.setZero(win.ns, model.nv);
  if (second) {
    out.cp.setZero(win.ns, model.n);
    out.cpp.setZero(win.ns, model.n);
  }
  for (int k = 0; k < model.n; ++k) {
    const auto& th = model.th[static_cast<std::size_t>(k)];
    const int c = model.col[static_cast<std::size_t>(k)];
    const double f = xt[c];
    Vector3 d, dp, dpp;
    model.directions(k, th.articulated ? xt[c + 1] : 0.0, d, &dp, &dpp);
    const Eigen::VectorXd ck = win.weighted_column(t, d, th.r);
    out.g.col(c) = ck;
    out.res -= f * ck;
    if (th.articulated) {
      const Eigen::VectorXd cpk = win.weighted_column(t, dp, th.r);
      out.g.col(c + 1) = f * cpk;
      if (second) {
        out.cp.col(k) = cpk;
        out.cpp.col(k) = win.weighted_column(t, dpp, th.r);
      }
    }
  }
}

double force_square(const Model& model, const double* xt) {
  double s = 0.0;
  for (int k = 0; k < model.n; ++k) s += xt[model.col[static_cast<std::size_t>(k)]] * xt[model.col[static_cast<std::size_t>(k)]];
  return s;
}

double window_objective(const Model& model, const Window& win, const Eigen::VectorXd& x,
                        Eigen::VectorXd* errors = nullptr) {
  double f = 0.0;
  CycleTerms terms;
  if (errors != nullptr) errors->resize(win.h);
  for (int t = 0; t < win.h; ++t) {
    const double* xt = x.data() + t * model.nv;
    cycle_terms(model, win, t, xt, false, terms);
    const double e2 = terms.res.squaredNorm();
    if (errors != nullptr) (*errors)[t] = std::sqrt(e2);
    f += e2 + win.eps * force_square(model, xt);
  }
  return f;
}

double infeasibility(const Window& win, const Eigen::VectorXd& x) {
  double v = 0.0;
  for (int i = 0; i < x.size(); ++i) v = std::max({v, win.xl[i] - x[i], x[i] - win.xu[i]});
  for (const Window::Link& l : win.links) {
    const double g = x[l.now] - x[l.prev];
    v = std::max({v, l.lo - g, g - l.hi});
  }
  return std::isfinite(v) ? v : kInf;
}

// The TNLP of one window; variables x = [cycle 0 | cycle 1 | …], nv each.
class WindowNlp : public Ipopt::TNLP {
 public:
  WindowNlp(const Model& model, const Window& win, const Eigen::VectorXd& start)
      : model_(model), win_(win), start_(start) {}

  Eigen::VectorXd solution;
  double objective = kInf;
  bool finished = false;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = win_.h * model_.nv;
    m = static_cast<Ipopt::Index>(win_.links.size());
    nnz_jac_g = 2 * m;
    nnz_h_lag = win_.h * model_.nv * (model_.nv + 1) / 2;
    index_style = TNLP::C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_l[i] = win_.xl[i];
      x_u[i] = win_.xu[i];
    }
    for (Ipopt::Index j = 0; j < m; ++j) {
      g_l[j] = win_.links[static_cast<std::size_t>(j)].lo;
      g_u[j] = win_.links[static_cast<std::size_t>(j)].hi;
    }
    return true;
  }

  // Forces in units of their limit, the objective in units of T_max²: the force and angle blocks of
  // the Hessian become commensurate (without it Ipopt crawls along the flat ε valley).
  bool get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index,
                              Ipopt::Number* x_scaling, bool& use_g_scaling, Ipopt::Index,
                              Ipopt::Number*) override {
    double fmax = 1.0;
    for (const auto& th : model_.th) fmax = std::max({fmax, std::abs(th.force.min), std::abs(th.force.max)});
    obj_scaling = 1.0 / (fmax * fmax);
    use_x_scaling = true;
    for (int t = 0; t < win_.h; ++t) {
      for (int k = 0; k < model_.n; ++k) {
        const auto& th = model_.th[static_cast<std::size_t>(k)];
        const int c = t * model_.nv + model_.col[static_cast<std::size_t>(k)];
        x_scaling[c] = 1.0 / std::max({1e-3, std::abs(th.force.min), std::abs(th.force.max)});
        if (th.articulated) x_scaling[c + 1] = 1.0;
      }
    }
    use_g_scaling = false;
    return true;
  }

  bool get_constraints_linearity(Ipopt::Index m, LinearityType* types) override {
    for (Ipopt::Index j = 0; j < m; ++j) types[j] = TNLP::LINEAR;
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool init_lambda,
                          Ipopt::Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Ipopt::Index i = 0; i < n; ++i) x[i] = std::clamp(start_[i], win_.xl[i], win_.xu[i]);
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& obj) override {
    obj = window_objective(model_, win_, Eigen::Map<const Eigen::VectorXd>(x, n));
    return std::isfinite(obj);
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    Eigen::Map<Eigen::VectorXd> g(grad, n);
    for (int t = 0; t < win_.h; ++t) {
      const double* xt = x + t * model_.nv;
      cycle_terms(model_, win_, t, xt, false, terms_);
      g.segment(t * model_.nv, model_.nv) = -2.0 * terms_.g.transpose() * terms_.res;
      for (int k = 0; k < model_.n; ++k) {
        const int c = model_.col[static_cast<std::size_t>(k)];
        g[t * model_.nv + c] += 2.0 * win_.eps * xt[c];
      }
    }
    return g.allFinite();
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    for (Ipopt::Index j = 0; j < m; ++j) {
      const Window::Link& l = win_.links[static_cast<std::size_t>(j)];
      g[j] = x[l.now] - x[l.prev];
    }
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* i_row, Ipopt::Index* j_col, Ipopt::Number* values) override {
    if (values == nullptr) {
      for (Ipopt::Index j = 0; j < m; ++j) {
        const Window::Link& l = win_.links[static_cast<std::size_t>(j)];
        i_row[2 * j] = j;
        j_col[2 * j] = l.now;
        i_row[2 * j + 1] = j;
        j_col[2 * j + 1] = l.prev;
      }
    } else {
      for (Ipopt::Index j = 0; j < m; ++j) {
        values[2 * j] = 1.0;
        values[2 * j + 1] = -1.0;
      }
    }
    return true;
  }

  // The constraints are linear: the Lagrangian's Hessian is obj_factor · ∇²f, block diagonal by cycle:
  //   2 GᵀG + 2ε (F, F) − 2 rᵀc'_k (F_k, α_k) − 2 F_k rᵀc''_k (α_k, α_k).
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* i_row, Ipopt::Index* j_col,
              Ipopt::Number* values) override {
    const int nv = model_.nv;
    if (values == nullptr) {
      int e = 0;
      for (int t = 0; t < win_.h; ++t)
        for (int i = 0; i < nv; ++i)
          for (int j = 0; j <= i; ++j) {
            i_row[e] = t * nv + i;
            j_col[e] = t * nv + j;
            ++e;
          }
      return true;
    }
    int e = 0;
    for (int t = 0; t < win_.h; ++t) {
      const double* xt = x + t * nv;
      cycle_terms(model_, win_, t, xt, true, terms_);
      Eigen::MatrixXd hb = 2.0 * terms_.g.transpose() * terms_.g;
      for (int k = 0; k < model_.n; ++k) {
        const int c = model_.col[static_cast<std::size_t>(k)];
        hb(c, c) += 2.0 * win_.eps;
        if (!model_.th[static_cast<std::size_t>(k)].articulated) continue;
        hb(c + 1, c) += -2.0 * terms_.res.dot(terms_.cp.col(k));
        hb(c + 1, c + 1) += -2.0 * xt[c] * terms_.res.dot(terms_.cpp.col(k));
      }
      for (int i = 0; i < nv; ++i)
        for (int j = 0; j <= i; ++j) values[e++] = obj_factor * hb(i, j);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution = Eigen::Map<const Eigen::VectorXd>(x, n);
    objective = obj_value;
    finished = true;
  }

 private:
  const Model& model_;
  const Window& win_;
  Eigen::VectorXd start_;
  CycleTerms terms_;
};

void check_inputs(const Eigen::MatrixXd& wrenches, DofSet dofs, const Eigen::MatrixXd& attitudes,
                  double dt_s, int num_thrusters, const Eigen::VectorXd& angles, const char* angles_name) {
  if (wrenches.rows() < 1 || wrenches.cols() != kNumDofs) {
    throw InputError("wrenches", "shape (" + std::to_string(wrenches.rows()) + ", " +
                                     std::to_string(wrenches.cols()) + ")",
                     "expected shape (T, 12) with T >= 1");
  }
  if (attitudes.cols() != 3 || (attitudes.rows() != 1 && attitudes.rows() != wrenches.rows())) {
    throw InputError("attitudes", "shape (" + std::to_string(attitudes.rows()) + ", " +
                                      std::to_string(attitudes.cols()) + ")",
                     "expected shape (" + std::to_string(wrenches.rows()) + ", 3) or (1, 3)");
  }
  if (!attitudes.allFinite()) throw InputError("attitudes", "(non-finite entry)", "must be finite");
  if (dofs.empty()) throw InputError("dofs", "{}", "need at least one DOF");
  for (Dof d : dofs.to_vector()) {
    if (!wrenches.col(index(d)).allFinite()) {
      throw InputError(std::string("wrenches[:, ") + to_string(d) + "]", "(non-finite entry)",
                       "must be finite on the controlled DOFs");
    }
  }
  if (!(dt_s > 0.0 && std::isfinite(dt_s))) throw InputError("dt_s", format_number(dt_s), "must be > 0 and finite");
  if (angles.size() != 0 && angles.size() != num_thrusters) {
    throw InputError(angles_name, "size " + std::to_string(angles.size()),
                     "expected one angle per thruster (" + std::to_string(num_thrusters) + ") or none");
  }
  if (!angles.allFinite()) throw InputError(angles_name, "(non-finite entry)", "must be finite");
}

Vector3 attitude_at(const Eigen::MatrixXd& attitudes, int t) {
  return attitudes.row(attitudes.rows() == 1 ? 0 : t).transpose();
}

// Violations of one applied cycle, accumulated into the run.
void account_limits(const Model& model, const Eigen::VectorXd& forces, const Eigen::VectorXd& angles,
                    const Eigen::VectorXd& previous_angles, double dt_s, AllocationRun& run) {
  for (int k = 0; k < model.n; ++k) {
    const auto& th = model.th[static_cast<std::size_t>(k)];
    run.max_force_violation =
        std::max({run.max_force_violation, th.force.min - forces[k], forces[k] - th.force.max});
    if (!th.articulated) continue;
    run.max_angle_violation =
        std::max({run.max_angle_violation, th.angle.min - angles[k], angles[k] - th.angle.max});
    run.max_rate_violation = std::max(
        run.max_rate_violation, std::abs(angles[k] - previous_angles[k]) - th.speed * dt_s);
  }
}

void start_run(AllocationRun& run, int cycles, int n) {
  run.forces_N.setZero(cycles, n);
  run.servo_angles_rad.setZero(cycles, n);
  run.wrench_achieved.setZero(cycles, kNumDofs);
  run.residual.setZero(cycles, kNumDofs);
  run.weighted_error.setZero(cycles);
}

void finish_run(AllocationRun& run) {
  const Eigen::Index t = run.weighted_error.size();
  run.rms_error = t > 0 ? std::sqrt(run.weighted_error.squaredNorm() / static_cast<double>(t)) : 0.0;
  run.max_error = t > 0 ? run.weighted_error.maxCoeff() : 0.0;
}

Eigen::VectorXd initial_angles(const Model& model, const Eigen::VectorXd& given) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(model.n);
  for (int k = 0; k < model.n; ++k) {
    const auto& th = model.th[static_cast<std::size_t>(k)];
    if (th.articulated) a[k] = std::clamp(given.size() ? given[k] : 0.0, th.angle.min, th.angle.max);
  }
  return a;
}

}  // namespace

struct ArticulatedReference::Impl {
  Vehicle seed_vehicle;
  ReferenceSettings settings;
  Model model;
  Allocator seed;  // the convex seed and the source of W
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;

  Impl(const Vehicle& vehicle, const ReferenceSettings& s)
      : seed_vehicle(seed_vehicle_of(vehicle, s.thrust)),
        settings(s),
        model(vehicle, s.thrust),
        seed(seed_vehicle, s.allocator) {
    app = new Ipopt::IpoptApplication();
    auto opt = app->Options();
    bool ok = true;
    ok &= opt->SetIntegerValue("print_level", s.print_level);
    ok &= opt->SetStringValue("sb", "yes");
    ok &= opt->SetStringValue("hessian_approximation", "exact");
    ok &= opt->SetStringValue("nlp_scaling_method", "user-scaling");
    ok &= opt->SetStringValue("mu_strategy", "adaptive");
    ok &= opt->SetStringValue("jac_c_constant", "yes");
    ok &= opt->SetStringValue("jac_d_constant", "yes");
    ok &= opt->SetNumericValue("tol", s.tolerance);
    ok &= opt->SetNumericValue("bound_push", 1e-6);
    ok &= opt->SetNumericValue("bound_frac", 1e-6);
    ok &= opt->SetIntegerValue("max_iter", s.max_iterations);
    std::istringstream no_options_file;
    if (!ok || app->Initialize(no_options_file) != Ipopt::Solve_Succeeded) {
      throw InputError("ReferenceSettings", "(Ipopt options)", "Ipopt rejected its options");
    }
  }

  static Vehicle seed_vehicle_of(const Vehicle& vehicle, ReferenceThrust thrust) {
    Vehicle v = vehicle;
    if (thrust == ReferenceThrust::forward_only) {
      for (ThrusterConfig& t : v.thrusters) {
        if (t.articulation) t.articulation->reversible = false;
      }
    }
    return v;
  }

  Window make_window(const Eigen::MatrixXd& wrenches, DofSet dofs, const Eigen::MatrixXd& attitudes,
                     double dt, const Eigen::VectorXd& angles, const Eigen::VectorXd& prev_forces) const {
    Window win;
    win.h = static_cast<int>(wrenches.rows());
    const Vector12& weights = seed.dof_weights();
    for (Dof d : dofs.to_vector()) win.rows.push_back(index(d));
    win.ns = static_cast<int>(win.rows.size());
    win.w.resize(win.ns);
    for (int i = 0; i < win.ns; ++i) win.w[i] = weights[win.rows[static_cast<std::size_t>(i)]];
    win.wtau.resize(win.ns, win.h);
    for (int t = 0; t < win.h; ++t) {
      const Vector3 rpy = attitude_at(attitudes, t);
      win.rot.push_back(rotation_from_euler(rpy));
      win.erate.push_back(euler_rate_matrix(rpy));
      for (int i = 0; i < win.ns; ++i)
        win.wtau(i, t) = win.w[i] * wrenches(t, win.rows[static_cast<std::size_t>(i)]);
    }
    // ε as the Allocator's: regularization · max diag(M_Sᵀ W² M_S) at the first cycle and angles.
    double diag = 1e-12;
    for (int k = 0; k < model.n; ++k) {
      Vector3 d, dp;
      model.directions(k, angles[k], d, &dp, nullptr);
      diag = std::max(diag, win.weighted_column(0, d, model.th[static_cast<std::size_t>(k)].r).squaredNorm());
      if (model.th[static_cast<std::size_t>(k)].articulated)
        diag = std::max(diag, win.weighted_column(0, dp, model.th[static_cast<std::size_t>(k)].r).squaredNorm());
    }
    win.eps = settings.allocator.regularization * diag;

    const int nv = model.nv;
    win.xl.resize(win.h * nv);
    win.xu.resize(win.h * nv);
    const bool have_prev = prev_forces.size() == model.n;
    for (int t = 0; t < win.h; ++t) {
      for (int k = 0; k < model.n; ++k) {
        const auto& th = model.th[static_cast<std::size_t>(k)];
        const int c = t * nv + model.col[static_cast<std::size_t>(k)];
        double lo = th.force.min, hi = th.force.max;
        if (t == 0 && have_prev && std::isfinite(th.slew)) {
          const double slo = std::max(lo, prev_forces[k] - th.slew * dt);
          const double shi = std::min(hi, prev_forces[k] + th.slew * dt);
          if (slo <= shi) {  // as the Allocator: a slew limit that conflicts with the hard limits is dropped
            lo = slo;
            hi = shi;
          }
        }
        win.xl[c] = lo;
        win.xu[c] = hi;
        if (t > 0 && std::isfinite(th.slew)) {
          win.links.push_back({c, c - nv, -th.slew * dt, th.slew * dt});
        }
        if (!th.articulated) continue;
        const double reach = (t + 1) * th.speed * dt;
        win.xl[c + 1] = std::max(th.angle.min, angles[k] - reach);
        win.xu[c + 1] = std::min(th.angle.max, angles[k] + reach);
        if (t > 0) win.links.push_back({c + 1, c + 1 - nv, -th.speed * dt, th.speed * dt});
      }
    }
    return win;
  }

  // Plan of the real-time convex Allocator over the window, from the same servo angles.
  Eigen::VectorXd convex_start(const Eigen::MatrixXd& wrenches, DofSet dofs,
                               const Eigen::MatrixXd& attitudes, double dt, const Eigen::VectorXd& angles) {
    Eigen::VectorXd x(wrenches.rows() * model.nv);
    seed.reset();
    seed.set_servo_angles(angles);
    for (int t = 0; t < wrenches.rows(); ++t) {
      const Vector12 tau = wrenches.row(t).transpose();
      const AllocationResult& r = seed.allocate(tau, dofs, attitude_at(attitudes, t), dt);
      for (int k = 0; k < model.n; ++k) {
        const int c = t * model.nv + model.col[static_cast<std::size_t>(k)];
        x[c] = r.forces_N[k];
        if (model.th[static_cast<std::size_t>(k)].articulated) x[c + 1] = r.servo_angles_rad[k];
      }
    }
    return x;
  }

  // Least-squares forces (clipped to their bounds) at the given angles of cycle t.
  void fit_forces(const Window& win, int t, Eigen::VectorXd& x) const {
    double* xt = x.data() + t * model.nv;
    Eigen::MatrixXd g(win.ns, model.n);
    for (int k = 0; k < model.n; ++k) {
      const auto& th = model.th[static_cast<std::size_t>(k)];
      Vector3 d;
      model.directions(k, th.articulated ? xt[model.col[static_cast<std::size_t>(k)] + 1] : 0.0, d, nullptr, nullptr);
      g.col(k) = win.weighted_column(t, d, th.r);
    }
    Eigen::MatrixXd h = g.transpose() * g;
    h.diagonal().array() += std::max(win.eps, 1e-9 * (1.0 + h.diagonal().maxCoeff()));
    const Eigen::VectorXd f = h.ldlt().solve(g.transpose() * win.wtau.col(t));
    for (int k = 0; k < model.n; ++k) {
      const int c = model.col[static_cast<std::size_t>(k)];
      xt[c] = std::clamp(f[k], win.xl[t * model.nv + c], win.xu[t * model.nv + c]);
    }
  }

  // "Slew to target": the static least-squares solution in each articulated thruster's base frame
  // (two columns at angle 0, no rate limit) for the window's last demand gives a target angle; the
  // servos turn towards it at full rate.
  Eigen::VectorXd target_start(const Window& win, const Eigen::VectorXd& angles) const {
    const int last = win.h - 1;
    const int nc = model.nv;  // one column per fixed thruster, two per articulated: as the variables
    Eigen::MatrixXd g(win.ns, nc);
    for (int k = 0; k < model.n; ++k) {
      const auto& th = model.th[static_cast<std::size_t>(k)];
      const int c = model.col[static_cast<std::size_t>(k)];
      Vector3 d, dp;
      model.directions(k, 0.0, d, &dp, nullptr);
      g.col(c) = win.weighted_column(last, d, th.r);
      if (th.articulated) g.col(c + 1) = win.weighted_column(last, dp, th.r);
    }
    Eigen::MatrixXd h = g.transpose() * g;
    h.diagonal().array() += std::max(win.eps, 1e-9 * (1.0 + h.diagonal().maxCoeff()));
    const Eigen::VectorXd z = h.ldlt().solve(g.transpose() * win.wtau.col(last));
    Eigen::VectorXd x = Eigen::VectorXd::Zero(win.h * model.nv);
    for (int k = 0; k < model.n; ++k) {
      const auto& th = model.th[static_cast<std::size_t>(k)];
      if (!th.articulated) continue;
      const int c = model.col[static_cast<std::size_t>(k)];
      double target = angles[k];
      if (std::hypot(z[c], z[c + 1]) > 1e-9) {
        target = std::atan2(z[c + 1], z[c]);
        if (th.force.min < 0.0 && std::abs(target) > kPi / 2) target -= std::copysign(kPi, target);
        target = std::clamp(target, th.angle.min, th.angle.max);
      }
      // The window's angle bounds are the full-rate reach: clamping into them turns at full rate.
      for (int t = 0; t < win.h; ++t) {
        x[t * model.nv + c + 1] = std::clamp(target, win.xl[t * model.nv + c + 1], win.xu[t * model.nv + c + 1]);
      }
    }
    for (int t = 0; t < win.h; ++t) fit_forces(win, t, x);
    return x;
  }

  Eigen::VectorXd hold_start(const Window& win, const Eigen::VectorXd& angles) const {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(win.h * model.nv);
    for (int t = 0; t < win.h; ++t) {
      for (int k = 0; k < model.n; ++k)
        if (model.th[static_cast<std::size_t>(k)].articulated)
          x[t * model.nv + model.col[static_cast<std::size_t>(k)] + 1] = angles[k];
      fit_forces(win, t, x);
    }
    return x;
  }

  ReferencePlan solve(const Eigen::MatrixXd& wrenches, DofSet dofs, const Eigen::MatrixXd& attitudes,
                      double dt, const Eigen::VectorXd& angles, const Eigen::VectorXd& prev_forces,
                      const Eigen::VectorXd* warm) {
    const Window win = make_window(wrenches, dofs, attitudes, dt, angles, prev_forces);
    std::vector<std::pair<std::string, Eigen::VectorXd>> starts;
    starts.emplace_back("warm", warm != nullptr ? *warm : hold_start(win, angles));
    Eigen::VectorXd convex;
    if (settings.convex_seed) {
      convex = convex_start(wrenches, dofs, attitudes, dt, angles);
      starts.emplace_back("convex", convex);
    }
    if (settings.target_seed) starts.emplace_back("target", target_start(win, angles));

    ReferencePlan plan;
    Eigen::VectorXd best;
    double best_obj = kInf;
    auto consider = [&](const std::string& name, const Eigen::VectorXd& x, int status) {
      if (x.size() != win.h * model.nv || !x.allFinite()) return;
      if (infeasibility(win, x) > kFeasibilityTolerance) return;
      const double obj = window_objective(model, win, x);
      // Ties go to the earlier candidate (Ipopt solutions come first).
      if (obj < best_obj * (1.0 - 1e-12) || best.size() == 0) {
        best_obj = obj;
        best = x;
        plan.start = name;
        plan.ipopt_status = status;
      }
    };
    for (const auto& [name, x0] : starts) {
      Ipopt::SmartPtr<WindowNlp> nlp = new WindowNlp(model, win, x0);
      const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
      if (Ipopt::IsValid(app->Statistics())) plan.iterations += app->Statistics()->IterationCount();
      const bool solved = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
      plan.solved = plan.solved || (solved && nlp->finished);
      if (nlp->finished) consider(name, nlp->solution, static_cast<int>(status));
    }
    if (settings.convex_seed) consider("convex plan", convex, 0);
    if (best.size() == 0) {  // nothing feasible (cannot happen with the convex plan): hold, forces fitted
      best = hold_start(win, angles);
      plan.start = "hold";
      plan.ipopt_status = -1;
    }
    // Cycle 0 is applied: project it onto its bounds so that they hold exactly.
    for (int i = 0; i < model.nv; ++i) best[i] = std::clamp(best[i], win.xl[i], win.xu[i]);

    plan.objective = window_objective(model, win, best, &plan.weighted_error);
    plan.forces_N.setZero(win.h, model.n);
    plan.servo_angles_rad.setZero(win.h, model.n);
    for (int t = 0; t < win.h; ++t) {
      for (int k = 0; k < model.n; ++k) {
        const int c = t * model.nv + model.col[static_cast<std::size_t>(k)];
        plan.forces_N(t, k) = best[c];
        if (model.th[static_cast<std::size_t>(k)].articulated) plan.servo_angles_rad(t, k) = best[c + 1];
      }
    }
    return plan;
  }
};

ArticulatedReference::ArticulatedReference(const Vehicle& vehicle, ReferenceSettings settings) {
  if (vehicle.thrusters.empty()) throw InputError("vehicle.thrusters", "[]", "need at least one thruster");
  if (settings.horizon < 1) {
    throw InputError("settings.horizon", std::to_string(settings.horizon), "must be >= 1");
  }
  if (settings.max_iterations < 1) {
    throw InputError("settings.max_iterations", std::to_string(settings.max_iterations), "must be >= 1");
  }
  if (!(settings.tolerance > 0.0 && std::isfinite(settings.tolerance))) {
    throw InputError("settings.tolerance", format_number(settings.tolerance), "must be > 0 and finite");
  }
  if (settings.print_level < 0 || settings.print_level > 12) {
    throw InputError("settings.print_level", std::to_string(settings.print_level), "must be in [0, 12]");
  }
  impl_ = std::make_unique<Impl>(vehicle, settings);
}

ArticulatedReference::~ArticulatedReference() = default;
ArticulatedReference::ArticulatedReference(ArticulatedReference&&) noexcept = default;
ArticulatedReference& ArticulatedReference::operator=(ArticulatedReference&&) noexcept = default;

const ReferenceSettings& ArticulatedReference::settings() const noexcept { return impl_->settings; }
int ArticulatedReference::num_thrusters() const noexcept { return impl_->model.n; }
const Vector12& ArticulatedReference::dof_weights() const noexcept { return impl_->seed.dof_weights(); }

namespace {
void check_thruster(int k, int n) {
  if (k < 0 || k >= n) {
    throw InputError("thruster", std::to_string(k), "must be an index in [0, " + std::to_string(n) + ")");
  }
}
}  // namespace

Limits ArticulatedReference::force_limits(int thruster) const {
  check_thruster(thruster, impl_->model.n);
  return impl_->model.th[static_cast<std::size_t>(thruster)].force;
}
Limits ArticulatedReference::angle_limits(int thruster) const {
  check_thruster(thruster, impl_->model.n);
  return impl_->model.th[static_cast<std::size_t>(thruster)].angle;
}
double ArticulatedReference::speed_rad_s(int thruster) const {
  check_thruster(thruster, impl_->model.n);
  return impl_->model.th[static_cast<std::size_t>(thruster)].speed;
}

ReferencePlan ArticulatedReference::solve_window(const Eigen::MatrixXd& wrenches, DofSet dofs,
                                                 const Eigen::MatrixXd& attitudes, double dt_s,
                                                 const Eigen::VectorXd& angles_rad,
                                                 const Eigen::VectorXd& previous_forces_N) {
  const int n = impl_->model.n;
  check_inputs(wrenches, dofs, attitudes, dt_s, n, angles_rad, "angles_rad");
  if (previous_forces_N.size() != 0 && previous_forces_N.size() != n) {
    throw InputError("previous_forces_N", "size " + std::to_string(previous_forces_N.size()),
                     "expected one force per thruster (" + std::to_string(n) + ") or none");
  }
  return impl_->solve(wrenches, dofs, attitudes, dt_s, initial_angles(impl_->model, angles_rad),
                      previous_forces_N, nullptr);
}

AllocationRun ArticulatedReference::run(const Eigen::MatrixXd& wrenches, DofSet dofs,
                                        const Eigen::MatrixXd& attitudes, double dt_s,
                                        const Eigen::VectorXd& initial_angles_rad) {
  const Model& model = impl_->model;
  check_inputs(wrenches, dofs, attitudes, dt_s, model.n, initial_angles_rad, "initial_angles_rad");
  const auto t0 = Clock::now();
  const int cycles = static_cast<int>(wrenches.rows());
  const int horizon = impl_->settings.horizon;
  AllocationRun run;
  start_run(run, cycles, model.n);
  Eigen::VectorXd angles = initial_angles(model, initial_angles_rad);
  Eigen::VectorXd prev_forces = Eigen::VectorXd::Zero(model.n);  // at rest, as the Allocator
  Eigen::VectorXd warm;
  const Vector12& weights = impl_->seed.dof_weights();
  for (int t = 0; t < cycles; ++t) {
    const int h = std::min(horizon, cycles - t);
    const Eigen::MatrixXd att = attitudes.rows() == 1 ? attitudes : Eigen::MatrixXd(attitudes.middleRows(t, h));
    ReferencePlan plan = impl_->solve(wrenches.middleRows(t, h), dofs, att, dt_s, angles, prev_forces,
                                      warm.size() == h * model.nv ? &warm : nullptr);
    ++run.windows;
    if (!plan.solved) ++run.unsolved_windows;
    run.iterations += plan.iterations;

    const Eigen::VectorXd forces = plan.forces_N.row(0).transpose();
    const Eigen::VectorXd new_angles = plan.servo_angles_rad.row(0).transpose();
    account_limits(model, forces, new_angles, angles, dt_s, run);
    run.forces_N.row(t) = forces.transpose();
    run.servo_angles_rad.row(t) = new_angles.transpose();
    const Vector12 w = wrench_of(model, attitude_at(attitudes, t), forces, new_angles);
    run.wrench_achieved.row(t) = w.transpose();
    double e2 = 0.0;
    for (Dof d : dofs.to_vector()) {
      const int i = index(d);
      run.residual(t, i) = wrenches(t, i) - w[i];
      e2 += std::pow(weights[i] * run.residual(t, i), 2);
    }
    run.weighted_error[t] = std::sqrt(e2);
    angles = new_angles;
    prev_forces = forces;

    // Shift the plan by one cycle for the next window (repeat its last cycle when the window keeps
    // its length).
    const int next_h = std::min(horizon, cycles - t - 1);
    warm.resize(next_h * model.nv);
    for (int s = 0; s < next_h; ++s) {
      const int from = std::min(s + 1, h - 1);
      for (int k = 0; k < model.n; ++k) {
        const int c = model.col[static_cast<std::size_t>(k)];
        warm[s * model.nv + c] = plan.forces_N(from, k);
        if (model.th[static_cast<std::size_t>(k)].articulated) warm[s * model.nv + c + 1] = plan.servo_angles_rad(from, k);
      }
    }
  }
  run.max_rate_violation = std::max(run.max_rate_violation, 0.0);
  run.max_angle_violation = std::max(run.max_angle_violation, 0.0);
  run.max_force_violation = std::max(run.max_force_violation, 0.0);
  finish_run(run);
  run.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return run;
}

AllocationRun run_convex(const Vehicle& vehicle, const Eigen::MatrixXd& wrenches, DofSet dofs,
                         const Eigen::MatrixXd& attitudes, double dt_s,
                         const AllocatorSettings& settings, const Eigen::VectorXd& initial_angles_rad) {
  const Model model(vehicle, ReferenceThrust::as_configured);
  check_inputs(wrenches, dofs, attitudes, dt_s, model.n, initial_angles_rad, "initial_angles_rad");
  const auto t0 = Clock::now();
  Allocator allocator(vehicle, settings);
  Eigen::VectorXd angles = initial_angles(model, initial_angles_rad);
  allocator.set_servo_angles(angles);
  const int cycles = static_cast<int>(wrenches.rows());
  AllocationRun run;
  start_run(run, cycles, model.n);
  for (int t = 0; t < cycles; ++t) {
    const Vector12 tau = wrenches.row(t).transpose();
    const AllocationResult& r = allocator.allocate(tau, dofs, attitude_at(attitudes, t), dt_s);
    account_limits(model, r.forces_N, r.servo_angles_rad, angles, dt_s, run);
    run.forces_N.row(t) = r.forces_N.transpose();
    run.servo_angles_rad.row(t) = r.servo_angles_rad.transpose();
    run.wrench_achieved.row(t) = r.wrench_achieved.transpose();
    run.residual.row(t) = r.residual.transpose();
    run.weighted_error[t] = (allocator.dof_weights().array() * r.residual.array()).matrix().norm();
    angles = r.servo_angles_rad;
  }
  run.max_rate_violation = std::max(run.max_rate_violation, 0.0);
  run.max_angle_violation = std::max(run.max_angle_violation, 0.0);
  run.max_force_violation = std::max(run.max_force_violation, 0.0);
  finish_run(run);
  run.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return run;
}

}  // namespace mvp
