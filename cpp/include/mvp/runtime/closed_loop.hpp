#pragma once
// The fixed-rate vehicle loop against the simulator: controller (PID per mode) → allocator (QP) →
// thrust curves → simulator, at a control rate, with the plant integrated at the physics rate.
// Everything runs in C++ with workspaces sized at construction; the log is preallocated for the
// requested duration and filled at the control rate (docs/log_format.md lists its columns).
//
// One control cycle at time t (period δt = 1 / control_rate_Hz):
//   1. events of the schedule with time ≤ t are applied (mode switch, setpoint change);
//   2. state = simulator.dof_state() (the true state), or with navigation (settings.navigation,
//      source ekf) the EKF's estimate ekf.state12(): the filter has fused every sensor sample up to t;
//   3. τ* = controller.step(state, δt);  result = allocator.allocate(τ*, mode DOFs, attitude, δt);
//   4. controller.feedback(result.wrench_achieved)  (anti-windup from what was achieved);
//   5. simulator.set_commands(result.commands, result.servo_angles_rad); the row is logged;
//   6. simulator.step(δt) in RK4 steps of 1 / physics_rate_Hz; with navigation, after each RK4 step
//      the vehicle's sensors (SensorSuite: its imu, dvl, depth, gps, ahrs, usbl, each from its preset
//      and specs) are sampled from the true state and fed to the EKF (predict on each IMU sample,
//      then the aiding updates; rejections are counted and logged, never fatal).
// Navigation starts at reset() (or at the first run): from the true pose with the stated 1σ
// uncertainty and an initial error drawn from it (initialisation truth), or from the first GPS fix
// and AHRS attitude at the surface (initialisation gps; a start without both is an InputError).
// With a helm (set_helm), step 2 is followed by helm.step(state, t, δt): the helm's mode and its
// setpoints on the mode's DOFs replace those of the schedule for that cycle (guidance/helm.hpp);
// the log then also holds the helm state, its progress and the owner of each DOF.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mvp/allocation/allocator.hpp"
#include "mvp/config/vehicle.hpp"
#include "mvp/control/controller.hpp"
#include "mvp/guidance/helm.hpp"
#include "mvp/navigation/ekf.hpp"
#include "mvp/simulation/sensors.hpp"
#include "mvp/simulation/simulator.hpp"

namespace mvp {

/// Where the controller's (and helm's) state comes from.
enum class NavSource : unsigned char { truth, ekf };
/// How the EKF starts.
enum class NavInitialisation : unsigned char {
  truth,  ///< the true pose and velocity plus an error drawn from the stated 1σ (P₀ = those σ²)
  gps,    ///< the first GPS fix and AHRS attitude (Ekf::initialise_from_gps): start at the surface
};

/// Navigation in the loop (ClosedLoopSettings::navigation).
struct LoopNavigationSettings {
  NavSource source = NavSource::truth;
  NavInitialisation initialisation = NavInitialisation::truth;
  std::uint64_t seed = 0;  ///< the sensors' streams (SensorSuite) and the initial error draw
  /// Override the vehicle's sensor presets (empty: the vehicle file's): IMU `mems` / `tactical`,
  /// DVL `a50` / `dvl_0p2`, AHRS `mems` or `none` (drop the AHRS: heading from the gyro alone).
  std::string imu_preset, dvl_preset, ahrs_preset;
  /// false: the sensors' per-run constant errors are set to 0 (DVL scale error, AHRS heading bias,
  /// depth bias), in the simulated sensors and so in the filter (EkfSettings::from_vehicle reads the
  /// same entries: those states then stay at 0), leaving white noise and the IMU biases.
  bool sensor_constant_errors = true;
  /// 1σ of the initial estimate (initialisation truth): NED position, m; NED velocity, m/s; attitude
  /// error (body axes), rad.
  Vector3 initial_position_std_m = Vector3(0.5, 0.5, 0.1);
  Vector3 initial_velocity_std_m_s = Vector3::Constant(0.05);
  Vector3 initial_attitude_std_rad = Vector3(0.005, 0.005, 0.01);
  /// Seabed the DVL tracks when the loop's seabed_depth_m is inf, m (NED z, > 0): 30 m keeps both DVL
  /// presets in bottom lock at survey depths (a50: 0.05–50 m altitude; dvl_0p2: 0.7–90 m).
  double seafloor_depth_m = 30.0;
  GeodeticPosition datum{55.7, 12.6, 0.0};  ///< WGS84 origin of the simulator's NED frame
};

struct ClosedLoopSettings {
  double control_rate_Hz = 20.0;   ///< 10 … 100 Hz typical
  double physics_rate_Hz = 1000.0; ///< ≥ 200 Hz; an integer multiple of the control rate is best
  double thruster_time_constant_s = 0.05;
  Vector3 current_ned_m_s = Vector3::Zero();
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
  LoopNavigationSettings navigation{};
};

/// A change at a given time: switch to a mode (index into vehicle.control_modes, −1 keeps it) and
/// set the setpoint of some DOFs (the others keep theirs).
struct LoopEvent {
  double time_s = 0.0;
  int mode = -1;
  DofSet dofs;                          ///< which entries of `setpoint` to apply
  Vector12 setpoint = Vector12::Zero();
};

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

/// Navigation counters of a loop (ClosedLoop::navigation_counts), since navigation started.
struct LoopNavigationCounts {
  long imu_samples = 0;
  long predict_failed = 0;
  long accepted = 0;
  long rejected = 0;       ///< all reasons (gate, invalid such as no bottom lock, late, other)
  long rejected_gate = 0;  ///< Mahalanobis gate only
  double nis_sum = 0.0;    ///< Σ NIS (rᵀ S⁻¹ r) over every computed innovation, gated ones too
  long nis_dimensions = 0; ///< Σ of their dimensions: nis_sum / nis_dimensions ≈ 1 when consistent
};

class ClosedLoop {
 public:
  ClosedLoop(const Vehicle& vehicle, ClosedLoopSettings settings = {});

