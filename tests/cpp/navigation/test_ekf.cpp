// Error-state EKF: Jacobians of every measurement model against numeric differentiation (random
// states, mounts and lever arms), gating, NaN rejection, late measurements by replay against in-order
// fusion, symmetric positive-definite covariance over long random runs, a 60 s DVL dropout, Monte
// Carlo consistency (NEES, NIS) on a simulated trajectory, and no allocation in predict and updates.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "mvp/core/error.hpp"
#include "mvp/core/rotation.hpp"
#include "mvp/navigation/ekf.hpp"
#include "mvp/simulation/sensors.hpp"
#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

constexpr int kN = kNavErrorStates;

// ---- a known smooth trajectory and its exact IMU ------------------------------------------------
// Euler angles and CG position are closed-form functions of time; body rates from the inverse of the
// Euler-rate matrix, specific force f = Rᵀ (a − g).
struct Truth {
  Vector3 p, v, a, rpy, rpy_dot;
  Matrix3 R;
  Vector3 omega;
};

Truth truth_at(double t) {
  Truth s;
  s.rpy = Vector3(0.05 * std::sin(0.3 * t), 0.1 * std::sin(0.2 * t + 0.5),
                  0.5 * std::sin(0.05 * t) + 0.02 * t);
  s.rpy_dot = Vector3(0.015 * std::cos(0.3 * t), 0.02 * std::cos(0.2 * t + 0.5),
                      0.025 * std::cos(0.05 * t) + 0.02);
  s.p = Vector3(1.0 * t + 3.0 * std::sin(0.1 * t), 0.5 * t + 2.0 * std::sin(0.07 * t),
                10.0 + 2.0 * std::sin(0.05 * t));
  s.v = Vector3(1.0 + 0.3 * std::cos(0.1 * t), 0.5 + 0.14 * std::cos(0.07 * t), 0.1 * std::cos(0.05 * t));
  s.a = Vector3(-0.03 * std::sin(0.1 * t), -0.0098 * std::sin(0.07 * t), -0.005 * std::sin(0.05 * t));
  s.R = rotation_from_euler(s.rpy);
  const double sr = std::sin(s.rpy.x()), cr = std::cos(s.rpy.x());
  const double sp = std::sin(s.rpy.y()), cp = std::cos(s.rpy.y());
  const Vector3& d = s.rpy_dot;
  s.omega = Vector3(d.x() - sp * d.z(), cr * d.y() + sr * cp * d.z(), -sr * d.y() + cr * cp * d.z());
  return s;
}

Vector3 specific_force(const Truth& s) { return s.R.transpose() * (s.a - Vector3(0, 0, kGravity)); }

// Attitude error, local: q_true = q_est ⊗ Exp(δθ).
Vector3 attitude_error(const Quaternion& est, const Matrix3& true_R) {
  const Eigen::AngleAxisd aa(est.toRotationMatrix().transpose() * true_R);
  return aa.angle() * aa.axis();
}

// Wilson–Hilferty chi-square quantile (accurate to well under 1 % for the dofs used here).
double chi2_quantile(double dof, double p) {
  // Inverse normal by bisection on erf.
  double lo = -10, hi = 10;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  const double z = 0.5 * (lo + hi);
  const double c = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - c + z * std::sqrt(c), 3);
}

EkfSettings mems_settings() {
  EkfSettings s;
  s.gyro_noise_rad_s_sqrtHz = 2e-4;
  s.accel_noise_m_s2_sqrtHz = 2e-3;
  s.gyro_bias_walk_rad_s2_sqrtHz = 1e-5;
  s.accel_bias_walk_m_s3_sqrtHz = 1e-4;
  s.gyro_bias_std_rad_s = 2e-3;
  s.accel_bias_std_m_s2 = 0.05;
  // The aiding sensors' constant errors, each drawn per run by Simulated (the a50's 1 %, a 1°
  // magnetic heading bias, a 5 cm depth offset).
  s.dvl_scale_factor_std = 0.01;
  s.heading_bias_std_rad = 1.0 * kPi / 180.0;
  s.depth_bias_std_m = 0.05;
  s.sensor(NavSensor::dvl).mount = Pose::from_rpy(Vector3(-0.3, 0.05, 0.12), Vector3(0.0, 0.0, 0.7854));
  s.sensor(NavSensor::depth).mount = Pose::from_rpy(Vector3(-0.45, 0.0, -0.05), Vector3::Zero());
  s.sensor(NavSensor::attitude).mount = Pose::from_rpy(Vector3(0.1, 0.0, -0.1), Vector3(kPi, 0.0, 0.0));
  s.sensor(NavSensor::heading).mount = s.sensor(NavSensor::attitude).mount;
  s.sensor(NavSensor::position).mount = Pose::from_rpy(Vector3(-0.2, 0.05, -0.15), Vector3::Zero());
  return s;
}

// ---- a seeded simulated run: truth + noisy IMU and aiding sensors --------------------------------
struct RunOptions {
  double duration_s = 60.0;
  double imu_dt = 0.01;
  int dvl_every = 20;        // 5 Hz
  int depth_every = 10;      // 10 Hz
  int attitude_every = 10;   // 10 Hz
  int usbl_every = 200;      // 0.5 Hz
  double dvl_std = 0.02, depth_std_Pa = 200.0, usbl_std = 1.0;
  Vector3 att_std = Vector3(0.005, 0.005, 0.02);
  double dvl_off_from = -1.0, dvl_off_to = -1.0;  // dropout window
  bool gating = true;
  bool attitude = true;      // AHRS updates
  // Constant sensor errors drawn per run from the settings' σ (DVL scale, heading bias, depth
  // offset); the AHRS reports its whole yaw budget √(white² + bias²) as the simulator's does.
  bool sensor_errors = true;
};

struct RunStats {
  std::vector<double> nees;        // kNavErrorStates NEES at each IMU step
  std::vector<double> nees_pos;    // position-only NEES
  std::vector<double> pos_sigma_h; // √(P_nn + P_ee)
  std::vector<double> pos_err_h;
  std::vector<double> time;
  double nis_sum[6] = {};
  long nis_dof[6] = {};
  long nis_count[6] = {};
  long rejected = 0;
  double s_true = 0.0, bpsi_true = 0.0, bd_true = 0.0;
  double s_est = 0.0, s_std = 0.0, bpsi_est = 0.0, bpsi_std = 0.0;  // at the end
};

class Simulated {
 public:
  Simulated(const EkfSettings& settings, const RunOptions& o, unsigned seed)
      : s_(settings), o_(o), rng_(seed), n_(0.0, 1.0) {
    s_.gating = o.gating;
  }

  RunStats run() {
    Ekf ekf(s_);
    const Truth t0 = truth_at(0.0);
    Vector3 bg_true, ba_true;
    for (int i = 0; i < 3; ++i) {
      bg_true(i) = s_.gyro_bias_std_rad_s * n_(rng_);
      ba_true(i) = s_.accel_bias_std_m_s2 * n_(rng_);
    }
    RunStats st;
    if (o_.sensor_errors) {
      st.s_true = s_.dvl_scale_factor_std * n_(rng_);
      st.bpsi_true = s_.heading_bias_std_rad * n_(rng_);
      st.bd_true = s_.depth_bias_std_m * n_(rng_);
    }
    EkfInitialState init;
    init.position_std_m = Vector3::Constant(1.0);
    init.velocity_std_m_s = Vector3::Constant(0.1);
    init.attitude_std_rad = Vector3::Constant(0.02);
    Vector3 dth;
    for (int i = 0; i < 3; ++i) {
      init.position_m(i) = t0.p(i) + init.position_std_m(i) * n_(rng_);
      init.velocity_m_s(i) = t0.v(i) + init.velocity_std_m_s(i) * n_(rng_);
      dth(i) = init.attitude_std_rad(i) * n_(rng_);
    }
    // true = est ⊗ Exp(δθ)  ⇒  est = true ⊗ Exp(−δθ)
    init.orientation = Quaternion(t0.R) * Quaternion(Eigen::AngleAxisd(dth.norm(), dth.normalized()).inverse());
    ekf.initialise(init);

    const double dt = o_.imu_dt;
    const int steps = static_cast<int>(std::round(o_.duration_s / dt));
    const double sg = s_.gyro_noise_rad_s_sqrtHz / std::sqrt(dt), sa = s_.accel_noise_m_s2_sqrtHz / std::sqrt(dt);
    for (int k = 1; k <= steps; ++k) {
      const double t = k * dt;
      const Truth mid = truth_at(t - 0.5 * dt);
      ImuSample imu;
      imu.time_s = t;
      for (int i = 0; i < 3; ++i) {
        imu.angular_rate_rad_s(i) = mid.omega(i) + bg_true(i) + sg * n_(rng_);
        imu.specific_force_m_s2(i) = specific_force(mid)(i) + ba_true(i) + sa * n_(rng_);
      }
      EXPECT_EQ(ekf.predict(imu).status, Status::ok);
      for (int i = 0; i < 3; ++i) {
        bg_true(i) += s_.gyro_bias_walk_rad_s2_sqrtHz * std::sqrt(dt) * n_(rng_);
        ba_true(i) += s_.accel_bias_walk_m_s3_sqrtHz * std::sqrt(dt) * n_(rng_);
      }
      const Truth tr = truth_at(t);
      const bool dvl_off = t >= o_.dvl_off_from && t < o_.dvl_off_to;
      if (k % o_.dvl_every == 0 && !dvl_off) {
        const Pose& m = s_.sensor(NavSensor::dvl).mount;
        DvlMeasurement d;
        d.time_s = t;
        d.velocity_m_s = (1.0 + st.s_true) * m.rotation().transpose() *
                         (tr.R.transpose() * tr.v + tr.omega.cross(m.position_m));
        for (int i = 0; i < 3; ++i) d.velocity_m_s(i) += o_.dvl_std * n_(rng_);
        d.std_m_s = Vector3::Constant(o_.dvl_std);
        note(st, 0, ekf.update_dvl(d));
      }
      if (k % o_.depth_every == 0) {
        const Pose& m = s_.sensor(NavSensor::depth).mount;
        DepthMeasurement d;
        d.time_s = t;
        const double depth = tr.p.z() + (tr.R * m.position_m).z() + st.bd_true;
        d.pressure_Pa = s_.atmospheric_pressure_Pa + s_.water_density_kg_m3 * s_.gravity_m_s2 * depth +
                        o_.depth_std_Pa * n_(rng_);
        d.std_Pa = o_.depth_std_Pa;
        note(st, 1, ekf.update_depth(d));
      }
      if (o_.attitude && k % o_.attitude_every == 0) {
        const Pose& m = s_.sensor(NavSensor::attitude).mount;
        AttitudeMeasurement a;
        a.time_s = t;
        a.rpy_rad = euler_from_rotation(tr.R * m.rotation());
        for (int i = 0; i < 3; ++i) a.rpy_rad(i) += o_.att_std(i) * n_(rng_);
        a.rpy_rad.z() = wrap_angle(a.rpy_rad.z() + st.bpsi_true);
        a.std_rad = o_.att_std;
        a.std_rad.z() = std::hypot(o_.att_std.z(), o_.sensor_errors ? s_.heading_bias_std_rad : 0.0);
        note(st, 2, ekf.update_attitude(a));
      }
      if (k % o_.usbl_every == 0) {
        const Pose& m = s_.sensor(NavSensor::position).mount;
        PositionFix f;
        f.time_s = t;
        f.position = tr.p + tr.R * m.position_m;
        for (int i = 0; i < 3; ++i) f.position(i) += o_.usbl_std * n_(rng_);
        f.covariance_m2 = Matrix3::Identity() * o_.usbl_std * o_.usbl_std;
        note(st, 3, ekf.update_position(f));
      }
      // Errors against the truth.
      NavErrorVector e;
      e.segment<3>(0) = tr.p - ekf.position();
      e.segment<3>(3) = tr.v - ekf.velocity();
      e.segment<3>(6) = attitude_error(ekf.orientation(), tr.R);
      e.segment<3>(9) = bg_true - ekf.gyro_bias();
      e.segment<3>(12) = ba_true - ekf.accel_bias();
      e(15) = st.s_true - ekf.dvl_scale_factor();
      e(16) = st.bpsi_true - ekf.heading_bias();
      e(17) = st.bd_true - ekf.depth_bias();
      const NavErrorMatrix& P = ekf.covariance();
      st.nees.push_back(e.dot(P.ldlt().solve(e)));
      const Vector3 ep = e.head<3>();
      st.nees_pos.push_back(ep.dot(P.topLeftCorner<3, 3>().ldlt().solve(ep)));
      st.pos_sigma_h.push_back(std::sqrt(P(0, 0) + P(1, 1)));
      st.pos_err_h.push_back(ep.head<2>().norm());
      st.time.push_back(t);
    }
    st.s_est = ekf.dvl_scale_factor();
    st.s_std = ekf.dvl_scale_factor_std();
    st.bpsi_est = ekf.heading_bias();
    st.bpsi_std = ekf.heading_bias_std();
    return st;
  }

