// The vehicle program's loop timing on the wall clock, beside the floor this machine gives: a bare
// clock_nanosleep(TIMER_ABSTIME) loop at the same rate (the cyclictest method), measured in the same
// run, one after the other.
//
//   bench_vehicle_loop [--seconds S] [--rates 20,100] [--khz-seconds S] [--realtime PRIO] | --smoke
//
// For each rate: mvp-vehicle's loop (VehicleProgram: EKF + helm + controller + allocator on the
// articulated AUV's survey) in front of the simulated motor board on its own thread, every byte over
// a pty pair; then 1 kHz without the link (the board only as the sensor source). Prints, per case,
// how late each cycle started (p50 / p99 / p99.9 / max), the period jitter, overruns, the link's
// bytes per second and the CPU the loop thread used (and, of it, the link's reads and writes).
// Default 600 s per rate (the figure of docs/vehicle_program.md); --smoke: 2 s, not meaningful.
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_stats.hpp"
#include "mvp/config/links.hpp"
#include "mvp/config/mission_yaml.hpp"
#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/runtime/byte_link.hpp"
#include "mvp/runtime/clock.hpp"
#include "mvp/runtime/simulated_board.hpp"
#include "mvp/runtime/vehicle_program.hpp"

namespace {

using namespace mvp;

struct Figures {
  TimingFigures late, period;
  long overruns = 0, skipped = 0, cycles = 0;
  double tx_Bps = 0, rx_Bps = 0, cpu_pct = 0, link_cpu_pct = 0;
};

/// The peer: sleep to each absolute start, record how late it woke. A wake-up a whole period or more
/// late skips the periods already gone, counted, as the vehicle loop does, so that the two loops'
/// skipped counts compare: the peer does no work, so every skip it shows is the machine's.
Figures bare_timer(double rate_Hz, double seconds) {
  const double dt = 1.0 / rate_Hz;
  const auto n = static_cast<std::size_t>(seconds * rate_Hz);
  std::vector<double> late, period;
  late.reserve(n);
  period.reserve(n);
  const double t0 = monotonic_s() + 0.01;
  double prev = std::nan("");
  long skipped = 0;
  for (std::size_t k = 0; k < n; ++k) {
    double at = t0 + static_cast<double>(k) * dt;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(at);
    ts.tv_nsec = static_cast<long>((at - std::floor(at)) * 1e9);
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
    }
    const double now = monotonic_s();
    if (now - at >= dt) {
      const auto skip = static_cast<std::size_t>(std::floor((now - at) / dt));
      skipped += static_cast<long>(skip);
      k += skip;
      at = t0 + static_cast<double>(k) * dt;
    }
    late.push_back((now - at) * 1e6);
    if (std::isfinite(prev)) period.push_back(std::abs(now - prev - dt) * 1e6);
    prev = now;
  }
  auto figures = [](const std::vector<double>& v) {
    return TimingFigures{static_cast<long>(v.size()), bench::percentile(v, 0.5), bench::percentile(v, 0.99),
                         bench::percentile(v, 0.999), v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end())};
  };
  Figures f;
  f.late = figures(late);
  f.period = figures(period);
  f.cycles = static_cast<long>(late.size());
  f.skipped = skipped;
  return f;
}

Figures program(const Mission& mission, const Vehicle& vehicle, double rate_Hz, double seconds, bool with_link) {
  LinksConfig links = default_links(vehicle);
  links.control_rate_Hz = rate_Hz;
  SimulatedLoopSettings plant = simulated_loop_settings(mission.simulation);
  plant.loop.control_rate_Hz = rate_Hz;
  plant.physics_rate_Hz = std::max(plant.physics_rate_Hz, rate_Hz);
  auto [host, device] = pty_link_pair();
  SimulatedBoard board(vehicle, plant, links.motor, *device);
  board.reset(mission.simulation.initial_state);
  MonotonicClock clock;
  VehicleProgram p(mission, vehicle, links, with_link ? host.get() : nullptr, &board, clock);
  board.start();
  clock.restart();
  ProgramOptions o;
  o.duration_s = seconds;
  o.stop_at_mission_end = false;
  const ProgramSummary s = p.run(o);
  board.stop();
  Figures f;
  f.late = s.late;
  f.period = s.period_jitter;
  f.overruns = s.overruns;
  f.skipped = s.skipped_cycles;
  f.cycles = s.cycles;
  f.tx_Bps = static_cast<double>(s.tx_bytes) / seconds;
  f.rx_Bps = static_cast<double>(s.link.bytes) / seconds;
  f.cpu_pct = 100.0 * s.cpu_s / seconds;
  f.link_cpu_pct = 100.0 * s.link_s / seconds;
  return f;
}

