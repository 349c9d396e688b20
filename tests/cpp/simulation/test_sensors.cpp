// Simulated sensors: the measurement equations (specific force at rest, lever arms, mounting
// rotations), noise and bias statistics over many seeded samples (white-noise std, Allan deviation of
// the white noise, turn-on bias spread, Gauss–Markov variance growth and saturation), DVL lock and
// dropouts, GPS only at the surface, timing on the simulation clock, determinism, errors and no
// allocation. The presets and the settings from the vehicle config: tests/cpp/sensors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/core/rotation.hpp"
#include "mvp/simulation/sensors.hpp"
#include "mvp/simulation/simulator.hpp"
#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

constexpr double kDeg = kPi / 180.0;

SensorTruth at_rest(double time_s = 0.0, const Vector3& rpy = Vector3::Zero()) {
  SensorTruth t;
  t.time_s = time_s;
  t.orientation = quaternion_from_euler(rpy);
  return t;
}

double stddev(const std::vector<double>& x) {
  double m = 0.0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}

double rms(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s / static_cast<double>(x.size()));
}

void expect_near3(const Vector3& a, const Vector3& b, double tol) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
}

// ---- IMU measurement equations (noise-free settings) ---------------------------------------------

TEST(ImuModel, SpecificForceAtRestIsMinusGravityInTheImuFrame) {
  ImuModel level(ImuSettings{}, 1);
  ImuSample s;
  ASSERT_EQ(level.sample(at_rest(), s), Status::ok);
  expect_near3(s.specific_force_m_s2, Vector3(0.0, 0.0, -kGravity), 1e-12);
  expect_near3(s.angular_rate_rad_s, Vector3::Zero(), 1e-15);

  // Rolled 30°, pitched −20°: f = −Rᵀ g_n, |f| = g.
  const Vector3 rpy(30.0 * kDeg, -20.0 * kDeg, 2.0);
  ImuModel tilted(ImuSettings{}, 1);
  ASSERT_EQ(tilted.sample(at_rest(0.0, rpy), s), Status::ok);
  const Vector3 expected = -(rotation_from_euler(rpy).transpose() * Vector3(0.0, 0.0, kGravity));
  expect_near3(s.specific_force_m_s2, expected, 1e-12);
  EXPECT_NEAR(s.specific_force_m_s2.x(), -kGravity * std::sin(20.0 * kDeg), 1e-12);  // nose up: −x
  EXPECT_NEAR(s.specific_force_m_s2.norm(), kGravity, 1e-12);
}

TEST(ImuModel, LeverArmAddsCentripetalAndTangentialAcceleration) {
  ImuSettings cfg;
  cfg.mount.position_m = Vector3(0.8, 0.0, 0.0);  // 0.8 m ahead of the CG
  ImuModel imu(cfg, 2);
  SensorTruth t = at_rest();
  t.velocity[5] = 0.5;                                  // r = 0.5 rad/s yaw rate
  t.angular_acceleration_body = Vector3(0.0, 0.0, 0.2);  // ṙ = 0.2 rad/s²
  t.linear_acceleration_body = Vector3(0.1, 0.0, 0.0);
  ImuSample s;
  ASSERT_EQ(imu.sample(t, s), Status::ok);
  // a + ω̇ × r + ω × (ω × r) = (0.1 − 0.25·0.8, 0.2·0.8, 0); gravity −g on z.
  expect_near3(s.specific_force_m_s2, Vector3(0.1 - 0.2, 0.16, -kGravity), 1e-12);
  expect_near3(s.angular_rate_rad_s, Vector3(0.0, 0.0, 0.5), 1e-15);
}

TEST(ImuModel, MountingRotationTurnsBothVectorsIntoTheImuFrame) {
  ImuSettings cfg;
  cfg.mount = Pose::from_rpy(Vector3::Zero(), Vector3(0.0, 0.0, kPi / 2));  // IMU x = body y
  ImuModel imu(cfg, 3);
  SensorTruth t = at_rest();
  t.velocity.tail<3>() = Vector3(0.1, 0.2, 0.3);
  t.linear_acceleration_body = Vector3(1.0, 0.0, 0.0);
  ImuSample s;
  ASSERT_EQ(imu.sample(t, s), Status::ok);
  // Body x → IMU −y, body y → IMU x.
  expect_near3(s.angular_rate_rad_s, Vector3(0.2, -0.1, 0.3), 1e-12);
  expect_near3(s.specific_force_m_s2, Vector3(0.0, -1.0, -kGravity), 1e-12);
}

TEST(ImuModel, SpecificForceFromTheSimulatorMatchesItsAcceleration) {
  Vehicle v = load_vehicle(std::string(MVP_SOURCE_DIR) + "/examples/alpha/vehicle.yaml");
  Simulator sim(v);
  Vector12 s0 = Vector12::Zero();
  s0[2] = 10.0;
  s0[6] = 0.5;   // surging, so drag decelerates the vehicle
  s0[11] = 0.3;  // and turning
  sim.reset(s0);
  sim.step(0.2);
  const SensorTruth t = sensor_truth(sim);
  const Vector6 nu_dot = sim.acceleration();
  const Vector3 w = sim.state().velocity.tail<3>();
  const Vector3 a = nu_dot.head<3>() + w.cross(sim.state().velocity.head<3>());
  expect_near3(t.linear_acceleration_body, a, 1e-12);
  expect_near3(sim.linear_acceleration_body(), a, 1e-12);
  EXPECT_LT(t.linear_acceleration_body.x(), -1e-3);  // decelerating, so the test can fail
  ImuModel imu(ImuSettings{}, 4);
  ImuSample m;
  ASSERT_EQ(imu.sample(t, m), Status::ok);
  const Vector3 g_body = sim.state().orientation.conjugate() * Vector3(0.0, 0.0, kGravity);
  expect_near3(m.specific_force_m_s2, a - g_body, 1e-12);
}

