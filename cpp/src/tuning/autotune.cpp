#include "mvp/tuning/autotune.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include <nlopt.hpp>

#include "mvp/allocation/allocator.hpp"
#include "mvp/core/error.hpp"
#include "mvp/runtime/simulated_loop.hpp"

namespace mvp {
namespace {

constexpr double kDeg = kPi / 180.0;
constexpr double kBand = 0.02;  // settling band, fraction of the step
constexpr const char* kCornerNames[] = {"", "M+D-", "M-D+", "M+D+", "M-D-"};

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// Body velocity index (0..5: u v w p q r) a mode DOF acts on (at level attitude, heading north).
int velocity_index(Dof d) { return index(d) % 6; }
bool is_velocity(Dof d) { return index(d) >= 6; }

double default_step(Dof d) {
  switch (d) {
    case Dof::x: case Dof::y: case Dof::z: return 1.0;
    case Dof::roll: case Dof::pitch: return 10.0 * kDeg;
    case Dof::yaw: return 90.0 * kDeg;
    case Dof::u: case Dof::v: return 0.5;
    case Dof::w: return 0.2;
    case Dof::p: case Dof::q: return 0.05;
    case Dof::r: return 0.1;
  }
  return 1.0;
}

double default_sse(Dof d) {
  const int i = index(d) % 6;
  return i < 3 ? 0.01 : 0.5 * kDeg;  // 1 cm, 1 cm/s; 0.5°, 0.5°/s
}

const ControlMode& find_mode_or_throw(const Vehicle& v, const std::string& mode) {
  const ControlMode* m = v.find_mode(mode);
  if (m == nullptr) {
    std::string names;
    for (const auto& c : v.control_modes) names += (names.empty() ? "" : ", ") + c.name;
    throw InputError("mode", mode,
                     "expected a control mode of vehicle " + v.name + " (defined: " +
                         (names.empty() ? "none" : names) + ")");
  }
  return *m;
}

int mode_index_of(const Vehicle& v, const std::string& mode) {
  for (std::size_t i = 0; i < v.control_modes.size(); ++i)
    if (v.control_modes[i].name == mode) return static_cast<int>(i);
  return -1;
}

double total_inertia(const Vehicle& v, int k) {
  const double rb = k < 3 ? v.body.mass_kg : v.body.inertia_kg_m2(k - 3, k - 3);
  return rb + v.hydrodynamics.added_mass(k, k);
}

DofSet velocity_set(const ControlMode& mode) {
  DofSet s;
  for (Dof d : mode.dofs.to_vector()) s.insert(static_cast<Dof>(6 + velocity_index(d)));
  return s;
}

bool all_zero(const ControlMode& m) {
  for (Dof d : m.dofs.to_vector()) {
    const PidGains& g = m.gain(d);
    if (g.p != 0.0 || g.i != 0.0 || g.d != 0.0) return false;
  }
  return true;
}

void check_positive(double v, const std::string& path, const char* expected) {
  if (!(v > 0.0) || !std::isfinite(v)) throw InputError(path, format_number(v), expected);
}

}  // namespace

const char* to_string(TuningAlgorithm a) noexcept {
  return a == TuningAlgorithm::cobyla ? "cobyla" : "auglag_bobyqa";
}

std::vector<TuningStep> default_tuning_steps(const Vehicle& vehicle, const std::string& mode,
                                             double settle_s) {
  const ControlMode& m = find_mode_or_throw(vehicle, mode);
  check_positive(settle_s, "settle_s", "must be > 0 s and finite");
  std::vector<TuningStep> out;
  for (Dof d : m.dofs.to_vector()) {
    TuningStep s;
    s.dof = d;
    s.step = default_step(d);
    s.settle_s = d == Dof::u ? std::min(settle_s, 20.0) : settle_s;
    s.sse = default_sse(d);
    out.push_back(s);
  }
  return out;
}

Vehicle corner_vehicle(const Vehicle& vehicle, DofSet velocity_dofs, const ModelSpread& spread,
                       int corner) {
  if (corner < 0 || corner > 4)
    throw InputError("corner", std::to_string(corner), "expected 0 (nominal) to 4");
  Vehicle v = vehicle;
  if (corner == 0) return v;
  const double sm = (corner == 1 || corner == 3) ? 1.0 : -1.0;  // M+ in corners 1 and 3
  const double sd = (corner == 2 || corner == 3) ? 1.0 : -1.0;  // D+ in corners 2 and 3
  for (Dof d : velocity_dofs.to_vector()) {
    const int k = velocity_index(d);
    v.hydrodynamics.added_mass(k, k) += sm * spread.inertia[k] * total_inertia(vehicle, k);
    v.hydrodynamics.linear_damping(k, k) *= std::max(0.0, 1.0 + sd * spread.linear_damping[k]);
    v.hydrodynamics.quadratic_damping(k, k) *= std::max(0.0, 1.0 + sd * spread.quadratic_damping[k]);
  }
  return v;
}

Vector12 available_wrench(const Vehicle& vehicle, const std::string& mode) {
  const ControlMode& m = find_mode_or_throw(vehicle, mode);
  Allocator alloc(vehicle);
  Vector12 out = Vector12::Zero();
  for (Dof d : m.dofs.to_vector()) {
    double reach = kInf;
    for (double sign : {1.0, -1.0}) {
      alloc.reset();
      Vector12 tau = Vector12::Zero();
      tau[index(d)] = sign * 1e5;
      double got = 0.0;
      for (int it = 0; it < 60; ++it) {  // let servos swing to where they serve best
        const AllocationResult& r = alloc.allocate(tau, m.dofs, Vector3::Zero(), 0.05);
        got = std::abs(r.wrench_achieved[index(d)]);
      }
      reach = std::min(reach, got);
    }
    out[index(d)] = reach;
  }
  return out;
}

ControlMode simc_gains(const Vehicle& vehicle, const std::string& mode,
                       const std::vector<TuningStep>& steps, double control_rate_Hz,
                       double thruster_time_constant_s) {
  ControlMode out = find_mode_or_throw(vehicle, mode);
  check_positive(control_rate_Hz, "control_rate_Hz", "must be > 0 Hz and finite");
  const Vector12 reach = available_wrench(vehicle, mode);
  // Effective delay: the thrusters' lag (the smaller time constant, Skogestad's half rule puts it
  // in the delay) and half a control period of sample and hold.
  const double theta = std::max(0.0, thruster_time_constant_s) + 0.5 / control_rate_Hz;
  for (Dof d : out.dofs.to_vector()) {
    PidGains& g = out.gains[static_cast<std::size_t>(index(d))];
    g.p = g.i = g.d = 0.0;
    const double tau_max = reach[index(d)];
    if (!(tau_max > 1e-9)) continue;  // no authority: leave the DOF at 0
    double delta = default_step(d);
    for (const auto& s : steps)
      if (s.dof == d) delta = std::abs(s.step);
    const int k = velocity_index(d);
    const double M = total_inertia(vehicle, k);
    const double Dl = vehicle.hydrodynamics.linear_damping(k, k);
    const double Dq = vehicle.hydrodynamics.quadratic_damping(k, k);
    const double kick = 0.5 * tau_max;  // the step's proportional kick stays within half the reach
    if (is_velocity(d)) {
      // First order + delay: K = 1/D, τ1 = M/D (D linearised at the middle of the step). PI:
      // Kc = τ1 / (K (τc + θ)) = M / (τc + θ), τI = min(τ1, 4 (τc + θ)).
      const double D = Dl + Dq * delta;
      const double lambda = std::max(2.0 * theta, M * delta / kick);  // τc + θ with τc ≥ θ
      const double kc = M / lambda;
      const double ti = D > 0.0 ? std::min(M / D, 4.0 * lambda) : 4.0 * lambda;
      g.p = kc;
      g.i = kc / ti;
      g.d = 0.0;
    } else {
      // Position: an integrator on the velocity's first order, k' = 1/D, τ2 = M/D; SIMC's
      // integrating-with-lag PID (Kc = 1/(k' λ), τI = 4λ, τD = τ2), or the double integrator
      // 1/(M s²) (Kc = M/(4λ²), τI = τD = 4λ) when τ2 ≥ 4λ; series form, then parallel.
      const double D = Dl;
      double lambda = 2.0 * theta;
      for (int it = 0; it < 200; ++it) {
        const double tau2 = D > 0.0 ? M / D : kInf;
        double kc, ti, td;
        if (tau2 >= 4.0 * lambda) {
          kc = M / (4.0 * lambda * lambda);
          ti = td = 4.0 * lambda;
        } else {
          kc = D / lambda;
          ti = 4.0 * lambda;
          td = tau2;
        }
        g.p = kc * (1.0 + td / ti);
        g.i = kc / ti;
        g.d = kc * td;
        if (g.p * delta <= kick) break;
        lambda *= 1.1;
      }
    }
  }
  return out;
}

Vehicle with_gains(const Vehicle& vehicle, const ControlMode& gains) {
  Vehicle v = vehicle;
  const int i = mode_index_of(v, gains.name);
  if (i < 0) find_mode_or_throw(v, gains.name);  // throws, naming the modes
  ControlMode& m = v.control_modes[static_cast<std::size_t>(i)];
  for (Dof d : m.dofs.to_vector())
    m.gains[static_cast<std::size_t>(index(d))] = gains.gain(d);
  return v;
}

// The runs flown, by (model, run, the bits of every gain fly() reads): the searches come back to gains
// they have flown (a stage's start, the judgement after a stage), and stage 1's disturbance run
// with the gains the previous DOF's stage ended on.
struct TuningObjective::Memo {
  using Key = std::vector<std::uint64_t>;
  std::mutex mutex;
  std::map<Key, ScenarioFigures> runs;
  long flown = 0, reused = 0;
};

namespace {

std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

}  // namespace

TuningObjective::TuningObjective(const Vehicle& vehicle, TuningOptions options)
    : vehicle_(vehicle), options_(std::move(options)), memo_(std::make_shared<Memo>()) {
  mode_ = find_mode_or_throw(vehicle_, options_.mode);
  mode_index_ = mode_index_of(vehicle_, options_.mode);
  if (options_.steps.empty()) options_.steps = default_tuning_steps(vehicle_, options_.mode, options_.settle_s);
  for (std::size_t i = 0; i < options_.steps.size(); ++i) {
    const auto& s = options_.steps[i];
    const std::string p = "steps[" + std::to_string(i) + "]";
    if (!mode_.dofs.contains(s.dof))
      throw InputError(p + ".dof", to_string(s.dof),
                       "expected a DOF of mode " + mode_.name + " " + mode_.dofs.to_string());
    if (!(s.step != 0.0) || !std::isfinite(s.step))
      throw InputError(p + ".step", format_number(s.step), "must be nonzero and finite");
    check_positive(s.settle_s, p + ".settle_s", "must be > 0 s and finite");
    check_positive(s.overshoot_percent, p + ".overshoot_percent", "must be > 0 and finite");
    check_positive(s.sse, p + ".sse", "must be > 0 and finite");
    if (!(s.duration_s >= 0.0) || !std::isfinite(s.duration_s))
      throw InputError(p + ".duration_s", format_number(s.duration_s), "must be >= 0 s (0: automatic)");
  }
  check_positive(options_.control_rate_Hz, "control_rate_Hz", "must be > 0 Hz and finite");
  if (!(options_.physics_rate_Hz >= options_.control_rate_Hz) || !std::isfinite(options_.physics_rate_Hz))
    throw InputError("physics_rate_Hz", format_number(options_.physics_rate_Hz),
                     "must be >= the control rate (" + format_number(options_.control_rate_Hz) + " Hz) and finite");
  if (options_.threads < 1)
    throw InputError("threads", std::to_string(options_.threads), "must be >= 1");
  if (options_.max_evaluations < 0)
    throw InputError("max_evaluations", std::to_string(options_.max_evaluations), "must be >= 0 (0: no joint stage)");
  if (options_.dof_evaluations < 0)
    throw InputError("dof_evaluations", std::to_string(options_.dof_evaluations), "must be >= 0 (0: no per-DOF stage)");
  check_positive(options_.gain_range, "gain_range", "must be > 1 and finite");
  check_positive(options_.gain_floor, "gain_floor", "must be in (0, 1)");
  if (!(options_.gain_range > 1.0)) throw InputError("gain_range", format_number(options_.gain_range), "must be > 1");
  if (!(options_.gain_floor < 1.0)) throw InputError("gain_floor", format_number(options_.gain_floor), "must be < 1");
  if (!(options_.effort_weight >= 0.0))
    throw InputError("effort_weight", format_number(options_.effort_weight), "must be >= 0");
  if (!(options_.itae_ratio >= 0.0) || !std::isfinite(options_.itae_ratio))
    throw InputError("itae_ratio", format_number(options_.itae_ratio), "must be >= 0 and finite (0: no ITAE constraint)");
  const int n_models = options_.corners ? 5 : 1;
  const DofSet vel = velocity_set(mode_);
  for (int c = 0; c < n_models; ++c) models_.push_back(corner_vehicle(vehicle_, vel, options_.spread, c));
  reference_itae_.assign(models_.size() * options_.steps.size(), kNaN);
}

void TuningObjective::set_reference(const TuningEvaluation& reference) {
  const std::size_t n_steps = options_.steps.size();
  reference_itae_.assign(models_.size() * n_steps, kNaN);
  // A run's step: the first step of its DOF and size not yet taken on its model (steps may repeat a DOF).
  std::vector<bool> taken(reference_itae_.size(), false);
  for (const auto& f : reference.runs) {
    if (f.disturbance || f.corner < 0 || static_cast<std::size_t>(f.corner) >= models_.size()) continue;
    for (std::size_t r = 0; r < n_steps; ++r) {
      const std::size_t at = static_cast<std::size_t>(f.corner) * n_steps + r;
      if (options_.steps[r].dof != f.dof || taken[at]) continue;
      taken[at] = true;
      reference_itae_[at] = f.itae;
      break;
    }
  }
}

long TuningObjective::runs_flown() const noexcept {
  std::lock_guard<std::mutex> lock(memo_->mutex);
  return memo_->flown;
}

long TuningObjective::runs_reused() const noexcept {
  std::lock_guard<std::mutex> lock(memo_->mutex);
  return memo_->reused;
}

double TuningObjective::run_length_s(int run) const noexcept {
  if (run >= static_cast<int>(options_.steps.size())) return options_.current_duration_s;
  const auto& s = options_.steps[static_cast<std::size_t>(run)];
  return options_.step_time_s + (s.duration_s > 0.0 ? s.duration_s : 1.4 * s.settle_s + 2.0);
}

ScenarioFigures TuningObjective::fly(const ControlMode& gains, int model, int run) const {
  const int n_steps = static_cast<int>(options_.steps.size());
  const bool disturbance = run >= n_steps;
  ScenarioFigures f;
  f.corner = model;
  f.disturbance = disturbance;
  SimulatedLoopSettings settings;
  settings.loop.control_rate_Hz = options_.control_rate_Hz;
  settings.physics_rate_Hz = options_.physics_rate_Hz;
  settings.thruster_time_constant_s = options_.thruster_time_constant_s;
  if (disturbance) settings.current_ned_m_s = options_.current_ned_m_s;
  ControlMode g = mode_;
  for (Dof d : g.dofs.to_vector()) g.gains[static_cast<std::size_t>(index(d))] = gains.gain(d);
  g.name = mode_.name;
  SimulatedLoop loop(with_gains(models_[static_cast<std::size_t>(model)], g), settings);
  Vector12 start = Vector12::Zero();
  start[2] = 2.0;
  loop.reset(start);
  LoopEvent hold;
  hold.time_s = 0.0;
  hold.mode = mode_index_;
  hold.dofs = mode_.dofs;
  hold.setpoint = start;  // velocities 0
  std::vector<LoopEvent> events{hold};
  double duration, t0 = 0.0, delta = 1.0, target = 0.0;
  int col = 0;
  TuningStep step;
  if (!disturbance) {
    step = options_.steps[static_cast<std::size_t>(run)];
    f.dof = step.dof;
    f.name = to_string(step.dof);
    col = index(step.dof);
    delta = step.step;
    target = start[col] + delta;
    t0 = options_.step_time_s;
    LoopEvent e;
    e.time_s = t0;
    e.dofs.insert(step.dof);
    e.setpoint = start;
    e.setpoint[col] = target;
    events.push_back(e);
    duration = t0 + (step.duration_s > 0.0 ? step.duration_s : 1.4 * step.settle_s + 2.0);
  } else {
    f.name = "current";
    duration = options_.current_duration_s;
  }
  if (model > 0) f.name += std::string("@") + kCornerNames[model];
  const LoopLog& log = loop.run(duration, events);
  const int rows = log.rows, nt = log.thrusters;
  const double dt = 1.0 / options_.control_rate_Hz;
  const auto& thr = vehicle_.thrusters;
  // Effort and max thrust, every run.
  for (int r = 0; r < rows; ++r) {
    double e = 0.0;
    for (int k = 0; k < nt; ++k) {
      const double F = log.thrust_actual_N[static_cast<std::size_t>(r * nt + k)];
      const auto& lim = thr[static_cast<std::size_t>(k)].effective_limits_N;
      const double fmax = std::max({std::abs(lim.min), std::abs(lim.max), 1e-9});
      e += (F / fmax) * (F / fmax);
      f.max_thrust_N = std::max(f.max_thrust_N, std::abs(F));
    }
    f.effort_s += (nt > 0 ? e / nt : 0.0) * dt;
  }
  auto value = [&](int r, int c) { return log.state[static_cast<std::size_t>(r * 12 + c)]; };
  if (!disturbance) {
    const bool angle = is_angle(step.dof);
    const double band = kBand * std::abs(delta);
    int last_out = -1, first = -1, n_after = 0;
    double peak = 0.0, e_end = 0.0;
    std::vector<double> err(static_cast<std::size_t>(rows), 0.0);
    for (int r = 0; r < rows; ++r) {
      const double t = log.time_s[static_cast<std::size_t>(r)];
      double e = target - value(r, col);
      if (angle) e = wrap(e);
      err[static_cast<std::size_t>(r)] = e;
      if (!std::isfinite(e)) e = 1e3 * std::abs(delta);
      if (t < t0 - 1e-9) continue;
      if (first < 0) first = r;
      ++n_after;
      const double progress = 1.0 - e / delta;
      peak = std::max(peak, progress);
      f.itae += (t - t0) * std::abs(e) / std::abs(delta) * dt;
      if (std::abs(e) > band) last_out = r;
      e_end = std::abs(e);
    }
    f.overshoot_percent = std::max(0.0, peak - 1.0) * 100.0;
    const double t_end = log.time_s.empty() ? 0.0 : log.time_s.back();
    if (last_out < 0) f.settling_time_s = 0.0;
    else if (last_out == rows - 1) f.settling_time_s = kNaN;
    else f.settling_time_s = log.time_s[static_cast<std::size_t>(last_out + 1)] - t0;
    // Steady state: mean |e| over the last 10 % of the run.
    const double window = 0.1 * t_end;
    double s = 0.0;
    int n = 0;
    for (int r = 0; r < rows; ++r)
      if (log.time_s[static_cast<std::size_t>(r)] >= t_end - window) {
        s += std::abs(err[static_cast<std::size_t>(r)]);
        ++n;
      }
    f.steady_state_error = n > 0 ? s / n : kNaN;
    // Never settled or not finite: graded (run length plus the final error in bands).
    f.max_held_deviation = 0.0;
    f.met = std::isfinite(f.settling_time_s) && f.settling_time_s <= step.settle_s &&
            f.overshoot_percent <= step.overshoot_percent && f.steady_state_error <= step.sse;
    (void)e_end;
  } else {
    // Held DOFs: ITAE of each mode DOF by its step size; z and angles against the held bounds.
    for (Dof d : mode_.dofs.to_vector()) {
      const int c = index(d);
      double size = default_step(d);
      for (const auto& s : options_.steps)
        if (s.dof == d) size = std::abs(s.step);
      const bool held = d == Dof::z || is_angle(d);
      const double bound = d == Dof::z ? options_.held_position_m : options_.held_angle_rad;
      for (int r = 0; r < rows; ++r) {
        double e = start[c] - value(r, c);
        if (is_angle(d)) e = wrap(e);
        if (!std::isfinite(e)) e = 1e3 * size;
        f.itae += log.time_s[static_cast<std::size_t>(r)] * std::abs(e) / size * dt;
        if (held) f.max_held_deviation = std::max(f.max_held_deviation, std::abs(e) / bound);
      }
    }
    f.settling_time_s = 0.0;
    f.met = f.max_held_deviation <= 1.0;
  }
  return f;
}

TuningEvaluation TuningObjective::evaluate(const ControlMode& gains, const std::vector<int>& subset) const {
  const int all = runs_per_model();
  std::vector<int> which = subset;
  if (which.empty())
    for (int r = 0; r < all; ++r) which.push_back(r);
  for (int r : which)
    if (r < 0 || r >= all) throw InputError("subset", std::to_string(r), "expected run indices 0.." + std::to_string(all - 1));
  const int per = static_cast<int>(which.size());
  const int n = static_cast<int>(models_.size()) * per;
  std::vector<ScenarioFigures> runs(static_cast<std::size_t>(n));
  // The runs not flown yet with these gains, longest first (the threads then end together).
  Memo::Key gain_key;
  for (Dof d : mode_.dofs.to_vector()) {
    const PidGains& g = gains.gain(d);
    for (double x : {g.p, g.i, g.d, g.integral_limit, g.output_limit}) gain_key.push_back(bits(x));
  }
  std::vector<Memo::Key> keys(static_cast<std::size_t>(n), gain_key);
  std::vector<int> todo;
  {
    std::lock_guard<std::mutex> lock(memo_->mutex);
    for (int j = 0; j < n; ++j) {
      Memo::Key& k = keys[static_cast<std::size_t>(j)];
      k.push_back(static_cast<std::uint64_t>(j / per));
      k.push_back(static_cast<std::uint64_t>(which[static_cast<std::size_t>(j % per)]));
      const auto hit = memo_->runs.find(k);
      if (hit == memo_->runs.end()) {
        todo.push_back(j);
      } else {
        runs[static_cast<std::size_t>(j)] = hit->second;
        ++memo_->reused;
      }
    }
  }
  std::stable_sort(todo.begin(), todo.end(), [&](int a, int b) {
    return run_length_s(which[static_cast<std::size_t>(a % per)]) > run_length_s(which[static_cast<std::size_t>(b % per)]);
  });
  const int n_todo = static_cast<int>(todo.size());
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&]() {
    for (int t = next++; t < n_todo; t = next++) {
      const int j = todo[static_cast<std::size_t>(t)];
      try {
        runs[static_cast<std::size_t>(j)] = fly(gains, j / per, which[static_cast<std::size_t>(j % per)]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  const int extra = std::min(options_.threads, n_todo) - 1;
  std::vector<std::thread> pool;
  for (int t = 0; t < extra; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  {
    std::lock_guard<std::mutex> lock(memo_->mutex);
    for (int j : todo) memo_->runs.emplace(std::move(keys[static_cast<std::size_t>(j)]), runs[static_cast<std::size_t>(j)]);
    memo_->flown += n_todo;
  }

  TuningEvaluation ev;
  const int n_steps = static_cast<int>(options_.steps.size());
  const bool dist = all > n_steps;
  const int held_at = 3 * n_steps, ratio_at = held_at + (dist ? 1 : 0);
  ev.constraints = Eigen::VectorXd::Constant(ratio_at + n_steps, -1.0);
  double total = 0.0;
  ev.met = true;
  for (const auto& f : runs) {
    total += f.itae + options_.effort_weight * f.effort_s;
    ev.met = ev.met && f.met;
  }
  ev.objective = total / static_cast<double>(models_.size());
  for (int j = 0; j < n; ++j) {
    const auto& f = runs[static_cast<std::size_t>(j)];
    const int r = which[static_cast<std::size_t>(j % per)];
    if (r < n_steps) {
      const auto& s = options_.steps[static_cast<std::size_t>(r)];
      const double duration = s.duration_s > 0.0 ? s.duration_s : 1.4 * s.settle_s + 2.0;
      double settle = f.settling_time_s;
      if (!std::isfinite(settle)) settle = duration + s.settle_s * std::min(1.0, f.steady_state_error / (kBand * std::abs(s.step)) / 20.0);
      double sse = std::isfinite(f.steady_state_error) ? f.steady_state_error : 1e3 * s.sse;
      double& c0 = ev.constraints[3 * r];
      double& c1 = ev.constraints[3 * r + 1];
      double& c2 = ev.constraints[3 * r + 2];
      c0 = std::max(c0, f.overshoot_percent / s.overshoot_percent - 1.0);
      c1 = std::max(c1, settle / s.settle_s - 1.0);
      c2 = std::max(c2, sse / s.sse - 1.0);
      const double ref = reference_itae_[static_cast<std::size_t>(j / per * n_steps + r)];
      if (options_.itae_ratio > 0.0 && ref > 0.0 && std::isfinite(ref)) {
        double& c3 = ev.constraints[ratio_at + r];
        const double itae = std::isfinite(f.itae) ? f.itae : 1e3 * ref;
        c3 = std::max(c3, itae / (options_.itae_ratio * ref) - 1.0);
      }
    } else {
      double& c = ev.constraints[held_at];
      c = std::max(c, f.max_held_deviation - 1.0);
    }
  }
  ev.max_violation = std::max(0.0, ev.constraints.size() ? ev.constraints.maxCoeff() : 0.0);
  if (!std::isfinite(ev.objective)) ev.objective = 1e12;
  const auto dofs = mode_.dofs.to_vector();
  ev.itae_nominal.assign(dofs.size(), kNaN);
  for (int j = 0; j < per; ++j) {
    const auto& f = runs[static_cast<std::size_t>(j)];  // model 0
    if (f.disturbance) continue;
    for (std::size_t k = 0; k < dofs.size(); ++k)
      if (dofs[k] == f.dof) ev.itae_nominal[k] = std::isnan(ev.itae_nominal[k]) ? f.itae : ev.itae_nominal[k] + f.itae;
  }
  ev.runs = std::move(runs);
  return ev;
}

namespace {

// A candidate's place relative to another: feasible first (lower objective), else less violation.
bool better(const TuningEvaluation& a, const TuningEvaluation& b) {
  const double tol = 1e-9;
  const bool fa = a.max_violation <= tol, fb = b.max_violation <= tol;
  if (fa != fb) return fa;
  if (fa) return a.objective < b.objective;
  return a.max_violation < b.max_violation;
}

struct Search {
  const TuningObjective* objective = nullptr;
  ControlMode base;
  std::vector<Dof> dofs;
  std::vector<int> slot;       // per parameter: dof index * 3 + gain (0 p, 1 i, 2 d)
  std::vector<double> scale;   // per parameter
  double floor_log = 0.0;
  std::vector<double> cached_x;
  TuningEvaluation cached;
  bool have_cache = false;
  bool have_best = false;
  TuningEvaluation best;
  ControlMode best_gains;
  int evaluations = 0;
  int* total = nullptr;        // evaluations over every stage (progress numbering)
  std::vector<int> subset;     // runs flown (empty: every one)
  std::vector<double> history;
  const TuningProgress* progress = nullptr;

  ControlMode gains_of(const std::vector<double>& x) const {
    ControlMode m = base;
    for (std::size_t j = 0; j < x.size(); ++j) {
      const Dof d = dofs[static_cast<std::size_t>(slot[j] / 3)];
      PidGains& g = m.gains[static_cast<std::size_t>(index(d))];
      // Within 10 % of its floor a gain is off (0), not a tiny value nobody would write.
      const double v = x[j] <= floor_log + 0.1 ? 0.0 : scale[j] * std::exp(x[j]);
      (slot[j] % 3 == 0 ? g.p : slot[j] % 3 == 1 ? g.i : g.d) = v;
    }
    return m;
  }
  const TuningEvaluation& at(const double* x, unsigned n) {
    std::vector<double> v(x, x + n);
    if (have_cache && v == cached_x) return cached;
    const ControlMode g = gains_of(v);
    cached = objective->evaluate(g, subset);
    cached_x = v;
    have_cache = true;
    ++evaluations;
    if (total) ++*total;
    history.push_back(cached.objective);
    if (!have_best || better(cached, best)) {
      best = cached;
      best_gains = g;
      have_best = true;
    }
    if (progress && *progress) (*progress)(total ? *total : evaluations, cached.objective, cached.max_violation);
    return cached;
  }
};

double objective_cb(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;  // derivative-free algorithms only
  auto* s = static_cast<Search*>(data);
  return s->at(x, n).objective;
}

void constraints_cb(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  (void)grad;
  auto* s = static_cast<Search*>(data);
  const TuningEvaluation& e = s->at(x, n);
  for (unsigned i = 0; i < m; ++i) result[i] = e.constraints[static_cast<Eigen::Index>(i)];
}

const char* result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval reached";
    case nlopt::MAXTIME_REACHED: return "maxtime reached";
    default: return "failure";
  }
}

}  // namespace

TuningResult tune_mode(const Vehicle& vehicle, const TuningOptions& options,
                       const TuningProgress& progress) {
  TuningObjective objective(vehicle, options);
  TuningResult res;
  res.mode = options.mode;
  res.steps = objective.steps();
  res.algorithm = to_string(options.algorithm);
  const ControlMode& config = objective.mode();
  res.dofs = config.dofs.to_vector();
  res.simc = simc_gains(vehicle, options.mode, res.steps, options.control_rate_Hz,
                        options.thruster_time_constant_s);
  const bool scratch = all_zero(config);
  // From scratch, an unbounded integral gets the DOF's reach as its limit (for every candidate).
  ControlMode base = config;
  const Vector12 reach = available_wrench(vehicle, options.mode);
  for (Dof d : res.dofs) {
    PidGains& g = base.gains[static_cast<std::size_t>(index(d))];
    if (scratch && std::isinf(g.integral_limit) && reach[index(d)] > 0.0) g.integral_limit = reach[index(d)];
    PidGains& s = res.simc.gains[static_cast<std::size_t>(index(d))];
    s.integral_limit = g.integral_limit;
    s.output_limit = g.output_limit;
  }
  res.initial = config;
  const auto t_start = std::chrono::steady_clock::now();
  int extra_evals = 1;
  if (!scratch) {
    res.initial_eval = objective.evaluate(config);
    // No DOF worse than the config's loop: its ITAE per step and model is the reference.
    objective.set_reference(res.initial_eval);
    res.initial_eval = objective.evaluate(config);  // judged against itself (the runs are reused)
    ++extra_evals;
  }
  res.simc_eval = objective.evaluate(res.simc);
  const bool from_config = !scratch && !better(res.simc_eval, res.initial_eval);
  res.start = from_config ? "config" : "simc";
  const ControlMode& start = from_config ? config : res.simc;

  // The current gains (p, i, d of the start; limits of base) and the runs of each DOF's step.
  ControlMode current = base;
  for (Dof d : res.dofs) {
    PidGains& g = current.gains[static_cast<std::size_t>(index(d))];
    g.p = start.gain(d).p;
    g.i = start.gain(d).i;
    g.d = start.gain(d).d;
  }
  const int n_steps = static_cast<int>(res.steps.size());
  const bool dist = options.current_duration_s > 0.0;
  const unsigned m = static_cast<unsigned>(n_steps * 4 + (dist ? 1 : 0));
  int total = extra_evals;
  std::vector<std::string> terminations;

  // One NLopt run over the gains of `ks` (indices into res.dofs) on the runs `subset`, from `current`.
  auto stage = [&](const std::vector<std::size_t>& ks, const std::vector<int>& subset, int budget,
                   double step) {
    Search s;
    s.objective = &objective;
    s.base = current;
    s.dofs = res.dofs;
    s.floor_log = std::log(options.gain_floor);
    s.progress = &progress;
    s.total = &total;
    s.subset = subset;
    std::vector<double> x0, lb, ub;
    for (std::size_t k : ks) {
      const Dof d = res.dofs[k];
      const PidGains& g0 = current.gain(d);
      const PidGains& gs = res.simc.gain(d);
      const PidGains& gc = config.gain(d);
      const double v0[3] = {g0.p, g0.i, g0.d};
      const double vs[3] = {gs.p, gs.i, gs.d};
      const double vc[3] = {gc.p, gc.i, gc.d};
      for (int j = 0; j < 3; ++j) {
        // scale: the config's gain, else SIMC's; 0 in both stays 0 (no derivative on a velocity DOF)
        const double sc = vc[j] > 0.0 ? vc[j] : vs[j];
        if (!(sc > 0.0)) continue;
        s.slot.push_back(static_cast<int>(k) * 3 + j);
        s.scale.push_back(sc);
        x0.push_back(v0[j] > 0.0 ? std::clamp(std::log(v0[j] / sc), s.floor_log, std::log(options.gain_range))
                                 : s.floor_log);
        lb.push_back(s.floor_log);
        ub.push_back(std::log(options.gain_range));
      }
    }
    const unsigned n = static_cast<unsigned>(x0.size());
    if (n == 0 || budget <= 0) return;
    nlopt::opt opt(options.algorithm == TuningAlgorithm::cobyla ? nlopt::LN_COBYLA : nlopt::AUGLAG, n);
    if (options.algorithm == TuningAlgorithm::auglag_bobyqa) {
      nlopt::opt local(nlopt::LN_BOBYQA, n);
      local.set_xtol_rel(options.xtol_rel);
      local.set_maxeval(budget);
      opt.set_local_optimizer(local);
    }
    opt.set_lower_bounds(lb);
    opt.set_upper_bounds(ub);
    opt.set_min_objective(objective_cb, &s);
    opt.add_inequality_mconstraint(constraints_cb, &s, std::vector<double>(m, 1e-4));
    opt.set_maxeval(budget);
    opt.set_xtol_rel(options.xtol_rel);
    opt.set_initial_step(std::vector<double>(n, step));
    std::vector<double> x = x0;
    double f = 0.0;
    std::string why;
    try {
      why = result_name(opt.optimize(x, f));
    } catch (const nlopt::roundoff_limited&) {
      why = "roundoff limited";
    } catch (const nlopt::forced_stop&) {
      why = "forced stop";
    } catch (const std::runtime_error& e) {
      why = std::string("nlopt failure: ") + e.what();
    }
    terminations.push_back(why);
    res.history.insert(res.history.end(), s.history.begin(), s.history.end());
    // The first evaluation is the stage's start (x0): keep the best only if it beats that.
    if (s.have_best) current = s.best_gains;
    if (subset.empty()) res.full_evaluations += s.evaluations;
  };

  for (std::size_t k = 0; k < res.dofs.size(); ++k) {
    std::vector<int> subset;
    for (int r = 0; r < n_steps; ++r)
      if (res.steps[static_cast<std::size_t>(r)].dof == res.dofs[k]) subset.push_back(r);
    if (subset.empty()) continue;
    if (dist) subset.push_back(n_steps);
    // The integral is the usual cause of a setpoint overshoot (SIMC's τI = 4(τc + θ) on an
    // integrating DOF overshoots by design): start from the DOF without it if that judges better.
    const std::size_t at = static_cast<std::size_t>(index(res.dofs[k]));
    if (current.gains[at].i > 0.0) {
      ControlMode no_i = current;
      no_i.gains[at].i = 0.0;
      const TuningEvaluation with = objective.evaluate(current, subset);
      const TuningEvaluation without = objective.evaluate(no_i, subset);
      total += 2;
      if (better(without, with)) current = no_i;
    }
    stage({k}, subset, options.dof_evaluations, options.dof_initial_step);
  }
  TuningEvaluation after1 = objective.evaluate(current);
  ++total;
  ++res.full_evaluations;
  std::vector<std::size_t> every(res.dofs.size());
  for (std::size_t k = 0; k < every.size(); ++k) every[k] = k;
  const ControlMode stage1 = current;
  stage(every, {}, options.max_evaluations, options.initial_step);
  TuningEvaluation after2 = options.max_evaluations > 0 ? objective.evaluate(current) : after1;
  if (options.max_evaluations > 0) {
    ++total;
    ++res.full_evaluations;
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  // The best full evaluation: the start, after stage 1, after stage 2.
  const TuningEvaluation& start_eval = from_config ? res.initial_eval : res.simc_eval;
  res.tuned = base;
  for (Dof d : res.dofs) {
    PidGains& g = res.tuned.gains[static_cast<std::size_t>(index(d))];
    g.p = start.gain(d).p;
    g.i = start.gain(d).i;
    g.d = start.gain(d).d;
  }
  res.tuned_eval = start_eval;
  if (better(after1, res.tuned_eval)) {
    res.tuned = stage1;
    res.tuned_eval = after1;
  }
  if (better(after2, res.tuned_eval)) {
    res.tuned = current;
    res.tuned_eval = after2;
  }
  res.termination.clear();
  for (std::size_t i = 0; i < terminations.size(); ++i) {
    if (std::find(terminations.begin(), terminations.begin() + static_cast<std::ptrdiff_t>(i),
                  terminations[i]) != terminations.begin() + static_cast<std::ptrdiff_t>(i))
      continue;
    const auto n = std::count(terminations.begin(), terminations.end(), terminations[i]);
    res.termination += (res.termination.empty() ? "" : ", ") + terminations[i] +
                       (n > 1 ? " (" + std::to_string(n) + " stages)" : std::string());
  }
  if (res.termination.empty()) res.termination = "no parameters";
  res.evaluations = total;
  res.full_evaluations += extra_evals;
  res.simulations = static_cast<int>(objective.runs_flown());
  res.reused = static_cast<int>(objective.runs_reused());
  return res;
}
}  // namespace mvp
