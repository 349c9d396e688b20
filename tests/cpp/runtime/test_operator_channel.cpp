// The operator channel: its token file, its message checks, and the vehicle program obeying it in
// front of the simulated board on the lockstep clock (a client sends at a chosen simulated time:
// the clock's hook waits until the channel's thread has handed the command over, so the command
// is taken at that very cycle); hostile clients are dropped and the run is the same cycle for
// cycle. The power manager: the GPIO backend's errors and the simulated backend.
#include <gtest/gtest.h>

#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <sstream>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "mvp/config/links.hpp"
#include "mvp/config/mission_yaml.hpp"
#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/core/error.hpp"
#include "mvp/runtime/byte_link.hpp"
#include "mvp/runtime/clock.hpp"
#include "mvp/runtime/operator_channel.hpp"
#include "mvp/runtime/power.hpp"
#include "mvp/runtime/simulated_board.hpp"
#include "mvp/runtime/vehicle_program.hpp"

namespace mvp {
namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(MVP_SOURCE_DIR) + "/examples/articulated_auv";
const std::string kToken = "0123456789abcdef0123456789abcdef";

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mvp_operator_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string write_token(const fs::path& dir, mode_t mode, const std::string& text = kToken) {
  const std::string path = (dir / "token").string();
  std::ofstream(path) << text << "\n";
  ::chmod(path.c_str(), mode);
  return path;
}

std::string error_text(const std::function<void()>& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  return "(no IoError)";
}

TEST(OperatorToken, AFileOthersOrTheGroupMayReadIsRefusedNamingItsMode) {
  const fs::path d = temp_dir("token");
  for (mode_t mode : {0644, 0640, 0604, 0660}) {
    const std::string path = write_token(d, mode);
    const std::string what = error_text([&] { read_token_file(path); });
    char m[8];
    std::snprintf(m, sizeof(m), "%04o", static_cast<unsigned>(mode));
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(std::string("mode ") + m), std::string::npos) << what;
    EXPECT_NE(what.find("0600"), std::string::npos) << what;
  }
  EXPECT_EQ(read_token_file(write_token(d, 0600)), kToken);
  EXPECT_EQ(read_token_file(write_token(d, 0400)), kToken);
  EXPECT_NE(error_text([&] { read_token_file(write_token(d, 0600, "short")); }).find("16 … 4096 bytes"), std::string::npos);
  EXPECT_NE(error_text([&] { read_token_file((d / "missing").string()); }).find("No such file"), std::string::npos);
  // The channel refuses to start on such a file.
  OperatorChannelConfig c;
  c.socket = (d / "op.sock").string();
  c.token_file = write_token(d, 0644);
  EXPECT_THROW(OperatorChannel(c, OperatorVocabulary{}), IoError);
  EXPECT_FALSE(fs::exists(c.socket));
  fs::remove_all(d);
}

TEST(OperatorToken, ComparisonIsExactWhateverTheLengths) {
  EXPECT_TRUE(tokens_equal(kToken, kToken));
  EXPECT_FALSE(tokens_equal(kToken.substr(0, 31), kToken));
  EXPECT_FALSE(tokens_equal(kToken + "0", kToken));
  EXPECT_FALSE(tokens_equal("", kToken));
  EXPECT_FALSE(tokens_equal("", ""));
  std::string last = kToken;
  last.back() = 'x';
  EXPECT_FALSE(tokens_equal(last, kToken));
  // A candidate that repeats the token's prefix cyclically is not equal.
  EXPECT_FALSE(tokens_equal(kToken.substr(0, 16), kToken.substr(0, 16) + kToken.substr(0, 16)));
}

OperatorVocabulary vocabulary() {
  OperatorVocabulary v;
  v.helm_states = {"gps_fix", "survey", "surface", "finished"};
  v.mode_names = {"flight5", "hold"};
  v.mode_dofs = {DofSet{Dof::u, Dof::z, Dof::roll, Dof::pitch, Dof::yaw},
                 DofSet{Dof::x, Dof::y, Dof::z, Dof::roll, Dof::pitch, Dof::yaw}};
  v.power_ports = {"camera"};
  v.start_state = "survey";
  v.teleop_max_s = 2.0;
  v.max_message_bytes = 256;
  return v;
}

