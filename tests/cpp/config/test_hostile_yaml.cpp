// Hostile config input: recursive and exponential aliases, duplicate keys, bytes that are not UTF-8,
// out-of-range numbers and special files all end in a ConfigError naming the key, line or file, never
// in a crash, a hang or an echo of a file that is not YAML.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "mvp/config/mission_yaml.hpp"
#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/sensors/aiding_spec.hpp"
#include "mvp/sensors/imu_spec.hpp"
#include "mvp/sensors/sensor_settings.hpp"

namespace mvp {
namespace {

const std::string kSource = MVP_SOURCE_DIR;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string alpha_text() { return read_text(kSource + "/examples/alpha/vehicle.yaml"); }
std::string survey_text() { return read_text(kSource + "/examples/alpha/survey.yaml"); }

/// The message of the ConfigError that loading `yaml` as a vehicle throws ("" if none).
std::string vehicle_error(const std::string& yaml) {
  try {
    load_vehicle_from_string(yaml, "hostile.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string mission_error(const std::string& yaml) {
  try {
    load_mission_from_string(yaml, "hostile.yaml", kSource + "/examples/alpha");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// `levels` anchors of `fan` aliases each to the one before: fan^levels expansions.
std::string laughs(int levels, int fan) {
  std::string text = "l0: &l0 [\"lol\"]\n";
  for (int i = 1; i < levels; ++i) {
    text += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int k = 0; k < fan; ++k) text += (k ? ", *l" : "*l") + std::to_string(i - 1);
    text += "]\n";
  }
  return text;
}

TEST(HostileYaml, RecursiveAliasIsRejectedNamingTheKey) {
  const std::string e = vehicle_error(alpha_text() + "zz: &r [1, *r]\n");
  EXPECT_NE(e.find("zz"), std::string::npos) << e;
  EXPECT_NE(e.find("nest"), std::string::npos) << e;
  const std::string m = mission_error(survey_text() + "zz: &r [1, *r]\n");
  EXPECT_NE(m.find("zz"), std::string::npos) << m;
  // A recursive mapping too, and one inside a known block.
  EXPECT_NE(vehicle_error(alpha_text() + "zz: &m {a: *m}\n").find("zz"), std::string::npos);
}

TEST(HostileYaml, ExponentialAliasesStopAtTheNodeCap) {
  // 10 levels of 10: 1e10 expanded nodes, rejected after at most 1e5 of them.
  const std::string e = vehicle_error(alpha_text() + laughs(10, 10));
  EXPECT_NE(e.find("100000"), std::string::npos) << e;
  EXPECT_NE(e.find("l"), std::string::npos) << e;
  EXPECT_NE(mission_error(survey_text() + laughs(10, 10)).find("100000"), std::string::npos);
}

TEST(HostileYaml, DeepNestingIsRejected) {
  const std::string deep = std::string(5000, '[') + std::string(5000, ']');
  EXPECT_NE(vehicle_error(alpha_text() + "zz: " + deep + "\n"), "");
  const std::string d100 = std::string(100, '[') + std::string(100, ']');
  const std::string e = vehicle_error(alpha_text() + "zz: " + d100 + "\n");
  EXPECT_NE(e.find("zz"), std::string::npos) << e;
}

TEST(HostileYaml, NonScalarKeysInsideABlockAreReportedNotLookedUpIntoTheMapping) {
  // A lookup of a key the mapping lacks used to add it while the loader iterated that mapping
  // (a use after free under ASan, found by fuzzing the mission loader).
  std::string text = survey_text();
  const auto at = text.find("\nstates:\n");
  ASSERT_NE(at, std::string::npos);
  const auto eol = text.find('\n', at + 9);
  text.insert(eol + 1, "  odd:\n    mode: flight\n    hold:\n      ? [a, b]\n      : 1\n      ? {c: d}\n      : 2\n      z: 3\n");
  const std::string e = mission_error(text);
  EXPECT_NE(e.find("states.odd.hold"), std::string::npos) << e;
}

TEST(HostileYaml, DuplicateKeysAreRejected) {
  const std::string body_twice = alpha_text() + "body:\n  mass_kg: 1\n";
  const std::string e = vehicle_error(body_twice);
  EXPECT_NE(e.find("body = "), std::string::npos) << e;
  EXPECT_NE(e.find("given twice"), std::string::npos) << e;
  std::string mass_twice = alpha_text();
  const auto at = mass_twice.find("  mass_kg:");
  ASSERT_NE(at, std::string::npos);
  mass_twice.insert(at, "  mass_kg: 3\n");
  EXPECT_NE(vehicle_error(mass_twice).find("body.mass_kg"), std::string::npos);
  EXPECT_NE(mission_error(survey_text() + "name: again\n").find("name = "), std::string::npos);
}

TEST(HostileYaml, BytesThatAreNotUtf8AreRejectedNamingTheLine) {
  // The description of the file, in Latin-1 rather than UTF-8.
  auto with_description = [](const std::string& d) {
    std::string t = alpha_text();
    const auto at = t.find("\ndescription:") + 1;
    const auto end = t.find("\"\n", at) + 1;  // the quoted text spans lines
    t.replace(at, end - at, "description: " + d);
    return t;
  };
  std::string text = with_description("caf\xe9 \xff");
  const auto at = text.find("description:");
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  const std::string e = vehicle_error(text);
  EXPECT_NE(e.find("line " + std::to_string(line)), std::string::npos) << e;
  EXPECT_NE(e.find("UTF-8"), std::string::npos) << e;
  EXPECT_NE(mission_error("\xc3(: 1\n").find("line 1"), std::string::npos);
  // Valid UTF-8 (2-, 3- and 4-byte sequences) still loads.
  const std::string ok = with_description("\"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x90\x9f\"");
  EXPECT_EQ(load_vehicle_from_string(ok).description, "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x90\x9f");
}

TEST(HostileYaml, NumbersBeyondAnyPhysicalValueAreRejected) {
  std::string text = alpha_text();
  const auto at = text.find("mass_kg:");
  const auto eol = text.find('\n', at);
  text.replace(at, eol - at, "mass_kg: 1e308");
  const std::string e = vehicle_error(text);
  EXPECT_NE(e.find("body.mass_kg = 1e+308"), std::string::npos) << e;
}

TEST(HostileYaml, HugePrioritiesAreRejectedNotCastToInt) {
  std::string text = survey_text();
  // Every priority attachment, given as a plain number, becomes 1e30.
  const std::string e = mission_error(text + "\n");
  ASSERT_EQ(e, "");
  for (const char* bad : {"1.0e+30", "-1e10", "3000000000", ".inf"}) {
    std::string t = read_text(kSource + "/examples/alpha/survey.yaml");
    const auto p = t.find("priority: ");
    ASSERT_NE(p, std::string::npos);
    const auto eol = t.find_first_of(",}\n", p);
    t.replace(p, eol - p, std::string("priority: ") + bad);
    const std::string m = mission_error(t);
    EXPECT_NE(m.find("priority"), std::string::npos) << bad << ": " << m;
  }
}

TEST(HostileYaml, OnlyRegularFilesOfBoundedSizeAreRead) {
  for (const char* dev : {"/dev/zero", "/dev/random", "/dev/null"}) {
    try {
      load_vehicle(dev);
      ADD_FAILURE() << dev;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("regular file"), std::string::npos) << e.what();
    }
  }
  const std::string dir = ::testing::TempDir() + "/mvp_hostile";
  std::filesystem::create_directories(dir);
  const std::string fifo = dir + "/fifo.yaml";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(load_vehicle(fifo), ConfigError);  // would block forever if opened
  EXPECT_THROW(load_mission(fifo), ConfigError);
  EXPECT_THROW(load_vehicle(dir), ConfigError);
  const std::string big = dir + "/big.yaml";
  {
    std::ofstream out(big);
    out << "name: big\ndescription: \"" << std::string(5u << 20, 'a') << "\"\n";
  }
  try {
    load_vehicle(big);
    ADD_FAILURE() << "a 5 MB file loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("MB"), std::string::npos) << e.what();
  }
}

TEST(HostileYaml, AFileThatIsNotYamlIsNeverEchoed) {
  const std::string dir = ::testing::TempDir() + "/mvp_hostile";
  std::filesystem::create_directories(dir);
  const std::string secret = dir + "/passwd";
  {
    std::ofstream out(secret);
    out << "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin\n";
  }
  std::string e;
  try {
    load_vehicle(secret);
  } catch (const ConfigError& err) {
    e = err.what();
  }
  EXPECT_NE(e, "");
  EXPECT_EQ(e.find("root:x"), std::string::npos) << e;
  EXPECT_NE(e.find(secret), std::string::npos) << e;
  // Through a mission's vehicle path: the mission loads, the vehicle load refuses without echo.
  std::string text = survey_text();
  text.replace(text.find("vehicle: vehicle.yaml"), 21, "vehicle: " + secret);
  const Mission m = load_mission_from_string(text, "m.yaml", dir);
  try {
    load_vehicle(m.vehicle_path);
    ADD_FAILURE();
  } catch (const ConfigError& err) {
    EXPECT_EQ(std::string(err.what()).find("daemon"), std::string::npos) << err.what();
  }
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(HostileYaml, WhatTheSimulatorRefusesIsRefusedAtLoad) {
  // Both used to load and fail only when the simulator or the filter was built.
  const std::string navy = vehicle_error(replaced(alpha_text(), "preset: a50", "preset: navy"));
  EXPECT_NE(navy.find(".preset = navy: expected one of a50, dvl_0p2"), std::string::npos) << navy;
  const std::string drop = vehicle_error(replaced(
      alpha_text(), "preset: a50", "preset: a50\n    specs: {dropout_probability: 1.5}"));
  EXPECT_NE(drop.find("specs.dropout_probability = 1.5: must be in [0, 1)"), std::string::npos) << drop;
  EXPECT_NE(vehicle_error(replaced(alpha_text(), "preset: a50",
                                   "preset: a50\n    specs: {scale_error: 0.7}")).find("scale_error = 0.7"),
            std::string::npos);
}

TEST(HostileYaml, SensorPresetNamesAreTheDatasheetPresets) {
  for (const auto& n : sensor_preset_names(SensorType::imu)) EXPECT_NO_THROW(ImuSpec::preset(n)) << n;
  for (const auto& n : sensor_preset_names(SensorType::dvl)) EXPECT_NO_THROW(DvlSpec::preset(n)) << n;
  for (const auto& n : sensor_preset_names(SensorType::ahrs)) EXPECT_NO_THROW(AhrsSpec::preset(n)) << n;
  for (const auto& n : sensor_preset_names(SensorType::magnetometer))
    EXPECT_NO_THROW(MagnetometerSettings::preset(n)) << n;
  EXPECT_THROW(ImuSpec::preset("navy"), InputError);
  EXPECT_EQ(sensor_preset_names(SensorType::depth).size(), 0u);
}

TEST(HostileYaml, MissionEndStateAndEndTimeAreChecked) {
  const std::string sim = "\nsimulation:\n";
  std::string text = survey_text();
  ASSERT_NE(text.find(sim), std::string::npos);
  std::string nowhere = text;
  if (nowhere.find("end_state:") != std::string::npos) {
    const auto at = nowhere.find("end_state:");
    nowhere.replace(at, nowhere.find('\n', at) - at, "end_state: nowhere");
  } else {
    nowhere = replaced(nowhere, sim, sim + "  end_state: nowhere\n");
  }
  const std::string e = mission_error(nowhere);
  EXPECT_NE(e.find("simulation.end_state = nowhere: expected a state of the mission"), std::string::npos) << e;
  std::string negative = text;
  if (negative.find("end_after_s:") != std::string::npos) {
    const auto at = negative.find("end_after_s:");
    negative.replace(at, negative.find('\n', at) - at, "end_after_s: -5");
  } else {
    negative = replaced(negative, sim, sim + "  end_after_s: -5\n");
  }
  EXPECT_NE(mission_error(negative).find("simulation.end_after_s = -5: must be >= 0"), std::string::npos);
}

}  // namespace
}  // namespace mvp