TEST(ImuModel, ReportsTheMeanOverEachIntervalOfEveryObservedTruth) {
  // ω_z(t) = A sin(2π f t) shown every 1 ms, sampled at 100 Hz: each sample is the interval mean
  // A (cos 2πf t₀ − cos 2πf t₁) / (2πf Δ), not the instantaneous value (they differ by ~8 % here).
  ImuSettings cfg;
  cfg.rate_Hz = 100.0;
  ImuModel imu(cfg, 8);
  const double a = 1.0, w = 2.0 * kPi * 5.0;
  int samples = 0;
  double worst = 0.0, worst_instant = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    SensorTruth t = at_rest(k * 1e-3);
    t.velocity[5] = a * std::sin(w * t.time_s);
    ImuSample s;
    if (imu.poll(t, s) && s.time_s > 0.0) {
      const double t1 = s.time_s, t0 = t1 - 0.01;
      const double mean = a * (std::cos(w * t0) - std::cos(w * t1)) / (w * 0.01);
      worst = std::max(worst, std::abs(s.angular_rate_rad_s.z() - mean));
      worst_instant = std::max(worst_instant, std::abs(s.angular_rate_rad_s.z() - t.velocity[5]));
      ++samples;
    }
  }
  EXPECT_EQ(samples, 100);
  EXPECT_LT(worst, 2e-4);          // trapezoid error over 10 sub-steps
  EXPECT_GT(worst_instant, 0.05);  // the instantaneous value is not what it reports
}

// ---- IMU statistics ------------------------------------------------------------------------------

TEST(ImuModel, WhiteNoiseStdAndAllanDeviationMatchTheDensity) {
  ImuSettings cfg = ImuSettings::preset("mems");
  cfg.gyro_bias_instability_rad_s = cfg.accel_bias_instability_m_s2 = 0.0;
  cfg.gyro_turn_on_bias_rad_s = cfg.accel_turn_on_bias_m_s2 = 0.0;
  ImuModel imu(cfg, 5);
  const int n = 40000;  // 200 s at 200 Hz
  std::vector<double> gx, az;
  gx.reserve(n);
  az.reserve(n);
  ImuSample s;
  for (int k = 0; k < n; ++k) {
    ASSERT_EQ(imu.sample(at_rest(k / cfg.rate_Hz), s), Status::ok);
    gx.push_back(s.angular_rate_rad_s.x());
    az.push_back(s.specific_force_m_s2.z() + kGravity);
  }
  const double sg = cfg.gyro_noise_rad_s_sqrtHz * std::sqrt(cfg.rate_Hz);
  const double sa = cfg.accel_noise_m_s2_sqrtHz * std::sqrt(cfg.rate_Hz);
  EXPECT_NEAR(stddev(gx) / sg, 1.0, 0.02);  // the estimate's own spread is 1/√(2n) = 0.35 %
  EXPECT_NEAR(stddev(az) / sa, 1.0, 0.02);

  // Allan deviation at cluster time T = 1 s: white noise of density N gives σ_A(T) = N / √T, so
  // σ_A(1 s) reads off the angle-random-walk density (non-overlapping clusters, 199 differences).
  const int m = static_cast<int>(cfg.rate_Hz);
  std::vector<double> means;
  for (int c = 0; c + m <= n; c += m) {
    double sum = 0.0;
    for (int k = c; k < c + m; ++k) sum += gx[static_cast<std::size_t>(k)];
    means.push_back(sum / m);
  }
  double avar = 0.0;
  for (std::size_t c = 1; c < means.size(); ++c) avar += std::pow(means[c] - means[c - 1], 2);
  avar /= 2.0 * static_cast<double>(means.size() - 1);
  EXPECT_NEAR(std::sqrt(avar) / cfg.gyro_noise_rad_s_sqrtHz, 1.0, 0.15);  // ±3σ of the estimate
}

TEST(ImuModel, TurnOnBiasSpreadsAcrossSeedsAndStaysConstantInARun) {
  ImuSettings cfg;
  cfg.gyro_turn_on_bias_rad_s = 0.01;
  cfg.accel_turn_on_bias_m_s2 = 0.05;
  std::vector<double> g, a;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    ImuModel imu(cfg, seed);
    ImuSample s0, s1;
    ASSERT_EQ(imu.sample(at_rest(0.0), s0), Status::ok);
    ASSERT_EQ(imu.sample(at_rest(100.0), s1), Status::ok);
    ASSERT_EQ(s0.angular_rate_rad_s, s1.angular_rate_rad_s);  // no noise, no in-run wander
    for (int i = 0; i < 3; ++i) {
      g.push_back(s0.angular_rate_rad_s[i]);
      a.push_back(s0.specific_force_m_s2[i] + (i == 2 ? kGravity : 0.0));
    }
  }
  EXPECT_NEAR(rms(g) / 0.01, 1.0, 0.1);  // 1200 draws: the estimate's spread is 2 %
  EXPECT_NEAR(rms(a) / 0.05, 1.0, 0.1);
}

