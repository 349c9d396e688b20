// Vehicle config: ALPHA's URDF poses converted to FRD about the CG, round trip, strict errors.
#include <gtest/gtest.h>

#include <string>

#include "mvp/config/vehicle_yaml.hpp"

namespace mvp {
namespace {

const std::string kSource = MVP_SOURCE_DIR;

Vector3 body_direction(const ThrusterConfig& t) { return t.direction(); }

TEST(VehicleYaml, AlphaPosesConvertToFrdAboutTheCg) {
  const Vehicle v = load_vehicle(kSource + "/examples/alpha/vehicle.yaml");
  ASSERT_EQ(v.thrusters.size(), 4u);
  // base_link is z-up; the CG link is at (0.100, 0, 0.10) rolled by π. In FRD about the CG:
  // p_body = Rx(π)ᵀ (p_base − (0.100, 0, 0.10)), i.e. x − 0.1, −y, −(z − 0.1).
  struct Expect {
    const char* name;
    Vector3 position;
    Vector3 direction;
  } expected[] = {
      {"surge", Vector3(-0.654, 0.0, 0.0), Vector3::UnitX()},
      {"heave_bow", Vector3(0.38735, 0.0, 0.011), Vector3::UnitZ()},
      {"heave_stern", Vector3(-0.38045, 0.0, 0.011), Vector3::UnitZ()},
      {"sway_bow", Vector3(0.47635, 0.0, -0.005), -Vector3::UnitY()},
  };
  for (const auto& e : expected) {
    const ThrusterConfig* t = v.find_thruster(e.name);
    ASSERT_NE(t, nullptr) << e.name;
    EXPECT_LT((t->pose.position_m - e.position).norm(), 1e-12) << e.name;
    EXPECT_LT((body_direction(*t) - e.direction).norm(), 1e-12) << e.name;
  }
}

TEST(VehicleYaml, AlphaWarnsThatReverseHeaveIsBeyondTheCurve) {
  const Vehicle v = load_vehicle(kSource + "/examples/alpha/vehicle.yaml");
  ASSERT_EQ(v.warnings.size(), 2u);
  EXPECT_EQ(v.warnings[0].path, "thrusters[2].limits_N.min");
  EXPECT_EQ(v.warnings[0].value, "-40");
  EXPECT_NE(v.warnings[0].expected.find("-36.4051 N at u = -0.889784"), std::string::npos);
  const ThrusterConfig* heave = v.find_thruster("heave_bow");
  EXPECT_NEAR(heave->effective_limits_N.min, -36.405, 1e-3);
  EXPECT_EQ(heave->effective_limits_N.max, 40.0);
  EXPECT_EQ(heave->limits_N.min, -40.0);
}

TEST(VehicleYaml, EveryExampleRoundTripsExactly) {
  for (const char* name : {"alpha", "articulated_auv", "bluerov2_heavy"}) {
    const Vehicle v = load_vehicle(kSource + "/examples/" + name + "/vehicle.yaml");
    const std::string text = vehicle_to_yaml(v);
    const Vehicle again = load_vehicle_from_string(text);
    EXPECT_TRUE(again == v) << name;
    EXPECT_EQ(vehicle_to_yaml(again), text) << name;
    EXPECT_EQ(again.warnings, v.warnings) << name;
  }
}

TEST(VehicleYaml, ArticulatedThrusterKeepsItsServo) {
  const Vehicle v = load_vehicle(kSource + "/examples/articulated_auv/vehicle.yaml");
  EXPECT_EQ(v.num_fixed(), 2);
  EXPECT_EQ(v.num_articulated(), 2);
  EXPECT_EQ(v.num_allocation_columns(), 6);
  for (const auto& t : v.thrusters) {
    if (t.kind != ThrusterKind::articulated) continue;
    ASSERT_TRUE(t.articulation.has_value());
    EXPECT_FALSE(t.articulation->reversible);
    EXPECT_DOUBLE_EQ(t.articulation->speed_rad_s, 1.0);
    EXPECT_DOUBLE_EQ(t.limits_N.min, 0.0);
    EXPECT_DOUBLE_EQ(t.limits_N.max, 25.0);
    // Tilts about body y.
    EXPECT_LT((t.pose.rotation() * t.articulation->axis - Vector3::UnitY()).norm(), 1e-12);
  }
}

TEST(VehicleYaml, ReportsEveryErrorAtOnce) {
  const std::string yaml = R"(
name: broken
body: {mass_kg: -1, inertia_kg_m2: [1, 1, 1], cb_m: [0, 0, 0], volume_m3: 0.03,
       hull: {shape: cylinder, length_m: 1, diameter_m: 0.2}}
hydrodynamics: {added_mass: [1, 1, 1, 1, 1, 1], linear_damping: [1, 1, 1, 1, 1, 1],
                quadratic_damping: [1, 1, 1, 1, 1, 1]}
thrusters:
  - {name: a, kind: fixed, pose: {position_m: [0, 0, 0], rpy_rad: [0, 0, 0]},
     thrust_curve: {coefficients: [0, 10]}, limits_N: {min: 5, max: -5}}
  - {name: b, kind: sideways, pose: {position_m: [0, 0], rpy_rad: [0, 0, 0]},
     thrust_curve: {coefficients: [0, 10]}, limits_N: {min: -5, max: 5}, colour: red}
)";
  try {
    load_vehicle_from_string(yaml);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    std::vector<std::string> lines;
    for (const auto& issue : e.issues()) lines.push_back(issue.to_string());
    auto has = [&](const std::string& s) {
      for (const auto& l : lines)
        if (l.find(s) != std::string::npos) return true;
      return false;
    };
    EXPECT_TRUE(has("body.mass_kg = -1: must be > 0"));
    EXPECT_TRUE(has("thrusters[0].limits_N.max = -5: must be > thrusters[0].limits_N.min (5)"));
    EXPECT_TRUE(has("thrusters[1].kind = sideways: expected fixed or articulated"));
    EXPECT_TRUE(has("thrusters[1].pose.position_m = [0, 0]: expected a list of 3 numbers"));
    EXPECT_TRUE(has("thrusters[1].colour = red: unknown key"));
    EXPECT_EQ(lines.size(), 5u) << e.what();
  }
}

TEST(VehicleYaml, UnreadableFileNamesIt) {
  try {
    load_vehicle("/nonexistent/vehicle.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "file = /nonexistent/vehicle.yaml: cannot be opened for reading");
  }
}

TEST(VehicleYaml, PiecewiseThrustCurveLoadsAndRoundTrips) {
  const std::string head = R"(
name: pieces
body: {mass_kg: 10, inertia_kg_m2: [1, 1, 1], cb_m: [0, 0, 0], volume_m3: 0.01,
       hull: {shape: cylinder, length_m: 1, diameter_m: 0.2}}
hydrodynamics: {added_mass: [1, 1, 1, 1, 1, 1], linear_damping: [1, 1, 1, 1, 1, 1],
                quadratic_damping: [1, 1, 1, 1, 1, 1]}
thrusters:
  - name: a
    kind: fixed
    pose: {position_m: [0, 0, 0], rpy_rad: [0, 0, 0]}
    limits_N: {min: -20, max: 30}
    thrust_curve:
      dead_band: [-0.05, 0.05]
      reverse: [0, 30, 10]
      forward:
        knots: [0.05, 0.6, 1]
)";
  const Vehicle v = load_vehicle_from_string(head + "        bernstein: [[0.5, 3, 20], [20, 30, 40]]\n");
  const ThrustCurveShape& s = v.thrusters[0].thrust_curve.shapes[0];
  EXPECT_EQ(s.forward_pieces.knots, (std::vector<double>{0.05, 0.6, 1.0}));
  ASSERT_EQ(s.forward_pieces.bernstein.size(), 2u);
  EXPECT_EQ(s.forward_pieces.bernstein[1], (std::vector<double>{20.0, 30.0, 40.0}));
  EXPECT_EQ(s.reverse, (std::vector<double>{0.0, 30.0, 10.0}));
  const std::string text = vehicle_to_yaml(v);
  const Vehicle again = load_vehicle_from_string(text);
  EXPECT_TRUE(again == v) << text;
  EXPECT_EQ(vehicle_to_yaml(again), text);
  // Strict: an unknown key inside the pieces, and pieces that do not join.
  try {
    load_vehicle_from_string(head + "        bernstein: [[0.5, 3, 20], [21, 30, 40]]\n        degree: 2\n");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("thrusters[0].thrust_curve.forward.degree = 2: unknown key"), std::string::npos) << what;
  }
  try {
    load_vehicle_from_string(head + "        bernstein: [[0.5, 3, 20], [21, 30, 40]]\n");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("thrusters[0].thrust_curve.forward.bernstein[1][0] = 21: the pieces must join"),
              std::string::npos) << what;
  }
}

