"""
Runtime: the simulated closed loop (sensors, EKF, helm, controller, allocation, simulator in C++).
"""
from __future__ import annotations
import mvp_gnc._core.config
import mvp_gnc._core.guidance
import numpy
import numpy.typing
import typing
__all__: list[str] = ['SIMULATED_MAGNETIC_EPOCH', 'SimulatedLoop']
class SimulatedLoop:
    """
    The vehicle loop against the simulator, in C++: the vehicle's GNC loop (navigation → helm →
    controller → allocator, runtime/vehicle_loop.hpp) fed by the simulated plant and sensors, at
    control_rate_Hz, with the plant integrated at physics_rate_Hz (RK4). Use mvp_gnc.sim and
    mvp_gnc.missions for the Python face.
    """
    def __init__(self, vehicle: mvp_gnc._core.config.Vehicle, control_rate_Hz: typing.SupportsFloat | typing.SupportsIndex = 20.0, physics_rate_Hz: typing.SupportsFloat | typing.SupportsIndex = 1000.0, thruster_time_constant_s: typing.SupportsFloat | typing.SupportsIndex = 0.05, current_ned_m_s: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), restoring_feedforward: bool = True, seabed_depth_m: typing.SupportsFloat | typing.SupportsIndex = ..., navigation: str = 'truth', nav_seed: typing.SupportsInt | typing.SupportsIndex = 0, nav_initialisation: str = 'truth', imu_preset: str = '', dvl_preset: str = '', ahrs_preset: str = '', initial_position_std_m: numpy.typing.ArrayLike = (0.5, 0.5, 0.1), initial_velocity_std_m_s: numpy.typing.ArrayLike = (0.05, 0.05, 0.05), initial_attitude_std_rad: numpy.typing.ArrayLike = (0.005, 0.005, 0.01), nav_seafloor_depth_m: typing.SupportsFloat | typing.SupportsIndex = 30.0, sensor_constant_errors: bool = True, faults: mvp_gnc._core.guidance.MissionFaults = ..., plant_mass_scale: typing.SupportsFloat | typing.SupportsIndex = 1.0, plant_damping_scale: typing.SupportsFloat | typing.SupportsIndex = 1.0, mount_errors: mvp_gnc._core.guidance.MountErrors = ..., record_readings: bool = False) -> None:
        """
        The vehicle's loop (navigation, helm, controller, allocator) against the simulator.
        
        Parameters
        ----------
        vehicle : Vehicle
            From load_vehicle().
        control_rate_Hz, physics_rate_Hz : float
            Loop and plant rates, Hz.
        thruster_time_constant_s : float
            First-order lag of the thrusters, s.
        current_ned_m_s : array_like, shape (3,)
            Ocean current, NED m/s.
        restoring_feedforward : bool
            Add g(η) to the PID outputs.
        seabed_depth_m : float
            Flat seabed depth, m (inf: none).
        navigation : {'truth', 'ekf'}
            The controller sees the true state, or the EKF's estimate fed by the vehicle's simulated
            sensors (streams seeded by nav_seed).
        nav_seed : int
            Seed of the sensor noise.
        nav_initialisation : {'truth', 'gps'}
            'truth': the true pose plus an error drawn from initial_*_std (NED m, NED m/s, rad); 'gps':
            first GPS fix + AHRS attitude (the vehicle must start at the surface).
        imu_preset, dvl_preset, ahrs_preset : str
            Override the vehicle's sensor presets ('' keeps them; ahrs 'none' drops the AHRS).
        initial_position_std_m, initial_velocity_std_m_s, initial_attitude_std_rad : array_like, shape (3,)
            Initial estimate errors (NED m, NED m/s, rad).
        nav_seafloor_depth_m : float
            The DVL's seabed when seabed_depth_m is inf, m.
        sensor_constant_errors : bool
            False zeroes the DVL scale error, AHRS heading bias and depth bias.
        faults : MissionFaults
            Injected into the plant and sensors; the loop detects a failed thruster from its telemetry.
        plant_mass_scale, plant_damping_scale : float
            The plant's model error (> 0): mass, inertia and volume (trim kept) / damping times these;
            the loop keeps the nominal model.
        mount_errors : MountErrors
            The simulated sensors' true mountings (the filter keeps the file's).
        record_readings : bool
            Keep every raw sensor sample the filter was fed (recorded_readings()).
        """
    def recorded_readings(self) -> dict:
        """
        The raw sensor streams of the run since reset() (record_readings=True), each sensor's
        samples at its own times in its own frame, as {stream: {column: array}}: imu (time_s, gyro (n, 3)
        rad/s, accel (n, 3) m/s², IMU frame); dvl (time_s, velocity (n, 3) m/s DVL frame, valid (n,) bool:
        bottom lock and every axis valid, std (n, 3) m/s); depth (time_s, pressure_Pa, std_Pa); gps
        (time_s, lat_deg, lon_deg, alt_m, horizontal_std_m, vertical_std_m; fixes only); ahrs (time_s, rpy
        (n, 3) rad of the AHRS frame, std (n, 3)); usbl (time_s, position (n, 3) NED m, std_m);
        magnetometer (time_s, field (n, 3) T in its frame, std_T). time_s is
        each sample's stamp (a DVL time offset included), s.
        
        Returns
        -------
        dict of str to dict of str to numpy.ndarray
            {stream: {column: array}} as above.
        """
    def reset(self, state: numpy.typing.ArrayLike) -> None:
        """
        Start again from a true state (the setpoints hold it).
        
        Parameters
        ----------
        state : array_like, shape (12,)
            DOF order: NED pose (m, ZYX Euler rad), body velocities (m/s, rad/s).
        """
    def run(self, duration_s: typing.SupportsFloat | typing.SupportsIndex, events: list = []) -> dict:
        """
        Run the loop on an event schedule.
        
        Parameters
        ----------
        duration_s : float
            Simulated time, s.
        events : list of (float, int, dict)
            (time_s from the run's start, mode index or -1, {dof: setpoint}).
        
        Returns
        -------
        dict of str to numpy.ndarray
            The log, one row per control cycle.
        """
    def run_mission(self, duration_s: typing.SupportsFloat | typing.SupportsIndex, operator: typing.Any = [], chunk_s: typing.SupportsFloat | typing.SupportsIndex = 10.0, end_state: str = '', end_after_s: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> tuple[dict, list]:
        """
        Runs the helm's mission (set_helm first).
        
        Parameters
        ----------
        duration_s : float
            Longest run, s.
        operator : list of (float, str)
            (time_s, state) requests, made at the first chunk boundary at or after their time (a chunk
            ends at the cycle nearest a pending request).
        chunk_s : float
            The run stops at the first chunk boundary (every chunk_s, s) at which the helm has been in
            end_state for end_after_s.
        end_state : str
            '' : never stop early.
        end_after_s : float
            s.
        
        Returns
        -------
        tuple of (dict, list)
            The log (numpy arrays per control cycle) and the answers [{time_s, state, accepted, reason}].
        """
    def set_helm(self, helm: mvp_gnc._core.guidance.Helm) -> None:
        """
        Let a Helm drive mode and setpoints each cycle.
        
        Parameters
        ----------
        helm : Helm or None
            None: the event schedule only.
        """
    @property
    def datum(self) -> tuple[float, float, float]:
        """
        (lat_deg, lon_deg, h_m): the WGS84 origin of the simulator's NED frame (the GPS fixes' datum).
        """
    @property
    def health(self) -> dict:
        """
        The vehicle loop's health: trip (the watchdog check that moved the helm to its fail state, or None), trip_time_s (None without a trip), thruster_failures [{thruster, time_s, how: detected|reported, evidence}], and thrust_stopped (why all thrust was stopped after a failure, or None) with its time.
        """
    @property
    def helm(self) -> mvp_gnc._core.guidance.Helm:
        ...
    @property
    def navigation_counts(self) -> dict:
        """
        Navigation counters since it started: imu_samples, predict_failed, accepted, rejected, nis_sum and nis_dimensions (sum of NIS and of the update dimensions over every computed innovation, gated ones too), nis_mean = their ratio (~1 when consistent) and per-sensor EKF health ('sensors'); empty counts without navigation.
        """
    @property
    def time_s(self) -> float:
        ...
SIMULATED_MAGNETIC_EPOCH: float = 2025.0