TEST(ImuModel, GaussMarkovBiasGrowsLikeARandomWalkThenSaturatesAtTheInstability) {
  // β(0) = 0, so Var β(t) = σ² (1 − e^{−2t/τ}): ≈ 2σ² t/τ for t ≪ τ (the random-walk regime of an
  // Allan plot), → σ² for t ≫ τ (the bias-instability floor). Measured over 300 seeds × 3 axes.
  ImuSettings cfg;
  cfg.rate_Hz = 1.0;  // the Gauss–Markov step is exact for any step, so a slow rate tests the same
  cfg.gyro_bias_instability_rad_s = 1e-4;
  cfg.gyro_bias_time_constant_s = 100.0;
  const double sigma = cfg.gyro_bias_instability_rad_s, tau = cfg.gyro_bias_time_constant_s;
  const std::vector<double> lags = {5.0, 50.0, 1000.0};
  std::vector<std::vector<double>> at(lags.size());
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    ImuModel imu(cfg, 1000 + seed);
    ImuSample s;
    std::size_t next = 0;
    for (int k = 0; next < lags.size(); ++k) {
      const double t = k / cfg.rate_Hz;
      ASSERT_EQ(imu.sample(at_rest(t), s), Status::ok);
      if (std::abs(t - lags[next]) < 1e-9) {
        for (int i = 0; i < 3; ++i) at[next].push_back(s.angular_rate_rad_s[i]);
        ++next;
      }
    }
  }
  for (std::size_t j = 0; j < lags.size(); ++j) {
    const double expected = sigma * std::sqrt(1.0 - std::exp(-2.0 * lags[j] / tau));
    EXPECT_NEAR(rms(at[j]) / expected, 1.0, 0.1) << "t = " << lags[j] << " s";
  }
  // The random-walk approximation holds at the short lag (2.5 % low there), not at the long one.
  EXPECT_NEAR(rms(at[0]) / (sigma * std::sqrt(2.0 * lags[0] / tau)), 1.0, 0.12);
  EXPECT_LT(rms(at[2]) / (sigma * std::sqrt(2.0 * lags[2] / tau)), 0.4);
}

// ---- DVL ---------------------------------------------------------------------------------------

TEST(DvlModel, BottomLockOnlyBetweenMinAndMaxAltitudeOverTheSeafloor) {
  DvlSettings cfg;
  cfg.mount.position_m = Vector3(0.0, 0.0, 0.5);  // 0.5 m below the CG
  cfg.max_altitude_m = 50.0;
  cfg.min_altitude_m = 0.5;
  SensorEnvironment env;
  env.seafloor_depth_m = 80.0;
  DvlModel dvl(cfg, env, 6);
  DvlMeasurement s;
  const char* why = nullptr;
  SensorTruth t = at_rest();
  t.velocity[0] = 1.0;
  t.position_m.z() = 29.4;  // DVL at 29.9: altitude 50.1
  EXPECT_EQ(dvl.sample(t, s, &why), Status::rejected);
  EXPECT_NEAR(dvl.altitude_m(), 50.1, 1e-12);
  EXPECT_EQ(s.velocity_m_s, Vector3::Zero());
  EXPECT_FALSE(s.bottom_lock);
  EXPECT_STREQ(why, "no bottom lock: altitude above max_altitude_m");
  t.position_m.z() = 29.6;  // altitude 49.9
  EXPECT_EQ(dvl.sample(t, s, &why), Status::ok);
  EXPECT_TRUE(s.bottom_lock);
  EXPECT_NEAR(s.velocity_m_s.x(), 1.0, 1e-12);
  t.position_m.z() = 79.2;  // altitude 0.3
  EXPECT_EQ(dvl.sample(t, s, &why), Status::rejected);
  EXPECT_STREQ(why, "no bottom lock: altitude below min_altitude_m");
}

TEST(DvlModel, LeverArmAndMountingRotation) {
  DvlSettings cfg;
  cfg.mount = Pose::from_rpy(Vector3(-0.5, 0.2, 0.3), Vector3(0.0, 0.0, kPi / 4));  // yawed 45°
  DvlModel dvl(cfg, SensorEnvironment{}, 7);
  SensorTruth t = at_rest();
  t.position_m.z() = 60.0;
  t.velocity << 1.0, 0.1, 0.0, 0.05, -0.02, 0.4;
  DvlMeasurement s;
  ASSERT_EQ(dvl.sample(t, s), Status::ok);
  const Vector3 v = t.velocity.head<3>() + t.velocity.tail<3>().cross(cfg.mount.position_m);
  expect_near3(s.velocity_m_s, cfg.mount.rotation().transpose() * v, 1e-12);
  EXPECT_GT(std::abs(v.y() - 0.1), 0.1);  // the lever arm matters here
}

TEST(DvlModel, ScaleErrorNoiseAndDropoutStatistics) {
  // Scale error: one draw per unit, s ~ N(0, σ_s²).
  DvlSettings cfg;
  cfg.scale_error = 0.01;
  std::vector<double> scales;
  SensorTruth t = at_rest();
  t.position_m.z() = 70.0;
  t.velocity[0] = 2.0;
  for (std::uint64_t seed = 0; seed < 800; ++seed) {
    DvlModel dvl(cfg, SensorEnvironment{}, seed);
    DvlMeasurement s;
    ASSERT_EQ(dvl.sample(t, s), Status::ok);
    EXPECT_DOUBLE_EQ(s.velocity_m_s.x(), 2.0 * (1.0 + dvl.scale_factor_error()));
    scales.push_back(dvl.scale_factor_error());
  }
  EXPECT_NEAR(rms(scales) / 0.01, 1.0, 0.1);

  // Noise and dropouts.
  DvlSettings a50 = DvlSettings::preset("a50");
  a50.scale_error = 0.0;
  DvlModel dvl(a50, SensorEnvironment{}, 11);
  std::vector<double> ex;
  int dropped = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    DvlMeasurement s;
    const char* why = nullptr;
    const Status st = dvl.sample(t, s, &why);
    if (st == Status::rejected) {
      EXPECT_STREQ(why, "dropout");
      EXPECT_TRUE(s.bottom_lock);
      EXPECT_FALSE(s.valid[0] || s.valid[1] || s.valid[2]);
      ++dropped;
    } else {
      ex.push_back(s.velocity_m_s.x() - 2.0);
    }
  }
  EXPECT_NEAR(stddev(ex) / a50.velocity_noise_m_s, 1.0, 0.03);
  DvlMeasurement last;
  dvl.sample(t, last);
  EXPECT_EQ(last.std_m_s, Vector3::Constant(a50.velocity_noise_m_s));  // what the unit reports
  const double p = a50.dropout_probability;
  EXPECT_NEAR(dropped / double(n), p, 4.0 * std::sqrt(p * (1 - p) / n));
}

