#pragma once
// The vehicle loop against the simulator: the plant-agnostic VehicleLoop (runtime/vehicle_loop.hpp)
// fed by the Simulator and the vehicle's simulated sensors (SensorSuite), with the plant integrated
// at the physics rate, the run logged, and the navigation judged against the truth (NEES). The
// Python `run_mission`, `mvp-gnc sim` and `mvp-gnc step` run on it. Everything runs in C++ with
// workspaces sized at construction; the log is preallocated for the requested duration and filled
// at the control rate (docs/log_format.md lists its columns).
//
// One control cycle at time t (period δt = 1 / control_rate_Hz):
//   1. events of the schedule with time ≤ t are applied (VehicleLoop::apply: mode, setpoints);
//   2. VehicleLoop::step: on the true state (navigation off), or on the EKF's estimate (navigation
//      on: the filter has fused every sensor sample up to t): helm → controller → allocator;
//   3. simulator.set_commands(commands, servo angles); the row is logged (truth, estimate, NEES);
//   4. simulator.step(δt) in RK4 steps of 1 / physics_rate_Hz; with navigation, after each RK4 step
//      the vehicle's sensors (SensorSuite: its imu, dvl, depth, gps, ahrs, usbl, each from its preset
//      and specs) are sampled from the true state and fused (VehicleLoop::fuse).
// Navigation starts at reset() (or at the first run): from the true pose with the stated 1σ
// uncertainty and an initial error drawn from it (initialisation truth), or from the first GPS fix
// and AHRS attitude at the surface (initialisation gps; a start without both is an InputError).
// With a helm (set_helm) the log also holds the helm state, its progress and the owner of each DOF.
// run_mission() runs a mission to its end: operator requests at their times, stopping at the
// mission's end state (VehicleLoop::set_mission_end) or the duration.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mvp/config/mission.hpp"
#include "mvp/config/vehicle.hpp"
#include "mvp/runtime/vehicle_loop.hpp"
#include "mvp/simulation/sensors.hpp"
#include "mvp/simulation/simulator.hpp"

