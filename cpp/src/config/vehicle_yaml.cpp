#include "mvp/config/vehicle_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include "strict_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace mvp {
namespace {

using namespace strict_yaml;

// --- poses ----------------------------------------------------------------------------------------

using FrameMap = std::map<std::string, Pose>;  // frame name → that frame's pose in the body frame

/// position_m and rpy_rad | quaternion_wxyz of a mapping (the frame key is the caller's).
std::optional<Pose> read_transform(Map& m, bool orientation_required) {
  auto p = m.numbers("position_m", true, 3, "x, y, z in m");
  const bool has_rpy = m.has("rpy_rad"), has_q = m.has("quaternion_wxyz");
  Pose pose;
  bool ok = p.has_value();
  if (p) pose.position_m = Vector3((*p)[0], (*p)[1], (*p)[2]);
  if (has_rpy && has_q) {
    m.issues().error(m.at("quaternion_wxyz"), render(m.get("quaternion_wxyz")),
                     "give either rpy_rad or quaternion_wxyz, not both");
    return std::nullopt;
  }
  if (has_rpy) {
    auto rpy = m.numbers("rpy_rad", true, 3, "roll, pitch, yaw in rad (ZYX)");
    if (rpy) pose.orientation = quaternion_from_euler(Vector3((*rpy)[0], (*rpy)[1], (*rpy)[2]));
    ok = ok && rpy.has_value();
  } else if (has_q) {
    auto q = m.numbers("quaternion_wxyz", true, 4, "unit quaternion w, x, y, z");
    if (q) {
      Quaternion quat((*q)[0], (*q)[1], (*q)[2], (*q)[3]);
      const double norm = quat.norm();
      if (std::abs(norm - 1.0) > 1e-6) {
        m.issues().error(m.at("quaternion_wxyz"), vec_text(*q),
                         "must be a unit quaternion (norm " + format_number(norm) + ")");
        ok = false;
      } else {
        // Renormalise only when it changes something, so that saved files read back bit-exact.
        if (std::abs(norm - 1.0) > 4e-16) quat.normalize();
        pose.orientation = quat;
      }
    } else {
      ok = false;
    }
  } else if (orientation_required) {
    m.issues().error(m.at("rpy_rad"), "(missing)",
                     "required: an orientation, rpy_rad [roll, pitch, yaw] or quaternion_wxyz");
    ok = false;
  }
  if (!ok) return std::nullopt;
  return pose;
}

/// A pose block with an optional `frame`, converted to the body frame.
std::optional<Pose> read_pose(const YAML::Node& node, const std::string& path, Issues& issues,
                              const FrameMap& frames, bool orientation_required) {
  Map m(node, path, issues);
  if (!m.ok()) return std::nullopt;
  std::string frame = "body";
  if (auto f = m.string("frame", false, "a frame named under `frames`, or body")) frame = *f;
  auto pose = read_transform(m, orientation_required);
  m.finish();
  if (frame != "body" && frames.count(frame) == 0) {
    std::string list = "body";
    for (const auto& kv : frames) list += ", " + kv.first;
    issues.error(m.at("frame"), frame, "unknown frame (defined: " + list + ")");
    return std::nullopt;
  }
  if (!pose) return std::nullopt;
  if (frame == "body") return pose;
  return frames.at(frame) * *pose;
}

FrameMap read_frames(Map& top, Issues& issues) {
  FrameMap frames;
  if (!top.has("frames")) return frames;
  Map fm(top.get("frames"), "frames", issues);
  if (!fm.ok()) return frames;
  for (const auto& kv : top.get("frames")) {
    const std::string name = kv.first.Scalar();
    Map f(kv.second, fm.at(name), issues);
    fm.has(name);
    if (!f.ok()) continue;
    if (name == "body") {
      issues.error(f.path(), render(kv.second), "`body` is the body frame itself; use another name");
      continue;
    }
    const bool a = f.has("body_in_frame"), b = f.has("frame_in_body");
    if (a == b) {
      issues.error(f.at("body_in_frame"), a ? "given with frame_in_body" : "(missing)",
                   "give exactly one of body_in_frame (the body frame's pose in this frame, as a "
                   "URDF gives the CG link) or frame_in_body");
      f.finish();
      continue;
    }
    const std::string key = a ? "body_in_frame" : "frame_in_body";
    Map t(f.get(key), f.at(key), issues);
    if (t.ok()) {
      if (auto pose = read_transform(t, true)) frames[name] = a ? pose->inverse() : *pose;
      t.finish();
    }
    f.finish();
  }
  return frames;
}

// --- blocks ---------------------------------------------------------------------------------------

std::optional<Limits> read_limits(Map& parent, const std::string& key, bool required,
                                  const std::string& unit) {
  if (parent.missing(key, required, "{min, max} in " + unit)) return std::nullopt;
  Map m(parent.get(key), parent.at(key), parent.issues());
  if (!m.ok()) return std::nullopt;
  auto lo = m.number("min", true, unit);
  auto hi = m.number("max", true, unit);
  m.finish();
  if (!lo || !hi) return std::nullopt;
  if (!(*lo < *hi)) {
    parent.issues().error(m.at("max"), format_number(*hi),
                          "must be > " + m.at("min") + " (" + format_number(*lo) + ")");
    return std::nullopt;
  }
  return Limits{*lo, *hi};
}

/// A 6-vector (diagonal) or a 6×6 list of rows; `size` 3 for the inertia.
template <int N>
std::optional<Eigen::Matrix<double, N, N>> read_matrix(Map& m, const std::string& key,
                                                       bool required, const std::string& what) {
  if (m.missing(key, required, what)) return std::nullopt;
  const YAML::Node n = m.get(key);
  const std::string where = m.at(key);
  Issues& issues = m.issues();
  const std::string expect = "expected a list of " + std::to_string(N) + " numbers (diagonal) or " +
                             std::to_string(N) + " rows of " + std::to_string(N) + ": " + what;
  if (!n.IsSequence() || static_cast<int>(n.size()) != N) {
    issues.error(where, render(n), expect);
    return std::nullopt;
  }
  Eigen::Matrix<double, N, N> out = Eigen::Matrix<double, N, N>::Zero();
  if (n[0].IsSequence()) {
    for (int r = 0; r < N; ++r) {
      auto row = m.numbers_of(n[static_cast<std::size_t>(r)], indexed(where, r), N, what);
      if (!row) return std::nullopt;
      for (int c = 0; c < N; ++c) out(r, c) = (*row)[static_cast<std::size_t>(c)];
    }
  } else {
    auto diag = m.numbers_of(n, where, N, what);
    if (!diag) return std::nullopt;
    for (int i = 0; i < N; ++i) out(i, i) = (*diag)[static_cast<std::size_t>(i)];
  }
  return out;
}

std::optional<ThrustCurveShape> read_shape(Map& m, bool in_table) {
  ThrustCurveShape shape;
  bool ok = true;
  if (m.has("coefficients")) {
    auto c = m.numbers("coefficients", true, -1, "force N = sum c_i u^i, low -> high degree");
    ok = ok && c.has_value();
    if (c) shape.coefficients = *c;
  }
  for (const char* key : {"forward", "reverse"}) {
    if (!m.has(key)) continue;
    const bool fwd = key[0] == 'f';
    if (m.get(key).IsMap()) {  // piecewise: {knots, bernstein}
      Map p(m.get(key), m.at(key), m.issues());
      ThrustCurvePieces pieces;
      auto knots = p.numbers("knots", true, -1,
                             "commands between the pieces, from the dead-band side outwards");
      if (knots) pieces.knots = *knots;
      ok = ok && knots.has_value();
      if (!p.missing("bernstein", true, "Bernstein coefficients (N) of each piece")) {
        const YAML::Node b = p.get("bernstein");
        if (!b.IsSequence() || b.size() == 0) {
          m.issues().error(p.at("bernstein"), render(b), "expected a list of lists of numbers, one per piece");
          ok = false;
        } else {
          for (std::size_t i = 0; i < b.size(); ++i) {
            auto c = p.numbers_of(b[i], indexed(p.at("bernstein"), i), -1,
                                  "Bernstein coefficients of one piece, N");
            if (c) pieces.bernstein.push_back(*c); else ok = false;
          }
        }
      } else {
        ok = false;
      }
      p.finish();
      (fwd ? shape.forward_pieces : shape.reverse_pieces) = pieces;
    } else {
      auto c = m.numbers(key, true, -1,
                         std::string(fwd ? "forward" : "reverse") +
                             "-branch polynomial, low -> high degree (or {knots, bernstein})");
      ok = ok && c.has_value();
      if (c) (fwd ? shape.forward : shape.reverse) = *c;
    }
  }
  if (auto db = m.numbers("dead_band", false, 2, "[min, max] commands with no thrust")) {
    shape.dead_band_min = (*db)[0];
    shape.dead_band_max = (*db)[1];
  } else if (m.has("dead_band")) {
    ok = false;
  }
  if (auto v = m.number("voltage_V", in_table, "supply voltage of this curve, V")) shape.voltage_V = *v;
  if (m.has("current")) {  // supply current against command at this voltage: {command, current_A}
    Map c(m.get("current"), m.at("current"), m.issues());
    if (!c.ok()) {
      ok = false;
    } else {
      auto u = c.numbers("command", true, -1, "commands of the current table, increasing");
      auto a = c.numbers("current_A", true, -1, "supply current at each command, A");
      c.finish();
      if (u && a) {
        shape.current.command = *u;
        shape.current.current_A = *a;
      } else {
        ok = false;
      }
    }
  }
  if (!ok) return std::nullopt;
  return shape;
}

std::optional<ThrustCurveSpec> read_thrust_curve(Map& parent, const std::string& key) {
  if (parent.missing(key, true, "the thrust curve block")) return std::nullopt;
  Map m(parent.get(key), parent.at(key), parent.issues());
  if (!m.ok()) return std::nullopt;
  ThrustCurveSpec spec;
  bool ok = true;
  if (auto r = m.numbers("command_range", false, 2, "[min, max] command")) {
    spec.command_min = (*r)[0];
    spec.command_max = (*r)[1];
  } else if (m.has("command_range")) {
    ok = false;
  }
  if (m.has("voltage_table")) {
    for (const char* k : {"coefficients", "forward", "reverse", "dead_band", "voltage_V", "current"}) {
      if (m.has(k)) {
        m.issues().error(m.at(k), render(m.get(k)),
                         "not beside voltage_table: give it in each voltage_table entry");
        ok = false;
      }
    }
    const YAML::Node table = m.get("voltage_table");
    if (!table.IsSequence() || table.size() < 2) {
      m.issues().error(m.at("voltage_table"), render(table),
                       "a list of at least 2 entries {voltage_V, coefficients | forward/reverse, "
                       "dead_band, current}");
      ok = false;
    } else {
      for (std::size_t i = 0; i < table.size(); ++i) {
        Map e(table[i], indexed(m.at("voltage_table"), i), m.issues());
        if (!e.ok()) {
          ok = false;
          continue;
        }
        auto shape = read_shape(e, true);
        e.finish();
        if (shape) spec.shapes.push_back(*shape); else ok = false;
      }
    }
    if (auto nv = m.number("nominal_voltage_V", false, "voltage used until the battery reports one, V"))
      spec.nominal_voltage_V = *nv;
  } else {
    if (m.has("nominal_voltage_V")) {
      m.issues().error(m.at("nominal_voltage_V"), render(m.get("nominal_voltage_V")),
                       "only with voltage_table (a plain curve has one voltage: voltage_V)");
      ok = false;
    }
    auto shape = read_shape(m, false);
    if (shape) spec.shapes.push_back(*shape); else ok = false;
  }
  m.finish();
  if (!ok) return std::nullopt;
  try {
    ThrustCurve check(spec, m.path());
  } catch (const ConfigError& e) {
    for (const auto& issue : e.issues()) m.issues().errors.push_back(issue);
    return std::nullopt;
  }
  return spec;
}

std::optional<Articulation> read_articulation(Map& parent) {
  Map m(parent.get("articulation"), parent.at("articulation"), parent.issues());
  if (!m.ok()) return std::nullopt;
  Articulation a;
  bool ok = true;
  if (auto axis = m.numbers("axis", true, 3, "servo axis in the thruster's base frame")) {
    Vector3 v((*axis)[0], (*axis)[1], (*axis)[2]);
    if (v.norm() < 1e-9) {
      m.issues().error(m.at("axis"), vec_text(*axis), "must be a non-zero vector");
      ok = false;
    } else {
      v.normalize();
      if (std::abs(v.x()) > 1e-6) {
        m.issues().error(m.at("axis"), vec_text(*axis),
                         "must be perpendicular to the thrust axis +x of the base frame (x "
                         "component 0)");
        ok = false;
      }
      a.axis = v;
    }
  } else {
    ok = false;
  }
  if (auto lim = read_limits(m, "angle_limits_rad", true, "rad")) {
    if (lim->min < -2 * kPi || lim->max > 2 * kPi) {
      m.issues().error(m.at("angle_limits_rad"),
                       "{min: " + format_number(lim->min) + ", max: " + format_number(lim->max) + "}",
                       "servo travel must lie within [-2 pi, 2 pi] rad");
      ok = false;
    }
    a.angle_limits_rad = *lim;
  } else {
    ok = false;
  }
  if (auto w = m.number("speed_rad_s", true, "servo slew rate in rad/s, > 0")) {
    if (!(*w > 0.0 && std::isfinite(*w))) {
      m.issues().error(m.at("speed_rad_s"), format_number(*w), "must be > 0 and finite");
      ok = false;
    }
    a.speed_rad_s = *w;
  } else {
    ok = false;
  }
  a.reversible = m.boolean("reversible", false, "may the thruster push backwards").value_or(false);
  m.finish();
  if (!ok) return std::nullopt;
  return a;
}

void read_thrusters(Map& top, Vehicle& v, const FrameMap& frames, Issues& issues) {
  if (top.missing("thrusters", true, "a list of thrusters")) return;
  const YAML::Node list = top.get("thrusters");
  if (!list.IsSequence() || list.size() == 0) {
    issues.error("thrusters", render(list), "expected a non-empty list of thrusters");
    return;
  }
  if (list.size() > static_cast<std::size_t>(kMaxThrusters)) {
    issues.error("thrusters", std::to_string(list.size()) + " thrusters",
                 "at most " + std::to_string(kMaxThrusters));
    return;
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    Map m(list[i], indexed("thrusters", i), issues);
    if (!m.ok()) continue;
    ThrusterConfig t;
    bool ok = true;
    if (auto name = m.string("name", true, "a unique name")) {
      t.name = *name;
      if (!valid_name(*name)) {
        issues.error(m.at("name"), *name, "letters, digits, _ and - only");
        ok = false;
      } else if (!names.insert(*name).second) {
        issues.error(m.at("name"), *name, "duplicate thruster name");
        ok = false;
      }
    } else {
      ok = false;
    }
    if (auto kind = m.string("kind", true, "fixed or articulated")) {
      if (*kind == "fixed") {
        t.kind = ThrusterKind::fixed;
      } else if (*kind == "articulated") {
        t.kind = ThrusterKind::articulated;
      } else {
        issues.error(m.at("kind"), *kind, "expected fixed or articulated");
        ok = false;
      }
    } else {
      ok = false;
    }
    if (!m.missing("pose", true, "{position_m, rpy_rad | quaternion_wxyz; optional frame}")) {
      if (auto pose = read_pose(m.get("pose"), m.at("pose"), issues, frames, true)) {
        t.pose = *pose;
      } else {
        ok = false;
      }
    } else {
      ok = false;
    }
    auto spec = read_thrust_curve(m, "thrust_curve");
    if (spec) t.thrust_curve = *spec; else ok = false;
    auto lim = read_limits(m, "limits_N", true, "N");
    if (lim) t.limits_N = *lim; else ok = false;
    if (auto slew = m.number("slew_N_per_s", false, "largest change of force per second, > 0")) {
      if (!(*slew > 0.0)) {
        issues.error(m.at("slew_N_per_s"), format_number(*slew), "must be > 0 (omit: unlimited)");
        ok = false;
      }
      t.slew_N_per_s = *slew;
    }
    const bool has_art = m.has("articulation");
    if (t.kind == ThrusterKind::articulated) {
      if (!has_art) {
        issues.error(m.at("articulation"), "(missing)",
                     "required for an articulated thruster: {axis, angle_limits_rad, speed_rad_s, "
                     "reversible}");
        ok = false;
      } else if (auto a = read_articulation(m)) {
        t.articulation = *a;
      } else {
        ok = false;
      }
    } else if (has_art) {
      issues.error(m.at("articulation"), render(m.get("articulation")),
                   "only for kind: articulated");
      ok = false;
    }
    m.finish();
    if (!ok) continue;

    if (t.articulation && !t.articulation->reversible && t.limits_N.min < 0.0) {
      issues.error(m.at("limits_N.min"), format_number(t.limits_N.min),
                   "must be >= 0 for an articulated thruster that is not reversible");
      continue;
    }
    // The limits actually usable: what the curve can give bounds what the config asks.
    const ThrustCurve curve(t.thrust_curve, m.at("thrust_curve"));
    t.effective_limits_N = t.limits_N;
    const std::string at_v =
        curve.voltage_aware() ? " at the nominal " + format_short(curve.voltage_V()) + " V" : "";
    if (t.limits_N.max > curve.max_force_N()) {
      issues.warn(m.at("limits_N.max"), format_number(t.limits_N.max),
                  "beyond what the thrust curve can give" + at_v + " (" +
                      format_short(curve.max_force_N()) + " N at u = " +
                      format_short(curve.max_usable_command()) + "); the effective limit is " +
                      format_short(curve.max_force_N()) + " N");
      t.effective_limits_N.max = curve.max_force_N();
    }
    if (t.limits_N.min < curve.min_force_N()) {
      issues.warn(m.at("limits_N.min"), format_number(t.limits_N.min),
                  "beyond what the thrust curve can give" + at_v + " (" +
                      format_short(curve.min_force_N()) + " N at u = " +
                      format_short(curve.min_usable_command()) + "); the effective limit is " +
                      format_short(curve.min_force_N()) + " N");
      t.effective_limits_N.min = curve.min_force_N();
    }
    if (!(t.effective_limits_N.min < t.effective_limits_N.max)) {
      issues.error(m.at("limits_N"),
                   "{min: " + format_number(t.limits_N.min) + ", max: " +
                       format_number(t.limits_N.max) + "}",
                   "no force in these limits is reachable by the thrust curve");
      continue;
    }
    v.thrusters.push_back(std::move(t));
  }
}

void read_body(Map& top, Vehicle& v, Issues& issues) {
  if (top.missing("body", true, "{mass_kg, inertia_kg_m2, cb_m, volume_m3 | buoyancy_N, hull}"))
    return;
  Map m(top.get("body"), "body", issues);
  if (!m.ok()) return;
  RigidBody& b = v.body;
  if (auto mass = m.number("mass_kg", true, "vehicle mass in kg, > 0")) {
    if (!(*mass > 0.0 && std::isfinite(*mass)))
      issues.error(m.at("mass_kg"), format_number(*mass), "must be > 0 and finite");
    b.mass_kg = *mass;
  }
  if (auto inertia = read_matrix<3>(m, "inertia_kg_m2", true, "inertia about the CG in kg m^2")) {
    const Matrix3& I = *inertia;
    b.inertia_kg_m2 = I;
    const Eigen::SelfAdjointEigenSolver<Matrix3> eig(0.5 * (I + I.transpose()));
    const double ixx = I(0, 0), iyy = I(1, 1), izz = I(2, 2);
    if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, I.cwiseAbs().maxCoeff())) {
      issues.error(m.at("inertia_kg_m2"), render(m.get("inertia_kg_m2")), "must be symmetric");
    } else if (!(eig.eigenvalues().minCoeff() > 0.0)) {
      issues.error(m.at("inertia_kg_m2"), render(m.get("inertia_kg_m2")),
                   "must be positive definite");
    } else if (ixx + iyy < izz * (1 - 1e-9) || ixx + izz < iyy * (1 - 1e-9) ||
               iyy + izz < ixx * (1 - 1e-9)) {
      issues.error(m.at("inertia_kg_m2"), render(m.get("inertia_kg_m2")),
                   "violates the triangle inequality (each principal moment <= the sum of the "
                   "other two): not a physical body");
    }
  }
  if (auto cb = m.numbers("cb_m", true, 3, "centre of buoyancy relative to the CG, m")) {
    b.cb_m = Vector3((*cb)[0], (*cb)[1], (*cb)[2]);
  }
  if (auto rho = m.number("water_density_kg_m3", false, "kg/m^3")) {
    if (!(*rho > 0.0 && std::isfinite(*rho))) {
      issues.error(m.at("water_density_kg_m3"), format_number(*rho), "must be > 0");
    } else if (*rho < 990.0 || *rho > 1050.0) {
      issues.warn(m.at("water_density_kg_m3"), format_number(*rho),
                  "unusual for water (fresh 998, sea about 1025 kg/m^3)");
    }
    b.water_density_kg_m3 = *rho;
  }
  const bool has_vol = m.has("volume_m3"), has_buoy = m.has("buoyancy_N");
  if (has_vol == has_buoy) {
    issues.error(m.at("volume_m3"), has_vol ? "given with buoyancy_N" : "(missing)",
                 "give exactly one of volume_m3 (displaced volume) or buoyancy_N");
  } else if (has_vol) {
    if (auto vol = m.number("volume_m3", true, "displaced volume in m^3, > 0")) {
      if (!(*vol > 0.0 && std::isfinite(*vol)))
        issues.error(m.at("volume_m3"), format_number(*vol), "must be > 0");
      b.volume_m3 = *vol;
    }
  } else if (auto buoy = m.number("buoyancy_N", true, "buoyancy fully submerged in N, > 0")) {
    if (!(*buoy > 0.0 && std::isfinite(*buoy)))
      issues.error(m.at("buoyancy_N"), format_number(*buoy), "must be > 0");
    b.volume_m3 = *buoy / (b.water_density_kg_m3 * kGravity);
  }
  if (!m.missing("hull", true, "{shape: cylinder|box, length_m, diameter_m | width_m, height_m}")) {
    Map h(m.get("hull"), m.at("hull"), issues);
    if (h.ok()) {
      auto shape = h.string("shape", true, "cylinder or box");
      auto positive = [&](const std::string& key) {
        auto x = h.number(key, true, "m, > 0");
        if (x && !(*x > 0.0 && std::isfinite(*x))) {
          issues.error(h.at(key), format_number(*x), "must be > 0");
        }
        return x.value_or(0.0);
      };
      b.hull.length_m = positive("length_m");
      if (shape && *shape == "cylinder") {
        b.hull.shape = HullShape::cylinder;
        b.hull.diameter_m = positive("diameter_m");
      } else if (shape && *shape == "box") {
        b.hull.shape = HullShape::box;
        b.hull.width_m = positive("width_m");
        b.hull.height_m = positive("height_m");
      } else {
        if (shape) issues.error(h.at("shape"), *shape, "expected cylinder or box");
        for (const char* key : {"diameter_m", "width_m", "height_m"}) h.has(key);  // no cascade
      }
      h.finish();
    }
  }
  m.finish();
  if (b.mass_kg > 0.0 && b.volume_m3 > 0.0) {
    const double margin = (b.buoyancy_N() - b.weight_N()) / b.weight_N();
    if (margin < -0.05 || margin > 0.10) {
      issues.warn(has_vol ? "body.volume_m3" : "body.buoyancy_N",
                  format_number(has_vol ? b.volume_m3 : b.buoyancy_N()),
                  "buoyancy is " + format_number(std::round(margin * 1000.0) / 10.0) +
                      " % of the weight away from neutral (expected -5 % .. +10 %)");
    }
    const double hull_volume =
        b.hull.shape == HullShape::cylinder
            ? kPi / 4.0 * b.hull.diameter_m * b.hull.diameter_m * b.hull.length_m
            : b.hull.length_m * b.hull.width_m * b.hull.height_m;
    if (hull_volume > 0.0 && b.volume_m3 > 1.05 * hull_volume) {
      issues.warn("body.hull", format_number(hull_volume) + " m^3",
                  "the hull envelope is smaller than the displaced volume (" +
                      format_number(b.volume_m3) + " m^3): the submerged fraction will be off");
    }
  }
}