// ---- depth, GPS, AHRS ----------------------------------------------------------------------------

TEST(DepthModel, LeverArmPressureNoiseAndBias) {
  DepthSettings cfg;
  cfg.mount.position_m = Vector3(1.0, 0.0, 0.0);
  SensorEnvironment env;
  env.water_density_kg_m3 = 1000.0;
  DepthModel depth(cfg, env, 12);
  SensorTruth t = at_rest(0.0, Vector3(0.0, 10.0 * kDeg, 0.0));  // nose up: the port is shallower
  t.position_m.z() = 20.0;
  DepthMeasurement s;
  ASSERT_EQ(depth.sample(t, s), Status::ok);
  const double rho_g = 1000.0 * kGravity;
  EXPECT_NEAR((s.pressure_Pa - 101325.0) / rho_g, 20.0 - std::sin(10.0 * kDeg), 1e-9);
  EXPECT_EQ(s.std_Pa, 1.0);  // noise-free: the 1 Pa floor

  cfg.noise_m = 0.02;
  cfg.bias_m = 0.1;
  std::vector<double> biases, noise;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    DepthModel d(cfg, env, seed);
    biases.push_back(d.bias_m());
  }
  DepthModel d(cfg, env, 99);
  for (int k = 0; k < 10000; ++k) {
    ASSERT_EQ(d.sample(t, s), Status::ok);
    noise.push_back((s.pressure_Pa - 101325.0) / rho_g - (20.0 - std::sin(10.0 * kDeg)) - d.bias_m());
  }
  EXPECT_NEAR(rms(biases) / 0.1, 1.0, 0.12);
  EXPECT_NEAR(stddev(noise) / 0.02, 1.0, 0.04);
  EXPECT_NEAR(s.std_Pa, rho_g * 0.02, 1e-9);
}

TEST(GpsModel, FixOnlyAtTheSurfaceWithTheStatedNoise) {
  GpsSettings cfg;
  cfg.mount.position_m = Vector3(0.0, 0.0, -0.4);  // mast 0.4 m above the CG
  cfg.horizontal_noise_m = 2.0;
  cfg.vertical_noise_m = 4.0;
  const LocalNed datum(55.7, 12.6, 0.0);
  GpsModel gps(cfg, datum, 13);
  GpsFix s;
  const char* why = nullptr;
  SensorTruth t = at_rest();
  t.position_m = Vector3(10.0, -5.0, 0.5);  // antenna 0.1 m under water
  EXPECT_EQ(gps.sample(t, s, &why), Status::rejected);
  EXPECT_STREQ(why, "no fix: antenna below max_depth_m");
  t.position_m.z() = 0.3;  // antenna 0.1 m above the water
  std::vector<double> n, e, d;
  for (int k = 0; k < 10000; ++k) {
    ASSERT_EQ(gps.sample(t, s, &why), Status::ok);
    const Vector3 ned = datum.to_ned(s.lat_deg, s.lon_deg, s.alt_m);
    n.push_back(ned.x() - 10.0);
    e.push_back(ned.y() + 5.0);
    d.push_back(ned.z() + 0.1);
  }
  EXPECT_EQ(s.horizontal_std_m, 2.0);
  EXPECT_EQ(s.vertical_std_m, 4.0);
  EXPECT_GT(s.lat_deg, 55.7);  // 10 m north of the datum
  EXPECT_NEAR(rms(n) / 2.0, 1.0, 0.04);
  EXPECT_NEAR(rms(e) / 2.0, 1.0, 0.04);
  EXPECT_NEAR(rms(d) / 4.0, 1.0, 0.04);
}

TEST(AhrsModel, HeadingBiasAcrossSeedsAndNoise) {
  const AhrsSettings mems = AhrsSettings::preset("mems");
  std::vector<double> biases;
  for (std::uint64_t seed = 0; seed < 500; ++seed) biases.push_back(AhrsModel(mems, seed).heading_bias_rad());
  EXPECT_NEAR(rms(biases) / (1.0 * kDeg), 1.0, 0.12);

  AhrsModel ahrs(mems, 14);
  const Vector3 rpy(0.1, -0.05, 3.1);  // near ±π: the heading wraps
  std::vector<double> roll, yaw;
  AttitudeMeasurement s;
  for (int k = 0; k < 10000; ++k) {
    ASSERT_EQ(ahrs.sample(at_rest(k * 0.02, rpy), s), Status::ok);
    roll.push_back(s.rpy_rad.x() - rpy.x());
    yaw.push_back(wrap_angle(s.rpy_rad.z() - rpy.z() - ahrs.heading_bias_rad()));
    ASSERT_LE(std::abs(s.rpy_rad.z()), kPi);
  }
  EXPECT_NEAR(stddev(roll) / mems.attitude_noise_rad, 1.0, 0.04);
  EXPECT_NEAR(stddev(yaw) / mems.heading_noise_rad, 1.0, 0.04);
  EXPECT_NEAR(s.std_rad.z(), std::hypot(0.2, 1.0) * kDeg, 1e-12);  // the whole heading budget
  EXPECT_EQ(heading_of(s).heading_rad, s.rpy_rad.z());

  AhrsSettings mounted;
  mounted.mount = Pose::from_rpy(Vector3::Zero(), Vector3(0.0, 0.0, 0.5));
  AhrsModel m(mounted, 1);
  ASSERT_EQ(m.sample(at_rest(0.0, Vector3(0.0, 0.0, 1.0)), s), Status::ok);
  EXPECT_NEAR(s.rpy_rad.z(), 1.5, 1e-12);
}