TEST(VehicleYaml, CurrentTablesLoadRoundTripAndAreStrict) {
  const std::string head = R"(
name: power
body: {mass_kg: 10, inertia_kg_m2: [1, 1, 1], cb_m: [0, 0, 0], volume_m3: 0.01,
       hull: {shape: cylinder, length_m: 1, diameter_m: 0.2}}
hydrodynamics: {added_mass: [1, 1, 1, 1, 1, 1], linear_damping: [1, 1, 1, 1, 1, 1],
                quadratic_damping: [1, 1, 1, 1, 1, 1]}
thrusters:
  - name: a
    kind: fixed
    pose: {position_m: [0, 0, 0], rpy_rad: [0, 0, 0]}
    limits_N: {min: -20, max: 20}
    thrust_curve:
)";
  const std::string table = R"(      voltage_table:
        - {voltage_V: 12, coefficients: [0, 20], current: {command: [-1, 0, 1], current_A: [17, 0, 17]}}
        - {voltage_V: 16, coefficients: [0, 25], current: {command: [-1, 0, 0.5, 1], current_A: [24, 0, 6, 24]}}
)";
  const Vehicle v = load_vehicle_from_string(head + table);
  const ThrustCurveSpec& spec = v.thrusters[0].thrust_curve;
  ASSERT_EQ(spec.shapes.size(), 2u);
  EXPECT_EQ(spec.shapes[1].current.command, (std::vector<double>{-1.0, 0.0, 0.5, 1.0}));
  EXPECT_EQ(spec.shapes[1].current.current_A, (std::vector<double>{24.0, 0.0, 6.0, 24.0}));
  ThrustCurve curve(spec);
  ASSERT_EQ(curve.set_voltage(14.0), Status::ok);
  EXPECT_NEAR(curve.current_A(0.5), 0.5 * (8.5 + 6.0), 1e-12);
  const std::string text = vehicle_to_yaml(v);
  const Vehicle again = load_vehicle_from_string(text);
  EXPECT_TRUE(again == v) << text;
  EXPECT_EQ(vehicle_to_yaml(again), text);
  auto error = [&](const std::string& body) {
    try {
      load_vehicle_from_string(head + body);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string what = error("      coefficients: [0, 20]\n      voltage_V: 16\n"
                           "      current: {command: [-1, 1], current_A: [24, -3]}\n");
  EXPECT_NE(what.find("thrusters[0].thrust_curve.current.current_A[1] = -3: a finite current >= 0 A"),
            std::string::npos) << what;
  what = error("      coefficients: [0, 20]\n      current: {command: [-1, 1], amps: [24, 24]}\n");
  EXPECT_NE(what.find("thrusters[0].thrust_curve.current.amps = [24, 24]: unknown key"),
            std::string::npos) << what;
  EXPECT_NE(what.find("thrusters[0].thrust_curve.current.current_A = (missing)"), std::string::npos)
      << what;
  what = error("      coefficients: [0, 20]\n      current: {command: [1, -1], current_A: [24, 24]}\n");
  EXPECT_NE(what.find("thrusters[0].thrust_curve.current.command[1] = -1: finite commands, strictly "
                      "increasing"),
            std::string::npos) << what;
  what = error("      current: {command: [-1, 1], current_A: [24, 24]}\n" + table);
  EXPECT_NE(what.find("thrusters[0].thrust_curve.current"), std::string::npos) << what;
  EXPECT_NE(what.find("not beside voltage_table"), std::string::npos) << what;
}

// A one-thruster vehicle up to its sensor list, which a test fills.
const std::string kUpToSensors = R"(name: t
body: {mass_kg: 10, inertia_kg_m2: [1, 1, 1], cb_m: [0, 0, 0], volume_m3: 0.01,
       hull: {shape: cylinder, length_m: 1, diameter_m: 0.2}}
hydrodynamics: {added_mass: [1, 1, 1, 1, 1, 1], linear_damping: [1, 1, 1, 1, 1, 1],
                quadratic_damping: [1, 1, 1, 1, 1, 1]}
thrusters:
  - {name: a, kind: fixed, pose: {position_m: [0, 0, 0], rpy_rad: [0, 0, 0]},
     thrust_curve: {coefficients: [0, 10]}, limits_N: {min: -5, max: 5}}
sensors:
)";

