#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "mvp/config/config_file.hpp"
#include "mvp/config/links.hpp"
#include "strict_yaml.hpp"

namespace mvp {
namespace {

using namespace strict_yaml;

std::string thruster_names(const Vehicle& v) {
  std::string names;
  for (const auto& t : v.thrusters) names += (names.empty() ? "" : ", ") + t.name;
  return names;
}

int find_thruster(const Vehicle& v, const std::string& name) {
  for (std::size_t i = 0; i < v.thrusters.size(); ++i)
    if (v.thrusters[i].name == name) return static_cast<int>(i);
  return -1;
}

/// Reads a list under `key` of `top`, calling read_one(Map&, index) for each entry.
template <typename ReadOne>
void each(Map& top, const char* key, Issues& issues, ReadOne&& read_one) {
  if (!top.has(key)) return;
  const YAML::Node list = top.get(key);
  if (!list.IsSequence()) {
    issues.error(top.at(key), render(list), "expected a list");
    return;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    Map m(list[i], top.at(key) + "[" + std::to_string(i) + "]", issues);
    if (m.ok()) {
      read_one(m, i);
      m.finish();
    }
  }
}

void read_channel_common(Map& m, const Vehicle& v, std::string& thruster, int& index, int& channel,
                         double& direction, Issues& issues) {
  if (auto name = m.string("thruster", true, "the vehicle's thruster")) {
    thruster = *name;
    index = find_thruster(v, *name);
    if (index < 0)
      issues.error(m.at("thruster"), *name, "expected a thruster of " + v.name + " (" + thruster_names(v) + ")");
  }
  channel = m.integer("channel", true, 0, kMotorBoardChannels - 1, "board channel").value_or(channel);
  direction = m.number_or("direction", direction, "+1 or -1");
  if (direction != 1.0 && direction != -1.0)
    issues.error(m.at("direction"), format_number(direction), "expected +1 or -1");
}

void read_faults(Map& motor, SimulatedBoardFaults& f, Issues& issues) {
  if (!motor.has("faults")) return;
  Map all(motor.get("faults"), motor.at("faults"), issues);
  if (!all.ok()) return;
  auto window = [&](Map& m, double& from, double& to) {
    from = m.number("from_s", true, "start, s from the start").value_or(0.0);
    to = m.number("to_s", true, "end, s from the start").value_or(0.0);
    if (!(from >= 0.0)) issues.error(m.at("from_s"), format_number(from), "must be >= 0");
    else if (!(to > from)) issues.error(m.at("to_s"), format_number(to), "must be > from_s (" + format_number(from) + ")");
  };
  each(all, "link_loss", issues, [&](Map& m, std::size_t) {
    SimulatedBoardFaults::Window w;
    window(m, w.from_s, w.to_s);
    f.link_loss.push_back(w);
  });
  if (auto r = all.has("board_resets") ? all.numbers("board_resets", false, -1, "reset times, s") : std::nullopt) {
    for (double t : *r) {
      if (!(t >= 0.0)) issues.error(all.at("board_resets"), format_number(t), "expected times >= 0 s");
      f.board_resets.push_back(t);
    }
  }
  each(all, "stuck_channels", issues, [&](Map& m, std::size_t) {
    SimulatedBoardFaults::Stuck s;
    s.channel = m.integer("channel", true, 0, kMotorBoardChannels - 1, "board channel").value_or(0);
    s.from_s = m.number("from_s", true, "when the output freezes, s").value_or(0.0);
    if (!(s.from_s >= 0.0)) issues.error(m.at("from_s"), format_number(s.from_s), "must be >= 0");
    if (m.has("signal")) {
      s.signal = m.number("signal", true, "the signal the output sticks at, -1 ... 1").value_or(0.0);
      if (!(std::abs(s.signal) <= 1.0)) issues.error(m.at("signal"), format_number(s.signal), "must be in [-1, 1]");
    }
    f.stuck_channels.push_back(s);
  });
  each(all, "corrupt", issues, [&](Map& m, std::size_t) {
    SimulatedBoardFaults::Corrupt c;
    window(m, c.from_s, c.to_s);
    c.every_s = m.number_or("every_s", c.every_s, "period of the corrupt bytes, s");
    if (!(c.every_s >= 0.01 && std::isfinite(c.every_s)))
      issues.error(m.at("every_s"), format_number(c.every_s), "must be >= 0.01 s and finite");
    f.corrupt.push_back(c);
  });
  each(all, "depth_garbage", issues, [&](Map& m, std::size_t) {
    SimulatedBoardFaults::Window w;
    window(m, w.from_s, w.to_s);
    f.depth_garbage.push_back(w);
  });
  all.finish();
}

void read_barometer(Map& motor, BarometerConfig& b, Issues& issues) {
  if (!motor.has("barometer")) return;
  Map m(motor.get("barometer"), motor.at("barometer"), issues);
  if (!m.ok()) return;
  b.water_density_kg_m3 = m.number_or("water_density_kg_m3", b.water_density_kg_m3, "water density, kg/m^3 (0: the vehicle's)");
  if (!(b.water_density_kg_m3 == 0.0 || (b.water_density_kg_m3 >= 900.0 && b.water_density_kg_m3 <= 1100.0)))
    issues.error(m.at("water_density_kg_m3"), format_number(b.water_density_kg_m3), "expected 0 (the vehicle's) or 900 … 1100 kg/m^3");
  b.atmospheric_pressure_Pa = m.number_or("atmospheric_pressure_Pa", b.atmospheric_pressure_Pa, "surface pressure, Pa");
  if (!(b.atmospheric_pressure_Pa >= 80000.0 && b.atmospheric_pressure_Pa <= 110000.0))
    issues.error(m.at("atmospheric_pressure_Pa"), format_number(b.atmospheric_pressure_Pa), "expected 80000 … 110000 Pa");
  b.max_depth_m = m.number_or("max_depth_m", b.max_depth_m, "deepest plausible reading, m");
  if (!(b.max_depth_m >= 1.0 && b.max_depth_m <= 11000.0))
    issues.error(m.at("max_depth_m"), format_number(b.max_depth_m), "expected 1 … 11000 m");
  m.finish();
}

/// A sensor entry's link fields; the defaults are the entry's struct's. `m` stays open for the
/// sensor's own fields.
void read_sensor_link(Map& m, SensorLinkConfig& l, Issues& issues) {
  l.enabled = true;
  const std::string transport = m.string("transport", true, "serial, tcp or simulated").value_or("simulated");
  if (transport == "serial") {
    l.transport = LinkTransport::serial;
    l.device = m.string("device", true, "the serial device (e.g. /dev/ttyUSB0)").value_or("");
    l.baud = m.integer("baud", false, 1200, 921600, "baud rate").value_or(l.baud);
  } else if (transport == "tcp") {
    l.transport = LinkTransport::tcp;
    l.host = m.string("host", l.host.empty(), "host name or address").value_or(l.host);
    l.port = m.integer("port", l.port == 0, 1, 65535, "TCP port").value_or(l.port);
  } else if (transport == "simulated") {
    l.transport = LinkTransport::simulated;
  } else {
    issues.error(m.at("transport"), transport, "expected serial, tcp or simulated");
  }
  l.stale_after_s = m.number_or("stale_after_s", l.stale_after_s, "no reading for this long: stale, s");
  if (!(l.stale_after_s >= 0.01 && l.stale_after_s <= 600.0))
    issues.error(m.at("stale_after_s"), format_number(l.stale_after_s), "expected 0.01 … 600 s");
  l.reconnect_interval_s = m.number_or("reconnect_interval_s", l.reconnect_interval_s, "retry period of a failed device, s");
  if (!(l.reconnect_interval_s >= 0.05 && l.reconnect_interval_s <= 60.0))
    issues.error(m.at("reconnect_interval_s"), format_number(l.reconnect_interval_s), "expected 0.05 … 60 s");
}

void positive(Map& m, const char* key, double& value, double hi, const char* what, Issues& issues) {
  value = m.number_or(key, value, what);
  if (!(value > 0.0 && value <= hi))
    issues.error(m.at(key), format_number(value), "expected > 0 and <= " + format_number(hi));
}

void read_sensors(Map& top, SensorLinksConfig& c, Issues& issues) {
  if (!top.has("sensors")) return;
  Map all(top.get("sensors"), "sensors", issues);
  if (!all.ok()) return;
  if (all.has("dvl")) {
    Map m(all.get("dvl"), all.at("dvl"), issues);
    if (m.ok()) {
      DvlDriverConfig& d = c.dvl;  // defaults: the struct's (config/links.hpp)
      read_sensor_link(m, d.link, issues);
      positive(m, "max_speed_m_s", d.max_speed_m_s, 50.0, "fastest plausible velocity, m/s", issues);
      positive(m, "min_std_m_s", d.min_std_m_s, 1.0, "floor of the velocity's sigma, m/s", issues);
      m.finish();
    }
  }
  if (all.has("gnss")) {
    Map m(all.get("gnss"), all.at("gnss"), issues);
    if (m.ok()) {
      GnssDriverConfig& g = c.gnss;
      read_sensor_link(m, g.link, issues);
      positive(m, "uere_m", g.uere_m, 100.0, "user-equivalent range error, m", issues);
      positive(m, "vertical_factor", g.vertical_factor, 10.0, "vertical sigma per horizontal sigma", issues);
      positive(m, "max_hdop", g.max_hdop, 99.0, "largest usable HDOP", issues);
      g.min_quality = m.integer("min_quality", false, 1, 8, "lowest usable GGA fix quality").value_or(g.min_quality);
      m.finish();
    }
  }
  if (all.has("ahrs")) {
    Map m(all.get("ahrs"), all.at("ahrs"), issues);
    if (m.ok()) {
      AhrsDriverConfig& a = c.ahrs;
      read_sensor_link(m, a.link, issues);
      const std::string protocol = m.string("protocol", false, "vectornav").value_or("vectornav");
      if (protocol != "vectornav") issues.error(m.at("protocol"), protocol, "expected vectornav (VectorNav ASCII: VNYMR)");
      a.declination_deg = m.number_or("declination_deg", a.declination_deg, "magnetic declination, deg (east positive)");
      if (!(std::abs(a.declination_deg) <= 180.0))
        issues.error(m.at("declination_deg"), format_number(a.declination_deg), "expected -180 … 180 deg");
      a.attitude_rate_Hz = m.number_or("attitude_rate_Hz", a.attitude_rate_Hz, "attitude readings per second (0: the vehicle's ahrs rate)");
      if (!(a.attitude_rate_Hz >= 0.0 && a.attitude_rate_Hz <= 1000.0))
        issues.error(m.at("attitude_rate_Hz"), format_number(a.attitude_rate_Hz), "expected 0 … 1000 Hz");
      if (auto v = m.has("attitude_std_rad") ? m.numbers("attitude_std_rad", false, 3, "roll, pitch, yaw 1-sigma, rad") : std::nullopt) {
        for (int i = 0; i < 3; ++i) {
          if (!((*v)[static_cast<std::size_t>(i)] > 0.0 && (*v)[static_cast<std::size_t>(i)] <= 1.0))
            issues.error(m.at("attitude_std_rad"), format_number((*v)[static_cast<std::size_t>(i)]), "expected 0 < sigma <= 1 rad");
          a.attitude_std_rad[i] = (*v)[static_cast<std::size_t>(i)];
        }
      }
      positive(m, "max_rate_rad_s", a.max_rate_rad_s, 100.0, "fastest plausible angular rate, rad/s", issues);
      positive(m, "max_accel_m_s2", a.max_accel_m_s2, 2000.0, "largest plausible specific force, m/s^2", issues);
      m.finish();
    }
  }
  all.finish();
}

void read_motor(Map& top, const Vehicle& v, MotorLinkConfig& mc, Issues& issues) {
  Map m(top.get("motor_controller"), "motor_controller", issues);
  if (!m.ok()) return;
  const std::string transport = m.string("transport", true, "serial, tcp or simulated").value_or("simulated");
  if (transport == "serial") {
    mc.transport = LinkTransport::serial;
    mc.device = m.string("device", true, "the serial device (e.g. /dev/ttyACM0)").value_or("");
    mc.baud = m.integer("baud", false, 9600, 921600, "baud rate").value_or(mc.baud);
  } else if (transport == "tcp") {
    mc.transport = LinkTransport::tcp;
    mc.host = m.string("host", true, "host name or address").value_or("");
    mc.port = m.integer("port", true, 1, 65535, "TCP port").value_or(0);
  } else if (transport == "simulated") {
    mc.transport = LinkTransport::simulated;
  } else {
    issues.error(m.at("transport"), transport, "expected serial, tcp or simulated");
  }
  mc.link_timeout_s = m.number_or("link_timeout_s", mc.link_timeout_s, "no line for this long: link lost, s");
  if (!(mc.link_timeout_s >= 0.05 && mc.link_timeout_s <= 10.0))
    issues.error(m.at("link_timeout_s"), format_number(mc.link_timeout_s), "expected 0.05 … 10 s");
  mc.reconnect_interval_s = m.number_or("reconnect_interval_s", mc.reconnect_interval_s, "retry period of a lost link, s");
  if (!(mc.reconnect_interval_s >= 0.05 && mc.reconnect_interval_s <= 60.0))
    issues.error(m.at("reconnect_interval_s"), format_number(mc.reconnect_interval_s), "expected 0.05 … 60 s");
  mc.current_A_per_N15 = m.number_or("current_A_per_N15", mc.current_A_per_N15, "ESC current per thrust^1.5, A/N^1.5 (0: off)");
  mc.idle_current_A = m.number_or("idle_current_A", mc.idle_current_A, "ESC current at zero thrust, A");
  if (!(mc.current_A_per_N15 >= 0.0)) issues.error(m.at("current_A_per_N15"), format_number(mc.current_A_per_N15), "must be >= 0");
  if (!(mc.idle_current_A >= 0.0)) issues.error(m.at("idle_current_A"), format_number(mc.idle_current_A), "must be >= 0");
  mc.thrusters.clear();
  mc.servos.clear();
  each(m, "thrusters", issues, [&](Map& e, std::size_t) {
    ThrusterChannel c;  // its defaults are the struct's (config/links.hpp)
    read_channel_common(e, v, c.thruster, c.thruster_index, c.channel, c.direction, issues);
    c.neutral = e.number_or("neutral", c.neutral, "signal at zero thrust");
    if (!(std::abs(c.neutral) <= 0.2)) issues.error(e.at("neutral"), format_number(c.neutral), "expected -0.2 … 0.2");
    mc.thrusters.push_back(c);
  });
  each(m, "servos", issues, [&](Map& e, std::size_t) {
    ServoChannel c;
    read_channel_common(e, v, c.thruster, c.thruster_index, c.channel, c.direction, issues);
    c.neutral = e.number_or("neutral", c.neutral, "signal at servo angle 0");
    c.range_rad = e.number_or("range_rad", c.range_rad, "angle at neutral ± 0.5, rad");
    if (!(c.neutral >= 0.2 && c.neutral <= 0.8)) issues.error(e.at("neutral"), format_number(c.neutral), "expected 0.2 … 0.8");
    if (!(c.range_rad > 0.0 && c.range_rad <= 2 * kPi)) issues.error(e.at("range_rad"), format_number(c.range_rad), "expected 0 < range_rad <= 2 pi");
    if (c.thruster_index >= 0 && v.thrusters[static_cast<std::size_t>(c.thruster_index)].kind != ThrusterKind::articulated)
      issues.error(e.at("thruster"), c.thruster, "expected an articulated thruster (only those have servos)");
    mc.servos.push_back(c);
  });
  read_barometer(m, mc.barometer, issues);
  read_faults(m, mc.faults, issues);
  if (mc.transport != LinkTransport::simulated &&
      (!mc.faults.link_loss.empty() || !mc.faults.board_resets.empty() || !mc.faults.stuck_channels.empty() ||
       !mc.faults.corrupt.empty() || !mc.faults.depth_garbage.empty()))
    issues.error(m.at("faults"), transport, "faults are injected by the simulated board only (transport: simulated)");
  m.finish();
}

/// Every thruster once, every articulated thruster's servo once, no channel twice.
void check_map(const Vehicle& v, const MotorLinkConfig& mc, const std::string& path, Issues& issues) {
  std::set<int> used;
  std::vector<int> thr(v.thrusters.size(), 0), servo(v.thrusters.size(), 0);
  auto channel = [&](int ch, const std::string& where) {
    if (!used.insert(ch).second) issues.error(where, std::to_string(ch), "channel already used");
  };
  for (std::size_t i = 0; i < mc.thrusters.size(); ++i) {
    channel(mc.thrusters[i].channel, path + ".thrusters[" + std::to_string(i) + "].channel");
    if (mc.thrusters[i].thruster_index >= 0) ++thr[static_cast<std::size_t>(mc.thrusters[i].thruster_index)];
  }
  for (std::size_t i = 0; i < mc.servos.size(); ++i) {
    channel(mc.servos[i].channel, path + ".servos[" + std::to_string(i) + "].channel");
    if (mc.servos[i].thruster_index >= 0) ++servo[static_cast<std::size_t>(mc.servos[i].thruster_index)];
  }
  for (std::size_t j = 0; j < v.thrusters.size(); ++j) {
    if (thr[j] != 1)
      issues.error(path + ".thrusters", v.thrusters[j].name + " mapped " + std::to_string(thr[j]) + " times",
                   "expected every thruster of the vehicle on exactly one channel");
    const bool articulated = v.thrusters[j].kind == ThrusterKind::articulated;
    if (articulated && servo[j] != 1)
      issues.error(path + ".servos", v.thrusters[j].name + " mapped " + std::to_string(servo[j]) + " times",
                   "expected every articulated thruster's servo on exactly one channel");
  }
}

void read_operator(Map& top, OperatorChannelConfig& o, Issues& issues) {
  if (!top.has("operator")) return;
  Map m(top.get("operator"), "operator", issues);
  if (!m.ok()) return;
  o.socket = m.string("socket", false, "a Unix socket path").value_or(o.socket);
  o.tcp_port = m.integer("tcp_port", false, 1, 65535, "TCP port on 127.0.0.1").value_or(o.tcp_port);
  if (!o.socket.empty() && o.tcp_port > 0)
    issues.error(m.at("tcp_port"), std::to_string(o.tcp_port), "expected either socket or tcp_port, not both");
  if (!o.socket.empty() && o.socket.size() > 100)
    issues.error(m.at("socket"), o.socket, "expected a path of at most 100 bytes (a Unix socket's limit)");
  o.token_file = m.string("token_file", o.enabled(), "the operator token's file (mode 0600)").value_or(o.token_file);
  o.max_message_bytes = m.integer("max_message_bytes", false, 64, 65536, "bytes in one message").value_or(o.max_message_bytes);
  o.max_clients = m.integer("max_clients", false, 1, 64, "clients at once").value_or(o.max_clients);
  o.rate_per_s = m.number_or("rate_per_s", o.rate_per_s, "messages per second per client");
  if (!(o.rate_per_s >= 0.1 && o.rate_per_s <= 1000.0))
    issues.error(m.at("rate_per_s"), format_number(o.rate_per_s), "expected 0.1 … 1000 messages/s");
  o.burst = m.integer("burst", false, 1, 1000, "messages in a burst").value_or(o.burst);
  o.max_errors = m.integer("max_errors", false, 1, 100, "bad messages before a client is dropped").value_or(o.max_errors);
  o.teleop_max_s = m.number_or("teleop_max_s", o.teleop_max_s, "longest teleop hold, s");
  if (!(o.teleop_max_s > 0.0 && o.teleop_max_s <= 10.0))
    issues.error(m.at("teleop_max_s"), format_number(o.teleop_max_s), "expected 0 < teleop_max_s <= 10 s");
  o.start_state = m.string("start_state", false, "the helm state `start` asks for").value_or(o.start_state);
  o.stop_state = m.string("stop_state", false, "the helm state `stop` asks for").value_or(o.stop_state);
  m.finish();
}

void read_power(Map& top, PowerConfig& p, Issues& issues) {
  if (!top.has("power")) return;
  Map m(top.get("power"), "power", issues);
  if (!m.ok()) return;
  p.backend = m.string("backend", true, "gpio, simulated or none").value_or(p.backend);
  if (p.backend != "gpio" && p.backend != "simulated" && p.backend != "none")
    issues.error(m.at("backend"), p.backend, "expected gpio, simulated or none");
  p.chip = m.string("chip", false, "the GPIO character device").value_or(p.chip);
  std::set<std::string> names;
  std::set<int> lines;
  each(m, "ports", issues, [&](Map& e, std::size_t) {
    PowerPortConfig port;
    port.name = e.string("name", true, "the port's name").value_or("");
    port.line = e.integer("line", true, 0, 511, "the GPIO line's offset").value_or(0);
    port.active_low = e.boolean("active_low", false, "true: on when the line is low").value_or(port.active_low);
    port.initial_on = e.boolean("initial_on", false, "the port's state at start").value_or(port.initial_on);
    if (port.name.empty() || port.name.size() > 40)
      issues.error(e.at("name"), port.name, "expected a name of 1 … 40 bytes");
    else if (!names.insert(port.name).second)
      issues.error(e.at("name"), port.name, "port name already used");
    if (!lines.insert(port.line).second) issues.error(e.at("line"), std::to_string(port.line), "line already used");
    p.ports.push_back(port);
  });
  if (p.ports.size() > 32) issues.error(m.at("ports"), std::to_string(p.ports.size()) + " ports", "expected at most 32");
  m.finish();
}

}  // namespace

const char* to_string(LinkTransport transport) noexcept {
  switch (transport) {
    case LinkTransport::serial: return "serial";
    case LinkTransport::tcp: return "tcp";
    case LinkTransport::simulated: return "simulated";
  }
  return "?";
}

LinksConfig default_links(const Vehicle& vehicle) {
  LinksConfig c;
  c.source = "(default)";
  int ch = 0;
  for (std::size_t j = 0; j < vehicle.thrusters.size(); ++j) {
    ThrusterChannel t;
    t.thruster = vehicle.thrusters[j].name;
    t.thruster_index = static_cast<int>(j);
    t.channel = ch++;
    c.motor.thrusters.push_back(t);
  }
  for (std::size_t j = 0; j < vehicle.thrusters.size(); ++j) {
    if (vehicle.thrusters[j].kind != ThrusterKind::articulated) continue;
    ServoChannel s;
    s.thruster = vehicle.thrusters[j].name;
    s.thruster_index = static_cast<int>(j);
    s.channel = ch++;
    const Articulation& a = *vehicle.thrusters[j].articulation;
    s.range_rad = std::max(std::abs(a.angle_limits_rad.min), std::abs(a.angle_limits_rad.max));
    c.motor.servos.push_back(s);
  }
  if (ch > kMotorBoardChannels)
    throw ConfigError("motor_controller", std::to_string(ch) + " channels",
                      "the board has " + std::to_string(kMotorBoardChannels) + " channels");
  return c;
}

LinksConfig load_links_from_string(const std::string& yaml, const Vehicle& vehicle, const std::string& source) {
  const YAML::Node root = parse_document(yaml, source, "a links file");
  Issues issues;
  LinksConfig c = default_links(vehicle);
  c.source = source;
  Map top(root, "", issues);
  if (top.ok()) {
    if (top.has("motor_controller")) {
      const bool mapped = Map(top.get("motor_controller"), "motor_controller", issues).has("thrusters");
      MotorLinkConfig defaults = c.motor;
      read_motor(top, vehicle, c.motor, issues);
      if (!mapped) {  // no channel map given: the default one
        c.motor.thrusters = defaults.thrusters;
        c.motor.servos = defaults.servos;
      }
      check_map(vehicle, c.motor, "motor_controller", issues);
    }
    read_sensors(top, c.sensors, issues);
    for (const auto& [name, link] : {std::pair<const char*, const SensorLinkConfig*>{"dvl", &c.sensors.dvl.link},
                                     {"gnss", &c.sensors.gnss.link}, {"ahrs", &c.sensors.ahrs.link}})
      if (link->enabled && link->transport == LinkTransport::simulated && c.motor.transport != LinkTransport::simulated)
        issues.error(std::string("sensors.") + name + ".transport", "simulated",
                     "a simulated sensor needs motor_controller.transport: simulated (the simulator is behind the board)");
    c.control_rate_Hz = top.number_or("control_rate_Hz", c.control_rate_Hz, "control rate, Hz (0: the mission's)");
    if (!(c.control_rate_Hz == 0.0 || (c.control_rate_Hz >= 1.0 && c.control_rate_Hz <= 2000.0)))
      issues.error(top.at("control_rate_Hz"), format_number(c.control_rate_Hz), "expected 0 (the mission's) or 1 … 2000 Hz");
    c.clock = top.string("clock", false, "wall or lockstep").value_or(c.clock);
    if (c.clock != "wall" && c.clock != "lockstep")
      issues.error(top.at("clock"), c.clock, "expected wall or lockstep");
    else if (c.clock == "lockstep" && c.motor.transport != LinkTransport::simulated)
      issues.error(top.at("clock"), c.clock, "lockstep needs motor_controller.transport: simulated");
    else if (c.clock == "lockstep")
      for (const auto& [name, link] : {std::pair<const char*, const SensorLinkConfig*>{"dvl", &c.sensors.dvl.link},
                                       {"gnss", &c.sensors.gnss.link}, {"ahrs", &c.sensors.ahrs.link}})
        if (link->enabled && link->transport != LinkTransport::simulated)
          issues.error(std::string("sensors.") + name + ".transport", to_string(link->transport),
                       "clock: lockstep runs simulated sensors only");
    c.watchdog_cycles = top.integer("watchdog_cycles", false, 1, 1000, "cycles without a fresh command").value_or(c.watchdog_cycles);
    c.realtime_priority = top.integer("realtime_priority", false, 0, 99, "SCHED_FIFO priority (0: off)").value_or(c.realtime_priority);
    c.log_rotate_bytes = top.number_or("log_rotate_bytes", c.log_rotate_bytes, "log file size before rotation, bytes");
    if (!(c.log_rotate_bytes >= 4096.0 && c.log_rotate_bytes <= 1e12))
      issues.error(top.at("log_rotate_bytes"), format_number(c.log_rotate_bytes), "expected 4096 … 1e12 bytes");
    read_operator(top, c.operator_channel, issues);
    read_power(top, c.power, issues);
    top.finish();
  }
  if (!issues.errors.empty()) throw ConfigError(std::move(issues.errors));
  return c;
}

LinksConfig load_links(const std::string& path, const Vehicle& vehicle) {
  return load_links_from_string(read_config_file(path), vehicle, path);
}

}  // namespace mvp
