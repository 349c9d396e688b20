// The field-list facility (core/fields.hpp) on a struct of its own, then on the settings structs
// that declare their fields with it.
#include <gtest/gtest.h>

#include <string>
#include <tuple>
#include <vector>

#include "mvp/config/vehicle.hpp"
#include "mvp/control/controller.hpp"
#include "mvp/control/pid.hpp"
#include "mvp/core/fields.hpp"

namespace mvp {
namespace {

struct Sample {
  double gain = 2.0;
  Vector3 offset_m = Vector3(0.0, 0.0, 0.5);
  double limit = kInf;
  bool enabled = true;
  static constexpr auto fields() {
    return std::make_tuple(field("gain", &Sample::gain, "a gain").in(0.5, 4.0),
                           field("offset_m", &Sample::offset_m, "an offset, m").in(-1.0, 1.0, "m"),
                           field("limit", &Sample::limit, "a bound").at_least(0.0, true, false, "(inf: none)"),
                           field("enabled", &Sample::enabled, "on").only(0x2u));
  }
};

std::vector<std::string> texts(const std::vector<ConfigIssue>& issues) {
  std::vector<std::string> out;
  for (const auto& i : issues) out.push_back(i.to_string());
  return out;
}

TEST(Fields, EqualityAndDefaultsCompareEveryListedField) {
  Sample a, b;
  EXPECT_TRUE(fields_equal(a, b));
  EXPECT_TRUE(fields_default(a));
  b.offset_m.z() = 0.25;  // one component of a 3-vector
  EXPECT_FALSE(fields_equal(a, b));
  EXPECT_FALSE(fields_default(b));
  b = Sample{};
  b.enabled = false;
  EXPECT_FALSE(fields_equal(a, b));
}

TEST(Fields, RangeIssuesNameTheFieldTheValueAndTheRange) {
  Sample s;
  EXPECT_TRUE(field_range_issues(s, "sample").empty());
  s.gain = 5.0;
  s.offset_m = Vector3(0.0, 1.5, 0.0);
  s.limit = 0.0;
  EXPECT_EQ(texts(field_range_issues(s, "sample")),
            (std::vector<std::string>{"sample.gain = 5: must be finite and in [0.5, 4]",
                                      "sample.offset_m = [0, 1.5, 0]: must be finite and in [-1, 1] m",
                                      "sample.limit = 0: must be > 0 (inf: none)"}));
  s = Sample{};
  s.gain = std::nan("");
  s.limit = kInf;  // not required finite
  EXPECT_EQ(texts(field_range_issues(s, "x")), (std::vector<std::string>{"x.gain = nan: must be finite and in [0.5, 4]"}));
  s.gain = 4.0;  // the bounds are in
  s.offset_m = Vector3(-1.0, 1.0, kInf);
  EXPECT_EQ(texts(field_range_issues(s, "x")),
            (std::vector<std::string>{"x.offset_m = [-1, 1, inf]: must be finite and in [-1, 1] m"}));
}

TEST(Fields, TagsAndOrderAreTheList) {
  std::vector<std::string> names;
  std::vector<unsigned> tags;
  for_each_field<Sample>([&](const auto& f) {
    names.push_back(f.name);
    tags.push_back(f.tags);
  });
  EXPECT_EQ(names, (std::vector<std::string>{"gain", "offset_m", "limit", "enabled"}));
  EXPECT_EQ(tags.back(), 0x2u);
  EXPECT_EQ(tags.front(), ~0u);
}

TEST(Fields, SensorCalibrationNamesComeFromTheFieldTags) {
  EXPECT_EQ(sensor_calibration_names(SensorType::dvl), (std::vector<std::string>{"scale_factor", "time_offset_s"}));
  EXPECT_EQ(sensor_calibration_names(SensorType::depth), (std::vector<std::string>{"zero_offset_m", "time_offset_s"}));
  for (SensorType t : {SensorType::gps, SensorType::ahrs, SensorType::usbl})
    EXPECT_EQ(sensor_calibration_names(t), (std::vector<std::string>{"time_offset_s"})) << to_string(t);
  EXPECT_EQ(sensor_calibration_names(SensorType::imu), (std::vector<std::string>{"gyro_bias_rad_s", "accel_bias_m_s2"}));
  for (SensorType t : {SensorType::camera, SensorType::magnetometer})
    EXPECT_TRUE(sensor_calibration_names(t).empty()) << to_string(t);
}

TEST(Fields, PidLoopSettingsAreDeclaredOnceForThePidAndTheController) {
  // The defaults and the checks of the shared loop fields are the same object for both.
  const PidSettings pid;
  const ControllerSettings controller;
  EXPECT_TRUE(fields_equal(static_cast<const PidLoopSettings&>(pid), static_cast<const PidLoopSettings&>(controller)));
  EXPECT_EQ(pid.derivative_filter_s, 0.05);
  EXPECT_EQ(controller.max_dt_s, 1.0);
  ControllerSettings bad;
  bad.derivative_filter_s = -1.0;
  bad.back_calculation_gain = kInf;
  bad.max_dt_s = 0.0;
  try {
    validate(bad);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(texts(e.issues()),
              (std::vector<std::string>{"settings.derivative_filter_s = -1: must be finite and >= 0 (s)",
                                        "settings.back_calculation_gain = inf: must be finite and >= 0 (0 = integral clamp only)",
                                        "settings.max_dt_s = 0: must be finite and > 0 (s)"}));
  }
  std::size_t pid_fields = 0, controller_fields = 0;
  for_each_field<PidSettings>([&](const auto&) { ++pid_fields; });
  for_each_field<ControllerSettings>([&](const auto&) { ++controller_fields; });
  EXPECT_EQ(pid_fields, 5u);         // the 4 shared + angle
  EXPECT_EQ(controller_fields, 6u);  // the 4 shared + restoring_feedforward, bumpless_transfer
}

TEST(Fields, PidGainsChecksComeFromTheirFieldList) {
  PidGains g;
  g.p = 1.0;
  EXPECT_NO_THROW(validate(g));  // limits inf: none
  g.i = -0.5;
  g.output_limit = 0.0;
  try {
    validate(g, "gains");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(texts(e.issues()), (std::vector<std::string>{"gains.i = -0.5: must be finite and >= 0",
                                                          "gains.output_limit = 0: must be > 0 (inf or omitted: no limit)"}));
  }
  PidGains h = g;
  EXPECT_TRUE(h == g);
  h.integral_limit = 3.0;
  EXPECT_FALSE(h == g);
}

}  // namespace
}  // namespace mvp
