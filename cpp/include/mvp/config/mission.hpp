#pragma once
// A mission: the vehicle it runs on, a geodetic datum, named waypoint lists, behavior instances
// (type + parameters), the helm's states, and how `mvp-gnc sim` simulates it. Plain data, loaded
// strictly from YAML by mission_yaml.hpp (schema: docs/missions.md). Waypoints are kept as given; the
// guidance module converts them to local NED metres about the datum and builds the helm
// (guidance/mission_helm.hpp: waypoints_ned, build_behaviors, build_helm).

#include <optional>
#include <string>
#include <vector>

#include "mvp/config/helm_config.hpp"
#include "mvp/config/params.hpp"
#include "mvp/config/vehicle.hpp"

namespace mvp {

struct MissionDatum {
  double lat_deg = 0.0;  ///< WGS84 latitude, degrees
  double lon_deg = 0.0;  ///< WGS84 longitude, degrees
  double h_m = 0.0;      ///< height of the sea surface above the ellipsoid, m
};

enum class WaypointFrame { ned, geodetic };
const char* to_string(WaypointFrame frame) noexcept;

struct WaypointList {
  std::string name;
  WaypointFrame frame = WaypointFrame::ned;
  std::vector<Vector3> given;  ///< as written: x y z (m) or lat_deg lon_deg depth_m
};

/// A thruster that gives no thrust from from_s until to_s (s from the start; simulation only).
struct ThrusterFault {
  std::string thruster;  ///< a thruster of the vehicle, by name
  double from_s = 0.0;
  double to_s = kInf;
};

enum class SensorFaultKind : unsigned char {
  outage,  ///< the sensor delivers nothing
  offset,  ///< its values are shifted (depth m; DVL m/s in its frame; AHRS rpy rad; USBL NED m)
};
const char* to_string(SensorFaultKind kind) noexcept;

/// A sensor's outage or corruption from from_s until to_s (s from the start; simulation only).
struct SensorFault {
  SensorType sensor = SensorType::dvl;  ///< the vehicle's first sensor of this type
  SensorFaultKind kind = SensorFaultKind::outage;
  double from_s = 0.0;
  double to_s = kInf;
  Vector3 offset = Vector3::Zero();  ///< kind offset: depth uses offset.x()
};

/// Whether a sensor type takes an offset fault (depth, dvl, ahrs, usbl; the imu and gps take outages).
bool sensor_fault_offset_allowed(SensorType type) noexcept;
/// Checks a fault's window (0 <= from_s, finite; to_s > from_s): throws InputError naming
/// `path`.from_s or `path`.to_s.
void check_fault_window(const std::string& path, double from_s, double to_s);

/// The motor-controller link carrying nothing either way from from_s until to_s (s from the start;
/// simulation only): the cable pulled. The board holds its last commands for its channel timeout
/// (mcu::kChannelTimeout_s), then neutral; the host hears no telemetry and, after the link timeout
/// (MotorLinkConfig::link_timeout_s), declares the link lost.
struct MotorLinkFault {
  double from_s = 0.0;
  double to_s = kInf;
};

/// The faults a simulated mission injects (`simulation.faults:`; the vehicle program ignores them).
struct MissionFaults {
  std::vector<ThrusterFault> thrusters;
  std::vector<SensorFault> sensors;
  std::vector<MotorLinkFault> motor_link;
  bool empty() const noexcept { return thrusters.empty() && sensors.empty() && motor_link.empty(); }
};

/// Mounting errors of the simulated sensors (`simulation.mount_errors:`; simulation only): the true
/// mounting differs from the vehicle file's, which the navigation filter keeps using, so that a
/// calibration can be checked against a known truth. All zero: the file's mounting is the truth.
struct MountErrors {
  /// The DVL's true mount rotation is the file's followed by Rz(yaw) Ry(pitch) Rx(roll) of these
  /// (roll, pitch, yaw, rad): R_true = R_file · R_err, so the DVL reads v_dvl = R_errᵀ R_fileᵀ v_b.
  Vector3 dvl_rpy_rad = Vector3::Zero();
  double dvl_scale = 0.0;          ///< added to the DVL's scale-factor error (0.01 = +1 %)
  /// Stamp minus true time of each DVL velocity, s (> 0: stamped late, e.g. on receipt).
  double dvl_time_offset_s = 0.0;
  Vector3 gps_lever_arm_m = Vector3::Zero();  ///< true antenna = the file's + this (body frame), m
  double depth_offset_m = 0.0;     ///< zero offset added to the pressure sensor's depth, m
  /// The magnetometer's true mount rotation is the file's followed by these (roll, pitch, yaw, rad),
  /// as for the DVL; its hard iron gains mag_hard_iron_T (sensor frame, T) and its soft iron
  /// W = I + D gains mag_soft_iron (symmetric; I + D_drawn + mag_soft_iron must stay positive
  /// definite).
  Vector3 mag_rpy_rad = Vector3::Zero();
  Vector3 mag_hard_iron_T = Vector3::Zero();
  Matrix3 mag_soft_iron = Matrix3::Zero();
  bool any() const noexcept {
    return !dvl_rpy_rad.isZero(0.0) || dvl_scale != 0.0 || dvl_time_offset_s != 0.0 ||
           !gps_lever_arm_m.isZero(0.0) || depth_offset_m != 0.0 || !mag_rpy_rad.isZero(0.0) ||
           !mag_hard_iron_T.isZero(0.0) || !mag_soft_iron.isZero(0.0);
  }
};

/// How the simulator runs the mission (`simulation:` block; every key optional).
struct MissionSimulation {
  double duration_s = 600.0;      ///< simulated time, s (the run stops early when the helm ends)
  double control_rate_Hz = kDefaultControlRate_Hz;
  double physics_rate_Hz = kDefaultPhysicsRate_Hz;
  double thruster_time_constant_s = kDefaultThrusterTimeConstant_s;
  Vector12 initial_state = Vector12::Zero();  ///< DOF order
  double seabed_depth_m = kInf;   ///< flat seabed for altitude (inf: none)
  Vector3 current_ned_m_s = Vector3::Zero();
  bool slew_limits = true;        ///< false: thruster slew limits off (the switch-spike criterion)
  std::string end_state;          ///< stop when the helm has been in this state for end_after_s
  double end_after_s = 0.0;
  MissionFaults faults;
  MountErrors mount_errors;
};

struct BehaviorSpec {
  std::string name;
  std::string type;
  BehaviorParams params;
};

struct Mission {
  std::string name;
  std::string source;        ///< the file it came from
  std::string vehicle_path;  ///< absolute (resolved against the mission file's folder)
  std::optional<MissionDatum> datum;
  std::vector<WaypointList> waypoints;
  /// A `waypoints` parameter that names a list of the mission stays that name (text) here;
  /// build_behaviors gives the behavior the list's local NED points.
  std::vector<BehaviorSpec> behaviors;
  HelmConfig helm;
  MissionSimulation simulation;

  const WaypointList* find_waypoints(const std::string& name) const;
};

/// Loads the mission's vehicle file; with simulation.slew_limits false, every thruster's
/// slew_N_per_s is set to inf.
Vehicle load_mission_vehicle(const Mission& mission);
/// The vehicle as the mission's simulation runs it (simulation.slew_limits false: slew limits off).
Vehicle simulated_mission_vehicle(Vehicle vehicle, const Mission& mission);

}  // namespace mvp