void read_hydrodynamics(Map& top, Vehicle& v, Issues& issues) {
  if (top.missing("hydrodynamics", true, "{added_mass, linear_damping, quadratic_damping}")) return;
  Map m(top.get("hydrodynamics"), "hydrodynamics", issues);
  if (!m.ok()) return;
  struct Item {
    const char* key;
    Matrix6* dst;
    const char* what;
  } items[] = {{"added_mass", &v.hydrodynamics.added_mass, "M_A over u v w p q r (positive)"},
               {"linear_damping", &v.hydrodynamics.linear_damping, "D_l (positive)"},
               {"quadratic_damping", &v.hydrodynamics.quadratic_damping, "D_q (positive)"}};
  for (const Item& item : items) {
    auto mat = read_matrix<6>(m, item.key, true, item.what);
    if (!mat) continue;
    *item.dst = *mat;
    if (mat->diagonal().minCoeff() < 0.0) {
      issues.error(m.at(item.key), render(m.get(item.key)),
                   "diagonal entries must be >= 0 (positive magnitudes, Fossen's M nu' + D nu = "
                   "tau convention)");
    }
  }
  m.finish();
  const Matrix6& ma = v.hydrodynamics.added_mass;
  if ((ma - ma.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, ma.cwiseAbs().maxCoeff())) {
    issues.warn("hydrodynamics.added_mass", "not symmetric",
                "an ideal-fluid added-mass matrix is symmetric; the simulator uses (M_A + M_A^T)/2");
  }
  if (v.hydrodynamics.linear_damping.diagonal().isZero() &&
      v.hydrodynamics.quadratic_damping.diagonal().isZero()) {
    issues.warn("hydrodynamics", "no damping",
                "with zero damping a simulated vehicle never reaches a steady speed");
  }
}

