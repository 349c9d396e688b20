#include "mvp/actuators/thrust_curve.hpp"

#include <algorithm>
#include <cmath>

#include "mvp/core/error.hpp"

namespace mvp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kScanSteps = 512;        // grid for locating the first extremum of a branch
constexpr double kForceTolerance = 1e-11;  // N; command() promises 1e-9

bool same_double(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

std::string list_text(const std::vector<double>& v) {
  std::string text = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) text += ", ";
    text += format_number(v[i]);
  }
  return text + "]";
}

}  // namespace

bool ThrustCurveShape::operator==(const ThrustCurveShape& o) const {
  return coefficients == o.coefficients && forward == o.forward && reverse == o.reverse &&
         dead_band_min == o.dead_band_min && dead_band_max == o.dead_band_max &&
         same_double(voltage_V, o.voltage_V);
}

bool ThrustCurveSpec::operator==(const ThrustCurveSpec& o) const {
  return command_min == o.command_min && command_max == o.command_max && shapes == o.shapes &&
         same_double(nominal_voltage_V, o.nominal_voltage_V);
}

void evaluate_polynomial(const double* c, int degree, double u, double& value,
                         double& derivative) noexcept {
  double v = c[degree];
  double d = 0.0;
  for (int i = degree - 1; i >= 0; --i) {
    d = d * u + v;
    v = v * u + c[i];
  }
  value = v;
  derivative = d;
}

ThrustCurve::ThrustCurve(const ThrustCurveSpec& spec, const std::string& path) : spec_(spec) {
  init(path);
}

ThrustCurve::ThrustCurve(const std::vector<double>& coefficients, double command_min,
                         double command_max) {
  spec_.command_min = command_min;
  spec_.command_max = command_max;
  ThrustCurveShape shape;
  shape.coefficients = coefficients;
  spec_.shapes.push_back(shape);
  init("thrust_curve");
}

