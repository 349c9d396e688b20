#pragma once
// The operator's local control channel: JSON lines over a Unix socket (or a TCP port bound to
// 127.0.0.1), served by its own thread, so the control cycle never waits on a client. A message
// is one JSON object on one line; every reply is one line (docs/vehicle_program.md has the table):
//
//   {"cmd": "state"}                                     the vehicle's state (no token needed)
//   {"cmd": "helm", "state": "survey", "token": ...}     ask the helm for a state
//   {"cmd": "start" | "stop", "token": ...}              the helm states links.yaml names for them
//   {"cmd": "abort", "token": ...}                       the helm's fail state (or zero thrust)
//   {"cmd": "teleop", "mode": "flight5", "setpoint": {"u": 0.4, "yaw": 1.2},
//    "duration_s": 1.0, "token": ...}                    override the helm's setpoints for a while
//   {"cmd": "teleop_stop", "token": ...}                 give the setpoints back to the helm
//   {"cmd": "power", "port": "camera", "on": true, "token": ...}   switch a payload port
//
// An optional integer "id" is echoed in the reply. Every command but `state` may move the vehicle
// or its payload and needs the operator token (read from a file of mode 0600 at start; compared in
// constant time). The channel checks a message completely (token, names, DOFs of the mode, the
// teleop's duration) before it hands a fixed-size OperatorCommand to the loop through a lock-free
// queue; the loop answers through another, and publishes its state each cycle without waiting
// (a try-lock). A client is dropped when a line is longer than max_message_bytes, when it sends
// faster than its rate limit allows, or after max_errors malformed or refused messages; further
// clients beyond max_clients are told so and closed.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <type_traits>
#include <vector>

#include "mvp/config/links.hpp"
#include "mvp/core/dof.hpp"

namespace mvp {

constexpr std::size_t kOperatorNameBytes = 48;    ///< a helm state's or a power port's name, with its NUL
constexpr std::size_t kOperatorReasonBytes = 160; ///< an answer's reason, with its NUL

/// A checked command on its way to the loop (fixed size: the queue never allocates).
struct OperatorCommand {
  enum class Kind : std::uint8_t { helm = 1, abort = 2, teleop = 3, power = 4 };
  Kind kind = Kind::helm;
  bool on = false;            ///< power: the port's new state
  std::int8_t mode = -1;      ///< teleop: index into vehicle.control_modes
  std::uint16_t dofs = 0;     ///< teleop: DofSet bits of the setpoints given
  std::int32_t client = -1;   ///< who asked (the answer goes back there); −1: nobody (a replay)
  std::int64_t id = 0;        ///< the client's request id, echoed
  double duration_s = 0.0;    ///< teleop: how long it holds (0: give the setpoints back)
  double setpoint[12] = {};   ///< teleop, DOF order
  char name[kOperatorNameBytes] = {};  ///< helm: the state; power: the port
};
static_assert(std::is_trivially_copyable<OperatorCommand>::value, "recorded raw and queued by copy");

/// The loop's answer to a command.
struct OperatorReply {
  std::int32_t client = -1;
  std::int64_t id = 0;
  bool accepted = false;
  char reason[kOperatorReasonBytes] = {};
};

/// What the loop publishes each cycle (the `state` query's answer).
struct OperatorStatus {
  double time_s = 0.0;
  long cycles = 0;
  int helm_state = -1;       ///< index into the helm's states (−1: no helm)
  int mode = -1;             ///< index into vehicle.control_modes
  double state[12] = {};     ///< the estimate the loop acted on, DOF order
  const char* link = "";     ///< the motor link's state (a string literal)
  const char* command_source = "";  ///< `loop` or `zero: …` (a string literal)
  bool navigation = false;
  bool awaiting_operator = false;
  bool teleop = false;
  std::uint32_t power = 0;   ///< bit i: power port i on
};

/// A fixed-capacity single-producer, single-consumer queue: push and pop are noexcept, lock-free
/// and allocate nothing; push fails when it is full.
template <typename T, std::size_t N>
class SpscQueue {
  static_assert((N & (N - 1)) == 0, "N must be a power of two");

 public:
  bool push(const T& v) noexcept {
    const std::size_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_.load(std::memory_order_acquire) >= N) return false;
    slots_[h & (N - 1)] = v;
    head_.store(h + 1, std::memory_order_release);
    return true;
  }
  bool pop(T& out) noexcept {
    const std::size_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_.load(std::memory_order_acquire)) return false;
    out = slots_[t & (N - 1)];
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }

 private:
  T slots_[N];
  std::atomic<std::size_t> head_{0}, tail_{0};
};