 private:
  void note(RunStats& st, int slot, const UpdateResult& r) {
    if (r.status == Status::ok) {
      st.nis_sum[slot] += r.mahalanobis_sq;
      st.nis_dof[slot] += r.dimension;
      ++st.nis_count[slot];
    } else {
      ++st.rejected;
    }
  }
  EkfSettings s_;
  RunOptions o_;
  std::mt19937 rng_;
  std::normal_distribution<double> n_;
};

// ---- helpers for single-step tests ---------------------------------------------------------------

Ekf random_filter(std::mt19937& rng, EkfSettings s = {}) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&](double scale) -> Vector3 { return Vector3(u(rng), u(rng), u(rng)) * scale; };
  auto pose = [&](double arm) -> Pose { return Pose::from_rpy(vec(arm), vec(kPi)); };
  s.imu_mount = Pose::from_rpy(Vector3::Zero(), Vector3::Zero());
  s.sensor(NavSensor::dvl).mount = pose(0.5);
  s.sensor(NavSensor::depth).mount = pose(0.5);
  s.sensor(NavSensor::gps).mount = pose(0.5);
  s.sensor(NavSensor::attitude).mount = pose(0.5);
  s.sensor(NavSensor::position).mount = pose(0.5);
  Ekf ekf(s);
  EkfInitialState init;
  init.position_m = vec(100.0);
  init.velocity_m_s = vec(2.0);
  const Vector3 rpy(u(rng) * 3.0, u(rng) * 1.2, u(rng) * 3.0);  // pitch within ±69°
  init.orientation = quaternion_from_euler(rpy);
  init.gyro_bias_rad_s = vec(0.01);
  init.accel_bias_m_s2 = vec(0.1);
  init.dvl_scale_factor = 0.05 * u(rng);
  init.heading_bias_rad = 0.1 * u(rng);
  init.depth_bias_m = 0.5 * u(rng);
  ekf.initialise(init);
  ImuSample imu;  // gives the filter a body rate
  imu.time_s = 0.001;
  imu.angular_rate_rad_s = vec(0.5);
  imu.specific_force_m_s2 = Vector3(0, 0, -kGravity) + vec(0.5);
  ekf.predict(imu);
  return ekf;
}

template <class Model>
NavJacobian numeric_jacobian(const Ekf& ekf, int rows, Model model, bool angles) {
  NavJacobian J = NavJacobian::Zero();
  const double eps = 1e-6;
  for (int i = 0; i < kN; ++i) {
    NavErrorVector dx = NavErrorVector::Zero();
    dx(i) = eps;
    const Vector3 hp = model(ekf.perturbed(dx));
    dx(i) = -eps;
    const Vector3 hm = model(ekf.perturbed(dx));
    for (int r = 0; r < rows; ++r) {
      const double d = angles ? wrap_angle(hp(r) - hm(r)) : hp(r) - hm(r);
      J(r, i) = d / (2 * eps);
    }
  }
  return J;
}

