// mvp-vehicle: the program that runs on the vehicle (docs/vehicle_program.md).
//
//   mvp-vehicle VEHICLE.yaml MISSION.yaml [--links links.yaml] [--log DIR] [options]
//   mvp-vehicle --replay LOGDIR [--log OUTDIR]
//
// Loads the vehicle, the mission and the links strictly, opens the motor-controller link (or the
// simulated board behind a pty or socket pair), and runs the loop (runtime/vehicle_program.hpp)
// until the mission ends, --duration passes, or SIGINT / SIGTERM (thrust is zeroed first).

#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "mvp/config/config_file.hpp"
#include "mvp/config/links.hpp"
#include "mvp/config/mission_yaml.hpp"
#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/core/error.hpp"
#include "mvp/runtime/byte_link.hpp"
#include "mvp/runtime/clock.hpp"
#include "mvp/runtime/cycle_log.hpp"
#include "mvp/runtime/operator_channel.hpp"
#include "mvp/runtime/power.hpp"
#include "mvp/runtime/sensor_drivers.hpp"
#include "mvp/runtime/simulated_board.hpp"
#include "mvp/runtime/simulated_sensors.hpp"
#include "mvp/runtime/vehicle_program.hpp"

namespace {

using namespace mvp;

std::atomic<VehicleProgram*> g_program{nullptr};

/// How often, in simulated time, the drivers read their simulated devices on the lockstep clock.
constexpr double kSensorPollStep_s = 0.001;

extern "C" void on_signal(int) {
  if (VehicleProgram* p = g_program.load()) p->stop();
}

constexpr const char* kUsage = R"(usage: mvp-vehicle VEHICLE.yaml MISSION.yaml [--links LINKS.yaml] [--log DIR] [options]
       mvp-vehicle --replay LOGDIR [--log OUTDIR]

Runs the vehicle's GNC loop (navigation -> helm -> controller -> allocator) at the control rate,
talking to MVP's motor-controller board over its byte protocol (docs/mcu_protocol.md).
LINKS.yaml says which device (serial, tcp) or the simulated board (docs/vehicle_program.md);
without it the simulated board on the wall clock.

options:
  --links FILE         the hardware links (default: the simulated board, default channel map)
  --log DIR            write log.csv, timing.csv, raw.bin and summary.json into DIR
  --duration S         stop after S seconds (default: the mission's end)
  --request T:STATE    ask the helm for STATE at T s (an operator's request; repeatable)
  --stall T:S          stall the loop for S seconds at T (a watchdog test; repeatable)
  --seed N             the simulated board's sensor noise seed (default 0)
  --replay LOGDIR      run the loop again on LOGDIR's recorded input (lockstep), log to
                       --log OUTDIR (default LOGDIR/replay)
  --realtime PRIO      ask for SCHED_FIFO at PRIO (1..99) and lock memory (overrides links.yaml)
  --quiet              print only the summary's verdict line
  -h, --help           this text
  --version            the version
)";

struct Args {
  std::string vehicle, mission, links, log, replay;
  double duration = kInf;
  std::vector<OperatorRequest> requests;
  std::vector<ProgramOptions::Stall> stalls;
  std::uint64_t seed = 0;
  int realtime = -1;
  bool quiet = false;
};

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << "mvp-vehicle: " << what << "\n(mvp-vehicle --help for usage)\n";
  std::exit(2);
}

double parse_number(const std::string& text, const std::string& what) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v)) throw std::invalid_argument(text);
    return v;
  } catch (const std::exception&) {
    usage_error(what + " = " + text + ": expected a finite number");
  }
}

std::pair<double, std::string> split_pair(const std::string& text, const std::string& what) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    usage_error(what + " = " + text + ": expected TIME:VALUE");
  return {parse_number(text.substr(0, colon), what), text.substr(colon + 1)};
}

