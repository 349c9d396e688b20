#include "mvp/actuators/thrust_curve.hpp"

#include <algorithm>
#include <cmath>

#include "mvp/core/error.hpp"
#include "mvp/core/numerics.hpp"

namespace mvp {
namespace {

constexpr int kScanSteps = 512;        // grid for locating the first extremum of a branch
constexpr double kForceTolerance = 1e-11;  // N; command() promises 1e-9

bool same_double(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// Numbers a curve may hold: finite and within the config bound, so that every force, slope and
// Newton step of the inversion stays finite (a curve near 1e212 N overflows and inverts outside the
// command range). The YAML loader refuses the same numbers; this guards curves built in code.
bool sane(double v) { return std::isfinite(v) && std::abs(v) <= kMaxConfigMagnitude; }
constexpr const char* kSaneText = "coefficients must be finite numbers with |c| <= 1e9 (N)";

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
         forward_pieces == o.forward_pieces && reverse_pieces == o.reverse_pieces &&
         dead_band_min == o.dead_band_min && dead_band_max == o.dead_band_max &&
         same_double(voltage_V, o.voltage_V) && current == o.current;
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

void ThrustCurve::Form::evaluate(double u, double& value, double& derivative) const noexcept {
  if (pieces == 0) {
    evaluate_polynomial(c.data(), degree, u, value, derivative);
    return;
  }
  // Knots run away from neutral; σ = +1 when they increase (forward), −1 when they decrease.
  const double sigma = knots[1] > knots[0] ? 1.0 : -1.0;
  if ((u - knots[0]) * sigma <= 0.0) {  // on the neutral side of k₀: the value at k₀
    value = bern[0][0];
    derivative = 0.0;
    return;
  }
  int j = 0;
  while (j < pieces - 1 && (u - knots[static_cast<std::size_t>(j + 1)]) * sigma > 0.0) ++j;
  const auto J = static_cast<std::size_t>(j);
  const double width = knots[J + 1] - knots[J];
  const double s = std::clamp((u - knots[J]) / width, 0.0, 1.0);
  const int n = bern_degree[J];
  if (n == 0) {
    value = bern[J][0];
    derivative = 0.0;
    return;
  }
  // de Casteljau: after n − 1 levels the two points left give the value and the derivative.
  Coeffs b = bern[J];
  for (int level = n; level > 1; --level)
    for (int i = 0; i < level; ++i)
      b[static_cast<std::size_t>(i)] = (1.0 - s) * b[static_cast<std::size_t>(i)] + s * b[static_cast<std::size_t>(i + 1)];
  value = (1.0 - s) * b[0] + s * b[1];
  derivative = n * (b[1] - b[0]) / width;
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
  if (!sane(command_min_) || !sane(command_max_) || command_min_ > 0.0 ||
      command_max_ < 0.0 || command_min_ >= command_max_) {
    add(path + ".command_range",
        "[" + format_number(command_min_) + ", " + format_number(command_max_) + "]",
        "must be finite [min, max] with min <= 0 <= max and min < max (|x| <= 1e9)");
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
    const bool split = !in.forward.empty() || !in.reverse.empty() || !in.forward_pieces.empty() ||
                       !in.reverse_pieces.empty();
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
                    Form& dst) {
      dst = Form{};
      if (c.empty()) {
        if (needed) add(sp + "." + key, "(missing)", "required: the command range reaches this branch");
        return;
      }
      if (c.size() > static_cast<std::size_t>(kMaxCurveDegree + 1)) {
        add(sp + "." + key, list_text(c),
            "at most " + std::to_string(kMaxCurveDegree + 1) + " coefficients (degree " +
                std::to_string(kMaxCurveDegree) + ")");
        return;
      }
      if (!std::all_of(c.begin(), c.end(), sane)) {
        add(sp + "." + key, list_text(c), kSaneText);
        return;
      }
      std::copy(c.begin(), c.end(), dst.c.begin());
      dst.degree = static_cast<int>(c.size()) - 1;
    };
    // A piecewise branch: sigma = +1 forward, -1 reverse; edge = its dead-band edge.
    auto load_pieces = [&](const ThrustCurvePieces& pc, const std::string& key, double sigma,
                           double edge, Form& dst) {
      dst = Form{};
      const std::string kp = sp + "." + key;
      const std::size_t P = pc.bernstein.size();
      if (P < 1 || P > static_cast<std::size_t>(kMaxCurvePieces) || pc.knots.size() != P + 1) {
        add(kp + ".knots", list_text(pc.knots),
            "1.." + std::to_string(kMaxCurvePieces) + " pieces: one more knot than bernstein "
            "lists (" + std::to_string(P) + " given)");
        return;
      }
      const double end = sigma > 0 ? command_max_ : command_min_;
      bool good = true;
      for (std::size_t i = 0; i < pc.knots.size(); ++i) {
        const double knot = pc.knots[i];
        if (!std::isfinite(knot) || (i > 0 && !((knot - pc.knots[i - 1]) * sigma > 0.0))) {
          add(kp + ".knots", list_text(pc.knots),
              std::string("finite commands moving away from neutral (") +
                  (sigma > 0 ? "increasing" : "decreasing") + ")");
          good = false;
          break;
        }
      }
      if (good && !(pc.knots.front() * sigma >= 0.0 && (pc.knots.front() - edge) * sigma <= 1e-12)) {
        add(kp + ".knots[0]", format_number(pc.knots.front()),
            "on the branch's side of neutral, at or before the dead-band edge (" +
                format_number(edge) + ")");
        good = false;
      }
      if (good && std::abs(pc.knots.back() - end) > 1e-12) {
        add(kp + ".knots[" + std::to_string(P) + "]", format_number(pc.knots.back()),
            "the end of the command range (" + format_number(end) + ")");
        good = false;
      }
      for (std::size_t j = 0; j < P && good; ++j) {
        const auto& b = pc.bernstein[j];
        const std::string kb = kp + ".bernstein[" + std::to_string(j) + "]";
        if (b.empty() || b.size() > static_cast<std::size_t>(kMaxCurveDegree + 1)) {
          add(kb, list_text(b), "1.." + std::to_string(kMaxCurveDegree + 1) + " coefficients");
          good = false;
        } else if (!std::all_of(b.begin(), b.end(), sane)) {
          add(kb, list_text(b), kSaneText);
          good = false;
        } else if (j > 0 && std::abs(b.front() - pc.bernstein[j - 1].back()) >
                                1e-9 * (1.0 + std::abs(b.front()))) {
          add(kb + "[0]", format_number(b.front()),
              "the pieces must join: equal to the previous piece's last coefficient (" +
                  format_number(pc.bernstein[j - 1].back()) + ")");
          good = false;
        }
      }
      if (!good) return;
      dst.pieces = static_cast<int>(P);
      for (std::size_t i = 0; i <= P; ++i) dst.knots[i] = pc.knots[i];
      for (std::size_t j = 0; j < P; ++j) {
        std::copy(pc.bernstein[j].begin(), pc.bernstein[j].end(), dst.bern[j].begin());
        dst.bern_degree[j] = static_cast<int>(pc.bernstein[j].size()) - 1;
      }
    };
    const bool fwd_pieces = !in.forward_pieces.empty(), rev_pieces = !in.reverse_pieces.empty();
    if (single && (fwd_pieces || rev_pieces)) {
      add(sp + ".coefficients", list_text(in.coefficients),
          "give either coefficients or forward/reverse, not both");
      continue;
    }
    if (fwd_pieces && !in.forward.empty()) {
      add(sp + ".forward", list_text(in.forward), "a polynomial or pieces {knots, bernstein}, not both");
      continue;
    }
    if (rev_pieces && !in.reverse.empty()) {
      add(sp + ".reverse", list_text(in.reverse), "a polynomial or pieces {knots, bernstein}, not both");
      continue;
    }
    if (single) {
      load(in.coefficients, "coefficients", true, out.fwd);
      out.rev = out.fwd;
    } else {
      if (fwd_pieces) {
        load_pieces(in.forward_pieces, "forward", 1.0, in.dead_band_max, out.fwd);
      } else {
        load(in.forward, "forward", command_max_ > in.dead_band_max, out.fwd);
      }
      if (rev_pieces) {
        load_pieces(in.reverse_pieces, "reverse", -1.0, in.dead_band_min, out.rev);
      } else {
        load(in.reverse, "reverse", command_min_ < in.dead_band_min, out.rev);
      }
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
  // Current tables: on every shape or on none; rows of commands rising within the command range.
  has_current_ = !spec_.shapes.front().current.empty();
  for (std::size_t k = 0; k < n; ++k) {
    const ThrustCurveCurrent& c = spec_.shapes[k].current;
    const std::string cp =
        (table ? path + ".voltage_table[" + std::to_string(k) + "]" : path) + ".current";
    if (c.empty() != !has_current_) {
      add(cp, c.empty() ? "(missing)" : "(given)",
          "every voltage_table entry needs a current table, or none (entry 0 " +
              std::string(has_current_ ? "has one" : "has none") + ")");
      continue;
    }
    if (c.empty()) continue;
    if (c.command.size() < 2 || c.current_A.size() != c.command.size()) {
      add(cp + ".current_A", std::to_string(c.current_A.size()) + " values",
          "as many as command (" + std::to_string(c.command.size()) + "), at least 2");
      continue;
    }
    for (std::size_t i = 0; i < c.command.size(); ++i) {
      const double u = c.command[i];
      if (!std::isfinite(u) || u < command_min_ - 1e-12 || u > command_max_ + 1e-12 ||
          (i > 0 && !(u > c.command[i - 1]))) {
        add(cp + ".command[" + std::to_string(i) + "]", format_number(u),
            "finite commands, strictly increasing, within the command range [" +
                format_number(command_min_) + ", " + format_number(command_max_) + "]");
        break;
      }
    }
    for (std::size_t i = 0; i < c.current_A.size(); ++i) {
      const double a = c.current_A[i];
      if (!(std::isfinite(a) && a >= 0.0 && a <= kMaxConfigMagnitude)) {
        add(cp + ".current_A[" + std::to_string(i) + "]", format_number(a),
            "a finite current >= 0 A");
        break;
      }
    }
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));

  // Each shape must rise away from its dead band, or the branch it defines gives no thrust.
  for (int k = 0; k < num_shapes_; ++k) {
    const std::string sp =
        table ? path + ".voltage_table[" + std::to_string(k) + "]" : path;
    const ThrustCurveShape& in = spec_.shapes[static_cast<std::size_t>(k)];
    apply_shapes(k, k, 0.0);
    const bool single = !in.coefficients.empty();
    if (command_max_ > fwd_.u_near && !(fwd_.f_far > fwd_.f_near)) {
      add(sp + (single ? ".coefficients" : ".forward"),
          in.forward_pieces.empty() ? list_text(single ? in.coefficients : in.forward)
                                    : list_text(in.forward_pieces.knots) + " (pieces)",
          "force must increase with the command above the dead band (slope " +
              format_number(slope(fwd_.u_near + 1e-9)) + " N at u = " +
              format_number(fwd_.u_near) + ")");
    }
    if (command_min_ < rev_.u_near && !(rev_.f_far < rev_.f_near)) {
      add(sp + (single ? ".coefficients" : ".reverse"),
          in.reverse_pieces.empty() ? list_text(single ? in.coefficients : in.reverse)
                                    : list_text(in.reverse_pieces.knots) + " (pieces)",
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
    apply_shapes(0, 0, 0.0);
    voltage_V_ = shapes_[0].voltage;
  }
}

void ThrustCurve::apply_shapes(int a, int b, double w) noexcept {
  const Shape& sa = shapes_[static_cast<std::size_t>(a)];
  const Shape& sb = shapes_[static_cast<std::size_t>(b)];
  for (Branch* br : {&fwd_, &rev_}) {
    br->a = a;
    br->b = b;
    br->w = w;
  }
  fwd_.sign = 1.0;
  fwd_.u_near = (1.0 - w) * sa.db_max + w * sb.db_max;
  fwd_.u_far = command_max_;
  rev_.sign = -1.0;
  rev_.u_near = (1.0 - w) * sa.db_min + w * sb.db_min;
  rev_.u_far = command_min_;
  prepare_branch(fwd_);
  prepare_branch(rev_);
}

void ThrustCurve::branch_value(const Branch& b, double u, double& f, double& df) const noexcept {
  const Shape& sa = shapes_[static_cast<std::size_t>(b.a)];
  (b.sign > 0.0 ? sa.fwd : sa.rev).evaluate(u, f, df);
  if (b.w != 0.0) {
    const Shape& sb = shapes_[static_cast<std::size_t>(b.b)];
    double g = 0.0, dg = 0.0;
    (b.sign > 0.0 ? sb.fwd : sb.rev).evaluate(u, g, dg);
    f = (1.0 - b.w) * f + b.w * g;
    df = (1.0 - b.w) * df + b.w * dg;
  }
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
      branch_value(b, u, f, df);
      if (!(df > 0.0)) {
        double dprev = 0.0;
        branch_value(b, prev, f, dprev);
        if (!(dprev > 0.0)) {
          far = prev;  // not rising at the previous sample either: the branch ends there
          break;
        }
        double lo = prev, hi = u;  // df(lo) > 0 >= df(hi): bisect on the slope
        for (int it = 0; it < 200 && lo != hi; ++it) {
          const double mid = 0.5 * (lo + hi);
          if (mid == lo || mid == hi) break;
          branch_value(b, mid, f, df);
          (df > 0.0 ? lo : hi) = mid;
        }
        far = lo;
        break;
      }
      prev = u;
    }
  }
  b.u_far = far;
  branch_value(b, b.u_near, b.f_near, df);
  branch_value(b, b.u_far, b.f_far, df);
  for (int j = 0; j < kTableSize; ++j) {
    const double u = b.u_near + (b.u_far - b.u_near) * j / (kTableSize - 1);
    b.u_table[static_cast<std::size_t>(j)] = u;
    branch_value(b, u, b.f_table[static_cast<std::size_t>(j)], df);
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
    branch_value(b, u, f, df);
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
    branch_value(fwd_, u, force, slope);
  } else if (u < rev_.u_near) {
    branch_value(rev_, u, force, slope);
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

namespace {
// Linear interpolation of a current table at u, held at the end rows (binary search: no allocation).
double table_current(const ThrustCurveCurrent& c, double u) noexcept {
  const auto& x = c.command;
  const auto& y = c.current_A;
  if (u <= x.front()) return y.front();
  if (u >= x.back()) return y.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), u) - x.begin());
  const std::size_t lo = hi - 1;
  const double s = (u - x[lo]) / (x[hi] - x[lo]);
  return (1.0 - s) * y[lo] + s * y[hi];
}
}  // namespace

double ThrustCurve::current_A(double command) const noexcept {
  if (!has_current_ || std::isnan(command)) return std::numeric_limits<double>::quiet_NaN();
  const double u = std::clamp(command, command_min_, command_max_);
  // The active voltage's mix: fwd_ and rev_ share the shapes a, b and the weight w.
  const double ia = table_current(spec_.shapes[static_cast<std::size_t>(fwd_.a)].current, u);
  if (fwd_.w == 0.0) return ia;
  const double ib = table_current(spec_.shapes[static_cast<std::size_t>(fwd_.b)].current, u);
  return (1.0 - fwd_.w) * ia + fwd_.w * ib;
}

double ThrustCurve::power_W(double command) const noexcept {
  return current_A(command) * voltage_V_;
}

Status ThrustCurve::set_voltage(double voltage_V) noexcept {
  if (num_shapes_ <= 1) return Status::ok;
  if (!std::isfinite(voltage_V)) return Status::fallback;
  const double lo = shapes_[0].voltage;
  const double hi = shapes_[static_cast<std::size_t>(num_shapes_ - 1)].voltage;
  const double v = std::clamp(voltage_V, lo, hi);
  int i = 0;
  while (i < num_shapes_ - 2 && v > shapes_[static_cast<std::size_t>(i + 1)].voltage) ++i;
  const double w = (v - shapes_[static_cast<std::size_t>(i)].voltage) /
                   (shapes_[static_cast<std::size_t>(i + 1)].voltage - shapes_[static_cast<std::size_t>(i)].voltage);
  apply_shapes(i, i + 1, w);
  voltage_V_ = v;
  return v == voltage_V ? Status::ok : Status::saturated;
}

}  // namespace mvp
