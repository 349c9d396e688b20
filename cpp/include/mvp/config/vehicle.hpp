#pragma once
// The vehicle description: typed structs filled by the strict YAML loader (vehicle_yaml.hpp) and
// read by every module. Everything is in SI units, in the body frame (FRD: x forward, y starboard,
// z down) with its origin at the centre of gravity; poses given in other frames in the YAML are
// converted by the loader. The schema with every key is documented in docs/vehicle_config.md.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mvp/actuators/thrust_curve.hpp"
#include "mvp/core/dof.hpp"
#include "mvp/core/error.hpp"
#include "mvp/core/fields.hpp"
#include "mvp/core/rotation.hpp"
#include "mvp/core/types.hpp"

namespace mvp {

/// A closed interval [min, max].
struct Limits {
  double min = -kInf;
  double max = kInf;
  bool contains(double v) const noexcept { return v >= min && v <= max; }
  bool operator==(const Limits& o) const { return min == o.min && max == o.max; }
};

enum class ThrusterKind { fixed, articulated };
const char* to_string(ThrusterKind kind) noexcept;

/// A servo that turns an articulated thruster about one axis.
struct Articulation {
  /// Servo axis (unit) in the thruster's base frame; perpendicular to the thrust axis (+x). At servo
  /// angle α the thrust direction is Rot(axis, α)·x̂ in the base frame.
  Vector3 axis = Vector3::UnitZ();
  Limits angle_limits_rad{-kPi, kPi};  ///< servo travel, rad
  double speed_rad_s = 1.0;            ///< servo slew rate ω, rad/s (> 0)
  bool reversible = false;             ///< may the thruster push backwards (negative thrust)?
  bool operator==(const Articulation& o) const {
    return axis == o.axis && angle_limits_rad == o.angle_limits_rad &&
           speed_rad_s == o.speed_rad_s && reversible == o.reversible;
  }
};

struct ThrusterConfig {
  std::string name;
  ThrusterKind kind = ThrusterKind::fixed;
  /// Pose of the thruster (its base frame at servo angle 0 when articulated) in the body frame; the
  /// thrust acts along the pose's +x axis, at its origin.
  Pose pose;
  ThrustCurveSpec thrust_curve;
  Limits limits_N;  ///< force limits as configured, N (min < max)
  /// The force limits actually usable: limits_N intersected with what the thrust curve can give
  /// (a warning says so where they differ).
  Limits effective_limits_N;
  double slew_N_per_s = kInf;  ///< largest change of force per second (inf: unlimited)
  std::optional<Articulation> articulation;  ///< present iff kind == articulated

  /// Unit thrust direction in the body frame (at servo angle 0).
  Vector3 direction() const { return pose.rotation().col(0); }
  bool operator==(const ThrusterConfig& o) const;
};

enum class HullShape { cylinder, box };
const char* to_string(HullShape shape) noexcept;

/// Hull dimensions, for the submerged fraction at the surface (a cylinder lies along body x).
struct Hull {
  HullShape shape = HullShape::cylinder;
  double length_m = 1.0;
  double diameter_m = 0.0;  ///< cylinder
  double width_m = 0.0;     ///< box (along y)
  double height_m = 0.0;    ///< box (along z)
  double height_extent_m() const { return shape == HullShape::cylinder ? diameter_m : height_m; }
  bool operator==(const Hull& o) const {
    return shape == o.shape && length_m == o.length_m && diameter_m == o.diameter_m &&
           width_m == o.width_m && height_m == o.height_m;
  }
};

struct RigidBody {
  double mass_kg = 0.0;
  Matrix3 inertia_kg_m2 = Matrix3::Zero();  ///< about the CG, body axes
  Vector3 cb_m = Vector3::Zero();           ///< centre of buoyancy relative to the CG, body frame
  double volume_m3 = 0.0;                   ///< displaced volume, fully submerged
  double water_density_kg_m3 = 1025.0;
  Hull hull;