void ThrustCurve::init(const std::string& path) {
  std::vector<ConfigIssue> issues;
  auto add = [&](std::string where, std::string value, std::string expected) {
    issues.push_back(ConfigIssue{std::move(where), std::move(value), std::move(expected)});
  };
  command_min_ = spec_.command_min;
  command_max_ = spec_.command_max;
  if (!std::isfinite(command_min_) || !std::isfinite(command_max_) || command_min_ > 0.0 ||
      command_max_ < 0.0 || command_min_ >= command_max_) {
    add(path + ".command_range",
        "[" + format_number(command_min_) + ", " + format_number(command_max_) + "]",
        "must be finite [min, max] with min <= 0 <= max and min < max");
    throw ConfigError(std::move(issues));
  }
  const auto n = spec_.shapes.size();
  if (n == 0) {
    add(path + ".coefficients", "(missing)", "a curve needs coefficients (or forward and reverse)");
    throw ConfigError(std::move(issues));
  }
  if (n > static_cast<std::size_t>(kMaxCurveVoltages)) {
    add(path + ".voltage_table", std::to_string(n) + " entries",
        "at most " + std::to_string(kMaxCurveVoltages) + " voltages");
    throw ConfigError(std::move(issues));
  }
  num_shapes_ = static_cast<int>(n);
  const bool table = n > 1;

  for (std::size_t k = 0; k < n; ++k) {
    const ThrustCurveShape& in = spec_.shapes[k];
    const std::string sp = table ? path + ".voltage_table[" + std::to_string(k) + "]" : path;
    Shape& out = shapes_[k];
    const bool single = !in.coefficients.empty();
    const bool split = !in.forward.empty() || !in.reverse.empty();
    if (single && split) {
      add(sp + ".coefficients", list_text(in.coefficients),
          "give either coefficients or forward/reverse, not both");
      continue;
    }
    if (!single && !split) {
      add(sp + ".coefficients", "(missing)", "a curve needs coefficients (or forward and reverse)");
      continue;
    }
    auto load = [&](const std::vector<double>& c, const std::string& key, bool needed,
                    Coeffs& dst, int& degree) {
      if (c.empty()) {
        if (needed) add(sp + "." + key, "(missing)", "required: the command range reaches this branch");
        dst.fill(0.0);
        degree = 0;
        return;
      }
      if (c.size() > static_cast<std::size_t>(kMaxCurveDegree + 1)) {
        add(sp + "." + key, list_text(c),
            "at most " + std::to_string(kMaxCurveDegree + 1) + " coefficients (degree " +
                std::to_string(kMaxCurveDegree) + ")");
        return;
      }
      for (double v : c) {
        if (!std::isfinite(v)) {
          add(sp + "." + key, list_text(c), "coefficients must be finite numbers");
          return;
        }
      }
      dst.fill(0.0);
      std::copy(c.begin(), c.end(), dst.begin());
      degree = static_cast<int>(c.size()) - 1;
    };
    if (single) {
      load(in.coefficients, "coefficients", true, out.fwd, out.fwd_degree);
      out.rev = out.fwd;
      out.rev_degree = out.fwd_degree;
    } else {
      load(in.forward, "forward", command_max_ > in.dead_band_max, out.fwd, out.fwd_degree);
      load(in.reverse, "reverse", command_min_ < in.dead_band_min, out.rev, out.rev_degree);
    }
    if (!(in.dead_band_min <= 0.0 && in.dead_band_max >= 0.0 &&
          in.dead_band_min > command_min_ - 1e-15 && in.dead_band_max < command_max_ + 1e-15 &&
          std::isfinite(in.dead_band_min) && std::isfinite(in.dead_band_max)) ||
        (in.dead_band_min <= command_min_ && in.dead_band_max >= command_max_)) {
      add(sp + ".dead_band", "[" + format_number(in.dead_band_min) + ", " +
                                 format_number(in.dead_band_max) + "]",
          "must be [min, max] with command_min <= min <= 0 <= max <= command_max, not the "
          "whole command range");
    }
    out.db_min = in.dead_band_min;
    out.db_max = in.dead_band_max;
    out.voltage = in.voltage_V;
    if (table) {
      if (!(std::isfinite(in.voltage_V) && in.voltage_V > 0.0)) {
        add(sp + ".voltage_V", format_number(in.voltage_V), "required, a voltage > 0 V");
      } else if (k > 0 && !(in.voltage_V > spec_.shapes[k - 1].voltage_V)) {
        add(sp + ".voltage_V", format_number(in.voltage_V),
            "voltages must increase (previous entry: " +
                format_number(spec_.shapes[k - 1].voltage_V) + " V)");
      }
    } else if (!std::isnan(in.voltage_V) && !(std::isfinite(in.voltage_V) && in.voltage_V > 0.0)) {
      add(sp + ".voltage_V", format_number(in.voltage_V), "must be a voltage > 0 V");
    }
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));

  // Each shape must rise away from its dead band, or the branch it defines gives no thrust.
  for (int k = 0; k < num_shapes_; ++k) {
    const std::string sp =
        table ? path + ".voltage_table[" + std::to_string(k) + "]" : path;
    const ThrustCurveShape& in = spec_.shapes[static_cast<std::size_t>(k)];
    apply_shape(shapes_[static_cast<std::size_t>(k)]);
    const bool single = !in.coefficients.empty();
    if (command_max_ > fwd_.u_near && !(fwd_.f_far > fwd_.f_near)) {
      add(sp + (single ? ".coefficients" : ".forward"),
          list_text(single ? in.coefficients : in.forward),
          "force must increase with the command above the dead band (slope " +
              format_number(slope(fwd_.u_near + 1e-9)) + " N at u = " +
              format_number(fwd_.u_near) + ")");
    }
    if (command_min_ < rev_.u_near && !(rev_.f_far < rev_.f_near)) {
      add(sp + (single ? ".coefficients" : ".reverse"),
          list_text(single ? in.coefficients : in.reverse),
          "force must decrease as the command goes below the dead band (slope " +
              format_number(slope(rev_.u_near - 1e-9)) + " N at u = " +
              format_number(rev_.u_near) + ")");
    }
  }
  if (table && !std::isnan(spec_.nominal_voltage_V)) {
    const double lo = spec_.shapes.front().voltage_V, hi = spec_.shapes.back().voltage_V;
    if (!(spec_.nominal_voltage_V >= lo && spec_.nominal_voltage_V <= hi)) {
      add(path + ".nominal_voltage_V", format_number(spec_.nominal_voltage_V),
          "must lie within the table's voltages [" + format_number(lo) + ", " +
              format_number(hi) + "] V");
    }
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));

  if (table) {
    const double v0 = std::isnan(spec_.nominal_voltage_V) ? shapes_[0].voltage
                                                          : spec_.nominal_voltage_V;
    set_voltage(v0);
  } else {
    apply_shape(shapes_[0]);
    voltage_V_ = shapes_[0].voltage;
  }
}

