#pragma once
// PID auto-tuning of one control mode on a vehicle model (offline tool; NLopt).
//
// The closed loop is the project's own: SimulatedLoop (controller → allocator → thrust curves →
// simulator with the thrusters' lag and limits), navigation off, restoring feed-forward on, at the
// given control and physics rates. A candidate set of gains (p, i, d of every DOF of the mode) is
// judged on scenarios:
//   • one step per entry of `steps` (from rest 2 m deep, level, heading north; the mode's other DOFs
//     hold their start; the step at step_time_s), and
//   • a disturbance: the mode holds its start in a constant current (current_ned_m_s),
// each flown on the nominal model and on its robustness corners: the inertia M_ii and the damping
// (D_l,ii, D_q,ii) of every velocity DOF the mode acts on moved together by ±spread (4 corners:
// M+D−, M−D+, M+D+, M−D−; the spread is 2σ/value from the identification where σ is known, else 0.2).
// The scenarios are independent: they run on `threads` std::threads inside one evaluation (NLopt
// evaluates serially).
//
// Figures per step (as mvp_gnc.analysis.metrics.step_metrics): ITAE = ∫ (t − t_step) |e(t)| / |Δ| dt (s², the
// error normalised by the step), overshoot (% of the step), settling time in the 2 % band (NaN: never),
// steady-state error = mean |e| over the last 10 % of the run; effort = ∫ mean_k (F_k / F_max,k)² dt (s).
// Disturbance: ITAE of each mode DOF normalised by its step size, and the largest deviation of the
// held world DOFs (z, roll, pitch, yaw) against held bounds.
//
// Search: stage 1 takes the DOFs with a step one at a time (its p, i, d on its own step and the
// disturbance, every model; the other DOFs at their current gains), stage 2 every gain together on
// every scenario (the couplings). Each stage is one NLopt run.
// Problem (in y = ln(gain / scale), scale = the config's gain or, where it is 0, SIMC's; bounds
// [ln(gain_floor), ln(gain_range)] around it; a gain within 0.1 of its floor is 0):
//     minimise   mean over scenarios of Σ ITAE + effort_weight · effort
//     subject to, per step and figure (overshoot, settling, steady-state error), over the corners:
//                max figure / bound − 1 ≤ 0;   disturbance: max held deviation / bound − 1 ≤ 0;
//                per step, over the models: ITAE / (itae_ratio · the reference gains' ITAE) − 1 ≤ 0
//                (tune_mode: the config's gains where the file has any, so that no DOF gets more
//                than 10 % worse than its hand-tuned loop on any model).
// "Never settles" is scored as the run length plus the final error in bands, so the constraint
// stays graded. The result is the best feasible point seen (lowest objective), else the least
// infeasible one. Each (gains, model, run) is flown once: the objective keeps the figures of the runs
// it flew and reuses them (each stage starts from, and the judgement after it re-flies, gains seen
// already).
//
// SIMC (Skogestad 2003) is the rule the report compares with and the from-scratch start: per DOF a
// first-order-plus-delay fit of the model about the step (velocity DOFs: K = 1/D, τ = M/D with
// D = D_l + D_q |Δ|; position DOFs: an integrator on it, or a double integrator 1/(M s²) when τ is
// long), the delay θ = thruster lag + half a control period, and τ_c = max(θ, the time constant that
// keeps the step's proportional kick within half the DOF's available wrench).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mvp/config/vehicle.hpp"
#include "mvp/core/dof.hpp"
#include "mvp/core/types.hpp"

