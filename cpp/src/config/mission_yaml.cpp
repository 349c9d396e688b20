#include "mvp/config/mission_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "strict_yaml.hpp"

namespace mvp {
namespace {

using namespace strict_yaml;

/// Priorities are small integers; the bound keeps every one exactly representable and comparable.
constexpr int kMaxPriority = 1000000;

/// A behavior parameter as the YAML gives it.
std::optional<ParamValue> param_value(const YAML::Node& n) {
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (n.Tag() != "!") {
      if (s == "true" || s == "True") return ParamValue::of_bool(true);
      if (s == "false" || s == "False") return ParamValue::of_bool(false);
      if (auto v = parse_number(n)) return ParamValue::of(*v);
    }
    return ParamValue::of(std::string(s));
  }
  if (!n.IsSequence() || n.size() == 0) return std::nullopt;
  if (n[0].IsSequence()) {
    std::vector<std::vector<double>> table;
    for (const auto& row : n) {
      if (!row.IsSequence()) return std::nullopt;
      std::vector<double> r;
      for (const auto& item : row) {
        auto v = parse_number(item);
        if (!v) return std::nullopt;
        r.push_back(*v);
      }
      table.push_back(std::move(r));
    }
    return ParamValue::of(std::move(table));
  }
  std::vector<double> numbers;
  std::vector<std::string> words;
  for (const auto& item : n) {
    if (!item.IsScalar()) return std::nullopt;
    if (auto v = parse_number(item)) {
      numbers.push_back(*v);
    } else {
      words.push_back(item.Scalar());
    }
  }
  if (words.empty()) return ParamValue::of(std::move(numbers));
  if (numbers.empty()) return ParamValue::of(std::move(words));
  return std::nullopt;
}

std::optional<Dof> dof_key(const std::string& key, const std::string& path, const YAML::Node& v,
                           Issues& issues) {
  auto d = parse_dof(key);
  if (!d) issues.error(path, render(v), "not a DOF name (x y z roll pitch yaw u v w p q r or an alias)");
  return d;
}

void read_waypoints(Map& top, Mission& m, Issues& issues) {
  if (!top.has("waypoints")) return;
  Map lists(top.get("waypoints"), "waypoints", issues);
  if (!lists.ok()) return;
  for (const auto& kv : top.get("waypoints")) {
    const std::string name = kv.first.Scalar();
    Map w(kv.second, lists.at(name), issues);
    lists.get(name);
    if (!w.ok()) continue;
    WaypointList list;
    list.name = name;
    const std::string frame = w.string("frame", false, "ned or geodetic").value_or("ned");
    if (frame == "geodetic") {
      list.frame = WaypointFrame::geodetic;
    } else if (frame != "ned") {
      issues.error(w.at("frame"), frame, "expected ned (x, y, z in m) or geodetic (lat_deg, lon_deg, depth_m)");
    }
    const std::string what = list.frame == WaypointFrame::ned ? "rows [x, y, z] NED in m"
                                                              : "rows [lat_deg, lon_deg, depth_m]";
    if (!w.missing("points", true, what)) {
      const YAML::Node pts = w.get("points");
      if (!pts.IsSequence() || pts.size() == 0) {
        issues.error(w.at("points"), render(pts), "expected a non-empty list of " + what);
      } else {
        for (std::size_t i = 0; i < pts.size(); ++i) {
          if (auto row = w.numbers_of(pts[i], indexed(w.at("points"), i), 3, what)) {
            list.given.emplace_back((*row)[0], (*row)[1], (*row)[2]);
          }
        }
      }
    }
    w.finish();
    m.waypoints.push_back(std::move(list));
  }
}

void read_behaviors(Map& top, Mission& m, Issues& issues) {
  if (top.missing("behaviors", true, "behavior instances: name: {type: ..., parameters...}")) return;
  Map all(top.get("behaviors"), "behaviors", issues);
  if (!all.ok()) return;
  for (const auto& kv : top.get("behaviors")) {
    const std::string name = kv.first.Scalar();
    all.get(name);
    const std::string path = all.at(name);
    if (!valid_name(name)) issues.error(path, name, "a behavior name is letters, digits, _ and -");
    if (!kv.second.IsMap()) {
      issues.error(path, render(kv.second), "expected a mapping: {type: ..., parameters...}");
      continue;
    }
    BehaviorSpec spec{name, "", BehaviorParams(path)};
    for (const auto& p : kv.second) {
      const std::string key = p.first.Scalar();
      if (key == "type") {
        spec.type = p.second.IsScalar() ? p.second.Scalar() : "";
        if (spec.type.empty()) issues.error(path + ".type", render(p.second), "expected a behavior type name");
        continue;
      }
      auto v = param_value(p.second);
      if (!v) {
        issues.error(path + "." + key, render(p.second),
                     "expected a number, true/false, text, a list of numbers or names, or a table");
        continue;
      }
      // A path's waypoints may name a list of the mission (kept as the name; build_behaviors,
      // guidance/mission_helm.hpp, gives the behavior its local NED points).
      if (key == "waypoints" && v->kind == ParamValue::Kind::text && !m.find_waypoints(v->text)) {
        std::string names;
        for (const auto& w : m.waypoints) names += (names.empty() ? "" : ", ") + w.name;
        issues.error(path + ".waypoints", v->text, "unknown waypoint list (defined: " + (names.empty() ? "none" : names) + ")");
        continue;
      }
      spec.params.set(key, std::move(*v));
    }
    const YAML::Node& body = kv.second;  // const: a lookup must not add the key
    if (spec.type.empty() && !body["type"]) issues.error(path + ".type", "(missing)", "required: the behavior type");
    m.behaviors.push_back(std::move(spec));
  }
}

void read_states(Map& top, Mission& m, Issues& issues) {
  if (top.missing("states", true, "the helm's states: name: {mode: ..., behaviors: ...}")) return;
  Map all(top.get("states"), "states", issues);
  if (!all.ok()) return;
  for (const auto& kv : top.get("states")) {
    const std::string name = kv.first.Scalar();
    all.get(name);
    Map s(kv.second, all.at(name), issues);
    if (!s.ok()) continue;
    HelmStateConfig st;
    st.name = name;
    st.mode = s.string("mode", true, "a control mode of the vehicle").value_or("");
    if (s.has("transitions")) {
      const YAML::Node t = s.get("transitions");
      if (!t.IsSequence()) {
        issues.error(s.at("transitions"), render(t), "expected a list of state names");
      } else {
        for (const auto& item : t) st.transitions.push_back(item.Scalar());
      }
    }
    st.max_duration_s = s.number_or("max_duration_s", kInf, "longest time in the state, s");
    st.timeout_state = s.string("timeout_state", false, "state entered after max_duration_s").value_or("");
    if (s.has("hold")) {
      Map h(s.get("hold"), s.at("hold"), issues);
      if (h.ok()) {
        for (const auto& d : s.get("hold")) {
          const std::string key = d.first.Scalar();
          const auto v = h.number(key, true, "hold value, SI units / rad");
          const auto dof = dof_key(key, h.at(key), d.second, issues);
          if (v && dof) st.hold.emplace_back(*dof, *v);
        }
      }
    }
    if (!s.missing("behaviors", false, "")) {
      Map b(s.get("behaviors"), s.at("behaviors"), issues);
      if (b.ok()) {
        for (const auto& a : s.get("behaviors")) {
          const std::string bname = a.first.Scalar();
          b.get(bname);
          HelmAttachment att;
          att.behavior = bname;
          if (a.second.IsScalar()) {  // `name: priority`
            auto v = parse_number(a.second);
            if (!v) {
              issues.error(b.at(bname), render(a.second), "expected an integer priority or {priority, on_done, on_failed}");
            } else {
              att.priority = Map::integer_in(*v, b.at(bname), -kMaxPriority, kMaxPriority,
                                             "priority, higher wins", issues).value_or(0);
            }
          } else {
            Map am(a.second, b.at(bname), issues);
            if (!am.ok()) continue;
            att.priority = am.integer("priority", true, -kMaxPriority, kMaxPriority,
                                      "priority, higher wins").value_or(0);
            att.on_done = am.string("on_done", false, "state entered when the behavior is done").value_or("");
            att.on_failed = am.string("on_failed", false, "state entered when the behavior fails").value_or("");
            am.finish();
          }
          st.behaviors.push_back(att);
        }
      }
    }
    s.finish();
    m.helm.states.push_back(std::move(st));
  }
}

/// A fault's window: from_s (default 0) ≤ t < to_s (default inf), from_s ≥ 0, to_s > from_s.
void read_window(Map& f, double& from_s, double& to_s, Issues& issues) {
  from_s = f.number_or("from_s", 0.0, "start of the fault, s from the start");
  to_s = f.number_or("to_s", kInf, "end of the fault, s from the start (inf: never)");
  if (!(from_s >= 0.0 && std::isfinite(from_s))) {
    issues.error(f.at("from_s"), format_number(from_s), "must be >= 0 and finite: start of the fault, s");
  } else if (!(to_s > from_s)) {
    issues.error(f.at("to_s"), format_number(to_s), "must be > from_s (" + format_number(from_s) + "): end of the fault, s");
  }
}

void read_faults(Map& sim, MissionFaults& faults, Issues& issues) {
  if (!sim.has("faults")) return;
  Map all(sim.get("faults"), sim.at("faults"), issues);
  if (!all.ok()) return;
  auto each = [&](const char* key, auto&& read_one) {
    if (!all.has(key)) return;
    const YAML::Node list = all.get(key);
    if (!list.IsSequence()) {
      issues.error(all.at(key), render(list), "expected a list of faults");
      return;
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      Map f(list[i], all.at(key) + "[" + std::to_string(i) + "]", issues);
      if (f.ok()) read_one(f);
    }
  };
  each("thrusters", [&](Map& f) {
    ThrusterFault t;
    t.thruster = f.string("thruster", true, "a thruster of the vehicle, by name").value_or("");
    read_window(f, t.from_s, t.to_s, issues);
    f.finish();
    faults.thrusters.push_back(t);
  });
  each("sensors", [&](Map& f) {
    SensorFault s;
    const std::string type = f.string("sensor", true, std::string("a sensor type: ") + kSensorTypeNames).value_or("");
    const auto parsed = sensor_type_from_string(type);
    const bool known = parsed.has_value();
    if (known) s.sensor = *parsed;
    else if (!type.empty())
      issues.error(f.at("sensor"), type, std::string("expected a sensor type: ") + kSensorTypeNames);
    read_window(f, s.from_s, s.to_s, issues);
    if (f.has("offset")) {
      s.kind = SensorFaultKind::offset;
      if (known && s.sensor == SensorType::depth) {
        if (auto v = f.number("offset", true, "depth offset, m")) s.offset.x() = *v;
      } else if (known && sensor_fault_offset_allowed(s.sensor)) {
        const char* what = s.sensor == SensorType::dvl    ? "DVL velocity offset in its frame, m/s"
                           : s.sensor == SensorType::ahrs ? "AHRS roll, pitch, yaw offset, rad"
                                                          : "USBL position offset, NED m";
        if (auto v = f.numbers("offset", true, 3, what)) s.offset = Vector3((*v)[0], (*v)[1], (*v)[2]);
      } else if (known) {
        f.get("offset");
        issues.error(f.at("offset"), type, "an offset applies to depth, dvl, ahrs or usbl; use an outage (no offset) for " + type);
      }
    }
    f.finish();
    faults.sensors.push_back(s);
  });
  each("motor_link", [&](Map& f) {
    MotorLinkFault l;
    read_window(f, l.from_s, l.to_s, issues);
    f.finish();
    faults.motor_link.push_back(l);
  });
  all.finish();
}

/// `mount_errors: {dvl: {rpy_deg, scale, time_offset_s}, gps: {lever_arm_m}, depth: {offset_m},
/// magnetometer: {rpy_deg, hard_iron_T, soft_iron: [xx, yy, zz, xy, xz, yz]}}`.
void read_mount_errors(Map& sim, MountErrors& e, Issues& issues) {
  if (!sim.has("mount_errors")) return;
  Map all(sim.get("mount_errors"), sim.at("mount_errors"), issues);
  if (!all.ok()) return;
  auto finite = [&](Map& m, const char* key, double v, const char* what) {
    if (!std::isfinite(v)) issues.error(m.at(key), format_number(v), std::string("must be finite: ") + what);
  };
  if (all.has("dvl")) {
    Map d(all.get("dvl"), all.at("dvl"), issues);
    if (d.ok()) {
      if (auto v = d.numbers("rpy_deg", false, 3, "roll, pitch, yaw of the true mount after the file's, degrees")) {
        for (int i = 0; i < 3; ++i) e.dvl_rpy_rad[i] = (*v)[static_cast<std::size_t>(i)] * kPi / 180.0;
        if (!e.dvl_rpy_rad.allFinite()) issues.error(d.at("rpy_deg"), "non-finite", "expected 3 finite angles, degrees");
      }
      if (auto v = d.number("scale", false, "scale-factor error added to the DVL's (0.01 = +1 %)")) {
        e.dvl_scale = *v;
        if (!(*v > -0.5 && *v < 0.5)) issues.error(d.at("scale"), format_number(*v), "must be in (-0.5, 0.5): scale-factor error");
      }
      if (auto v = d.number("time_offset_s", false, "stamp minus true time of each velocity, s")) {
        e.dvl_time_offset_s = *v;
        if (!(std::fabs(*v) <= 5.0)) issues.error(d.at("time_offset_s"), format_number(*v), "must be in [-5, 5]: DVL time offset, s");
      }
      d.finish();
    }
  }
  if (all.has("gps")) {
    Map g(all.get("gps"), all.at("gps"), issues);
    if (g.ok()) {
      if (auto v = g.numbers("lever_arm_m", false, 3, "true antenna minus the file's, body frame, m")) {
        e.gps_lever_arm_m = Vector3((*v)[0], (*v)[1], (*v)[2]);
        if (!e.gps_lever_arm_m.allFinite()) issues.error(g.at("lever_arm_m"), "non-finite", "expected 3 finite numbers, m");
      }
      g.finish();
    }
  }
  if (all.has("magnetometer")) {
    Map g(all.get("magnetometer"), all.at("magnetometer"), issues);
    if (g.ok()) {
      if (auto v = g.numbers("rpy_deg", false, 3, "roll, pitch, yaw of the true mount after the file's, degrees")) {
        for (int i = 0; i < 3; ++i) e.mag_rpy_rad[i] = (*v)[static_cast<std::size_t>(i)] * kPi / 180.0;
        if (!e.mag_rpy_rad.allFinite()) issues.error(g.at("rpy_deg"), "non-finite", "expected 3 finite angles, degrees");
      }
      if (auto v = g.numbers("hard_iron_T", false, 3, "hard iron added to the unit's, sensor frame, T")) {
        e.mag_hard_iron_T = Vector3((*v)[0], (*v)[1], (*v)[2]);
        if (!e.mag_hard_iron_T.allFinite()) issues.error(g.at("hard_iron_T"), "non-finite", "expected 3 finite numbers, T");
      }
      if (auto v = g.numbers("soft_iron", false, 6, "symmetric soft-iron deviation added to the unit's: xx, yy, zz, xy, xz, yz")) {
        const auto& a = *v;
        e.mag_soft_iron << a[0], a[3], a[4], a[3], a[1], a[5], a[4], a[5], a[2];
        if (!e.mag_soft_iron.allFinite() || !(e.mag_soft_iron.cwiseAbs().maxCoeff() < 0.5))
          issues.error(g.at("soft_iron"), "(out of range)", "expected 6 finite entries each in (-0.5, 0.5)");
      }
      g.finish();
    }
  }
  if (all.has("depth")) {
    Map d(all.get("depth"), all.at("depth"), issues);
    if (d.ok()) {
      if (auto v = d.number("offset_m", false, "zero offset of the pressure sensor's depth, m")) {
        e.depth_offset_m = *v;
        finite(d, "offset_m", *v, "depth zero offset, m");
      }
      d.finish();
    }
  }
  all.finish();
}

void read_health(Map& top, Mission& m, Issues& issues) {
  if (!top.has("health")) return;
  Map h(top.get("health"), "health", issues);
  if (!h.ok()) return;
  HealthConfig& c = m.helm.health;
  c.fail_state = h.string("fail_state", true, "the state a tripped check moves the helm to").value_or("");
  auto positive = [&](const char* key, double& field, double scale, const char* what) {
    if (auto v = h.number(key, false, what)) {
      if (*v > 0.0 && !std::isnan(*v)) field = *v * scale;
      else issues.error(h.at(key), format_number(*v), std::string("must be > 0: ") + what);
    }
  };
  positive("max_roll_pitch_deg", c.max_roll_pitch_rad, kPi / 180.0, "attitude envelope, |roll| or |pitch|, degrees");
  positive("attitude_for_s", c.attitude_for_s, 1.0, "time beyond the attitude envelope before tripping, s");
  positive("max_depth_m", c.max_depth_m, 1.0, "depth envelope, m");
  positive("stall_s", c.stall_s, 1.0, "progress stall time, s");
  positive("stall_distance_m", c.stall_distance_m, 1.0, "distance that counts as progress, m");
  positive("max_position_std_m", c.max_position_std_m, 1.0, "navigation horizontal position 1-sigma bound, m");
  positive("max_cross_track_m", c.max_cross_track_m, 1.0, "cross-track corridor half-width on a leg's line, m");
  positive("cross_track_for_s", c.cross_track_for_s, 1.0, "time beyond the corridor before tripping, s");
  if (auto v = h.number("cross_track_sigma", false, "corridor margin, in navigation position 1-sigma")) {
    if (*v >= 0.0 && std::isfinite(*v)) c.cross_track_sigma = *v;
    else issues.error(h.at("cross_track_sigma"), format_number(*v), "must be >= 0 and finite: corridor margin, in navigation position 1-sigma");
  }
  c.thruster_failure = h.boolean("thruster_failure", false, "a detected thruster failure trips the watchdog").value_or(true);
  if (!c.fail_state.empty() && !m.helm.states.empty() &&
      std::none_of(m.helm.states.begin(), m.helm.states.end(),
                   [&](const HelmStateConfig& st) { return st.name == c.fail_state; })) {
    std::string names;
    for (const auto& st : m.helm.states) names += (names.empty() ? "" : ", ") + st.name;
    issues.error(h.at("fail_state"), c.fail_state, "expected a state of the mission (" + names + ")");
  }
  h.finish();
}

void read_simulation(Map& top, Mission& m, Issues& issues) {
  if (!top.has("simulation")) return;
  Map s(top.get("simulation"), "simulation", issues);
  if (!s.ok()) return;
  MissionSimulation& sim = m.simulation;
  auto positive = [&](const char* key, double& field, const char* what) {
    if (auto v = s.number(key, false, what)) {
      if (*v > 0 && std::isfinite(*v)) field = *v;
      else issues.error(s.at(key), format_number(*v), std::string("must be > 0: ") + what);
    }
  };
  positive("duration_s", sim.duration_s, "simulated time, s");
  positive("control_rate_Hz", sim.control_rate_Hz, "control rate, Hz");
  positive("physics_rate_Hz", sim.physics_rate_Hz, "physics rate, Hz");
  positive("thruster_time_constant_s", sim.thruster_time_constant_s, "thruster lag, s");
  sim.seabed_depth_m = s.number_or("seabed_depth_m", kInf, "flat seabed depth, m");
  if (auto c = s.numbers("current_ned_m_s", false, 3, "north, east, down current, m/s")) {
    sim.current_ned_m_s = Vector3((*c)[0], (*c)[1], (*c)[2]);
  }
  sim.slew_limits = s.boolean("slew_limits", false, "keep the thrusters' slew limits").value_or(true);
  sim.end_state = s.string("end_state", false, "stop once in this state for end_after_s").value_or("");
  if (auto v = s.number("end_after_s", false, "time in end_state before stopping, s")) {
    if (*v >= 0.0 && std::isfinite(*v)) sim.end_after_s = *v;
    else issues.error(s.at("end_after_s"), format_number(*v), "must be >= 0 and finite: time in end_state before stopping, s");
  }
  if (!sim.end_state.empty() && !m.helm.states.empty() &&
      std::none_of(m.helm.states.begin(), m.helm.states.end(),
                   [&](const HelmStateConfig& st) { return st.name == sim.end_state; })) {
    std::string names;
    for (const auto& st : m.helm.states) names += (names.empty() ? "" : ", ") + st.name;
    issues.error(s.at("end_state"), sim.end_state, "expected a state of the mission (" + names + ")");
  }
  if (s.has("initial_state")) {
    Map init(s.get("initial_state"), s.at("initial_state"), issues);
    if (init.ok()) {
      for (const auto& d : s.get("initial_state")) {
        const std::string key = d.first.Scalar();
        const auto v = init.number(key, true, "initial value, SI units / rad");
        const auto dof = dof_key(key, init.at(key), d.second, issues);
        if (v && dof) sim.initial_state[index(*dof)] = *v;
      }
    }
  }
  read_faults(s, sim.faults, issues);
  read_mount_errors(s, sim.mount_errors, issues);
  s.finish();
}

Mission parse_mission(const YAML::Node& root, const std::string& source, const std::string& base_dir) {
  Issues issues;
  Mission m;
  m.source = source;
  Map top(root, "", issues);
  if (top.ok()) {
    m.name = top.string("name", true, "the mission's name").value_or("");
    if (auto v = top.string("vehicle", true, "the vehicle file, relative to the mission file")) {
      std::filesystem::path p(*v);
      if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
      m.vehicle_path = p.lexically_normal().string();
    }
    if (top.has("datum")) {
      Map d(top.get("datum"), "datum", issues);
      if (d.ok()) {
        MissionDatum datum;
        auto lat = d.number("lat_deg", true, "WGS84 latitude, degrees");
        auto lon = d.number("lon_deg", true, "WGS84 longitude, degrees");
        datum.h_m = d.number_or("h_m", 0.0, "sea surface height above the ellipsoid, m");
        if (lat) datum.lat_deg = *lat;
        if (lon) datum.lon_deg = *lon;
        d.finish();
        if (lat && lon) m.datum = datum;
      }
    }
    read_waypoints(top, m, issues);
    read_behaviors(top, m, issues);
    read_states(top, m, issues);
    m.helm.initial = top.string("initial", true, "the initial state").value_or("");
    read_simulation(top, m, issues);
    read_health(top, m, issues);
    top.finish();
  }
  if (!issues.errors.empty()) throw ConfigError(std::move(issues.errors));
  return m;
}

}  // namespace

Mission load_mission_from_string(const std::string& yaml, const std::string& source,
                                 const std::string& base_dir) {
  return parse_mission(parse_document(yaml, source, "a mission"), source, base_dir);
}

Mission load_mission(const std::string& path) {
  const std::string text = read_config_file(path);
  const std::string dir = std::filesystem::absolute(std::filesystem::path(path)).parent_path().string();
  return load_mission_from_string(text, path, dir);
}

}  // namespace mvp