void ThrustCurve::apply_shape(const Shape& shape) noexcept {
  fwd_.c = shape.fwd;
  fwd_.degree = shape.fwd_degree;
  fwd_.sign = 1.0;
  fwd_.u_near = shape.db_max;
  fwd_.u_far = command_max_;
  rev_.c = shape.rev;
  rev_.degree = shape.rev_degree;
  rev_.sign = -1.0;
  rev_.u_near = shape.db_min;
  rev_.u_far = command_min_;
  prepare_branch(fwd_);
  prepare_branch(rev_);
}

void ThrustCurve::prepare_branch(Branch& b) const noexcept {
  double f = 0.0, df = 0.0;
  const double limit = b.u_far;
  const double length = std::abs(limit - b.u_near);
  double far = b.u_near;
  if (length > 0.0) {
    // Walk away from the dead band while the force keeps growing (dF/du > 0 on both branches);
    // the first extremum ends the usable branch.
    const double h = length / kScanSteps;
    double prev = b.u_near;
    far = limit;
    for (int k = 1; k <= kScanSteps; ++k) {
      const double u = b.u_near + b.sign * h * k;
      evaluate_polynomial(b.c.data(), b.degree, u, f, df);
      if (!(df > 0.0)) {
        double dprev = 0.0;
        evaluate_polynomial(b.c.data(), b.degree, prev, f, dprev);
        if (!(dprev > 0.0)) {
          far = prev;  // not rising at the previous sample either: the branch ends there
          break;
        }
        double lo = prev, hi = u;  // df(lo) > 0 >= df(hi): bisect on the slope
        for (int it = 0; it < 200 && lo != hi; ++it) {
          const double mid = 0.5 * (lo + hi);
          if (mid == lo || mid == hi) break;
          evaluate_polynomial(b.c.data(), b.degree, mid, f, df);
          (df > 0.0 ? lo : hi) = mid;
        }
        far = lo;
        break;
      }
      prev = u;
    }
  }
  b.u_far = far;
  evaluate_polynomial(b.c.data(), b.degree, b.u_near, b.f_near, df);
  evaluate_polynomial(b.c.data(), b.degree, b.u_far, b.f_far, df);
  if (b.degree == 0 && b.c[0] == 0.0) b.f_near = b.f_far = 0.0;
  for (int j = 0; j < kTableSize; ++j) {
    const double u = b.u_near + (b.u_far - b.u_near) * j / (kTableSize - 1);
    b.u_table[static_cast<std::size_t>(j)] = u;
    evaluate_polynomial(b.c.data(), b.degree, u, b.f_table[static_cast<std::size_t>(j)], df);
  }
}

double ThrustCurve::invert(const Branch& b, double target) const noexcept {
  // Bracket from the table: f_table is monotone in j (increasing forward, decreasing reverse).
  int lo_j = 0, hi_j = kTableSize - 1;
  while (hi_j - lo_j > 1) {
    const int mid = (lo_j + hi_j) / 2;
    const double fm = b.f_table[static_cast<std::size_t>(mid)];
    if ((fm - target) * b.sign <= 0.0) {
      lo_j = mid;
    } else {
      hi_j = mid;
    }
  }
  // In u-space, F increases with u on both branches: keep F(a) <= target <= F(b).
  double ua = b.u_table[static_cast<std::size_t>(lo_j)], ub = b.u_table[static_cast<std::size_t>(hi_j)];
  double fa = b.f_table[static_cast<std::size_t>(lo_j)], fb = b.f_table[static_cast<std::size_t>(hi_j)];
  if (ua > ub) {
    std::swap(ua, ub);
    std::swap(fa, fb);
  }
  if (target <= fa) return ua;
  if (target >= fb) return ub;
  double u = ua + (ub - ua) * (target - fa) / (fb - fa);
  for (int it = 0; it < 100; ++it) {
    double f = 0.0, df = 0.0;
    evaluate_polynomial(b.c.data(), b.degree, u, f, df);
    const double g = f - target;
    if (std::abs(g) <= kForceTolerance) return u;
    (g > 0.0 ? ub : ua) = u;
    double next = u - g / df;
    if (!(df > 0.0) || !(next > ua && next < ub)) next = 0.5 * (ua + ub);  // safeguard: bisect
    if (next == u || ub - ua <= 4e-16 * std::max(1.0, std::abs(u))) return next;
    u = next;
  }
  return u;
}

