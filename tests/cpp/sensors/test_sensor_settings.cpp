// The sensors' settings: the presets' datasheet figures, and a vehicle sensor entry resolved once
// (preset, then specs on top, mount, rate), what it gives and the names it gets wrong.
#include <gtest/gtest.h>

#include "mvp/core/error.hpp"
#include "mvp/sensors/sensor_settings.hpp"

namespace mvp {
namespace {

constexpr double kDeg = kPi / 180.0;

TEST(SensorSettings, PresetsCarryTheirDatasheetFigures) {
  const ImuSettings tac = ImuSettings::preset("tactical");
  EXPECT_NEAR(tac.gyro_bias_instability_rad_s * 3600.0 / kDeg, 1.0, 1e-12);  // 1 °/h
  const ImuSettings mems = ImuSettings::preset("mems");
  EXPECT_NEAR(mems.gyro_noise_rad_s_sqrtHz / kDeg, 0.007, 1e-12);
  EXPECT_GE(mems.rate_Hz, 100.0);
  EXPECT_LE(mems.rate_Hz, 200.0);
  EXPECT_GE(tac.rate_Hz, 100.0);
  EXPECT_NEAR(DvlSettings::preset("a50").scale_error, 0.0101, 1e-12);
  EXPECT_NEAR(DvlSettings::preset("dvl_0p2").scale_error, 0.002, 1e-12);
  for (const char* name : {"a50", "dvl_0p2"}) {
    const double r = DvlSettings::preset(name).rate_Hz;
    EXPECT_TRUE(r >= 5.0 && r <= 10.0) << name;
  }
  EXPECT_NEAR(AhrsSettings::preset("mems").heading_bias_rad / kDeg, 1.0, 1e-12);
  EXPECT_THROW(ImuSettings::preset("navigation"), InputError);
  EXPECT_THROW(DvlSettings::preset("A50"), InputError);
}

TEST(SensorSettings, SettingsFromTheVehicleConfigPresetThenSpecs) {
  SensorConfig c;
  c.name = "imu0";
  c.type = SensorType::imu;
  c.rate_Hz = 150.0;
  c.preset = "tactical";
  c.mount.position_m = Vector3(0.1, 0.0, 0.0);
  c.specs = {{"gyro_noise_rad_s_sqrtHz", 2e-5}};
  const ImuSettings s = imu_settings(c);
  EXPECT_EQ(s.rate_Hz, 150.0);
  EXPECT_EQ(s.gyro_noise_rad_s_sqrtHz, 2e-5);
  EXPECT_EQ(s.gyro_bias_instability_rad_s, ImuSettings::preset("tactical").gyro_bias_instability_rad_s);
  EXPECT_EQ(s.mount.position_m, c.mount.position_m);

  c.preset = "fog";
  c.rate_Hz = 0.0;
  c.specs = {{"velocity_noise_m_s", 0.1}};
  try {
    imu_settings(c);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 3u) << e.what();
    EXPECT_EQ(e.issues()[0].path, "sensors.imu0.preset");
    EXPECT_EQ(e.issues()[1].path, "sensors.imu0.specs.velocity_noise_m_s");
    EXPECT_EQ(e.issues()[2].to_string(), "sensors.imu0.rate_Hz = 0: must be > 0 and finite");
  }
  EXPECT_THROW(dvl_settings(c), ConfigError);  // an IMU is not a DVL
  SensorConfig d;
  d.name = "dvl";
  d.type = SensorType::dvl;
  d.rate_Hz = 6.0;
  d.preset = "a50";
  d.specs = {{"max_altitude_m", 30.0}};
  EXPECT_EQ(dvl_settings(d).max_altitude_m, 30.0);
  EXPECT_EQ(dvl_settings(d).scale_error, 0.0101);
}

TEST(SensorSettings, MagnetometerPresetSpecsAndRanges) {
  SensorConfig c;
  c.name = "mag";
  c.type = SensorType::magnetometer;
  c.rate_Hz = 10.0;
  c.preset = "mems";
  c.specs = {{"noise_T", 2e-7}};
  const MagnetometerSettings s = magnetometer_settings(c);
  EXPECT_EQ(s.noise_T, 2e-7);
  EXPECT_EQ(s.hard_iron_T, MagnetometerSettings::preset("mems").hard_iron_T);
  EXPECT_EQ(s.soft_iron, 0.02);
  c.preset = "";
  c.specs = {{"soft_iron", 0.3}, {"hard_iron_T", 0.01}};
  try {
    magnetometer_settings(c);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 2u) << e.what();
    EXPECT_EQ(e.issues()[0].to_string(),
              "sensors.mag.hard_iron_T = 0.01: must be in [0, 1e-3) T (the Earth's field is ~5e-5 T)");
    EXPECT_EQ(e.issues()[1].path, "sensors.mag.soft_iron");
  }
  EXPECT_THROW(MagnetometerSettings::preset("fluxgate"), InputError);
}

TEST(SensorSettings, ResolvedEntrySaysWhichFiguresItGivesWithoutRangeChecks) {
  SensorConfig c;
  c.name = "dvl0";
  c.type = SensorType::dvl;
  c.rate_Hz = 0.0;  // out of range: not the resolution's concern
  c.specs = {{"scale_error", 0.004}, {"colour", 1.0}};
  auto r = resolve_dvl(c);
  EXPECT_FALSE(r.preset);
  EXPECT_TRUE(r.gives("scale_error"));
  EXPECT_FALSE(r.gives("max_altitude_m"));
  EXPECT_EQ(r.settings.scale_error, 0.004);
  ASSERT_EQ(r.issues.size(), 1u);
  EXPECT_EQ(r.issues[0].to_string(), "sensors.dvl0.specs.colour = 1: unknown specification for a dvl sensor");
  c.preset = "dvl_0p2";
  c.specs.clear();
  r = resolve_dvl(c);
  EXPECT_TRUE(r.preset);
  EXPECT_TRUE(r.gives("max_altitude_m"));  // a preset gives every figure
  EXPECT_EQ(r.settings.scale_error, 0.002);
  EXPECT_TRUE(r.issues.empty());
  SensorConfig depth;
  depth.name = "d";
  depth.type = SensorType::depth;
  depth.preset = "keller";
  const auto rd = resolve_depth(depth);
  ASSERT_EQ(rd.issues.size(), 1u);
  EXPECT_EQ(rd.issues[0].to_string(), "sensors.d.preset = keller: no presets for a depth sensor");
  EXPECT_THROW(resolve_imu(depth), ConfigError);  // a depth sensor is not an IMU
}

}  // namespace
}  // namespace mvp