TEST(MagnetometerModel, ReadsSoftAndHardIronOfTheRotatedFieldWithItsNoise) {
  SensorEnvironment env;
  env.magnetic_field_ned_T = Vector3(17e-6, 1.5e-6, 47e-6);
  MagnetometerSettings cfg;  // noise-free, no per-run iron
  cfg.mount = Pose::from_rpy(Vector3::Zero(), Vector3(0.0, 0.0, 0.5));
  Matrix3 d;
  d << 0.08, 0.04, -0.03, 0.04, -0.07, 0.03, -0.03, 0.03, 0.05;
  const Vector3 h(15e-6, -12e-6, 9e-6);
  MagnetometerModel mag(cfg, env, 1, h, d);
  const Vector3 rpy(0.1, -0.3, 2.0);
  MagnetometerSample s;
  ASSERT_EQ(mag.sample(at_rest(0.0, rpy), s), Status::ok);
  const Matrix3 R = quaternion_from_euler(rpy).toRotationMatrix();
  const Vector3 want = (Matrix3::Identity() + d) * cfg.mount.rotation().transpose() * R.transpose() * env.magnetic_field_ned_T + h;
  expect_near3(s.field_T, want, 1e-18);
  EXPECT_TRUE(mag.soft_iron().isApprox(Matrix3::Identity() + d, 1e-15));

  // The preset's white noise and per-run hard iron (1σ 2 µT per axis over many units).
  const MagnetometerSettings mems = MagnetometerSettings::preset("mems");
  std::vector<double> hx, noise;
  for (std::uint64_t seed = 0; seed < 400; ++seed) hx.push_back(MagnetometerModel(mems, env, seed).hard_iron_T().x());
  EXPECT_NEAR(rms(hx) / mems.hard_iron_T, 1.0, 0.12);
  MagnetometerModel unit(mems, env, 3);
  MagnetometerSample first;
  ASSERT_EQ(unit.sample(at_rest(0.0), first), Status::ok);
  for (int k = 1; k < 5000; ++k) {
    ASSERT_EQ(unit.sample(at_rest(0.1 * k), s), Status::ok);
    noise.push_back(s.field_T.y() - first.field_T.y());
  }
  EXPECT_NEAR(stddev(noise) / mems.noise_T, 1.0, 0.05);  // less the first sample, a constant offset
  EXPECT_EQ(s.std_T, mems.noise_T);

  // A soft iron that is not positive definite, or not symmetric, is refused.
  EXPECT_THROW(MagnetometerModel(cfg, env, 1, Vector3::Zero(), Matrix3::Identity() * -0.9), ConfigError);
  Matrix3 skewed = Matrix3::Zero();
  skewed(0, 1) = 0.1;
  EXPECT_THROW(MagnetometerModel(cfg, env, 1, Vector3::Zero(), skewed), ConfigError);
}

TEST(SensorSuite, MagnetometerMountErrorsReachTheModel) {
  Vehicle v = load_vehicle(std::string(MVP_SOURCE_DIR) + "/examples/alpha/vehicle.yaml");
  SensorSuiteSettings cfg;
  cfg.mount_errors.mag_rpy_rad = Vector3(0.0, 0.0, 0.1);
  cfg.mount_errors.mag_hard_iron_T = Vector3(1e-5, 0.0, 0.0);
  SensorSuite with(v, cfg);
  SensorSuite without(v, SensorSuiteSettings{});
  ASSERT_NE(with.magnetometer(), nullptr);
  EXPECT_NEAR(with.magnetometer()->hard_iron_T().x() - without.magnetometer()->hard_iron_T().x(), 1e-5, 1e-18);
  const Quaternion extra = without.magnetometer()->settings().mount.orientation.conjugate() *
                           with.magnetometer()->settings().mount.orientation;
  EXPECT_NEAR(euler_from_quaternion(extra).z(), 0.1, 1e-12);
}

TEST(UsblModel, FixesAreDeliveredLateWithRangeDependentNoise) {
  UsblSettings cfg;
  cfg.rate_Hz = 1.0;
  cfg.latency_s = 2.5;
  cfg.mount.position_m = Vector3(0.0, 0.0, -0.2);
  UsblModel usbl(cfg, SensorEnvironment{}, 1);  // noise-free: positions exact
  SensorTruth t = at_rest();
  t.velocity[0] = 1.0;
  std::vector<PositionFix> got;
  std::vector<double> delivered_at;
  for (int k = 0; k <= 1000; ++k) {  // 10 s in 10 ms steps, moving north at 1 m/s
    t.time_s = 0.01 * k;
    t.position_m = Vector3(t.time_s, 0.0, 30.0);
    PositionFix f;
    if (usbl.poll(t, f)) {
      got.push_back(f);
      delivered_at.push_back(t.time_s);
    }
  }
  ASSERT_EQ(got.size(), 8u);  // taken at 0..10 s, delivered 2.5 s later: 0..7
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_NEAR(got[i].time_s, static_cast<double>(i), 1e-9);
    EXPECT_NEAR(delivered_at[i] - got[i].time_s, 2.5, 1e-9);
    expect_near3(got[i].position, Vector3(got[i].time_s, 0.0, 29.8), 1e-12);  // at its stamp
    EXPECT_EQ(got[i].frame, PositionFrame::ned);
  }
  EXPECT_EQ(usbl.pending(), 3);
  EXPECT_EQ(usbl.dropped(), 0);

  // σ = √(σ₀² + (k ρ)²): at 30 m and 300 m slant range.
  cfg.latency_s = 0.0;
  cfg.position_noise_m = 0.1;
  cfg.range_noise_fraction = 0.01;
  for (double depth : {30.0, 300.0}) {
    UsblModel m(cfg, SensorEnvironment{}, 7);
    std::vector<double> e;
    const double expected = std::hypot(0.1, 0.01 * (depth - 0.2));
    PositionFix f;
    for (int k = 0; k < 3000; ++k) {
      SensorTruth tk = at_rest(k * 1.0);
      tk.position_m.z() = depth;
      ASSERT_TRUE(m.poll(tk, f));
      for (int i = 0; i < 3; ++i) e.push_back(f.position[i] - (i == 2 ? depth - 0.2 : 0.0));
    }
    EXPECT_NEAR(rms(e) / expected, 1.0, 0.05) << depth;
    EXPECT_NEAR(f.covariance_m2(0, 0), expected * expected, 1e-12);
  }
  UsblSettings bad;
  bad.latency_s = -1.0;
  bad.range_noise_fraction = std::nan("");
  try {
    UsblModel m(bad, SensorEnvironment{}, 0);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.issues().size(), 2u) << e.what();
  }
}

