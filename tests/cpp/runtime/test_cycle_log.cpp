// The vehicle program's log: sensor readings and the filter's start survive their byte encoding
// exactly (200 random cases, every status); a damaged raw.bin is an error and a cut-short one keeps
// its whole records; the logger rotates by size, and pushing a cycle allocates nothing.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/core/error.hpp"
#include "mvp/runtime/cycle_log.hpp"
#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

namespace fs = std::filesystem;
const std::string kSource = MVP_SOURCE_DIR;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

TEST(CycleLog, ReadingsRoundTripThroughTheirEncoding) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  std::uniform_int_distribution<int> bit(0, 1), status(0, 3);
  auto v3 = [&] { return Vector3(u(rng), u(rng), u(rng)); };
  for (int n = 0; n < 200; ++n) {
    SensorReadings r;
    r.has_imu = bit(rng); r.has_dvl = bit(rng); r.has_depth = bit(rng);
    r.has_gps = bit(rng); r.has_attitude = bit(rng); r.has_position = bit(rng);
    r.dvl_status = static_cast<Status>(status(rng));
    r.gps_status = static_cast<Status>(status(rng));
    r.imu = ImuSample{u(rng), v3(), v3()};
    r.dvl.time_s = u(rng); r.dvl.velocity_m_s = v3(); r.dvl.std_m_s = v3();
    r.dvl.valid = {{bit(rng) == 1, bit(rng) == 1, bit(rng) == 1}}; r.dvl.bottom_lock = bit(rng);
    r.depth = DepthMeasurement{u(rng), u(rng), u(rng)};
    r.gps = GpsFix{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
    r.attitude = AttitudeMeasurement{u(rng), v3(), v3()};
    r.position.time_s = u(rng); r.position.position = v3();
    r.position.frame = bit(rng) ? PositionFrame::geodetic : PositionFrame::ned;
    for (int i = 0; i < 9; ++i) r.position.covariance_m2(i / 3, i % 3) = u(rng);
    char buf[kMaxEncodedReadings];
    const std::size_t len = encode_readings(r, buf, sizeof(buf));
    ASSERT_GT(len, 0u);
    SensorReadings back;
    ASSERT_TRUE(decode_readings(buf, len, back));
    EXPECT_EQ(back.has_imu, r.has_imu);
    EXPECT_EQ(back.dvl_status, r.dvl_status);
    EXPECT_EQ(back.gps_status, r.gps_status);
    if (r.has_imu) EXPECT_EQ(back.imu.specific_force_m_s2, r.imu.specific_force_m_s2);
    if (r.has_dvl) {
      EXPECT_EQ(back.dvl.velocity_m_s, r.dvl.velocity_m_s);
      EXPECT_EQ(back.dvl.valid, r.dvl.valid);
      EXPECT_EQ(back.dvl.bottom_lock, r.dvl.bottom_lock);
    }
    if (r.has_gps) EXPECT_EQ(back.gps.lon_deg, r.gps.lon_deg);
    if (r.has_attitude) EXPECT_EQ(back.attitude.std_rad, r.attitude.std_rad);
    if (r.has_position) {
      EXPECT_EQ(back.position.covariance_m2, r.position.covariance_m2);
      EXPECT_EQ(back.position.frame, r.position.frame);
    }
    // Any shorter or longer byte string is refused, never read past its end.
    EXPECT_FALSE(decode_readings(buf, len - 1, back));
    buf[len] = 0;
    EXPECT_FALSE(decode_readings(buf, len + 1, back));
  }
  EkfInitialState s;
  s.position_m = Vector3(1, 2, 3);
  s.orientation = Quaternion(Eigen::AngleAxisd(0.3, Vector3::UnitZ()));
  s.attitude_std_rad = Vector3(0.1, 0.2, 0.3);
  char buf[512];
  const std::size_t len = encode_navigation_start(s, buf, sizeof(buf));
  EXPECT_EQ(len, 29u * 8u);
  EkfInitialState back;
  ASSERT_TRUE(decode_navigation_start(buf, len, back));
  EXPECT_EQ(back.position_m, s.position_m);
  EXPECT_EQ(back.orientation.coeffs(), s.orientation.coeffs());
  EXPECT_EQ(back.attitude_std_rad, s.attitude_std_rad);
}

TEST(CycleLog, RotatesBySizeAndPushesWithoutAllocating) {
  const Vehicle v = load_vehicle(kSource + "/examples/articulated_auv/vehicle.yaml");
  const fs::path dir = scratch("mvp_cycle_log");
  long allocated = -1;
  {
    CycleLogger log(dir.string(), v, {"a", "b"}, {"lines"}, true, false, 50000.0);
    CycleRecord r;
    std::this_thread::sleep_for(std::chrono::milliseconds(120));  // the writer's first drains
    const char bytes[] = "$PWMR,0,0.100,0,1*00\r\n";
    test::AllocationCounter counter;
    for (int k = 0; k < 1000; ++k) {
      r.time_s = 0.05 * k;
      log.push(r);
      log.raw(RawKind::motor_rx, static_cast<std::uint32_t>(k), bytes, sizeof(bytes) - 1);
      if (k % 50 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    allocated = counter.count();
    log.close();
    EXPECT_EQ(log.rows_written(), 1000);
    EXPECT_EQ(log.dropped(), 0);
    EXPECT_GE(log.files(), 3);  // ~1000 rows of ~300 bytes in files of 50 kB
  }
  // The writer thread formats into buffers reserved at construction: nothing is allocated while
  // it keeps up, on either thread.
  EXPECT_EQ(allocated, 0);
  long rows = 0;
  for (int n = 0; fs::exists(dir / (n == 0 ? "log.csv" : "log." + std::to_string(n) + ".csv")); ++n) {
    std::ifstream in(dir / (n == 0 ? "log.csv" : "log." + std::to_string(n) + ".csv"));
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line.rfind("time_s,mode,est.x", 0), 0u);  // every file has the header
    while (std::getline(in, line)) ++rows;
    EXPECT_LE(fs::file_size(dir / (n == 0 ? "log.csv" : "log." + std::to_string(n) + ".csv")), 50000u + 4096u);
  }
  EXPECT_EQ(rows, 1000);
  const std::vector<RawRecord> raw = read_raw_log((dir / "raw.bin").string());
  EXPECT_EQ(raw.size(), 1000u);
  // A record cut short at the end (a killed run) is dropped, the rest kept; a bad kind is an error.
  const auto size = fs::file_size(dir / "raw.bin");
  fs::resize_file(dir / "raw.bin", size - 3);
  EXPECT_EQ(read_raw_log((dir / "raw.bin").string()).size(), 999u);
  {
    std::fstream f(dir / "raw.bin", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(8);
    f.put(static_cast<char>(42));
  }
  EXPECT_THROW(read_raw_log((dir / "raw.bin").string()), IoError);
  EXPECT_THROW(read_raw_log((dir / "nothing.bin").string()), IoError);
  EXPECT_THROW(CycleLogger("/proc/mvp-cannot-write-here", v, {}, {}, true, false, 1e6), IoError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mvp