// A camera sensor: intrinsics and distortion in its specs, the optical frame's pose as its mount.
const std::string kCameraHead = kUpToSensors + R"(  - name: camera
    type: camera
    mount: {position_m: [0.3, 0.0, 0.15], rpy_rad: [0.0, 0.0, 1.5707963267948966]}
    rate_Hz: 0.5
)";

TEST(VehicleYaml, CameraSensorLoadsItsIntrinsicsAndRoundTrips) {
  const Vehicle v = load_vehicle_from_string(
      kCameraHead + "    specs: {width_px: 480, height_px: 360, fx_px: 380, fy_px: 381, cx_px: 239.5, "
                    "cy_px: 179.5, k1: -0.12, p2: 0.001}\n");
  ASSERT_EQ(v.sensors.size(), 1u);
  const SensorConfig& c = v.sensors[0];
  EXPECT_EQ(c.type, SensorType::camera);
  auto spec = [&](const std::string& n) {
    for (const auto& kv : c.specs)
      if (kv.first == n) return kv.second;
    return -999.0;
  };
  EXPECT_EQ(spec("width_px"), 480.0);
  EXPECT_EQ(spec("fy_px"), 381.0);
  EXPECT_EQ(spec("k1"), -0.12);  // distortion may be negative
  EXPECT_EQ(spec("k2"), -999.0);  // not given: absent (0 for the tools)
  // Optical axis (camera z) along body z (down), camera x along body y (starboard).
  const Matrix3 r = c.mount.orientation.toRotationMatrix();
  EXPECT_NEAR(r(2, 2), 1.0, 1e-12);
  EXPECT_NEAR(r(1, 0), 1.0, 1e-12);
  EXPECT_EQ(load_vehicle_from_string(vehicle_to_yaml(v)), v);
}

