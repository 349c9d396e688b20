// Parse throughput of the navigation sensors' byte formats (runtime/sensor_protocols.hpp): the
// NMEA 0183 GNSS stream (GGA, RMC, VTG) and the DVL A50's JSON reports, each cut into lines by the
// drivers' assembler and parsed, as the drivers do. bench/run_sensor_parser_bench.py runs it beside
// pynmea2 and Python's json on the same bytes.
//   bench_sensor_parsers [--write DIR] [--nmea FILE] [--a50 FILE] [--seconds S]   MB/s per format
//   bench_sensor_parsers --smoke                                                 a short run
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "mvp/runtime/sensor_protocols.hpp"

using namespace mvp::sensor_io;

namespace {

std::string nmea_stream(int fixes) {
  std::string s;
  char buf[256];
  for (int i = 0; i < fixes; ++i) {
    const double t = 0.2 * i;
    const double lat = 59.9 + 1e-6 * i, lon = 10.7 - 2e-6 * i;
    s.append(buf, write_gga(t, lat, lon, 1, 10, 0.8, 12.3, 40.1, true, buf, sizeof(buf)));
    s.append(buf, write_rmc(t, true, lat, lon, 1.1, 87.5, buf, sizeof(buf)));
    s.append(buf, write_vtg(87.5, 1.1, true, buf, sizeof(buf)));
  }
  return s;
}

std::string a50_stream(int reports) {
  std::string s;
  char buf[4096];
  A50Velocity v;
  v.has_covariance = true;
  v.beams = v.beams_valid = 4;
  v.velocity_valid = true;
  for (int i = 0; i < reports; ++i) {
    v.time_ms = 200.0 + 1e-3 * i;
    v.velocity_m_s = mvp::Vector3(0.5 + 1e-5 * i, -0.01 * std::sin(i), 0.002);
    v.fom_m_s = 0.0123 + 1e-7 * i;
    v.covariance = mvp::Vector3(1.1e-4, 1.2e-4, 3.3e-5).asDiagonal();
    v.covariance(0, 1) = v.covariance(1, 0) = -3.4e-9;
    v.altitude_m = 7.25 + 1e-4 * i;
    s.append(buf, write_a50_velocity(v, buf, sizeof(buf)));
  }
  return s;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// MB/s of parsing `bytes` with `parse(line, n) -> ok`, repeated for at least `seconds`.
template <typename Parse>
void measure(const char* name, const std::string& bytes, double seconds, Parse&& parse) {
  using Clock = std::chrono::steady_clock;
  long passes = 0, lines = 0, ok = 0;
  const auto t0 = Clock::now();
  double elapsed = 0.0;
  do {
    LineAssembler<kA50MaxReportBytes> a(bytes.empty() ? '$' : bytes[0], bytes[0] == '$');
    a.feed(bytes.data(), bytes.size(), [&](const char* line, std::size_t n) {
      ++lines;
      ok += parse(line, n);
    }, [](ParseError) {});
    ++passes;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  } while (elapsed < seconds);
  const double mb = static_cast<double>(bytes.size()) * static_cast<double>(passes) / 1e6;
  std::printf("%s: %.1f MB/s (%ld lines, %ld parsed, %.0f ns per line, %zu bytes x %ld passes)\n", name, mb / elapsed,
              lines, ok, 1e9 * elapsed / static_cast<double>(lines), bytes.size(), passes);
}

}  // namespace

int main(int argc, char** argv) {
  std::string write_dir, nmea_path, a50_path;
  double seconds = 3.0;
  bool smoke = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--smoke") smoke = true;
    else if (a == "--write") write_dir = value();
    else if (a == "--nmea") nmea_path = value();
    else if (a == "--a50") a50_path = value();
    else if (a == "--seconds") seconds = std::atof(value().c_str());
    else {
      std::fprintf(stderr, "usage: bench_sensor_parsers [--write DIR] [--nmea FILE] [--a50 FILE] [--seconds S] [--smoke]\n");
      return 2;
    }
  }
  const std::string nmea = nmea_path.empty() ? nmea_stream(smoke ? 100 : 20000) : read_file(nmea_path);
  const std::string a50 = a50_path.empty() ? a50_stream(smoke ? 100 : 5000) : read_file(a50_path);
  if (!write_dir.empty()) {
    std::ofstream(write_dir + "/nmea.txt", std::ios::binary) << nmea;
    std::ofstream(write_dir + "/a50.jsonl", std::ios::binary) << a50;
    std::printf("wrote %s/nmea.txt (%zu bytes) and %s/a50.jsonl (%zu bytes)\n", write_dir.c_str(), nmea.size(),
                write_dir.c_str(), a50.size());
    return 0;
  }
  if (smoke) seconds = 0.0;
  NmeaSentence s;
  measure("nmea (mvp parse_nmea)", nmea, seconds, [&](const char* l, std::size_t n) { return parse_nmea(l, n, s) == ParseError::ok; });
  A50Report r;
  measure("a50 (mvp parse_a50, nlohmann-json)", a50, seconds,
          [&](const char* l, std::size_t n) { return parse_a50(std::string_view(l, n), r) == ParseError::ok; });
  return 0;
}