namespace mvp {

/// One step of the tuning set and the bounds its response must meet (docs/control_figures.md).
struct TuningStep {
  Dof dof = Dof::z;
  double step = 1.0;               ///< m, rad, m/s or rad/s (≠ 0)
  double settle_s = 30.0;          ///< settling time bound (2 % band), s
  double overshoot_percent = 10.0; ///< overshoot bound, % of the step
  double sse = 0.01;               ///< steady-state error bound, in the DOF's unit
  double duration_s = 0.0;         ///< run length after the step; 0: 1.4 · settle_s + 2 s
};

/// Relative half-width of the robustness corners per velocity DOF (u v w p q r), e.g. 2σ / value.
struct ModelSpread {
  Vector6 inertia = Vector6::Constant(0.2);
  Vector6 linear_damping = Vector6::Constant(0.2);
  Vector6 quadratic_damping = Vector6::Constant(0.2);
};

enum class TuningAlgorithm : unsigned char {
  cobyla,         ///< NLopt LN_COBYLA: derivative-free, the constraints taken directly (default)
  auglag_bobyqa,  ///< NLopt AUGLAG (augmented Lagrangian) around LN_BOBYQA (bound-constrained)
};
const char* to_string(TuningAlgorithm a) noexcept;

struct TuningOptions {
  std::string mode;                  ///< the control mode whose gains are tuned
  /// Steps flown; empty: default_tuning_steps(vehicle, mode, settle_s).
  std::vector<TuningStep> steps;
  double settle_s = 30.0;            ///< settling bound of the default steps, s
  Vector3 current_ned_m_s = Vector3(0.0, 0.2, 0.0);  ///< the disturbance (beam current for heading north)
  double current_duration_s = 20.0;  ///< length of the disturbance run, s (0: no disturbance run)
  double held_position_m = 0.05;     ///< held bound of z in the disturbance, m
  double held_angle_rad = 0.05235987755982988;  ///< held bound of roll, pitch, yaw (3°), rad
  bool corners = true;               ///< fly the four robustness corners too
  ModelSpread spread{};
  double effort_weight = 0.1;        ///< weight of the effort term (s of ITAE per s of effort)
  /// Per step and model: ITAE ≤ itae_ratio × the reference gains' ITAE (TuningObjective::set_reference;
  /// tune_mode takes the config's gains where the file has any). 0: no such constraint.
  double itae_ratio = 1.1;
  double control_rate_Hz = kDefaultControlRate_Hz;
  /// The plant's RK4 rate in the tuning runs (≥ the control rate). 100 Hz: two steps per control
  /// period, the thruster lag exact; every figure within 2e-6 (relative) of 1 kHz's, a third less time.
  double physics_rate_Hz = 100.0;
  double thruster_time_constant_s = kDefaultThrusterTimeConstant_s;
  double step_time_s = 1.0;          ///< when the step comes in each step run, s
  int threads = 2;                   ///< scenario threads per evaluation (≥ 1)
  TuningAlgorithm algorithm = TuningAlgorithm::cobyla;
  /// Stage 1: per DOF with a step, its p, i, d alone on that step and the disturbance (every model),
  /// the other DOFs at their current gains, in the mode's DOF order: at most this many evaluations each.
  int dof_evaluations = 25;
  /// Stage 2: every gain together on every scenario from stage 1's result (0: no joint stage).
  int max_evaluations = 30;
  double dof_initial_step = 1.0;     ///< stage 1's initial NLopt step in ln(gain) (1: ×2.7)
  double initial_step = 0.3;         ///< stage 2's (0.3: ×1.35)
  double gain_range = 10.0;          ///< upper bound: scale · gain_range (noise-free runs favour high gains)
  double gain_floor = 1e-3;          ///< lower bound: scale · gain_floor (then written as 0)
  double xtol_rel = 1e-3;
};

/// Figures of one scenario run (a step or the disturbance) on one model.
struct ScenarioFigures {
  std::string name;       ///< "z" (step), "current"; with the corner: "z@M+D-"
  Dof dof = Dof::z;       ///< the stepped DOF (steps)
  int corner = 0;         ///< 0 nominal, 1..4 the corners (M+D−, M−D+, M+D+, M−D−)
  bool disturbance = false;
  double itae = 0.0;      ///< s² (error normalised by the step)
  double overshoot_percent = 0.0;
  double settling_time_s = 0.0;   ///< NaN: never settles within the run
  double steady_state_error = 0.0;
  double effort_s = 0.0;
  double max_held_deviation = 0.0;  ///< disturbance: max deviation / its bound (≤ 1: met)
  double max_thrust_N = 0.0;
  bool met = true;        ///< every bound of this run met
};

/// Gains and their judgement.
struct TuningEvaluation {
  double objective = 0.0;
  /// Per step: overshoot, settling, sse (figure / bound − 1, max over the models); then the held
  /// deviation; then per step ITAE / (itae_ratio · reference ITAE) − 1 (max over the models; −1
  /// without a reference).
  Eigen::VectorXd constraints;
  double max_violation = 0.0;   ///< max(0, max constraint)
  bool met = false;             ///< every bound met on every model (the ITAE ratios aside)
  std::vector<ScenarioFigures> runs;
  /// Per mode DOF (DOF order of the mode): ITAE of its step on the nominal model, s² (NaN: not stepped).
  std::vector<double> itae_nominal;
};

struct TuningResult {
  std::string mode;
  std::vector<Dof> dofs;              ///< the mode's DOFs in DOF order
  std::vector<TuningStep> steps;
  ControlMode initial, simc, tuned;   ///< the config's, SIMC's and the tuned gains
  std::string start;                  ///< which start the optimiser took: "config" or "simc"
  TuningEvaluation initial_eval, simc_eval, tuned_eval;
  int evaluations = 0;                ///< objective evaluations (stage 1's fly a subset of the scenarios)
  int full_evaluations = 0;           ///< of which on every scenario
  int simulations = 0;                ///< scenario runs flown
  int reused = 0;                     ///< runs an evaluation took from the ones flown already
  double seconds = 0.0;               ///< wall time of the optimisation
  std::string algorithm, termination;
  std::vector<double> history;        ///< objective per evaluation (NaN-free)
};

/// The default steps of a mode: one per DOF (x y z 1 m; roll, pitch 10°; yaw 90°; u v 0.5 m/s;
/// w 0.2 m/s; p q 0.05 rad/s; r 0.1 rad/s), settle_s for all (surge u: min(settle_s, 20 s)),
/// overshoot 10 %, steady-state error 1 cm, 0.5°, 1 cm/s, 0.5°/s. Throws InputError on an unknown mode.
std::vector<TuningStep> default_tuning_steps(const Vehicle& vehicle, const std::string& mode,
                                             double settle_s = 30.0);

/// The vehicle with the inertia and damping of the velocity DOFs in `dofs` moved as corner
/// 1..4 says (0: unchanged): M_ii ± spread·M_ii through the added mass, D_l,ii and D_q,ii × (1 ± spread).
Vehicle corner_vehicle(const Vehicle& vehicle, DofSet velocity_dofs, const ModelSpread& spread,
                       int corner);

/// The largest wrench the allocator gives on each DOF of the mode (the others asked for 0), at rest
/// and level, N or N·m (12, DOF order; 0 outside the mode).
Vector12 available_wrench(const Vehicle& vehicle, const std::string& mode);

/// SIMC gains (header comment) for every DOF of the mode, for the given steps (the step sizes set
/// the linearisation and the kick limit; DOFs without a step use the default step size).
ControlMode simc_gains(const Vehicle& vehicle, const std::string& mode,
                       const std::vector<TuningStep>& steps, double control_rate_Hz = kDefaultControlRate_Hz,
                       double thruster_time_constant_s = kDefaultThrusterTimeConstant_s);

/// The objective (header comment): validates the mode and the steps once (InputError naming the
/// field: unknown mode, a step on a DOF outside the mode, bad bounds or rates).
class TuningObjective {
 public:
  TuningObjective(const Vehicle& vehicle, TuningOptions options);
  /// Flies every scenario with the mode's gains replaced by `gains` (only p, i, d, integral and
  /// output limits of the mode's DOFs are read); thread-safe for distinct calls.
  TuningEvaluation evaluate(const ControlMode& gains) const { return evaluate(gains, {}); }
  /// As evaluate(), flying only the runs `subset` (indices into steps, steps.size() = the
  /// disturbance) on every model; the constraints of the others are −1 and they add nothing.
  TuningEvaluation evaluate(const ControlMode& gains, const std::vector<int>& subset) const;
  const TuningOptions& options() const noexcept { return options_; }
  const std::vector<TuningStep>& steps() const noexcept { return options_.steps; }
  const ControlMode& mode() const noexcept { return mode_; }
  int scenarios() const noexcept { return static_cast<int>(models_.size() * runs_per_model()); }
  /// The reference of the ITAE constraints (options().itae_ratio): the ITAE of every step run of
  /// `reference` (an evaluation by this objective) on its model; step runs it lacks get none.
  void set_reference(const TuningEvaluation& reference);
  long runs_flown() const noexcept;   ///< runs simulated so far (by this objective and its copies)
  long runs_reused() const noexcept;  ///< runs an evaluation took from those flown already