TEST(VehicleYaml, CameraWithoutIntrinsicsNamesWhatIsMissing) {
  auto first_error = [](const std::string& yaml) {
    try {
      load_vehicle_from_string(yaml);
    } catch (const ConfigError& e) {
      return e.issues().front().to_string();
    }
    return std::string("no error");
  };
  EXPECT_EQ(first_error(kCameraHead + "    specs: {width_px: 480, height_px: 360, fy_px: 380, cx_px: 239.5, cy_px: 179.5}\n"),
            "sensors[0].specs.fx_px = (missing): a camera needs its image size and intrinsics "
            "(width_px, height_px, fx_px, fy_px, cx_px, cy_px)");
  EXPECT_EQ(first_error(kCameraHead + "    specs: {width_px: 480.5, height_px: 360, fx_px: 380, fy_px: 380, cx_px: 239.5, cy_px: 179.5}\n"),
            "sensors[0].specs.width_px = 480.5: must be a whole number of px >= 1");
  EXPECT_EQ(first_error(kCameraHead + "    specs: {width_px: 480, height_px: 360, fx_px: -1, fy_px: 380, cx_px: 239.5, cy_px: 179.5}\n"),
            "sensors[0].specs.fx_px = -1: must be >= 0 and finite");
  EXPECT_EQ(first_error(kCameraHead + "    specs: {width_px: 480, height_px: 360, fx_px: 0, fy_px: 380, cx_px: 239.5, cy_px: 179.5}\n"),
            "sensors[0].specs.fx_px = 0: must be > 0");
}