namespace mvp {

/// How the simulated sensors and the filter's start are made (SimulatedLoopSettings::navigation);
/// used when loop.navigation is on.
struct SimulatedNavigationSettings {
  enum class Initialisation : unsigned char {
    truth,  ///< the true pose and velocity plus an error drawn from the stated 1σ (P₀ = those σ²)
    gps,    ///< the first GPS fix and AHRS attitude (Ekf::initialise_from_gps): start at the surface
  };
  Initialisation initialisation = Initialisation::truth;
  std::uint64_t seed = 0;  ///< the sensors' streams (SensorSuite) and the initial error draw
  /// Override the vehicle's sensor presets (empty: the vehicle file's): IMU `mems` / `tactical`,
  /// DVL `a50` / `dvl_0p2`, AHRS `mems` or `none` (drop the AHRS: heading from the gyro alone).
  std::string imu_preset, dvl_preset, ahrs_preset;
  /// false: the sensors' per-run constant errors are set to 0 (DVL scale error, AHRS heading bias,
  /// depth bias, magnetometer hard and soft iron), in the simulated sensors and so in the filter (EkfSettings::from_vehicle reads the
  /// same entries: those states then stay at 0), leaving white noise and the IMU biases.
  bool sensor_constant_errors = true;
  /// 1σ of the initial estimate (initialisation truth): NED position, m; NED velocity, m/s; attitude
  /// error (body axes), rad.
  Vector3 initial_position_std_m = Vector3(0.5, 0.5, 0.1);
  Vector3 initial_velocity_std_m_s = Vector3::Constant(0.05);
  Vector3 initial_attitude_std_rad = Vector3(0.005, 0.005, 0.01);
  /// Seabed the DVL tracks when loop.seabed_depth_m is inf, m (NED z, > 0): 30 m keeps both DVL
  /// presets in bottom lock at survey depths (a50: 0.05–50 m altitude; dvl_0p2: 0.7–90 m).
  double seafloor_depth_m = 30.0;
};

struct SimulatedLoopSettings {
  /// The vehicle loop: control rate, controller, allocator, seabed, navigation on (the EKF fed by
  /// the simulated sensors, the controller on its estimate) or off (on the true state), datum (the
  /// WGS84 origin of the simulator's NED frame).
  VehicleLoopSettings loop{};
  double physics_rate_Hz = kDefaultPhysicsRate_Hz;  ///< ≥ 200 Hz; an integer multiple of the control rate is best
  double thruster_time_constant_s = kDefaultThrusterTimeConstant_s;
  Vector3 current_ned_m_s = Vector3::Zero();
  SimulatedNavigationSettings navigation{};
  /// Keep every sensor reading the filter was fed (SimulatedLoop::recorded_readings): the raw
  /// simulated streams, for replay and calibration. Off by default: the recording grows with the
  /// run (amortised allocation), the loop otherwise allocates nothing per cycle.
  bool record_readings = false;
  /// Faults injected into the plant and the sensors (a mission's simulation.faults): failed
  /// thrusters give no thrust over their window; a sensor's outage drops its samples, an offset
  /// shifts them, before the vehicle loop sees them. The vehicle loop is not told: it finds out
  /// from the thrusters' telemetry (VehicleLoop::report_thrust, every cycle) and the filter's checks.
  /// A motor-link loss window carries nothing either way: the plant keeps the last commands for
  /// the board's channel timeout (mcu::kChannelTimeout_s, then neutral), no telemetry arrives, and
  /// after link_timeout_s without it the loop is told the link is lost (VehicleLoop::motor_link_lost:
  /// the helm's fail state, thrust held at zero from then on, as the vehicle program does).
  MissionFaults faults{};
  /// No thruster telemetry for this long in a motor-link loss: the link is lost, s (the vehicle
  /// program's MotorLinkConfig::link_timeout_s default).
  double link_timeout_s = 0.4;
  /// Plant model error (Monte Carlo campaigns): the simulated body's mass, inertia and displaced
  /// volume (so its trim is kept) are the vehicle's times plant_mass_scale, its linear and quadratic
  /// damping times plant_damping_scale; the vehicle loop (feed-forward, allocator, filter) keeps the
  /// vehicle's nominal model. Each > 0 and finite (an InputError names the field otherwise).
  double plant_mass_scale = 1.0;
  double plant_damping_scale = 1.0;
  /// The simulated sensors' true mountings' departure from the vehicle file's (a mission's
  /// simulation.mount_errors); the filter keeps the file's mountings.
  MountErrors mount_errors{};
};

/// The loop settings a mission's `simulation:` block asks for (its faults too), navigation on (as
/// `mvp-gnc sim` runs it). The mission's end state is set on the loop by SimulatedLoop::run_mission's caller
/// (VehicleLoop::set_mission_end).
SimulatedLoopSettings simulated_loop_settings(const MissionSimulation& simulation);

/// The log: one row per control cycle, column-major arrays (docs/log_format.md).
struct LoopLog {
  int rows = 0;
  int thrusters = 0;
  std::vector<double> time_s;
  std::vector<double> state;          ///< rows × 12, true state
  std::vector<double> setpoint;       ///< rows × 12
  std::vector<int> mode;              ///< rows
  std::vector<double> tau_desired;    ///< rows × 12
  std::vector<double> tau_achieved;   ///< rows × 12
  std::vector<double> force_N;        ///< rows × thrusters (allocated, signed)
  std::vector<double> command;        ///< rows × thrusters
  std::vector<double> servo_rad;      ///< rows × thrusters
  std::vector<double> thrust_actual_N;///< rows × thrusters (the simulator's lagged force)
  std::vector<int> control_status;    ///< rows (Status)
  std::vector<int> allocation_status; ///< rows (Status)
  std::vector<int> helm_state;        ///< rows: helm state index (−1 without a helm)
  std::vector<int> helm_progress;     ///< rows: progress of the helm's leading behavior (−1: none)
  std::vector<int> helm_owner;        ///< rows × 12: owner code per DOF (Helm::owner_code_name)
  // With navigation (source ekf; empty otherwise):
  bool navigation = false;
  std::vector<double> nav_state;      ///< rows × 12: the EKF's estimate the controller used
  std::vector<double> nav_position_std_m;  ///< rows × 3: √diag of the position covariance (NED), m
  std::vector<double> nav_position_nees;   ///< rows: (p̂ − p)ᵀ P_pp⁻¹ (p̂ − p) against the truth
  std::vector<int> nav_status;        ///< rows: ok; rejected if an update was rejected this cycle;
                                      ///< fallback if the IMU was not healthy
  std::vector<int> nav_rejected;      ///< rows: rejected updates since navigation started (all sensors)
  std::vector<int> nav_accepted;      ///< rows: accepted updates since navigation started
};

/// The simulator's settings for a loop's settings: the physics step divides the control period
/// exactly. Throws InputError for a bad control or physics rate.
SimulatorSettings simulated_plant_settings(const SimulatedLoopSettings& settings);
/// The simulated plant: the vehicle with the settings' model error (plant_mass_scale,
/// plant_damping_scale) applied. Throws InputError for a scale that is not > 0 and finite.
Vehicle simulated_plant_vehicle(const Vehicle& vehicle, const SimulatedLoopSettings& settings);
/// The vehicle whose sensors are simulated and whose filter runs: the presets overridden as the
/// navigation settings say (navigation on; the vehicle as it is otherwise).
Vehicle simulated_sensor_vehicle(const Vehicle& vehicle, const SimulatedLoopSettings& settings);
/// The decimal year at which the simulated magnetometer's Earth field is taken (a fixed epoch).
inline constexpr double kSimulatedMagneticEpoch = 2025.0;
/// The sensor models' environment (the Earth's magnetic field at the datum and that epoch
/// included), datum and seed for a loop's settings.
SensorSuiteSettings simulated_sensor_settings(const Vehicle& vehicle, const SimulatedLoopSettings& settings);
/// The filter's start for initialisation truth: the true pose and velocity plus an error drawn
/// from the stated 1σ with the navigation seed (the same draw for the same seed).
EkfInitialState draw_navigation_start(const SimState& truth, const SimulatedNavigationSettings& navigation);

/// Injects a mission's faults (MissionFaults) into a simulated plant and its sensors: a failed
/// thruster gives no thrust over its window, a sensor's outage drops its samples, an offset shifts
/// them. The constructor checks the faults against the vehicle (and, given, the sensor vehicle)
/// and throws InputError naming the fault; the apply calls are noexcept and allocate nothing.
class FaultInjector {
 public:
  FaultInjector(const Vehicle& vehicle, const MissionFaults& faults, const Vehicle* sensor_vehicle);
  /// Fails and restores thrusters as the windows say at the simulator's time.
  void apply_thrusters(Simulator& simulator) noexcept;
  /// Drops or shifts the readings of sensors in a fault window at time_s.
  void apply_sensors(double time_s, SensorReadings& readings) const noexcept;
  /// How long the motor link has been down at time_s, s (in a motor_link window: time since its
  /// start; NaN while the link is up).
  double link_down_for_s(double time_s) const noexcept;

