// mvp_gnc._core.navigation: geodesy, the measurement structs and the error-state EKF (the
// constant-velocity filter joins them from bind_constant_velocity.cpp).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "mvp/navigation/ekf.hpp"
#include "mvp/sensors/geodesy.hpp"
#include "mvp/sensors/measurements.hpp"
#include "numpy_args.hpp"

namespace py = pybind11;
using namespace mvp;

namespace {

Eigen::Vector4d wxyz(const Quaternion& q) { return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()); }

Quaternion quaternion_arg(const py::object& obj, const std::string& name) {
  const Eigen::Vector4d q = py_args::vector<4>(obj, name);
  if (!q.allFinite() || q.norm() < 1e-9)
    throw InputError(name, "(zero or not finite)", "expected a non-zero quaternion (w, x, y, z)");
  return Quaternion(q(0), q(1), q(2), q(3)).normalized();
}

std::array<bool, 3> mask_arg(const py::object& obj, const std::string& name) {
  const auto v = py_args::vector<3>(obj, name);
  return {{v(0) != 0.0, v(1) != 0.0, v(2) != 0.0}};
}

py::tuple mask_tuple(const std::array<bool, 3>& m) { return py::make_tuple(m[0], m[1], m[2]); }

NavSensor sensor_arg(const py::object& which) {
  if (py::isinstance<NavSensor>(which)) return which.cast<NavSensor>();
  const std::string name = py::str(which);
  for (int i = 0; i < kNumNavSensors; ++i)
    if (name == to_string(static_cast<NavSensor>(i))) return static_cast<NavSensor>(i);
  throw InputError("sensor", name, "expected one of dvl, depth, gps, attitude, heading, position");
}

// A (3,)-vector property with its shape checked on assignment.
template <class T>
void vec3_property(py::class_<T>& c, const char* name, Vector3 T::*member, const char* doc) {
  c.def_property(
      name, [member](const T& s) { return Vector3(s.*member); },
      [member, name](T& s, const py::object& v) { s.*member = py_args::vector<3>(v, name); }, doc);
}

}  // namespace