TEST(Ekf, JacobiansOfEveryModelMatchNumericDifferentiation) {
  std::mt19937 rng(11);
  int checked = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Ekf ekf = random_filter(rng);
    Vector3 h;
    NavJacobian H;
    // DVL
    ekf.dvl_model(h, H);
    NavJacobian J = numeric_jacobian(ekf, 3, [](const Ekf& e) { Vector3 y; NavJacobian A; e.dvl_model(y, A); return y; }, false);
    EXPECT_LT((H - J).cwiseAbs().maxCoeff(), 1e-6) << "dvl, trial " << trial;
    // depth
    double hd;
    NavJacobianRow Hd;
    ekf.depth_model(hd, Hd);
    J = numeric_jacobian(ekf, 1, [](const Ekf& e) { double y; NavJacobianRow A; e.depth_model(y, A); return Vector3(y, 0, 0); }, false);
    EXPECT_LT((Hd - J.row(0)).cwiseAbs().maxCoeff(), 1e-6) << "depth, trial " << trial;
    // position (GPS, USBL)
    const Pose mount = ekf.settings().sensor(NavSensor::gps).mount;
    ekf.position_model(mount, h, H);
    J = numeric_jacobian(ekf, 3, [&](const Ekf& e) { Vector3 y; NavJacobian A; e.position_model(mount, y, A); return y; }, false);
    EXPECT_LT((H - J).cwiseAbs().maxCoeff(), 1e-6) << "position, trial " << trial;
    // attitude (the heading model is its yaw row); away from the sensor's gimbal lock
    const Pose ahrs = ekf.settings().sensor(NavSensor::attitude).mount;
    ekf.attitude_model(ahrs, h, H);
    if (std::cos(h.y()) > 0.2) {
      J = numeric_jacobian(ekf, 3, [&](const Ekf& e) { Vector3 y; NavJacobian A; e.attitude_model(ahrs, y, A); return y; }, true);
      EXPECT_LT((H - J).cwiseAbs().maxCoeff(), 1e-5) << "attitude, trial " << trial;
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

TEST(Ekf, AnalyticSingleStepsAtRest) {
  // At rest and level, one second of exact IMU leaves the state alone, and P grows by Q·dt.
  EkfSettings s;
  Ekf ekf(s);
  EkfInitialState init;
  ekf.initialise(init);
  const NavErrorMatrix P0 = ekf.covariance();
  ImuSample imu;
  imu.specific_force_m_s2 = Vector3(0, 0, -kGravity);
  for (int k = 1; k <= 100; ++k) {
    imu.time_s = 0.01 * k;
    ASSERT_EQ(ekf.predict(imu).status, Status::ok);
  }
  EXPECT_LT(ekf.position().norm(), 1e-12);
  EXPECT_LT(ekf.velocity().norm(), 1e-12);
  // Velocity variance: v0² + σ_a² t + g² σ_θ² t² (tilt) + σ_ba² t² (bias), roughly; check the
  // white-noise and tilt parts exactly enough on the z axis where the tilt does not enter.
  const double pvz = ekf.covariance()(5, 5) - P0(5, 5);
  const double sa = s.accel_noise_m_s2_sqrtHz, sba = s.accel_bias_std_m_s2;
  EXPECT_NEAR(pvz, sa * sa * 1.0 + sba * sba * 1.0, 1e-3 * (sa * sa + sba * sba));
  // A depth update with the sensor at the CG: scalar Kalman gain K = P/(P+R) on z.
  DepthMeasurement d;
  d.time_s = 1.0;
  d.pressure_Pa = s.atmospheric_pressure_Pa + s.water_density_kg_m3 * s.gravity_m_s2 * 0.5;
  d.std_Pa = s.water_density_kg_m3 * s.gravity_m_s2 * 0.5;  // 0.5 m
  const double Pzz = ekf.covariance()(2, 2);
  const UpdateResult r = ekf.update_depth(d);
  ASSERT_EQ(r.status, Status::ok) << r.reason;
  EXPECT_NEAR(ekf.position().z(), 0.5 * Pzz / (Pzz + 0.25), 1e-9);
  EXPECT_NEAR(ekf.covariance()(2, 2), Pzz * 0.25 / (Pzz + 0.25), 1e-9);
  EXPECT_NEAR(r.mahalanobis_sq, 0.25 / (Pzz + 0.25), 1e-9);
}

TEST(Ekf, ImuLeverArmAndMountRotationAreRemovedFromTheSpecificForce) {
  // The CG at rest, the vehicle turning at 0.5 rad/s in yaw, level; the IMU 0.54 m off the CG and
  // turned 90°. Its accelerometers feel the centripetal ω × (ω × r) (0.135 m/s²): removed, the
  // filter's velocity stays zero; left in, it would reach 1.35 m/s in 10 s.
  EkfSettings s;
  s.imu_mount = Pose::from_rpy(Vector3(0.5, 0.2, 0.0), Vector3(0.0, 0.0, kPi / 2));
  Ekf ekf(s);
  ekf.initialise(EkfInitialState{});
  const Vector3 w(0.0, 0.0, 0.5);
  const Vector3 r = s.imu_mount.position_m;
  const Matrix3 Ri = s.imu_mount.rotation();
  ImuSample imu;
  imu.angular_rate_rad_s = Ri.transpose() * w;
  imu.specific_force_m_s2 = Ri.transpose() * (Vector3(0, 0, -kGravity) + w.cross(w.cross(r)));
  for (int k = 1; k <= 1000; ++k) {
    imu.time_s = 0.01 * k;
    ASSERT_EQ(ekf.predict(imu).status, Status::ok);
  }
  EXPECT_LT(ekf.velocity().norm(), 1e-9);
  EXPECT_LT(ekf.position().norm(), 1e-8);
  EXPECT_NEAR(ekf.rpy().z(), wrap_angle(5.0), 1e-9);
  EXPECT_LT((ekf.angular_rate() - w).norm(), 1e-12);
}

TEST(Ekf, ImuAngularAccelerationLeverArmIsRemovedToo) {
  // The CG at rest and level, the yaw rate spinning up at α = 1 rad/s² for 2 s (a servo-driven
  // heading step); the IMU 5 cm ahead of the CG and turned 90°. Its accelerometers feel
  // ω̇ × r + ω × (ω × r); left in, the tangential α r would put 0.1 m/s into the velocity in 2 s.
  // Removed with ω̇ from consecutive samples (each the interval's mean rate, as an integrating IMU
  // reports), the filter's velocity stays at the first interval's α r dt = 0.5 mm/s.
  EkfSettings s;
  s.imu_mount = Pose::from_rpy(Vector3(0.05, 0.0, 0.0), Vector3(0.0, 0.0, kPi / 2));
  Ekf ekf(s);
  ekf.initialise(EkfInitialState{});
  const double alpha = 1.0, dt = 0.01;
  const Vector3 r = s.imu_mount.position_m;
  const Matrix3 Ri = s.imu_mount.rotation();
  ImuSample imu;
  for (int k = 1; k <= 200; ++k) {
    const double t0 = dt * (k - 1), t1 = dt * k;
    const Vector3 w_mean(0.0, 0.0, alpha * 0.5 * (t0 + t1));
    // mean of ω × (ω × r) = −ω² r over the interval: −α² (t1³ − t0³) / (3 dt) r
    const Vector3 centripetal = -alpha * alpha * (t1 * t1 * t1 - t0 * t0 * t0) / (3.0 * dt) * r;
    const Vector3 tangential = Vector3(0.0, 0.0, alpha).cross(r);
    imu.time_s = t1;
    imu.angular_rate_rad_s = Ri.transpose() * w_mean;
    imu.specific_force_m_s2 = Ri.transpose() * (Vector3(0, 0, -kGravity) + centripetal + tangential);
    ASSERT_EQ(ekf.predict(imu).status, Status::ok);
  }
  EXPECT_LT(ekf.velocity().norm(), 1e-3);   // vs α r t = 0.1 m/s uncompensated
  EXPECT_LT(ekf.position().norm(), 2e-3);   // vs ½ α r t² = 0.1 m
  EXPECT_NEAR(ekf.rpy().z(), 0.5 * alpha * 4.0, 1e-9);
}

TEST(Ekf, HeadingThroughAMountedAhrsTurnsTheFilter) {
  EkfSettings s;
  s.sensor(NavSensor::heading).mount = Pose::from_rpy(Vector3(0.1, 0.0, -0.1), Vector3(0.0, 0.0, 0.2));
  Ekf ekf(s);
  EkfInitialState init;
  init.attitude_std_rad = Vector3(0.01, 0.01, 0.5);
  ekf.initialise(init);
  HeadingMeasurement h;
  h.heading_rad = 0.5;  // the sensor's yaw: the body's is 0.3
  h.std_rad = 0.01;
  for (int k = 0; k < 5; ++k) {
    const UpdateResult r = ekf.update_heading(h);
    ASSERT_EQ(r.status, Status::ok) << r.reason;
    EXPECT_EQ(r.dimension, 1);
  }
  EXPECT_NEAR(ekf.rpy().z(), 0.3, 1e-3);
  EXPECT_NEAR(ekf.rpy().x(), 0.0, 1e-9);
  EXPECT_LT(std::sqrt(ekf.covariance()(8, 8)), 0.01);
}

TEST(Ekf, GatingRejectsAndCountsOutliersAndPassesInliers) {
  std::mt19937 rng(3);
  Ekf ekf = random_filter(rng);
  Vector3 h;
  NavJacobian H;
  ekf.dvl_model(h, H);
  DvlMeasurement m;
  m.time_s = ekf.time_s();
  m.std_m_s = Vector3::Constant(0.02);
  m.velocity_m_s = h + Vector3(10.0, 0.0, 0.0);
  UpdateResult r = ekf.update_dvl(m);
  EXPECT_EQ(r.status, Status::rejected);
  EXPECT_STREQ(r.reason, "outlier: Mahalanobis distance beyond the chi-square gate");
  EXPECT_GT(r.mahalanobis_sq, r.gate);
  EXPECT_NEAR(r.gate, 16.2662, 1e-3);  // χ²₃ at 0.999
  EXPECT_NEAR(ekf.gate(1), 10.8276, 1e-3);
  EXPECT_EQ(ekf.health(NavSensor::dvl).rejected_gate, 1);
  for (int i = 0; i < 5; ++i) {
    ekf.dvl_model(h, H);
    m.velocity_m_s = h + Vector3(0.01, -0.01, 0.0);
    r = ekf.update_dvl(m);
    EXPECT_EQ(r.status, Status::ok) << r.reason;
    EXPECT_LT(r.mahalanobis_sq, r.gate);
  }
  const SensorHealth hs = ekf.health(NavSensor::dvl);
  EXPECT_EQ(hs.accepted, 5);
  EXPECT_EQ(hs.rejected_gate, 1);
  EXPECT_TRUE(hs.healthy);
  // With gating off the same outlier is fused.
  EkfSettings s = ekf.settings();
  s.gating = false;
  std::mt19937 rng2(3);
  Ekf ungated = random_filter(rng2, s);
  ungated.dvl_model(h, H);
  m.velocity_m_s = h + Vector3(10.0, 0.0, 0.0);
  EXPECT_EQ(ungated.update_dvl(m).status, Status::ok);
}

TEST(Ekf, NanAndBadMeasurementsAreRejectedWithAReason) {
  std::mt19937 rng(5);
  Ekf ekf = random_filter(rng);
  const NavErrorVector before_p = ekf.covariance().diagonal();
  DvlMeasurement d;
  d.time_s = ekf.time_s();
  d.velocity_m_s = Vector3(std::nan(""), 0, 0);
  UpdateResult r = ekf.update_dvl(d);
  EXPECT_EQ(r.status, Status::rejected);
  EXPECT_STREQ(r.reason, "measurement has NaN or Inf");
  d.velocity_m_s = Vector3::Zero();
  d.bottom_lock = false;
  EXPECT_STREQ(ekf.update_dvl(d).reason, "no bottom lock");
  d.bottom_lock = true;
  d.valid = {{false, false, false}};
  EXPECT_STREQ(ekf.update_dvl(d).reason, "no axis left to fuse (mask and validity)");
  DepthMeasurement p;
  p.time_s = ekf.time_s();
  p.pressure_Pa = INFINITY;
  EXPECT_EQ(ekf.update_depth(p).status, Status::rejected);
  p.pressure_Pa = 2e5;
  p.std_Pa = 0.0;
  EXPECT_STREQ(ekf.update_depth(p).reason, "standard deviation must be finite and > 0");
  HeadingMeasurement hd;
  hd.time_s = std::nan("");
  EXPECT_EQ(ekf.update_heading(hd).status, Status::rejected);
  GpsFix g;
  g.time_s = ekf.time_s();
  EXPECT_STREQ(ekf.update_gps(g).reason, "geodetic measurement but no datum set");
  PositionFix f;
  f.time_s = ekf.time_s();
  f.covariance_m2 = -Matrix3::Identity();
  EXPECT_STREQ(ekf.update_position(f).reason, "covariance is not symmetric positive definite");
  ImuSample imu;
  imu.time_s = ekf.time_s() + 0.01;
  imu.specific_force_m_s2 = Vector3(0, std::nan(""), 0);
  EXPECT_STREQ(ekf.predict(imu).reason, "IMU sample has NaN or Inf");
  imu.specific_force_m_s2 = Vector3::Zero();
  imu.time_s = ekf.time_s();
  EXPECT_STREQ(ekf.predict(imu).reason, "IMU sample not after the filter time");
  EXPECT_EQ(ekf.covariance().diagonal(), before_p);  // nothing fused
  EXPECT_EQ(ekf.health(NavSensor::dvl).rejected_invalid, 3);
  EXPECT_EQ(ekf.health(NavSensor::depth).rejected_invalid, 2);
  EXPECT_EQ(ekf.health(NavSensor::gps).rejected_other, 1);
  EXPECT_FALSE(ekf.health(NavSensor::gps).healthy);
  // Before initialisation, everything is rejected.
  Ekf fresh;
  EXPECT_STREQ(fresh.predict(imu).reason, "filter not initialised");
  EXPECT_STREQ(fresh.update_depth(DepthMeasurement{}).reason, "filter not initialised");
}

TEST(Ekf, ImpossibleImuSamplesAreRejectedAndNeverPoisonTheState) {
  Ekf ekf{EkfSettings{}};
  ekf.initialise(EkfInitialState{});
  const Vector3 p0 = ekf.position();
  const NavErrorVector d0 = ekf.covariance().diagonal();
  ImuSample imu;
  imu.time_s = 0.02;
  imu.specific_force_m_s2 = Vector3(1e308, 0, 0);
  UpdateResult r = ekf.predict(imu);
  EXPECT_EQ(r.status, Status::rejected);
  EXPECT_STREQ(r.reason, "IMU sample beyond the unit's full-scale range");
  imu.specific_force_m_s2 = Vector3(0, 0, -kGravity);
  imu.angular_rate_rad_s = Vector3(0, 0, 1e308);
  EXPECT_EQ(ekf.predict(imu).status, Status::rejected);
  EXPECT_EQ(ekf.position(), p0);
  EXPECT_EQ(ekf.covariance().diagonal(), d0);
  // Just beyond and just within the default (MEMS class) range: 2000 °/s, 10 g.
  const EkfSettings s;
  imu.angular_rate_rad_s = Vector3(0, 0, 1.001 * s.gyro_range_rad_s);
  EXPECT_EQ(ekf.predict(imu).status, Status::rejected);
  imu.angular_rate_rad_s = Vector3(0, 0, 0.5);
  imu.specific_force_m_s2 = Vector3(0.99 * s.accel_range_m_s2, 0, -kGravity);
  EXPECT_EQ(ekf.predict(imu).status, Status::ok);
  EXPECT_TRUE(ekf.position().allFinite());
  EXPECT_TRUE(ekf.covariance().allFinite());
  // Every later sample still works.
  imu.time_s = 0.04;
  imu.specific_force_m_s2 = Vector3(0, 0, -kGravity);
  EXPECT_EQ(ekf.predict(imu).status, Status::ok);
  // A sample within range but after a gap so long that the state overflows: dropped, state kept.
  imu.time_s = 1e200;
  imu.specific_force_m_s2 = Vector3(90.0, 0, -kGravity);
  const Vector3 p1 = ekf.position();
  r = ekf.predict(imu);
  EXPECT_EQ(r.status, Status::rejected);
  EXPECT_STREQ(r.reason, "state or covariance would become NaN or Inf: sample dropped");
  EXPECT_EQ(ekf.position(), p1);
  EXPECT_TRUE(ekf.covariance().allFinite());
}

TEST(Ekf, ImuPresetsCarryTheirDatasheetFullScaleRange) {
  const double deg = kPi / 180.0;
  EXPECT_NEAR(ImuSpec::preset("mems").gyro_range_rad_s, 2000.0 * deg, 1e-9);
  EXPECT_NEAR(ImuSpec::preset("mems").accel_range_m_s2, 10.0 * kGravity, 1e-9);
  EXPECT_NEAR(ImuSpec::preset("tactical").gyro_range_rad_s, 1074.0 * deg, 1e-9);
  EXPECT_NEAR(ImuSpec::preset("tactical").accel_range_m_s2, 50.0 * kGravity, 1e-9);
  EXPECT_NEAR(EkfSettings::preset("tactical").accel_range_m_s2, 50.0 * kGravity, 1e-9);
  // The default settings are the MEMS unit's.
  EXPECT_NEAR(EkfSettings{}.gyro_range_rad_s, ImuSpec::preset("mems").gyro_range_rad_s, 1e-6);
  EXPECT_NEAR(EkfSettings{}.accel_range_m_s2, ImuSpec::preset("mems").accel_range_m_s2, 1e-9);
}

TEST(Ekf, MaskFusesOnlyTheChosenAxes) {
  std::mt19937 rng(9);
  EkfSettings s;
  s.sensor(NavSensor::position).mask = {{true, false, false}};
  Ekf ekf = random_filter(rng, s);
  const NavErrorMatrix P0 = ekf.covariance();
  PositionFix f;
  f.time_s = ekf.time_s();
  Vector3 h;
  NavJacobian H;
  ekf.position_model(ekf.settings().sensor(NavSensor::position).mount, h, H);
  f.position = h + Vector3(0.5, 0.5, 0.5);
  const UpdateResult r = ekf.update_position(f);
  ASSERT_EQ(r.status, Status::ok) << r.reason;
  EXPECT_EQ(r.dimension, 1);
  EXPECT_LT(ekf.covariance()(0, 0), P0(0, 0));
  EXPECT_NEAR(ekf.covariance()(1, 1), P0(1, 1), 1e-3 * P0(1, 1));  // east barely touched
}

// Two filters see the same data; one gets a measurement late. The late one is fused by replay.
TEST(Ekf, LateMeasurementByReplayEqualsInOrderFusion) {
  const EkfSettings s = mems_settings();
  Ekf in_order(s), late(s);
  EkfInitialState init;
  init.position_m = Vector3(0, 0, 5);
  init.velocity_m_s = Vector3(1, 0, 0);
  in_order.initialise(init);
  late.initialise(init);
  std::mt19937 rng(21);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<ImuSample> imu;
  for (int k = 1; k <= 300; ++k) {
    ImuSample m;
    m.time_s = 0.01 * k;
    m.angular_rate_rad_s = Vector3(0.01 * n(rng), 0.01 * n(rng), 0.05 + 0.01 * n(rng));
    m.specific_force_m_s2 = Vector3(0.02 * n(rng), 0.02 * n(rng), -kGravity + 0.02 * n(rng));
    imu.push_back(m);
  }
  auto dvl_at = [&](double t) {
    DvlMeasurement d;
    d.time_s = t;
    d.velocity_m_s = Vector3(1.0, 0.0, 0.0);
    d.std_m_s = Vector3::Constant(0.1);
    return d;
  };
  PositionFix fix;  // stamped 1.005 s (between IMU samples), arrives at 2.5 s
  fix.time_s = 1.005;
  fix.position = Vector3(1.5, 0.3, 5.2);
  fix.covariance_m2 = Matrix3::Identity() * 0.25;
  UpdateResult late_result;
  for (int k = 0; k < 300; ++k) {
    in_order.predict(imu[static_cast<std::size_t>(k)]);
    late.predict(imu[static_cast<std::size_t>(k)]);
    const double t = imu[static_cast<std::size_t>(k)].time_s;
    if (k % 20 == 19) {
      in_order.update_dvl(dvl_at(t));
      late.update_dvl(dvl_at(t));
    }
    if (k == 99) ASSERT_EQ(in_order.update_position(fix).status, Status::ok);
    if (k == 249) late_result = late.update_position(fix);
  }
  EXPECT_EQ(late_result.status, Status::ok) << late_result.reason;
  EXPECT_TRUE(late_result.replayed);
  EXPECT_EQ(late.health(NavSensor::position).replayed, 1);
  EXPECT_LT((late.position() - in_order.position()).norm(), 1e-9);
  EXPECT_LT((late.velocity() - in_order.velocity()).norm(), 1e-9);
  EXPECT_LT(late.orientation().angularDistance(in_order.orientation()), 1e-9);
  EXPECT_LT((late.covariance() - in_order.covariance()).cwiseAbs().maxCoeff(), 1e-9);
  // Without the fix the filters differ: the replay did something.
  Ekf none(s);
  none.initialise(init);
  for (int k = 0; k < 300; ++k) none.predict(imu[static_cast<std::size_t>(k)]);
  EXPECT_GT((none.position() - in_order.position()).norm(), 0.1);
}

TEST(Ekf, ReadingCalibrationIsUndoneOnEveryReading) {
  // Three filters over the same IMU: one fed true readings, one fed the readings of a DVL that reads
  // 1.5 % fast and is stamped 0.123 s late and of a pressure sensor reading 0.2 m deep, told so by
  // its calibration, and one fed those readings without it. The calibrated one must equal the first.
  EkfSettings truth_settings = mems_settings();
  truth_settings.sensor(NavSensor::dvl).mount = Pose{};  // the readings below are body velocities
  EkfSettings calibrated_settings = truth_settings;
  calibrated_settings.sensor(NavSensor::dvl).calibration.scale_factor = 1.015;
  calibrated_settings.sensor(NavSensor::dvl).calibration.time_offset_s = 0.123;
  calibrated_settings.sensor(NavSensor::depth).calibration.zero_offset_m = 0.2;
  Ekf truth(truth_settings), calibrated(calibrated_settings), raw(truth_settings);
  EkfInitialState init;
  init.position_m = Vector3(0, 0, 5);
  init.velocity_m_s = Vector3(1, 0, 0);
  for (Ekf* e : {&truth, &calibrated, &raw}) e->initialise(init);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  const double rho_g = truth_settings.water_density_kg_m3 * truth_settings.gravity_m_s2;
  for (int k = 1; k <= 300; ++k) {
    ImuSample m;
    m.time_s = 0.01 * k;
    m.angular_rate_rad_s = Vector3(0.01 * n(rng), 0.01 * n(rng), 0.05 + 0.01 * n(rng));
    m.specific_force_m_s2 = Vector3(0.02 * n(rng), 0.02 * n(rng), -kGravity + 0.02 * n(rng));
    for (Ekf* e : {&truth, &calibrated, &raw}) e->predict(m);
    if (k % 20 == 0) {  // a true reading at 0.123 s before this sample, delivered now
      DvlMeasurement d;
      d.time_s = m.time_s - 0.123;
      d.velocity_m_s = Vector3(1.0 + 0.05 * n(rng), 0.02 * n(rng), 0.01 * n(rng));
      d.std_m_s = Vector3::Constant(0.05);
      const UpdateResult t = truth.update_dvl(d);
      ASSERT_EQ(t.status, Status::ok) << t.reason;
      DvlMeasurement off = d;
      off.time_s = m.time_s;
      off.velocity_m_s *= 1.015;
      off.std_m_s *= 1.015;
      const UpdateResult r = calibrated.update_dvl(off);
      ASSERT_EQ(r.status, Status::ok) << r.reason;
      EXPECT_TRUE(r.replayed);  // 0.123 s late by its true time
      raw.update_dvl(off);
    }
    if (k % 10 == 5) {
      DepthMeasurement p;
      p.time_s = m.time_s;
      p.pressure_Pa = truth_settings.atmospheric_pressure_Pa + rho_g * (5.0 + 0.01 * n(rng));
      p.std_Pa = 0.01 * rho_g;
      ASSERT_EQ(truth.update_depth(p).status, Status::ok);
      p.pressure_Pa += 0.2 * rho_g;
      ASSERT_EQ(calibrated.update_depth(p).status, Status::ok);
      raw.update_depth(p);
    }
  }
  EXPECT_LT((calibrated.position() - truth.position()).norm(), 1e-9);
  EXPECT_LT((calibrated.velocity() - truth.velocity()).norm(), 1e-9);
  EXPECT_LT((calibrated.covariance() - truth.covariance()).cwiseAbs().maxCoeff(), 1e-9);
  // Uncorrected, the same readings put the filter 0.2 m deep and 1.5 % fast.
  EXPECT_GT(std::abs(raw.position().z() - truth.position().z()), 0.1);
  EXPECT_GT(std::abs(raw.velocity().x() - truth.velocity().x()), 0.01);
  // The settings check the ranges the vehicle file holds them to.
  EkfSettings bad = truth_settings;
  bad.sensor(NavSensor::dvl).calibration.scale_factor = 2.0;
  bad.sensor(NavSensor::depth).calibration.time_offset_s = std::nan("");
  try {
    Ekf e(bad);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 2u);
    EXPECT_EQ(e.issues()[0].to_string(),
              "ekf.sensors.dvl.calibration.scale_factor = 2: must be finite and in [0.5, 1.5]");
    EXPECT_EQ(e.issues()[1].to_string(),
              "ekf.sensors.depth.calibration.time_offset_s = nan: must be finite and in [-1, 1] s");
  }
}

TEST(Ekf, ImuCalibrationIsSubtractedFromEverySample) {
  // Two filters over one motion: one fed the true IMU readings, one fed readings with a gyro bias
  // of 0.0012 rad/s and an accelerometer bias of 20 mg per axis, told so by its calibration (a
  // mount turned by pi about x, as ALPHA's: the biases are in the sensor's frame). They must
  // agree; a third, fed the biased readings without the calibration, drifts.
  EkfSettings truth_settings = mems_settings();
  truth_settings.imu_mount = Pose::from_rpy(Vector3(0.15, 0.0, 0.1), Vector3(kPi, 0.0, 0.0));
  EkfSettings calibrated_settings = truth_settings;
  const Vector3 bg(0.0012, -0.0008, 0.0011), ba(0.19, -0.2, 0.15);
  calibrated_settings.imu_calibration.gyro_bias_rad_s = bg;
  calibrated_settings.imu_calibration.accel_bias_m_s2 = ba;
  Ekf truth(truth_settings), calibrated(calibrated_settings), raw(truth_settings);
  for (Ekf* e : {&truth, &calibrated, &raw}) e->initialise(EkfInitialState{});
  const Matrix3 Rt = truth_settings.imu_mount.rotation().transpose();
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 1; k <= 500; ++k) {
    ImuSample m;
    m.time_s = 0.01 * k;
    m.angular_rate_rad_s = Rt * Vector3(0.01 * n(rng), 0.01 * n(rng), 0.05 + 0.01 * n(rng));
    m.specific_force_m_s2 = Rt * Vector3(0.02 * n(rng), 0.02 * n(rng), -kGravity + 0.02 * n(rng));
    truth.predict(m);
    ImuSample off = m;
    off.angular_rate_rad_s += bg;
    off.specific_force_m_s2 += ba;
    calibrated.predict(off);
    raw.predict(off);
  }
  EXPECT_LT((calibrated.position() - truth.position()).norm(), 1e-9);
  EXPECT_LT((calibrated.velocity() - truth.velocity()).norm(), 1e-9);
  EXPECT_LT((calibrated.covariance() - truth.covariance()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((raw.position() - truth.position()).norm(), 0.5);  // 0.3 m/s² over 5 s: ~3 m
  // The settings check the vehicle file's ranges.
  EkfSettings bad = truth_settings;
  bad.imu_calibration.gyro_bias_rad_s = Vector3(0.0, 0.5, 0.0);
  try {
    Ekf e(bad);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].to_string(),
              "ekf.imu_calibration.gyro_bias_rad_s = [0, 0.5, 0]: must be finite and in [-0.1, 0.1] rad/s, each axis");
  }
}

