// The simulated sensors and the EKF agree on their conventions: frames, lever arms, mounting
// rotations, the IMU's interval means, pressure and DVL lock. The alpha vehicle (IMU, DVL, depth
// sensors mounted off the CG, the IMU and DVL turned upside down) coasts for 60 s at 20 m depth
// with a tactical IMU, a 0.2 %-class DVL, a pressure sensor and USBL fixes arriving 1.2 s late; the EKF, told the same noise
// figures, must keep the truth inside its covariance (NEES) and stay close to it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/navigation/ekf.hpp"
#include "mvp/simulation/sensors.hpp"
#include "mvp/simulation/simulator.hpp"

namespace mvp {
namespace {

struct RunResult {
  double position_nees = 0.0;   // at the end, 3 dof
  double velocity_nees = 0.0;
  double horizontal_error_m = 0.0;
  double distance_m = 0.0;
  Vector3 position_m = Vector3::Zero();  // the filter's, at the end
  long dvl_accepted = 0, depth_accepted = 0, gated = 0, usbl_replayed = 0;
};

struct CoastOptions {
  bool usbl = true;                // USBL fixes (else dead reckoning on the DVL)
  MountErrors errors{};            // the true sensors' departure from the file (simulator side)
  ReadingCalibration dvl_calibration{};  // the vehicle file's DVL `calibration:` (filter side)
};

RunResult coast(std::uint64_t seed, const CoastOptions& options = {}) {
  Vehicle v = load_vehicle(std::string(MVP_SOURCE_DIR) + "/examples/alpha/vehicle.yaml");
  for (SensorConfig& c : v.sensors) {
    if (c.type == SensorType::imu) c.preset = "tactical";
    if (c.type == SensorType::dvl) {
      c.preset = "dvl_0p2";
      c.calibration = options.dvl_calibration;
    }
    if (c.type == SensorType::depth) c.specs = {{"noise_m", 0.01}};
  }
  // A USBL transponder whose fixes arrive 1.2 s late: the EKF must replay them at their stamps.
  if (options.usbl) {
    SensorConfig usbl;
    usbl.name = "usbl";
    usbl.type = SensorType::usbl;
    usbl.rate_Hz = 1.0;
    usbl.specs = {{"position_noise_m", 0.3}, {"range_noise_fraction", 0.005}, {"latency_s", 1.2}};
    v.sensors.push_back(usbl);
  }
  v = validated(v);  // the file as calibrate-sensors writes it: saved and loaded back
  Simulator sim(v);
  Vector12 s0 = Vector12::Zero();
  s0 << 0.0, 0.0, 20.0, 0.02, -0.03, 0.7, 0.8, 0.05, 0.0, 0.0, 0.0, 0.02;
  sim.reset(s0);
  SensorSuiteSettings cfg;
  cfg.environment.seafloor_depth_m = 45.0;
  cfg.environment.water_density_kg_m3 = v.body.water_density_kg_m3;
  cfg.seed = seed;
  cfg.mount_errors = options.errors;
  SensorSuite suite(v, cfg);

  // The filter told what the sensors are by the same YAML entries (mounts, and the IMU's preset
  // as its noise model): one source of truth for the sensor and the filter.
  EkfSettings es = EkfSettings::from_vehicle(v);
  const ImuSettings& imu = suite.imu()->settings();
  EXPECT_EQ(es.gyro_noise_rad_s_sqrtHz, imu.gyro_noise_rad_s_sqrtHz);
  EXPECT_EQ(es.accel_noise_m_s2_sqrtHz, imu.accel_noise_m_s2_sqrtHz);
  EXPECT_EQ(es.gyro_bias_walk_rad_s2_sqrtHz,
            imu.gyro_bias_instability_rad_s * std::sqrt(2.0 / imu.gyro_bias_time_constant_s));
  EXPECT_EQ(es.accel_bias_walk_m_s3_sqrtHz,
            imu.accel_bias_instability_m_s2 * std::sqrt(2.0 / imu.accel_bias_time_constant_s));
  EXPECT_EQ(es.gyro_bias_std_rad_s, imu.gyro_turn_on_bias_rad_s);
  EXPECT_EQ(es.accel_bias_std_m_s2, imu.accel_turn_on_bias_m_s2);
  EXPECT_EQ(es.water_density_kg_m3, v.body.water_density_kg_m3);
  Ekf ekf(es);
  EkfInitialState init;
  init.time_s = 0.0;
  init.position_m = sim.state().position_m;
  init.orientation = sim.state().orientation;
  init.velocity_m_s = sim.state().orientation * sim.state().velocity.head<3>();
  init.position_std_m = Vector3::Constant(0.1);
  init.velocity_std_m_s = Vector3::Constant(0.05);
  init.attitude_std_rad = Vector3(0.005, 0.005, 0.005);
  ekf.initialise(init);

  RunResult out;
  SensorReadings r;
  Vector3 last = sim.state().position_m;
  for (int k = 0; k < 60000; ++k) {  // 60 s in 1 ms steps
    suite.poll(sim, r);
    if (r.has_imu) ekf.predict(r.imu);
    if (r.has_dvl) ekf.update_dvl(r.dvl);
    if (r.has_depth) ekf.update_depth(r.depth);
    if (r.has_position) ekf.update_position(r.position);
    sim.step(0.001);
    out.distance_m += (sim.state().position_m - last).head<2>().norm();
    last = sim.state().position_m;
  }
  const NavErrorMatrix& p = ekf.covariance();
  const Vector3 ep = ekf.position() - sim.state().position_m;
  const Vector3 ev = ekf.velocity() - sim.state().orientation * sim.state().velocity.head<3>();
  out.position_nees = ep.dot(p.block<3, 3>(0, 0).ldlt().solve(ep));
  out.velocity_nees = ev.dot(p.block<3, 3>(3, 3).ldlt().solve(ev));
  out.horizontal_error_m = ep.head<2>().norm();
  out.position_m = ekf.position();
  out.dvl_accepted = ekf.health(NavSensor::dvl).accepted;
  out.depth_accepted = ekf.health(NavSensor::depth).accepted;
  out.gated = ekf.health(NavSensor::dvl).rejected_gate + ekf.health(NavSensor::depth).rejected_gate +
              ekf.health(NavSensor::position).rejected_gate;
  out.usbl_replayed = ekf.health(NavSensor::position).replayed;
  return out;
}

TEST(EkfWithSimulatedSensors, TruthStaysInsideTheCovarianceWhileCoasting) {
  double mean_pos_nees = 0.0, mean_vel_nees = 0.0;
  const int runs = 4;
  for (int s = 0; s < runs; ++s) {
    const RunResult r = coast(10 + static_cast<std::uint64_t>(s));
    EXPECT_GT(r.distance_m, 5.0);                        // it did move (7 m), turning
    // USBL-aided, so a fix-averaging error, not a drift: well under one fix's 0.3 m noise (0.04–0.12 m
    // seen over these seeds), and inside the filter's own covariance (χ²₃ 99.9 % quantile 16.3).
    EXPECT_LT(r.horizontal_error_m, 0.2) << "seed " << s;
    EXPECT_LT(r.position_nees, 16.3) << "seed " << s;
    EXPECT_GE(r.dvl_accepted, 280);                      // 5 Hz for 60 s, all locked
    EXPECT_GE(r.depth_accepted, 590);
    EXPECT_LE(r.gated, 6);                               // a 0.999 gate over ~960 updates
    EXPECT_GE(r.usbl_replayed, 55);                      // every late USBL fix fused at its stamp
    RecordProperty("position_nees_" + std::to_string(s), std::to_string(r.position_nees));
    RecordProperty("horizontal_error_m_" + std::to_string(s), std::to_string(r.horizontal_error_m));
    mean_pos_nees += r.position_nees / runs;
    mean_vel_nees += r.velocity_nees / runs;
  }
  // E[NEES] = 3 each; the mean of 4 is χ²₁₂/4, 99.9 % below 32.9/4 = 8.2.
  EXPECT_LT(mean_pos_nees, 8.2);
  EXPECT_LT(mean_vel_nees, 8.2);
}

TEST(EkfWithSimulatedSensors, DvlReadingOnePercentFastWithItsCalibrationNavigatesLikeAPerfectOne) {
  // Dead reckoning (no fixes) over the 60 s coast, three times on the same seeds: a perfect DVL; one
  // reading 1 % fast (the simulator's injected error) with the vehicle file's `scale_factor: 1.01`;
  // the same without it. The calibrated run must end where the perfect one does. The uncalibrated
  // one ends 3 cm off over the 7 m the coast slows to rest in: under the 7 cm of 1 %, as the filter's
  // scale state (the dvl_0p2's 0.2 % prior) takes up part of it from the IMU's view of the deceleration.
  CoastOptions perfect;
  perfect.usbl = false;
  CoastOptions fast = perfect;
  fast.errors.dvl_scale = 0.01;
  CoastOptions calibrated = fast;
  calibrated.dvl_calibration.scale_factor = 1.01;
  for (std::uint64_t seed : {3u, 4u}) {
    const RunResult p = coast(seed, perfect), c = coast(seed, calibrated), f = coast(seed, fast);
    ASSERT_GT(p.distance_m, 5.0);
    const double calibrated_off = (c.position_m - p.position_m).head<2>().norm();
    const double fast_off = (f.position_m - p.position_m).head<2>().norm();
    RecordProperty("calibrated_vs_perfect_m_" + std::to_string(seed), std::to_string(calibrated_off));
    RecordProperty("uncalibrated_vs_perfect_m_" + std::to_string(seed), std::to_string(fast_off));
    // The residual: the noise and the preset's own per-run scale draw divided by 1.01 instead of 1.
    EXPECT_LT(calibrated_off, 0.002) << "seed " << seed;
    EXPECT_LT(std::abs(c.horizontal_error_m - p.horizontal_error_m), 0.002) << "seed " << seed;
    EXPECT_GT(fast_off, 0.3 * 0.01 * p.distance_m) << "seed " << seed;
    EXPECT_LT(fast_off, 1.0 * 0.01 * p.distance_m) << "seed " << seed;
    EXPECT_GT(fast_off, 10.0 * calibrated_off) << "seed " << seed;
  }
}

}  // namespace
}  // namespace mvp