void bind_navigation(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "navigation",
      "Navigation: geodesy (geodetic <-> local NED), the measurement structs, the error-state "
      "EKF (IMU-driven; DVL, depth, GPS, AHRS and USBL updates) and the constant-velocity "
      "position-fix filter. World NED, body FRD, SI, radians.");

  // ---- geodesy ------------------------------------------------------------------------------------
  py::class_<LocalNed>(m, "LocalNed", R"doc(
Local NED (north, east, down; m) coordinates about a WGS84 datum, exact (ECEF via GeographicLib,
rotated into the datum's tangent frame).

LocalNed(lat_deg, lon_deg, h_m): latitude in [-90, 90], longitude in [-180, 180] degrees, height above
the ellipsoid in m. ValueError naming the field otherwise.
)doc")
      .def(py::init<double, double, double>(), py::arg("lat_deg"), py::arg("lon_deg"),
           py::arg("h_m") = 0.0)
      .def_property_readonly("datum",
                             [](const LocalNed& n) {
                               const auto& d = n.datum();
                               return Vector3(d.lat_deg, d.lon_deg, d.h_m);
                             },
                             "(3,) lat_deg, lon_deg, h_m of the datum.")
      .def("to_ned",
           [](const LocalNed& n, double lat_deg, double lon_deg, double h_m) {
             return n.to_ned(lat_deg, lon_deg, h_m);
           },
           py::arg("lat_deg"), py::arg("lon_deg"), py::arg("h_m") = 0.0,
           "(3,) NED position, m, of a geodetic point (degrees, m).")
      .def("to_geodetic",
           [](const LocalNed& n, const py::object& ned_m) {
             const GeodeticPosition g = n.to_geodetic(py_args::vector<3>(ned_m, "ned_m"));
             return Vector3(g.lat_deg, g.lon_deg, g.h_m);
           },
           py::arg("ned_m"), "(3,) lat_deg, lon_deg, h_m of a (3,) NED point, m.")
      .def("to_ned_array",
           [](const LocalNed& n, const py::object& geodetic) {
             auto a = py_args::as_array(geodetic, "geodetic");
             if (a.ndim() != 2 || a.shape(1) != 3)
               throw InputError("geodetic", "shape " + py_args::shape_text(a), "expected shape (N, 3)");
             Eigen::MatrixX3d out(a.shape(0), 3);
             for (py::ssize_t i = 0; i < a.shape(0); ++i)
               out.row(i) = n.to_ned(a.at(i, 0), a.at(i, 1), a.at(i, 2)).transpose();
             return out;
           },
           py::arg("geodetic"), "(N, 3) NED, m, of (N, 3) rows lat_deg, lon_deg, h_m.");

  // ---- measurements -------------------------------------------------------------------------------
  py::class_<ImuSample> imu(m, "ImuSample",
                            "IMU sample: mean angular rate (rad/s) and specific force (m/s², at rest "
                            "(0, 0, -g)) over the interval ending at time_s, in the IMU frame.");
  imu.def(py::init([](double time_s, const py::object& w, const py::object& f) {
            ImuSample s;
            s.time_s = time_s;
            s.angular_rate_rad_s = py_args::vector<3>(w, "angular_rate_rad_s");
            s.specific_force_m_s2 = py_args::vector<3>(f, "specific_force_m_s2");
            return s;
          }),
          py::arg("time_s"), py::arg("angular_rate_rad_s"), py::arg("specific_force_m_s2"))
      .def_readwrite("time_s", &ImuSample::time_s);
  vec3_property(imu, "angular_rate_rad_s", &ImuSample::angular_rate_rad_s, "(3,) rad/s, IMU frame.");
  vec3_property(imu, "specific_force_m_s2", &ImuSample::specific_force_m_s2, "(3,) m/s², IMU frame.");

  py::class_<DvlMeasurement> dvl(m, "DvlMeasurement",
                                 "DVL bottom-track velocity of the DVL origin, DVL frame, m/s: "
                                 "v_dvl = R_mᵀ (Rᵀ v + ω × r).");
  dvl.def(py::init([](double time_s, const py::object& v, const py::object& sd, const py::object& valid,
                      bool bottom_lock) {
            DvlMeasurement d;
            d.time_s = time_s;
            d.velocity_m_s = py_args::vector<3>(v, "velocity_m_s");
            d.std_m_s = py_args::vector<3>(sd, "std_m_s");
            d.valid = mask_arg(valid, "valid");
            d.bottom_lock = bottom_lock;
            return d;
          }),
          py::arg("time_s"), py::arg("velocity_m_s"), py::arg("std_m_s") = py::make_tuple(0.01, 0.01, 0.01),
          py::arg("valid") = py::make_tuple(true, true, true), py::arg("bottom_lock") = true)
      .def_readwrite("time_s", &DvlMeasurement::time_s)
      .def_readwrite("bottom_lock", &DvlMeasurement::bottom_lock)
      .def_property("valid", [](const DvlMeasurement& d) { return mask_tuple(d.valid); },
                    [](DvlMeasurement& d, const py::object& v) { d.valid = mask_arg(v, "valid"); },
                    "Per-axis validity (3 bools).");
  vec3_property(dvl, "velocity_m_s", &DvlMeasurement::velocity_m_s, "(3,) DVL frame, m/s.");
  vec3_property(dvl, "std_m_s", &DvlMeasurement::std_m_s, "(3,) 1-sigma per axis, m/s.");

  py::class_<DepthMeasurement>(m, "DepthMeasurement",
                               "Absolute pressure at the sensor, Pa; depth = (P − P_atm)/(ρ g) "
                               "with the filter's water density and atmospheric pressure.")
      .def(py::init([](double time_s, double pressure_Pa, double std_Pa) {
             return DepthMeasurement{time_s, pressure_Pa, std_Pa};
           }),
           py::arg("time_s"), py::arg("pressure_Pa"), py::arg("std_Pa") = 100.0)
      .def_readwrite("time_s", &DepthMeasurement::time_s)
      .def_readwrite("pressure_Pa", &DepthMeasurement::pressure_Pa)
      .def_readwrite("std_Pa", &DepthMeasurement::std_Pa);

  py::class_<GpsFix>(m, "GpsFix", "GNSS fix of the antenna: WGS84 degrees, height m (datum's reference).")
      .def(py::init([](double time_s, double lat_deg, double lon_deg, double alt_m, double h, double v) {
             return GpsFix{time_s, lat_deg, lon_deg, alt_m, h, v};
           }),
           py::arg("time_s"), py::arg("lat_deg"), py::arg("lon_deg"), py::arg("alt_m") = 0.0,
           py::arg("horizontal_std_m") = 2.0, py::arg("vertical_std_m") = 4.0)
      .def_readwrite("time_s", &GpsFix::time_s)
      .def_readwrite("lat_deg", &GpsFix::lat_deg)
      .def_readwrite("lon_deg", &GpsFix::lon_deg)
      .def_readwrite("alt_m", &GpsFix::alt_m)
      .def_readwrite("horizontal_std_m", &GpsFix::horizontal_std_m)
      .def_readwrite("vertical_std_m", &GpsFix::vertical_std_m);

  py::class_<HeadingMeasurement>(m, "HeadingMeasurement",
                                 "Heading (ZYX yaw) of the sensor frame in NED, rad, true north.")
      .def(py::init([](double time_s, double heading_rad, double std_rad) {
             return HeadingMeasurement{time_s, heading_rad, std_rad};
           }),
           py::arg("time_s"), py::arg("heading_rad"), py::arg("std_rad") = 0.02)
      .def_readwrite("time_s", &HeadingMeasurement::time_s)
      .def_readwrite("heading_rad", &HeadingMeasurement::heading_rad)
      .def_readwrite("std_rad", &HeadingMeasurement::std_rad);

  py::class_<AttitudeMeasurement> att(m, "AttitudeMeasurement",
                                      "AHRS attitude: ZYX (roll, pitch, yaw) of the sensor frame in NED, rad.");
  att.def(py::init([](double time_s, const py::object& rpy, const py::object& sd) {
            AttitudeMeasurement a;
            a.time_s = time_s;
            a.rpy_rad = py_args::vector<3>(rpy, "rpy_rad");
            a.std_rad = py_args::vector<3>(sd, "std_rad");
            return a;
          }),
          py::arg("time_s"), py::arg("rpy_rad"), py::arg("std_rad") = py::make_tuple(0.005, 0.005, 0.02))
      .def_readwrite("time_s", &AttitudeMeasurement::time_s);
  vec3_property(att, "rpy_rad", &AttitudeMeasurement::rpy_rad, "(3,) roll, pitch, yaw, rad.");
  vec3_property(att, "std_rad", &AttitudeMeasurement::std_rad, "(3,) 1-sigma per angle, rad.");

  py::enum_<PositionFrame>(m, "PositionFrame", "Frame of a PositionFix's position.")
      .value("ned", PositionFrame::ned, "local NED m about the filter's datum")
      .value("geodetic", PositionFrame::geodetic, "(lat_deg, lon_deg, h_m), WGS84");

  py::class_<PositionFix> pos(m, "PositionFix",
                              "External position fix (e.g. USBL) of the sensor's mount origin; "
                              "covariance NED, m².");
  pos.def(py::init([](double time_s, const py::object& p, const py::object& cov, PositionFrame frame) {
            PositionFix f;
            f.time_s = time_s;
            f.position = py_args::vector<3>(p, "position");
            f.covariance_m2 = py_args::matrix<3, 3>(cov, "covariance_m2");
            f.frame = frame;
            return f;
          }),
          py::arg("time_s"), py::arg("position"), py::arg("covariance_m2") = Matrix3::Identity(),
          py::arg("frame") = PositionFrame::ned)
      .def_readwrite("time_s", &PositionFix::time_s)
      .def_readwrite("frame", &PositionFix::frame)
      .def_property("covariance_m2", [](const PositionFix& f) { return Matrix3(f.covariance_m2); },
                    [](PositionFix& f, const py::object& c) {
                      f.covariance_m2 = py_args::matrix<3, 3>(c, "covariance_m2");
                    },
                    "(3, 3) NED covariance, m².");
  vec3_property(pos, "position", &PositionFix::position, "(3,) NED m, or lat_deg, lon_deg, h_m.");

  // ---- filter settings ----------------------------------------------------------------------------
  py::enum_<NavSensor> sensor(m, "NavSensor", "The filter's aiding-sensor slots.");
  for (int i = 0; i < kNumNavSensors; ++i)
    sensor.value(to_string(static_cast<NavSensor>(i)), static_cast<NavSensor>(i));
  sensor.def("__str__", [](NavSensor s) { return std::string(to_string(s)); });

  py::class_<NavSensorSettings>(m, "NavSensorSettings", "Settings of one aiding sensor.")
      .def_readwrite("enabled", &NavSensorSettings::enabled)
      .def_readwrite("timeout_s", &NavSensorSettings::timeout_s,
                     "No accepted measurement for longer: unhealthy, s.")
      .def_property("mask", [](const NavSensorSettings& s) { return mask_tuple(s.mask); },
                    [](NavSensorSettings& s, const py::object& v) { s.mask = mask_arg(v, "mask"); },
                    "Axes to fuse (3 bools): DVL x y z; GPS / position n e d; attitude roll pitch "
                    "yaw; depth and heading use the first.")
      .def_readonly("mount", &NavSensorSettings::mount, "Pose of the sensor in the body frame.")
      .def_readwrite("calibration", &NavSensorSettings::calibration,
                     "Corrections undone on each reading (ReadingCalibration: the stamp less "
                     "time_offset_s, the DVL velocity / scale_factor, the depth - zero_offset_m).")
      .def("set_mount",
           [](NavSensorSettings& s, const py::object& position_m, const py::object& rpy_rad) {
             s.mount = Pose::from_rpy(py_args::vector<3>(position_m, "position_m"),
                                      py_args::vector<3>(rpy_rad, "rpy_rad"));
           },
           py::arg("position_m"), py::arg("rpy_rad") = py::make_tuple(0.0, 0.0, 0.0),
           "Mount: lever arm (3,) m and ZYX rpy (3,) rad in the body frame.");

  py::class_<EkfSettings>(m, "EkfSettings", R"doc(
Settings of the error-state EKF, defaults for a MEMS IMU. Noise densities: gyro rad/s/√Hz, accel
m/s²/√Hz; bias random walks rad/s²/√Hz and m/s³/√Hz. validate() (also done by Ekf) raises ConfigError
listing every violation.
)doc")
      .def(py::init<>())
      .def_readwrite("gyro_noise_rad_s_sqrtHz", &EkfSettings::gyro_noise_rad_s_sqrtHz)
      .def_readwrite("accel_noise_m_s2_sqrtHz", &EkfSettings::accel_noise_m_s2_sqrtHz)
      .def_readwrite("gyro_bias_walk_rad_s2_sqrtHz", &EkfSettings::gyro_bias_walk_rad_s2_sqrtHz)
      .def_readwrite("accel_bias_walk_m_s3_sqrtHz", &EkfSettings::accel_bias_walk_m_s3_sqrtHz)
      .def_readwrite("gyro_bias_std_rad_s", &EkfSettings::gyro_bias_std_rad_s)
      .def_readwrite("accel_bias_std_m_s2", &EkfSettings::accel_bias_std_m_s2)
      .def_readwrite("imu_timeout_s", &EkfSettings::imu_timeout_s)
      .def_readwrite("dvl_scale_factor_std", &EkfSettings::dvl_scale_factor_std,
                     "Initial 1-sigma of the DVL scale factor s (0.01 = 1 %; 0: not estimated).")
      .def_readwrite("dvl_scale_factor_walk_1_s_sqrtHz", &EkfSettings::dvl_scale_factor_walk_1_s_sqrtHz,
                     "Random walk density of s, 1/sqrt(s) (>= 0).")
      .def_readwrite("heading_bias_std_rad", &EkfSettings::heading_bias_std_rad,
                     "Initial 1-sigma of the AHRS / compass heading bias, rad (0: not estimated).")
      .def_readwrite("heading_bias_walk_rad_s_sqrtHz", &EkfSettings::heading_bias_walk_rad_s_sqrtHz,
                     "Random walk density of the heading bias, rad/s/sqrt(Hz) (>= 0).")
      .def_readwrite("depth_bias_std_m", &EkfSettings::depth_bias_std_m,
                     "Initial 1-sigma of the depth sensor's offset, m (0: not estimated).")
      .def_readwrite("depth_bias_walk_m_s_sqrtHz", &EkfSettings::depth_bias_walk_m_s_sqrtHz,
                     "Random walk density of the depth offset, m/s/sqrt(Hz) (>= 0).")
      .def_readwrite("heading_std_includes_bias", &EkfSettings::heading_std_includes_bias,
                     "The reported yaw sigma is the whole budget, bias included: the filter fuses "
                     "sqrt(sigma^2 - heading_bias_std_rad^2) (floored at sigma/10).")
      .def_readwrite("gravity_m_s2", &EkfSettings::gravity_m_s2)
      .def_readwrite("water_density_kg_m3", &EkfSettings::water_density_kg_m3)
      .def_readwrite("atmospheric_pressure_Pa", &EkfSettings::atmospheric_pressure_Pa)
      .def_readwrite("gating", &EkfSettings::gating, "Mahalanobis gate on every update.")
      .def_readwrite("gate_probability", &EkfSettings::gate_probability, "Chi-square quantile, (0, 1).")
      .def_readwrite("replay", &EkfSettings::replay, "Fuse late measurements by rewind and replay.")
      .def_readwrite("history_length", &EkfSettings::history_length, "IMU samples kept for replay.")
      .def_readwrite("measurement_history_length", &EkfSettings::measurement_history_length)
      .def_readonly("imu_mount", &EkfSettings::imu_mount)
      .def_readwrite("imu_calibration", &EkfSettings::imu_calibration,
                     "The IMU's ReadingCalibration: gyro_bias_rad_s and accel_bias_m_s2 (sensor frame) "
                     "subtracted from every sample.")
      .def("set_imu_mount",
           [](EkfSettings& s, const py::object& position_m, const py::object& rpy_rad) {
             s.imu_mount = Pose::from_rpy(py_args::vector<3>(position_m, "position_m"),
                                          py_args::vector<3>(rpy_rad, "rpy_rad"));
           },
           py::arg("position_m"), py::arg("rpy_rad") = py::make_tuple(0.0, 0.0, 0.0))
      .def_property("datum",
                    [](const EkfSettings& s) -> py::object {
                      if (!s.datum) return py::none();
                      return py::cast(Vector3(s.datum->lat_deg, s.datum->lon_deg, s.datum->h_m));
                    },
                    [](EkfSettings& s, const py::object& d) {
                      if (d.is_none()) {
                        s.datum.reset();
                        return;
                      }
                      const Vector3 v = py_args::vector<3>(d, "datum");
                      s.datum = GeodeticPosition{v(0), v(1), v(2)};
                    },
                    "None or (3,) lat_deg, lon_deg, h_m of the local NED datum.")
      .def("sensor",
           [](EkfSettings& s, const py::object& which) -> NavSensorSettings& {
             return s.sensor(sensor_arg(which));
           },
           py::arg("sensor"), py::return_value_policy::reference_internal,
           "The settings of a sensor slot (NavSensor or its name), editable in place.")
      .def("validate", &EkfSettings::validate)
      .def_static("from_vehicle", &EkfSettings::from_vehicle, py::arg("vehicle"),
                  "Mounts, IMU figures and the DVL scale / AHRS heading bias / depth offset 1-sigma (each "
                  "sensor's preset, then its specs, as the simulator reads them) from a vehicle's sensors list.")
      .def_static("preset", &EkfSettings::preset, py::arg("name"),
                  "IMU presets, the same units as ImuSettings.preset: 'mems' (Xsens MTi-630 class, the defaults) or 'tactical' (Honeywell HG1700 class: ARW 0.125 deg/sqrt(h), gyro bias 1 deg/h).");

  py::class_<EkfInitialState> init(m, "EkfInitialState", "A known initial state for Ekf.initialise.");
  init.def(py::init([](double time_s, const py::object& p, const py::object& v, const py::object& q,
                       const py::object& ps, const py::object& vs, const py::object& as) {
             EkfInitialState s;
             s.time_s = time_s;
             s.position_m = py_args::vector<3>(p, "position_m");
             s.velocity_m_s = py_args::vector<3>(v, "velocity_m_s");
             s.orientation = quaternion_arg(q, "quaternion_wxyz");
             s.position_std_m = py_args::vector<3>(ps, "position_std_m");
             s.velocity_std_m_s = py_args::vector<3>(vs, "velocity_std_m_s");
             s.attitude_std_rad = py_args::vector<3>(as, "attitude_std_rad");
             return s;
           }),
           py::arg("time_s") = 0.0, py::arg("position_m") = py::make_tuple(0.0, 0.0, 0.0),
           py::arg("velocity_m_s") = py::make_tuple(0.0, 0.0, 0.0),
           py::arg("quaternion_wxyz") = py::make_tuple(1.0, 0.0, 0.0, 0.0),
           py::arg("position_std_m") = py::make_tuple(1.0, 1.0, 1.0),
           py::arg("velocity_std_m_s") = py::make_tuple(0.1, 0.1, 0.1),
           py::arg("attitude_std_rad") = py::make_tuple(0.02, 0.02, 0.02))
      .def_readwrite("time_s", &EkfInitialState::time_s)
      .def_property("quaternion_wxyz", [](const EkfInitialState& s) { return wxyz(s.orientation); },
                    [](EkfInitialState& s, const py::object& q) {
                      s.orientation = quaternion_arg(q, "quaternion_wxyz");
                    },
                    "(4,) body → NED (w, x, y, z).");
  vec3_property(init, "position_m", &EkfInitialState::position_m, "(3,) CG, NED, m.");
  vec3_property(init, "velocity_m_s", &EkfInitialState::velocity_m_s, "(3,) CG, NED, m/s.");
  vec3_property(init, "gyro_bias_rad_s", &EkfInitialState::gyro_bias_rad_s, "(3,) body, rad/s.");
  vec3_property(init, "accel_bias_m_s2", &EkfInitialState::accel_bias_m_s2, "(3,) body, m/s².");
  init.def_readwrite("dvl_scale_factor", &EkfInitialState::dvl_scale_factor,
                     "DVL scale factor s (1-sigma: EkfSettings.dvl_scale_factor_std).")
      .def_readwrite("heading_bias_rad", &EkfInitialState::heading_bias_rad, "Heading bias, rad.")
      .def_readwrite("depth_bias_m", &EkfInitialState::depth_bias_m, "Depth sensor offset, m.");
  vec3_property(init, "position_std_m", &EkfInitialState::position_std_m, "(3,) 1-sigma, m.");
  vec3_property(init, "velocity_std_m_s", &EkfInitialState::velocity_std_m_s, "(3,) 1-sigma, m/s.");
  vec3_property(init, "attitude_std_rad", &EkfInitialState::attitude_std_rad, "(3,) 1-sigma, rad.");

  py::class_<UpdateResult>(m, "UpdateResult", "Outcome of one predict or update.")
      .def_readonly("status", &UpdateResult::status)
      .def_property_readonly("reason", [](const UpdateResult& r) { return std::string(r.reason); })
      .def_readonly("dimension", &UpdateResult::dimension, "Rows fused after mask and validity.")
      .def_readonly("mahalanobis_sq", &UpdateResult::mahalanobis_sq, "rᵀ S⁻¹ r (NIS).")
      .def_readonly("gate", &UpdateResult::gate, "Chi-square threshold compared with.")
      .def_readonly("replayed", &UpdateResult::replayed, "Late, fused by rewind and replay.")
      .def("__bool__", [](const UpdateResult& r) { return r.status == Status::ok; })
      .def("__repr__", [](const UpdateResult& r) {
        return std::string("UpdateResult(") + to_string(r.status) +
               (r.reason[0] ? std::string(": ") + r.reason : std::string()) + ")";
      });

  py::class_<SensorHealth>(m, "SensorHealth", "Counters and health of one aiding sensor.")
      .def_readonly("accepted", &SensorHealth::accepted)
      .def_readonly("rejected_gate", &SensorHealth::rejected_gate)
      .def_readonly("rejected_invalid", &SensorHealth::rejected_invalid)
      .def_readonly("rejected_late", &SensorHealth::rejected_late)
      .def_readonly("rejected_other", &SensorHealth::rejected_other)
      .def_readonly("replayed", &SensorHealth::replayed)
      .def_readonly("last_accepted_time_s", &SensorHealth::last_accepted_time_s)
      .def_readonly("last_nis", &SensorHealth::last_nis)
      .def_readonly("healthy", &SensorHealth::healthy);

  // ---- the filter ---------------------------------------------------------------------------------
  py::class_<Ekf>(m, "Ekf", R"doc(
Error-state EKF: nominal p, v (NED, CG), q (body → NED), gyro and accelerometer biases (body), the
DVL scale factor, the AHRS heading bias and the depth offset; 18-dim error state (δp, δv, δθ local,
δb_g, δb_a, δs, δb_ψ, δb_d). predict() integrates an IMU sample; update_*() fuse DVL,
depth (pressure), GPS, attitude, heading and position fixes with their mounts, masks, a chi-square
gate and late-measurement replay. Every predict / update returns an UpdateResult (status, reason).
The equations are in cpp/include/mvp/navigation/ekf.hpp.

Ekf(settings=EkfSettings())
)doc")
      .def(py::init<const EkfSettings&>(), py::arg("settings") = EkfSettings{}, R"doc(An EKF.

Parameters
----------
settings : EkfSettings, optional
    Noise densities, initial uncertainties, gates, mounts (validated: ConfigError naming the field).
)doc")
      .def("initialise", &Ekf::initialise, py::arg("initial"), R"doc(Start from a known state.

Parameters
----------
initial : EkfInitialState
    Position (NED m), velocity, attitude, biases and their uncertainties.
)doc")
      .def("initialise_from_gps", &Ekf::initialise_from_gps, py::arg("fix"), py::arg("attitude"),
           py::arg("velocity_std_m_s") = 0.2,
           R"doc(Start at rest at the surface from a GPS fix and an attitude.

Parameters
----------
fix : GpsFix
    Sets the datum to the fix if none is set.
attitude : AttitudeMeasurement
    AHRS roll, pitch, yaw.
velocity_std_m_s : float
    Initial velocity uncertainty, m/s.

Returns
-------
UpdateResult
    status, reason.
)doc")
      .def_property_readonly("initialised", &Ekf::initialised)
      .def("predict", &Ekf::predict, py::arg("imu"), R"doc(Integrate one IMU sample to its time.

Parameters
----------
imu : ImuSample
    time_s, angular_rate_rad_s (3,) and specific_force_m_s2 (3,), IMU frame.

Returns
-------
UpdateResult
    status, reason.
)doc")
      .def("predict_many",
           [](Ekf& e, const py::object& time_s, const py::object& rates, const py::object& forces) {
             const Eigen::VectorXd t = py_args::dynamic_vector(time_s, "time_s");
             auto w = py_args::as_array(rates, "angular_rate_rad_s");
             auto f = py_args::as_array(forces, "specific_force_m_s2");
             const py::ssize_t n = t.size();
             if (w.ndim() != 2 || w.shape(0) != n || w.shape(1) != 3)
               throw InputError("angular_rate_rad_s", "shape " + py_args::shape_text(w),
                                "expected shape (" + std::to_string(n) + ", 3)");
             if (f.ndim() != 2 || f.shape(0) != n || f.shape(1) != 3)
               throw InputError("specific_force_m_s2", "shape " + py_args::shape_text(f),
                                "expected shape (" + std::to_string(n) + ", 3)");
             int ok = 0;
             for (py::ssize_t i = 0; i < n; ++i) {
               ImuSample s;
               s.time_s = t(i);
               s.angular_rate_rad_s = Vector3(w.at(i, 0), w.at(i, 1), w.at(i, 2));
               s.specific_force_m_s2 = Vector3(f.at(i, 0), f.at(i, 1), f.at(i, 2));
               ok += e.predict(s).status == Status::ok;
             }
             return ok;
           },
           py::arg("time_s"), py::arg("angular_rate_rad_s"), py::arg("specific_force_m_s2"),
           R"doc(predict() over many IMU samples.

Parameters
----------
time_s : array_like, shape (N,)
    s.
angular_rate_rad_s : array_like, shape (N, 3)
    rad/s, IMU frame.
specific_force_m_s2 : array_like, shape (N, 3)
    m/s², IMU frame.

Returns
-------
int
    How many predictions were ok.
)doc")
      .def("update_dvl", &Ekf::update_dvl, py::arg("m"), R"doc(Fuse a dvl measurement (late ones replayed).

Parameters
----------
m : DvlMeasurement
    bottom velocity, DVL frame, m/s.

Returns
-------
UpdateResult
    status (ok, rejected by the gate or the mask, fallback) and reason.
)doc")
      .def("update_depth", &Ekf::update_depth, py::arg("m"), R"doc(Fuse a depth measurement (late ones replayed).

Parameters
----------
m : DepthMeasurement
    pressure or depth.

Returns
-------
UpdateResult
    status (ok, rejected by the gate or the mask, fallback) and reason.
)doc")
      .def("update_gps", &Ekf::update_gps, py::arg("m"), R"doc(Fuse a gps measurement (late ones replayed).

Parameters
----------
m : GpsFix
    latitude, longitude, height and their uncertainty.

Returns
-------
UpdateResult
    status (ok, rejected by the gate or the mask, fallback) and reason.
)doc")
      .def("update_attitude", &Ekf::update_attitude, py::arg("m"), R"doc(Fuse a attitude measurement (late ones replayed).

Parameters
----------
m : AttitudeMeasurement
    roll, pitch, yaw, rad.

Returns
-------
UpdateResult
    status (ok, rejected by the gate or the mask, fallback) and reason.
)doc")
      .def("update_heading", &Ekf::update_heading, py::arg("m"), R"doc(Fuse a heading measurement (late ones replayed).

Parameters
----------
m : HeadingMeasurement
    yaw, rad.

Returns
-------
UpdateResult
    status (ok, rejected by the gate or the mask, fallback) and reason.
)doc")
      .def("update_position", &Ekf::update_position, py::arg("m"), R"doc(Fuse a position measurement (late ones replayed).

Parameters
----------
m : PositionFix
    NED or geodetic position and covariance.

Returns
-------
UpdateResult
    status (ok, rejected by the gate or the mask, fallback) and reason.
)doc")
      .def_property_readonly("time_s", &Ekf::time_s, "Filter time (of the last IMU sample), s.")
      .def_property_readonly("position", [](const Ekf& e) { return Vector3(e.position()); },
                             "(3,) CG position, NED, m.")
      .def_property_readonly("velocity", [](const Ekf& e) { return Vector3(e.velocity()); },
                             "(3,) CG velocity, NED, m/s.")
      .def_property_readonly("quaternion_wxyz", [](const Ekf& e) { return wxyz(e.orientation()); },
                             "(4,) body → NED (w, x, y, z).")
      .def_property_readonly("rpy", &Ekf::rpy, "(3,) ZYX roll, pitch, yaw, rad.")
      .def_property_readonly("gyro_bias", [](const Ekf& e) { return Vector3(e.gyro_bias()); },
                             "(3,) body, rad/s.")
      .def_property_readonly("accel_bias", [](const Ekf& e) { return Vector3(e.accel_bias()); },
                             "(3,) body, m/s².")
      .def_property_readonly("dvl_scale_factor", &Ekf::dvl_scale_factor,
                             "Estimated DVL scale factor s (the DVL reads (1 + s) times the truth).")
      .def_property_readonly("dvl_scale_factor_std", &Ekf::dvl_scale_factor_std, "1-sigma of s.")
      .def_property_readonly("heading_bias", &Ekf::heading_bias,
                             "Estimated heading bias of the AHRS / compass (added to its yaw), rad.")
      .def_property_readonly("heading_bias_std", &Ekf::heading_bias_std, "1-sigma of the heading bias, rad.")
      .def_property_readonly("depth_bias", &Ekf::depth_bias,
                             "Estimated depth sensor offset (added to its depth), m.")
      .def_property_readonly("depth_bias_std", &Ekf::depth_bias_std, "1-sigma of the depth offset, m.")
      .def_property_readonly("angular_rate", [](const Ekf& e) { return Vector3(e.angular_rate()); },
                             "(3,) bias-corrected body rate of the last IMU sample, rad/s.")
      .def_property_readonly("covariance", [](const Ekf& e) { return NavErrorMatrix(e.covariance()); },
                             "(18, 18) error-state covariance, blocks δp δv δθ δb_g δb_a (3 each), "
                             "then δs (DVL scale), δb_ψ (heading bias, rad), δb_d (depth offset, m).")
      .def_property_readonly("state12", &Ekf::state12,
                             "(12,) x y z roll pitch yaw (NED, rad) and u v w p q r (body).")
      .def("health", [](const Ekf& e, const py::object& which) { return e.health(sensor_arg(which)); },
           py::arg("sensor"), R"doc(A sensor's health at the filter time.

Parameters
----------
sensor : NavSensor or str

Returns
-------
SensorHealth
)doc")
      .def("imu_healthy", &Ekf::imu_healthy, py::arg("now_s"), R"doc(Whether IMU samples arrive.

Parameters
----------
now_s : float
    s.

Returns
-------
bool
)doc")
      .def("gate", &Ekf::gate, py::arg("dimension"), R"doc(The chi-square gate.

Parameters
----------
dimension : int
    Rows of the measurement, 1..3.

Returns
-------
float
    NIS threshold.
)doc")
      .def_property_readonly("replay_horizon_s", &Ekf::replay_horizon_s,
                             "Earliest stamp a late measurement may carry, s.")
      .def_property_readonly("datum",
                             [](const Ekf& e) -> py::object {
                               if (!e.local_ned()) return py::none();
                               const auto& d = e.local_ned()->datum();
                               return py::cast(Vector3(d.lat_deg, d.lon_deg, d.h_m));
                             },
                             "None or (3,) lat_deg, lon_deg, h_m of the datum in use.")
      .def_property_readonly("settings", &Ekf::settings, py::return_value_policy::copy);
}
