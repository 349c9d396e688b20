// The navigation sensors' byte formats (NMEA 0183, VectorNav ASCII, the DVL A50's JSON) parsed
// as pure functions: real-format lines give the right numbers, what the writers produce parses
// back to what was written, hostile bytes are refused with the right reason, the text parsers
// allocate nothing; and the drivers stamp, check, count and merge their readings in time order.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/runtime/mcu_protocol.hpp"
#include "mvp/runtime/sensor_drivers.hpp"
#include "mvp/runtime/sensor_protocols.hpp"
#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

using namespace sensor_io;

ParseError nmea(const std::string& line, NmeaSentence& s) { return parse_nmea(line.data(), line.size(), s); }
ParseError vn(const std::string& line, VnSample& s) { return parse_vectornav(line.data(), line.size(), s); }

std::string framed(const std::string& body) {
  char hex[3];
  std::snprintf(hex, sizeof(hex), "%02X", mcu::checksum(body.data(), body.size()));
  return "$" + body + "*" + hex;
}

TEST(Nmea, ParsesAReceiversGgaRmcAndVtg) {
  NmeaSentence s;
  // A u-blox style GGA (checksum computed here over the body as the receiver does).
  ASSERT_EQ(nmea(framed("GPGGA,092750.000,5321.6802,N,00630.3372,W,1,8,1.03,61.7,M,55.2,M,,"), s), ParseError::ok);
  EXPECT_EQ(s.type, NmeaType::gga);
  EXPECT_STREQ(s.talker, "GP");
  EXPECT_NEAR(s.gga.utc_s, 9 * 3600 + 27 * 60 + 50, 1e-9);
  EXPECT_NEAR(s.gga.lat_deg, 53 + 21.6802 / 60, 1e-12);
  EXPECT_NEAR(s.gga.lon_deg, -(6 + 30.3372 / 60), 1e-12);
  EXPECT_EQ(s.gga.quality, 1);
  EXPECT_EQ(s.gga.satellites, 8);
  EXPECT_DOUBLE_EQ(s.gga.hdop, 1.03);
  EXPECT_DOUBLE_EQ(s.gga.altitude_msl_m, 61.7);
  EXPECT_DOUBLE_EQ(s.gga.geoid_separation_m, 55.2);
  // The published example sentence with its published checksum.
  ASSERT_EQ(nmea("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47", s), ParseError::ok);
  EXPECT_NEAR(s.gga.lat_deg, 48 + 7.038 / 60, 1e-12);
  ASSERT_EQ(nmea("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A", s), ParseError::ok);
  EXPECT_EQ(s.type, NmeaType::rmc);
  EXPECT_TRUE(s.rmc.valid);
  EXPECT_NEAR(s.rmc.speed_m_s, 22.4 * 1852 / 3600, 1e-12);
  EXPECT_DOUBLE_EQ(s.rmc.course_deg, 84.4);
  ASSERT_EQ(nmea("$GPVTG,054.7,T,034.4,M,005.5,N,010.2,K*48", s), ParseError::ok);
  EXPECT_EQ(s.type, NmeaType::vtg);
  EXPECT_DOUBLE_EQ(s.vtg.course_true_deg, 54.7);
  EXPECT_NEAR(s.vtg.speed_m_s, 5.5 * 1852 / 3600, 1e-12);
  // A receiver without a fix: quality 0, empty fields.
  ASSERT_EQ(nmea(framed("GNGGA,000001.00,,,,,0,00,99.99,,,,,,"), s), ParseError::ok);
  EXPECT_FALSE(s.gga.has_position);
  EXPECT_EQ(s.gga.quality, 0);
}