// A vehicle with a DVL, a depth sensor and an IMU, each entry ending where a test adds keys.
const std::string kReadingHead = kUpToSensors + R"(  - {name: imu, type: imu, mount: {position_m: [0, 0, 0]}, rate_Hz: 100}
  - name: dvl
    type: dvl
    mount: {position_m: [-0.3, 0.0, 0.08], rpy_rad: [0.0, 0.0, 0.7]}
    rate_Hz: 5
)";
const std::string kDepthEntry = R"(  - name: depth
    type: depth
    mount: {position_m: [-0.45, 0.0, 0.0]}
    rate_Hz: 10
)";

std::string first_error(const std::string& yaml) {
  try {
    load_vehicle_from_string(yaml);
  } catch (const ConfigError& e) {
    return e.issues().front().to_string();
  }
  return "no error";
}

TEST(VehicleYaml, ReadingCalibrationLoadsDefaultsToNoneAndRoundTrips) {
  const Vehicle plain = load_vehicle_from_string(kReadingHead + kDepthEntry);
  for (const SensorConfig& c : plain.sensors) {
    EXPECT_TRUE(c.calibration.is_default()) << c.name;
    EXPECT_EQ(c.calibration.scale_factor, 1.0);
  }
  // Without a calibration the file is written as before (no key).
  EXPECT_EQ(vehicle_to_yaml(plain).find("calibration"), std::string::npos);
  const Vehicle v = load_vehicle_from_string(
      kReadingHead + "    calibration: {scale_factor: 1.0101, time_offset_s: 0.1523}\n" + kDepthEntry +
      "    calibration: {zero_offset_m: -0.2017}\n");
  ASSERT_EQ(v.sensors.size(), 3u);
  EXPECT_EQ(v.sensors[1].calibration.scale_factor, 1.0101);
  EXPECT_EQ(v.sensors[1].calibration.time_offset_s, 0.1523);
  EXPECT_EQ(v.sensors[1].calibration.zero_offset_m, 0.0);
  EXPECT_EQ(v.sensors[2].calibration.zero_offset_m, -0.2017);
  EXPECT_EQ(v.sensors[2].calibration.scale_factor, 1.0);
  EXPECT_FALSE(v == plain);
  const std::string text = vehicle_to_yaml(v);
  EXPECT_NE(text.find("calibration: {scale_factor: 1.0101, time_offset_s: 0.1523}"), std::string::npos) << text;
  EXPECT_NE(text.find("calibration: {zero_offset_m: -0.2017}"), std::string::npos) << text;
  const Vehicle again = load_vehicle_from_string(text);
  EXPECT_TRUE(again == v);
  EXPECT_EQ(vehicle_to_yaml(again), text);
}

