#pragma once
// One PID loop on one DOF, with derivative on measurement, a first-order derivative filter,
// back-calculation anti-windup fed by what the actuators actually achieved, integral and output
// limits, and restarts on bad timing. Usable alone; the Controller (controller.hpp) runs one per DOF.
//
// Discretisation (step k, dt = dt_k = t_k − t_{k−1} from the caller's clock; a "restart" step is the
// first one after construction / reset() / entering a mode, and any step with dt > max_dt_s):
//   integral (forward Euler over the interval that just ended, skipped on a restart):
//       I_k = clamp(I_{k−1} + Ki·e_{k−1}·dt + min(Kt·dt, 1)·(a_{k−1} − v_{k−1}),  ±integral_limit)
//     (back-calculation, the default; conditional integration: see below)
//     a_{k−1} = the achieved value given to feedback() after step k−1, or the own limited output
//     u_{k−1} when none came (then the term only acts on the output limit); Ki = 0 keeps I ≡ 0.
//   error:        e_k = sp_k − y_k              (wrapped to (−π, π] when `angle`)
//   derivative on the measurement y (not on e: a setpoint step gives no kick), filtered with the
//   time constant Tf = derivative_filter_s (backward Euler, stable for every dt):
//       rate given:          ẏf_k = (Tf·ẏf_{k−1} + dt·ẏ_k)        / (Tf + dt)
//       finite difference:   ẏf_k = (Tf·ẏf_{k−1} + (y_k − y_{k−1})) / (Tf + dt)   (difference wrapped
//                                                                                when `angle`)
//     on a restart ẏf_k = 0 (no derivative term on that step).
//   output:       v_k = Kp·e_k + I_k − Kd·ẏf_k + ff_k,   u_k = clamp(v_k, ±output_limit)
// So with a constant error the integral after n steps is Ki·e·dt·(n − 1): the integrator starts at
// zero and integrates the error held over each interval once that interval is known.
//
// Anti-windup tracking gain (Åström & Hägglund, "Advanced PID Control", §3.5): Kt = c / Tt with
// c = back_calculation_gain (dimensionless, 1 = their rule of thumb) and
//   Tt = √(Ti·Td) = √(Kd/Ki)  when Kd > 0,      Tt = Ti = Kp/Ki  when Kd = 0 (PI),
// Tt = 0 (tracking within one step) for a pure I loop. The per-step factor Kt·dt is capped at 1 so
// the tracking never overshoots. c = 0 switches back-calculation off: the integral is then only
// clamped to ±integral_limit (MVP's behaviour).
//
// The tracking acts on the whole shortfall v − a (P, D and feed-forward included) at the rate
// Kt = c·√(Ki/Kd), while the integral comes back only at Ki·e: with a small Ki the tracking drives I
// past zero (to a − P − D − ff) within seconds of a shortfall, and the error then needs
// ~1/(Ki·Tt)·(what was tracked away) to integrate it back (a minute-long tail for Ki 0.05, Kd 20),
// and a persistent shortfall leaves the error e = Kt·(v − a)/Ki. Conditional integration
// (anti_windup = conditional) avoids both: no tracking term; the step skips Ki·e_{k−1}·dt when the
// last output was limited (a_{k−1} ≠ v_{k−1}, by more than 1e-6·(1 + |v|)) and e_{k−1} would push
// v further the way it fell short (e_{k−1}·(v_{k−1} − a_{k−1}) > 0); otherwise it integrates as usual.
// The integral then keeps what it held before the shortfall and needs no unwinding.
//
// Real time: step(), step_with_rate(), feedback(), reset() and set_gains_bumpless() are noexcept and
// allocate nothing. Bad input (non-finite values, dt ≤ 0) gives output 0 with Status::fallback and
// leaves the state untouched.

#include <string>
#include <tuple>

#include "mvp/config/vehicle.hpp"
#include "mvp/core/fields.hpp"
#include "mvp/core/status.hpp"

namespace mvp {

/// How the integral is kept from winding up while the output is limited (see the header comment).
enum class AntiWindup {
  back_calculation,  ///< track the achieved value with Kt = c / Tt (default)
  conditional,       ///< stop integrating while the error pushes the output further into the limit
};
const char* to_string(AntiWindup mode) noexcept;

/// The settings every PID loop has, a Pid's and the Controller's for all its DOFs (controller.hpp):
/// one field list, so each default lives here only.
struct PidLoopSettings {
  double derivative_filter_s = 0.05;   ///< Tf of the derivative filter, s (≥ 0; 0 = no filter)
  double back_calculation_gain = 1.0;  ///< c in Kt = c / Tt (≥ 0; 0 = clamp the integral only)
  AntiWindup anti_windup = AntiWindup::back_calculation;  ///< conditional: c is not used
  double max_dt_s = 1.0;               ///< dt above this is a restart (no derivative, no integration), s (> 0, finite)