Args parse(int argc, char** argv) {
  Args a;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(arg + ": needs a value");
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else if (arg == "--version") {
      std::cout << "mvp-vehicle " << MVP_VERSION << "\n";
      std::exit(0);
    } else if (arg == "--links") {
      a.links = value();
    } else if (arg == "--log") {
      a.log = value();
    } else if (arg == "--replay") {
      a.replay = value();
    } else if (arg == "--duration") {
      a.duration = parse_number(value(), "--duration");
      if (!(a.duration > 0)) usage_error("--duration = " + std::to_string(a.duration) + ": must be > 0");
    } else if (arg == "--request") {
      auto [t, state] = split_pair(value(), "--request");
      a.requests.push_back(OperatorRequest{t, state});
    } else if (arg == "--stall") {
      auto [t, s] = split_pair(value(), "--stall");
      const double seconds = parse_number(s, "--stall seconds");
      if (!(t >= 0 && seconds > 0 && seconds <= 60)) usage_error("--stall: expected T >= 0 and 0 < S <= 60");
      a.stalls.push_back(ProgramOptions::Stall{t, seconds});
    } else if (arg == "--seed") {
      const double s = parse_number(value(), "--seed");
      if (!(s >= 0 && s < 9.007199254740992e15 && s == std::floor(s))) usage_error("--seed: expected an integer >= 0");
      a.seed = static_cast<std::uint64_t>(s);
    } else if (arg == "--realtime") {
      const double p = parse_number(value(), "--realtime");
      if (!(p >= 0 && p <= 99 && p == std::floor(p))) usage_error("--realtime: expected an integer 0 … 99");
      a.realtime = static_cast<int>(p);
    } else if (arg == "--quiet") {
      a.quiet = true;
    } else if (!arg.empty() && arg[0] == '-') {
      usage_error("unknown option " + arg);
    } else {
      positional.push_back(arg);
    }
  }
  if (!a.replay.empty()) {
    if (!positional.empty()) usage_error("--replay takes its files from LOGDIR: no VEHICLE / MISSION arguments");
  } else if (positional.size() != 2) {
    usage_error("expected VEHICLE.yaml MISSION.yaml (got " + std::to_string(positional.size()) + " files)");
  } else {
    a.vehicle = positional[0];
    a.mission = positional[1];
  }
  return a;
}

void try_realtime(int priority) {
  if (priority <= 0) return;
  sched_param p{};
  p.sched_priority = priority;
  if (::sched_setscheduler(0, SCHED_FIFO, &p) != 0)
    std::cerr << "mvp-vehicle: SCHED_FIFO priority " << priority << " not permitted (" << std::strerror(errno)
              << "): running at normal priority. Grant it with `setcap cap_sys_nice+ep mvp-vehicle` or an rtprio "
                 "limit in /etc/security/limits.conf.\n";
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    std::cerr << "mvp-vehicle: mlockall not permitted (" << std::strerror(errno)
              << "): memory may be paged. Raise the memlock limit (ulimit -l) to lock it.\n";
}

void copy_file(const std::string& from, const std::string& to) {
  std::ofstream out(to, std::ios::binary);
  out << read_config_file(from);
  if (!out) throw IoError(to, std::strerror(errno), "a file the log can be written to");
}