TEST(VehicleYaml, ReadingCalibrationRejectsBadValuesNamingFieldExpectedAndReceived) {
  const std::string dvl = kReadingHead + "    calibration: ";
  EXPECT_EQ(first_error(dvl + "{scale_factor: 2.0}\n"),
            "sensors[1].calibration.scale_factor = 2: must be finite and in [0.5, 1.5]");
  EXPECT_EQ(first_error(dvl + "{scale_factor: 0}\n"),
            "sensors[1].calibration.scale_factor = 0: must be finite and in [0.5, 1.5]");
  EXPECT_EQ(first_error(dvl + "{time_offset_s: .nan}\n").rfind(
                "sensors[1].calibration.time_offset_s = .nan: expected a number", 0), 0u);
  EXPECT_EQ(first_error(dvl + "{time_offset_s: -1.5}\n"),
            "sensors[1].calibration.time_offset_s = -1.5: must be finite and in [-1, 1] s");
  // A key of another type (the depth zero on a DVL), a value that is not a number, not a mapping.
  EXPECT_EQ(first_error(dvl + "{zero_offset_m: 0.2}\n").rfind(
                "sensors[1].calibration.zero_offset_m = 0.2: unknown key (expected one of: ", 0), 0u);
  EXPECT_EQ(first_error(dvl + "{scale_factor: fast}\n").rfind("sensors[1].calibration.scale_factor = fast", 0), 0u);
  EXPECT_EQ(first_error(dvl + "1.01\n").rfind("sensors[1].calibration = 1.01: expected a mapping", 0), 0u);
  EXPECT_EQ(first_error(kReadingHead + kDepthEntry + "    calibration: {zero_offset_m: 12}\n"),
            "sensors[2].calibration.zero_offset_m = 12: must be finite and in [-10, 10] m");
  // The IMU is the clock the others are against: it takes none.
  const std::string imu_with =
      kUpToSensors + "  - {name: imu, type: imu, mount: {position_m: [0, 0, 0]}, rate_Hz: 100, calibration: {time_offset_s: 0.1}}\n";
  const std::string imu_error = first_error(imu_with);
  EXPECT_EQ(imu_error.rfind("sensors[0].calibration.time_offset_s = 0.1: unknown key (expected one of: ", 0), 0u)
      << imu_error;
  EXPECT_NE(imu_error.find("gyro_bias_rad_s"), std::string::npos) << imu_error;
}

const std::string kImuWith = kUpToSensors + "  - {name: imu, type: imu, mount: {position_m: [0, 0, 0]}, rate_Hz: 100, calibration: ";

TEST(VehicleYaml, ImuBiasesLoadWriteAndLoadBackAsThreeVectors) {
  const Vehicle v = load_vehicle_from_string(
      kImuWith + "{gyro_bias_rad_s: [0.00024, -0.0011875, 0.0013], accel_bias_m_s2: [-0.0153, 0.0295, -0.00058]}}\n");
  const ReadingCalibration& c = v.sensors[0].calibration;
  EXPECT_EQ(c.gyro_bias_rad_s, Vector3(0.00024, -0.0011875, 0.0013));
  EXPECT_EQ(c.accel_bias_m_s2, Vector3(-0.0153, 0.0295, -0.00058));
  EXPECT_FALSE(c.is_default());
  EXPECT_EQ(c.scale_factor, 1.0);
  const std::string text = vehicle_to_yaml(v);
  EXPECT_NE(text.find("calibration: {gyro_bias_rad_s: [0.00024, -0.0011875, 0.0013], accel_bias_m_s2: "
                      "[-0.0153, 0.0295, -0.00058]}"), std::string::npos) << text;
  const Vehicle again = load_vehicle_from_string(text);
  EXPECT_TRUE(again == v);
  // One key alone: the other stays zero and is not written.
  const Vehicle g = load_vehicle_from_string(kImuWith + "{gyro_bias_rad_s: [0, 0, 0.001]}}\n");
  EXPECT_EQ(g.sensors[0].calibration.accel_bias_m_s2, Vector3::Zero());
  EXPECT_EQ(vehicle_to_yaml(g).find("accel_bias_m_s2"), std::string::npos);
}

