#pragma once
// The power manager: payload ports (a camera, a sonar, a light) switched on and off by name. MVP's
// board drives them with GPIO MOSFETs; here a Linux GPIO character device through the kernel's v2
// uAPI (<linux/gpio.h> ioctls, no libgpiod: Debian 12 and 13 ship incompatible major versions of
// it), or a simulated backend for tests and for runs without the hardware. Ports come from
// links.yaml (`power:`, config/links.hpp).
//
// Opening is a setup call that throws IoError naming the device; switching is noexcept and
// allocates nothing (one ioctl for the GPIO backend), so the control loop may do it.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mvp/config/links.hpp"

namespace mvp {

class PowerSwitch {
 public:
  virtual ~PowerSwitch() = default;
  int ports() const noexcept { return static_cast<int>(ports_.size()); }
  /// The port named `name`, or −1.
  int find(const char* name) const noexcept;
  const std::string& name(int port) const { return ports_.at(static_cast<std::size_t>(port)).name; }
  /// Switches a port; false (and the state unchanged) for a port out of range or a device error.
  bool set(int port, bool on) noexcept;
  /// Its last commanded state (false for a port out of range).
  bool is_on(int port) const noexcept;
  /// Bit i: port i is on.
  std::uint32_t bits() const noexcept { return bits_; }
  long switches() const noexcept { return switches_; }
  long failures() const noexcept { return failures_; }
  virtual const char* backend() const noexcept = 0;

 protected:
  explicit PowerSwitch(std::vector<PowerPortConfig> ports);
  /// Drives every port to the state of `bits` (the backend's one write).
  virtual bool write(std::uint32_t bits) noexcept = 0;
  /// The line level for a port's state (active_low inverts).
  bool level(int port, bool on) const noexcept {
    return on != ports_[static_cast<std::size_t>(port)].active_low;
  }
  std::vector<PowerPortConfig> ports_;
  std::uint32_t bits_ = 0;
  long switches_ = 0;
  long failures_ = 0;
};

/// Records the line levels; no hardware.
class SimulatedPowerSwitch final : public PowerSwitch {
 public:
  explicit SimulatedPowerSwitch(std::vector<PowerPortConfig> ports);
  const char* backend() const noexcept override { return "simulated"; }
  /// The level of each port's line, as a GPIO chip would drive it (active_low applied).
  bool line_level(int port) const noexcept;
  /// Makes the next `n` writes fail (a device error), for tests.
  void fail_next(int n) noexcept { fail_next_ = n; }

 private:
  bool write(std::uint32_t bits) noexcept override;
  std::uint32_t levels_ = 0;
  int fail_next_ = 0;
};

/// A GPIO chip's lines as outputs, held by one line request (GPIO_V2_GET_LINE_IOCTL) for the
/// program's life; each switch is one GPIO_V2_LINE_SET_VALUES_IOCTL. The lines start in their
/// ports' initial states. Throws IoError naming the chip (missing, not a GPIO chip, lines busy).
class GpioPowerSwitch final : public PowerSwitch {
 public:
  GpioPowerSwitch(const std::string& chip, std::vector<PowerPortConfig> ports);
  ~GpioPowerSwitch() override;
  GpioPowerSwitch(const GpioPowerSwitch&) = delete;
  GpioPowerSwitch& operator=(const GpioPowerSwitch&) = delete;
  const char* backend() const noexcept override { return "gpio"; }

 private:
  bool write(std::uint32_t bits) noexcept override;
  int chip_fd_ = -1;
  int line_fd_ = -1;
};

/// The backend links.yaml names (nullptr for `none`). Throws IoError from the GPIO backend.
std::unique_ptr<PowerSwitch> open_power(const PowerConfig& config);

}  // namespace mvp