TEST(OperatorProtocol, EveryCommandButStateNeedsTheTokenAndIsCheckedCompletely) {
  const OperatorVocabulary v = vocabulary();
  const std::string t = ",\"token\":\"" + kToken + "\"";
  auto parse = [&](const std::string& line) { return parse_operator_message(line, v, kToken); };
  EXPECT_EQ(parse("{\"cmd\":\"state\",\"id\":7}").kind, MessageKind::query);
  EXPECT_EQ(parse("{\"cmd\":\"state\",\"id\":7}").id, 7);
  // Moves without the token, or with a wrong one: refused, and the reason says why.
  for (const char* cmd : {"helm\",\"state\":\"survey", "abort", "start", "teleop_stop", "power\",\"port\":\"camera"}) {
    const ParsedMessage m = parse(std::string("{\"cmd\":\"") + cmd + "\"}");
    EXPECT_EQ(m.kind, MessageKind::refused) << cmd;
    EXPECT_NE(m.error.find("token"), std::string::npos) << m.error;
    EXPECT_EQ(parse(std::string("{\"cmd\":\"") + cmd + "\",\"token\":\"" + kToken.substr(1) + "x\"}").kind, MessageKind::refused);
  }
  ParsedMessage m = parse("{\"cmd\":\"helm\",\"state\":\"survey\",\"id\":3" + t + "}");
  ASSERT_EQ(m.kind, MessageKind::command) << m.error;
  EXPECT_EQ(m.command.kind, OperatorCommand::Kind::helm);
  EXPECT_STREQ(m.command.name, "survey");
  EXPECT_EQ(m.command.id, 3);
  m = parse("{\"cmd\":\"start\"" + t + "}");
  ASSERT_EQ(m.kind, MessageKind::command);
  EXPECT_STREQ(m.command.name, "survey");
  m = parse("{\"cmd\":\"stop\"" + t + "}");  // no stop_state configured
  EXPECT_EQ(m.kind, MessageKind::refused);
  EXPECT_NE(m.error.find("operator.stop_state"), std::string::npos) << m.error;
  m = parse("{\"cmd\":\"helm\",\"state\":\"nowhere\"" + t + "}");
  EXPECT_EQ(m.kind, MessageKind::refused);
  EXPECT_NE(m.error.find("gps_fix, survey, surface, finished"), std::string::npos) << m.error;
  // Teleop: the mode's DOFs only, finite values, 0 < duration <= teleop_max_s.
  m = parse("{\"cmd\":\"teleop\",\"mode\":\"flight5\",\"setpoint\":{\"u\":0.4,\"yaw\":1.5},\"duration_s\":1.5" + t + "}");
  ASSERT_EQ(m.kind, MessageKind::command) << m.error;
  EXPECT_EQ(m.command.mode, 0);
  EXPECT_EQ(m.command.dofs, (DofSet{Dof::u, Dof::yaw}.bits()));
  EXPECT_DOUBLE_EQ(m.command.setpoint[index(Dof::u)], 0.4);
  EXPECT_DOUBLE_EQ(m.command.setpoint[index(Dof::yaw)], 1.5);
  EXPECT_DOUBLE_EQ(m.command.duration_s, 1.5);
  EXPECT_DOUBLE_EQ(parse("{\"cmd\":\"teleop\",\"mode\":\"flight5\",\"setpoint\":{\"u\":0.4}" + t + "}").command.duration_s, 2.0);
  m = parse("{\"cmd\":\"teleop\",\"mode\":\"flight5\",\"setpoint\":{\"x\":1}" + t + "}");
  EXPECT_EQ(m.kind, MessageKind::refused);
  EXPECT_NE(m.error.find("setpoint.x"), std::string::npos) << m.error;
  EXPECT_EQ(parse("{\"cmd\":\"teleop\",\"mode\":\"flight5\",\"setpoint\":{\"u\":0.4},\"duration_s\":2.5" + t + "}").kind, MessageKind::refused);
  EXPECT_EQ(parse("{\"cmd\":\"teleop\",\"mode\":\"flight5\",\"setpoint\":{\"u\":\"fast\"}" + t + "}").kind, MessageKind::refused);
  EXPECT_NE(parse("{\"cmd\":\"teleop\",\"mode\":\"flight5\",\"setpoint\":{\"u\":1e999}" + t + "}").kind, MessageKind::command);
  EXPECT_EQ(parse("{\"cmd\":\"teleop\",\"mode\":\"warp\",\"setpoint\":{\"u\":1}" + t + "}").kind, MessageKind::refused);
  EXPECT_EQ(parse("{\"cmd\":\"teleop\",\"mode\":\"flight5\",\"setpoint\":{}" + t + "}").kind, MessageKind::refused);
  m = parse("{\"cmd\":\"power\",\"port\":\"camera\",\"on\":false" + t + "}");
  ASSERT_EQ(m.kind, MessageKind::command) << m.error;
  EXPECT_STREQ(m.command.name, "camera");
  EXPECT_FALSE(m.command.on);
  EXPECT_EQ(parse("{\"cmd\":\"power\",\"port\":\"sonar\",\"on\":true" + t + "}").kind, MessageKind::refused);
  // Malformed: not JSON, not an object, no or unknown cmd, too long, too deep, a bad id.
  for (const std::string& bad : {std::string("not json"), std::string("[1,2]"), std::string("{}"), std::string("{\"cmd\":\"fly\"}"),
                                 std::string("{\"cmd\":\"state\",\"pad\":\"") + std::string(300, 'a') + "\"}",
                                 std::string("{\"cmd\":\"state\",\"a\":[[[[[1]]]]]}"), std::string("{\"cmd\":\"state\",\"id\":1.5}"),
                                 std::string("{\"cmd\":\"state\"} {}"), std::string("\xff\xfe{"), std::string()}) {
    EXPECT_EQ(parse(bad).kind, MessageKind::malformed) << bad;
  }
}