TEST(Ekf, TooOldOrReplayOffIsRejectedNeverFusedAtTheWrongTime) {
  EkfSettings s;
  s.history_length = 50;
  Ekf ekf(s);
  ekf.initialise(EkfInitialState{});
  ImuSample imu;
  imu.specific_force_m_s2 = Vector3(0, 0, -kGravity);
  for (int k = 1; k <= 100; ++k) {
    imu.time_s = 0.01 * k;
    ekf.predict(imu);
  }
  EXPECT_NEAR(ekf.replay_horizon_s(), 0.51, 1e-9);
  DepthMeasurement d;
  d.time_s = 0.3;
  d.pressure_Pa = s.atmospheric_pressure_Pa;
  const NavErrorMatrix P = ekf.covariance();
  UpdateResult r = ekf.update_depth(d);
  EXPECT_EQ(r.status, Status::rejected);
  EXPECT_STREQ(r.reason, "late measurement older than the replay history");
  EXPECT_EQ(ekf.covariance(), P);
  d.time_s = 0.6;
  EXPECT_EQ(ekf.update_depth(d).status, Status::ok);
  EXPECT_EQ(ekf.health(NavSensor::depth).rejected_late, 1);
  s.replay = false;
  Ekf no_replay(s);
  no_replay.initialise(EkfInitialState{});
  for (int k = 1; k <= 10; ++k) {
    imu.time_s = 0.01 * k;
    no_replay.predict(imu);
  }
  d.time_s = 0.05;
  EXPECT_STREQ(no_replay.update_depth(d).reason,
               "late measurement (stamped before the filter time), replay off");
}

