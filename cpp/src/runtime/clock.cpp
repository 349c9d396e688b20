#include "mvp/runtime/clock.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <cerrno>
#include <cmath>

namespace mvp {

double monotonic_s() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

bool run_at_normal_priority() noexcept {
  sched_param p{};
  p.sched_priority = 0;
  return ::pthread_setschedparam(::pthread_self(), SCHED_OTHER, &p) == 0;
}

MonotonicClock::MonotonicClock() noexcept : start_s_(monotonic_s()) {}

double MonotonicClock::now_s() noexcept { return monotonic_s() - start_s_; }

void MonotonicClock::sleep_until(double time_s) noexcept {
  const double at = start_s_ + time_s;
  if (!std::isfinite(at)) return;
  timespec ts{};
  double whole = 0.0;
  const double frac = std::modf(at, &whole);
  ts.tv_sec = static_cast<time_t>(whole);
  ts.tv_nsec = static_cast<long>(frac * 1e9);
  if (ts.tv_nsec >= 1000000000L) {
    ts.tv_sec += 1;
    ts.tv_nsec -= 1000000000L;
  }
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void LockstepClock::sleep_until(double time_s) noexcept {
  if (!(time_s > now_)) return;
  if (advance_) advance_(time_s);
  now_ = time_s;
}

}  // namespace mvp
