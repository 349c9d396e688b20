#pragma once
// The vehicle's GNC loop, plant-agnostic: sensor readings in, thruster commands and servo angles out.
// What runs on the vehicle's computer every control period, and what the simulated loop
// (runtime/simulated_loop.hpp) feeds from its simulator and sensor models. Nothing here knows where
// the readings come from or where the commands go.
//
// Between cycles, fuse() takes what the sensors delivered (SensorReadings, stamped on the IMU's
// clock): an IMU sample predicts, then the aiding measurements update (DVL, depth, GPS at the
// surface, AHRS attitude, USBL position), in that order; a rejected update is counted, never fatal.
// One control cycle, step(time_s) at period δt = 1 / control_rate_Hz:
//   1. state = the EKF's estimate (step(time_s)), or a state the caller gives (step(time_s, state):
//      navigation done elsewhere, or the true state of a simulation);
//   2. with a helm (set_helm): helm.step(state, time_s, δt) selects the mode and sets the setpoints
//      of the mode's DOFs (guidance/helm.hpp); without, the setpoints are those of apply();
//   3. τ* = controller.step(state, δt);  result = allocator.allocate(τ*, mode DOFs, attitude, δt);
//   4. controller.feedback(result.wrench_achieved)  (anti-windup from what was achieved);
//   5. the output (CycleOutput) holds the commands and servo angles to send, and what led to them.
// The mission's end (set_mission_end, mission_complete) and operator requests (request) are here too,
// so a program on the vehicle has them without the simulator.
//
// Vehicle health. The thrusters' telemetry (report_thrust: the force each one gives, as its ESC
// reports it) is compared with what the allocator asked for: a thruster asked for at least
// thruster_fault_min_force_N that gives less than thruster_fault_ratio of it for thruster_fault_s is
// declared failed, and so is one that runs away: it gives more than thruster_runaway_ratio times
// what it was asked for lately plus thruster_fault_min_force_N for thruster_fault_s, as an ESC stuck
// at an old command does ("lately": the largest ask, decaying with time constant thruster_fault_s,
// so that a healthy thruster slewing down after a large ask is not suspected). The allocator stops
// using a failed thruster (Allocator::set_failed); a failure reported
// directly (set_thruster_health) does the same at once. With the helm's watchdog on (a mission's
// `health:` block, guidance/health.hpp), each cycle checks the vehicle's health before the helm
// steps, and a tripped check moves the helm to its fail state with the check as the reason. When a
// thruster has failed and the attitude then leaves the envelope anyway (|roll| or |pitch| beyond
// health.max_roll_pitch_rad: the remaining thrusters cannot hold it), the loop stops all thrust for
// the rest of the run and says so (thrust_stopped): a positively buoyant vehicle then floats up
// with its hydrostatic righting moment, instead of being rolled over by thrusters that fight.
//
// Real time: step(), fuse() and apply() are noexcept and allocate nothing after construction; the
// constructor, reset() and initialise_navigation() are setup calls that throw typed errors.

#include <memory>
#include <optional>
#include <string>

#include "mvp/allocation/allocator.hpp"
#include "mvp/config/vehicle.hpp"
#include "mvp/control/controller.hpp"
#include "mvp/guidance/health.hpp"
#include "mvp/guidance/helm.hpp"
#include "mvp/navigation/ekf.hpp"
#include "mvp/sensors/geodesy.hpp"
#include "mvp/sensors/measurements.hpp"

