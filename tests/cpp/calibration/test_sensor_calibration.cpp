// Sensor-offset calibration on a synthetic run with known truth (independent of the simulator):
// turns both ways at two speeds with pitch and depth changes, the DVL misaligned, scaled, off its
// lever arm and stamped late, GNSS fixes of a displaced antenna, a mis-zeroed depth sensor. The
// estimates come back within a few σ of the truth and the σ are small where the run observes the
// parameter; bad input names what is missing.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <string>

#include "mvp/calibration/sensor_calibration.hpp"
#include "mvp/core/error.hpp"
#include "mvp/core/rotation.hpp"

namespace mvp {
namespace {

constexpr double kDeg = kPi / 180.0;

struct Truth {
  Vector3 dvl_error_rpy = Vector3(0.5, 1.0, 2.0) * kDeg;
  double scale = 0.01;
  double time_offset = 0.15;
  Vector3 dvl_arm = Vector3(-0.30, 0.0, 0.08);  // the file's: the fixes see only r_a − r_d
  Vector3 gps_arm = Vector3(-0.05, 0.0, -0.20);  // the file says (-0.20, 0, -0.20)
  double depth_offset = 0.2;
};

struct SyntheticRun {
  AttitudeTrack attitude;
  DvlTrack dvl;
  PositionFixes gps;
  DepthTrack depth;
};

/// 600 s: legs and turns both ways at 0.6 and 1.0 m/s, pitch oscillating ±3°, depth going 0 → 4 m.
SyntheticRun synthetic_run(const Truth& truth, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double dt = 0.01, T = 600.0;
  const int steps = static_cast<int>(T / dt);
  const Pose file_dvl = Pose::from_rpy(Vector3(-0.30, 0.0, 0.08), Vector3(kPi, 0.0, 0.0));
  const Matrix3 Rm = file_dvl.rotation() * rotation_from_euler(truth.dvl_error_rpy);
  std::vector<double> att_t, dvl_t, gps_t, dep_t;
  std::vector<Vector3> att_rpy, att_w, dvl_v, gps_p, dep_d;
  Vector3 p = Vector3::Zero();
  double psi = 0.0;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    const double phase = std::fmod(t, 120.0);
    const double turn = phase < 40.0 ? 0.0 : phase < 80.0 ? 0.12 : -0.12;  // straight, right, left
    const double u = std::fmod(t, 90.0) < 45.0 ? 0.6 : 1.0;
    const double theta = 0.05 * std::sin(0.3 * t), theta_dot = 0.015 * std::cos(0.3 * t);
    const double w_b = 0.02 * std::sin(0.05 * t);
    const Vector3 rpy(0.0, theta, psi);
    const Matrix3 R = rotation_from_euler(rpy);
    const Vector3 omega(-std::sin(theta) * turn, theta_dot, std::cos(theta) * turn);
    const Vector3 vb(u, 0.0, w_b);
    if (k % 2 == 0) {  // attitude 50 Hz
      att_t.push_back(t);
      att_rpy.push_back(rpy + Vector3(0.0035 * n01(rng), 0.0035 * n01(rng), 0.005 * n01(rng)));
      att_w.push_back(omega);
    }
    if (k % 20 == 0) {  // DVL 5 Hz, stamped late
      const Vector3 vd = (1.0 + truth.scale) * (Rm.transpose() * (vb + omega.cross(truth.dvl_arm)));
      dvl_t.push_back(t + truth.time_offset);
      dvl_v.push_back(vd + 0.005 * Vector3(n01(rng), n01(rng), n01(rng)));
    }
    if (k % 100 == 0) {  // GNSS 1 Hz
      gps_t.push_back(t);
      const Vector3 a = p + R * truth.gps_arm;
      gps_p.push_back(a + Vector3(0.5 * n01(rng), 0.5 * n01(rng), 1.0 * n01(rng)));
    }
    if (k % 10 == 0) {  // depth 10 Hz, port at (-0.45, 0, 0)
      dep_t.push_back(t);
      dep_d.push_back(Vector3((p + R * Vector3(-0.45, 0.0, 0.0)).z() + truth.depth_offset + 0.01 * n01(rng), 0, 0));
    }
    // integrate (Euler, small step)
    p += dt * (R * vb);
    psi += dt * turn / std::cos(theta);
  }
  SyntheticRun run;
  auto vec = [](const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())).eval(); };
  auto mat = [](const std::vector<Vector3>& v) {
    Eigen::MatrixXd m(static_cast<Eigen::Index>(v.size()), 3);
    for (std::size_t i = 0; i < v.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
    return m;
  };
  run.attitude.time_s = vec(att_t);
  run.attitude.rpy_rad = mat(att_rpy);
  run.attitude.rate_rad_s = mat(att_w);
  run.dvl.time_s = vec(dvl_t);
  run.dvl.velocity_m_s = mat(dvl_v);
  run.dvl.noise_m_s = 0.005;
  run.dvl.mount = file_dvl;
  run.gps.name = "gps";
  run.gps.time_s = vec(gps_t);
  run.gps.position_ned_m = mat(gps_p);
  run.gps.horizontal_std_m = Eigen::VectorXd::Constant(run.gps.time_s.size(), 0.5);
  run.gps.height_std_m = Eigen::VectorXd::Constant(run.gps.time_s.size(), 1.0);
  run.gps.lever_arm_m = Vector3(-0.20, 0.0, -0.20);
  run.depth.time_s = vec(dep_t);
  run.depth.depth_m = mat(dep_d).col(0);
  run.depth.noise_m = 0.01;
  run.depth.lever_arm_m = Vector3(-0.45, 0.0, 0.0);
  return run;
}

