#include "mvp/runtime/cycle_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "mvp/core/dof.hpp"
#include "mvp/core/error.hpp"
#include "mvp/core/status.hpp"
#include "mvp/runtime/clock.hpp"

namespace mvp {
namespace {

constexpr const char* kRawMagic = "MVPRAW1\n";
constexpr std::size_t kRawHeader = 9;  // u8 kind, u32 cycle, u32 length

template <typename T>
bool put(char*& p, char* end, const T& v) noexcept {
  if (static_cast<std::size_t>(end - p) < sizeof(T)) return false;
  std::memcpy(p, &v, sizeof(T));
  p += sizeof(T);
  return true;
}
template <typename T>
bool get(const char*& p, const char* end, T& v) noexcept {
  if (static_cast<std::size_t>(end - p) < sizeof(T)) return false;
  std::memcpy(&v, p, sizeof(T));
  p += sizeof(T);
  return true;
}
template <int N>
bool put_vec(char*& p, char* end, const Eigen::Matrix<double, N, 1>& v) noexcept {
  for (int i = 0; i < N; ++i)
    if (!put(p, end, v[i])) return false;
  return true;
}
template <int N>
bool get_vec(const char*& p, const char* end, Eigen::Matrix<double, N, 1>& v) noexcept {
  for (int i = 0; i < N; ++i)
    if (!get(p, end, v[i])) return false;
  return true;
}

void append_number(std::string& s, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  s.append(buf, r.ptr);
}
void append_int(std::string& s, long v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  s.append(buf, r.ptr);
}

int open_file(const char* path) {
  const int fd = ::open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(path, std::strerror(errno), "a file the log can be written to");
  return fd;
}

}  // namespace

std::size_t encode_readings(const SensorReadings& r, char* out, std::size_t cap) noexcept {
  char* p = out;
  char* end = out + cap;
  const std::uint8_t flags = static_cast<std::uint8_t>(
      (r.has_imu ? 1 : 0) | (r.has_dvl ? 2 : 0) | (r.has_depth ? 4 : 0) | (r.has_gps ? 8 : 0) |
      (r.has_attitude ? 16 : 0) | (r.has_position ? 32 : 0));
  bool ok = put(p, end, flags) && put(p, end, static_cast<std::uint8_t>(r.dvl_status)) &&
            put(p, end, static_cast<std::uint8_t>(r.gps_status));
  if (ok && r.has_imu)
    ok = put(p, end, r.imu.time_s) && put_vec(p, end, r.imu.angular_rate_rad_s) && put_vec(p, end, r.imu.specific_force_m_s2);
  if (ok && r.has_dvl) {
    const std::uint8_t v = static_cast<std::uint8_t>((r.dvl.valid[0] ? 1 : 0) | (r.dvl.valid[1] ? 2 : 0) |
                                                     (r.dvl.valid[2] ? 4 : 0) | (r.dvl.bottom_lock ? 8 : 0));
    ok = put(p, end, r.dvl.time_s) && put_vec(p, end, r.dvl.velocity_m_s) && put_vec(p, end, r.dvl.std_m_s) && put(p, end, v);
  }
  if (ok && r.has_depth) ok = put(p, end, r.depth.time_s) && put(p, end, r.depth.pressure_Pa) && put(p, end, r.depth.std_Pa);
  if (ok && r.has_gps)
    ok = put(p, end, r.gps.time_s) && put(p, end, r.gps.lat_deg) && put(p, end, r.gps.lon_deg) && put(p, end, r.gps.alt_m) &&
         put(p, end, r.gps.horizontal_std_m) && put(p, end, r.gps.vertical_std_m);
  if (ok && r.has_attitude)
    ok = put(p, end, r.attitude.time_s) && put_vec(p, end, r.attitude.rpy_rad) && put_vec(p, end, r.attitude.std_rad);
  if (ok && r.has_position) {
    ok = put(p, end, r.position.time_s) && put_vec(p, end, r.position.position) &&
         put(p, end, static_cast<std::uint8_t>(r.position.frame));
    for (int i = 0; ok && i < 9; ++i) ok = put(p, end, r.position.covariance_m2(i / 3, i % 3));
  }
  return ok ? static_cast<std::size_t>(p - out) : 0;
}

bool decode_readings(const char* data, std::size_t n, SensorReadings& out) noexcept {
  const char* p = data;
  const char* end = data + n;
  SensorReadings r;
  std::uint8_t flags = 0, dvl_status = 0, gps_status = 0;
  if (!get(p, end, flags) || !get(p, end, dvl_status) || !get(p, end, gps_status)) return false;
  if (dvl_status > static_cast<std::uint8_t>(Status::rejected) || gps_status > static_cast<std::uint8_t>(Status::rejected) || flags > 63)
    return false;
  r.dvl_status = static_cast<Status>(dvl_status);
  r.gps_status = static_cast<Status>(gps_status);
  r.has_imu = flags & 1;
  r.has_dvl = flags & 2;
  r.has_depth = flags & 4;
  r.has_gps = flags & 8;
  r.has_attitude = flags & 16;
  r.has_position = flags & 32;
  bool ok = true;
  if (r.has_imu) ok = get(p, end, r.imu.time_s) && get_vec(p, end, r.imu.angular_rate_rad_s) && get_vec(p, end, r.imu.specific_force_m_s2);
  if (ok && r.has_dvl) {
    std::uint8_t v = 0;
    ok = get(p, end, r.dvl.time_s) && get_vec(p, end, r.dvl.velocity_m_s) && get_vec(p, end, r.dvl.std_m_s) && get(p, end, v);
    r.dvl.valid = {{(v & 1) != 0, (v & 2) != 0, (v & 4) != 0}};
    r.dvl.bottom_lock = (v & 8) != 0;
  }
  if (ok && r.has_depth) ok = get(p, end, r.depth.time_s) && get(p, end, r.depth.pressure_Pa) && get(p, end, r.depth.std_Pa);
  if (ok && r.has_gps)
    ok = get(p, end, r.gps.time_s) && get(p, end, r.gps.lat_deg) && get(p, end, r.gps.lon_deg) && get(p, end, r.gps.alt_m) &&
         get(p, end, r.gps.horizontal_std_m) && get(p, end, r.gps.vertical_std_m);
  if (ok && r.has_attitude) ok = get(p, end, r.attitude.time_s) && get_vec(p, end, r.attitude.rpy_rad) && get_vec(p, end, r.attitude.std_rad);
  if (ok && r.has_position) {
    std::uint8_t frame = 0;
    ok = get(p, end, r.position.time_s) && get_vec(p, end, r.position.position) && get(p, end, frame) && frame <= 1;
    r.position.frame = static_cast<PositionFrame>(frame);
    for (int i = 0; ok && i < 9; ++i) ok = get(p, end, r.position.covariance_m2(i / 3, i % 3));
  }
  if (!ok || p != end) return false;
  out = r;
  return true;
}

std::size_t encode_navigation_start(const EkfInitialState& s, char* out, std::size_t cap) noexcept {
  char* p = out;
  char* end = out + cap;
  const Eigen::Vector4d q(s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z());
  const bool ok = put(p, end, s.time_s) && put_vec(p, end, s.position_m) && put_vec(p, end, s.velocity_m_s) &&
                  put_vec(p, end, q) && put_vec(p, end, s.gyro_bias_rad_s) && put_vec(p, end, s.accel_bias_m_s2) &&
                  put(p, end, s.dvl_scale_factor) && put(p, end, s.heading_bias_rad) && put(p, end, s.depth_bias_m) &&
                  put_vec(p, end, s.position_std_m) && put_vec(p, end, s.velocity_std_m_s) && put_vec(p, end, s.attitude_std_rad);
  return ok ? static_cast<std::size_t>(p - out) : 0;
}

bool decode_navigation_start(const char* data, std::size_t n, EkfInitialState& out) noexcept {
  const char* p = data;
  const char* end = data + n;
  EkfInitialState s;
  Eigen::Vector4d q;
  const bool ok = get(p, end, s.time_s) && get_vec(p, end, s.position_m) && get_vec(p, end, s.velocity_m_s) &&
                  get_vec(p, end, q) && get_vec(p, end, s.gyro_bias_rad_s) && get_vec(p, end, s.accel_bias_m_s2) &&
                  get(p, end, s.dvl_scale_factor) && get(p, end, s.heading_bias_rad) && get(p, end, s.depth_bias_m) &&
                  get_vec(p, end, s.position_std_m) && get_vec(p, end, s.velocity_std_m_s) && get_vec(p, end, s.attitude_std_rad);
  if (!ok || p != end) return false;
  s.orientation = Quaternion(q[0], q[1], q[2], q[3]);
  out = s;
  return true;
}

std::vector<RawRecord> read_raw_log(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, std::strerror(errno), "a raw.bin written by mvp-vehicle --log");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t magic = std::strlen(kRawMagic);
  if (bytes.size() < magic || bytes.compare(0, magic, kRawMagic) != 0)
    throw IoError(path, "no MVPRAW1 header", "a raw.bin written by mvp-vehicle --log");
  std::vector<RawRecord> out;
  std::size_t i = magic;
  while (i + kRawHeader <= bytes.size()) {
    RawRecord r;
    const auto kind = static_cast<std::uint8_t>(bytes[i]);
    std::uint32_t len = 0;
    std::memcpy(&r.cycle, bytes.data() + i + 1, 4);
    std::memcpy(&len, bytes.data() + i + 5, 4);
    if (kind < 1 || kind > 9)
      throw IoError(path, "record kind " + std::to_string(kind) + " at byte " + std::to_string(i), "kinds 1 … 9");
    if (i + kRawHeader + len > bytes.size()) break;  // cut short at the end: a killed run
    r.kind = static_cast<RawKind>(kind);
    r.data.assign(bytes, i + kRawHeader, len);
    out.push_back(std::move(r));
    i += kRawHeader + len;
  }
  return out;
}