  static constexpr auto fields() {
    using S = PidLoopSettings;
    return std::make_tuple(
        field("derivative_filter_s", &S::derivative_filter_s,
              "Tf of the first-order filter on the measured derivative, s (>= 0; 0: no filter).")
            .at_least(0.0, false, true, "(s)"),
        field("back_calculation_gain", &S::back_calculation_gain,
              "c in Kt = c / Tt, Tt = sqrt(Kd/Ki) (PID) or Kp/Ki (PI), per DOF; 0 = clamp the integral only "
              "(MVP).")
            .at_least(0.0, false, true, "(0 = integral clamp only)"),
        field("anti_windup", &S::anti_windup,
              "AntiWindup.back_calculation (default) or .conditional (back_calculation_gain unused)."),
        field("max_dt_s", &S::max_dt_s, "dt above this is a restart (no derivative, no integration), s.")
            .at_least(0.0, true, true, "(s)"));
  }
};

/// One loop's settings: the shared ones and whether its quantity is an angle.
struct PidSettings : PidLoopSettings {
  bool angle = false;                  ///< wrap the error and the finite difference to (−π, π]

  static constexpr auto fields() {
    return std::tuple_cat(PidLoopSettings::fields(),
                          std::make_tuple(field("angle", &PidSettings::angle,
                                                "Wrap the error and the difference to (-pi, pi].")));
  }
};

/// Throws ConfigError listing every invalid field of `settings` (paths start with `path`); the
/// ranges are those of PidLoopSettings::fields().
void validate(const PidLoopSettings& settings, const std::string& path = "settings");
/// Throws ConfigError listing every invalid gain (p, i, d ≥ 0 finite; limits > 0, may be inf).
void validate(const PidGains& gains, const std::string& path = "gains");

/// What one step produced (all in the DOF's output unit, N or N·m, except error and rate).
struct PidOutput {
  double output = 0.0;       ///< u = clamp(v, ±output_limit)
  double unsaturated = 0.0;  ///< v = p + i + d + feedforward
  double error = 0.0;        ///< e = sp − y (wrapped when angle)
  double p = 0.0, i = 0.0, d = 0.0, feedforward = 0.0;  ///< the terms of v
  double filtered_rate = 0.0;  ///< ẏf, the filtered measured derivative
  bool restarted = false;      ///< this step was a restart (no derivative, no integration)
  bool feedback_limited = false;  ///< feedback() reported an achieved value short of the output
  Status status = Status::ok;  ///< ok, saturated (output limit, or the feedback said so), fallback
  const char* reason = "not run";
};

class Pid {
 public:
  /// Throws ConfigError on invalid gains or settings.
  explicit Pid(const PidGains& gains = {}, const PidSettings& settings = {});

  /// Step with the derivative from a filtered finite difference of the measurement.
  const PidOutput& step(double setpoint, double measurement, double dt_s,
                        double feedforward = 0.0) noexcept;
  /// Step with the derivative from a measured rate of the measurement (e.g. a velocity), filtered.
  const PidOutput& step_with_rate(double setpoint, double measurement, double measured_rate,
                                  double dt_s, double feedforward = 0.0) noexcept;
  /// The value the actuators achieved for the last step's output (for back-calculation). Ignored if
  /// non-finite or when the last step was a fallback. Marks the last output saturated when it
  /// differs from the output by more than 1e-6·(1 + |u|).
  void feedback(double achieved) noexcept;
  /// Integral, filter and timing to zero (the next step is a restart).
  void reset() noexcept;

  /// Setup-time gain change; throws ConfigError. Keeps the state as it is.
  void set_gains(const PidGains& gains);
  /// Real-time gain change for a loop that keeps running (mode switch). Bumpless: when the loop has
  /// run and the new Ki > 0, the integral absorbs the change of the P and D terms at the last step
  ///     I += (Kp_old − Kp_new)·e_last − (Kd_old − Kd_new)·ẏf_last      (then clamped)
  /// so the output would not jump; with the new Ki = 0 the integral is reset (no integrator left to
  /// hold it). `transfer` false keeps the integral as it is. Gains must be valid (not checked: use
  /// validate() at setup).
  void set_gains_bumpless(const PidGains& gains, bool transfer = true) noexcept;

  const PidGains& gains() const noexcept { return gains_; }
  const PidSettings& settings() const noexcept { return settings_; }
  /// Kt, 1/s (inf for a pure I loop, 0 without an integrator, with c = 0 or with conditional).
  double tracking_gain() const noexcept { return kt_; }
  double integral() const noexcept { return integral_; }
  double filtered_rate() const noexcept { return rate_filtered_; }
  /// Has a step run since construction / reset() (is the next step a normal one, timing allowing)?
  bool primed() const noexcept { return primed_; }
  const PidOutput& last() const noexcept { return out_; }

 private:
  const PidOutput& run(double setpoint, double measurement, double rate, bool have_rate, double dt_s,
                       double feedforward) noexcept;
  const PidOutput& fail(const char* reason) noexcept;
  void update_tracking_gain() noexcept;

  PidGains gains_;
  PidSettings settings_;
  double kt_ = 0.0;

  // State.
  double integral_ = 0.0;
  double rate_filtered_ = 0.0;
  double last_measurement_ = 0.0;
  double last_error_ = 0.0;
  double last_unsaturated_ = 0.0;
  double achieved_ = 0.0;   // what the back-calculation compares with v_{k−1}
  bool primed_ = false;     // a valid step ran: last_* are meaningful
  bool output_valid_ = false;  // the last step was not a fallback (feedback applies to it)
  PidOutput out_;
};

}  // namespace mvp