TEST(Ekf, MeasurementsDroppedFromTheirRingBoundTheReplay) {
  // The IMU ring reaches back 1 s, the measurement ring holds 3 measurements: a late measurement
  // never restarts before a dropped one, and a full ring keeps the ones the replay needs.
  EkfSettings s = mems_settings();
  s.measurement_history_length = 3;
  Ekf small(s);
  s.measurement_history_length = 200;
  Ekf in_order(s);
  EkfInitialState init;
  init.velocity_m_s = Vector3(0.5, 0.0, 0.1);
  small.initialise(init);
  in_order.initialise(init);
  ImuSample imu;
  imu.specific_force_m_s2 = Vector3(0.01, 0, -kGravity);
  DepthMeasurement d;
  d.std_Pa = 500.0;
  auto depth_at = [&](double t, double z) {
    DepthMeasurement m = d;
    m.time_s = t;
    m.pressure_Pa = s.atmospheric_pressure_Pa + s.water_density_kg_m3 * s.gravity_m_s2 * z;
    return m;
  };
  for (int k = 1; k <= 100; ++k) {
    imu.time_s = 0.01 * k;
    small.predict(imu);
    in_order.predict(imu);
    if (k % 10 == 0) {
      const UpdateResult rs = small.update_depth(depth_at(imu.time_s, 0.1 * imu.time_s - 0.04));
      ASSERT_EQ(rs.status, Status::ok) << rs.reason << " at k = " << k;
      ASSERT_EQ(in_order.update_depth(depth_at(imu.time_s, 0.1 * imu.time_s - 0.04)).status, Status::ok);
    }
    if (k == 75) ASSERT_EQ(in_order.update_depth(depth_at(0.755, 0.04)).status, Status::ok);
  }
  // Kept: the measurements at 0.8, 0.9, 1.0; dropped: 0.7 and before.
  EXPECT_NEAR(small.replay_horizon_s(), 0.7, 1e-9);
  EXPECT_STREQ(small.update_depth(depth_at(0.65, 0.04)).reason,
               "late measurement older than the replay history");
  const UpdateResult r = small.update_depth(depth_at(0.755, 0.04));
  EXPECT_EQ(r.status, Status::ok) << r.reason;
  EXPECT_TRUE(r.replayed);
  // Same result as fusing it in order, the three later measurements included.
  EXPECT_LT((small.position() - in_order.position()).norm(), 1e-9);
  EXPECT_LT((small.covariance() - in_order.covariance()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(small.replay_horizon_s(), 0.755, 1e-9);
}

TEST(Ekf, CovarianceStaysSymmetricPositiveDefiniteOverLongRandomRuns) {
  for (unsigned seed = 0; seed < 4; ++seed) {
    std::mt19937 rng(100 + seed);
    std::normal_distribution<double> n(0.0, 1.0);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    EkfSettings s = mems_settings();
    s.gating = false;  // inconsistent measurements get fused: the hardest case for P
    Ekf ekf = random_filter(rng, s);
    double t = ekf.time_s();
    double min_eig = kInf;
    for (int k = 0; k < 5000; ++k) {
      t += 0.01;
      ImuSample imu;
      imu.time_s = t;
      imu.angular_rate_rad_s = Vector3(n(rng), n(rng), n(rng)) * 0.2;
      imu.specific_force_m_s2 = Vector3(n(rng), n(rng), n(rng)) * 0.5 + Vector3(0, 0, -kGravity);
      ekf.predict(imu);
      const double pick = u(rng);
      if (pick < 0.2) {
        DvlMeasurement d;
        d.time_s = t - 0.3 * u(rng);  // some late
        d.velocity_m_s = Vector3(n(rng), n(rng), n(rng));
        d.std_m_s = Vector3::Constant(0.01 + 0.1 * u(rng));
        ekf.update_dvl(d);
      } else if (pick < 0.3) {
        DepthMeasurement d;
        d.time_s = t;
        d.pressure_Pa = 101325.0 + 1e4 * (1.0 + n(rng));
        ekf.update_depth(d);
      } else if (pick < 0.35) {
        AttitudeMeasurement a;
        a.time_s = t;
        a.rpy_rad = Vector3(n(rng), n(rng), n(rng));
        ekf.update_attitude(a);
      } else if (pick < 0.37) {
        PositionFix f;
        f.time_s = t;
        f.position = Vector3(n(rng), n(rng), n(rng)) * 50.0;
        f.covariance_m2 = Matrix3::Identity() * (0.01 + u(rng));
        ekf.update_position(f);
      }
      const NavErrorMatrix& P = ekf.covariance();
      ASSERT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0) << "step " << k;
      if (k % 250 == 0) {
        const Eigen::SelfAdjointEigenSolver<NavErrorMatrix> es(P);
        min_eig = std::min(min_eig, es.eigenvalues().minCoeff());
        ASSERT_GT(es.eigenvalues().minCoeff(), 0.0) << "seed " << seed << " step " << k;
      }
    }
    EXPECT_GT(min_eig, 0.0);
    EXPECT_TRUE(ekf.position().allFinite());
  }
}

TEST(Ekf, DvlDropoutCovarianceCoversTheErrorAndShrinksBack) {
  // DVL + depth + AHRS + a USBL fix every 5 s; the DVL is lost from 40 s to 100 s.
  RunOptions o;
  o.duration_s = 130.0;
  o.dvl_off_from = 40.0;
  o.dvl_off_to = 100.0;
  o.usbl_every = 500;
  const int runs = 20;
  const auto at = [&](double t) { return static_cast<std::size_t>(std::round(t / o.imu_dt)) - 1; };
  double nees_end = 0.0, sigma_before = 0.0, sigma_end = 0.0, sigma_back = 0.0, err_end = 0.0;
  for (int i = 0; i < runs; ++i) {
    Simulated sim(mems_settings(), o, 500u + static_cast<unsigned>(i));
    const RunStats st = sim.run();
    // Position NEES averaged over the last 10 s of the dropout, then over the runs.
    double nees = 0.0;
    for (std::size_t k = at(90.0); k <= at(100.0) - 1; ++k) nees += st.nees_pos[k];
    nees_end += nees / static_cast<double>(at(100.0) - at(90.0)) / runs;
    sigma_before += st.pos_sigma_h[at(40.0) - 1] / runs;
    sigma_end += st.pos_sigma_h[at(100.0) - 1] / runs;
    sigma_back += st.pos_sigma_h[at(130.0)] / runs;
    err_end += st.pos_err_h[at(100.0) - 1] / runs;
  }
  std::printf("horizontal sigma: before %.3f m, end of dropout %.3f m (mean error %.3f m), 30 s after "
              "%.3f m; position NEES %.2f\n",
              sigma_before, sigma_end, err_end, sigma_back, nees_end);
  EXPECT_GT(sigma_end, 1.5 * sigma_before);   // grew while dead-reckoning on the IMU
  EXPECT_LT(sigma_back, 1.1 * sigma_before);  // back within 30 s of the DVL's return
  // The covariance covers the error: mean position NEES within the two-sided 95 % band of
  // χ²(3·runs)/runs (samples within a run are correlated: `runs` independent draws, conservative).
  EXPECT_GT(nees_end, chi2_quantile(3.0 * runs, 0.025) / runs);
  EXPECT_LT(nees_end, chi2_quantile(3.0 * runs, 0.975) / runs);
}

TEST(Ekf, MonteCarloNeesAndNisInsideTheirChiSquareBounds) {
  RunOptions o;
  o.duration_s = 60.0;
  const int runs = 50;
  std::vector<double> mean_nees;
  double nis_sum[4] = {}, nis_dof[4] = {};
  long rejected = 0;
  for (int i = 0; i < runs; ++i) {
    Simulated sim(mems_settings(), o, 1000u + static_cast<unsigned>(i));
    const RunStats st = sim.run();
    if (mean_nees.empty()) mean_nees.assign(st.nees.size(), 0.0);
    for (std::size_t k = 0; k < st.nees.size(); ++k) mean_nees[k] += st.nees[k] / runs;
    for (int j = 0; j < 4; ++j) {
      nis_sum[j] += st.nis_sum[j];
      nis_dof[j] += static_cast<double>(st.nis_dof[j]);
    }
    rejected += st.rejected;
  }
  // Time average of the run-averaged NEES over the second half (after the initial transient).
  // Samples in time are correlated, so the band is that of χ²(kN·runs)/runs (the conservative
  // choice: effectively `runs` independent draws).
  double avg = 0.0;
  const std::size_t from = mean_nees.size() / 2;
  for (std::size_t k = from; k < mean_nees.size(); ++k) avg += mean_nees[k];
  avg /= static_cast<double>(mean_nees.size() - from);
  const double lo = chi2_quantile(kN * runs, 0.025) / runs, hi = chi2_quantile(kN * runs, 0.975) / runs;
  std::printf("time-averaged NEES %.3f in [%.3f, %.3f]\n", avg, lo, hi);
  EXPECT_GT(avg, lo);
  EXPECT_LT(avg, hi);
  // NIS: innovations of a consistent filter are white, so the sum over every update of a sensor is
  // χ²(total dimension).
  const char* names[4] = {"dvl", "depth", "attitude", "usbl"};
  for (int j = 0; j < 4; ++j) {
    const double mean = nis_sum[j] / nis_dof[j];
    const double l = chi2_quantile(nis_dof[j], 0.025) / nis_dof[j], u = chi2_quantile(nis_dof[j], 0.975) / nis_dof[j];
    std::printf("NIS per dof %-8s %.4f in [%.4f, %.4f]\n", names[j], mean, l, u);
    EXPECT_GT(mean, l) << names[j];
    EXPECT_LT(mean, u) << names[j];
  }
  EXPECT_LT(rejected, 100);  // the 0.999 gate drops about 1 in 1000 good measurements
}

TEST(Ekf, ZeroSensorErrorSigmaHoldsThoseStatesAtZeroAndLeavesAValidFilter) {
  // The defaults: no DVL scale, heading bias or depth offset is estimated. Their covariance rows
  // stay exactly 0 under predict and every update, the estimates stay 0 (a measurement carrying
  // such an error cannot move them), and the other 15 states keep a positive-definite covariance.
  RunOptions o;
  o.duration_s = 20.0;
  EkfSettings s = mems_settings();
  s.dvl_scale_factor_std = s.heading_bias_std_rad = s.depth_bias_std_m = 0.0;
  Ekf ekf(s);
  EkfInitialState init;
  init.position_m = truth_at(0.0).p;
  init.velocity_m_s = truth_at(0.0).v;
  init.orientation = Quaternion(truth_at(0.0).R);
  ekf.initialise(init);
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 1; k <= 2000; ++k) {
    const double t = 0.01 * k;
    const Truth tr = truth_at(t);
    ImuSample imu;
    imu.time_s = t;
    imu.angular_rate_rad_s = tr.omega;
    imu.specific_force_m_s2 = specific_force(tr);
    ASSERT_EQ(ekf.predict(imu).status, Status::ok);
    if (k % 20 == 0) {
      DvlMeasurement d;
      d.time_s = t;
      d.velocity_m_s = 1.02 * s.sensor(NavSensor::dvl).mount.rotation().transpose() *
                       (tr.R.transpose() * tr.v + tr.omega.cross(s.sensor(NavSensor::dvl).mount.position_m));
      ekf.update_dvl(d);
      DepthMeasurement z;
      z.time_s = t;
      z.pressure_Pa = 101325.0 + 1025.0 * kGravity * (tr.p.z() + 0.3);
      ekf.update_depth(z);
      AttitudeMeasurement a;
      a.time_s = t;
      a.rpy_rad = euler_from_rotation(tr.R * s.sensor(NavSensor::attitude).mount.rotation()) +
                  Vector3(0.0, 0.0, 0.02 * n(rng));
      ekf.update_attitude(a);
    }
  }
  const NavErrorMatrix& P = ekf.covariance();
  EXPECT_EQ(P.bottomRows<3>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(P.rightCols<3>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(ekf.dvl_scale_factor(), 0.0);
  EXPECT_EQ(ekf.heading_bias(), 0.0);
  EXPECT_EQ(ekf.depth_bias(), 0.0);
  EXPECT_EQ(ekf.dvl_scale_factor_std(), 0.0);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 15, 15>> es(P.topLeftCorner<15, 15>());
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  EXPECT_TRUE(ekf.position().allFinite());
  // The unmodelled 2 % scale and 0.3 m offset went into velocity and depth instead.
  EXPECT_GT(std::abs(ekf.position().z() - truth_at(20.0).p.z()), 0.2);
  // A negative σ is a ConfigError naming the field.
  s.dvl_scale_factor_std = -0.01;
  try {
    Ekf bad(s);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.issues()[0].to_string(), "ekf.dvl_scale_factor_std = -0.01: must be >= 0");
  }
}

TEST(Ekf, ScaleFactorAndHeadingBiasConvergeWithPositionFixesAndStayAtTheirPriorWithout) {
  // At the surface: GPS-like position fixes (1 m, 1 Hz) while moving at ~1.1 m/s and turning. The
  // DVL's 1 % scale factor and the AHRS's 1° heading bias become observable (DVL speed against the
  // fixes' track speed; the AHRS yaw against the track's heading). Submerged (DVL, depth, AHRS
  // only) there is no absolute reference: their σ stays near the prior (what little it shrinks comes
  // from this trajectory's ±0.3 m/s speed changes seen by the accelerometers against the DVL and the
  // initial NED velocity), and the errors stay inside it.
  RunOptions surface;
  surface.duration_s = 300.0;
  surface.usbl_every = 100;
  surface.usbl_std = 1.0;
  RunOptions submerged = surface;
  submerged.usbl_every = 1 << 30;
  const EkfSettings s = mems_settings();
  const double s0 = s.dvl_scale_factor_std, b0 = s.heading_bias_std_rad;
  const int runs = 6;
  double s_std = 0.0, b_std = 0.0, s_std_sub = 0.0, b_std_sub = 0.0, s_z = 0.0, b_z = 0.0;
  double s_z_sub = 0.0, b_z_sub = 0.0;
  for (int i = 0; i < runs; ++i) {
    const RunStats a = Simulated(s, surface, 3000u + static_cast<unsigned>(i)).run();
    s_std += a.s_std / runs;
    b_std += a.bpsi_std / runs;
    // normalised errors: their mean square is 1 for an honest filter
    s_z += std::pow((a.s_est - a.s_true) / a.s_std, 2) / runs;
    b_z += std::pow((a.bpsi_est - a.bpsi_true) / a.bpsi_std, 2) / runs;
    const RunStats b = Simulated(s, submerged, 3000u + static_cast<unsigned>(i)).run();
    s_std_sub += b.s_std / runs;
    b_std_sub += b.bpsi_std / runs;
    s_z_sub += std::pow((b.s_est - b.s_true) / b.s_std, 2) / runs;
    b_z_sub += std::pow((b.bpsi_est - b.bpsi_true) / b.bpsi_std, 2) / runs;
  }
  std::printf("surface: scale sigma %.4f %% (prior %.2f %%), heading bias sigma %.3f deg (prior %.2f); "
              "mean z^2 %.2f, %.2f; submerged: %.4f %%, %.3f deg, mean z^2 %.2f, %.2f\n",
              100 * s_std, 100 * s0, b_std * 180 / kPi, b0 * 180 / kPi, s_z, b_z, 100 * s_std_sub,
              b_std_sub * 180 / kPi, s_z_sub, b_z_sub);
  EXPECT_LT(s_std, 0.3 * s0);
  EXPECT_LT(b_std, 0.5 * b0);
  // χ²(6)/6 is below 16.8/6 = 2.8 with 99 %
  EXPECT_LT(s_z, 2.8);
  EXPECT_LT(b_z, 2.8);
  EXPECT_GT(s_std_sub, 0.5 * s0);
  EXPECT_GT(b_std_sub, 0.5 * b0);
  EXPECT_GT(s_std_sub, 5.0 * s_std);  // an order of magnitude less information than with fixes
  EXPECT_GT(b_std_sub, 5.0 * b_std);
  EXPECT_LT(s_z_sub, 2.8);
  EXPECT_LT(b_z_sub, 2.8);
}

TEST(Ekf, PredictAndEveryUpdateAllocateNothing) {
  EkfSettings s = mems_settings();
  s.datum = GeodeticPosition{43.0, -70.0, 0.0};
  Ekf ekf(s);
  ekf.initialise(EkfInitialState{});
  ImuSample imu;
  imu.specific_force_m_s2 = Vector3(0, 0, -kGravity);
  DvlMeasurement dvl;
  DvlMeasurement dvl2;  // one axis invalid: the 2-row correction (every measurement size is covered)
  dvl2.valid = {{true, false, true}};
  DepthMeasurement depth;
  depth.pressure_Pa = 101325.0;
  GpsFix gps;
  gps.lat_deg = 43.0;
  gps.lon_deg = -70.0;
  AttitudeMeasurement att;
  att.rpy_rad = euler_from_rotation(s.sensor(NavSensor::attitude).mount.rotation());
  HeadingMeasurement hd;
  hd.heading_rad = att.rpy_rad.z();
  PositionFix pos;
  // A calibrated DVL (stamped 0.15 s late: every reading fused by replay) and depth sensor.
  EkfSettings sc = s;
  sc.sensor(NavSensor::dvl).calibration.scale_factor = 1.01;
  sc.sensor(NavSensor::dvl).calibration.time_offset_s = 0.15;
  sc.sensor(NavSensor::depth).calibration.zero_offset_m = 0.2;
  Ekf calibrated(sc);
  calibrated.initialise(EkfInitialState{});
  long allocations = 0;
  int ok = 0, calibrated_replayed = 0;
  {
    test::AllocationCounter counter;
    for (int k = 1; k <= 600; ++k) {  // wraps the IMU and measurement rings
      const double t = 0.01 * k;
      imu.time_s = t;
      ok += ekf.predict(imu).status == Status::ok;
      calibrated.predict(imu);
      dvl.time_s = depth.time_s = gps.time_s = att.time_s = hd.time_s = pos.time_s = t;
      ok += ekf.update_dvl(dvl).status == Status::ok;
      ok += ekf.update_depth(depth).status == Status::ok;
      if (k % 20 == 0) {
        calibrated_replayed += calibrated.update_dvl(dvl).replayed;
        calibrated.update_depth(depth);
      }
      if (k % 10 == 5) {
        dvl2.time_s = t;
        ok += ekf.update_dvl(dvl2).status == Status::ok;
      }
      if (k % 10 == 0) {
        ok += ekf.update_gps(gps).status == Status::ok;
        ok += ekf.update_attitude(att).status == Status::ok;
        ok += ekf.update_heading(hd).status == Status::ok;
        ok += ekf.update_position(pos).status == Status::ok;
        depth.time_s = t - 0.5;  // late: replay
        ok += ekf.update_depth(depth).status == Status::ok;
      }
      (void)ekf.health(NavSensor::dvl);
      (void)ekf.state12();
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(ok, 600 * 3 + 60 * 5);
  EXPECT_EQ(calibrated_replayed, 30);
  EXPECT_EQ(calibrated.health(NavSensor::dvl).accepted, 30);
}

TEST(Ekf, SettingsValidationReportsEveryViolation) {
  EkfSettings s;
  s.gyro_noise_rad_s_sqrtHz = -1.0;
  s.gate_probability = 1.5;
  s.history_length = 0;
  s.sensor(NavSensor::dvl).timeout_s = 0.0;
  try {
    Ekf ekf(s);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 4u);
    EXPECT_EQ(e.issues()[0].to_string(), "ekf.gyro_noise_rad_s_sqrtHz = -1: must be > 0");
    EXPECT_EQ(e.issues()[1].path, "ekf.gate_probability");
    EXPECT_EQ(e.issues()[2].path, "ekf.history_length");
    EXPECT_EQ(e.issues()[3].path, "ekf.sensors.dvl.timeout_s");
  }
  Ekf ekf;
  EkfInitialState init;
  init.position_std_m = Vector3(1, 0, 1);
  try {
    ekf.initialise(init);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.issue().path, "initial.position_std_m");
  }
  GpsFix bad;
  bad.lat_deg = 95.0;
  EXPECT_THROW(ekf.initialise_from_gps(bad, AttitudeMeasurement{}), InputError);
  EXPECT_FALSE(ekf.initialised());
}

TEST(Ekf, InitialisesFromGpsAndAhrsAtTheSurfaceWithMounts) {
  EkfSettings s = mems_settings();
  s.sensor(NavSensor::gps).mount = Pose::from_rpy(Vector3(-0.2, 0.0, -0.5), Vector3::Zero());
  Ekf ekf(s);
  const Vector3 rpy(0.02, -0.03, 1.2);
  const Matrix3 R = rotation_from_euler(rpy);
  AttitudeMeasurement a;
  a.time_s = 2.0;
  a.rpy_rad = euler_from_rotation(R * s.sensor(NavSensor::attitude).mount.rotation());
  GpsFix g;
  g.time_s = 2.0;
  g.lat_deg = 55.7;
  g.lon_deg = 12.5;
  g.alt_m = 0.0;
  ekf.initialise_from_gps(g, a);
  ASSERT_TRUE(ekf.local_ned().has_value());
  EXPECT_EQ(ekf.local_ned()->datum().lat_deg, 55.7);
  EXPECT_LT((ekf.rpy() - rpy).norm(), 1e-9);
  // The CG is the antenna minus its lever arm: the antenna is at the datum.
  EXPECT_LT((ekf.position() + R * Vector3(-0.2, 0.0, -0.5)).norm(), 1e-9);
  EXPECT_DOUBLE_EQ(ekf.time_s(), 2.0);
  EXPECT_NEAR(ekf.covariance()(0, 0), 4.0, 1e-12);
  // A GPS fix 10 m north of the datum pulls the filter north.
  g.time_s = 2.0;
  g.lat_deg = 55.7 + 10.0 / 111000.0;
  const UpdateResult r = ekf.update_gps(g);
  EXPECT_EQ(r.status, Status::ok) << r.reason;
  EXPECT_GT(ekf.position().x(), 3.0);
}

TEST(Ekf, PresetsSetTheImuGrade) {
  // The defaults are the `mems` unit (Xsens MTi-630 class), to the digits written in the header.
  const EkfSettings m = EkfSettings::preset("mems"), d{};
  EXPECT_NEAR(m.gyro_noise_rad_s_sqrtHz, d.gyro_noise_rad_s_sqrtHz, 1e-4 * d.gyro_noise_rad_s_sqrtHz);
  EXPECT_NEAR(m.accel_noise_m_s2_sqrtHz, d.accel_noise_m_s2_sqrtHz, 1e-4 * d.accel_noise_m_s2_sqrtHz);
  EXPECT_NEAR(m.gyro_bias_walk_rad_s2_sqrtHz, d.gyro_bias_walk_rad_s2_sqrtHz,
              1e-4 * d.gyro_bias_walk_rad_s2_sqrtHz);
  EXPECT_NEAR(m.accel_bias_walk_m_s3_sqrtHz, d.accel_bias_walk_m_s3_sqrtHz,
              1e-4 * d.accel_bias_walk_m_s3_sqrtHz);
  EXPECT_NEAR(m.gyro_bias_std_rad_s, d.gyro_bias_std_rad_s, 1e-4 * d.gyro_bias_std_rad_s);
  EXPECT_NEAR(m.accel_bias_std_m_s2, d.accel_bias_std_m_s2, 1e-4 * d.accel_bias_std_m_s2);
  // The tactical unit is the HG1700 class: ARW 0.125 deg/sqrt(h), gyro bias 1 deg/h, accel bias 1 mg.
  const EkfSettings t = EkfSettings::preset("tactical");
  EXPECT_NEAR(t.gyro_noise_rad_s_sqrtHz, 0.125 * kPi / 180.0 / 60.0, 1e-12);  // 3.636e-5
  EXPECT_NEAR(t.gyro_bias_std_rad_s * 180.0 / kPi * 3600.0, 1.0, 0.01);       // 1 deg/h
  EXPECT_NEAR(t.accel_bias_std_m_s2, 1e-3 * kGravity, 1e-12);
  // Bias walk = bias instability * sqrt(2 / tau) of the same spec.
  const ImuSpec ts = ImuSpec::preset("tactical");
  EXPECT_NEAR(t.gyro_bias_walk_rad_s2_sqrtHz,
              ts.gyro_bias_instability_rad_s * std::sqrt(2.0 / ts.gyro_bias_time_constant_s), 1e-18);
  t.validate();
  try {
    EkfSettings::preset("navy");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.issues()[0].to_string(), "ekf.preset = navy: expected one of mems, tactical");
  }
}