namespace mvp {

struct VehicleLoopSettings {
  double control_rate_Hz = kDefaultControlRate_Hz;  ///< 10 … 100 Hz typical
  /// Controller settings; the loop turns the restoring feed-forward on (buoyancy offsets are known
  /// from the vehicle file, so the integrators need not learn them).
  ControllerSettings controller = [] {
    ControllerSettings c;
    c.restoring_feedforward = true;
    return c;
  }();
  AllocatorSettings allocator{};
  /// Depth of a flat seabed, m (NED z): the helm's behaviors see altitude = seabed − z; inf = no
  /// seabed (altitude unknown, NaN).
  double seabed_depth_m = kInf;
  /// true: the loop owns an EKF (built from the vehicle's sensors, EkfSettings::from_vehicle) fed by
  /// fuse(), and step(time_s) acts on its estimate. false: no filter; call step(time_s, state).
  bool navigation = false;
  GeodeticPosition datum{55.7, 12.6, 0.0};  ///< WGS84 origin of the local NED frame
  /// Thruster failure detection from telemetry (report_thrust): a thruster asked for at least
  /// thruster_fault_min_force_N that gives less than thruster_fault_ratio of it for
  /// thruster_fault_s is declared failed; so is one giving more than thruster_runaway_ratio times
  /// its recent largest ask plus thruster_fault_min_force_N for thruster_fault_s.
  double thruster_fault_min_force_N = 1.0;
  double thruster_fault_ratio = 0.1;
  double thruster_runaway_ratio = 1.5;
  double thruster_fault_s = 0.5;
};

/// A change at a given time: switch to a mode (index into vehicle.control_modes, −1 keeps it) and
/// set the setpoint of some DOFs (the others keep theirs).
struct LoopEvent {
  double time_s = 0.0;
  int mode = -1;
  DofSet dofs;                          ///< which entries of `setpoint` to apply
  Vector12 setpoint = Vector12::Zero();
};

/// Navigation counters of a loop since navigation started.
struct LoopNavigationCounts {
  long imu_samples = 0;
  long predict_failed = 0;
  long accepted = 0;
  long rejected = 0;       ///< all reasons (gate, invalid such as no bottom lock, late, other)
  long rejected_gate = 0;  ///< Mahalanobis gate only
  double nis_sum = 0.0;    ///< Σ NIS (rᵀ S⁻¹ r) over every computed innovation, gated ones too
  long nis_dimensions = 0; ///< Σ of their dimensions: nis_sum / nis_dimensions ≈ 1 when consistent
};

/// An operator's request to move the helm to `state` at `time_s` (s from the start of the run).
struct OperatorRequest {
  double time_s = 0.0;
  std::string state;
};
/// What the helm answered (TransitionResult) to an OperatorRequest.
struct OperatorAnswer {
  double time_s = 0.0;
  std::string state;
  bool accepted = false;
  std::string reason;  ///< why refused ("" when accepted)
};

/// What one cycle decided (VehicleLoop::step). The references stay valid until the next step.
struct CycleOutput {
  double time_s = 0.0;
  Vector12 state = Vector12::Zero();     ///< the state guidance and control acted on
  Vector12 setpoint = Vector12::Zero();  ///< the controller's setpoints this cycle
  int mode = 0;                          ///< index into vehicle.control_modes
  /// ok; rejected if an aiding update was rejected since the last cycle; fallback if the IMU is
  /// not healthy (ok without navigation).
  Status nav_status = Status::ok;
  const ControlOutput* control = nullptr;
  const AllocationResult* allocation = nullptr;  ///< commands, servo angles, forces, wrench achieved
  const HelmOutput* helm = nullptr;              ///< nullptr without a helm
  /// The watchdog check that tripped this cycle (a string literal; nullptr: healthy or off).
  const char* health = nullptr;
};

/// A thruster declared failed by the loop (telemetry or set_thruster_health).
struct ThrusterFailure {
  int thruster = -1;
  double time_s = 0.0;  ///< when it was declared failed
  bool reported = false;  ///< set_thruster_health (true) or detected from telemetry (false)
  bool runaway = false;   ///< detected giving far more than asked (false: far less, or reported)
};

class VehicleLoop {
 public:
  /// Throws InputError for a bad control rate, ConfigError for bad sensor specs (navigation on),
  /// and whatever the controller and allocator reject.
  VehicleLoop(const Vehicle& vehicle, VehicleLoopSettings settings = {});

  /// Holds `state` (x y z roll pitch yaw u v w p q r; velocity setpoints 0), resets the controller
  /// and the allocator, starts the allocator's servo angles at `servo_angles_rad` (one per thruster;
  /// empty: where they are), and forgets navigation (a fresh filter, uninitialised). Setup call.
  void reset(const Vector12& state, const Eigen::VectorXd& servo_angles_rad = Eigen::VectorXd());

  /// Lets a helm drive mode and setpoints each cycle (nullptr: apply() only). The helm starts at
  /// the first cycle unless it has started already.
  void set_helm(std::shared_ptr<Helm> helm) noexcept;
  const std::shared_ptr<Helm>& helm() const noexcept { return helm_; }

  // ---- navigation (settings.navigation) ----
  /// Starts the filter at a known pose and velocity with its 1σ (Ekf::initialise).
  void initialise_navigation(const EkfInitialState& initial);
  /// Starts the filter from a GPS fix and an AHRS attitude in `readings` (at the surface), then
  /// fuses the readings' IMU sample, depth and DVL. Throws InputError when either is missing.
  void initialise_navigation(const SensorReadings& readings);
  bool navigation_initialised() const noexcept { return ekf_ && ekf_->initialised(); }
  /// Fuses one poll's readings (predict on the IMU sample, then the aiding updates). Does nothing
  /// before navigation is initialised. noexcept, no allocation.
  void fuse(const SensorReadings& readings) noexcept;

  // ---- vehicle health ----
  /// Thruster telemetry: the force each thruster gives now, N (one per thruster, signed along its
  /// thrust direction). noexcept, no allocation; a wrong size is ignored.
  void report_thrust(const Eigen::VectorXd& forces_N, double time_s) noexcept;
  /// A thruster's health as the vehicle reports it (an ESC fault flag): false stops its use at once.
  /// noexcept; an index out of range is ignored.
  void set_thruster_health(int thruster, bool healthy, double time_s) noexcept;
  /// The motor link is lost (the host heard nothing from the board for its link timeout): the
  /// helm goes to its fail state (the watchdog's first check, "motor link lost"; Helm::fail when the
  /// watchdog is off) and the loop holds thrust at zero for the rest of the run (thrust_stopped), as
  /// the vehicle program holds it until an operator resumes. noexcept; later calls do nothing.
  void motor_link_lost(double time_s) noexcept;
  bool motor_link_was_lost() const noexcept { return link_lost_; }
  /// Thrusters declared failed, in order (at most one entry per thruster while it stays failed).
  const std::vector<ThrusterFailure>& thruster_failures() const noexcept { return failures_; }
  /// The watchdog's trip since reset() or set_helm (the check's reason, or nullptr) and its time.
  /// It trips once: the fail state's own transitions then run their course.
  const char* health_trip() const noexcept { return health_trip_; }
  double health_trip_time_s() const noexcept { return health_trip_time_s_; }
  /// Why all thrust was stopped (nullptr: it was not) and when.
  const char* thrust_stopped() const noexcept { return stopped_reason_; }
  double thrust_stopped_time_s() const noexcept { return stopped_time_s_; }

