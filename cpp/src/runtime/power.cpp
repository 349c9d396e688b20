#include "mvp/runtime/power.hpp"

#include <fcntl.h>
#include <linux/gpio.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "mvp/core/error.hpp"

namespace mvp {

PowerSwitch::PowerSwitch(std::vector<PowerPortConfig> port_list) : ports_(std::move(port_list)) {
  if (ports_.size() > 32) throw InputError("power.ports", std::to_string(ports_.size()) + " ports", "at most 32");
  for (std::size_t i = 0; i < ports_.size(); ++i)
    if (ports_[i].initial_on) bits_ |= 1u << i;
}

int PowerSwitch::find(const char* name) const noexcept {
  for (std::size_t i = 0; i < ports_.size(); ++i)
    if (ports_[i].name == name) return static_cast<int>(i);
  return -1;
}

bool PowerSwitch::set(int port, bool on) noexcept {
  if (port < 0 || port >= ports()) return false;
  const std::uint32_t bit = 1u << static_cast<unsigned>(port);
  const std::uint32_t next = on ? (bits_ | bit) : (bits_ & ~bit);
  if (!write(next)) {
    ++failures_;
    return false;
  }
  if (next != bits_) ++switches_;
  bits_ = next;
  return true;
}

bool PowerSwitch::is_on(int port) const noexcept {
  return port >= 0 && port < ports() && ((bits_ >> static_cast<unsigned>(port)) & 1u);
}

SimulatedPowerSwitch::SimulatedPowerSwitch(std::vector<PowerPortConfig> port_list) : PowerSwitch(std::move(port_list)) {
  write(bits_);
}

bool SimulatedPowerSwitch::write(std::uint32_t bits) noexcept {
  if (fail_next_ > 0) {
    --fail_next_;
    return false;
  }
  levels_ = 0;
  for (int i = 0; i < ports(); ++i)
    if (level(i, (bits >> static_cast<unsigned>(i)) & 1u)) levels_ |= 1u << static_cast<unsigned>(i);
  return true;
}

bool SimulatedPowerSwitch::line_level(int port) const noexcept {
  return port >= 0 && port < ports() && ((levels_ >> static_cast<unsigned>(port)) & 1u);
}

GpioPowerSwitch::GpioPowerSwitch(const std::string& chip, std::vector<PowerPortConfig> port_list)
    : PowerSwitch(std::move(port_list)) {
  if (ports_.empty()) throw InputError("power.ports", "(none)", "at least one port for the gpio backend");
  if (ports_.size() > GPIO_V2_LINES_MAX)
    throw InputError("power.ports", std::to_string(ports_.size()) + " ports",
                     "at most " + std::to_string(GPIO_V2_LINES_MAX) + " lines on one chip");
  chip_fd_ = ::open(chip.c_str(), O_RDWR | O_CLOEXEC);
  if (chip_fd_ < 0) throw IoError(chip, std::strerror(errno), "a GPIO character device (/dev/gpiochipN) to open");
  gpio_v2_line_request req;
  std::memset(&req, 0, sizeof(req));
  for (std::size_t i = 0; i < ports_.size(); ++i) req.offsets[i] = static_cast<__u32>(ports_[i].line);
  req.num_lines = static_cast<__u32>(ports_.size());
  std::strncpy(req.consumer, "mvp-vehicle power", sizeof(req.consumer) - 1);
  req.config.flags = GPIO_V2_LINE_FLAG_OUTPUT;
  // The initial levels go with the request: the lines never glitch through the wrong state.
  req.config.num_attrs = 1;
  req.config.attrs[0].attr.id = GPIO_V2_LINE_ATTR_ID_OUTPUT_VALUES;
  __u64 values = 0, mask = 0;
  for (int i = 0; i < ports(); ++i) {
    mask |= 1ull << i;
    if (level(i, is_on(i))) values |= 1ull << i;
  }
  req.config.attrs[0].attr.values = values;
  req.config.attrs[0].mask = mask;
  if (::ioctl(chip_fd_, GPIO_V2_GET_LINE_IOCTL, &req) < 0) {
    const int e = errno;
    ::close(chip_fd_);
    chip_fd_ = -1;
    // ENOTTY: the device knows no such ioctl; ENOSYS: the kernel (or an emulator such as
    // qemu-user, which does not translate it) has no GPIO v2 interface at all.
    throw IoError(chip, std::strerror(e),
                  e == ENOTTY   ? "a GPIO character device (this is not one)"
                  : e == ENOSYS ? "a GPIO character device with the kernel's v2 interface (Linux 5.10 or later; "
                                  "not under qemu-user)"
                                : "lines that exist on the chip and are not held by another program");
  }
  line_fd_ = req.fd;
}

GpioPowerSwitch::~GpioPowerSwitch() {
  if (line_fd_ >= 0) ::close(line_fd_);
  if (chip_fd_ >= 0) ::close(chip_fd_);
}

bool GpioPowerSwitch::write(std::uint32_t bits) noexcept {
  gpio_v2_line_values v;
  std::memset(&v, 0, sizeof(v));
  for (int i = 0; i < ports(); ++i) {
    v.mask |= 1ull << i;
    if (level(i, (bits >> static_cast<unsigned>(i)) & 1u)) v.bits |= 1ull << i;
  }
  return ::ioctl(line_fd_, GPIO_V2_LINE_SET_VALUES_IOCTL, &v) == 0;
}

std::unique_ptr<PowerSwitch> open_power(const PowerConfig& config) {
  if (config.backend == "gpio") return std::make_unique<GpioPowerSwitch>(config.chip, config.ports);
  if (config.backend == "simulated") return std::make_unique<SimulatedPowerSwitch>(config.ports);
  return nullptr;
}

}  // namespace mvp