TEST(Ekf, SettingsFromVehicleHonourTheImuPresetThenItsSpecs) {
  Vehicle v;
  SensorConfig imu;
  imu.name = "imu0";
  imu.type = SensorType::imu;
  imu.rate_Hz = 100.0;
  imu.preset = "tactical";
  imu.specs = {{"accel_noise_m_s2_sqrtHz", 7e-4}};  // a spec on top of the preset wins
  v.sensors = {imu};
  const EkfSettings s = EkfSettings::from_vehicle(v);
  const EkfSettings t = EkfSettings::preset("tactical");
  EXPECT_EQ(s.gyro_noise_rad_s_sqrtHz, t.gyro_noise_rad_s_sqrtHz);
  EXPECT_EQ(s.gyro_bias_walk_rad_s2_sqrtHz, t.gyro_bias_walk_rad_s2_sqrtHz);
  EXPECT_EQ(s.gyro_bias_std_rad_s, t.gyro_bias_std_rad_s);
  EXPECT_EQ(s.accel_bias_std_m_s2, t.accel_bias_std_m_s2);
  EXPECT_EQ(s.accel_noise_m_s2_sqrtHz, 7e-4);
  EXPECT_NE(s.gyro_noise_rad_s_sqrtHz, EkfSettings{}.gyro_noise_rad_s_sqrtHz);
  v.sensors[0].preset = "navy";
  try {
    EkfSettings::from_vehicle(v);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.issues()[0].to_string(), "sensors.imu0.preset = navy: expected one of mems, tactical");
  }
}