double param(const SensorCalibrationResult& r, const std::string& name, double* std = nullptr) {
  for (const auto& p : r.parameters)
    if (p.name == name) {
      if (std) *std = p.std;
      return p.estimate;
    }
  ADD_FAILURE() << "no parameter " << name;
  return NAN;
}

TEST(SensorCalibration, RecoversInjectedMountingErrorsWithHonestSigma) {
  const Truth truth;
  const SyntheticRun run = synthetic_run(truth, 3);
  const SensorCalibrationResult r = calibrate_sensors(run.attitude, run.dvl, {run.gps}, &run.depth);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.segments, 1);
  struct Check { const char* name; double truth; double max_std; };
  const Check checks[] = {
      {"dvl.pitch", truth.dvl_error_rpy.y(), 0.2 * kDeg},
      {"dvl.yaw", truth.dvl_error_rpy.z(), 0.1 * kDeg},
      {"dvl.scale", truth.scale, 0.001},
      {"dvl.time_offset", truth.time_offset, 0.06},
      {"gps.lever_arm_x", truth.gps_arm.x(), 0.06},
      {"gps.lever_arm_y", truth.gps_arm.y(), 0.06},
      {"depth.offset", truth.depth_offset, 0.1},
  };
  for (const Check& c : checks) {
    double s = 0.0;
    const double e = param(r, c.name, &s);
    EXPECT_GT(s, 0.0) << c.name;
    EXPECT_LT(s, c.max_std) << c.name << " is not observed well enough: σ " << s;
    EXPECT_LT(std::fabs(e - c.truth), 4.0 * s) << c.name << ": " << e << " vs truth " << c.truth << " (σ " << s << ")";
  }
  // Roll of a vehicle that never rolls or sways: poorly determined (σ far above the yaw's), and
  // the held parameters are reported as such (σ 0).
  double s_roll = 0.0, s_yaw = 0.0;
  param(r, "dvl.roll", &s_roll);
  param(r, "dvl.yaw", &s_yaw);
  EXPECT_GT(s_roll, 5.0 * s_yaw);
  for (const auto& p : r.parameters) {
    const bool held = p.name.rfind("dvl.lever_arm", 0) == 0 || p.name == "gps.lever_arm_z";
    EXPECT_EQ(p.estimated, !held) << p.name;
    if (held) EXPECT_EQ(p.std, 0.0) << p.name;
  }
  // The calibrated dead reckoning fits the fixes to their noise (0.5 m per axis).
  const double rms_before = std::sqrt((r.fix_before_ne - r.fix_reference_ne).rowwise().squaredNorm().mean());
  const double rms_after = std::sqrt((r.fix_after_ne - r.fix_reference_ne).rowwise().squaredNorm().mean());
  EXPECT_GT(rms_before, 2.0 * rms_after);
  EXPECT_LT(rms_after, 0.8);
}