  double weight_N() const { return mass_kg * kGravity; }
  double buoyancy_N() const { return volume_m3 * water_density_kg_m3 * kGravity; }
  bool operator==(const RigidBody& o) const {
    return mass_kg == o.mass_kg && inertia_kg_m2 == o.inertia_kg_m2 && cb_m == o.cb_m &&
           volume_m3 == o.volume_m3 && water_density_kg_m3 == o.water_density_kg_m3 &&
           hull == o.hull;
  }
};

/// Fossen's hydrodynamic matrices over (u v w p q r), all as positive magnitudes in
///   (M_RB + M_A) ν̇ + C(ν) ν + (D_l + D_q |ν|) ν + g(η) = τ.
struct Hydrodynamics {
  Matrix6 added_mass = Matrix6::Zero();         ///< M_A, kg and kg·m²
  Matrix6 linear_damping = Matrix6::Zero();     ///< D_l, N·s/m and N·m·s/rad
  Matrix6 quadratic_damping = Matrix6::Zero();  ///< D_q, N·s²/m² and N·m·s²/rad²
  bool operator==(const Hydrodynamics& o) const {
    return added_mass == o.added_mass && linear_damping == o.linear_damping &&
           quadratic_damping == o.quadratic_damping;
  }
};

/// The sensor kinds a vehicle file may list. `camera` is for the offline tools (photomosaics): the
/// navigation filter and the simulator ignore it. `magnetometer` (a 3-axis magnetometer) is
/// simulated and calibrated (hard and soft iron, its mount); the navigation filter takes its
/// heading from the AHRS, not from it.
enum class SensorType { imu, dvl, depth, gps, ahrs, usbl, camera, magnetometer };
/// Number of SensorType values (arrays indexed by type).
inline constexpr std::size_t kNumSensorTypes = 8;
const char* to_string(SensorType type) noexcept;
/// The type a name (imu, dvl, depth, gps, ahrs, usbl, camera, magnetometer) stands for; nullopt
/// for any other name.
std::optional<SensorType> sensor_type_from_string(const std::string& name) noexcept;
constexpr const char* kSensorTypeNames = "imu, dvl, depth, gps, ahrs, usbl, camera or magnetometer";

/// Bit of a sensor type in a field's tags (ReadingCalibration::fields: the types taking a key).
constexpr std::uint32_t sensor_type_bit(SensorType type) { return 1u << static_cast<unsigned>(type); }

/// What a calibration found about a sensor's readings (a sensor entry's `calibration:`, written by
/// `mvp-gnc calibrate-sensors`): the navigation filter undoes them on every reading
/// (EkfSettings::from_vehicle). The simulator's sensor models do not read them: a simulated sensor's
/// errors are the mission's `mount_errors` (config/mission.hpp), the truth the calibration finds.
/// Defaults: no correction. The field list (core/fields.hpp) gives each key's range and the
/// sensor types taking it (its tags): sensor_calibration_names().
struct ReadingCalibration {
  double scale_factor = 1.0;   ///< dvl: it reads scale_factor × the true velocity (1.01: +1 %)
  double zero_offset_m = 0.0;  ///< depth: it reads the true depth plus this, m (the pressure zero)
  /// Stamp minus true time of each reading, s (> 0: stamped late, e.g. on receipt); against the
  /// IMU's clock.
  double time_offset_s = 0.0;
  /// imu: its gyro reads the true rate plus this, rad/s, and its accelerometer the true specific
  /// force plus accel_bias_m_s2, m/s² (sensor frame; from static segments, calibration/imu.py).
  Vector3 gyro_bias_rad_s = Vector3::Zero();
  Vector3 accel_bias_m_s2 = Vector3::Zero();

  /// The keys in the order a file lists them; scale_factor [0.5, 1.5] (beyond: not a DVL),
  /// zero_offset_m [-10, 10] m, time_offset_s [-1, 1] s (the filter's replay history must hold it);
  /// per axis gyro_bias_rad_s [-0.1, 0.1] rad/s and accel_bias_m_s2 [-1, 1] m/s² (beyond: a broken
  /// sensor, not a bias). The IMU takes no time offset: it is the clock the others are against.
  static constexpr auto fields() {
    using R = ReadingCalibration;
    constexpr std::uint32_t clocked = sensor_type_bit(SensorType::dvl) | sensor_type_bit(SensorType::depth) |
                                      sensor_type_bit(SensorType::gps) | sensor_type_bit(SensorType::ahrs) |
                                      sensor_type_bit(SensorType::usbl);
    return std::make_tuple(
        field("scale_factor", &R::scale_factor,
              "DVL: it reads scale_factor x the true velocity (1.01: +1 %), in [0.5, 1.5].")
            .in(0.5, 1.5)
            .only(sensor_type_bit(SensorType::dvl)),
        field("zero_offset_m", &R::zero_offset_m, "Depth: it reads the true depth plus this, m, in [-10, 10].")
            .in(-10.0, 10.0, "m")
            .only(sensor_type_bit(SensorType::depth)),
        field("time_offset_s", &R::time_offset_s,
              "Stamp minus true time of each reading, s (> 0: stamped late), in [-1, 1].")
            .in(-1.0, 1.0, "s")
            .only(clocked),
        field("gyro_bias_rad_s", &R::gyro_bias_rad_s,
              "IMU: (3,) its gyro reads the true rate plus this, rad/s, sensor frame; each in [-0.1, 0.1].")
            .in(-0.1, 0.1, "rad/s, each axis")
            .only(sensor_type_bit(SensorType::imu)),
        field("accel_bias_m_s2", &R::accel_bias_m_s2,
              "IMU: (3,) its accelerometer reads the true specific force plus this, m/s², sensor frame; "
              "each in [-1, 1].")
            .in(-1.0, 1.0, "m/s^2, each axis")
            .only(sensor_type_bit(SensorType::imu)));
  }
  bool is_default() const { return fields_default(*this); }
  /// Every value out of its range, paths `prefix.<key>`.
  std::vector<ConfigIssue> validate(const std::string& prefix) const {
    return field_range_issues(*this, prefix);
  }
  bool operator==(const ReadingCalibration& o) const { return fields_equal(*this, o); }
};
/// Calibration keys a sensor type accepts (the fields whose tags hold the type): dvl
/// `scale_factor`, `time_offset_s`; depth `zero_offset_m`, `time_offset_s`; gps, ahrs, usbl
/// `time_offset_s`; imu `gyro_bias_rad_s`, `accel_bias_m_s2`; none for the camera and magnetometer.
const std::vector<std::string>& sensor_calibration_names(SensorType type);

struct SensorConfig {
  std::string name;
  SensorType type = SensorType::imu;
  Pose mount;           ///< sensor frame in the body frame
  double rate_Hz = 0.0; ///< nominal output rate (> 0)
  std::string preset;   ///< optional named specification (e.g. `mems`, `tactical`, `a50`)
  /// Named numeric specifications (noise densities, ...); the allowed names per type are listed in
  /// sensor_spec_names(); units are in the names.
  std::vector<std::pair<std::string, double>> specs;
  ReadingCalibration calibration;  ///< corrections of its readings (defaults: none)
  bool operator==(const SensorConfig& o) const {
    return name == o.name && type == o.type && mount == o.mount && rate_Hz == o.rate_Hz &&
           preset == o.preset && specs == o.specs && calibration == o.calibration;
  }
};
/// Specification names a sensor type accepts.
const std::vector<std::string>& sensor_spec_names(SensorType type);
/// Preset names a sensor type accepts (their datasheet figures: sensors/imu_spec.hpp,
/// aiding_spec.hpp; a test holds the lists equal). Empty: the type has no presets.
const std::vector<std::string>& sensor_preset_names(SensorType type);
/// Specs a sensor type requires (a camera: its image size and pinhole intrinsics).
const std::vector<std::string>& sensor_required_specs(SensorType type);
/// Inclusive lower bound of a spec value: 0, or -kInf for a camera's distortion coefficients.
double sensor_spec_min(SensorType type, const std::string& name);
/// Exclusive upper bound of a spec value (every spec is >= 0 and finite; a fraction such as
/// dvl dropout_probability is also < its bound); kInf when only finiteness bounds it.
double sensor_spec_max(SensorType type, const std::string& name);

struct PidGains {
  double p = 0.0;
  double i = 0.0;
  double d = 0.0;
  double integral_limit = kInf;  ///< |integral contribution| bound (in the DOF's force/torque units)
  double output_limit = kInf;    ///< |output| bound, N or N·m