void read_sensors(Map& top, Vehicle& v, const FrameMap& frames, Issues& issues) {
  if (!top.has("sensors")) return;
  const YAML::Node list = top.get("sensors");
  if (!list.IsSequence()) {
    issues.error("sensors", render(list), "expected a list of sensors");
    return;
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    Map m(list[i], indexed("sensors", i), issues);
    if (!m.ok()) continue;
    SensorConfig s;
    bool ok = true;
    if (auto name = m.string("name", true, "a unique name")) {
      s.name = *name;
      if (!valid_name(*name) || !names.insert(*name).second) {
        issues.error(m.at("name"), *name, "a unique name of letters, digits, _ and -");
        ok = false;
      }
    } else {
      ok = false;
    }
    if (auto type = m.string("type", true, kSensorTypeNames)) {
      if (auto t = sensor_type_from_string(*type)) {
        s.type = *t;
      } else {
        issues.error(m.at("type"), *type, std::string("expected ") + kSensorTypeNames);
        ok = false;
      }
    } else {
      ok = false;
    }
    if (!m.missing("mount", true, "{position_m, rpy_rad | quaternion_wxyz; optional frame}")) {
      if (auto pose = read_pose(m.get("mount"), m.at("mount"), issues, frames, false)) {
        s.mount = *pose;
      } else {
        ok = false;
      }
    } else {
      ok = false;
    }
    if (auto rate = m.number("rate_Hz", true, "output rate in Hz, > 0")) {
      if (!(*rate > 0.0 && std::isfinite(*rate))) {
        issues.error(m.at("rate_Hz"), format_number(*rate), "must be > 0");
        ok = false;
      }
      s.rate_Hz = *rate;
    } else {
      ok = false;
    }
    if (auto preset = m.string("preset", false, "a named specification")) {
      const auto& presets = sensor_preset_names(s.type);
      if (std::find(presets.begin(), presets.end(), *preset) == presets.end()) {
        std::string known;
        for (const auto& n : presets) known += (known.empty() ? "" : ", ") + n;
        issues.error(m.at("preset"), *preset,
                     presets.empty() ? std::string("no presets for a ") + to_string(s.type) + " sensor"
                                     : "expected one of " + known);
        ok = false;
      }
      s.preset = *preset;
    }
    if (m.has("specs") && ok) {
      Map sp(m.get("specs"), m.at("specs"), issues);
      if (sp.ok()) {
        for (const auto& name : sensor_spec_names(s.type)) {
          if (auto x = sp.number(name, false, "see docs/vehicle_config.md")) {
            const double lo = sensor_spec_min(s.type, name), hi = sensor_spec_max(s.type, name);
            if (!(*x >= lo && std::isfinite(*x))) {
              issues.error(sp.at(name), format_number(*x),
                           lo == 0.0 ? "must be >= 0 and finite" : "must be finite");
              ok = false;
            } else if (!(*x < hi)) {
              issues.error(sp.at(name), format_number(*x), "must be in [0, " + format_number(hi) + ")");
              ok = false;
            }
            s.specs.emplace_back(name, *x);
          }
        }
        sp.finish();
      }
    }
    if (m.has("calibration") && ok) {
      // What a calibration found about the readings (config/vehicle.hpp ReadingCalibration): the
      // keys the type takes, each finite and in its range; absent keys keep "no correction".
      if (sensor_calibration_names(s.type).empty()) {
        issues.error(m.at("calibration"), render(m.get("calibration")),
                     std::string("no calibration keys for a ") + to_string(s.type) + " sensor");
        ok = false;
      } else {
        Map cm(m.get("calibration"), m.at("calibration"), issues);
        if (cm.ok()) {
          ok = read_fields(cm, s.calibration, sensor_type_bit(s.type)) && ok;
          cm.finish();
        } else {
          ok = false;
        }
      }
    }
    if (ok) {
      for (const auto& need : sensor_required_specs(s.type)) {
        const bool given = std::any_of(s.specs.begin(), s.specs.end(),
                                       [&](const auto& kv) { return kv.first == need; });
        if (!given) {
          issues.error(m.at("specs") + "." + need, "(missing)",
                       std::string("a ") + to_string(s.type) + " needs its image size and intrinsics " +
                           "(width_px, height_px, fx_px, fy_px, cx_px, cy_px)");
          ok = false;
        } else if (need != "cx_px" && need != "cy_px") {
          const double value = std::find_if(s.specs.begin(), s.specs.end(), [&](const auto& kv) { return kv.first == need; })->second;
          if (!(value > 0.0) || ((need == "width_px" || need == "height_px") && value != std::floor(value))) {
            issues.error(m.at("specs") + "." + need, format_number(value),
                         need == "fx_px" || need == "fy_px" ? "must be > 0" : "must be a whole number of px >= 1");
            ok = false;
          }
        }
      }
    }
    m.finish();
    if (ok) v.sensors.push_back(std::move(s));
  }
}