std::vector<std::string> cycle_log_columns(const Vehicle& vehicle, bool navigation, bool truth) {
  std::vector<std::string> c{"time_s", "mode"};
  auto dofs = [&](const char* group) {
    for (int i = 0; i < 12; ++i) c.push_back(std::string(group) + "." + to_string(static_cast<Dof>(i)));
  };
  if (navigation) dofs("est");
  if (truth) dofs("true");
  dofs("setpoint");
  dofs("tau_desired");
  dofs("tau_achieved");
  for (const char* group : {"force_N", "command", "servo_rad", "signal"})
    for (const auto& t : vehicle.thrusters) c.push_back(std::string(group) + "." + t.name);
  if (navigation)
    for (const char* n : {"nav.std_n_m", "nav.std_e_m", "nav.std_d_m", "nav.accepted", "nav.rejected", "status.nav"})
      c.push_back(n);
  for (const char* n : {"status.control", "status.allocation", "helm.state", "helm.progress"}) c.push_back(n);
  dofs("owner");
  for (const char* n : {"link.state", "link.rx_bytes", "link.tx_bytes", "link.lines", "link.rejected",
                        "board.pressure_mbar", "board.voltage_V", "board.current_A", "command.source", "event"})
    c.push_back(n);
  return c;
}

CycleLogger::CycleLogger(const std::string& dir, const Vehicle& vehicle, std::vector<std::string> helm_states,
                         std::vector<std::string> owner_names, bool navigation, bool truth, double rotate_bytes)
    : dir_(dir),
      helm_states_(std::move(helm_states)),
      owner_names_(std::move(owner_names)),
      navigation_(navigation),
      truth_(truth),
      rotate_bytes_(rotate_bytes) {
  if (vehicle.thrusters.size() > static_cast<std::size_t>(kMaxLoggedThrusters))
    throw InputError("vehicle.thrusters", std::to_string(vehicle.thrusters.size()),
                     "the log holds at most " + std::to_string(kMaxLoggedThrusters) + " thrusters");
  for (const auto& m : vehicle.control_modes) modes_.push_back(m.name);
  for (const auto& t : vehicle.thrusters) thrusters_.push_back(t.name);
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw IoError(dir_, ec ? ec.message() : "not a folder", "a folder the log can be written to");
  for (const auto& name : cycle_log_columns(vehicle, navigation_, truth_)) header_ += (header_.empty() ? "" : ",") + name;
  header_ += "\n";
  records_ = std::make_unique<CycleRecord[]>(kRecords);
  raw_ = std::make_unique<char[]>(kRawBytes);
  open_log_file();
  timing_fd_ = open_file((dir_ + "/timing.csv").c_str());
  write_fd(timing_fd_, "time_s,late_us,compute_us\n");
  raw_fd_ = open_file((dir_ + "/raw.bin").c_str());
  write_fd(raw_fd_, kRawMagic);
  line_.reserve(2u << 20);  // 256 rows of a 16-thruster vehicle with room to spare
  timing_line_.reserve(64u << 10);
  thread_ = std::thread([this] { run(); });
}

