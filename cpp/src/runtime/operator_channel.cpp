#include "mvp/runtime/operator_channel.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "json_text.hpp"
#include "mvp/core/error.hpp"
#include "mvp/runtime/clock.hpp"

namespace mvp {

namespace {

void copy_name(char* out, std::size_t cap, std::string_view text) noexcept {
  const std::size_t n = std::min(cap - 1, text.size());
  std::memcpy(out, text.data(), n);
  out[n] = '\0';
}

/// A JSON string literal of `text` (control bytes and non-ASCII escaped: a reply is plain ASCII).
std::string json_quoted(std::string_view text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

std::string list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

int find(const std::vector<std::string>& names, std::string_view name) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

/// Short, printable form of a received value for a message.
std::string shown(std::string_view v) {
  std::string out = json_quoted(v.substr(0, 40));
  if (v.size() > 40) out += "...";
  return out;
}

ParsedMessage refuse(std::int64_t id, MessageKind kind, std::string why) {
  ParsedMessage m;
  m.kind = kind;
  m.id = id;
  m.error = std::move(why);
  return m;
}

}  // namespace

bool tokens_equal(std::string_view candidate, std::string_view expected) noexcept {
  // Every byte of the expected token is compared whatever the candidate holds; the lengths'
  // difference folds into the same accumulator. No early exit, no branch on the bytes.
  unsigned diff = static_cast<unsigned>(candidate.size() != expected.size());
  const std::size_t nc = candidate.size();
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const unsigned char c = nc > 0 ? static_cast<unsigned char>(candidate[i % nc]) : 0u;
    diff |= static_cast<unsigned>(c ^ static_cast<unsigned char>(expected[i]));
  }
  return expected.size() > 0 && diff == 0;
}

std::string read_token_file(const std::string& path) {
  const std::string expected = "a regular file of mode 0600 (or 0400): the token readable by its owner only (chmod 600 " + path + ")";
  struct stat st {};
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) throw IoError(path, std::strerror(errno), expected);
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    throw IoError(path, std::strerror(e), expected);
  }
  char mode[16];
  std::snprintf(mode, sizeof(mode), "mode %04o", static_cast<unsigned>(st.st_mode & 07777));
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw IoError(path, "not a regular file", expected);
  }
  if ((st.st_mode & 077) != 0) {
    ::close(fd);
    throw IoError(path, std::string(mode) + ((st.st_mode & 044) ? " (group or others may read it)" : " (group or others have access)"),
                  expected);
  }
  std::string text(4097, '\0');
  std::size_t n = 0;
  for (;;) {
    const ssize_t r = ::read(fd, &text[n], text.size() - n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    n += static_cast<std::size_t>(r);
    if (n == text.size()) break;
  }
  ::close(fd);
  text.resize(n);
  const auto first = text.find_first_not_of(" \t\r\n");
  const auto last = text.find_last_not_of(" \t\r\n");
  const std::string token = first == std::string::npos ? "" : text.substr(first, last - first + 1);
  if (token.size() < 16 || token.size() > 4096)
    throw IoError(path, std::to_string(token.size()) + " bytes of token", "16 … 4096 bytes (e.g. `openssl rand -hex 32 > " + path + "`)");
  for (const char ch : token)
    if (static_cast<unsigned char>(ch) < 0x21 || static_cast<unsigned char>(ch) > 0x7e)
      throw IoError(path, "a token with whitespace or non-ASCII bytes", "printable ASCII without spaces");
  return token;
}