TEST(Nmea, RefusesBadChecksumsFieldsAndUnknownSentences) {
  NmeaSentence s;
  const std::string good = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47";
  EXPECT_EQ(nmea(good.substr(0, good.size() - 1) + "8", s), ParseError::bad_checksum);
  EXPECT_EQ(nmea(good.substr(0, good.size() - 3), s), ParseError::no_checksum);
  EXPECT_EQ(nmea(good.substr(0, good.size() - 2) + "G7", s), ParseError::bad_checksum);
  EXPECT_EQ(nmea(framed("GPGGA,123519,4807.038,N,01131.000,E,1,08"), s), ParseError::malformed);  // too few fields
  EXPECT_EQ(nmea(framed("GPGGA,123519,9107.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), s), ParseError::malformed);
  EXPECT_EQ(nmea(framed("GPGGA,123519,4807.038,X,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), s), ParseError::malformed);
  EXPECT_EQ(nmea(framed("GPGGA,123519,4807.038,N,01131.000,E,1,08,nan,545.4,M,46.9,M,,"), s), ParseError::malformed);
  EXPECT_EQ(nmea(framed("GPGGA,253519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), s), ParseError::malformed);
  EXPECT_EQ(nmea(framed("GPGSV,3,1,11,03,03,111,00"), s), ParseError::unknown);
  EXPECT_EQ(nmea(framed("GPRMC,123519,X,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W"), s), ParseError::malformed);
  EXPECT_EQ(nmea("", s), ParseError::malformed);
  EXPECT_EQ(nmea("$", s), ParseError::malformed);
}

TEST(Nmea, WhatTheWritersWriteParsesBackToTheCentimetre) {
  char buf[160];
  NmeaSentence s;
  const std::size_t n = write_gga(45296.37, 59.91734421, -10.7359, 1, 9, 0.75, 12.34, 0.0, true, buf, sizeof(buf));
  ASSERT_GT(n, 2u);
  EXPECT_EQ(std::string(buf + n - 2, 2), "\r\n");
  ASSERT_EQ(parse_nmea(buf, n - 2, s), ParseError::ok) << std::string(buf, n);
  EXPECT_NEAR(s.gga.lat_deg, 59.91734421, 1e-8);  // 7 decimals of minutes: 0.2 mm
  EXPECT_NEAR(s.gga.lon_deg, -10.7359, 1e-8);
  EXPECT_NEAR(s.gga.utc_s, 45296.37, 1e-6);
  EXPECT_DOUBLE_EQ(s.gga.hdop, 0.75);
  EXPECT_NEAR(s.gga.altitude_msl_m, 12.34, 1e-9);
  const std::size_t m = write_gga(1.0, 0, 0, 0, 0, 0, 0, 0, false, buf, sizeof(buf));
  ASSERT_EQ(parse_nmea(buf, m - 2, s), ParseError::ok) << std::string(buf, m);
  EXPECT_FALSE(s.gga.has_position);
  const std::size_t r = write_rmc(10.0, true, -33.5, 151.25, 1.2, 359.99, buf, sizeof(buf));
  ASSERT_EQ(parse_nmea(buf, r - 2, s), ParseError::ok) << std::string(buf, r);
  EXPECT_NEAR(s.rmc.lat_deg, -33.5, 1e-9);
  EXPECT_NEAR(s.rmc.speed_m_s, 1.2, 1e-3);
  const std::size_t v = write_vtg(12.5, 0.8, true, buf, sizeof(buf));
  ASSERT_EQ(parse_nmea(buf, v - 2, s), ParseError::ok) << std::string(buf, v);
  EXPECT_NEAR(s.vtg.speed_m_s, 0.8, 1e-3);
  EXPECT_EQ(s.vtg.mode, 'A');
  // A position a hair under a whole degree does not print 60 minutes.
  const std::size_t k = write_gga(0, 10.0 - 1e-12, 20.0, 1, 9, 1.0, 0, 0, true, buf, sizeof(buf));
  ASSERT_EQ(parse_nmea(buf, k - 2, s), ParseError::ok) << std::string(buf, k);
  EXPECT_NEAR(s.gga.lat_deg, 10.0, 1e-8);
}

TEST(VectorNav, ParsesVnymrAsTheUnitPrintsIt) {
  VnSample s;
  const std::string line = framed(
      "VNYMR,+010.071,-002.167,-001.337,+01.0596,-00.2567,+03.0100,-00.344,+00.121,-09.812,-0.002133,+0.000561,+0.000103");
  ASSERT_EQ(vn(line, s), ParseError::ok);
  EXPECT_TRUE(s.has_attitude && s.has_imu);
  EXPECT_DOUBLE_EQ(s.ypr_deg.x(), 10.071);
  EXPECT_DOUBLE_EQ(s.ypr_deg.z(), -1.337);
  EXPECT_DOUBLE_EQ(s.accel_m_s2.z(), -9.812);
  EXPECT_DOUBLE_EQ(s.gyro_rad_s.x(), -0.002133);
  EXPECT_DOUBLE_EQ(s.gyro_rad_s.z(), 0.000103);
  ASSERT_EQ(vn(framed("VNYPR,+100.000,+001.000,-002.500"), s), ParseError::ok);
  EXPECT_TRUE(s.has_attitude && !s.has_imu);
  ASSERT_EQ(vn(framed("VNIMU,+01.0,+00.2,+00.3,+00.100,-00.200,-09.800,+0.010000,-0.020000,+0.030000,+25.0,+101.3"), s),
            ParseError::ok);
  EXPECT_TRUE(s.has_imu && !s.has_attitude);
  EXPECT_DOUBLE_EQ(s.gyro_rad_s.y(), -0.02);
  // Refused: a field short, a number with two signs, an angle out of its range, CRC-16 mode, a tag.
  EXPECT_EQ(vn(framed("VNYMR,+010.071,-002.167,-001.337,+01.0596,-00.2567,+03.0100,-00.344,+00.121,-09.812,-0.002133,+0.000561"), s),
            ParseError::malformed);
  EXPECT_EQ(vn(framed("VNYPR,+-10.0,+001.000,-002.500"), s), ParseError::malformed);
  EXPECT_EQ(vn(framed("VNYPR,+010.0,+091.000,-002.500"), s), ParseError::malformed);
  EXPECT_EQ(vn("$VNYPR,+010.0,+001.000,-002.500*1A2B", s), ParseError::bad_checksum);
  EXPECT_EQ(vn(framed("VNQTN,0,0,0,1"), s), ParseError::unknown);
}

TEST(VectorNav, TheWriterRoundTripsAtItsPrintedResolution) {
  char buf[200];
  VnSample s;
  const Vector3 ypr(-179.9994, 12.3456, -0.0004), mag(0.21, -0.05, 0.43), acc(0.1234, -0.0004, -9.8066),
      gyro(0.0123456, -1.5, 3e-7);
  const std::size_t n = write_vnymr(ypr, mag, acc, gyro, buf, sizeof(buf));
  ASSERT_GT(n, 100u);
  ASSERT_EQ(parse_vectornav(buf, n - 2, s), ParseError::ok) << std::string(buf, n);
  EXPECT_LE((s.ypr_deg - ypr).cwiseAbs().maxCoeff(), 0.0005 + 1e-12);
  EXPECT_LE((s.accel_m_s2 - acc).cwiseAbs().maxCoeff(), 0.0005 + 1e-12);
  EXPECT_LE((s.gyro_rad_s - gyro).cwiseAbs().maxCoeff(), 5e-7 + 1e-12);
  // Beyond the printed width it saturates instead of breaking the format.
  const std::size_t m = write_vnymr(ypr, mag, Vector3(1e6, 0, 0), gyro, buf, sizeof(buf));
  ASSERT_EQ(parse_vectornav(buf, m - 2, s), ParseError::ok) << std::string(buf, m);
  EXPECT_NEAR(s.accel_m_s2.x(), 99.999, 1e-9);
}

constexpr const char* kA50Velocity =
    R"({"time": 106.3935775756836, "vx": -3.713480691658333e-05, "vy": 5.703703573090024e-05, "vz": 2.4990416932269e-05, )"
    R"("fom": 0.00016016385052353144, "covariance": [[2.4471841442164077e-08, -3.3937477272871774e-09, -1.6659699175747278e-09], )"
    R"([-3.3937477272871774e-09, 1.4654466085062268e-08, 4.0409570134514183e-10], [-1.6659699175747278e-09, 4.0409570134514183e-10, 1.5971971523143225e-09]], )"
    R"("altitude": 0.4949815273284912, "transducers": [{"id": 0, "velocity": 0.00010825289791682735, "distance": 0.5568000078201294, "rssi": -30.494251251220703, "nsd": -88.73271179199219, "beam_valid": true}, )"
    R"({"id": 1, "velocity": -1.4719001228513662e-05, "distance": 0.5663999915122986, "rssi": -31.095735549926758, "nsd": -89.5116958618164, "beam_valid": true}, )"
    R"({"id": 2, "velocity": 2.7863150535267778e-05, "distance": 0.537600040435791, "rssi": -27.180519104003906, "nsd": -96.98075103759766, "beam_valid": true}, )"
    R"({"id": 3, "velocity": 1.9419496311456896e-05, "distance": 0.5472000241279602, "rssi": -28.006759643554688, "nsd": -88.32147216796875, "beam_valid": false}], )"
    R"("velocity_valid": true, "status": 0, "format": "json_v3.1", "type": "velocity", "time_of_validity": 1638191471563017, "time_of_transmission": 1638191471752336})";

TEST(A50, ParsesTheDocumentedVelocityAndDeadReckoningReports) {
  A50Report r;
  ASSERT_EQ(parse_a50(kA50Velocity, r), ParseError::ok);
  ASSERT_EQ(r.type, A50Type::velocity);
  EXPECT_DOUBLE_EQ(r.velocity.velocity_m_s.x(), -3.713480691658333e-05);
  EXPECT_DOUBLE_EQ(r.velocity.fom_m_s, 0.00016016385052353144);
  EXPECT_TRUE(r.velocity.has_covariance);
  EXPECT_DOUBLE_EQ(r.velocity.covariance(2, 2), 1.5971971523143225e-09);
  EXPECT_DOUBLE_EQ(r.velocity.covariance(0, 1), -3.3937477272871774e-09);
  EXPECT_DOUBLE_EQ(r.velocity.altitude_m, 0.4949815273284912);
  EXPECT_TRUE(r.velocity.velocity_valid);
  EXPECT_EQ(r.velocity.beams, 4);
  EXPECT_EQ(r.velocity.beams_valid, 3);
  ASSERT_EQ(parse_a50(R"({"ts": 49056.809, "x": 12.43563613697886467, "y": 64.617631152402609587, "z": 1.767641898933798075, )"
                      R"("std": 0.001959984190762043, "roll": 0.6173566579818726, "pitch": 0.6173566579818726, "yaw": 0.6173566579818726, )"
                      R"("type": "position_local", "status": 0, "format": "json_v3.1"})", r),
            ParseError::ok);
  EXPECT_EQ(r.type, A50Type::position_local);
  EXPECT_DOUBLE_EQ(r.position.position_m.y(), 64.617631152402609587);
  EXPECT_EQ(parse_a50(R"({"response_to": "get_config", "success": true, "error_message": "", "result": null, "format": "json_v3.1", "type": "response"})", r),
            ParseError::unknown);
}

TEST(A50, RefusesMissingFieldsBadNumbersAndHostileDocuments) {
  A50Report r;
  std::string no_fom = kA50Velocity;
  no_fom.replace(no_fom.find("\"fom\""), 5, "\"fox\"");
  EXPECT_EQ(parse_a50(no_fom, r), ParseError::malformed);
  EXPECT_EQ(parse_a50(R"({"vx": 1e400, "vy": 0, "vz": 0, "fom": 0.1, "velocity_valid": true, "status": 0, "type": "velocity"})", r),
            ParseError::malformed);
  EXPECT_EQ(parse_a50(R"({"vx": 0, "vy": 0, "vz": 0, "fom": 0.1, "covariance": [[1, 0], [0, 1]], "velocity_valid": true, "status": 0, "type": "velocity"})", r),
            ParseError::malformed);
  EXPECT_EQ(parse_a50(R"({"vx": "0", "vy": 0, "vz": 0, "fom": 0.1, "velocity_valid": true, "status": 0, "type": "velocity"})", r),
            ParseError::malformed);
  EXPECT_EQ(parse_a50(R"({"vx": 0, "vy": 0, "vz": 0, "fom": 0.1, "velocity_valid": true, "status": 300, "type": "velocity"})", r),
            ParseError::malformed);
  EXPECT_EQ(parse_a50(R"({"vx": 0, "vy": 0, "vz": 0, "fom": 0.1, "velocity_valid": true, "status": 0, "type": "velocity")", r),
            ParseError::malformed);  // cut short
  EXPECT_EQ(parse_a50(std::string(20, '[') + std::string(20, ']'), r), ParseError::too_deep);
  EXPECT_EQ(parse_a50(std::string(kA50MaxReportBytes + 1, ' ') + "{}", r), ParseError::oversize);
  EXPECT_EQ(parse_a50("[1, 2]", r), ParseError::malformed);
  EXPECT_EQ(parse_a50("", r), ParseError::malformed);
}

TEST(A50, TheWriterRoundTripsExactly) {
  A50Velocity v;
  v.time_ms = 200.0;
  v.velocity_m_s = Vector3(0.5123456789, -0.01, 0.002);
  v.fom_m_s = 0.0123;
  v.has_covariance = true;
  v.covariance = Vector3(1e-4, 2e-4, 3e-5).asDiagonal();
  v.altitude_m = 7.25;
  v.velocity_valid = true;
  v.beams = 4;
  v.beams_valid = 4;
  char buf[2048];
  const std::size_t n = write_a50_velocity(v, buf, sizeof(buf));
  ASSERT_GT(n, 0u);
  EXPECT_EQ(buf[n - 1], '\n');
  A50Report r;
  ASSERT_EQ(parse_a50(std::string_view(buf, n), r), ParseError::ok) << std::string(buf, n);
  EXPECT_EQ(r.velocity.velocity_m_s, v.velocity_m_s);  // shortest round-trip printing: exact
  EXPECT_EQ(r.velocity.covariance, v.covariance);
  EXPECT_EQ(r.velocity.beams_valid, 4);
  A50Position p;
  p.ts_s = 1.5e9;
  p.position_m = Vector3(1, 2, 3);
  p.std_m = 0.5;
  const std::size_t m = write_a50_position(p, buf, sizeof(buf));
  ASSERT_EQ(parse_a50(std::string_view(buf, m), r), ParseError::ok) << std::string(buf, m);
  EXPECT_EQ(r.position.position_m, p.position_m);
  EXPECT_EQ(write_a50_velocity(v, buf, 100), 0u);  // does not fit: nothing
}

TEST(LineAssembler, CutsStreamsAndCountsWhatItDrops) {
  LineAssembler<32> a('$', true);
  std::vector<std::string> lines;
  std::vector<ParseError> errors;
  const std::string bytes = "noise$AB*00\r\n$CD*0$EF*01\n$" + std::string(40, 'x') + "\r\n$GH*02";
  for (char c : bytes)  // one byte at a time, as a slow serial line delivers them
    a.feed(&c, 1, [&](const char* p, std::size_t n) { lines.emplace_back(p, n); }, [&](ParseError e) { errors.push_back(e); });
  EXPECT_EQ(lines, (std::vector<std::string>{"$AB*00", "$EF*01"}));
  EXPECT_EQ(errors, (std::vector<ParseError>{ParseError::truncated, ParseError::oversize}));
  EXPECT_EQ(a.stats().noise_bytes, 5);
  EXPECT_EQ(a.stats().bytes, static_cast<long>(bytes.size()));
  // JSON lines contain '{': a line ends only at its line end.
  LineAssembler<64> j('{', false);
  lines.clear();
  j.feed("{\"a\": {\"b\": 1}}\n{}\n", 19, [&](const char* p, std::size_t n) { lines.emplace_back(p, n); }, [](ParseError) {});
  EXPECT_EQ(lines, (std::vector<std::string>{"{\"a\": {\"b\": 1}}", "{}"}));
}

TEST(SensorProtocols, TextParsersAllocateNothingAndRandomBytesNeverPass) {
  const std::string gga = framed("GPGGA,092750.000,5321.6802,N,00630.3372,W,1,8,1.03,61.7,M,55.2,M,,");
  const std::string ymr = framed(
      "VNYMR,+010.071,-002.167,-001.337,+01.0596,-00.2567,+03.0100,-00.344,+00.121,-09.812,-0.002133,+0.000561,+0.000103");
  NmeaSentence s;
  VnSample v;
  long ok = 0, allocated = -1;
  {
    test::AllocationCounter allocations;
    for (int i = 0; i < 1000; ++i) {
      ok += parse_nmea(gga.data(), gga.size(), s) == ParseError::ok;
      ok += parse_vectornav(ymr.data(), ymr.size(), v) == ParseError::ok;
    }
    allocated = allocations.count();
  }
  EXPECT_EQ(allocated, 0);
  EXPECT_EQ(ok, 2000);
  std::mt19937 rng(7);
  long passed = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string junk = gga;
    junk[1 + rng() % (junk.size() - 1)] = static_cast<char>(rng() & 0xff);  // one byte changed
    passed += parse_nmea(junk.data(), junk.size(), s) == ParseError::ok && junk != gga;
  }
  EXPECT_EQ(passed, 0);  // the checksum catches every single-byte change
}

// ---- drivers ----

/// A velocity report with bottom lock: 0.5 m/s ahead, 5 m above the bottom.
A50Velocity bottom_lock_report() {
  A50Velocity v;
  v.velocity_m_s = Vector3(0.5, 0.0, 0.01);
  v.fom_m_s = 0.01;
  v.has_covariance = true;
  v.covariance = Vector3(1e-4, 4e-4, 1e-4).asDiagonal();
  v.velocity_valid = true;
  v.altitude_m = 5.0;
  return v;
}

SensorLinksConfig all_links() {
  SensorLinksConfig c;
  c.dvl.link.enabled = c.gnss.link.enabled = c.ahrs.link.enabled = true;
  return c;
}

TEST(SensorDrivers, StampOnArrivalMarkInvalidRefuseOutOfRangeAndMergeInTimeOrder) {
  const SensorLinksConfig config = all_links();
  Vehicle vehicle;
  DvlA50Driver dvl(nullptr, config.dvl);
  GnssNmeaDriver gnss(nullptr, config.gnss);
  VectorNavDriver ahrs(nullptr, config.ahrs, 10.0);
  char buf[2048];
  A50Velocity v = bottom_lock_report();
  dvl.feed(buf, write_a50_velocity(v, buf, sizeof(buf)), 1.25);
  v.velocity_valid = false;
  dvl.feed(buf, write_a50_velocity(v, buf, sizeof(buf)), 1.5);
  v.velocity_valid = true;
  v.velocity_m_s.x() = 40.0;  // beyond max_speed_m_s
  dvl.feed(buf, write_a50_velocity(v, buf, sizeof(buf)), 1.75);
  SensorReadings r;
  ASSERT_TRUE(dvl.pop(r));
  EXPECT_TRUE(r.has_dvl && r.dvl.bottom_lock);
  EXPECT_DOUBLE_EQ(r.dvl.time_s, 1.25);
  EXPECT_NEAR(r.dvl.std_m_s.y(), 0.02, 1e-12);  // sqrt of the covariance's diagonal
  ASSERT_TRUE(dvl.pop(r));
  EXPECT_FALSE(r.dvl.bottom_lock);
  EXPECT_EQ(r.dvl_status, Status::rejected);
  EXPECT_FALSE(dvl.pop(r));
  EXPECT_EQ(dvl.counts().invalid, 1);
  EXPECT_EQ(dvl.counts().out_of_range, 1);
  EXPECT_EQ(dvl.counts().readings, 2);
  EXPECT_STREQ(dvl.take_event(), "dvl: no bottom lock (velocity_valid false or status set): not fused");

  std::size_t n = write_gga(0, 59.9, 10.7, 1, 9, 0.75, 3.0, 40.0, true, buf, sizeof(buf));
  gnss.feed(buf, n, 2.0);
  n = write_gga(0, 0, 0, 0, 0, 0, 0, 0, false, buf, sizeof(buf));
  gnss.feed(buf, n, 2.2);
  n = write_gga(0, 59.9, 10.7, 1, 3, 50.0, 3.0, 40.0, true, buf, sizeof(buf));  // HDOP 50
  gnss.feed(buf, n, 2.4);
  ASSERT_TRUE(gnss.pop(r));
  EXPECT_NEAR(r.gps.horizontal_std_m, 0.75 * config.gnss.uere_m, 1e-12);
  EXPECT_NEAR(r.gps.vertical_std_m, 2.0 * 0.75 * config.gnss.uere_m, 1e-12);
  EXPECT_NEAR(r.gps.alt_m, 43.0, 1e-9);  // MSL + geoid separation: the ellipsoid height
  EXPECT_FALSE(gnss.pop(r));
  EXPECT_EQ(gnss.counts().invalid, 1);
  EXPECT_EQ(gnss.counts().out_of_range, 1);

  // IMU at 100 Hz: every line a sample; attitude handed on at 10 Hz.
  for (int k = 1; k <= 20; ++k) {
    n = write_vnymr(Vector3(90, 1, 2), Vector3::Zero(), Vector3(0, 0, -9.81), Vector3(0.01, 0, 0), buf, sizeof(buf));
    ahrs.feed(buf, n, 0.01 * k);
  }
  int imu = 0, att = 0;
  while (ahrs.pop(r)) {
    imu += r.has_imu;
    att += r.has_attitude;
    if (r.has_attitude) {
      EXPECT_NEAR(r.attitude.rpy_rad.z(), kPi / 2, 1e-9);
    }
  }
  EXPECT_EQ(imu, 20);
  EXPECT_EQ(att, 3);  // at 0.01, 0.10, 0.20 s
  // 50 rad/s is beyond the unit's gyro range (the writer saturates at its width: a line by hand).
  const std::string fast = framed("VNYMR,+090.000,+001.000,+002.000,+00.0000,+00.0000,+00.0000,+00.000,+00.000,-09.810,"
                                  "+50.000000,+0.000000,+0.000000") + "\r\n";
  ahrs.feed(fast.data(), fast.size(), 0.3);
  EXPECT_EQ(ahrs.counts().out_of_range, 1);
  EXPECT_FALSE(ahrs.pop(r));
}

/// A ByteLink over a string the test fills.
class StringLink final : public ByteLink {
 public:
  std::string data;
  bool failed = false;
  long read_some(char* out, std::size_t cap) noexcept override {
    if (failed) return -1;
    const std::size_t n = std::min(cap, data.size());
    std::memcpy(out, data.data(), n);
    data.erase(0, n);
    return static_cast<long>(n);
  }
  bool write_all(const char*, std::size_t) noexcept override { return true; }
  bool is_open() const noexcept override { return open; }
  bool reopen() noexcept override {
    open = true;
    failed = false;
    return true;
  }
  void close() noexcept override { open = false; }
  const std::string& describe() const noexcept override { return what; }
  bool open = true;
  std::string what = "string";
};

TEST(SensorDrivers, TheMergeIsInTimeOrderAndSilenceIsStale) {
  SensorLinksConfig config = all_links();
  config.dvl.link.stale_after_s = 1.0;
  Vehicle vehicle;
  StringLink dvl_link, gnss_link, ahrs_link;
  SensorDrivers drivers(vehicle, config, &dvl_link, &gnss_link, &ahrs_link);
  char buf[2048];
  A50Velocity v;
  v.fom_m_s = 0.01;
  v.velocity_valid = true;
  double last = -1.0;
  int got = 0;
  for (int k = 1; k <= 300; ++k) {  // 3 s at a 10 ms poll
    const double t = 0.01 * k;
    std::size_t n = write_vnymr(Vector3::Zero(), Vector3::Zero(), Vector3(0, 0, -9.81), Vector3::Zero(), buf, sizeof(buf));
    ahrs_link.data.append(buf, n);
    if (k % 20 == 0 && t < 1.0) {
      n = write_a50_velocity(v, buf, sizeof(buf));
      dvl_link.data.append(buf, n);
    }
    if (k % 50 == 0) {
      n = write_gga(0, 1, 2, 1, 9, 1.0, 0, 0, true, buf, sizeof(buf));
      gnss_link.data.append(buf, n);
    }
    drivers.poll(t);
    if (k % 5 == 0) {  // the loop reads at 20 Hz
      SensorReadings r;
      while (drivers.next(t, r)) {
        const double rt = r.has_imu ? r.imu.time_s : r.has_dvl ? r.dvl.time_s : r.gps.time_s;
        EXPECT_GE(rt, last);
        last = rt;
        ++got;
      }
    }
  }
  EXPECT_EQ(got, 300 + 4 + 6);
  EXPECT_TRUE(drivers.dvl()->stale());  // the DVL fell silent at 0.8 s
  EXPECT_EQ(drivers.dvl()->counts().stale, 1);
  EXPECT_STREQ(drivers.take_event(), "dvl stale: silent for 1 s");
  EXPECT_FALSE(drivers.ahrs()->stale());
  // A device error closes the link; it is reopened at the reconnect interval.
  ahrs_link.failed = true;
  drivers.poll(3.01);
  EXPECT_EQ(drivers.ahrs()->counts().device_errors, 1);
  drivers.poll(3.5);
  EXPECT_EQ(drivers.ahrs()->counts().reopens, 0);
  drivers.poll(4.02);
  EXPECT_EQ(drivers.ahrs()->counts().reopens, 1);
}

TEST(SensorDrivers, APollOfEveryDriverAllocatesNothing) {
  SensorLinksConfig config = all_links();
  Vehicle vehicle;
  StringLink dvl_link, gnss_link, ahrs_link;
  dvl_link.data.reserve(1 << 16);
  gnss_link.data.reserve(1 << 16);
  ahrs_link.data.reserve(1 << 16);
  SensorDrivers drivers(vehicle, config, &dvl_link, &gnss_link, &ahrs_link);
  char buf[2048];
  std::size_t n = write_vnymr(Vector3::Zero(), Vector3::Zero(), Vector3(0, 0, -9.81), Vector3::Zero(), buf, sizeof(buf));
  for (int i = 0; i < 50; ++i) ahrs_link.data.append(buf, n);
  n = write_gga(0, 1, 2, 1, 9, 1.0, 0, 0, true, buf, sizeof(buf));
  for (int i = 0; i < 10; ++i) gnss_link.data.append(buf, n);
  SensorReadings r;
  long got = 0, allocated = -1;
  {
    test::AllocationCounter allocations;
    drivers.poll(0.5);
    while (drivers.next(1.0, r)) ++got;
    allocated = allocations.count();
  }
  EXPECT_EQ(allocated, 0);
  EXPECT_EQ(got, 60);
}

// On the vehicle the drivers poll on their own thread (start(), the wall clock). The DVL's JSON
// report is parsed into a document there, which allocates (bounded by the report's 4 kB limit);
// the loop's thread, which takes the readings with next(), allocates nothing.
TEST(SensorDrivers, OnTheWallClockTheDvlsJsonIsParsedOffTheLoopsThread) {
  SensorLinksConfig config = all_links();
  Vehicle vehicle;
  StringLink dvl_link;
  A50Velocity v = bottom_lock_report();
  v.beams = v.beams_valid = 4;
  char buf[2048];
  const std::size_t n = write_a50_velocity(v, buf, sizeof(buf));
  constexpr int kReports = 40;
  for (int i = 0; i < kReports; ++i) dvl_link.data.append(buf, n);
  SensorDrivers drivers(vehicle, config, &dvl_link, nullptr, nullptr);
  MonotonicClock clock;
  SensorReadings r;
  int got = 0;
  long on_loop_thread = -1, in_process = -1;
  {
    test::AllocationCounter allocations;
    drivers.start(clock);  // starting the thread allocates, on this thread
    test::AllocationCounter loop_allocations;
    // A hang guard only: the driver's thread reads the 40 reports in its first polls.
    while (got < kReports && clock.now_s() < 60.0) {
      if (drivers.next(kInf, r)) {
        got += r.has_dvl;
      } else {
        std::this_thread::yield();
      }
    }
    on_loop_thread = loop_allocations.count_on_this_thread();
    drivers.stop();
    in_process = allocations.count();
  }
  EXPECT_EQ(got, kReports);
  EXPECT_EQ(on_loop_thread, 0);
  EXPECT_GT(in_process, kReports);  // the documents were built, on the driver's thread
  EXPECT_EQ(drivers.dvl()->counts().messages, kReports);
}

TEST(SensorLinks, TheLoaderReadsTheSensorsStrictlyWithTheStructsDefaults) {
  const std::string dir = std::string(MVP_SOURCE_DIR) + "/examples/articulated_auv";
  const Vehicle v = load_vehicle(dir + "/vehicle.yaml");
  auto error = [&](const std::string& yaml) -> std::string {
    try {
      load_links_from_string(yaml, v, "links");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  const LinksConfig c = load_links_from_string(
      "sensors:\n  dvl: {transport: tcp}\n  gnss: {transport: serial, device: /dev/ttyUSB0, uere_m: 3}\n"
      "  ahrs: {transport: serial, device: /dev/ttyUSB1, declination_deg: 4.5}\n"
      "motor_controller: {transport: serial, device: /dev/ttyACM0, barometer: {water_density_kg_m3: 1000}}\n", v);
  const DvlDriverConfig dvl;
  EXPECT_TRUE(c.sensors.dvl.link.enabled);
  EXPECT_EQ(c.sensors.dvl.link.host, dvl.link.host);  // the A50's factory address and port
  EXPECT_EQ(c.sensors.dvl.link.port, 16171);
  EXPECT_EQ(c.sensors.gnss.link.baud, 9600);
  EXPECT_EQ(c.sensors.gnss.uere_m, 3.0);
  EXPECT_EQ(c.sensors.ahrs.declination_deg, 4.5);
  EXPECT_EQ(c.motor.barometer.water_density_kg_m3, 1000.0);
  EXPECT_FALSE(load_links(dir + "/links.yaml", v).sensors.any());
  EXPECT_TRUE(load_links(dir + "/links_sensors.yaml", v).sensors.ahrs.link.enabled);
  EXPECT_NE(error("sensors: {gnss: {transport: serial}}\n").find("sensors.gnss.device = (missing)"), std::string::npos);
  EXPECT_NE(error("sensors: {gnss: {transport: simulated, uere_m: -1}}\nmotor_controller: {transport: simulated}\n")
                .find("sensors.gnss.uere_m = -1"), std::string::npos);
  EXPECT_NE(error("sensors: {ahrs: {transport: simulated, protocol: xsens}}\nmotor_controller: {transport: simulated}\n")
                .find("sensors.ahrs.protocol = xsens"), std::string::npos);
  EXPECT_NE(error("sensors: {dvl: {transport: simulated}}\nmotor_controller: {transport: serial, device: /dev/x}\n")
                .find("sensors.dvl.transport = simulated"), std::string::npos);
  EXPECT_NE(error("sensors: {dvl: {transport: tcp}}\nmotor_controller: {transport: simulated}\nclock: lockstep\n")
                .find("clock: lockstep runs simulated sensors only"), std::string::npos);
  EXPECT_NE(error("sensors: {dvl: {transport: tcp, fom: 1}}\n").find("sensors.dvl.fom"), std::string::npos);
  EXPECT_NE(error("motor_controller: {transport: simulated, barometer: {max_depth_m: 0}}\n")
                .find("motor_controller.barometer.max_depth_m = 0"), std::string::npos);
}

}  // namespace
}  // namespace mvp