TEST(SensorCalibration, BadInputNamesWhatIsMissing) {
  const SyntheticRun run = synthetic_run(Truth{}, 4);
  auto message = [&](auto&& call) {
    try {
      call();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  PositionFixes few = run.gps;
  few.time_s = run.gps.time_s.segment(10, 5);
  few.position_ned_m = run.gps.position_ned_m.middleRows(10, 5);
  few.horizontal_std_m = run.gps.horizontal_std_m.segment(10, 5);
  few.height_std_m = run.gps.height_std_m.segment(10, 5);
  EXPECT_NE(message([&] { calibrate_sensors(run.attitude, run.dvl, {few}, &run.depth); }).find("fixes = 5 inside the DVL data"),
            std::string::npos);
  PositionFixes still = run.gps;
  for (Eigen::Index i = 0; i < still.position_ned_m.rows(); ++i) still.position_ned_m.row(i) = Eigen::RowVector3d(1.0, 2.0, 0.0);
  EXPECT_NE(message([&] { calibrate_sensors(run.attitude, run.dvl, {still}, &run.depth); }).find("no motion"),
            std::string::npos);
  EXPECT_NE(message([&] { calibrate_sensors(run.attitude, run.dvl, {run.gps}, nullptr); }).find("depth = (none)"),
            std::string::npos);
  EXPECT_NE(message([&] { calibrate_sensors(run.attitude, run.dvl, {}, &run.depth); }).find("references = (none)"),
            std::string::npos);
  DvlTrack bad = run.dvl;
  bad.velocity_m_s = bad.velocity_m_s.leftCols(2);
  EXPECT_NE(message([&] { calibrate_sensors(run.attitude, bad, {run.gps}, &run.depth); }).find("dvl.velocity_m_s = ("),
            std::string::npos);
  DvlTrack back = run.dvl;
  back.time_s[5] = back.time_s[4];
  EXPECT_NE(message([&] { calibrate_sensors(run.attitude, back, {run.gps}, &run.depth); }).find("dvl.time_s[5]"),
            std::string::npos);
}

}  // namespace
}  // namespace mvp

// ---- the magnetometer ------------------------------------------------------------------------------