ParsedMessage parse_operator_message(std::string_view line, const OperatorVocabulary& vocab,
                                     std::string_view token) noexcept {
  try {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    json_text::Limits limits;
    limits.max_bytes = static_cast<std::size_t>(std::max(1, vocab.max_message_bytes));
    limits.max_depth = 4;
    nlohmann::json msg;
    const json_text::Outcome parsed = json_text::parse(line, limits, msg);
    if (parsed != json_text::Outcome::ok)
      return refuse(0, MessageKind::malformed, std::string("message = ") + shown(line) + ": " + json_text::to_string(parsed) +
                                                   ", expected one JSON object on one line");
    if (!msg.is_object()) return refuse(0, MessageKind::malformed, "message: expected a JSON object");
    long long id = 0;
    if (msg.contains("id") && !json_text::get(msg, "id", -(1ll << 53), 1ll << 53, id))
      return refuse(0, MessageKind::malformed, "id = " + shown(msg["id"].dump()) + ": expected an integer");
    std::string_view cmd;
    if (!json_text::get(msg, "cmd", cmd))
      return refuse(id, MessageKind::malformed, "cmd: expected a string (state, helm, start, stop, abort, teleop, teleop_stop, power)");
    ParsedMessage m;
    m.id = id;
    m.command.id = id;
    if (cmd == "state") {
      m.kind = MessageKind::query;
      return m;
    }
    const bool known = cmd == "helm" || cmd == "start" || cmd == "stop" || cmd == "abort" || cmd == "teleop" ||
                       cmd == "teleop_stop" || cmd == "power";
    if (!known)
      return refuse(id, MessageKind::malformed,
                    "cmd = " + shown(cmd) + ": expected state, helm, start, stop, abort, teleop, teleop_stop or power");
    std::string_view given;
    if (!json_text::get(msg, "token", given) || !tokens_equal(given, token))
      return refuse(id, MessageKind::refused, "token: missing or wrong (every command but state needs the operator token)");
    m.kind = MessageKind::command;
    OperatorCommand& c = m.command;
    if (cmd == "helm" || cmd == "start" || cmd == "stop") {
      std::string_view state;
      if (cmd == "helm") {
        if (!json_text::get(msg, "state", state)) return refuse(id, MessageKind::refused, "state: expected a helm state's name");
      } else {
        state = cmd == "start" ? vocab.start_state : vocab.stop_state;
        if (state.empty())
          return refuse(id, MessageKind::refused, std::string("operator.") + std::string(cmd) + "_state: not set in links.yaml");
      }
      if (find(vocab.helm_states, state) < 0)
        return refuse(id, MessageKind::refused, "state = " + shown(state) + ": expected a helm state (" + list(vocab.helm_states) + ")");
      c.kind = OperatorCommand::Kind::helm;
      copy_name(c.name, sizeof(c.name), state);
    } else if (cmd == "abort") {
      c.kind = OperatorCommand::Kind::abort;
    } else if (cmd == "teleop_stop") {
      c.kind = OperatorCommand::Kind::teleop;
      c.duration_s = 0.0;
    } else if (cmd == "teleop") {
      c.kind = OperatorCommand::Kind::teleop;
      std::string_view mode;
      if (!json_text::get(msg, "mode", mode)) return refuse(id, MessageKind::refused, "mode: expected a control mode (" + list(vocab.mode_names) + ")");
      const int mi = find(vocab.mode_names, mode);
      if (mi < 0 || mi > 127)
        return refuse(id, MessageKind::refused, "mode = " + shown(mode) + ": expected a control mode (" + list(vocab.mode_names) + ")");
      const DofSet mode_dofs = vocab.mode_dofs[static_cast<std::size_t>(mi)];
      c.mode = static_cast<std::int8_t>(mi);
      const auto sp = msg.find("setpoint");
      if (sp == msg.end() || !sp->is_object() || sp->empty())
        return refuse(id, MessageKind::refused, "setpoint: expected an object of DOF: value, e.g. {\"u\": 0.3}, of the mode's DOFs " + mode_dofs.to_string());
      DofSet dofs;
      for (auto it = sp->begin(); it != sp->end(); ++it) {
        const std::optional<Dof> d = parse_dof(it.key());
        if (!d || !mode_dofs.contains(*d))
          return refuse(id, MessageKind::refused, "setpoint." + it.key().substr(0, 40) + ": expected a DOF of mode " + std::string(mode) + " " + mode_dofs.to_string());
        const double v = it->is_number() ? it->get<double>() : kNaN;
        if (!std::isfinite(v)) return refuse(id, MessageKind::refused, "setpoint." + it.key() + ": expected a finite number");
        dofs.insert(*d);
        c.setpoint[index(*d)] = v;
      }
      c.dofs = dofs.bits();
      double duration = vocab.teleop_max_s;
      if (msg.contains("duration_s") && !json_text::get(msg, "duration_s", duration)) duration = kNaN;
      if (!(duration > 0.0 && duration <= vocab.teleop_max_s))
        return refuse(id, MessageKind::refused, "duration_s = " + number(duration) + ": expected 0 < duration_s <= " + number(vocab.teleop_max_s) + " s (operator.teleop_max_s)");
      c.duration_s = duration;
    } else {  // power
      c.kind = OperatorCommand::Kind::power;
      std::string_view port;
      if (!json_text::get(msg, "port", port) || find(vocab.power_ports, port) < 0)
        return refuse(id, MessageKind::refused, "port = " + shown(port) + ": expected a power port (" + list(vocab.power_ports) + ")");
      if (!json_text::get(msg, "on", c.on)) return refuse(id, MessageKind::refused, "on: expected true or false");
      copy_name(c.name, sizeof(c.name), port);
    }
    return m;
  } catch (...) {
    ParsedMessage m;
    m.kind = MessageKind::malformed;
    m.error = "message: could not be read";
    return m;
  }
}