CycleLogger::~CycleLogger() { close(); }

void CycleLogger::open_log_file() {
  const int n = files_.load();
  if (log_fd_ >= 0) {
    ::fdatasync(log_fd_);
    ::close(log_fd_);
  }
  // The name in a stack buffer: rotation happens on the writer thread, which allocates nothing.
  char path[4096];
  if (n == 0) std::snprintf(path, sizeof(path), "%s/log.csv", dir_.c_str());
  else std::snprintf(path, sizeof(path), "%s/log.%d.csv", dir_.c_str(), n);
  log_fd_ = open_file(path);
  files_.store(n + 1);
  log_bytes_ = 0.0;
  write_fd(log_fd_, header_);
  log_bytes_ += static_cast<double>(header_.size());
}

void CycleLogger::write_fd(int fd, const std::string& text) noexcept { write_bytes(fd, text.data(), text.size()); }

void CycleLogger::write_bytes(int fd, const char* data, std::size_t n) noexcept {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd, data + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;  // a full disk: the rest of this write is lost, the loop goes on
    done += static_cast<std::size_t>(w);
  }
}

bool CycleLogger::push(const CycleRecord& record) noexcept {
  const std::size_t head = head_.load(std::memory_order_relaxed);
  // On simulated time nothing is late: wait for the writer rather than lose the row.
  while (wait_when_full_ && !stop_.load() && head - tail_.load(std::memory_order_acquire) >= kRecords)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (head - tail_.load(std::memory_order_acquire) >= kRecords) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  records_[head % kRecords] = record;
  head_.store(head + 1, std::memory_order_release);
  return true;
}

