// Writing a vehicle file: vehicle_to_yaml emits every field load_vehicle reads (defaults left out
// where the reader has them), so that load(write(v)) == v; save_vehicle and validated (the
// round trip through the reader) on top. Reading and validation: vehicle_yaml.cpp.
#include "mvp/config/vehicle_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <type_traits>

#include "mvp/core/error.hpp"

namespace mvp {
namespace {

// --- saving ---------------------------------------------------------------------------------------

struct Num {
  double v;
};
YAML::Emitter& operator<<(YAML::Emitter& out, Num n) {
  if (std::isinf(n.v)) return out << (n.v > 0 ? ".inf" : "-.inf");
  return out << format_number(n.v);
}

template <typename Seq>
void emit_list(YAML::Emitter& out, const Seq& values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double x : values) out << Num{x};
  out << YAML::EndSeq;
}

void emit_vec(YAML::Emitter& out, const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::vector<double> values(v.data(), v.data() + v.size());
  emit_list(out, values);
}

template <typename M>
void emit_matrix(YAML::Emitter& out, const M& m) {
  if (m.isDiagonal(0.0)) {
    emit_vec(out, m.diagonal());
    return;
  }
  out << YAML::BeginSeq;
  for (int r = 0; r < m.rows(); ++r) {
    Eigen::VectorXd row = m.row(r).transpose();
    emit_vec(out, row);
  }
  out << YAML::EndSeq;
}

// The fields of s (core/fields.hpp) whose tags have a bit of `tags`, as a flow mapping in the
// list's order; with only_changed, only those that differ from the default (what the reader
// leaves out), so that a default stays out of the file.
template <class S>
void emit_fields(YAML::Emitter& out, const S& s, std::uint32_t tags, bool only_changed) {
  const S defaults{};
  out << YAML::Flow << YAML::BeginMap;
  for_each_field<S>([&](const auto& f) {
    if (!(f.tags & tags) || (only_changed && s.*f.member == defaults.*f.member)) return;
    out << YAML::Key << f.name << YAML::Value;
    using T = typename std::decay_t<decltype(f)>::Type;
    if constexpr (std::is_same_v<T, double>) {
      out << Num{s.*f.member};
    } else if constexpr (std::is_same_v<T, Vector3>) {
      emit_vec(out, s.*f.member);
    } else {
      out << s.*f.member;
    }
  });
  out << YAML::EndMap;
}

void emit_pose(YAML::Emitter& out, const Pose& p) {
  out << YAML::BeginMap;
  out << YAML::Key << "position_m" << YAML::Value;
  emit_vec(out, p.position_m);
  out << YAML::Key << "quaternion_wxyz" << YAML::Value;
  emit_list(out, std::vector<double>{p.orientation.w(), p.orientation.x(), p.orientation.y(),
                                     p.orientation.z()});
  const Vector3 rpy = p.rpy();
  out << YAML::Comment("rpy_rad: [" + format_number(rpy.x()) + ", " + format_number(rpy.y()) +
                       ", " + format_number(rpy.z()) + "]");
  out << YAML::EndMap;
}

void emit_limits(YAML::Emitter& out, const Limits& l) {
  out << YAML::Flow << YAML::BeginMap << YAML::Key << "min" << YAML::Value << Num{l.min}
      << YAML::Key << "max" << YAML::Value << Num{l.max} << YAML::EndMap;
}

void emit_shape(YAML::Emitter& out, const ThrustCurveShape& s, bool with_voltage) {
  if (!s.coefficients.empty()) {
    out << YAML::Key << "coefficients" << YAML::Value;
    emit_list(out, s.coefficients);
  } else {
    for (const bool fwd : {true, false}) {
      const auto& poly = fwd ? s.forward : s.reverse;
      const auto& pieces = fwd ? s.forward_pieces : s.reverse_pieces;
      if (!pieces.empty()) {
        out << YAML::Key << (fwd ? "forward" : "reverse") << YAML::Value << YAML::BeginMap;
        out << YAML::Key << "knots" << YAML::Value;
        emit_list(out, pieces.knots);
        out << YAML::Key << "bernstein" << YAML::Value << YAML::BeginSeq;
        for (const auto& b : pieces.bernstein) emit_list(out, b);
        out << YAML::EndSeq << YAML::EndMap;
      } else if (!poly.empty()) {
        out << YAML::Key << (fwd ? "forward" : "reverse") << YAML::Value;
        emit_list(out, poly);
      }
    }
  }
  out << YAML::Key << "dead_band" << YAML::Value;
  emit_list(out, std::vector<double>{s.dead_band_min, s.dead_band_max});
  if (with_voltage || !std::isnan(s.voltage_V)) {
    out << YAML::Key << "voltage_V" << YAML::Value << Num{s.voltage_V};
  }
  if (!s.current.empty()) {
    out << YAML::Key << "current" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "command" << YAML::Value;
    emit_list(out, s.current.command);
    out << YAML::Key << "current_A" << YAML::Value;
    emit_list(out, s.current.current_A);
    out << YAML::EndMap;
  }
}

void emit_curve(YAML::Emitter& out, const ThrustCurveSpec& c) {
  out << YAML::BeginMap;
  out << YAML::Key << "command_range" << YAML::Value;
  emit_list(out, std::vector<double>{c.command_min, c.command_max});
  if (c.voltage_aware()) {
    if (!std::isnan(c.nominal_voltage_V))
      out << YAML::Key << "nominal_voltage_V" << YAML::Value << Num{c.nominal_voltage_V};
    out << YAML::Key << "voltage_table" << YAML::Value << YAML::BeginSeq;
    for (const auto& s : c.shapes) {
      out << YAML::BeginMap;
      emit_shape(out, s, true);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  } else if (!c.shapes.empty()) {
    emit_shape(out, c.shapes.front(), false);
  }
  out << YAML::EndMap;
}

}  // namespace

std::string vehicle_to_yaml(const Vehicle& v) {
  YAML::Emitter out;
  out.SetIndent(2);
  out << YAML::Comment("mvp-gnc vehicle, canonical form: poses in the body frame (FRD, origin at "
                       "the CG)");
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << v.name;
  if (!v.description.empty()) out << YAML::Key << "description" << YAML::Value << YAML::DoubleQuoted << v.description;
  const RigidBody& b = v.body;
  out << YAML::Key << "body" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "mass_kg" << YAML::Value << Num{b.mass_kg};
  out << YAML::Key << "inertia_kg_m2" << YAML::Value;
  emit_matrix(out, b.inertia_kg_m2);
  out << YAML::Key << "cb_m" << YAML::Value;
  emit_vec(out, b.cb_m);
  out << YAML::Key << "volume_m3" << YAML::Value << Num{b.volume_m3};
  out << YAML::Key << "water_density_kg_m3" << YAML::Value << Num{b.water_density_kg_m3};
  out << YAML::Key << "hull" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "shape" << YAML::Value << to_string(b.hull.shape);
  out << YAML::Key << "length_m" << YAML::Value << Num{b.hull.length_m};
  if (b.hull.shape == HullShape::cylinder) {
    out << YAML::Key << "diameter_m" << YAML::Value << Num{b.hull.diameter_m};
  } else {
    out << YAML::Key << "width_m" << YAML::Value << Num{b.hull.width_m};
    out << YAML::Key << "height_m" << YAML::Value << Num{b.hull.height_m};
  }
  out << YAML::EndMap << YAML::EndMap;

  out << YAML::Key << "hydrodynamics" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "added_mass" << YAML::Value;
  emit_matrix(out, v.hydrodynamics.added_mass);
  out << YAML::Key << "linear_damping" << YAML::Value;
  emit_matrix(out, v.hydrodynamics.linear_damping);
  out << YAML::Key << "quadratic_damping" << YAML::Value;
  emit_matrix(out, v.hydrodynamics.quadratic_damping);
  out << YAML::EndMap;

  out << YAML::Key << "thrusters" << YAML::Value << YAML::BeginSeq;
  for (const auto& t : v.thrusters) {
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << t.name;
    out << YAML::Key << "kind" << YAML::Value << to_string(t.kind);
    out << YAML::Key << "pose" << YAML::Value;
    emit_pose(out, t.pose);
    out << YAML::Key << "thrust_curve" << YAML::Value;
    emit_curve(out, t.thrust_curve);
    out << YAML::Key << "limits_N" << YAML::Value;
    emit_limits(out, t.limits_N);
    if (std::isfinite(t.slew_N_per_s))
      out << YAML::Key << "slew_N_per_s" << YAML::Value << Num{t.slew_N_per_s};
    if (t.articulation) {
      const Articulation& a = *t.articulation;
      out << YAML::Key << "articulation" << YAML::Value << YAML::BeginMap;
      out << YAML::Key << "axis" << YAML::Value;
      emit_vec(out, a.axis);
      out << YAML::Key << "angle_limits_rad" << YAML::Value;
      emit_limits(out, a.angle_limits_rad);
      out << YAML::Key << "speed_rad_s" << YAML::Value << Num{a.speed_rad_s};
      out << YAML::Key << "reversible" << YAML::Value << a.reversible;
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;

  if (!v.sensors.empty()) {
    out << YAML::Key << "sensors" << YAML::Value << YAML::BeginSeq;
    for (const auto& s : v.sensors) {
      out << YAML::BeginMap;
      out << YAML::Key << "name" << YAML::Value << s.name;
      out << YAML::Key << "type" << YAML::Value << to_string(s.type);
      out << YAML::Key << "mount" << YAML::Value;
      emit_pose(out, s.mount);
      out << YAML::Key << "rate_Hz" << YAML::Value << Num{s.rate_Hz};
      if (!s.preset.empty()) out << YAML::Key << "preset" << YAML::Value << s.preset;
      if (!s.specs.empty()) {
        out << YAML::Key << "specs" << YAML::Value << YAML::BeginMap;
        for (const auto& [key, value] : s.specs) out << YAML::Key << key << YAML::Value << Num{value};
        out << YAML::EndMap;
      }
      if (!s.calibration.is_default()) {
        out << YAML::Key << "calibration" << YAML::Value;
        emit_fields(out, s.calibration, sensor_type_bit(s.type), true);
      }
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }

  if (!v.control_modes.empty()) {
    out << YAML::Key << "control_modes" << YAML::Value << YAML::BeginMap;
    for (const auto& mode : v.control_modes) {
      out << YAML::Key << mode.name << YAML::Value << YAML::BeginMap;
      for (Dof dof : mode.dofs.to_vector()) {
        out << YAML::Key << to_string(dof) << YAML::Value;
        emit_fields(out, mode.gain(dof), ~std::uint32_t{0}, false);
      }
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void save_vehicle(const Vehicle& vehicle, const std::string& path) {
  const std::string text = vehicle_to_yaml(vehicle);
  std::ofstream out(path);
  if (!out) throw ConfigError("file", path, "cannot be opened for writing");
  out << text;
  if (!out) throw ConfigError("file", path, "could not be written");
}

Vehicle validated(const Vehicle& vehicle) {
  return load_vehicle_from_string(vehicle_to_yaml(vehicle), "vehicle " + vehicle.name);
}

}  // namespace mvp