  /// A control mode's gains of one DOF (`control_modes.<mode>.<dof>`): p required, the others
  /// optional.
  static constexpr auto fields() {
    using G = PidGains;
    constexpr const char* no_limit = "(inf or omitted: no limit)";
    return std::make_tuple(
        field("p", &G::p, "Proportional gain, >= 0 (output units per unit of error).").at_least(0.0).needed(),
        field("i", &G::i, "Integral gain, >= 0 (output units per unit of error and second).").at_least(0.0),
        field("d", &G::d, "Derivative gain, >= 0 (output units per unit of error rate).").at_least(0.0),
        field("integral_limit", &G::integral_limit, "Bound of the integral term, > 0, output units (inf: none).")
            .at_least(0.0, true, false, no_limit),
        field("output_limit", &G::output_limit, "Bound of the output, > 0, N or N·m (inf: none).")
            .at_least(0.0, true, false, no_limit));
  }
  bool operator==(const PidGains& o) const { return fields_equal(*this, o); }
};

/// The defaults of every loop and plant that runs a vehicle (VehicleLoop, the simulated loop, a
/// mission's `simulation:` block, the tuner, the bindings): here once, used everywhere.
constexpr double kDefaultControlRate_Hz = 20.0;
/// The simulator's RK4 rate when none is given, Hz.
constexpr double kDefaultPhysicsRate_Hz = 1000.0;
/// A thruster's first-order force lag when none is given, s (a small ROV thruster spins up in tens
/// of ms).
constexpr double kDefaultThrusterTimeConstant_s = 0.05;

/// A control mode: a named set of DOFs, each with its PID gains.
struct ControlMode {
  std::string name;
  DofSet dofs;
  std::array<PidGains, kNumDofs> gains{};  ///< meaningful for the DOFs in `dofs`
  const PidGains& gain(Dof dof) const { return gains[static_cast<std::size_t>(index(dof))]; }
  bool operator==(const ControlMode& o) const;
};

struct Vehicle {
  std::string name;
  std::string description;
  RigidBody body;
  Hydrodynamics hydrodynamics;
  std::vector<ThrusterConfig> thrusters;
  std::vector<SensorConfig> sensors;
  std::vector<ControlMode> control_modes;
  /// Physically suspicious but legal values found while loading, in the one message form.
  std::vector<ConfigIssue> warnings;

  int num_fixed() const;
  int num_articulated() const;
  /// Allocation variables: N fixed + 2 M articulated (paper Eq. 5).
  int num_allocation_columns() const { return num_fixed() + 2 * num_articulated(); }
  const ControlMode* find_mode(const std::string& name) const;
  const ThrusterConfig* find_thruster(const std::string& name) const;
  /// Equality of the description (warnings are not compared).
  bool operator==(const Vehicle& o) const;
  bool operator!=(const Vehicle& o) const { return !(*this == o); }
};

}  // namespace mvp