bool CycleLogger::raw(RawKind kind, std::uint32_t cycle, const void* data, std::size_t n) noexcept {
  const std::size_t total = kRawHeader + n;
  const std::size_t head = raw_head_.load(std::memory_order_relaxed);
  while (wait_when_full_ && !stop_.load() && total <= kRawBytes &&
         head - raw_tail_.load(std::memory_order_acquire) + total > kRawBytes)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (n > 0xffffffffu || head - raw_tail_.load(std::memory_order_acquire) + total > kRawBytes) {
    raw_dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  char header[kRawHeader];
  header[0] = static_cast<char>(kind);
  const auto len = static_cast<std::uint32_t>(n);
  std::memcpy(header + 1, &cycle, 4);
  std::memcpy(header + 5, &len, 4);
  auto copy = [&](std::size_t at, const char* src, std::size_t m) {
    for (std::size_t i = 0; i < m; ++i) raw_[(at + i) % kRawBytes] = src[i];
  };
  copy(head, header, kRawHeader);
  copy(head + kRawHeader, static_cast<const char*>(data), n);
  raw_head_.store(head + total, std::memory_order_release);
  return true;
}

void CycleLogger::write_row(const CycleRecord& r) {
  std::string& s = line_;
  auto num = [&](double v) { s += ','; append_number(s, v); };
  auto integer = [&](long v) { s += ','; append_int(s, v); };
  auto text = [&](const char* t) { s += ','; s += t; };
  auto dofs = [&](const Vector12& v) { for (int i = 0; i < 12; ++i) num(v[i]); };
  const std::size_t nt = thrusters_.size();
  append_number(s, r.time_s);
  text(r.mode >= 0 && static_cast<std::size_t>(r.mode) < modes_.size() ? modes_[static_cast<std::size_t>(r.mode)].c_str() : "");
  if (navigation_) dofs(r.state);
  if (truth_) dofs(r.truth);
  dofs(r.setpoint);
  dofs(r.tau_desired);
  dofs(r.tau_achieved);
  for (const auto* a : {&r.force_N, &r.command, &r.servo_rad, &r.signal})
    for (std::size_t j = 0; j < nt; ++j) num((*a)[j]);
  if (navigation_) {
    for (double v : r.nav_std_m) num(v);
    integer(r.nav_accepted);
    integer(r.nav_rejected);
    text(to_string(static_cast<Status>(r.nav_status)));
  }
  text(to_string(static_cast<Status>(r.control_status)));
  text(to_string(static_cast<Status>(r.allocation_status)));
  text(r.helm_state >= 0 && static_cast<std::size_t>(r.helm_state) < helm_states_.size()
           ? helm_states_[static_cast<std::size_t>(r.helm_state)].c_str() : "");
  integer(r.helm_progress);
  for (int code : r.owner) {
    if (code >= 0 && static_cast<std::size_t>(code) < owner_names_.size()) text(owner_names_[static_cast<std::size_t>(code)].c_str());
    else text(code == -1 ? "last" : code == -2 ? "hold" : "");
  }
  text(r.link_state);
  integer(r.link_rx_bytes);
  integer(r.link_tx_bytes);
  integer(r.link_lines);
  integer(r.link_rejected);
  num(r.pressure_mbar);
  num(r.voltage_V);
  num(r.current_A);
  text(r.command_source);
  text(r.event);
  s += '\n';
  append_number(timing_line_, r.time_s);
  timing_line_ += ',';
  append_number(timing_line_, r.late_us);
  timing_line_ += ',';
  append_number(timing_line_, r.compute_us);
  timing_line_ += '\n';
}

void CycleLogger::drain() noexcept {
  try {
    const std::size_t head = head_.load(std::memory_order_acquire);
    std::size_t tail = tail_.load(std::memory_order_relaxed);
    line_.clear();
    timing_line_.clear();
    long rows = 0;
    auto flush = [&] {
      write_fd(log_fd_, line_);
      log_bytes_ += static_cast<double>(line_.size());
      write_fd(timing_fd_, timing_line_);
      line_.clear();
      timing_line_.clear();
    };
    while (tail != head) {
      write_row(records_[tail % kRecords]);
      ++tail;
      ++rows;
      // Written in batches, so the strings stay within their reserved capacity.
      if (rows % 256 == 0) flush();
      if (log_bytes_ + static_cast<double>(line_.size()) >= rotate_bytes_) {
        flush();
        open_log_file();
      }
    }
    flush();
    tail_.store(tail, std::memory_order_release);
    rows_.fetch_add(rows);
    // The raw ring is written straight from its storage (at most two pieces: before and after the wrap).
    const std::size_t rh = raw_head_.load(std::memory_order_acquire);
    const std::size_t rt = raw_tail_.load(std::memory_order_relaxed);
    std::size_t from = rt % kRawBytes;
    std::size_t left = rh - rt;
    while (left > 0) {
      const std::size_t piece = std::min(left, kRawBytes - from);
      write_bytes(raw_fd_, raw_.get() + from, piece);
      left -= piece;
      from = 0;
    }
    raw_tail_.store(rh, std::memory_order_release);
  } catch (...) {
    // Out of memory formatting a row: the rows stay queued for the next drain.
  }
}

void CycleLogger::run() noexcept {
  run_at_normal_priority();  // file I/O: never ahead of a real-time loop
  auto last_sync = std::chrono::steady_clock::now();
  while (!stop_.load()) {
    drain();
    const auto now = std::chrono::steady_clock::now();
    if (now - last_sync >= std::chrono::seconds(1)) {
      ::fdatasync(log_fd_);
      ::fdatasync(raw_fd_);
      last_sync = now;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  drain();
}

void CycleLogger::close() noexcept {
  if (closed_) return;
  closed_ = true;
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  for (int* fd : {&log_fd_, &timing_fd_, &raw_fd_}) {
    if (*fd >= 0) {
      ::fdatasync(*fd);
      ::close(*fd);
    }
    *fd = -1;
  }
}

}  // namespace mvp
