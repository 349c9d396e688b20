#pragma once
// The clock the vehicle program's loop paces itself by. On the vehicle: the monotonic wall clock
// (cycles start at absolute times, so a late cycle does not shift the ones after it). In tests and
// replay: a lockstep clock whose sleep_until() first lets the simulated hardware catch up to the
// wake-up time and then jumps there, so a 340 s survey runs as fast as the machine allows while
// every byte still crosses the link.

#include <functional>

namespace mvp {

/// CLOCK_MONOTONIC now, s.
double monotonic_s() noexcept;

/// Moves the calling thread to the normal time-sharing policy (SCHED_OTHER), whatever it
/// inherited. A real-time program (mvp-vehicle --realtime) sets SCHED_FIFO for its loop; threads it
/// starts inherit it, and those that only serve the loop (the log writer, the operator channel, a
/// simulated board standing in for the motor board) must never take a core from it. Dropping a
/// priority needs no privilege; returns false if the kernel refused anyway.
bool run_at_normal_priority() noexcept;

class Clock {
 public:
  virtual ~Clock() = default;
  /// Seconds since the clock started.
  virtual double now_s() noexcept = 0;
  /// Returns at `time_s` (at once when it has passed).
  virtual void sleep_until(double time_s) noexcept = 0;
  /// true for the lockstep clock (loop timing figures are then meaningless).
  virtual bool simulated() const noexcept = 0;
};

/// CLOCK_MONOTONIC from construction; sleeps with clock_nanosleep(TIMER_ABSTIME).
class MonotonicClock final : public Clock {
 public:
  MonotonicClock() noexcept;
  double now_s() noexcept override;
  void sleep_until(double time_s) noexcept override;
  bool simulated() const noexcept override { return false; }
  /// The start, s on CLOCK_MONOTONIC (other processes read the same clock).
  double start_monotonic_s() const noexcept { return start_s_; }
  /// Starts the clock again now (call it right before the loop, after the setup).
  void restart() noexcept { start_s_ = monotonic_s(); }

 private:
  double start_s_ = 0.0;
};

/// Simulated time: now_s() changes only in sleep_until(), which first calls the advance hook
/// (the simulated hardware steps to `time_s`).
class LockstepClock final : public Clock {
 public:
  explicit LockstepClock(std::function<void(double)> advance = {}) : advance_(std::move(advance)) {}
  double now_s() noexcept override { return now_; }
  void sleep_until(double time_s) noexcept override;
  bool simulated() const noexcept override { return true; }
  void set_advance(std::function<void(double)> advance) { advance_ = std::move(advance); }

 private:
  std::function<void(double)> advance_;
  double now_ = 0.0;
};

}  // namespace mvp