 private:
  MissionFaults faults_;
  double water_density_kg_m3_ = 1025.0;
  std::vector<int> fault_thruster_;  ///< per thruster fault: the thruster's index
  std::vector<char> thruster_down_;  ///< per thruster: failed by a fault now
};

class SimulatedLoop {
 public:
  SimulatedLoop(const Vehicle& vehicle, SimulatedLoopSettings settings = {});

  /// Initial true state (x y z roll pitch yaw u v w p q r); also resets the vehicle loop (setpoints
  /// hold the state) and starts navigation.
  void reset(const Vector12& state);
  /// Runs for duration_s from the current time, applying `events` (sorted by time; times relative
  /// to the start of this run). The log holds one row per control cycle of this run. Setup call:
  /// sizes the log, then runs allocation-free.
  const LoopLog& run(double duration_s, const std::vector<LoopEvent>& events);
  /// Runs the helm's mission for up to duration_s in chunks of chunk_s: each request is made at the
  /// first chunk boundary at or after its time (a chunk ends at the cycle nearest a pending
  /// request), and the run stops at the first boundary at which VehicleLoop::mission_complete.
  /// The log holds every row of the mission; operator_answers() the helm's answers.
  const LoopLog& run_mission(double duration_s, std::vector<OperatorRequest> requests = {},
                             double chunk_s = 10.0);
  const std::vector<OperatorAnswer>& operator_answers() const noexcept { return answers_; }

