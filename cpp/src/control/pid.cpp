#include "mvp/control/pid.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mvp/core/error.hpp"
#include "mvp/core/rotation.hpp"

namespace mvp {

namespace {

double clamp_abs(double v, double limit) noexcept { return std::min(std::max(v, -limit), limit); }

}  // namespace

const char* to_string(AntiWindup mode) noexcept {
  switch (mode) {
    case AntiWindup::back_calculation: return "back_calculation";
    case AntiWindup::conditional: return "conditional";
  }
  return "unknown";
}

void validate(const PidLoopSettings& s, const std::string& path) {
  std::vector<ConfigIssue> issues = field_range_issues(s, path);
  if (s.anti_windup != AntiWindup::back_calculation && s.anti_windup != AntiWindup::conditional)
    issues.push_back({path + ".anti_windup", std::to_string(static_cast<int>(s.anti_windup)),
                      "must be back_calculation or conditional"});
  if (!issues.empty()) throw ConfigError(std::move(issues));
}

void validate(const PidGains& g, const std::string& path) {
  std::vector<ConfigIssue> issues = field_range_issues(g, path);
  if (!issues.empty()) throw ConfigError(std::move(issues));
}

Pid::Pid(const PidGains& gains, const PidSettings& settings) : gains_(gains), settings_(settings) {
  validate(settings);
  validate(gains);
  update_tracking_gain();
}

void Pid::set_gains(const PidGains& gains) {
  validate(gains);
  gains_ = gains;
  update_tracking_gain();
  if (gains_.i == 0.0) integral_ = 0.0;
}

void Pid::set_gains_bumpless(const PidGains& gains, bool transfer) noexcept {
  if (gains.i == 0.0) {
    integral_ = 0.0;
  } else if (transfer && primed_) {
    const double delta = (gains_.p - gains.p) * last_error_ - (gains_.d - gains.d) * rate_filtered_;
    integral_ = clamp_abs(integral_ + delta, gains.integral_limit);
  } else {
    integral_ = clamp_abs(integral_, gains.integral_limit);
  }
  // last_unsaturated_ stays v_{k−1}: with the transfer it is also what the new gains give at step
  // k−1, so the next back-calculation compares like with like.
  gains_ = gains;
  update_tracking_gain();
}

void Pid::update_tracking_gain() noexcept {
  const double c = settings_.back_calculation_gain;
  if (gains_.i <= 0.0 || c <= 0.0 || settings_.anti_windup == AntiWindup::conditional) {
    kt_ = 0.0;
    return;
  }
  // Tt = √(Ti·Td) = √(Kd/Ki) for a PID, Ti = Kp/Ki for a PI, 0 for a pure I loop.
  const double tt = gains_.d > 0.0 ? std::sqrt(gains_.d / gains_.i) : gains_.p / gains_.i;
  kt_ = tt > 0.0 ? c / tt : kInf;
}

void Pid::reset() noexcept {
  integral_ = 0.0;
  rate_filtered_ = 0.0;
  last_measurement_ = 0.0;
  last_error_ = 0.0;
  last_unsaturated_ = 0.0;
  achieved_ = 0.0;
  primed_ = false;
  output_valid_ = false;
  out_ = PidOutput{};
}

const PidOutput& Pid::fail(const char* reason) noexcept {
  out_ = PidOutput{};
  out_.status = Status::fallback;
  out_.reason = reason;
  output_valid_ = false;
  return out_;
}

const PidOutput& Pid::step(double setpoint, double measurement, double dt_s,
                           double feedforward) noexcept {
  return run(setpoint, measurement, 0.0, false, dt_s, feedforward);
}

const PidOutput& Pid::step_with_rate(double setpoint, double measurement, double measured_rate,
                                     double dt_s, double feedforward) noexcept {
  return run(setpoint, measurement, measured_rate, true, dt_s, feedforward);
}

const PidOutput& Pid::run(double setpoint, double measurement, double rate, bool have_rate,
                          double dt_s, double feedforward) noexcept {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) return fail("dt_s must be finite and > 0");
  if (!std::isfinite(setpoint)) return fail("non-finite setpoint");
  if (!std::isfinite(measurement) || (have_rate && !std::isfinite(rate)))
    return fail("non-finite measurement");
  if (!std::isfinite(feedforward)) return fail("non-finite feedforward");

  const bool restart = !primed_ || dt_s > settings_.max_dt_s;
  double integral = integral_;
  double filtered = 0.0;
  if (!restart) {
    if (gains_.i > 0.0) {
      // a_{k−1}: fed back, or our own limited output when no feedback came (then a − v is the
      // output-limit excess only).
      if (settings_.anti_windup == AntiWindup::conditional) {
        // Integrate unless the last output fell short and the error would push it further.
        const double shortfall = last_unsaturated_ - achieved_;
        const bool limited = std::abs(shortfall) > 1e-6 * (1.0 + std::abs(last_unsaturated_));
        if (!(limited && last_error_ * shortfall > 0.0)) integral += gains_.i * last_error_ * dt_s;
      } else {
        const double track = std::min(kt_ * dt_s, 1.0);
        integral += gains_.i * last_error_ * dt_s + track * (achieved_ - last_unsaturated_);
      }
      integral = clamp_abs(integral, gains_.integral_limit);
    }
    const double tf = settings_.derivative_filter_s;
    if (have_rate) {
      filtered = (tf * rate_filtered_ + dt_s * rate) / (tf + dt_s);
    } else {
      double dy = measurement - last_measurement_;
      if (settings_.angle) dy = wrap_angle(dy);
      filtered = (tf * rate_filtered_ + dy) / (tf + dt_s);
    }
  }
  const double error = settings_.angle ? wrap_angle(setpoint - measurement) : setpoint - measurement;
  const double p = gains_.p * error;
  const double d = -gains_.d * filtered;
  const double v = p + integral + d + feedforward;
  if (!std::isfinite(v) || !std::isfinite(integral) || !std::isfinite(filtered))
    return fail("non-finite output (overflow)");
  const double u = clamp_abs(v, gains_.output_limit);

  // Commit the state.
  integral_ = integral;
  rate_filtered_ = filtered;
  last_measurement_ = measurement;
  last_error_ = error;
  last_unsaturated_ = v;
  achieved_ = u;
  primed_ = true;
  output_valid_ = true;

  out_.output = u;
  out_.unsaturated = v;
  out_.error = error;
  out_.p = p;
  out_.i = integral;
  out_.d = d;
  out_.feedforward = feedforward;
  out_.filtered_rate = filtered;
  out_.restarted = restart;
  out_.feedback_limited = false;
  if (u != v) {
    out_.status = Status::saturated;
    out_.reason = "output limit";
  } else {
    out_.status = Status::ok;
    out_.reason = restart ? "restart (no derivative, no integration this step)" : "ok";
  }
  return out_;
}

void Pid::feedback(double achieved) noexcept {
  if (!output_valid_ || !std::isfinite(achieved)) return;
  achieved_ = achieved;
  if (std::abs(achieved - out_.output) > 1e-6 * (1.0 + std::abs(out_.output))) {
    out_.feedback_limited = true;
    if (out_.status == Status::ok) {
      out_.status = Status::saturated;
      out_.reason = "the actuators did not achieve the output";
    }
  }
}

}  // namespace mvp