void print(const char* what, const Figures& f, bool link) {
  std::printf("  %-34s late p50 %7.1f  p99 %7.1f  p99.9 %7.1f  max %8.1f us | period jitter p99 %7.1f us | "
              "%ld cycles, %ld overruns, %ld skipped",
              what, f.late.p50_us, f.late.p99_us, f.late.p999_us, f.late.max_us, f.period.p99_us, f.cycles, f.overruns,
              f.skipped);
  if (link) std::printf(" | link tx %.0f B/s rx %.0f B/s | loop CPU %.2f %% (link I/O %.2f %%)", f.tx_Bps, f.rx_Bps, f.cpu_pct, f.link_cpu_pct);
  else if (f.cpu_pct > 0) std::printf(" | loop CPU %.2f %%", f.cpu_pct);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 600.0, khz_seconds = 60.0;
  std::vector<double> rates{20.0, 100.0};
  int realtime = 0;
  bool smoke = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_vehicle_loop: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--smoke") smoke = true;
    else if (a == "--seconds") seconds = std::atof(value());
    else if (a == "--khz-seconds") khz_seconds = std::atof(value());
    else if (a == "--realtime") realtime = std::atoi(value());
    else if (a == "--rates") {
      rates.clear();
      std::string list = value();
      for (std::size_t at = 0; at < list.size();) {
        const std::size_t comma = list.find(',', at);
        rates.push_back(std::atof(list.substr(at, comma - at).c_str()));
        at = comma == std::string::npos ? list.size() : comma + 1;
      }
    } else {
      std::fprintf(stderr, "usage: bench_vehicle_loop [--seconds S] [--rates 20,100] [--khz-seconds S] [--realtime PRIO] | --smoke\n");
      return 2;
    }
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each case's lines as soon as it ends (runs are long)
  if (smoke) {
    seconds = 2.0;
    khz_seconds = 2.0;
  }
  if (realtime > 0) {
    sched_param sp{};
    sp.sched_priority = realtime;
    if (::sched_setscheduler(0, SCHED_FIFO, &sp) != 0) std::printf("(SCHED_FIFO %d not permitted: normal priority)\n", realtime);
    ::mlockall(MCL_CURRENT | MCL_FUTURE);
  }
  const std::string dir = std::string(MVP_SOURCE_DIR) + "/examples/articulated_auv";
  const Mission mission = load_mission(dir + "/survey.yaml");
  const Vehicle vehicle = simulated_mission_vehicle(load_vehicle(dir + "/vehicle.yaml"), mission);
  std::printf("vehicle loop timing, articulated AUV survey, wall clock%s (%.0f s per rate)%s\n",
              realtime > 0 ? ", SCHED_FIFO" : "", seconds, smoke ? "  -- SMOKE RUN, figures not meaningful" : "");
  for (double rate : rates) {
    std::printf("%.0f Hz\n", rate);
    print("bare clock_nanosleep loop (peer)", bare_timer(rate, seconds), false);
    print("mvp-vehicle loop + link (pty)", program(mission, vehicle, rate, seconds, true), true);
  }
  if (khz_seconds > 0.0) {  // --khz-seconds 0: the control rates only
    std::printf("1000 Hz, no motor link\n");
    print("bare clock_nanosleep loop (peer)", bare_timer(1000.0, khz_seconds), false);
    print("mvp-vehicle loop", program(mission, vehicle, 1000.0, khz_seconds, false), false);
  }
  return 0;
}
