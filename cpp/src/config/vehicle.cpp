#include "mvp/config/vehicle.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace mvp {

const char* to_string(ThrusterKind kind) noexcept {
  return kind == ThrusterKind::fixed ? "fixed" : "articulated";
}

const char* to_string(HullShape shape) noexcept {
  return shape == HullShape::cylinder ? "cylinder" : "box";
}

const char* to_string(SensorType type) noexcept {
  switch (type) {
    case SensorType::imu: return "imu";
    case SensorType::dvl: return "dvl";
    case SensorType::depth: return "depth";
    case SensorType::gps: return "gps";
    case SensorType::ahrs: return "ahrs";
    case SensorType::usbl: return "usbl";
    case SensorType::camera: return "camera";
    case SensorType::magnetometer: return "magnetometer";
  }
  return "?";
}

std::optional<SensorType> sensor_type_from_string(const std::string& name) noexcept {
  for (SensorType t : {SensorType::imu, SensorType::dvl, SensorType::depth, SensorType::gps,
                       SensorType::ahrs, SensorType::usbl, SensorType::camera,
                       SensorType::magnetometer}) {
    if (name == to_string(t)) return t;
  }
  return std::nullopt;
}

const std::vector<std::string>& sensor_spec_names(SensorType type) {
  static const std::vector<std::string> imu = {
      "gyro_noise_rad_s_sqrtHz",   "accel_noise_m_s2_sqrtHz",     "gyro_bias_instability_rad_s",
      "accel_bias_instability_m_s2", "gyro_turn_on_bias_rad_s",   "accel_turn_on_bias_m_s2",
      "gyro_bias_time_constant_s", "accel_bias_time_constant_s"};
  static const std::vector<std::string> dvl = {"velocity_noise_m_s", "scale_error",
                                               "max_altitude_m", "min_altitude_m",
                                               "dropout_probability"};
  static const std::vector<std::string> depth = {"noise_m", "bias_m"};
  static const std::vector<std::string> gps = {"horizontal_noise_m", "vertical_noise_m",
                                               "max_depth_m"};
  static const std::vector<std::string> ahrs = {"heading_noise_rad", "attitude_noise_rad",
                                                "heading_bias_rad"};
  static const std::vector<std::string> usbl = {"position_noise_m", "range_noise_fraction",
                                                "latency_s"};
  // A pinhole camera (OpenCV's model): image size, focal lengths and principal point in px, then
  // the radial (k1, k2, k3) and tangential (p1, p2) distortion coefficients.
  static const std::vector<std::string> camera = {"width_px", "height_px", "fx_px", "fy_px",
                                                  "cx_px", "cy_px", "k1", "k2", "p1", "p2", "k3"};
  // A 3-axis magnetometer: white noise per axis (T), and the 1σ of its per-run hard iron (T, per
  // axis) and soft iron (each entry of the symmetric deviation from identity).
  static const std::vector<std::string> magnetometer = {"noise_T", "hard_iron_T", "soft_iron"};
  switch (type) {
    case SensorType::imu: return imu;
    case SensorType::dvl: return dvl;
    case SensorType::depth: return depth;
    case SensorType::gps: return gps;
    case SensorType::ahrs: return ahrs;
    case SensorType::usbl: return usbl;
    case SensorType::camera: return camera;
    case SensorType::magnetometer: return magnetometer;
  }
  return imu;
}

const std::vector<std::string>& sensor_preset_names(SensorType type) {
  static const std::vector<std::string> imu = {"mems", "tactical"};
  static const std::vector<std::string> dvl = {"a50", "dvl_0p2"};
  static const std::vector<std::string> ahrs = {"mems"};
  static const std::vector<std::string> magnetometer = {"mems"};
  static const std::vector<std::string> none;
  switch (type) {
    case SensorType::imu: return imu;
    case SensorType::dvl: return dvl;
    case SensorType::ahrs: return ahrs;
    case SensorType::magnetometer: return magnetometer;
    default: return none;
  }
}

const std::vector<std::string>& sensor_required_specs(SensorType type) {
  static const std::vector<std::string> camera = {"width_px", "height_px", "fx_px", "fy_px", "cx_px", "cy_px"};
  static const std::vector<std::string> none;
  return type == SensorType::camera ? camera : none;
}

double sensor_spec_min(SensorType type, const std::string& name) {
  if (type == SensorType::camera && (name == "k1" || name == "k2" || name == "k3" || name == "p1" || name == "p2"))
    return -kInf;
  return 0.0;
}

double sensor_spec_max(SensorType type, const std::string& name) {
  if (type == SensorType::dvl && name == "dropout_probability") return 1.0;  // a chance per ping
  if (type == SensorType::dvl && name == "scale_error") return 0.5;  // beyond: not a DVL
  if (type == SensorType::camera && (name == "width_px" || name == "height_px")) return 65537.0;
  return kInf;
}

const std::vector<std::string>& sensor_calibration_names(SensorType type) {
  static const auto names = [] {
    std::array<std::vector<std::string>, kNumSensorTypes> out;
    for (std::size_t t = 0; t < kNumSensorTypes; ++t) {
      for_each_field<ReadingCalibration>([&](const auto& f) {
        if (f.tags & sensor_type_bit(static_cast<SensorType>(t))) out[t].push_back(f.name);
      });
    }
    return out;
  }();
  return names[static_cast<std::size_t>(type)];
}

bool ThrusterConfig::operator==(const ThrusterConfig& o) const {
  return name == o.name && kind == o.kind && pose == o.pose && thrust_curve == o.thrust_curve &&
         limits_N == o.limits_N && effective_limits_N == o.effective_limits_N &&
         slew_N_per_s == o.slew_N_per_s && articulation == o.articulation;
}

bool ControlMode::operator==(const ControlMode& o) const {
  if (name != o.name || dofs != o.dofs) return false;
  for (Dof dof : dofs.to_vector()) {
    if (!(gain(dof) == o.gain(dof))) return false;
  }
  return true;
}

int Vehicle::num_fixed() const {
  return static_cast<int>(std::count_if(thrusters.begin(), thrusters.end(), [](const auto& t) {
    return t.kind == ThrusterKind::fixed;
  }));
}

int Vehicle::num_articulated() const {
  return static_cast<int>(thrusters.size()) - num_fixed();
}

const ControlMode* Vehicle::find_mode(const std::string& mode_name) const {
  for (const auto& m : control_modes) {
    if (m.name == mode_name) return &m;
  }
  return nullptr;
}

const ThrusterConfig* Vehicle::find_thruster(const std::string& thruster_name) const {
  for (const auto& t : thrusters) {
    if (t.name == thruster_name) return &t;
  }
  return nullptr;
}

bool Vehicle::operator==(const Vehicle& o) const {
  return name == o.name && description == o.description && body == o.body &&
         hydrodynamics == o.hydrodynamics && thrusters == o.thrusters && sensors == o.sensors &&
         control_modes == o.control_modes;
}

}  // namespace mvp