TEST(Ekf, SettingsFromVehicleTakeMountsAndImuSpecs) {
  Vehicle v;
  v.body.water_density_kg_m3 = 1000.0;
  SensorConfig imu;
  imu.type = SensorType::imu;
  imu.rate_Hz = 100.0;
  imu.specs = {{"gyro_noise_rad_s_sqrtHz", 3e-4}, {"gyro_bias_instability_rad_s", 1e-4},
               {"gyro_bias_time_constant_s", 200.0}};
  SensorConfig dvl;
  dvl.type = SensorType::dvl;
  dvl.mount = Pose::from_rpy(Vector3(-0.3, 0, 0.1), Vector3(0, 0, 0.5));
  dvl.rate_Hz = 5.0;
  SensorConfig second_dvl = dvl;
  second_dvl.mount = Pose::from_rpy(Vector3(1.0, 0, 0), Vector3::Zero());
  v.sensors = {imu, dvl, second_dvl};
  v.sensors[0].calibration.gyro_bias_rad_s = Vector3(1e-3, -2e-3, 5e-4);
  v.sensors[0].calibration.accel_bias_m_s2 = Vector3(0.02, 0.0, -0.01);
  const EkfSettings s = EkfSettings::from_vehicle(v);
  EXPECT_EQ(s.imu_calibration, v.sensors[0].calibration);  // the IMU's calibration, as the others'
  EXPECT_EQ(s.gyro_noise_rad_s_sqrtHz, 3e-4);
  EXPECT_NEAR(s.gyro_bias_walk_rad_s2_sqrtHz, 1e-4 * std::sqrt(2.0 / 200.0), 1e-15);
  EXPECT_EQ(s.sensor(NavSensor::dvl).mount, dvl.mount);
  EXPECT_EQ(s.sensor(NavSensor::dvl).timeout_s, 2.0);
  EXPECT_EQ(s.water_density_kg_m3, 1000.0);
}