// ---- the vehicle program obeying the channel ----

/// A client of the channel's Unix socket.
struct Client {
  int fd = -1;
  std::string pending;
  explicit Client(const std::string& path) {
    fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path.c_str(), sizeof(a.sun_path) - 1);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) ADD_FAILURE() << "connect " << path;
  }
  ~Client() { ::close(fd); }
  void send(const std::string& text) const { (void)::send(fd, text.data(), text.size(), MSG_NOSIGNAL); }
  /// The next line ("" when the channel closed the connection; waits at most 60 s).
  std::string line() {
    for (;;) {
      const auto nl = pending.find('\n');
      if (nl != std::string::npos) {
        std::string l = pending.substr(0, nl);
        pending.erase(0, nl + 1);
        return l;
      }
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 60000) <= 0) return "(timeout)";
      char buf[4096];
      const ssize_t n = ::recv(fd, buf, sizeof(buf), 0);
      if (n <= 0) return "";
      pending.append(buf, static_cast<std::size_t>(n));
    }
  }
};

/// Waits (up to 60 s, never in a passing run) for the channel's thread to have seen `n` more
/// messages than `before`.
void wait_for_messages(const OperatorChannel& ch, long before, long n) {
  for (int i = 0; i < 60000 && ch.counts().messages < before + n; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

struct OperatedHil {
  fs::path dir;
  Mission mission;
  Vehicle vehicle;
  LinksConfig links;
  std::unique_ptr<FdLink> host, device;
  std::unique_ptr<SimulatedBoard> board;
  LockstepClock clock;
  std::unique_ptr<SimulatedPowerSwitch> power;
  std::unique_ptr<VehicleProgram> program;
  std::unique_ptr<OperatorChannel> channel;
  /// Hooks by simulated time: called once, in the clock's advance to the first cycle at or after t.
  std::vector<std::pair<double, std::function<void()>>> at;
  std::size_t next_hook = 0;
  std::vector<std::pair<double, Vector12>> truth;  ///< the plant's true state at every cycle

  explicit OperatedHil(const std::string& name, bool with_health = true, const std::string& extra = "") {
    dir = temp_dir(name);
    std::ifstream in(kDir + "/survey.yaml");
    std::stringstream text;
    text << in.rdbuf();
    mission = load_mission_from_string(text.str() + (with_health ? "\nhealth:\n  fail_state: surface\n" : ""), "survey", kDir);
    vehicle = simulated_mission_vehicle(load_vehicle(kDir + "/vehicle.yaml"), mission);
    const std::string token = write_token(dir, 0600);
    links = load_links_from_string("motor_controller:\n  transport: simulated\nclock: lockstep\noperator:\n  socket: " +
                                       (dir / "op.sock").string() + "\n  token_file: " + token +
                                       "\n  start_state: survey\n  stop_state: surface\n"
                                       "power:\n  backend: simulated\n  ports:\n    - {name: camera, line: 17}\n"
                                       "    - {name: light, line: 18, active_low: true, initial_on: true}\n" + extra,
                                   vehicle, "links");
    std::tie(host, device) = socket_link_pair();
    board = std::make_unique<SimulatedBoard>(vehicle, simulated_loop_settings(mission.simulation), links.motor, *device);
    board->reset(mission.simulation.initial_state);
    clock.set_advance([this](double t) {
      board->advance_to(t);
      truth.emplace_back(t, board->simulator().dof_state());
      while (next_hook < at.size() && at[next_hook].first <= t + 1e-9) at[next_hook++].second();
    });
    power = std::make_unique<SimulatedPowerSwitch>(links.power.ports);
    program = std::make_unique<VehicleProgram>(mission, vehicle, links, host.get(), board.get(), clock);
    program->set_power(power.get());
    channel = std::make_unique<OperatorChannel>(links.operator_channel, program->operator_vocabulary());
    program->set_operator_channel(channel.get());
  }
  ~OperatedHil() {
    channel.reset();
    fs::remove_all(dir);
  }
  std::string socket() const { return (dir / "op.sock").string(); }
  /// At simulated time t, `client` sends `line` and the hook waits until the channel has read it.
  void send_at(double t, Client& client, const std::string& line) {
    at.emplace_back(t, [this, &client, line] {
      const long before = channel->counts().messages;
      client.send(line + "\n");
      wait_for_messages(*channel, before, 1);
    });
  }
  ProgramSummary run(double duration_s) {
    ProgramOptions o;
    o.duration_s = duration_s;
    return program->run(o);
  }
  /// When the helm entered `state` (NaN: never).
  double entered(const std::string& state) const {
    for (const auto& h : program->helm()->history())
      if (h.to == program->helm()->find_state(state)) return h.time_s;
    return kNaN;
  }
  /// The true state's `d` at the cycle nearest `t`.
  double at_time(double t, Dof d) const {
    std::size_t best = 0;
    for (std::size_t i = 0; i < truth.size(); ++i)
      if (std::abs(truth[i].first - t) < std::abs(truth[best].first - t)) best = i;
    EXPECT_NEAR(truth.at(best).first, t, 0.05) << "no cycle near " << t << " s";
    return truth.at(best).second[index(d)];
  }
};

std::string with_token(const std::string& body) { return "{" + body + ",\"token\":\"" + kToken + "\"}"; }

TEST(OperatorChannel, UnauthenticatedMovesAreRefusedAndAuthenticatedOnesObeyed) {
  OperatedHil hil("obey");
  Client bad(hil.socket()), c(hil.socket());
  // Without the token at 5 s: refused, the helm waits for its fixes as the mission says (30 s).
  hil.send_at(5.0, bad, "{\"cmd\":\"helm\",\"state\":\"survey\",\"id\":1}");
  hil.send_at(6.0, bad, "{\"cmd\":\"power\",\"port\":\"camera\",\"on\":true,\"id\":2}");
  hil.send_at(7.0, bad, "{\"cmd\":\"helm\",\"state\":\"survey\",\"id\":3,\"token\":\"" + std::string(32, '0') + "\"}");
  // With it at 10 s: the survey starts then.
  hil.send_at(10.0, c, with_token("\"cmd\":\"helm\",\"state\":\"survey\",\"id\":4"));
  hil.send_at(12.0, c, with_token("\"cmd\":\"power\",\"port\":\"camera\",\"on\":true,\"id\":5"));
  hil.send_at(20.0, c, "{\"cmd\":\"state\",\"id\":6}");
  const ProgramSummary s = hil.run(25.0);
  EXPECT_NE(bad.line().find("\"id\": 1, \"ok\": false, \"error\": \"token: missing or wrong"), std::string::npos);
  EXPECT_NE(bad.line().find("\"id\": 2, \"ok\": false"), std::string::npos);
  EXPECT_NE(bad.line().find("\"id\": 3, \"ok\": false"), std::string::npos);
  EXPECT_NE(bad.line().find("3 bad messages"), std::string::npos);  // and that client is dropped
  const std::string accepted = c.line();
  EXPECT_NE(accepted.find("\"id\": 4, \"ok\": true"), std::string::npos) << accepted;
  EXPECT_NE(c.line().find("\"id\": 5, \"ok\": true"), std::string::npos);
  const std::string state = c.line();
  EXPECT_NE(state.find("\"helm\": \"survey\""), std::string::npos) << state;
  EXPECT_NE(state.find("\"camera\": true, \"light\": true"), std::string::npos) << state;
  EXPECT_NEAR(hil.entered("survey"), 10.0, 1e-9);  // the mission alone: 30 s
  EXPECT_EQ(s.operator_commands, 2);
  EXPECT_EQ(hil.channel->counts().refused, 3);
  EXPECT_EQ(hil.channel->counts().queries, 1);
  EXPECT_TRUE(hil.power->is_on(0));
  EXPECT_TRUE(hil.power->line_level(0));
  EXPECT_FALSE(hil.power->line_level(1));  // light: on, active low
  // The survey then goes on: at 25 s the vehicle is on its way to the first waypoint (30, 0, 2).
  EXPECT_GT(hil.at_time(25.0, Dof::x), 2.0);
  EXPECT_GT(hil.at_time(25.0, Dof::u), 0.3);
}

TEST(OperatorChannel, TeleopMovesTheVehicleForItsDurationThenTheHelmHasItBack) {
  OperatedHil hil("teleop");
  Client c(hil.socket());
  // In gps_fix the helm holds u = 0; teleop asks u = 0.5 m/s, renewed every second for 10 s.
  for (int i = 0; i < 10; ++i)
    hil.send_at(5.0 + i, c, with_token("\"cmd\":\"teleop\",\"mode\":\"flight5\",\"setpoint\":{\"u\":0.5},\"duration_s\":1.5"));
  hil.run(28.0);
  for (int i = 0; i < 10; ++i) EXPECT_NE(c.line().find("\"ok\": true"), std::string::npos);
  EXPECT_NEAR(hil.at_time(4.9, Dof::u), 0.0, 0.05);
  EXPECT_GT(hil.at_time(14.0, Dof::u), 0.35);
  EXPECT_GT(hil.at_time(15.5, Dof::x) - hil.at_time(5.0, Dof::x), 3.0);
  // The last teleop expired at 15.5 s: the helm's u = 0 again.
  EXPECT_LT(std::abs(hil.at_time(28.0, Dof::u)), 0.1);
  EXPECT_TRUE(std::isnan(hil.entered("survey")));  // the mission's own timer is at 30 s
}

TEST(OperatorChannel, AbortSendsTheHelmToItsFailStateAndWithoutOneHoldsThrust) {
  {
    OperatedHil hil("abort");
    Client c(hil.socket());
    hil.send_at(60.0, c, with_token("\"cmd\":\"abort\""));
    const ProgramSummary s = hil.run(70.0);
    EXPECT_NE(c.line().find("fail state"), std::string::npos);
    EXPECT_NEAR(hil.entered("surface"), 60.0, 1e-9);
    EXPECT_EQ(s.operator_commands, 1);
  }
  {
    OperatedHil hil("abort_nofail", false);
    Client c(hil.socket());
    hil.send_at(60.0, c, with_token("\"cmd\":\"abort\""));
    hil.send_at(70.0, c, with_token("\"cmd\":\"start\""));  // gps_fix -> survey? no: in survey already
    const ProgramSummary s = hil.run(75.0);
    EXPECT_NE(c.line().find("thrust held at zero"), std::string::npos);
    // Zero thrust from 60 s; the start request (survey, the state it is in) is refused, so it stays.
    EXPECT_NE(c.line().find("\"ok\": false"), std::string::npos);
    EXPECT_NEAR(static_cast<double>(s.zero_thrust_cycles), 15.0 / 0.05 + 1, 2.0);
  }
}

TEST(OperatorChannel, HostileClientsAreDroppedAndTheRunIsTheSameCycleForCycle) {
  OperatedHil calm("calm");
  const ProgramSummary reference = calm.run(60.0);

  OperatedHil hil("hostile");
  Client big(hil.socket()), garbage(hil.socket()), flood(hil.socket()), polite(hil.socket());
  hil.at.emplace_back(10.0, [&] {
    const long before = hil.channel->counts().messages;
    big.send(std::string(5000, 'x'));  // no line end, beyond max_message_bytes
    garbage.send("{\"cmd\":\n[1,2,3\n\xff\xfe\xfd\n");
    std::string lines;
    for (int i = 0; i < 200; ++i) lines += "{\"cmd\":\"state\"}\n";
    flood.send(lines);
    wait_for_messages(*hil.channel, before, 3 + 21);
    for (int i = 0; i < 60000 && hil.channel->counts().dropped < 3; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  hil.send_at(20.0, polite, "{\"cmd\":\"state\",\"id\":9}");
  const ProgramSummary s = hil.run(60.0);
  EXPECT_NE(big.line().find("longer than 1024 bytes"), std::string::npos);
  EXPECT_EQ(big.line(), "");  // closed
  for (int i = 0; i < 3; ++i) EXPECT_NE(garbage.line().find("\"ok\": false"), std::string::npos);
  EXPECT_NE(garbage.line().find("3 bad messages"), std::string::npos);
  EXPECT_EQ(garbage.line(), "");
  std::string l;
  int answered = 0;
  while (!(l = flood.line()).empty() && l.find("rate limit") == std::string::npos) ++answered;
  EXPECT_NE(l.find("rate limit"), std::string::npos);
  EXPECT_GE(answered, 20);  // the burst (and what the rate refilled while they were read)
  EXPECT_LE(answered, 40);
  EXPECT_NE(polite.line().find("\"id\": 9, \"ok\": true"), std::string::npos);
  const OperatorChannelCounts n = hil.channel->counts();
  EXPECT_EQ(n.oversize, 1);
  EXPECT_EQ(n.malformed, 3);
  EXPECT_EQ(n.rate_limited, 1);
  EXPECT_EQ(n.dropped, 3);
  // A fifth client is beyond max_clients: told so and closed.
  {
    Client a(hil.socket()), b(hil.socket()), d(hil.socket());  // with polite, four
    Client extra(hil.socket());
    EXPECT_NE(extra.line().find("too many clients"), std::string::npos);
  }
  // The loop did not notice: the same cycles, the same helm, the same track.
  EXPECT_EQ(s.cycles, reference.cycles);
  EXPECT_EQ(s.final_state, reference.final_state);
  EXPECT_EQ(s.skipped_cycles, 0);
  ASSERT_EQ(hil.truth.size(), calm.truth.size());
  EXPECT_EQ((hil.truth.back().second - calm.truth.back().second).norm(), 0.0);
}

TEST(OperatorChannel, AReplayRepeatsTheOperatorsCommands) {
  const fs::path logs = temp_dir("replay_log");
  std::vector<RawRecord> records;
  double u_live = 0.0;
  {
    OperatedHil hil("replay");
    CycleLogger logger((logs / "run").string(), hil.vehicle, hil.program->helm_state_names(), hil.program->owner_names(), true, true, 64e6);
    hil.program->set_logger(&logger);
    Client c(hil.socket());
    hil.send_at(5.0, c, with_token("\"cmd\":\"teleop\",\"mode\":\"flight5\",\"setpoint\":{\"u\":0.5},\"duration_s\":2"));
    hil.send_at(6.0, c, with_token("\"cmd\":\"power\",\"port\":\"camera\",\"on\":true"));
    hil.send_at(8.0, c, with_token("\"cmd\":\"helm\",\"state\":\"survey\""));
    const ProgramSummary s = hil.run(12.0);
    EXPECT_EQ(s.operator_commands, 3);
    u_live = hil.program->loop().output().state[index(Dof::u)];
    records = read_raw_log((logs / "run" / "raw.bin").string());
  }
  int kinds = 0;
  for (const RawRecord& r : records) kinds += r.kind == RawKind::operator_command;
  EXPECT_EQ(kinds, 2);  // teleop and power; the helm request is a request record
  OperatedHil again("replay2");
  LockstepClock clock;
  VehicleProgram replay(again.mission, again.vehicle, again.links, nullptr, nullptr, clock);
  SimulatedPowerSwitch power(again.links.power.ports);
  replay.set_power(&power);
  replay.set_replay(&records);
  const ProgramSummary s = replay.run(ProgramOptions{});
  EXPECT_EQ(s.operator_commands, 2);  // the helm request replays as a request record
  EXPECT_EQ(s.answers.size(), 3u);
  EXPECT_TRUE(power.is_on(0));
  EXPECT_EQ(replay.helm()->state_name(), "survey");
  EXPECT_DOUBLE_EQ(replay.loop().output().state[index(Dof::u)], u_live);
  fs::remove_all(logs);
}

// ---- the power manager ----

std::vector<PowerPortConfig> ports() {
  PowerPortConfig camera{"camera", 3, false, false};
  PowerPortConfig light{"light", 4, true, true};
  return {camera, light};
}

TEST(Power, TheGpioBackendNamesAChipThatIsNotThere) {
  const std::string what = error_text([] { GpioPowerSwitch("/dev/gpiochip97", ports()); });
  EXPECT_NE(what.find("/dev/gpiochip97"), std::string::npos) << what;
  EXPECT_NE(what.find("No such file"), std::string::npos) << what;
  // A device that is not a GPIO chip: the line request's ioctl is refused.
  const std::string not_chip = error_text([] { GpioPowerSwitch("/dev/null", ports()); });
  EXPECT_NE(not_chip.find("/dev/null"), std::string::npos) << not_chip;
  EXPECT_NE(not_chip.find("GPIO character device"), std::string::npos) << not_chip;
  PowerConfig config;
  config.backend = "gpio";
  config.chip = "/dev/gpiochip97";
  config.ports = ports();
  EXPECT_THROW(open_power(config), IoError);
  config.backend = "none";
  EXPECT_EQ(open_power(config), nullptr);
}

TEST(Power, TheSimulatedBackendSwitchesByNameWithActiveLowLines) {
  SimulatedPowerSwitch p(ports());
  ASSERT_EQ(p.ports(), 2);
  EXPECT_EQ(p.find("light"), 1);
  EXPECT_EQ(p.find("sonar"), -1);
  EXPECT_FALSE(p.is_on(0));
  EXPECT_TRUE(p.is_on(1));
  EXPECT_FALSE(p.line_level(0));
  EXPECT_FALSE(p.line_level(1));  // on, active low
  EXPECT_EQ(p.bits(), 2u);
  EXPECT_TRUE(p.set(0, true));
  EXPECT_TRUE(p.line_level(0));
  EXPECT_TRUE(p.set(1, false));
  EXPECT_TRUE(p.line_level(1));
  EXPECT_EQ(p.bits(), 1u);
  EXPECT_EQ(p.switches(), 2);
  EXPECT_TRUE(p.set(0, true));  // no change: not a switch
  EXPECT_EQ(p.switches(), 2);
  p.fail_next(1);
  EXPECT_FALSE(p.set(0, false));  // a device error: state kept
  EXPECT_TRUE(p.is_on(0));
  EXPECT_EQ(p.failures(), 1);
  EXPECT_FALSE(p.set(2, true));
  EXPECT_FALSE(p.set(-1, true));
  EXPECT_FALSE(p.is_on(7));
}

TEST(Power, LinksNamePortsStrictly) {
  const Vehicle v = load_vehicle(kDir + "/vehicle.yaml");
  const std::string base = "motor_controller:\n  transport: simulated\n";
  const LinksConfig ok = load_links_from_string(base + "power:\n  backend: gpio\n  chip: /dev/gpiochip1\n  ports:\n"
                                                       "    - {name: camera, line: 5, active_low: true}\n", v, "l");
  ASSERT_EQ(ok.power.ports.size(), 1u);
  EXPECT_EQ(ok.power.chip, "/dev/gpiochip1");
  EXPECT_EQ(ok.power.ports[0].line, 5);
  EXPECT_TRUE(ok.power.ports[0].active_low);
  auto message = [&](const std::string& yaml) {
    try {
      load_links_from_string(base + yaml, v, "l");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message("power:\n  backend: relay\n").find("power.backend = relay: expected gpio, simulated or none"), std::string::npos);
  EXPECT_NE(message("power:\n  backend: gpio\n  ports: [{name: a, line: 1}, {name: a, line: 2}]\n").find("port name already used"),
            std::string::npos);
  EXPECT_NE(message("power:\n  backend: gpio\n  ports: [{name: a, line: 1}, {name: b, line: 1}]\n").find("line already used"),
            std::string::npos);
  EXPECT_NE(message("operator:\n  socket: /tmp/x.sock\n").find("operator.token_file"), std::string::npos);
  EXPECT_NE(message("operator:\n  socket: /tmp/x.sock\n  tcp_port: 7000\n  token_file: t\n").find("not both"), std::string::npos);
  EXPECT_NE(message("operator:\n  tcp_port: 7000\n  token_file: t\n  password: hunter2\n").find("operator.password"), std::string::npos);
  const LinksConfig d = load_links_from_string(base, v, "l");
  EXPECT_FALSE(d.operator_channel.enabled());
  EXPECT_EQ(d.power.backend, "none");
}

}  // namespace
}  // namespace mvp