// ---- timing, determinism, presets, config, errors, allocation ---------------------------------------

TEST(SensorModels, EachSensorSamplesAtItsRateOnTheSimulationClock) {
  Vehicle v = load_vehicle(std::string(MVP_SOURCE_DIR) + "/examples/alpha/vehicle.yaml");
  Simulator sim(v);
  Vector12 s0 = Vector12::Zero();
  s0[2] = 20.0;
  sim.reset(s0);
  ImuModel imu(ImuSettings::preset("mems"), 1);  // 200 Hz
  DvlModel dvl(DvlSettings::preset("a50"), SensorEnvironment{}, 2);  // 8 Hz
  GpsModel gps(GpsSettings{}, LocalNed(0.0, 0.0, 0.0), 3);  // 1 Hz, underwater here
  int n_imu = 0, n_dvl = 0, n_gps = 0, gps_fixes = 0;
  double last_imu = -1.0;
  bool regular = true;
  for (int k = 0; k < 2000; ++k) {  // 2 s in 1 ms steps
    const SensorTruth t = sensor_truth(sim);
    ImuSample is;
    if (imu.poll(t, is)) {
      if (last_imu >= 0.0 && std::abs(is.time_s - last_imu - 0.005) > 1e-6) regular = false;
      last_imu = is.time_s;
      ++n_imu;
    }
    DvlMeasurement ds;
    Status st;
    if (dvl.poll(t, ds, st)) ++n_dvl;
    GpsFix gs;
    if (gps.poll(t, gs, st)) {
      ++n_gps;
      if (st == Status::ok) ++gps_fixes;
    }
    sim.step(0.001);
  }
  EXPECT_EQ(n_imu, 400);
  EXPECT_TRUE(regular);
  EXPECT_EQ(n_dvl, 16);
  EXPECT_EQ(n_gps, 2);
  EXPECT_EQ(gps_fixes, 0);

  // Stepping past sample times skips them and resumes on the grid.
  SensorClock clock(10.0);
  clock.advance(0.0);
  EXPECT_NEAR(clock.next_time_s(), 0.1, 1e-12);
  clock.advance(0.35);
  EXPECT_NEAR(clock.next_time_s(), 0.4, 1e-12);
}

TEST(SensorModels, DeterministicPerSeed) {
  auto run = [](std::uint64_t seed) {
    ImuModel imu(ImuSettings::preset("tactical"), seed);
    DvlModel dvl(DvlSettings::preset("dvl_0p2"), SensorEnvironment{}, seed);
    std::vector<double> out;
    SensorTruth t = at_rest();
    t.position_m.z() = 50.0;
    t.velocity[0] = 1.0;
    for (int k = 0; k < 200; ++k) {
      t.time_s = k * 0.01;
      ImuSample s;
      imu.sample(t, s);
      out.push_back(s.angular_rate_rad_s.x());
      out.push_back(s.specific_force_m_s2.y());
      DvlMeasurement d;
      dvl.sample(t, d);
      out.push_back(d.velocity_m_s.x());
    }
    return out;
  };
  EXPECT_EQ(run(42), run(42));
  EXPECT_NE(run(42), run(43));
}

TEST(SensorModels, BadSettingsThrowNamingEveryField) {
  DvlSettings d;
  d.rate_Hz = -1.0;
  d.min_altitude_m = 10.0;
  d.max_altitude_m = 5.0;
  d.dropout_probability = 1.0;
  try {
    DvlModel dvl(d, SensorEnvironment{}, 0);
    FAIL();
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 3u) << e.what();
    EXPECT_EQ(e.issues()[0].to_string(), "dvl.rate_Hz = -1: must be > 0 and finite");
    EXPECT_EQ(e.issues()[1].to_string(), "dvl.max_altitude_m = 5: must be finite and > min_altitude_m (10)");
    EXPECT_EQ(e.issues()[2].path, "dvl.dropout_probability");
  }
  ImuSettings i;
  i.gyro_bias_time_constant_s = 0.0;
  i.accel_noise_m_s2_sqrtHz = std::nan("");
  i.mount.orientation = Quaternion(2.0, 0.0, 0.0, 0.0);
  try {
    ImuModel imu(i, 0);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.issues().size(), 3u) << e.what();
  }
  SensorEnvironment env;
  env.seafloor_depth_m = 0.0;
  EXPECT_THROW(DvlModel(DvlSettings{}, env, 0), ConfigError);
  EXPECT_THROW(GpsModel(GpsSettings{0.0}, LocalNed(0.0, 0.0, 0.0), 0), ConfigError);
  AhrsSettings no_rate;
  no_rate.rate_Hz = std::nan("");
  EXPECT_THROW(AhrsModel(no_rate, 0), ConfigError);
}

