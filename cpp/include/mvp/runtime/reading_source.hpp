#pragma once
// Where the vehicle program gets its navigation sensors' readings: the drivers of the real
// sensors, the simulated hardware, or a replayed log. One interface for all, so the program's loop
// does not know which.

#include "mvp/core/types.hpp"
#include "mvp/navigation/ekf.hpp"
#include "mvp/sensors/measurements.hpp"

namespace mvp {

class ReadingSource {
 public:
  virtual ~ReadingSource() = default;
  /// The next reading stamped at or before up_to_s, in time order; false when there is none yet.
  /// noexcept, no allocation (called every cycle until it returns false).
  virtual bool next(double up_to_s, SensorReadings& out) noexcept = 0;
  /// A known start for the navigation filter (a simulator's truth with an error drawn from the
  /// stated 1σ); false: the program starts the filter from a GPS fix and an AHRS attitude.
  virtual bool navigation_start(EkfInitialState& /*out*/) { return false; }
  /// The plant's true state (a simulated plant only; for the log), DOF order.
  virtual bool truth(Vector12& /*out*/) noexcept { return false; }
  /// A change in a sensor worth a log entry since the last call ("dvl stale: ...", "gnss: no
  /// fix"), a static text, or "" (none). noexcept.
  virtual const char* take_event() noexcept { return ""; }
};

}  // namespace mvp