// ---- the server ----

struct OperatorChannel::Client {
  int fd = -1;
  std::int32_t id = 0;
  std::string in;
  double tokens = 0.0;
  std::chrono::steady_clock::time_point refilled;
  int errors = 0;
  bool closing = false;
};

OperatorChannel::OperatorChannel(const OperatorChannelConfig& config, OperatorVocabulary vocab)
    : config_(config), vocab_(std::move(vocab)) {
  vocab_.max_message_bytes = config.max_message_bytes;
  vocab_.teleop_max_s = config.teleop_max_s;
  vocab_.start_state = config.start_state;
  vocab_.stop_state = config.stop_state;
  if (config.token_file.empty())
    throw ConfigError("operator.token_file", "(missing)", "the file holding the operator token (mode 0600)");
  token_ = read_token_file(config.token_file);
  for (const std::string* s : {&config.start_state, &config.stop_state})
    if (!s->empty() && find(vocab_.helm_states, *s) < 0)
      throw ConfigError(s == &config.start_state ? "operator.start_state" : "operator.stop_state", *s,
                        "expected a state of the mission's helm (" + list(vocab_.helm_states) + ")");
  if (!config.socket.empty()) {
    address_ = config.socket;
    sockaddr_un addr{};
    if (config.socket.size() >= sizeof(addr.sun_path))
      throw IoError(config.socket, "path too long", "a Unix socket path under " + std::to_string(sizeof(addr.sun_path)) + " bytes");
    struct stat st {};
    if (::lstat(config.socket.c_str(), &st) == 0) {
      if (!S_ISSOCK(st.st_mode)) throw IoError(config.socket, "exists and is not a socket", "a path for the operator socket");
      ::unlink(config.socket.c_str());  // a previous run's socket
    }
    listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    addr.sun_family = AF_UNIX;
    std::memcpy(addr.sun_path, config.socket.data(), config.socket.size());
    if (listen_fd_ < 0 || ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
      const int e = errno;
      if (listen_fd_ >= 0) ::close(listen_fd_);
      throw IoError(config.socket, std::strerror(e), "a Unix socket the program can create");
    }
    ::chmod(config.socket.c_str(), 0660);  // owner and group may connect; the token still guards moves
  } else {
    address_ = "127.0.0.1:" + std::to_string(config.tcp_port);
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    const int one = 1;
    if (listen_fd_ >= 0) ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(config.tcp_port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // never another interface
    if (listen_fd_ < 0 || ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
      const int e = errno;
      if (listen_fd_ >= 0) ::close(listen_fd_);
      throw IoError(address_, std::strerror(e), "a free TCP port on the loopback address");
    }
  }
  if (::listen(listen_fd_, 8) != 0) {
    const int e = errno;
    ::close(listen_fd_);
    throw IoError(address_, std::strerror(e), "a socket to listen on");
  }
  clients_.reserve(static_cast<std::size_t>(config.max_clients));
  thread_ = std::thread([this] { serve(); });
}

OperatorChannel::~OperatorChannel() {
  run_.store(false);
  if (thread_.joinable()) thread_.join();
  for (Client& c : clients_)
    if (c.fd >= 0) ::close(c.fd);
  if (listen_fd_ >= 0) ::close(listen_fd_);
  if (!config_.socket.empty()) ::unlink(config_.socket.c_str());
}

bool OperatorChannel::pop(OperatorCommand& out) noexcept { return commands_queue_.pop(out); }

void OperatorChannel::answer(const OperatorCommand& command, bool accepted, const char* reason) noexcept {
  if (command.client < 0) return;
  OperatorReply r;
  r.client = command.client;
  r.id = command.id;
  r.accepted = accepted;
  copy_name(r.reason, sizeof(r.reason), reason ? reason : "");
  if (!replies_.push(r)) lost_answers_.fetch_add(1);
}

void OperatorChannel::publish(const OperatorStatus& status) noexcept {
  std::unique_lock<std::mutex> lock(status_mutex_, std::try_to_lock);
  if (lock.owns_lock()) status_ = status;
}

OperatorChannelCounts OperatorChannel::counts() const {
  std::lock_guard<std::mutex> lock(counts_mutex_);
  return counts_;
}

void OperatorChannel::send_line(Client& c, const std::string& text) {
  if (c.fd < 0) return;
  const std::string line = text + "\n";
  // A client that does not read its answers (its socket buffer full) is dropped, never waited for.
  const ssize_t n = ::send(c.fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  if (n != static_cast<ssize_t>(line.size())) c.closing = true;
}

void OperatorChannel::drop(Client& c, const std::string& why) {
  send_line(c, "{\"ok\": false, \"error\": " + json_quoted(why) + ", \"closed\": true}");
  c.closing = true;
}

std::string OperatorChannel::status_json(std::int64_t id) {
  OperatorStatus s;
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    s = status_;
  }
  std::ostringstream j;
  const auto name = [](const std::vector<std::string>& v, int i) {
    return i >= 0 && i < static_cast<int>(v.size()) ? json_quoted(v[static_cast<std::size_t>(i)]) : std::string("null");
  };
  j << "{\"id\": " << id << ", \"ok\": true, \"time_s\": " << number(s.time_s) << ", \"cycles\": " << s.cycles
    << ", \"helm\": " << name(vocab_.helm_states, s.helm_state) << ", \"mode\": " << name(vocab_.mode_names, s.mode)
    << ", \"pose\": [";
  for (int i = 0; i < 6; ++i) j << (i ? ", " : "") << number(s.state[i]);
  j << "], \"velocity\": [";
  for (int i = 6; i < 12; ++i) j << (i > 6 ? ", " : "") << number(s.state[i]);
  j << "], \"link\": " << json_quoted(s.link) << ", \"command_source\": " << json_quoted(s.command_source)
    << ", \"navigation\": " << (s.navigation ? "true" : "false")
    << ", \"awaiting_operator\": " << (s.awaiting_operator ? "true" : "false")
    << ", \"teleop\": " << (s.teleop ? "true" : "false") << ", \"power\": {";
  for (std::size_t i = 0; i < vocab_.power_ports.size(); ++i)
    j << (i ? ", " : "") << json_quoted(vocab_.power_ports[i]) << ": " << (((s.power >> i) & 1u) ? "true" : "false");
  j << "}}";
  return j.str();
}

void OperatorChannel::handle_line(Client& c, std::string_view line) {
  std::lock_guard<std::mutex> lock(counts_mutex_);
  ++counts_.messages;
  // The rate limit: a token bucket per client, refilled at rate_per_s up to burst.
  const auto now = std::chrono::steady_clock::now();
  c.tokens = std::min(static_cast<double>(config_.burst),
                      c.tokens + config_.rate_per_s * std::chrono::duration<double>(now - c.refilled).count());
  c.refilled = now;
  if (c.tokens < 1.0) {
    ++counts_.rate_limited;
    ++counts_.dropped;
    drop(c, "rate limit: more than " + number(config_.rate_per_s) + " messages/s (burst " + std::to_string(config_.burst) + ")");
    return;
  }
  c.tokens -= 1.0;
  ParsedMessage m = parse_operator_message(line, vocab_, token_);
  switch (m.kind) {
    case MessageKind::query:
      ++counts_.queries;
      send_line(c, status_json(m.id));
      return;
    case MessageKind::command:
      m.command.client = c.id;
      if (!commands_queue_.push(m.command)) {
        ++counts_.queue_full;
        send_line(c, "{\"id\": " + std::to_string(m.id) + ", \"ok\": false, \"error\": \"busy: the loop has not taken the last commands\"}");
        return;
      }
      ++counts_.commands;
      commands_.fetch_add(1);
      return;
    case MessageKind::refused: ++counts_.refused; break;
    case MessageKind::malformed: ++counts_.malformed; break;
  }
  ++c.errors;
  send_line(c, "{\"id\": " + std::to_string(m.id) + ", \"ok\": false, \"error\": " + json_quoted(m.error) + "}");
  if (c.errors >= config_.max_errors) {
    ++counts_.dropped;
    drop(c, std::to_string(c.errors) + " bad messages (operator.max_errors " + std::to_string(config_.max_errors) + ")");
  }
}

void OperatorChannel::serve() noexcept {
  run_at_normal_priority();  // sockets and parsing: never ahead of a real-time loop
  std::vector<pollfd> fds;
  std::vector<char> buf(4096);
  const auto max_line = static_cast<std::size_t>(config_.max_message_bytes);
  while (run_.load()) {
    try {
      fds.clear();
      fds.push_back(pollfd{listen_fd_, POLLIN, 0});
      for (const Client& c : clients_) fds.push_back(pollfd{c.fd, POLLIN, 0});
      // A short timeout: the loop's answers are sent within 20 ms, and stop is noticed as soon.
      const int ready = ::poll(fds.data(), static_cast<nfds_t>(fds.size()), 20);
      OperatorReply r;
      while (replies_.pop(r)) {
        for (Client& c : clients_)
          if (c.id == r.client) {
            send_line(c, "{\"id\": " + std::to_string(r.id) + ", \"ok\": " + (r.accepted ? "true" : "false") +
                             (r.accepted ? ", \"reason\": " : ", \"error\": ") + json_quoted(r.reason) + "}");
            std::lock_guard<std::mutex> lock(counts_mutex_);
            ++counts_.answered;
          }
      }
      if (ready > 0) {
        for (std::size_t i = 1; i < fds.size(); ++i) {
          if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
          Client& c = clients_[i - 1];
          if (c.closing) continue;
          const ssize_t n = ::recv(c.fd, buf.data(), buf.size(), MSG_DONTWAIT);
          if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
            c.closing = true;
            continue;
          }
          if (n < 0) continue;
          c.in.append(buf.data(), static_cast<std::size_t>(n));
          std::size_t start = 0;
          for (;;) {
            const std::size_t end = c.in.find('\n', start);
            if (end == std::string::npos) break;
            if (end - start > max_line) break;  // oversize, below
            handle_line(c, std::string_view(c.in).substr(start, end - start));
            start = end + 1;
            if (c.closing) break;
          }
          c.in.erase(0, start);
          const std::size_t pending = c.in.find('\n');
          if (!c.closing && (pending == std::string::npos ? c.in.size() : pending) > max_line) {
            std::lock_guard<std::mutex> lock(counts_mutex_);
            ++counts_.oversize;
            ++counts_.dropped;
            drop(c, "message longer than " + std::to_string(max_line) + " bytes (operator.max_message_bytes)");
          }
        }
        if (fds[0].revents & POLLIN) {
          for (;;) {
            const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
            if (fd < 0) break;
            std::lock_guard<std::mutex> lock(counts_mutex_);
            if (clients_.size() >= static_cast<std::size_t>(config_.max_clients)) {
              ++counts_.turned_away;
              const std::string line = "{\"ok\": false, \"error\": \"too many clients (operator.max_clients " +
                                       std::to_string(config_.max_clients) + ")\", \"closed\": true}\n";
              (void)::send(fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
              ::close(fd);
              continue;
            }
            ++counts_.clients;
            Client c;
            c.fd = fd;
            c.id = next_client_++;
            c.tokens = static_cast<double>(config_.burst);
            c.refilled = std::chrono::steady_clock::now();
            c.in.reserve(max_line + buf.size());
            clients_.push_back(std::move(c));
          }
        }
      }
      for (std::size_t i = 0; i < clients_.size();) {
        if (clients_[i].closing) {
          ::close(clients_[i].fd);
          clients_.erase(clients_.begin() + static_cast<std::ptrdiff_t>(i));
        } else {
          ++i;
        }
      }
    } catch (...) {
      // Out of memory in the server thread: drop every client and go on serving.
      for (Client& c : clients_) c.closing = true;
    }
  }
}

}  // namespace mvp
