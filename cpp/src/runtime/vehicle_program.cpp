#include "mvp/runtime/vehicle_program.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "mvp/core/error.hpp"
#include "mvp/guidance/mission_helm.hpp"

namespace mvp {

/// Durations in 1 µs bins up to 200 ms (beyond: the last bin), with the exact maximum.
struct VehicleProgram::Histogram {
  static constexpr std::size_t kBins = 200000;
  std::vector<long> bins = std::vector<long>(kBins, 0);
  long n = 0;
  double max_us = 0.0;
  void add(double us) noexcept {
    if (!std::isfinite(us)) return;
    us = std::max(0.0, us);
    const auto b = static_cast<std::size_t>(std::min(us, static_cast<double>(kBins - 1)));
    ++bins[b];
    ++n;
    max_us = std::max(max_us, us);
  }
  double quantile(double q) const noexcept {
    if (n == 0) return 0.0;
    const auto want = static_cast<long>(std::ceil(q * static_cast<double>(n)));
    long seen = 0;
    for (std::size_t b = 0; b < kBins; ++b) {
      seen += bins[b];
      if (seen >= want) return std::min(static_cast<double>(b) + 0.5, max_us);
    }
    return max_us;
  }
  TimingFigures figures() const noexcept {
    return TimingFigures{n, quantile(0.5), quantile(0.99), quantile(0.999), max_us};
  }
};

namespace {

VehicleLoopSettings loop_settings(const Mission& mission, const LinksConfig& links) {
  VehicleLoopSettings s;
  s.control_rate_Hz = links.control_rate_Hz > 0.0 ? links.control_rate_Hz : mission.simulation.control_rate_Hz;
  s.seabed_depth_m = mission.simulation.seabed_depth_m;
  s.navigation = true;
  if (mission.datum) s.datum = GeodeticPosition{mission.datum->lat_deg, mission.datum->lon_deg, mission.datum->h_m};
  return s;
}

double cpu_time_s() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

VehicleProgram::VehicleProgram(const Mission& mission, const Vehicle& vehicle, const LinksConfig& links,
                               ByteLink* motor, ReadingSource* sensors, Clock& clock, CycleLogger* logger)
    : mission_(mission),
      vehicle_(vehicle),
      links_(links),
      sensors_(sensors),
      clock_(clock),
      logger_(logger),
      helm_(build_helm(mission, vehicle)),
      loop_(vehicle, loop_settings(mission, links)),
      motor_(vehicle, links.motor, motor) {
  if (vehicle.thrusters.size() > static_cast<std::size_t>(kMaxLoggedThrusters))
    throw InputError("vehicle.thrusters", std::to_string(vehicle.thrusters.size()),
                     "the vehicle program drives at most " + std::to_string(kMaxLoggedThrusters) + " thrusters");
  set_logger(logger);
  loop_.reset(mission.simulation.initial_state);
  loop_.set_helm(helm_);
  loop_.set_mission_end(mission.simulation.end_state, mission.simulation.end_after_s);
  thrust_estimate_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(vehicle.thrusters.size()));
  losses_.reserve(1024);
  trips_.reserve(1024);
  answers_.reserve(1024);
  request_name_.reserve(kOperatorNameBytes);
  late_ = std::make_unique<Histogram>();
  period_ = std::make_unique<Histogram>();
  compute_ = std::make_unique<Histogram>();
}

VehicleProgram::~VehicleProgram() {
  watchdog_run_.store(false);
  if (watchdog_thread_.joinable()) watchdog_thread_.join();
}

std::vector<std::string> VehicleProgram::helm_state_names() const {
  std::vector<std::string> names;
  for (const auto& s : mission_.helm.states) names.push_back(s.name);
  return names;
}

std::vector<std::string> VehicleProgram::owner_names() const {
  std::vector<std::string> names;
  for (const auto& b : helm_->behaviors()) names.push_back(b->name());
  return names;
}

void VehicleProgram::set_replay(const std::vector<RawRecord>* records) {
  if (records && !clock_.simulated())
    throw InputError("replay", "wall clock", "a replay runs on the lockstep clock");
  replay_ = records;
}

void VehicleProgram::watchdog_check(double now_s) noexcept {
  const double limit = links_.watchdog_cycles * loop_.period_s();
  if (watchdog_tripped_.load() || !(now_s - last_fresh_s_.load() > limit + 1e-9)) return;
  std::unique_lock<std::mutex> lock(link_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // the loop is inside a send: it is not stalled
  motor_.send_zero_thrust();
  watchdog_tripped_.store(true);
  watchdog_trip_s_.store(now_s);
  watchdog_trips_.fetch_add(1);
}

void VehicleProgram::start_watchdog_thread() {
  if (watchdog_run_.exchange(true)) return;
  watchdog_thread_ = std::thread([this] {
    const auto period = std::chrono::microseconds(static_cast<long>(std::max(250.0, loop_.period_s() * 0.25e6)));
    while (watchdog_run_.load()) {
      watchdog_check(clock_.now_s());
      std::this_thread::sleep_for(period);
    }
  });
}

bool VehicleProgram::start_navigation_if_ready(const SensorReadings& r) noexcept {
  if (nav_started_) return true;
  if (!(r.has_gps && r.has_attitude)) return false;
  try {
    loop_.initialise_navigation(r);
    nav_started_ = true;
  } catch (...) {
    return false;
  }
  return true;
}

void VehicleProgram::fuse_reading(const SensorReadings& r, std::uint32_t k) noexcept {
  if (logger_) {
    const std::size_t n = encode_readings(r, encoded_, sizeof(encoded_));
    logger_->raw(RawKind::readings, k, encoded_, n);
  }
  if (!nav_started_) {
    if (start_navigation_if_ready(r)) return;  // initialise_navigation fused the rest of r
  }
  loop_.fuse(r);
}

TransitionResult VehicleProgram::make_request(const std::string& state, double t, std::uint32_t k, ProgramSummary&) noexcept {
  if (logger_) logger_->raw(RawKind::request, k, state.data(), state.size());
  TransitionResult r;
  try {
    r = loop_.request(state);
  } catch (...) {
    r.accepted = false;
    r.reason = "request failed";
  }
  if (answers_.size() < answers_.capacity()) {
    try {
      answers_.push_back(OperatorAnswer{t, state, r.accepted, r.reason});
    } catch (...) {
    }
  }
  if (r.accepted && awaiting_operator_) {
    awaiting_operator_ = false;
    if (!losses_.empty()) losses_.back().resumed_s = t;
    pending_event_ = "operator resumed thrust";
  }
  return r;
}

OperatorVocabulary VehicleProgram::operator_vocabulary() const {
  OperatorVocabulary v;
  v.helm_states = helm_state_names();
  for (const ControlMode& m : vehicle_.control_modes) {
    v.mode_names.push_back(m.name);
    v.mode_dofs.push_back(m.dofs);
  }
  if (power_)
    for (int i = 0; i < power_->ports(); ++i) v.power_ports.push_back(power_->name(i));
  else
    for (const PowerPortConfig& p : links_.power.ports) v.power_ports.push_back(p.name);
  return v;
}

void VehicleProgram::operator_command(const OperatorCommand& c, double t, std::uint32_t k, ProgramSummary& summary) noexcept {
  ++operator_commands_;
  bool ok = false;
  const char* why = "";
  const char* what = "";
  switch (c.kind) {
    case OperatorCommand::Kind::helm: {
      // make_request records it (a request record) and resumes thrust held after a link loss.
      request_name_.assign(c.name, strnlen(c.name, sizeof(c.name)));
      const TransitionResult r = make_request(request_name_, t, k, summary);
      if (operator_) operator_->answer(c, r.accepted, r.accepted ? "the helm goes there at this cycle" : r.reason.c_str());
      return;
    }
    case OperatorCommand::Kind::abort:
      loop_.stop_teleoperation();
      what = "(abort)";
      ok = true;
      if (helm_ && helm_->fail("operator abort")) {
        why = "the helm goes to its fail state";
      } else {
        awaiting_operator_ = true;
        why = "no fail state: thrust held at zero until a helm request";
      }
      pending_event_ = "operator abort";
      break;
    case OperatorCommand::Kind::teleop:
      what = "(teleop)";
      if (c.duration_s <= 0.0) {
        loop_.stop_teleoperation();
        ok = true;
        why = "the helm's setpoints again";
      } else if (awaiting_operator_) {
        why = "thrust is held at zero: resume with a helm request first";
      } else if (!nav_started_) {
        why = "navigation has not started";
      } else {
        DofSet dofs;
        for (Dof d : kAllDofs)
          if ((c.dofs >> index(d)) & 1u) dofs.insert(d);
        Vector12 sp = Vector12::Zero();
        for (int i = 0; i < 12; ++i) sp[i] = c.setpoint[i];
        loop_.teleoperate(c.mode, dofs, sp, t + c.duration_s);
        ok = true;
        why = "teleoperating";
        pending_event_ = "operator teleop";
      }
      break;
    case OperatorCommand::Kind::power: {
      what = "(power)";
      const int port = power_ ? power_->find(c.name) : -1;
      if (!power_) why = "no power manager (links.yaml power.backend)";
      else if (port < 0) why = "no such power port";
      else if (!power_->set(port, c.on)) why = "the power device refused the switch";
      else {
        ok = true;
        why = c.on ? "port on" : "port off";
        pending_event_ = "operator switched a power port";
      }
      break;
    }
  }
  if (logger_) logger_->raw(RawKind::operator_command, k, &c, sizeof(c));
  if (answers_.size() < answers_.capacity()) {
    try {
      answers_.push_back(OperatorAnswer{t, what, ok, ok ? "" : why});
    } catch (...) {
    }
  }
  if (operator_) operator_->answer(c, ok, why);
}

void VehicleProgram::publish_status(const CycleOutput& out, const char* source, double t) noexcept {
  OperatorStatus& s = status_;
  s.time_s = t;
  ++s.cycles;
  s.helm_state = out.helm ? out.helm->state : -1;
  s.mode = out.mode;
  for (int i = 0; i < 12; ++i) s.state[i] = out.state[i];
  s.link = to_string(motor_.state());
  s.command_source = source;
  s.navigation = nav_started_;
  s.awaiting_operator = awaiting_operator_;
  s.teleop = loop_.teleoperating(t);
  s.power = power_ ? power_->bits() : 0u;
  operator_->publish(s);
}

void VehicleProgram::cycle(std::uint32_t k, double t, const ProgramOptions& options, std::size_t& next_request,
                           std::size_t& next_record, ProgramSummary& summary) noexcept {
  const char* event = pending_event_;
  pending_event_ = "";
  if (logger_) logger_->raw(RawKind::cycle, k, &t, sizeof(t));
  // 1. input: the board's bytes and the sensors' readings (live or replayed)
  if (replay_) {
    const auto& rec = *replay_;
    while (next_record < rec.size() && rec[next_record].cycle <= k) {
      const RawRecord& r = rec[next_record++];
      if (r.cycle < k) continue;
      switch (r.kind) {
        case RawKind::motor_rx:
          if (logger_) logger_->raw(RawKind::motor_rx, k, r.data.data(), r.data.size());
          motor_.ingest(r.data.data(), r.data.size(), t);
          break;
        case RawKind::device_failed:
          if (logger_) logger_->raw(RawKind::device_failed, k, nullptr, 0);
          motor_.device_failed(t);
          motor_.update_state(t);
          break;
        case RawKind::readings:
          if (decode_readings(r.data.data(), r.data.size(), reading_)) fuse_reading(reading_, k);
          break;
        case RawKind::request: make_request(r.data, t, k, summary); break;
        case RawKind::operator_command: {
          OperatorCommand c;
          if (r.data.size() != sizeof(c)) break;
          std::memcpy(&c, r.data.data(), sizeof(c));
          c.client = -1;
          operator_command(c, t, k, summary);
          break;
        }
        case RawKind::stall: {
          double s = 0.0;
          if (r.data.size() == sizeof(s)) std::memcpy(&s, r.data.data(), sizeof(s));
          if (logger_) logger_->raw(RawKind::stall, k, &s, sizeof(s));
          for (double u = t + loop_.period_s(); u <= t + s + 1e-9; u += loop_.period_s()) {
            clock_.sleep_until(u);
            watchdog_check(u);
          }
          break;
        }
        case RawKind::sensor_event:
          if (logger_) logger_->raw(RawKind::sensor_event, k, r.data.data(), r.data.size());
          if (!*event) event = r.data.c_str();
          break;
        case RawKind::cycle:
        case RawKind::navigation_start: break;
      }
    }
    motor_.update_state(t);
  } else {
    const auto l0 = std::chrono::steady_clock::now();
    motor_.poll(t);
    link_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - l0).count();
    if (logger_ && motor_.rx_size() > 0) logger_->raw(RawKind::motor_rx, k, motor_.rx(), motor_.rx_size());
    if (logger_ && motor_.failed_in_poll()) logger_->raw(RawKind::device_failed, k, nullptr, 0);
    if (sensors_) {
      while (sensors_->next(t, reading_)) fuse_reading(reading_, k);
      // A driver's news (a stale sensor, a lost fix) is the cycle's log entry when it has none.
      if (!*event) {
        event = sensors_->take_event();
        if (*event && logger_) logger_->raw(RawKind::sensor_event, k, event, std::strlen(event));
      }
    }
  }
  DepthMeasurement depth;
  if (motor_.take_depth(depth)) {
    depth.time_s = t;
    depth_reading_ = SensorReadings{};
    depth_reading_.has_depth = true;
    depth_reading_.depth = depth;
    if (nav_started_) loop_.fuse(depth_reading_);
  }
  // 2. the link
  if (motor_.became_lost()) {
    LinkLossEvent e;
    e.last_line_s = motor_.last_line_s();
    e.detected_s = t;
    if (losses_.size() < losses_.capacity()) losses_.push_back(e);
    link_was_lost_ = true;
    if (helm_) helm_->fail("motor link lost");
    event = "motor link lost";
  }
  if (motor_.became_up()) {
    std::lock_guard<std::mutex> lock(link_mutex_);
    motor_.enable_channels();
    if (link_was_lost_) {
      awaiting_operator_ = true;
      if (!losses_.empty() && std::isnan(losses_.back().up_again_s)) losses_.back().up_again_s = t;
      event = "motor link back: thrust held until the operator resumes";
    }
  }
  motor_.clear_changes();
  // 3. operator requests and the cycle
  if (!replay_) {
    while (next_request < request_order_.size() &&
           options.requests[request_order_[next_request]].time_s <= t + 1e-9) {
      make_request(options.requests[request_order_[next_request++]].state, t, k, summary);
    }
    OperatorCommand c;
    if (operator_)
      while (operator_->pop(c)) operator_command(c, t, k, summary);
  }
  const bool link_up = motor_.state() == LinkState::up;
  if (link_up && !awaiting_operator_ && nav_started_ && motor_.thrust_estimates(thrust_estimate_))
    loop_.report_thrust(thrust_estimate_, t);
  const CycleOutput& out = loop_.step(t);
  const AllocationResult& alloc = *out.allocation;
  const char* source = "loop";
  if (!nav_started_) source = "zero: waiting for navigation";
  else if (motor_.state() == LinkState::waiting) source = "zero: waiting for the board";
  else if (!link_up) source = "zero: motor link lost";
  else if (awaiting_operator_) source = "zero: awaiting the operator";
  {
    const auto l0 = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> lock(link_mutex_);
    if (source[0] == 'l') motor_.send(alloc.commands, alloc.servo_angles_rad);
    else motor_.send_zero_thrust();
    link_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - l0).count();
  }
  if (source[0] != 'l') ++summary.zero_thrust_cycles;
  if (operator_) publish_status(out, source, t);
  last_fresh_s_.store(t);
  if (watchdog_tripped_.exchange(false)) {
    if (trips_.size() < trips_.capacity()) trips_.push_back(watchdog_trip_s_.load());
    if (!*event) event = "host watchdog zeroed thrust (no fresh command)";
  }
  // 4. the log
  if (logger_) {
    CycleRecord& r = record_;
    r.time_s = t;
    r.mode = out.mode;
    r.helm_state = out.helm ? out.helm->state : -1;
    r.helm_progress = out.helm ? out.helm->progress : -1;
    for (std::size_t i = 0; i < 12; ++i) r.owner[i] = out.helm ? out.helm->owner[i] : -3;
    r.nav_status = static_cast<std::uint8_t>(out.nav_status);
    r.control_status = static_cast<std::uint8_t>(out.control->status);
    r.allocation_status = static_cast<std::uint8_t>(alloc.status);
    r.link_state = to_string(motor_.state());
    r.command_source = source;
    r.event = event;
    r.navigation = true;
    r.state = out.state;
    r.has_truth = sensors_ && !replay_ && sensors_->truth(r.truth);
    r.setpoint = out.setpoint;
    r.tau_desired = out.control->tau;
    r.tau_achieved = alloc.wrench_achieved;
    for (Eigen::Index j = 0; j < alloc.commands.size(); ++j) {
      const auto c = static_cast<std::size_t>(j);
      const bool zero = source[0] != 'l';
      r.force_N[c] = alloc.forces_N[j];
      r.command[c] = zero ? 0.0 : alloc.commands[j];
      r.servo_rad[c] = alloc.servo_angles_rad[j];
      r.signal[c] = motor_.thruster_signal(static_cast<int>(j), zero ? 0.0 : alloc.commands[j]);
    }
    if (const Ekf* ekf = loop_.ekf()) {
      const Matrix3 ppp = ekf->covariance().block<3, 3>(0, 0);
      for (int i = 0; i < 3; ++i) r.nav_std_m[static_cast<std::size_t>(i)] = std::sqrt(std::max(0.0, ppp(i, i)));
    }
    r.nav_accepted = loop_.navigation_counts().accepted;
    r.nav_rejected = loop_.navigation_counts().rejected;
    const mcu::LineCounts& lc = motor_.counts();
    r.link_rx_bytes = lc.bytes;
    r.link_tx_bytes = motor_.tx_bytes();
    r.link_lines = lc.lines;
    r.link_rejected = lc.rejected() + lc.noise_bytes;
    r.pressure_mbar = motor_.telemetry().pressure_mbar;
    r.voltage_V = motor_.telemetry().voltage_V;
    r.current_A = motor_.telemetry().current_A_total;
  }
}