namespace mvp {
namespace {

struct MagRun {
  AttitudeTrack attitude;
  MagnetometerTrack mag;
};

/// An Earth field (near Copenhagen): declination 5°, inclination 70.5°, 50.5 µT.
struct Field {
  double declination_rad = 5.0 * kDeg, inclination_rad = 70.5 * kDeg, total_T = 50.5e-6;
  Vector3 field_ned_T = total_T * Vector3(std::cos(inclination_rad) * std::cos(declination_rad),
                                          std::cos(inclination_rad) * std::sin(declination_rad),
                                          std::sin(inclination_rad));
};
Field given_field() { return Field{}; }

/// Turns in place (yaw rate 0.2 rad/s) at the given pitches in turn, 10 Hz magnetometer, 50 Hz
/// attitude with white noise; the magnetometer reads W R_mᵀ Rᵀ B + h + n.
MagRun mag_run(const Matrix3& W, const Vector3& h, const Vector3& mount_error_rpy, const std::vector<double>& pitches,
               unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Vector3 B = given_field().field_ned_T;
  MagRun run;
  run.mag.noise_T = 0.1e-6;
  run.mag.mount = Pose::from_rpy(Vector3(0.2, 0.0, 0.0), Vector3(kPi, 0.0, 0.0));
  const Matrix3 Rm = run.mag.mount.rotation() * rotation_from_euler(mount_error_rpy);
  run.attitude.roll_pitch_noise_rad = 0.2 * kDeg;
  run.attitude.heading_noise_rad = 0.5 * kDeg;
  std::vector<double> at, mt;
  std::vector<Vector3> arpy, mf;
  const double per = 2.0 * kPi / 0.2;  // one turn per pitch
  const int steps = static_cast<int>(pitches.size() * per / 0.02);
  for (int k = 0; k < steps; ++k) {
    const double t = 0.02 * k;
    const double theta = pitches[std::min(pitches.size() - 1, static_cast<std::size_t>(t / per))];
    const Vector3 rpy(0.02 * std::sin(0.5 * t), theta, wrap_angle(0.2 * t));
    at.push_back(t);
    arpy.push_back(rpy + Vector3(run.attitude.roll_pitch_noise_rad * n01(rng), run.attitude.roll_pitch_noise_rad * n01(rng),
                                 run.attitude.heading_noise_rad * n01(rng)));
    if (k % 5 == 0) {
      const Matrix3 R = rotation_from_euler(rpy);
      mt.push_back(t);
      mf.push_back(W * Rm.transpose() * R.transpose() * B + h +
                   run.mag.noise_T * Vector3(n01(rng), n01(rng), n01(rng)));
    }
  }
  run.attitude.time_s = Eigen::Map<Eigen::VectorXd>(at.data(), static_cast<Eigen::Index>(at.size()));
  run.attitude.rpy_rad.resize(static_cast<Eigen::Index>(at.size()), 3);
  run.attitude.rate_rad_s = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(at.size()), 3);
  for (std::size_t i = 0; i < at.size(); ++i) run.attitude.rpy_rad.row(static_cast<Eigen::Index>(i)) = arpy[i].transpose();
  run.mag.time_s = Eigen::Map<Eigen::VectorXd>(mt.data(), static_cast<Eigen::Index>(mt.size()));
  run.mag.field_T.resize(static_cast<Eigen::Index>(mt.size()), 3);
  for (std::size_t i = 0; i < mt.size(); ++i) run.mag.field_T.row(static_cast<Eigen::Index>(i)) = mf[i].transpose();
  return run;
}

const CalibrationParameter& param(const MagnetometerCalibrationResult& r, const std::string& name) {
  for (const auto& p : r.parameters)
    if (p.name == name) return p;
  throw std::runtime_error("no parameter " + name);
}

TEST(MagnetometerCalibration, RecoversHardAndSoftIronAndTheMountWithHonestSigma) {
  const Field field = given_field();
  Matrix3 D;
  D << 0.0811, 0.0405, -0.027, 0.0405, -0.0676, 0.0338, -0.027, 0.0338, 0.0541;  // spectral norm 0.1
  const Matrix3 W = Matrix3::Identity() + D;
  const Vector3 h = 0.3 * field.total_T * Vector3(0.6, -0.5, 0.62).normalized();  // 30 % of the field
  const Vector3 err(0.5 * kDeg, -1.0 * kDeg, 2.0 * kDeg);
  const MagRun run = mag_run(W, h, err, {0.0, 0.35, -0.35}, 7);
  MagnetometerCalibrationOptions o;
  o.field_T = field.total_T;
  o.declination_rad = field.declination_rad;
  o.inclination_rad = field.inclination_rad + 0.02;  // the prior's centre a little off
  const MagnetometerCalibrationResult r = calibrate_magnetometer(run.attitude, run.mag, o);
  ASSERT_TRUE(r.converged) << r.message;
  // W positive definite by construction, and the estimates within 3σ of the truth, σ small.
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix3>(r.soft_iron).eigenvalues().minCoeff(), 0.0);
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const auto& p = param(r, std::string("magnetometer.hard_iron_") + axes[i]);
    EXPECT_LE(std::fabs(p.estimate - h[i]), 3.0 * p.std + 1e-12) << p.name;
    EXPECT_LT(p.std, 0.1e-6) << p.name;
  }
  const int wi[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  const char* wn[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};
  for (int j = 0; j < 6; ++j) {
    const auto& p = param(r, std::string("magnetometer.soft_iron_") + wn[j]);
    EXPECT_LE(std::fabs(p.estimate - D(wi[j][0], wi[j][1])), 3.0 * p.std + 1e-12) << p.name;
    EXPECT_LT(p.std, 0.005) << p.name;
  }
  const char* rot[3] = {"magnetometer.roll", "magnetometer.pitch", "magnetometer.yaw"};
  for (int i = 0; i < 3; ++i) {
    const auto& p = param(r, rot[i]);
    EXPECT_LE(std::fabs(p.estimate - err[i]), 3.0 * p.std + 1e-12) << p.name;
    EXPECT_LT(p.std, (i == 0 ? 0.1 : 0.05) * kDeg) << p.name;  // the run barely rolls
  }
  EXPECT_NEAR(r.inclination_rad, field.inclination_rad, 3.0 * param(r, "magnetometer.inclination").std + 1e-12);
  // The heading correction: the raw heading is degrees off, the calibrated one within the noise.
  auto rms_err = [&](const Eigen::VectorXd& hd) {
    double s = 0.0;
    for (Eigen::Index k = 0; k < hd.size(); ++k) s += std::pow(wrap_angle(hd[k] - r.heading_reference_rad[k]), 2);
    return std::sqrt(s / static_cast<double>(hd.size()));
  };
  EXPECT_GT(rms_err(r.heading_before_rad), 5.0 * kDeg);
  EXPECT_LT(rms_err(r.heading_after_rad), 1.5 * kDeg);  // the attitude's 0.5° heading and 0.2° tilt noise
  EXPECT_GT(r.radius_rms_before_T, 5e-6);
  EXPECT_LT(r.radius_rms_after_T, 0.3e-6);
}

