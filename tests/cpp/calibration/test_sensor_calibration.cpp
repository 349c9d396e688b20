// Sensor-offset calibration on a synthetic run with known truth (independent of the simulator):
// turns both ways at two speeds with pitch and depth changes, the DVL misaligned, scaled, off its
// lever arm and stamped late, GNSS fixes of a displaced antenna, a mis-zeroed depth sensor. The
// estimates come back within a few σ of the truth and the σ are small where the run observes the
// parameter; bad input names what is missing.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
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