void ThrustCurve::evaluate(double command, double& force, double& slope) const noexcept {
  force = slope = 0.0;  // NaN, the dead band and u = 0 (a stopped motor) give no thrust
  if (!(command == command)) return;
  const double u = std::clamp(command, command_min_, command_max_);
  if (u > fwd_.u_near) {
    evaluate_polynomial(fwd_.c.data(), fwd_.degree, u, force, slope);
  } else if (u < rev_.u_near) {
    evaluate_polynomial(rev_.c.data(), rev_.degree, u, force, slope);
  }
}

double ThrustCurve::force(double command) const noexcept {
  double f = 0.0, df = 0.0;
  evaluate(command, f, df);
  return f;
}

double ThrustCurve::slope(double command) const noexcept {
  double f = 0.0, df = 0.0;
  evaluate(command, f, df);
  return df;
}

ThrustCommand ThrustCurve::command(double force_N) const noexcept {
  ThrustCommand out;
  if (!std::isfinite(force_N)) {
    out.saturated = true;
    out.status = Status::fallback;
    return out;  // motor stopped
  }
  if (force_N == 0.0) return out;
  const Branch* b = nullptr;
  if (force_N >= fwd_.f_near && fwd_.u_far != fwd_.u_near) {
    b = &fwd_;
  } else if (force_N <= rev_.f_near && rev_.u_far != rev_.u_near) {
    b = &rev_;
  }
  if (b == nullptr) {
    // Inside the dead band's gap (or towards a branch that does not exist): jump to the edge of the
    // branch on the request's side, if there is one; else stay stopped.
    const Branch& side = force_N > 0.0 ? fwd_ : rev_;
    if (side.u_far != side.u_near) {
      out.command = side.u_near;
      out.force_N = side.f_near;
    }
  } else if ((force_N - b->f_far) * b->sign >= 0.0) {
    out.command = b->u_far;
    out.force_N = b->f_far;
  } else {
    out.command = invert(*b, force_N);
    out.force_N = force(out.command);
  }
  out.saturated = std::abs(out.force_N - force_N) > 1e-9;
  out.status = out.saturated ? Status::saturated : Status::ok;
  return out;
}

Status ThrustCurve::set_voltage(double voltage_V) noexcept {
  if (num_shapes_ <= 1) return Status::ok;
  if (!std::isfinite(voltage_V)) return Status::fallback;
  const double lo = shapes_[0].voltage;
  const double hi = shapes_[static_cast<std::size_t>(num_shapes_ - 1)].voltage;
  const double v = std::clamp(voltage_V, lo, hi);
  int i = 0;
  while (i < num_shapes_ - 2 && v > shapes_[static_cast<std::size_t>(i + 1)].voltage) ++i;
  const Shape& a = shapes_[static_cast<std::size_t>(i)];
  const Shape& b = shapes_[static_cast<std::size_t>(i + 1)];
  const double w = (v - a.voltage) / (b.voltage - a.voltage);
  Shape mixed;
  for (std::size_t j = 0; j < mixed.fwd.size(); ++j) {
    mixed.fwd[j] = (1.0 - w) * a.fwd[j] + w * b.fwd[j];
    mixed.rev[j] = (1.0 - w) * a.rev[j] + w * b.rev[j];
  }
  mixed.fwd_degree = std::max(a.fwd_degree, b.fwd_degree);
  mixed.rev_degree = std::max(a.rev_degree, b.rev_degree);
  mixed.db_min = (1.0 - w) * a.db_min + w * b.db_min;
  mixed.db_max = (1.0 - w) * a.db_max + w * b.db_max;
  mixed.voltage = v;
  apply_shape(mixed);
  voltage_V_ = v;
  return v == voltage_V ? Status::ok : Status::saturated;
}

}  // namespace mvp