  /// Initial true state (x y z roll pitch yaw u v w p q r); also resets controller and allocator.
  void reset(const Vector12& state);
  /// Runs for duration_s from the current time, applying `events` (sorted by time; times relative
  /// to the start of this run). The log holds one row per control cycle of this run. Setup call:
  /// sizes the log, then runs allocation-free.
  const LoopLog& run(double duration_s, const std::vector<LoopEvent>& events);

  /// Lets a helm drive mode and setpoints each cycle (nullptr: the event schedule only). The helm
  /// starts at the first cycle of the next run unless it has started already.
  void set_helm(std::shared_ptr<Helm> helm) noexcept { helm_ = std::move(helm); }
  const std::shared_ptr<Helm>& helm() const noexcept { return helm_; }
  Simulator& simulator() noexcept { return simulator_; }
  Controller& controller() noexcept { return controller_; }
  Allocator& allocator() noexcept { return allocator_; }
  const Vehicle& vehicle() const noexcept { return vehicle_; }
  const ClosedLoopSettings& settings() const noexcept { return settings_; }
  const LoopLog& log() const noexcept { return log_; }
  /// The navigation filter and sensors (nullptr without navigation, or before it started).
  const Ekf* ekf() const noexcept { return ekf_ ? &*ekf_ : nullptr; }
  const SensorSuite* sensors() const noexcept { return sensors_ ? &*sensors_ : nullptr; }
  const LoopNavigationCounts& navigation_counts() const noexcept { return nav_counts_; }
  /// The vehicle the sensors are built from (the presets overridden as the settings say).
  const Vehicle& sensor_vehicle() const noexcept { return sensor_vehicle_; }

 private:
  Vehicle vehicle_;
  ClosedLoopSettings settings_;
  Simulator simulator_;
  Controller controller_;
  Allocator allocator_;
  Vector12 setpoint_ = Vector12::Zero();
  LoopLog log_;
  std::shared_ptr<Helm> helm_;
  // navigation
  Vehicle sensor_vehicle_;
  std::optional<SensorSuite> sensors_;
  std::optional<Ekf> ekf_;
  SensorReadings readings_;
  LoopNavigationCounts nav_counts_;
  int cycle_rejections_ = 0;

  int physics_steps_ = 1;       ///< RK4 steps per control cycle
  double physics_dt_s_ = 0.001;
  void start_navigation_models();
  void start_navigation();
  /// Samples the sensors at the simulator's time and fuses them (noexcept, no allocation).
  void navigate() noexcept;
  void count(const UpdateResult& r) noexcept;
};

}  // namespace mvp