/// What a message is checked against: the helm's states, the control modes and their DOFs, the
/// power ports, and the channel's settings.
struct OperatorVocabulary {
  std::vector<std::string> helm_states;
  std::vector<std::string> mode_names;
  std::vector<DofSet> mode_dofs;
  std::vector<std::string> power_ports;
  std::string start_state, stop_state;
  double teleop_max_s = 2.0;
  int max_message_bytes = 1024;
};

enum class MessageKind { query, command, refused, malformed };

/// One line, checked.
struct ParsedMessage {
  MessageKind kind = MessageKind::malformed;
  std::int64_t id = 0;
  OperatorCommand command;  ///< kind command
  std::string error;        ///< refused or malformed: why, as `field = value: expected`
};

/// Parses and checks one line (no line end) against the vocabulary and the token. Never throws;
/// any byte sequence gives a ParsedMessage (the fuzz target's entry).
ParsedMessage parse_operator_message(std::string_view line, const OperatorVocabulary& vocab,
                                     std::string_view token) noexcept;

/// Equality of two tokens in a time that depends only on the expected token's length (not on
/// where they differ, nor on the candidate's length).
bool tokens_equal(std::string_view candidate, std::string_view expected) noexcept;

/// Reads the operator token: a regular file, not readable or writable by group or others (mode
/// 0600 or 0400), holding 16 … 4096 bytes of printable text (surrounding whitespace trimmed).
/// Throws IoError naming the file, its mode, and what is expected.
std::string read_token_file(const std::string& path);

/// The channel's counters since it started.
struct OperatorChannelCounts {
  long clients = 0;          ///< connections accepted
  long turned_away = 0;      ///< connections beyond max_clients
  long messages = 0;         ///< lines received
  long queries = 0;
  long commands = 0;         ///< handed to the loop
  long answered = 0;         ///< the loop's answers sent back
  long refused = 0;          ///< bad token, unknown name, out of range
  long malformed = 0;        ///< not JSON, not an object, unknown command
  long oversize = 0;         ///< lines longer than max_message_bytes (client dropped)
  long rate_limited = 0;     ///< messages beyond the rate limit (client dropped)
  long dropped = 0;          ///< clients the channel closed (all reasons)
  long queue_full = 0;       ///< commands refused because the loop had not taken the last ones
};

class OperatorChannel {
 public:
  /// Reads the token file (read_token_file), binds the socket (IoError naming it when it cannot:
  /// an existing file that is not a socket, a port in use), and starts serving.
  OperatorChannel(const OperatorChannelConfig& config, OperatorVocabulary vocab);
  ~OperatorChannel();
  OperatorChannel(const OperatorChannel&) = delete;
  OperatorChannel& operator=(const OperatorChannel&) = delete;

  // ---- the loop's side: noexcept, no allocation, never waits ----
  /// The next command, if any.
  bool pop(OperatorCommand& out) noexcept;
  /// Answers a command (nothing for client −1). A full answer queue drops the answer (counted).
  void answer(const OperatorCommand& command, bool accepted, const char* reason) noexcept;
  /// Publishes the loop's state for queries (skipped when the server is reading it just then).
  void publish(const OperatorStatus& status) noexcept;

  // ---- anyone ----
  OperatorChannelCounts counts() const;
  /// Commands handed to the loop so far.
  long commands() const noexcept { return commands_.load(); }
  /// The Unix socket's path, or `127.0.0.1:PORT`.
  const std::string& address() const noexcept { return address_; }

 private:
  struct Client;
  void serve() noexcept;
  void handle_line(Client& c, std::string_view line);
  void send_line(Client& c, const std::string& text);
  std::string status_json(std::int64_t id);
  void drop(Client& c, const std::string& why);

  OperatorChannelConfig config_;
  OperatorVocabulary vocab_;
  std::string token_;
  std::string address_;
  int listen_fd_ = -1;
  SpscQueue<OperatorCommand, 64> commands_queue_;
  SpscQueue<OperatorReply, 64> replies_;
  std::mutex status_mutex_;
  OperatorStatus status_;
  mutable std::mutex counts_mutex_;
  OperatorChannelCounts counts_;
  std::atomic<long> commands_{0};
  std::atomic<long> lost_answers_{0};
  std::atomic<bool> run_{true};
  std::vector<Client> clients_;
  std::int32_t next_client_ = 0;
  std::thread thread_;
};

}  // namespace mvp