TEST(MagnetometerCalibration, LevelTurnsLeaveTheVerticalTermsUnobserved) {
  const Field field = given_field();
  const Vector3 h(10e-6, -5e-6, 8e-6);
  const MagRun level = mag_run(Matrix3::Identity(), h, Vector3::Zero(), {0.0, 0.0}, 3);
  MagnetometerCalibrationOptions o;
  o.field_T = field.total_T;
  o.declination_rad = field.declination_rad;
  o.inclination_rad = field.inclination_rad;
  const MagnetometerCalibrationResult r = calibrate_magnetometer(level.attitude, level.mag, o);
  ASSERT_TRUE(r.parameters.size() == 13 && r.correlation.rows() == 13);
  // Every estimate within 3σ of the truth (no soft iron, no mount error).
  const double truth[13] = {h.x(), h.y(), h.z(), 0, 0, 0, 0, 0, 0, 0, 0, 0, field.inclination_rad};
  for (std::size_t i = 0; i < 13; ++i) {
    const auto& p = r.parameters[i];
    EXPECT_LE(std::fabs(p.estimate - truth[i]), 3.0 * p.std) << p.name << " σ " << p.std;
  }
  // The turn pins the horizontal soft iron and the heading of the mount ...
  EXPECT_LT(param(r, "magnetometer.soft_iron_xy").std, 0.005);
  EXPECT_LT(param(r, "magnetometer.yaw").std, 0.1 * kDeg);
  // ... but not the vertical terms: in level turns the vertical field is a constant in every axis,
  // so h_z trades with the vertical soft iron, and the horizontal hard iron with the mount's tilt
  // (which moves a share of the vertical field into the horizontal axes). The report says so.
  EXPECT_GT(std::fabs(r.correlation(2, 5)), 0.9);   // hard_iron_z, soft_iron_zz
  EXPECT_GT(std::fabs(r.correlation(0, 10)), 0.9);  // hard_iron_x, pitch
  EXPECT_GT(std::fabs(r.correlation(1, 9)), 0.9);   // hard_iron_y, roll
  EXPECT_GT(param(r, "magnetometer.soft_iron_zz").std, 0.02);  // 0.005 with turns at ±20° of pitch
  // The ellipsoid alone (no attitude): a level turn sweeps one circle of the sphere, which leaves
  // the vertical hard iron on its prior.
  o.rotation = false;
  const MagnetometerCalibrationResult e = calibrate_magnetometer(level.attitude, level.mag, o);
  const auto& hz = param(e, "magnetometer.hard_iron_z");
  EXPECT_GT(hz.std / hz.prior_std, 0.1) << hz.std;
}

TEST(MagnetometerCalibration, BadInputNamesWhatIsMissing) {
  const MagRun run = mag_run(Matrix3::Identity(), Vector3::Zero(), Vector3::Zero(), {0.0}, 1);
  MagnetometerCalibrationOptions o;
  MagnetometerTrack few = run.mag;
  few.time_s = run.mag.time_s.head(10);
  few.field_T = run.mag.field_T.topRows(10);
  try {
    calibrate_magnetometer(run.attitude, few, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("magnetometer = 10 samples inside the attitude data"), std::string::npos) << e.what();
  }
  MagnetometerTrack bad = run.mag;
  bad.noise_T = 0.0;
  EXPECT_THROW(calibrate_magnetometer(run.attitude, bad, o), InputError);
  o.field_T = -1.0;
  EXPECT_THROW(calibrate_magnetometer(run.attitude, run.mag, o), InputError);
}

}  // namespace
}  // namespace mvp