// The largest body-frame force (N) all thrusters together can give along body axis `axis` (0 = x,
// 1 = y, 2 = z) in either direction, each within its effective limits (articulated ones at their
// best servo angle, sampled over the servo travel): what a mode's u, v or w output can reach.
double body_force_reach(const Vehicle& v, int axis) {
  double up = 0.0, down = 0.0;
  for (const ThrusterConfig& t : v.thrusters) {
    const Limits& f = t.effective_limits_N;
    double best_up = 0.0, best_down = 0.0;
    const int samples = t.articulation ? 181 : 1;
    for (int k = 0; k < samples; ++k) {
      Vector3 dir = t.direction();
      if (t.articulation) {
        const Limits& a = t.articulation->angle_limits_rad;
        const double angle = a.min + (a.max - a.min) * k / (samples - 1);
        dir = t.pose.rotation() * (Eigen::AngleAxisd(angle, t.articulation->axis) * Vector3::UnitX());
      }
      const double lo = dir[axis] * f.min, hi = dir[axis] * f.max;
      best_up = std::max({best_up, lo, hi});
      best_down = std::max({best_down, -lo, -hi});
    }
    up += best_up;
    down += best_down;
  }
  return std::max(up, down);
}

// A mode that mixes world-frame position DOFs with body-frame force DOFs: the body outputs turn
// with the vehicle (u and v project onto north and east as the heading turns; w adds to z when
// level), and the world DOF's integral is what must cancel them in steady state. A limit below what
// those outputs can add (their output limit, or the thrusters' reach) leaves a steady offset while
// the allocator reports ok: warn, naming the figure.
void warn_integral_limits(const Vehicle& v, const ControlMode& mode,
                          const std::map<Dof, std::string>& paths, Issues& issues) {
  auto output = [&](Dof d, int axis) {
    if (!mode.dofs.contains(d)) return 0.0;
    return std::min(mode.gain(d).output_limit, body_force_reach(v, axis));
  };
  const double horizontal = std::hypot(output(Dof::u, 0), output(Dof::v, 1));
  const double vertical = output(Dof::w, 2);
  for (Dof d : {Dof::x, Dof::y, Dof::z}) {
    if (!mode.dofs.contains(d) || !(mode.gain(d).i > 0.0)) continue;
    const double need = d == Dof::z ? vertical : horizontal;
    const double limit = mode.gain(d).integral_limit;
    if (!(limit < need)) continue;
    const std::string sources = d == Dof::z ? "w output" : "u and v outputs";
    issues.warn(paths.at(d), format_number(limit),
                std::string("at least the ") + format_number(need) + " N that the mode's " + sources +
                    " can add on world " + to_string(d) +
                    (d == Dof::z ? " (level)" : " as the heading turns") +
                    " (their output_limit, or the thrusters' reach): below it the " + to_string(d) +
                    " integral cannot cancel them and a steady offset remains while the allocator "
                    "reports ok; raise it or omit it (unbounded)");
  }
}