  /// With settings.record_readings: every poll that delivered a sample since reset(), in order,
  /// and for each the control cycle (counted from reset(), from 0) it was fused before.
  const std::vector<SensorReadings>& recorded_readings() const noexcept { return recorded_; }
  const std::vector<int>& recorded_cycles() const noexcept { return recorded_cycle_; }
  /// The filter's start at the last reset() with initialisation truth (the drawn initial estimate).
  const EkfInitialState& navigation_start() const noexcept { return nav_start_; }
  /// Lets a helm drive mode and setpoints each cycle (VehicleLoop::set_helm).
  void set_helm(std::shared_ptr<Helm> helm) noexcept { loop_.set_helm(std::move(helm)); }
  const std::shared_ptr<Helm>& helm() const noexcept { return loop_.helm(); }
  VehicleLoop& vehicle_loop() noexcept { return loop_; }
  const VehicleLoop& vehicle_loop() const noexcept { return loop_; }
  Simulator& simulator() noexcept { return simulator_; }
  Controller& controller() noexcept { return loop_.controller(); }
  Allocator& allocator() noexcept { return loop_.allocator(); }
  const Vehicle& vehicle() const noexcept { return vehicle_; }
  const SimulatedLoopSettings& settings() const noexcept { return settings_; }
  const LoopLog& log() const noexcept { return log_; }
  /// The navigation filter and sensors (nullptr without navigation).
  const Ekf* ekf() const noexcept { return loop_.ekf(); }
  const SensorSuite* sensors() const noexcept { return sensors_ ? &*sensors_ : nullptr; }
  const LoopNavigationCounts& navigation_counts() const noexcept { return loop_.navigation_counts(); }
  /// The vehicle the sensors and the filter are built from (the presets overridden as the
  /// settings say).
  const Vehicle& sensor_vehicle() const noexcept { return sensor_vehicle_; }

 private:
  Vehicle vehicle_;
  SimulatedLoopSettings settings_;
  Vehicle sensor_vehicle_;
  Simulator simulator_;
  VehicleLoop loop_;
  FaultInjector faults_;
  std::optional<SensorSuite> sensors_;
  SensorReadings readings_;
  LoopLog log_;
  int log_capacity_ = 0;  ///< rows the log's arrays hold
  std::vector<OperatorAnswer> answers_;
  std::vector<SensorReadings> recorded_;
  std::vector<int> recorded_cycle_;
  int cycles_since_reset_ = 0;
  EkfInitialState nav_start_;
  Eigen::VectorXd zero_commands_;  ///< the board's neutral after its channel timeout (sized at construction)
  Eigen::VectorXd hold_servos_;    ///< NaN per thruster: every servo holds where it is
  int physics_steps_ = 1;       ///< RK4 steps per control cycle
  double physics_dt_s_ = 0.001;

  bool navigation() const noexcept { return settings_.loop.navigation; }
  void start_sensors();
  void start_navigation();
  /// Samples the sensors at the simulator's time and fuses them (noexcept, no allocation).
  void navigate() noexcept;
  void begin_log(int capacity_rows);
  void end_log();
  /// Appends `rows` control cycles to the log (noexcept, no allocation within the capacity).
  void run_rows(int rows, const std::vector<LoopEvent>& events) noexcept;
};

}  // namespace mvp