 private:
  struct Memo;
  int runs_per_model() const noexcept {
    return static_cast<int>(options_.steps.size()) + (options_.current_duration_s > 0.0 ? 1 : 0);
  }
  double run_length_s(int run) const noexcept;  ///< simulated seconds of run `run`
  ScenarioFigures fly(const ControlMode& gains, int model, int run) const;

  Vehicle vehicle_;
  TuningOptions options_;
  ControlMode mode_;
  int mode_index_ = 0;
  std::vector<Vehicle> models_;  ///< nominal, then the corners
  std::vector<double> reference_itae_;  ///< model · steps + step; NaN: no reference
  std::shared_ptr<Memo> memo_;          ///< runs flown, by (gains, model, run); shared by copies
};

/// Progress: (evaluation, objective, max violation) after each evaluation.
using TuningProgress = std::function<void(int, double, double)>;

/// Tunes the mode's p, i, d (header comment). Starts from the config's gains, or from SIMC's where
/// the config's are all 0 or SIMC's evaluate better. Integral and output limits are kept (an
/// infinite integral limit with gains from scratch becomes the DOF's available wrench).
TuningResult tune_mode(const Vehicle& vehicle, const TuningOptions& options,
                       const TuningProgress& progress = {});

/// The vehicle with mode `gains.name`'s gains replaced by `gains`' (InputError on an unknown mode).
Vehicle with_gains(const Vehicle& vehicle, const ControlMode& gains);

}  // namespace mvp