ProgramSummary VehicleProgram::run(const ProgramOptions& options) {
  ProgramSummary summary;
  request_order_.resize(options.requests.size());
  for (std::size_t i = 0; i < request_order_.size(); ++i) request_order_[i] = i;
  std::stable_sort(request_order_.begin(), request_order_.end(), [&](std::size_t a, std::size_t b) {
    return options.requests[a].time_s < options.requests[b].time_s;
  });
  for (std::size_t i = 0; i < options.requests.size(); ++i)
    if (!std::isfinite(options.requests[i].time_s))
      throw InputError("requests[" + std::to_string(i) + "].time_s", format_number(options.requests[i].time_s), "must be finite");
  const double dt = loop_.period_s();
  // The filter's start: recorded (replay), known (a simulated plant), or from GPS and AHRS later.
  EkfInitialState init;
  bool have_init = false;
  if (replay_) {
    for (const RawRecord& r : *replay_)
      if (r.kind == RawKind::navigation_start && decode_navigation_start(r.data.data(), r.data.size(), init)) {
        have_init = true;
        break;
      }
  } else if (sensors_) {
    have_init = sensors_->navigation_start(init);
  }
  if (have_init) {
    loop_.initialise_navigation(init);
    nav_started_ = true;
    if (logger_) {
      const std::size_t n = encode_navigation_start(init, encoded_, sizeof(encoded_));
      logger_->raw(RawKind::navigation_start, 0, encoded_, n);
    }
  }
  {
    std::lock_guard<std::mutex> lock(link_mutex_);
    motor_.enable_channels();
  }
  const bool wall = !clock_.simulated();
  if (wall) start_watchdog_thread();
  const double cpu0 = cpu_time_s();
  std::size_t next_request = 0, next_record = 0, next_stall = 0;
  std::uint32_t k = 0;
  double t = 0.0;
  last_fresh_s_.store(clock_.now_s());
  for (;; ++k) {
    t = k * dt;
    if (t > options.duration_s + 1e-9) {
      summary.stop_reason = "duration";
      break;
    }
    if (replay_ && next_record >= replay_->size()) {
      summary.stop_reason = "replay ended";
      break;
    }
    if (stop_.load()) {
      summary.stop_reason = "signal";
      break;
    }
    clock_.sleep_until(t);
    if (!wall) watchdog_check(t);
    const double start = wall ? clock_.now_s() : t;
    if (wall) {
      // Whole periods already gone: skip to the current one.
      const double behind = start - t;
      if (behind >= dt) {
        const auto skip = static_cast<std::uint32_t>(std::floor(behind / dt));
        summary.skipped_cycles += skip;
        k += skip;
        t = k * dt;
      }
      late_->add((start - t) * 1e6);
      if (std::isfinite(previous_start_s_)) period_->add(std::abs(start - previous_start_s_ - dt) * 1e6);
      previous_start_s_ = start;
    }
    const auto c0 = std::chrono::steady_clock::now();
    // An injected stall: the loop stops computing (the watchdog must act).
    while (next_stall < options.stalls.size() && options.stalls[next_stall].from_s <= t + 1e-9 && !replay_) {
      const double s = options.stalls[next_stall++].seconds;
      if (logger_) logger_->raw(RawKind::stall, k, &s, sizeof(s));
      if (wall) {
        clock_.sleep_until(t + s);
      } else {
        for (double u = t + dt; u <= t + s + 1e-9; u += dt) {
          clock_.sleep_until(u);
          watchdog_check(u);
        }
      }
    }
    cycle(k, t, options, next_request, next_record, summary);
    const double compute_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - c0).count();
    compute_->add(compute_us);
    record_.late_us = wall ? (start - t) * 1e6 : 0.0;
    record_.compute_us = compute_us;
    if (logger_) logger_->push(record_);
    if (wall && clock_.now_s() > t + dt) ++summary.overruns;
    ++summary.cycles;
    if (options.stop_at_mission_end && loop_.mission_complete(t)) {
      summary.stop_reason = "mission complete";
      break;
    }
  }
  // Thrust off first, then the books.
  {
    std::lock_guard<std::mutex> lock(link_mutex_);
    motor_.send_zero_thrust();
  }
  watchdog_run_.store(false);
  if (watchdog_thread_.joinable()) watchdog_thread_.join();
  summary.cpu_s = cpu_time_s() - cpu0;
  summary.link_s = link_s_;
  summary.time_s = t;
  summary.late = late_->figures();
  summary.period_jitter = period_->figures();
  summary.compute = compute_->figures();
  summary.final_state = helm_ ? helm_->state_name() : "";
  summary.link = motor_.counts();
  summary.tx_bytes = motor_.tx_bytes();
  summary.tx_failures = motor_.tx_failures();
  summary.reopens = motor_.reopens();
  summary.link_losses = losses_;
  summary.watchdog_trips = trips_;
  summary.answers = answers_;
  summary.thruster_failures = loop_.thruster_failures();
  summary.health_trip = loop_.health_trip() ? loop_.health_trip() : "";
  summary.operator_commands = operator_commands_;
  if (logger_) {
    logger_->close();
    summary.log_rows = logger_->rows_written();
    summary.log_dropped = logger_->dropped();
    summary.raw_dropped = logger_->raw_dropped();
  }
  return summary;
}

}  // namespace mvp