void read_control_modes(Map& top, Vehicle& v, Issues& issues) {
  if (!top.has("control_modes")) return;
  Map modes(top.get("control_modes"), "control_modes", issues);
  if (!modes.ok()) return;
  for (const auto& kv : top.get("control_modes")) {
    const std::string name = kv.first.Scalar();
    modes.has(name);
    Map m(kv.second, modes.at(name), issues);
    if (!m.ok()) continue;
    ControlMode mode;
    mode.name = name;
    std::map<Dof, std::string> limit_paths;  // where each DOF's integral_limit is (or would be)
    bool ok = true;
    if (!valid_name(name)) {
      issues.error(m.path(), name, "a mode name of letters, digits, _ and -");
      ok = false;
    }
    for (const auto& dkv : kv.second) {
      const std::string key = dkv.first.Scalar();
      auto dof = parse_dof(key);
      if (!dof) continue;  // reported as an unknown key by finish()
      m.has(key);
      if (mode.dofs.contains(*dof)) {
        issues.error(m.at(key), render(dkv.second),
                     std::string("DOF ") + to_string(*dof) + " given twice (aliases name the same DOF)");
        ok = false;
        continue;
      }
      Map g(dkv.second, m.at(key), issues);
      if (!g.ok()) {
        ok = false;
        continue;
      }
      PidGains gains;
      ok = read_fields(g, gains) && ok;
      g.finish();
      mode.dofs.insert(*dof);
      mode.gains[static_cast<std::size_t>(index(*dof))] = gains;
      limit_paths[*dof] = g.at("integral_limit");
    }
    m.finish();
    if (mode.dofs.empty() && ok) {
      issues.error(m.path(), render(kv.second), "a control mode needs at least one DOF");
      ok = false;
    }
    if (ok) {
      warn_integral_limits(v, mode, limit_paths, issues);
      v.control_modes.push_back(std::move(mode));
    }
  }
}