TEST(SensorModels, NonFiniteTruthGivesFallbackAndLeavesTheOutputAlone) {
  ImuModel imu(ImuSettings{}, 0);
  ImuSample s;
  s.time_s = -7.0;
  SensorTruth t = at_rest(1.0);
  t.velocity[0] = std::nan("");
  EXPECT_EQ(imu.sample(t, s), Status::fallback);
  EXPECT_EQ(s.time_s, -7.0);
  ASSERT_EQ(imu.sample(at_rest(2.0), s), Status::ok);
  EXPECT_EQ(imu.sample(at_rest(1.0), s), Status::fallback);  // time ran backwards
  DvlModel dvl(DvlSettings{}, SensorEnvironment{}, 0);
  DvlMeasurement ds;
  const char* why = nullptr;
  EXPECT_EQ(dvl.sample(t, ds, &why), Status::fallback);
  EXPECT_STREQ(why, "truth not finite");
}

TEST(SensorModels, SamplingAllocatesNothing) {
  Vehicle v = load_vehicle(std::string(MVP_SOURCE_DIR) + "/examples/alpha/vehicle.yaml");
  Simulator sim(v);
  Vector12 s0 = Vector12::Zero();
  s0[2] = 0.2;
  sim.reset(s0);
  ImuModel imu(ImuSettings::preset("mems"), 1);
  DvlModel dvl(DvlSettings::preset("a50"), SensorEnvironment{}, 2);
  DepthModel depth(DepthSettings{}, SensorEnvironment{}, 3);
  GpsModel gps(GpsSettings{}, LocalNed(10.0, 20.0, 0.0), 4);
  AhrsModel ahrs(AhrsSettings::preset("mems"), 5);
  MagnetometerModel mag(MagnetometerSettings::preset("mems"), SensorEnvironment{}, 6);
  MagnetometerSample ms;
  ImuSample is;
  DvlMeasurement ds;
  DepthMeasurement ps;
  GpsFix gs;
  AttitudeMeasurement as;
  Status st = Status::ok;
  double sink = 0.0;
  long allocations = 0;
  {
    test::AllocationCounter counter;
    for (int k = 0; k < 300; ++k) {
      const SensorTruth t = sensor_truth(sim);
      if (imu.poll(t, is)) sink += is.specific_force_m_s2.z();
      if (dvl.poll(t, ds, st)) sink += ds.velocity_m_s.x() + dvl.altitude_m();
      if (depth.poll(t, ps)) sink += ps.pressure_Pa;
      if (gps.poll(t, gs, st)) sink += gs.lat_deg;
      if (ahrs.poll(t, as)) sink += as.rpy_rad.z();
      if (mag.poll(t, ms)) sink += ms.field_T.x();
      sim.step(0.005);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(SensorSuite, SamplesEveryVehicleSensorAtItsRateAllocationFree) {
  Vehicle v = load_vehicle(std::string(MVP_SOURCE_DIR) + "/examples/alpha/vehicle.yaml");
  Simulator sim(v);
  Vector12 s0 = Vector12::Zero();
  s0[2] = 20.0;
  s0[6] = 0.5;
  sim.reset(s0);
  SensorConfig usbl;
  usbl.name = "usbl";
  usbl.type = SensorType::usbl;
  usbl.rate_Hz = 1.0;
  usbl.specs = {{"position_noise_m", 0.5}, {"latency_s", 1.2}};
  v.sensors.push_back(usbl);
  SensorSuiteSettings cfg;
  cfg.environment.seafloor_depth_m = 40.0;
  SensorSuite suite(v, cfg);
  ASSERT_NE(suite.usbl(), nullptr);
  ASSERT_NE(suite.imu(), nullptr);
  ASSERT_NE(suite.dvl(), nullptr);
  ASSERT_NE(suite.gps(), nullptr);
  ASSERT_NE(suite.magnetometer(), nullptr);
  int n_imu = 0, n_dvl = 0, n_depth = 0, n_gps = 0, n_att = 0, n_pos = 0, n_mag = 0, dvl_ok = 0, gps_ok = 0;
  SensorReadings r;
  long allocations = 0;
  {
    test::AllocationCounter counter;
    for (int k = 0; k < 2000; ++k) {  // 2 s in 1 ms steps
      suite.poll(sim, r);
      n_imu += r.has_imu;
      n_dvl += r.has_dvl;
      n_depth += r.has_depth;
      n_gps += r.has_gps;
      n_att += r.has_attitude;
      n_pos += r.has_position;
      n_mag += r.has_magnetometer;
      if (r.has_dvl && r.dvl_status == Status::ok) ++dvl_ok;
      if (r.has_gps && r.gps_status == Status::ok) ++gps_ok;
      sim.step(0.001);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  auto rate = [&](SensorType type) {
    for (const SensorConfig& c : v.sensors) if (c.type == type) return c.rate_Hz;
    return 0.0;
  };
  EXPECT_EQ(n_imu, static_cast<int>(2.0 * rate(SensorType::imu)));
  EXPECT_EQ(n_dvl, static_cast<int>(2.0 * rate(SensorType::dvl)));
  EXPECT_EQ(n_depth, static_cast<int>(2.0 * rate(SensorType::depth)));
  EXPECT_EQ(n_att, static_cast<int>(2.0 * rate(SensorType::ahrs)));
  EXPECT_EQ(n_mag, static_cast<int>(2.0 * rate(SensorType::magnetometer)));
  EXPECT_EQ(n_dvl, dvl_ok);  // 20 m above the seafloor, no dropouts configured: always locked
  EXPECT_GE(n_gps, 1);
  EXPECT_EQ(gps_ok, 0);      // 20 m down
  EXPECT_STREQ(r.gps_reason, "no fix: antenna below max_depth_m");
  EXPECT_EQ(n_pos, suite.usbl() ? 1 : 0);  // alpha has no usbl unless one is added
}

TEST(SensorSuite, MountErrorsMoveTheTrueMountsAndDelayTheDvlAllocationFree) {
  // The true mountings differ from the file's by the mount errors: the DVL reads through R_f · R_e
  // with the scale added, stamped time_offset_s after the truth it measured; the GPS antenna sits
  // at the file's lever arm + the error; the depth reads the offset more.
  Vehicle v = load_vehicle(std::string(MVP_SOURCE_DIR) + "/examples/alpha/vehicle.yaml");
  for (SensorConfig& c : v.sensors) {  // constant errors of the presets off: the injected ones alone
    if (c.type == SensorType::dvl) c.specs.emplace_back("scale_error", 0.0);
    if (c.type == SensorType::dvl) c.specs.emplace_back("velocity_noise_m_s", 0.0);
    if (c.type == SensorType::depth) c.specs = {{"noise_m", 0.0}, {"bias_m", 0.0}};
    if (c.type == SensorType::gps) c.specs = {{"horizontal_noise_m", 0.0}, {"vertical_noise_m", 0.0}};
  }
  SensorSuiteSettings clean, wrong;
  clean.environment.seafloor_depth_m = wrong.environment.seafloor_depth_m = 40.0;
  wrong.mount_errors.dvl_rpy_rad = Vector3(0.5, 1.0, 2.0) * kDeg;
  wrong.mount_errors.dvl_scale = 0.01;
  wrong.mount_errors.dvl_time_offset_s = 0.15;
  wrong.mount_errors.gps_lever_arm_m = Vector3(0.15, -0.05, 0.0);
  wrong.mount_errors.depth_offset_m = 0.2;
  SensorSuite a(v, clean), b(v, wrong);
  const Pose file_dvl = a.dvl()->settings().mount;
  const Quaternion q_true = file_dvl.orientation * quaternion_from_euler(wrong.mount_errors.dvl_rpy_rad);
  EXPECT_NEAR(b.dvl()->settings().mount.orientation.angularDistance(q_true), 0.0, 1e-12);
  EXPECT_NEAR(b.dvl()->scale_factor_error(), 0.01, 1e-15);
  expect_near3(b.gps()->settings().mount.position_m - a.gps()->settings().mount.position_m,
               wrong.mount_errors.gps_lever_arm_m, 1e-15);
  EXPECT_NEAR(b.depth()->bias_m() - a.depth()->bias_m(), 0.2, 1e-15);

  // A turn at 1 m/s: the velocity changes, so a delayed ping differs from a prompt one.
  std::vector<DvlMeasurement> got_a, got_b;
  got_a.reserve(64);
  got_b.reserve(64);
  SensorReadings ra, rb;
  long allocations = 0;
  {
    test::AllocationCounter counter;
    for (int k = 0; k <= 2000; ++k) {
      SensorTruth t = at_rest(0.001 * k, Vector3(0.0, 0.0, 0.2 * 0.001 * k));
      t.position_m = Vector3(0.0, 0.0, 0.0);
      t.velocity << 1.0, 0.0, 0.0, 0.0, 0.0, 0.2;
      a.poll(t, ra);
      b.poll(t, rb);
      if (ra.has_dvl && got_a.size() < got_a.capacity()) got_a.push_back(ra.dvl);
      if (rb.has_dvl && got_b.size() < got_b.capacity()) got_b.push_back(rb.dvl);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  ASSERT_GE(got_b.size(), 8u);
  // b's k-th ping is a's k-th ping, stamped 0.15 s later, read through R_e and the scale.
  const Matrix3 re_t = rotation_from_euler(wrong.mount_errors.dvl_rpy_rad).transpose();
  for (std::size_t k = 0; k + 1 < got_b.size(); ++k) {
    EXPECT_NEAR(got_b[k].time_s, got_a[k].time_s + 0.15, 1e-9);
    expect_near3(got_b[k].velocity_m_s, 1.01 * (re_t * got_a[k].velocity_m_s), 1e-9);
  }
  EXPECT_NEAR(rb.depth.pressure_Pa - ra.depth.pressure_Pa, 0.2 * 1025.0 * kGravity, 1e-6);
}

TEST(SensorSuite, EachSensorKeepsItsStreamAndBadSpecsAreAllReported) {
  Vehicle v = load_vehicle(std::string(MVP_SOURCE_DIR) + "/examples/alpha/vehicle.yaml");
  for (SensorConfig& c : v.sensors) {
    if (c.type == SensorType::imu) c.preset = "mems";
  }
  auto first_imu = [](const Vehicle& veh) {
    SensorSuite suite(veh);
    SensorReadings r;
    suite.poll(at_rest(0.0), r);
    return r.imu.angular_rate_rad_s;
  };
  const Vector3 before = first_imu(v);
  EXPECT_GT(before.norm(), 0.0);  // the preset's noise and biases are on
  Vehicle more = v;
  SensorConfig extra = more.sensors.front();
  extra.name = "imu2";
  more.sensors.push_back(extra);
  EXPECT_EQ(first_imu(more), before);  // appending a sensor leaves the first one's stream alone

  Vehicle bad = v;
  bad.sensors[0].rate_Hz = 0.0;
  bad.sensors[2].specs = {{"scale_error", 0.7}};
  try {
    SensorSuite suite(bad);
    FAIL();
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 2u) << e.what();
    EXPECT_EQ(e.issues()[0].path, "sensors." + bad.sensors[0].name + ".rate_Hz");
    EXPECT_EQ(e.issues()[1].path, "sensors." + bad.sensors[2].name + ".scale_error");
  }
}

}  // namespace
}  // namespace mvp
