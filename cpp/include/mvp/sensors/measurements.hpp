#pragma once
// The measurements the navigation filter fuses: plain, trivially copyable structs, each stamped with
// time_s (seconds, the filter's clock: the same clock as the IMU samples) and carrying its own
// uncertainty. Vectors are in the frame of the sensor that made them (its mount pose in the body
// frame comes from the vehicle YAML, config/vehicle.hpp SensorConfig::mount); world quantities are
// NED. SI units, radians. Simulated sensors (simulation module) and drivers produce these; the
// filter (navigation/ekf.hpp) consumes them.

#include <array>

#include "mvp/core/status.hpp"
#include "mvp/core/types.hpp"

namespace mvp {

/// One IMU sample. The rates and specific force are the MEAN over the interval that ends at time_s
/// (as an integrating IMU reports delta-angle / delta-velocity divided by the interval), in the IMU's
/// own frame (its mount rotation turns them into the body frame).
struct ImuSample {
  double time_s = 0.0;                                ///< end of the interval, s
  Vector3 angular_rate_rad_s = Vector3::Zero();       ///< ω of the IMU frame w.r.t. NED, rad/s
  Vector3 specific_force_m_s2 = Vector3::Zero();      ///< f = a − g (a at rest reads (0, 0, −g)), m/s²
};

/// A DVL velocity: the velocity of the DVL's own origin over the seabed (bottom lock), expressed in
/// the DVL frame. With the mount (R_m, r) in the body frame, vehicle velocity v (NED), attitude R
/// (body → NED) and body rate ω:  v_dvl = R_mᵀ (Rᵀ v + ω × r).
struct DvlMeasurement {
  double time_s = 0.0;
  Vector3 velocity_m_s = Vector3::Zero();      ///< DVL frame, m/s
  Vector3 std_m_s = Vector3::Constant(0.01);   ///< 1σ per axis, m/s (> 0)
  std::array<bool, 3> valid{{true, true, true}};  ///< per-axis validity reported by the DVL
  bool bottom_lock = true;                     ///< false: water-track or no lock, not fused
};

/// A pressure-sensor reading: ABSOLUTE pressure in Pa (the filter converts it to the depth of the
/// sensor with depth = (pressure − atmospheric) / (ρ g), water density ρ and atmospheric pressure
/// being filter settings), so the density is applied in one place.
struct DepthMeasurement {
  double time_s = 0.0;
  double pressure_Pa = 101325.0;  ///< absolute pressure at the sensor, Pa
  double std_Pa = 100.0;          ///< 1σ, Pa (> 0; 100 Pa ≈ 1 cm of sea water)
};

/// A GNSS fix of the antenna (the GPS sensor's mount origin). alt_m is the height in the same
/// reference as the navigation datum's h_m (WGS84 ellipsoid, see sensors/geodesy.hpp).
struct GpsFix {
  double time_s = 0.0;
  double lat_deg = 0.0;             ///< WGS84 latitude, degrees
  double lon_deg = 0.0;             ///< WGS84 longitude, degrees
  double alt_m = 0.0;               ///< height, m (up positive)
  double horizontal_std_m = 2.0;    ///< 1σ of north and of east, m (> 0)
  double vertical_std_m = 4.0;      ///< 1σ of the height, m (> 0)
};

/// A heading (yaw) from an AHRS or a magnetometer compass: the ZYX yaw of the sensor frame in NED
/// (true north; declination already applied), rad.
struct HeadingMeasurement {
  double time_s = 0.0;
  double heading_rad = 0.0;   ///< yaw of the sensor frame, rad (any value; wrapped by the filter)
  double std_rad = 0.02;      ///< 1σ, rad (> 0)
};

/// A full attitude from an AHRS: the ZYX Euler angles (roll, pitch, yaw) of the sensor frame in NED,
/// i.e. R_ned←sensor = Rz(yaw) Ry(pitch) Rx(roll) (core/rotation.hpp).
struct AttitudeMeasurement {
  double time_s = 0.0;
  Vector3 rpy_rad = Vector3::Zero();                  ///< roll, pitch, yaw of the sensor, rad
  Vector3 std_rad = Vector3(0.005, 0.005, 0.02);      ///< 1σ per angle, rad (> 0)
};

/// Where a PositionFix's position is given.
enum class PositionFrame : unsigned char {
  ned,       ///< local NED metres about the filter's datum: position = (north, east, down)
  geodetic,  ///< position = (lat_deg, lon_deg, h_m), WGS84, converted with the filter's datum
};

/// An external position fix of the sensor's mount origin (e.g. a USBL fix of the vehicle's
/// transponder, as the topside computes it). The covariance is NED, m², whatever the frame of the
/// position.
struct PositionFix {
  double time_s = 0.0;
  Vector3 position = Vector3::Zero();                       ///< see frame
  PositionFrame frame = PositionFrame::ned;
  Matrix3 covariance_m2 = Matrix3::Identity();              ///< NED, m² (symmetric positive definite)
};

/// What one poll of the vehicle's sensors produced (the simulated SensorSuite or the drivers): a flag
/// per sensor type (a sample arrived since the last poll) and its outcome. The vehicle loop fuses it
/// (runtime/vehicle_loop.hpp VehicleLoop::fuse).
/// A 3-axis magnetometer sample in the sensor's own frame, as it reads (hard and soft iron in it).
struct MagnetometerSample {
  double time_s = 0.0;
  Vector3 field_T = Vector3::Zero();  ///< magnetic flux density, sensor frame, T
  double std_T = 1e-7;                ///< 1σ per axis of the white noise, T (> 0)
};

struct SensorReadings {
  bool has_imu = false, has_dvl = false, has_depth = false, has_gps = false, has_attitude = false;
  bool has_position = false;  ///< a USBL fix was delivered (stamped latency_s earlier)
  bool has_magnetometer = false;
  ImuSample imu;
  DvlMeasurement dvl;
  DepthMeasurement depth;
  GpsFix gps;
  AttitudeMeasurement attitude;
  PositionFix position;
  MagnetometerSample magnetometer;
  Status dvl_status = Status::ok, gps_status = Status::ok;  ///< rejected: no lock / no fix
  const char* dvl_reason = "";
  const char* gps_reason = "";
  /// Whether any sensor the navigation fuses delivered a sample (the magnetometer's samples are
  /// recorded for its calibration, not fused: has_magnetometer alone is not counted).
  bool any() const noexcept {
    return has_imu || has_dvl || has_depth || has_gps || has_attitude || has_position;
  }
};

}  // namespace mvp