const char* failure_evidence(const ThrusterFailure& f) {
  if (f.reported) return "reported";
  return f.runaway ? "gives far more than asked" : "gives far less than asked";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

std::string json_text(const std::string& t) {
  std::string out = "\"";
  for (char c : t) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out + "\"";
}

std::string timing_json(const TimingFigures& f) {
  return "{\"samples\": " + std::to_string(f.samples) + ", \"p50_us\": " + json_number(f.p50_us) +
         ", \"p99_us\": " + json_number(f.p99_us) + ", \"p999_us\": " + json_number(f.p999_us) +
         ", \"max_us\": " + json_number(f.max_us) + "}";
}

/// The drivers' counts (docs/vehicle_program.md), a JSON object's members.
std::string sensors_json(SensorDrivers* d, long depth_out_of_range) {
  std::ostringstream j;
  j << ",\n  \"sensors\": {\"barometer\": {\"out_of_range\": " << depth_out_of_range << "}";
  for (int i = 0; d && i < d->size(); ++i) {
    const SensorDriver& s = *d->driver(i);
    const SensorCounts& c = s.counts();
    j << ", " << json_text(s.name()) << ": {\"bytes\": " << c.bytes << ", \"lines\": " << c.lines
      << ", \"messages\": " << c.messages << ", \"readings\": " << c.readings << ", \"bad_checksum\": " << c.bad_checksum
      << ", \"no_checksum\": " << c.no_checksum << ", \"malformed\": " << c.malformed << ", \"oversize\": " << c.oversize
      << ", \"truncated\": " << c.truncated << ", \"noise_bytes\": " << c.noise_bytes << ", \"unknown\": " << c.unknown
      << ", \"invalid\": " << c.invalid << ", \"out_of_range\": " << c.out_of_range << ", \"stale\": " << c.stale
      << ", \"device_errors\": " << c.device_errors << ", \"reopens\": " << c.reopens << ", \"dropped\": " << c.dropped << "}";
  }
  j << "}";
  return j.str();
}

std::string summary_json(const ProgramSummary& s, double rate_Hz, bool simulated_clock, const std::string& transport,
                         const std::string& extra = "") {
  std::ostringstream j;
  j << "{\n  \"stop_reason\": " << json_text(s.stop_reason) << ",\n  \"time_s\": " << json_number(s.time_s)
    << ",\n  \"control_rate_Hz\": " << json_number(rate_Hz) << ",\n  \"clock\": \"" << (simulated_clock ? "lockstep" : "wall")
    << "\",\n  \"transport\": " << json_text(transport) << ",\n  \"cycles\": " << s.cycles
    << ",\n  \"skipped_cycles\": " << s.skipped_cycles << ",\n  \"overruns\": " << s.overruns
    << ",\n  \"late\": " << timing_json(s.late) << ",\n  \"period_jitter\": " << timing_json(s.period_jitter)
    << ",\n  \"compute\": " << timing_json(s.compute) << ",\n  \"cpu_s\": " << json_number(s.cpu_s)
    << ",\n  \"link_io_s\": " << json_number(s.link_s)
    << ",\n  \"final_state\": " << json_text(s.final_state) << ",\n  \"health_trip\": " << json_text(s.health_trip)
    << ",\n  \"link\": {\"rx_bytes\": " << s.link.bytes << ", \"tx_bytes\": " << s.tx_bytes << ", \"lines\": " << s.link.lines
    << ", \"bad_checksum\": " << s.link.bad_checksum << ", \"no_checksum\": " << s.link.no_checksum
    << ", \"malformed\": " << s.link.malformed << ", \"unknown\": " << s.link.unknown << ", \"oversize\": " << s.link.oversize
    << ", \"truncated\": " << s.link.truncated << ", \"noise_bytes\": " << s.link.noise_bytes
    << ", \"tx_failures\": " << s.tx_failures << ", \"reopens\": " << s.reopens << "},\n  \"link_losses\": [";
  for (std::size_t i = 0; i < s.link_losses.size(); ++i) {
    const LinkLossEvent& e = s.link_losses[i];
    j << (i ? ", " : "") << "{\"last_line_s\": " << json_number(e.last_line_s) << ", \"detected_s\": " << json_number(e.detected_s)
      << ", \"up_again_s\": " << json_number(e.up_again_s) << ", \"resumed_s\": " << json_number(e.resumed_s) << "}";
  }
  j << "],\n  \"watchdog_trips_s\": [";
  for (std::size_t i = 0; i < s.watchdog_trips.size(); ++i) j << (i ? ", " : "") << json_number(s.watchdog_trips[i]);
  j << "],\n  \"operator\": [";
  for (std::size_t i = 0; i < s.answers.size(); ++i) {
    const OperatorAnswer& a = s.answers[i];
    j << (i ? ", " : "") << "{\"time_s\": " << json_number(a.time_s) << ", \"state\": " << json_text(a.state)
      << ", \"accepted\": " << (a.accepted ? "true" : "false") << ", \"reason\": " << json_text(a.reason) << "}";
  }
  j << "],\n  \"thruster_failures\": [";
  for (std::size_t i = 0; i < s.thruster_failures.size(); ++i)
    j << (i ? ", " : "") << "{\"thruster\": " << s.thruster_failures[i].thruster << ", \"time_s\": "
      << json_number(s.thruster_failures[i].time_s)
      << ", \"evidence\": \"" << failure_evidence(s.thruster_failures[i]) << "\"}";
  j << "],\n  \"operator_commands\": " << s.operator_commands << ",\n  \"zero_thrust_cycles\": " << s.zero_thrust_cycles << ",\n  \"log_rows\": " << s.log_rows
    << ",\n  \"log_dropped\": " << s.log_dropped << ",\n  \"raw_dropped\": " << s.raw_dropped << extra << "\n}\n";
  return j.str();
}

void print_sensors(SensorDrivers* d, long depth_out_of_range) {
  for (int i = 0; d && i < d->size(); ++i) {
    const SensorDriver& s = *d->driver(i);
    const SensorCounts& c = s.counts();
    std::printf("  %s: %ld readings from %ld lines; %ld rejected (checksum %ld, malformed %ld, oversize/truncated %ld), "
                "%ld invalid, %ld out of range, %ld stale, %ld device errors\n",
                s.name().c_str(), c.readings, c.lines, c.rejected(), c.bad_checksum + c.no_checksum, c.malformed,
                c.oversize + c.truncated, c.invalid, c.out_of_range, c.stale, c.device_errors);
  }
  if (depth_out_of_range) std::printf("  barometer: %ld readings out of range refused\n", depth_out_of_range);
}

void print_summary(const ProgramSummary& s, double rate_Hz, bool simulated_clock, bool quiet) {
  const bool clean = s.link.rejected() == 0 && s.link_losses.empty() && s.watchdog_trips.empty() && s.overruns == 0;
  std::printf("mvp-vehicle: %s after %.1f s (%ld cycles at %.0f Hz), helm in %s%s\n", s.stop_reason.c_str(), s.time_s,
              s.cycles, rate_Hz, s.final_state.c_str(), clean ? "" : " (see below)");
  if (quiet) return;
  if (!simulated_clock)
    std::printf("  loop: late p50 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.0f us; period jitter p99 %.0f us; "
                "%ld overruns, %ld skipped\n",
                s.late.p50_us, s.late.p99_us, s.late.p999_us, s.late.max_us, s.period_jitter.p99_us, s.overruns,
                s.skipped_cycles);
  std::printf("  compute per cycle: p50 %.0f us, p99 %.0f us, max %.0f us; loop thread CPU %.2f s", s.compute.p50_us,
              s.compute.p99_us, s.compute.max_us, s.cpu_s);
  if (!simulated_clock && s.time_s > 0)
    std::printf(" (%.2f %% of the run; link I/O %.2f %%)", 100.0 * s.cpu_s / s.time_s, 100.0 * s.link_s / s.time_s);
  std::printf("\n");
  std::printf("  motor link: %ld lines, %ld rejected, %ld noise bytes; rx %ld B, tx %ld B (%.0f B/s)\n", s.link.lines,
              s.link.rejected(), s.link.noise_bytes, s.link.bytes, s.tx_bytes, s.time_s > 0 ? static_cast<double>(s.tx_bytes) / s.time_s : 0.0);
  for (const LinkLossEvent& e : s.link_losses)
    std::printf("  link lost: last line %.2f s, detected %.2f s (after %.2f s); back %.2f s; resumed %.2f s\n", e.last_line_s,
                e.detected_s, e.detected_s - e.last_line_s, e.up_again_s, e.resumed_s);
  for (double t : s.watchdog_trips) std::printf("  host watchdog zeroed thrust at %.2f s\n", t);
  for (const ThrusterFailure& f : s.thruster_failures)
    std::printf("  thruster %d declared failed at %.2f s (%s)\n", f.thruster, f.time_s, failure_evidence(f));
  if (!s.health_trip.empty()) std::printf("  helm watchdog: %s\n", s.health_trip.c_str());
  if (s.log_dropped || s.raw_dropped) std::printf("  log: %ld rows and %ld raw records dropped (disk too slow)\n", s.log_dropped, s.raw_dropped);
}

int run(const Args& a) {
  namespace fs = std::filesystem;
  const bool replay = !a.replay.empty();
  const std::string vehicle_path = replay ? a.replay + "/vehicle.yaml" : a.vehicle;
  const std::string mission_path = replay ? a.replay + "/mission.yaml" : a.mission;
  const Vehicle file_vehicle = load_vehicle(vehicle_path);
  const Mission mission = load_mission(mission_path);
  std::string links_path = replay ? a.replay + "/links.yaml" : a.links;
  if (replay && !fs::exists(links_path)) links_path.clear();
  LinksConfig links = links_path.empty() ? default_links(file_vehicle) : load_links(links_path, file_vehicle);
  // In front of the simulated board the vehicle is the one the mission's simulation flies (as
  // `mvp-gnc sim` does); on hardware it is the vehicle file's.
  // (A replay reads the run's own links.yaml copy, so it sees the same vehicle.)
  const bool simulated = links.motor.transport == LinkTransport::simulated;
  const Vehicle vehicle = simulated ? simulated_mission_vehicle(file_vehicle, mission) : file_vehicle;
  if (replay) links.clock = "lockstep";
  const int realtime = a.realtime >= 0 ? a.realtime : links.realtime_priority;
  std::string log_dir = a.log;
  if (replay && log_dir.empty()) log_dir = a.replay + "/replay";

  // The plant behind the simulated board: the mission's simulation block, as `mvp-gnc sim` runs it.
  SimulatedLoopSettings plant = simulated_loop_settings(mission.simulation);
  plant.navigation.seed = a.seed;
  if (links.control_rate_Hz > 0) plant.loop.control_rate_Hz = links.control_rate_Hz;
  if (mission.datum) plant.loop.datum = GeodeticPosition{mission.datum->lat_deg, mission.datum->lon_deg, mission.datum->h_m};

  std::unique_ptr<FdLink> host_end, device_end;
  std::unique_ptr<SimulatedBoard> board;
  std::string transport = to_string(links.motor.transport);
  const bool lockstep = links.clock == "lockstep";
  if (replay) {
    transport = "replay";
  } else if (links.motor.transport == LinkTransport::serial) {
    host_end = open_serial(links.motor.device, links.motor.baud);
  } else if (links.motor.transport == LinkTransport::tcp) {
    host_end = open_tcp(links.motor.host, links.motor.port);
  } else {
    // A socket pair in lockstep (a write is readable at once: deterministic); a pty on the wall
    // clock (the bytes cross a tty as from the board's USB CDC port).
    if (lockstep) {
      std::tie(host_end, device_end) = socket_link_pair();
      transport = "simulated (socket pair)";
    } else {
      std::tie(host_end, device_end) = pty_link_pair();
      transport = "simulated (pty)";
    }
    board = std::make_unique<SimulatedBoard>(vehicle, plant, links.motor, *device_end);
  }
  // The navigation sensors' drivers (links.yaml sensors:), their simulated counterparts behind the
  // same bytes when asked for.
  std::unique_ptr<SimulatedSensorDevices> devices;
  std::unique_ptr<FdLink> dvl_link, gnss_link, ahrs_link;
  std::unique_ptr<SensorDrivers> drivers;
  if (!replay && links.sensors.any()) {
    const SensorLinksConfig& sc = links.sensors;
    const bool any_simulated = (sc.dvl.link.enabled && sc.dvl.link.transport == LinkTransport::simulated) ||
                               (sc.gnss.link.enabled && sc.gnss.link.transport == LinkTransport::simulated) ||
                               (sc.ahrs.link.enabled && sc.ahrs.link.transport == LinkTransport::simulated);
    if (any_simulated) {
      devices = std::make_unique<SimulatedSensorDevices>(sc, lockstep, mission.simulation.seabed_depth_m);
      board->set_sensor_devices(devices.get());
    }
    auto open_link = [&](const SensorLinkConfig& l, ByteLink* simulated_end, std::unique_ptr<FdLink>& own) -> ByteLink* {
      if (!l.enabled) return nullptr;
      if (l.transport == LinkTransport::simulated) return simulated_end;
      own = l.transport == LinkTransport::serial ? open_serial(l.device, l.baud) : open_tcp(l.host, l.port);
      return own.get();
    };
    ByteLink* dvl = open_link(sc.dvl.link, devices ? devices->dvl_host() : nullptr, dvl_link);
    ByteLink* gnss = open_link(sc.gnss.link, devices ? devices->gnss_host() : nullptr, gnss_link);
    ByteLink* ahrs = open_link(sc.ahrs.link, devices ? devices->ahrs_host() : nullptr, ahrs_link);
    drivers = std::make_unique<SensorDrivers>(vehicle, sc, dvl, gnss, ahrs);
    drivers->set_plant(board.get());
  }
  if (board) board->reset(mission.simulation.initial_state);
  ReadingSource* sensors = drivers ? static_cast<ReadingSource*>(drivers.get()) : board.get();
  std::unique_ptr<Clock> clock;
  if (lockstep) {
    auto ls = std::make_unique<LockstepClock>();
    if (board && drivers) {
      // The simulated devices write at their sensors' times and the drivers read after every
      // millisecond of plant time, so each reading is stamped when it arrived, as on the vehicle.
      ls->set_advance([b = board.get(), d = drivers.get()](double t) {
        const double start = b->time_s();
        const auto steps = static_cast<long>(std::floor((t - start) / kSensorPollStep_s + 1e-6));
        for (long i = 1; i <= steps; ++i) {
          const double u = start + static_cast<double>(i) * kSensorPollStep_s;
          b->advance_to(u);
          d->poll(u);
        }
        b->advance_to(t);
        d->poll(t);
      });
    } else if (board) {
      ls->set_advance([b = board.get()](double t) { b->advance_to(t); });
    }
    clock = std::move(ls);
  } else {
    clock = std::make_unique<MonotonicClock>();
  }

  std::vector<RawRecord> records;
  if (replay) records = read_raw_log(a.replay + "/raw.bin");

  std::unique_ptr<CycleLogger> logger;
  std::unique_ptr<VehicleProgram> program;
  program = std::make_unique<VehicleProgram>(mission, vehicle, links, host_end.get(), sensors, *clock);
  if (!log_dir.empty()) {
    logger = std::make_unique<CycleLogger>(log_dir, vehicle, program->helm_state_names(), program->owner_names(),
                                           true, board != nullptr, links.log_rotate_bytes);
    program->set_logger(logger.get());
    if (!replay) {
      copy_file(vehicle_path, log_dir + "/vehicle.yaml");
      copy_file(mission_path, log_dir + "/mission.yaml");
      if (!links_path.empty()) copy_file(links_path, log_dir + "/links.yaml");
    }
  }
  if (replay) program->set_replay(&records);
  // Payload ports; a replay switches simulated ones (it must not touch the vehicle's hardware).
  std::unique_ptr<PowerSwitch> power = replay && links.power.backend != "none"
                                           ? std::make_unique<SimulatedPowerSwitch>(links.power.ports)
                                           : open_power(links.power);
  program->set_power(power.get());
  // The operator channel (its token file checked, its socket bound) before the loop starts.
  std::unique_ptr<OperatorChannel> operator_channel;
  if (!replay && links.operator_channel.enabled()) {
    operator_channel = std::make_unique<OperatorChannel>(links.operator_channel, program->operator_vocabulary());
    program->set_operator_channel(operator_channel.get());
  }
  ProgramOptions options;
  // The mission's duration bounds every run (a safety timeout on the vehicle); its end state ends it sooner.
  options.duration_s = std::isfinite(a.duration) ? a.duration : mission.simulation.duration_s;
  options.requests = a.requests;
  options.stalls = a.stalls;

  try_realtime(realtime);
  g_program.store(program.get());
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  if (board && !lockstep) board->start();
  if (!lockstep) static_cast<MonotonicClock&>(*clock).restart();  // time 0 = the first cycle, not the setup
  if (drivers && !lockstep) drivers->start(*clock);
  if (!log_dir.empty()) {
    // Where the program's clock starts on CLOCK_MONOTONIC: another process (a test) relates the
    // log's times to its own clock with it.
    const double start = lockstep ? kNaN : static_cast<MonotonicClock&>(*clock).start_monotonic_s();
    std::ofstream(log_dir + "/run.json") << "{\"pid\": " << ::getpid() << ", \"start_monotonic_s\": "
                                         << json_number(start) << ", \"clock\": \"" << (lockstep ? "lockstep" : "wall")
                                         << "\"}\n";
  }
  if (!a.quiet)
    std::printf("mvp-vehicle: %s on %s, %s clock, %.0f Hz%s%s\n", vehicle.name.c_str(), transport.c_str(),
                lockstep ? "lockstep" : "wall", program->loop().settings().control_rate_Hz,
                log_dir.empty() ? "" : ", log ", log_dir.c_str());
  if (!board && !replay && !drivers)
    std::printf("mvp-vehicle: no navigation sensors in the links file (sensors: dvl, gnss, ahrs), only the motor "
                "board's barometer: navigation starts when a GPS fix and an AHRS attitude arrive; until then thrust "
                "stays at zero\n");
  if (operator_channel && !a.quiet) std::printf("mvp-vehicle: operator channel on %s\n", operator_channel->address().c_str());
  if (power && !a.quiet) std::printf("mvp-vehicle: %d power ports (%s)\n", power->ports(), power->backend());
  std::fflush(stdout);
  const ProgramSummary s = program->run(options);
  g_program.store(nullptr);
  if (drivers) drivers->stop();
  if (board) board->stop();
  const double rate = program->loop().settings().control_rate_Hz;
  print_summary(s, rate, lockstep, a.quiet);
  const long depth_refused = program->motor().depth_out_of_range();
  if (!a.quiet) print_sensors(drivers.get(), depth_refused);
  if (!log_dir.empty()) {
    std::ofstream out(log_dir + "/summary.json");
    out << summary_json(s, rate, lockstep, transport, sensors_json(drivers.get(), depth_refused));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  try {
    return run(args);
  } catch (const mvp::ConfigError& e) {
    std::cerr << "mvp-vehicle: invalid configuration:\n" << e.what() << "\n";
  } catch (const mvp::InputError& e) {
    std::cerr << "mvp-vehicle: " << e.what() << "\n";
  } catch (const mvp::IoError& e) {
    std::cerr << "mvp-vehicle: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "mvp-vehicle: " << e.what() << "\n";
  }
  return 1;
}