  // ---- commands from outside the loop ----
  /// Switches mode and sets setpoints now (without a helm these are what the controller tracks).
  /// An out-of-range mode is ignored (validate schedules at setup: check_events).
  void apply(const LoopEvent& event) noexcept;
  /// Operator teleoperation: until `until_s` (s, the loop's time) the controller runs `mode` and
  /// the setpoints of `dofs` are `setpoint`'s, whatever the helm asks (the helm keeps stepping, and
  /// its setpoints take over again after). An out-of-range mode is ignored. noexcept, no allocation.
  void teleoperate(int mode, DofSet dofs, const Vector12& setpoint, double until_s) noexcept;
  void stop_teleoperation() noexcept { teleop_until_s_ = -kInf; }
  bool teleoperating(double time_s) const noexcept { return time_s < teleop_until_s_; }
  /// Operator request to move the helm to `state` (applied at the start of the next cycle).
  /// Refused without a helm.
  TransitionResult request(const std::string& state);
  /// The mission ends once the helm has been in `state` for `after_s` ("" : never).
  void set_mission_end(const std::string& state, double after_s);
  /// True once the helm has been in the end state for end_after_s at `time_s`.
  bool mission_complete(double time_s) const noexcept;

  // ---- the cycle ----
  /// One cycle on the EKF's estimate (navigation on and initialised; otherwise on the last state).
  const CycleOutput& step(double time_s) noexcept;
  /// One cycle on a state given by the caller (DOF order).
  const CycleOutput& step(double time_s, const Vector12& state) noexcept;

  const CycleOutput& output() const noexcept { return out_; }
  Controller& controller() noexcept { return controller_; }
  const Controller& controller() const noexcept { return controller_; }
  Allocator& allocator() noexcept { return allocator_; }
  const Vehicle& vehicle() const noexcept { return vehicle_; }
  const VehicleLoopSettings& settings() const noexcept { return settings_; }
  double period_s() const noexcept { return dt_; }
  const Vector12& setpoint() const noexcept { return setpoint_; }
  /// The navigation filter (nullptr without navigation).
  const Ekf* ekf() const noexcept { return ekf_ ? &*ekf_ : nullptr; }
  const LoopNavigationCounts& navigation_counts() const noexcept { return nav_counts_; }

 private:
  void count(const UpdateResult& r) noexcept;
  void start_filter();

  Vehicle vehicle_;
  VehicleLoopSettings settings_;
  double dt_ = 0.05;
  Controller controller_;
  Allocator allocator_;
  std::shared_ptr<Helm> helm_;
  std::optional<Ekf> ekf_;
  Vector12 setpoint_ = Vector12::Zero();
  BehaviorInput guidance_;
  CycleOutput out_;
  LoopNavigationCounts nav_counts_;
  int cycle_rejections_ = 0;
  HealthWatchdog watchdog_;
  const char* health_trip_ = nullptr;
  double health_trip_time_s_ = kNaN;
  Eigen::VectorXd suspect_since_s_;        ///< per thruster: since when it under- or over-delivers (NaN: not)
  Eigen::VectorXd recent_ask_N_;           ///< per thruster: largest |ask|, decaying (τ = thruster_fault_s)
  double last_thrust_report_s_ = kNaN;
  std::vector<char> declared_failed_;
  std::vector<ThrusterFailure> failures_;  ///< capacity: one per thruster
  AllocationResult stopped_;               ///< the output while thrust is stopped (sized at construction)
  const char* stopped_reason_ = nullptr;
  bool link_lost_ = false;  ///< motor_link_lost since reset()
  double stopped_time_s_ = kNaN;
  std::string end_state_;
  double end_after_s_ = 0.0;
  int teleop_mode_ = -1;
  DofSet teleop_dofs_;
  Vector12 teleop_setpoint_ = Vector12::Zero();
  double teleop_until_s_ = -kInf;
};

/// Checks a schedule against the vehicle: modes index vehicle.control_modes (or −1), times sorted.
/// Throws InputError naming the event.
void check_events(const Vehicle& vehicle, const std::vector<LoopEvent>& events);

/// The filter's horizontal position 1σ the loop gives the helm and the watchdog
/// (BehaviorInput::position_std_m), m: √ of the larger eigenvalue of the 2 × 2 north-east
/// position covariance.
double horizontal_position_std_m(const Ekf& ekf) noexcept;

}  // namespace mvp