TEST(Ekf, SettingsFromVehicleTakeTheSensorErrorFiguresTheSimulatorDraws) {
  // The DVL's and AHRS's presets (sensors/aiding_spec.hpp) and the specs on top, as the
  // simulated sensors read the same entries.
  Vehicle v;
  SensorConfig dvl;
  dvl.name = "dvl0";
  dvl.type = SensorType::dvl;
  dvl.preset = "a50";
  dvl.rate_Hz = 8.0;
  SensorConfig ahrs;
  ahrs.name = "ahrs0";
  ahrs.type = SensorType::ahrs;
  ahrs.preset = "mems";
  ahrs.rate_Hz = 50.0;
  SensorConfig depth;
  depth.type = SensorType::depth;
  depth.specs = {{"noise_m", 0.01}, {"bias_m", 0.03}};
  v.sensors = {dvl, ahrs, depth};
  EkfSettings s = EkfSettings::from_vehicle(v);
  EXPECT_EQ(s.dvl_scale_factor_std, 0.0101);
  EXPECT_EQ(s.dvl_scale_factor_std, dvl_settings(dvl).scale_error);
  EXPECT_EQ(s.heading_bias_std_rad, ahrs_settings(ahrs).heading_bias_rad);
  EXPECT_NEAR(s.heading_bias_std_rad, kPi / 180.0, 1e-15);
  EXPECT_EQ(s.depth_bias_std_m, 0.03);
  v.sensors[0].specs = {{"scale_error", 0.002}};
  v.sensors[1].specs = {{"heading_bias_rad", 0.0}};
  s = EkfSettings::from_vehicle(v);
  EXPECT_EQ(s.dvl_scale_factor_std, 0.002);
  EXPECT_EQ(s.heading_bias_std_rad, 0.0);
  v.sensors[0].preset = "a60";
  try {
    EkfSettings::from_vehicle(v);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.issues()[0].to_string(), "sensors.dvl0.preset = a60: expected one of a50, dvl_0p2");
  }
}

TEST(Ekf, ReportedHeadingBudgetIsNotCountedTwiceAndStartsCorrelatedWithTheBias) {
  // An AHRS reporting σ = √(0.2² + 1²)° with a 1° bias state: the yaw update fuses 0.2°, so the
  // innovation variance is P_ψψ + σ_bψ² + 0.2°², not + 1.02°² on top. Level, body = sensor axes.
  EkfSettings s;
  s.heading_bias_std_rad = 1.0 * kPi / 180.0;
  const double white = 0.2 * kPi / 180.0, reported = std::hypot(white, s.heading_bias_std_rad);
  Ekf ekf(s);
  AttitudeMeasurement a;
  a.rpy_rad = Vector3(0.0, 0.0, 0.7);
  a.std_rad = Vector3(0.003, 0.003, reported);
  GpsFix g;
  g.lat_deg = 55.7;
  g.lon_deg = 12.6;
  ekf.initialise_from_gps(g, a);
  // δθ_z = −b_ψ − n: its variance the whole budget, its covariance with δb_ψ minus the bias part.
  const NavErrorMatrix& P = ekf.covariance();
  EXPECT_NEAR(P(8, 8), reported * reported, 1e-12);
  EXPECT_NEAR(P(8, 16), -s.heading_bias_std_rad * s.heading_bias_std_rad, 1e-12);
  EXPECT_NEAR(P(16, 16), s.heading_bias_std_rad * s.heading_bias_std_rad, 1e-15);
  // Innovation variance of a yaw: H P Hᵀ + R with H = (δθ_z: 1, δb_ψ: 1): P_θθ + 2 P_θb + P_bb = white²,
  // then + R = white²: the NIS of a 1-white-σ residual is 1/2.
  HeadingMeasurement h;
  h.heading_rad = 0.7 + std::sqrt(2.0) * white;
  h.std_rad = reported;
  const UpdateResult r = ekf.update_heading(h);
  ASSERT_EQ(r.status, Status::ok) << r.reason;
  EXPECT_NEAR(r.mahalanobis_sq, 1.0, 1e-6);
  s.heading_std_includes_bias = false;  // then R = reported²
  Ekf plain(s);
  plain.initialise_from_gps(g, a);
  const UpdateResult r2 = plain.update_heading(h);
  const double S2 = (white * white + s.heading_bias_std_rad * s.heading_bias_std_rad) + reported * reported;
  EXPECT_NEAR(r2.mahalanobis_sq, 2.0 * white * white / S2, 1e-6);
}

}  // namespace
}  // namespace mvp