TEST(VehicleYaml, ImuBiasesRejectBadValuesNamingFieldExpectedAndReceived) {
  EXPECT_EQ(first_error(kImuWith + "{gyro_bias_rad_s: [0, 0.2, 0]}}\n"),
            "sensors[0].calibration.gyro_bias_rad_s = [0, 0.2, 0]: must be finite and in [-0.1, 0.1] rad/s, each axis");
  EXPECT_EQ(first_error(kImuWith + "{accel_bias_m_s2: [0, 0, -1.5]}}\n"),
            "sensors[0].calibration.accel_bias_m_s2 = [0, 0, -1.5]: must be finite and in [-1, 1] m/s^2, each axis");
  const std::string two = first_error(kImuWith + "{accel_bias_m_s2: [0.01, 0.02]}}\n");
  EXPECT_EQ(two.rfind("sensors[0].calibration.accel_bias_m_s2 = [0.01, 0.02]: expected a list of 3 numbers", 0), 0u)
      << two;
  // A bias on a DVL: not its key.
  EXPECT_EQ(first_error(kReadingHead + "    calibration: {gyro_bias_rad_s: [0, 0, 0]}\n").rfind(
                "sensors[1].calibration.gyro_bias_rad_s = [0, 0, 0]: unknown key (expected one of: ", 0), 0u);
  // validate() on a built one names the key and gives the whole vector received.
  ReadingCalibration c;
  c.accel_bias_m_s2 = Vector3(0.0, 2.0, 0.0);
  const auto issues = c.validate("sensors[0].calibration");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].to_string(),
            "sensors[0].calibration.accel_bias_m_s2 = [0, 2, 0]: must be finite and in [-1, 1] m/s^2, each axis");
}

TEST(VehicleYaml, ControlModeGainsReadAndWriteThroughTheirFieldList) {
  const std::string head = kUpToSensors + "  - {name: imu, type: imu, mount: {position_m: [0, 0, 0]}, rate_Hz: 100}\n" +
                           "control_modes:\n  hold:\n    u: ";
  const Vehicle v = load_vehicle_from_string(head + "{p: 2, i: 0.5, output_limit: 3}\n");
  ASSERT_EQ(v.control_modes.size(), 1u);
  const PidGains& g = v.control_modes[0].gain(Dof::u);
  EXPECT_EQ(g.p, 2.0);
  EXPECT_EQ(g.i, 0.5);
  EXPECT_EQ(g.d, 0.0);               // omitted: the struct's default
  EXPECT_EQ(g.integral_limit, kInf);  // omitted: no limit
  EXPECT_EQ(g.output_limit, 3.0);
  // Every gain written, in the list's order, and read back the same.
  const std::string text = vehicle_to_yaml(v);
  EXPECT_NE(text.find("u: {p: 2, i: 0.5, d: 0, integral_limit: .inf, output_limit: 3}"), std::string::npos) << text;
  EXPECT_TRUE(load_vehicle_from_string(text) == v);
  EXPECT_EQ(first_error(head + "{i: 1}\n").rfind("control_modes.hold.u.p = (missing): required: Proportional gain", 0), 0u);
  EXPECT_EQ(first_error(head + "{p: -1}\n"), "control_modes.hold.u.p = -1: must be finite and >= 0");
  EXPECT_EQ(first_error(head + "{p: 1, output_limit: 0}\n"),
            "control_modes.hold.u.output_limit = 0: must be > 0 (inf or omitted: no limit)");
  EXPECT_EQ(first_error(head + "{p: 1, kp: 2}\n").rfind("control_modes.hold.u.kp = 2: unknown key (expected one of: ", 0), 0u);
  EXPECT_EQ(first_error(head + "{p: fast}\n").rfind("control_modes.hold.u.p = fast: expected a number", 0), 0u);
}

}  // namespace
}  // namespace mvp