Vehicle parse_vehicle(const YAML::Node& root, Issues& issues) {
  Vehicle v;
  Map top(root, "", issues);
  if (!top.ok()) throw ConfigError(issues.errors);
  if (auto name = top.string("name", true, "the vehicle's name")) {
    v.name = *name;
    if (!valid_name(*name)) issues.error("name", *name, "letters, digits, _ and - only");
  }
  v.description = top.string("description", false, "free text").value_or("");
  const FrameMap frames = read_frames(top, issues);
  read_body(top, v, issues);
  read_hydrodynamics(top, v, issues);
  read_thrusters(top, v, frames, issues);
  read_sensors(top, v, frames, issues);
  read_control_modes(top, v, issues);
  top.finish();
  if (v.num_allocation_columns() > kMaxAllocationColumns) {
    issues.error("thrusters", std::to_string(v.num_allocation_columns()) + " allocation columns",
                 "at most " + std::to_string(kMaxAllocationColumns) +
                     " (one per fixed thruster, two per articulated one)");
  }
  if (!issues.errors.empty()) throw ConfigError(issues.errors);
  v.warnings = issues.warnings;
  return v;
}

}  // namespace

Vehicle load_vehicle_from_string(const std::string& yaml, const std::string& source) {
  const YAML::Node root = parse_document(yaml, source, "a vehicle");
  Issues issues;
  return parse_vehicle(root, issues);
}

Vehicle load_vehicle(const std::string& path) { return load_vehicle_from_string(read_config_file(path), path); }

}  // namespace mvp
