"""
Simulation: 6-DOF vehicle simulator, sensor models (IMU, DVL, depth, AHRS, GPS, USBL, magnetometer) and faults.
"""
from __future__ import annotations
import mvp_gnc._core.config
import mvp_gnc._core.core
import numpy
import numpy.typing
import typing
__all__: list[str] = ['AhrsModel', 'AhrsSettings', 'DepthModel', 'DepthSettings', 'DvlModel', 'DvlSettings', 'GpsModel', 'GpsSettings', 'ImuModel', 'ImuSettings', 'MagnetometerSettings', 'SensorEnvironment', 'SimState', 'Simulator', 'SimulatorSettings', 'UsblModel', 'UsblSettings', 'ahrs_settings', 'default_magnetic_field', 'depth_settings', 'dvl_settings', 'earth_magnetic_field', 'given_magnetic_field', 'gps_settings', 'imu_settings', 'magnetic_model_field', 'magnetometer_settings', 'sensor_truth', 'usbl_settings']
class SimulatorSettings:
    """
    Settings of the simulator.
    """
    def __init__(self, dt: typing.SupportsFloat | typing.SupportsIndex = 0.001, thruster_time_constant: typing.SupportsFloat | typing.SupportsIndex = 0.05, current: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), seed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    @property
    def current_ned_m_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) ocean current, NED, m/s.
        """
    @current_ned_m_s.setter
    def current_ned_m_s(self, arg1: typing.Any) -> None:
        ...
    @property
    def dt_s(self) -> float:
        """
        RK4 step, s (> 0).
        """
    @dt_s.setter
    def dt_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        ...
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def thruster_time_constant_s(self) -> float:
        """
        First-order lag on thruster force, s (0: instantaneous).
        """
    @thruster_time_constant_s.setter
    def thruster_time_constant_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SimState:
    """
    Simulator state: everything needed to restart a run.
    """
    def __repr__(self) -> str:
        ...
    @property
    def position_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) CG position, NED, m.
        """
    @property
    def quaternion_wxyz(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        (4,) orientation body → NED, (w, x, y, z).
        """
    @property
    def servo_angles_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (N,) actual servo angles, rad (0 for fixed thrusters).
        """
    @property
    def thruster_forces_N(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (N,) actual (lagged) thruster forces, N.
        """
    @property
    def time_s(self) -> float:
        ...
    @property
    def velocity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 1]"]:
        """
        (6,) ν = (u v w p q r), body frame, relative to the ground.
        """
class Simulator:
    """
    6-DOF AUV simulator after Fossen: M ν̇ + C(ν)ν + D(ν_r)ν_r + g(η) = τ with rigid-body and added-mass
    Coriolis (Munk moment), linear + quadratic damping and added-mass terms on the velocity relative to the
    ocean current, weight at the CG and buoyancy at the CB scaled by the hull's submerged fraction at the
    surface; thrusters with a first-order lag on the thrust-curve force, rate- and angle-limited servos,
    failure injection; fixed-step RK4. World NED, body FRD about the CG, SI units, radians. The equations
    are in cpp/include/mvp/simulation/simulator.hpp.
    """
    @typing.overload
    def __init__(self, vehicle: mvp_gnc._core.config.Vehicle, dt: typing.SupportsFloat | typing.SupportsIndex = 0.001, thruster_time_constant: typing.SupportsFloat | typing.SupportsIndex = 0.05, current: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), seed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        """
        A plant for a vehicle.
        
        Parameters
        ----------
        vehicle : Vehicle
            From load_vehicle().
        dt : float
            RK4 step, s.
        thruster_time_constant : float
            First-order lag of the thrusters, s.
        current : array_like, shape (3,)
            Ocean current, NED m/s.
        seed : int
            Seed of the plant's random draws.
        """
    @typing.overload
    def __init__(self, vehicle: mvp_gnc._core.config.Vehicle, settings: SimulatorSettings) -> None:
        """
        A plant for a vehicle, from settings.
        
        Parameters
        ----------
        vehicle : Vehicle
            From load_vehicle().
        settings : SimulatorSettings
            dt_s, thruster_time_constant_s, current_ned_m_s, seed, ...
        """
    def reset(self, dof_state: typing.Any = None) -> None:
        """
        Start again: forces 0, servos 0, t = 0.
        
        Parameters
        ----------
        dof_state : array_like, shape (12,), optional
            x y z roll pitch yaw (NED m, ZYX Euler rad) u v w p q r (body m/s, rad/s); None: at rest at
            the origin.
        """
    def set_commands(self, commands: numpy.typing.ArrayLike, servo_setpoints: numpy.typing.ArrayLike = None) -> mvp_gnc._core.core.Status:
        """
        Set the thruster commands and servo setpoints.
        
        Parameters
        ----------
        commands : array_like, shape (N,)
            Per thruster, normalised, through its thrust curve; NaN stops a thruster.
        servo_setpoints : array_like, shape (N,), optional
            rad (ignored for fixed thrusters; NaN holds a servo); None keeps the current setpoints.
        
        Returns
        -------
        Status
            ok; saturated when values were clamped to their range; fallback for NaN entries.
        """
    def set_current(self, current: numpy.typing.ArrayLike) -> None:
        """
        Set the ocean current.
        
        Parameters
        ----------
        current : array_like, shape (3,)
            World frame (NED), m/s.
        """
    def set_state(self, state: SimState) -> None:
        """
        Restore a state.
        
        Parameters
        ----------
        state : SimState
            Taken from the ``state`` property earlier.
        """
    def set_thruster_failed(self, thruster: typing.Any, failed: bool = True) -> None:
        """
        Fail (zero force at once) or restore a thruster.
        
        Parameters
        ----------
        thruster : str or int
            Name or index.
        failed : bool
            True: failed; False: restored.
        """
    def step(self, duration: typing.SupportsFloat | typing.SupportsIndex) -> mvp_gnc._core.core.Status:
        """
        Advance the plant in RK4 steps of dt (the last shortened).
        
        Parameters
        ----------
        duration : float
            Simulated time to advance, s.
        
        Returns
        -------
        Status
            ok; fallback (state unchanged) on a negative or non-finite duration.
        """
    def thruster_failed(self, thruster: typing.Any) -> bool:
        """
        Whether a thruster is failed.
        
        Parameters
        ----------
        thruster : str or int
            Name or index.
        
        Returns
        -------
        bool
        """
    @property
    def acceleration(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 1]"]:
        """
        (6,) ν̇ at the current state.
        """
    @property
    def current(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) ocean current, NED, m/s.
        """
    @current.setter
    def current(self, arg1: typing.Any) -> None:
        ...
    @property
    def dof_state(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        (12,) x y z roll pitch yaw u v w p q r.
        """
    @property
    def dt(self) -> float:
        ...
    @property
    def energy(self) -> float:
        """
        ½νᵀMν − W z + B₀ Φ(z_b), J.
        """
    @property
    def mass_matrix(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 6]"]:
        """
        (6, 6) M = M_RB + M_A.
        """
    @property
    def num_thrusters(self) -> int:
        ...
    @property
    def restoring_wrench_body(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 1]"]:
        """
        (6,) body-frame restoring wrench −g(η) (weight and buoyancy).
        """
    @property
    def state(self) -> SimState:
        """
        SimState (a copy).
        """
    @property
    def submerged_fraction(self) -> float:
        ...
    @property
    def target_forces_N(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def thrust_wrench_body(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 1]"]:
        """
        (6,) body-frame wrench of the actual thruster forces (N, N·m).
        """
    @property
    def thruster_names(self) -> list[str]:
        ...
    @property
    def time(self) -> float:
        """
        Simulated time, s.
        """
class SensorEnvironment:
    """
    What the sensors know of the world.
    """
    def __init__(self, seafloor_depth_m: typing.SupportsFloat | typing.SupportsIndex = 100.0, water_density_kg_m3: typing.SupportsFloat | typing.SupportsIndex = 1025.0, atmospheric_pressure_Pa: typing.SupportsFloat | typing.SupportsIndex = 101325.0) -> None:
        ...
    @property
    def atmospheric_pressure_Pa(self) -> float:
        """
        Pa.
        """
    @atmospheric_pressure_Pa.setter
    def atmospheric_pressure_Pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def seafloor_depth_m(self) -> float:
        """
        Flat seafloor, NED z, m.
        """
    @seafloor_depth_m.setter
    def seafloor_depth_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def usbl_transceiver_ned_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) topside USBL transceiver, NED, m.
        """
    @usbl_transceiver_ned_m.setter
    def usbl_transceiver_ned_m(self, arg1: typing.Any) -> None:
        ...
    @property
    def water_density_kg_m3(self) -> float:
        """
        kg/m³.
        """
    @water_density_kg_m3.setter
    def water_density_kg_m3(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ImuSettings:
    """
    IMU model settings (1σ figures; densities per √Hz). ImuSettings(**fields) or ImuSettings.preset(name)
    with name `mems` (Xsens MTi-630 class) or `tactical` (Honeywell HG1700 class). Sources:
    docs/navigation_sensors.md.
    """
    @staticmethod
    def preset(name: str) -> ImuSettings:
        ...
    def __init__(self, **kwargs) -> None:
        ...
    @property
    def accel_bias_instability_m_s2(self) -> float:
        """
        Gauss–Markov σ, m/s².
        """
    @accel_bias_instability_m_s2.setter
    def accel_bias_instability_m_s2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def accel_bias_time_constant_s(self) -> float:
        """
        Gauss–Markov τ, s.
        """
    @accel_bias_time_constant_s.setter
    def accel_bias_time_constant_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def accel_noise_m_s2_sqrtHz(self) -> float:
        """
        Velocity random walk, m/s²/√Hz.
        """
    @accel_noise_m_s2_sqrtHz.setter
    def accel_noise_m_s2_sqrtHz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def accel_turn_on_bias_m_s2(self) -> float:
        """
        1σ constant per run, m/s².
        """
    @accel_turn_on_bias_m_s2.setter
    def accel_turn_on_bias_m_s2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gyro_bias_instability_rad_s(self) -> float:
        """
        Gauss–Markov σ, rad/s.
        """
    @gyro_bias_instability_rad_s.setter
    def gyro_bias_instability_rad_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gyro_bias_time_constant_s(self) -> float:
        """
        Gauss–Markov τ, s.
        """
    @gyro_bias_time_constant_s.setter
    def gyro_bias_time_constant_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gyro_noise_rad_s_sqrtHz(self) -> float:
        """
        Angle random walk, rad/s/√Hz.
        """
    @gyro_noise_rad_s_sqrtHz.setter
    def gyro_noise_rad_s_sqrtHz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gyro_turn_on_bias_rad_s(self) -> float:
        """
        1σ constant per run, rad/s.
        """
    @gyro_turn_on_bias_rad_s.setter
    def gyro_turn_on_bias_rad_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mount(self) -> mvp_gnc._core.config.Pose:
        """
        Pose in the body frame.
        """
    @property
    def mount_position_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) sensor origin in the body frame (FRD, about the CG), m.
        """
    @mount_position_m.setter
    def mount_position_m(self, arg1: typing.Any) -> None:
        ...
    @property
    def mount_rpy_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) ZYX roll, pitch, yaw of the sensor frame in the body frame, rad.
        """
    @mount_rpy_rad.setter
    def mount_rpy_rad(self, arg1: typing.Any) -> None:
        ...
    @property
    def rate_Hz(self) -> float:
        """
        Sample rate, Hz.
        """
    @rate_Hz.setter
    def rate_Hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class DvlSettings:
    """
    DVL model settings. DvlSettings(**fields) or DvlSettings.preset(name) with name `a50` (Water Linked
    A50, ±1.01 % long-term) or `dvl_0p2` (0.2 %-class, Teledyne RDI Workhorse Navigator 600 kHz).
    """
    @staticmethod
    def preset(name: str) -> DvlSettings:
        ...
    def __init__(self, **kwargs) -> None:
        ...
    @property
    def dropout_probability(self) -> float:
        """
        Per ping, in [0, 1).
        """
    @dropout_probability.setter
    def dropout_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_altitude_m(self) -> float:
        """
        Bottom lock lost above, m.
        """
    @max_altitude_m.setter
    def max_altitude_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_altitude_m(self) -> float:
        """
        Bottom lock lost below, m.
        """
    @min_altitude_m.setter
    def min_altitude_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mount(self) -> mvp_gnc._core.config.Pose:
        """
        Pose in the body frame.
        """
    @property
    def mount_position_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) sensor origin in the body frame (FRD, about the CG), m.
        """
    @mount_position_m.setter
    def mount_position_m(self, arg1: typing.Any) -> None:
        ...
    @property
    def mount_rpy_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) ZYX roll, pitch, yaw of the sensor frame in the body frame, rad.
        """
    @mount_rpy_rad.setter
    def mount_rpy_rad(self, arg1: typing.Any) -> None:
        ...
    @property
    def rate_Hz(self) -> float:
        """
        Ping rate, Hz.
        """
    @rate_Hz.setter
    def rate_Hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def scale_error(self) -> float:
        """
        1σ scale-factor error (0.01 = 1 %).
        """
    @scale_error.setter
    def scale_error(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def velocity_noise_m_s(self) -> float:
        """
        Per-axis 1σ, m/s.
        """
    @velocity_noise_m_s.setter
    def velocity_noise_m_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class DepthSettings:
    """
    Pressure-depth sensor settings.
    """
    def __init__(self, **kwargs) -> None:
        ...
    @property
    def bias_m(self) -> float:
        """
        1σ constant offset per run, m.
        """
    @bias_m.setter
    def bias_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mount(self) -> mvp_gnc._core.config.Pose:
        """
        Pose in the body frame.
        """
    @property
    def mount_position_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) sensor origin in the body frame (FRD, about the CG), m.
        """
    @mount_position_m.setter
    def mount_position_m(self, arg1: typing.Any) -> None:
        ...
    @property
    def mount_rpy_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) ZYX roll, pitch, yaw of the sensor frame in the body frame, rad.
        """
    @mount_rpy_rad.setter
    def mount_rpy_rad(self, arg1: typing.Any) -> None:
        ...
    @property
    def noise_m(self) -> float:
        """
        1σ white noise, m.
        """
    @noise_m.setter
    def noise_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rate_Hz(self) -> float:
        """
        Hz.
        """
    @rate_Hz.setter
    def rate_Hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class GpsSettings:
    """
    GPS settings: a fix only while the antenna is at the surface.
    """
    def __init__(self, **kwargs) -> None:
        ...
    @property
    def horizontal_noise_m(self) -> float:
        """
        1σ per horizontal axis, m.
        """
    @horizontal_noise_m.setter
    def horizontal_noise_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_depth_m(self) -> float:
        """
        Fix only while antenna NED z ≤ this, m.
        """
    @max_depth_m.setter
    def max_depth_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mount(self) -> mvp_gnc._core.config.Pose:
        """
        Pose in the body frame.
        """
    @property
    def mount_position_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) sensor origin in the body frame (FRD, about the CG), m.
        """
    @mount_position_m.setter
    def mount_position_m(self, arg1: typing.Any) -> None:
        ...
    @property
    def mount_rpy_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) ZYX roll, pitch, yaw of the sensor frame in the body frame, rad.
        """
    @mount_rpy_rad.setter
    def mount_rpy_rad(self, arg1: typing.Any) -> None:
        ...
    @property
    def rate_Hz(self) -> float:
        """
        Hz.
        """
    @rate_Hz.setter
    def rate_Hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def vertical_noise_m(self) -> float:
        """
        1σ, m.
        """
    @vertical_noise_m.setter
    def vertical_noise_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class AhrsSettings:
    """
    AHRS settings; AhrsSettings.preset('mems'): 1° magnetic heading.
    """
    @staticmethod
    def preset(name: str) -> AhrsSettings:
        ...
    def __init__(self, **kwargs) -> None:
        ...
    @property
    def attitude_noise_rad(self) -> float:
        """
        1σ white on roll and pitch, rad.
        """
    @attitude_noise_rad.setter
    def attitude_noise_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def heading_bias_rad(self) -> float:
        """
        1σ constant per run, rad.
        """
    @heading_bias_rad.setter
    def heading_bias_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def heading_noise_rad(self) -> float:
        """
        1σ white, rad.
        """
    @heading_noise_rad.setter
    def heading_noise_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mount(self) -> mvp_gnc._core.config.Pose:
        """
        Pose in the body frame.
        """
    @property
    def mount_position_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) sensor origin in the body frame (FRD, about the CG), m.
        """
    @mount_position_m.setter
    def mount_position_m(self, arg1: typing.Any) -> None:
        ...
    @property
    def mount_rpy_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) ZYX roll, pitch, yaw of the sensor frame in the body frame, rad.
        """
    @mount_rpy_rad.setter
    def mount_rpy_rad(self, arg1: typing.Any) -> None:
        ...
    @property
    def rate_Hz(self) -> float:
        """
        Hz.
        """
    @rate_Hz.setter
    def rate_Hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class UsblSettings:
    """
    USBL settings: σ = √(position_noise_m² + (range_noise_fraction·range)²), fixes delivered latency_s after their stamp.
    """
    def __init__(self, **kwargs) -> None:
        ...
    @property
    def latency_s(self) -> float:
        """
        Delivery delay after the stamp, s.
        """
    @latency_s.setter
    def latency_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mount(self) -> mvp_gnc._core.config.Pose:
        """
        Pose in the body frame.
        """
    @property
    def mount_position_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) sensor origin in the body frame (FRD, about the CG), m.
        """
    @mount_position_m.setter
    def mount_position_m(self, arg1: typing.Any) -> None:
        ...
    @property
    def mount_rpy_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) ZYX roll, pitch, yaw of the sensor frame in the body frame, rad.
        """
    @mount_rpy_rad.setter
    def mount_rpy_rad(self, arg1: typing.Any) -> None:
        ...
    @property
    def position_noise_m(self) -> float:
        """
        1σ per NED axis at zero range, m.
        """
    @position_noise_m.setter
    def position_noise_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def range_noise_fraction(self) -> float:
        """
        1σ fraction of the slant range.
        """
    @range_noise_fraction.setter
    def range_noise_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rate_Hz(self) -> float:
        """
        Hz.
        """
    @rate_Hz.setter
    def rate_Hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class MagnetometerSettings:
    """
    3-axis magnetometer settings (T): white noise per axis, and the 1σ of the per-run hard iron (per axis) and soft iron (each symmetric entry); MagnetometerSettings.preset('mems').
    """
    @staticmethod
    def preset(name: str) -> MagnetometerSettings:
        ...
    def __init__(self, **kwargs) -> None:
        ...
    @property
    def hard_iron_T(self) -> float:
        """
        1σ per axis of the per-run hard iron, T.
        """
    @hard_iron_T.setter
    def hard_iron_T(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mount(self) -> mvp_gnc._core.config.Pose:
        """
        Pose in the body frame.
        """
    @property
    def mount_position_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) sensor origin in the body frame (FRD, about the CG), m.
        """
    @mount_position_m.setter
    def mount_position_m(self, arg1: typing.Any) -> None:
        ...
    @property
    def mount_rpy_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) ZYX roll, pitch, yaw of the sensor frame in the body frame, rad.
        """
    @mount_rpy_rad.setter
    def mount_rpy_rad(self, arg1: typing.Any) -> None:
        ...
    @property
    def noise_T(self) -> float:
        """
        White noise per axis per sample, 1σ, T.
        """
    @noise_T.setter
    def noise_T(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rate_Hz(self) -> float:
        """
        Hz.
        """
    @rate_Hz.setter
    def rate_Hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def soft_iron(self) -> float:
        """
        1σ of each soft-iron entry (deviation from I).
        """
    @soft_iron.setter
    def soft_iron(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ImuModel:
    """
    Simulated IMU (equations in simulation/sensors.hpp).
    """
    def __init__(self, settings: ImuSettings, seed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def run(self, truth: dict) -> dict:
        """
        Sample a recorded true trajectory (a dict of arrays, N rows, as made by
        mvp_gnc.sensors.record_truth): time_s (N,) s, position_m (N, 3) NED, quaternion_wxyz (N, 4) body →
        NED, velocity (N, 6) body u v w p q r, linear_acceleration_body (N, 3) m/s², angular_acceleration_body
        (N, 3) rad/s². Every row is shown to the model; a sample is taken at each row where one is due (the
        model's rate on the rows' clock). Returns a dict of arrays with one row per sample.
        Keys: time_s, angular_rate_rad_s (M, 3) and specific_force_m_s2 (M, 3) in the IMU frame (interval means), the true gyro_bias_rad_s and accel_bias_m_s2 (M, 3).
        """
    @property
    def accel_bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) true accelerometer bias now, m/s².
        """
    @property
    def gyro_bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) true gyro bias now, IMU frame, rad/s.
        """
    @property
    def settings(self) -> ImuSettings:
        ...
class DvlModel:
    """
    Simulated DVL: bottom lock over a flat seafloor, scale error, dropouts.
    """
    def __init__(self, settings: DvlSettings, environment: SensorEnvironment = ..., seed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def run(self, truth: dict) -> dict:
        """
        Sample a recorded true trajectory (a dict of arrays, N rows, as made by
        mvp_gnc.sensors.record_truth): time_s (N,) s, position_m (N, 3) NED, quaternion_wxyz (N, 4) body →
        NED, velocity (N, 6) body u v w p q r, linear_acceleration_body (N, 3) m/s², angular_acceleration_body
        (N, 3) rad/s². Every row is shown to the model; a sample is taken at each row where one is due (the
        model's rate on the rows' clock). Returns a dict of arrays with one row per sample.
        Keys: time_s, velocity_m_s (M, 3) over the ground in the DVL frame (0 when invalid), altitude_m (M,) true, valid (M,) bool, bottom_lock (M,) bool, reason (list), std_m_s (the reported 1σ).
        """
    @property
    def scale_factor_error(self) -> float:
        """
        This unit's s.
        """
    @property
    def settings(self) -> DvlSettings:
        ...
class DepthModel:
    """
    Simulated pressure sensor (absolute pressure at its port).
    """
    def __init__(self, settings: DepthSettings, environment: SensorEnvironment = ..., seed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def run(self, truth: dict) -> dict:
        """
        Sample a recorded true trajectory (a dict of arrays, N rows, as made by
        mvp_gnc.sensors.record_truth): time_s (N,) s, position_m (N, 3) NED, quaternion_wxyz (N, 4) body →
        NED, velocity (N, 6) body u v w p q r, linear_acceleration_body (N, 3) m/s², angular_acceleration_body
        (N, 3) rad/s². Every row is shown to the model; a sample is taken at each row where one is due (the
        model's rate on the rows' clock). Returns a dict of arrays with one row per sample.
        Keys: time_s, pressure_Pa (M,) absolute.
        """
    @property
    def bias_m(self) -> float:
        """
        This unit's depth offset, m.
        """
class GpsModel:
    """
    Simulated GPS: WGS84 fixes of the antenna, only at the surface.
    """
    def __init__(self, settings: GpsSettings, datum_lat_deg: typing.SupportsFloat | typing.SupportsIndex, datum_lon_deg: typing.SupportsFloat | typing.SupportsIndex, datum_h_m: typing.SupportsFloat | typing.SupportsIndex = 0.0, seed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        """
        datum_*: the WGS84 origin of the simulator's NED frame (degrees, m).
        """
    def run(self, truth: dict) -> dict:
        """
        Sample a recorded true trajectory (a dict of arrays, N rows, as made by
        mvp_gnc.sensors.record_truth): time_s (N,) s, position_m (N, 3) NED, quaternion_wxyz (N, 4) body →
        NED, velocity (N, 6) body u v w p q r, linear_acceleration_body (N, 3) m/s², angular_acceleration_body
        (N, 3) rad/s². Every row is shown to the model; a sample is taken at each row where one is due (the
        model's rate on the rows' clock). Returns a dict of arrays with one row per sample.
        Keys (fixes only): time_s, lat_deg, lon_deg, alt_m (M,).
        """
class UsblModel:
    """
    Simulated USBL: NED fixes of the transponder, delivered late.
    """
    def __init__(self, settings: UsblSettings, environment: SensorEnvironment = ..., seed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def run(self, truth: dict) -> dict:
        """
        Sample a recorded true trajectory (a dict of arrays, N rows, as made by
        mvp_gnc.sensors.record_truth): time_s (N,) s, position_m (N, 3) NED, quaternion_wxyz (N, 4) body →
        NED, velocity (N, 6) body u v w p q r, linear_acceleration_body (N, 3) m/s², angular_acceleration_body
        (N, 3) rad/s². Every row is shown to the model; a sample is taken at each row where one is due (the
        model's rate on the rows' clock). Returns a dict of arrays with one row per sample.
        Keys (one row per delivered fix): time_s (its stamp), delivered_s, position_m (M, 3) NED, std_m (M,) the reported 1σ per axis.
        """
    @property
    def pending(self) -> int:
        """
        Fixes taken, not yet delivered.
        """
class AhrsModel:
    """
    Simulated AHRS: attitude of its frame with heading bias and noise.
    """
    def __init__(self, settings: AhrsSettings, seed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def run(self, truth: dict) -> dict:
        """
        Sample a recorded true trajectory (a dict of arrays, N rows, as made by
        mvp_gnc.sensors.record_truth): time_s (N,) s, position_m (N, 3) NED, quaternion_wxyz (N, 4) body →
        NED, velocity (N, 6) body u v w p q r, linear_acceleration_body (N, 3) m/s², angular_acceleration_body
        (N, 3) rad/s². Every row is shown to the model; a sample is taken at each row where one is due (the
        model's rate on the rows' clock). Returns a dict of arrays with one row per sample.
        Keys: time_s, rpy_rad (M, 3) of the AHRS frame.
        """
    @property
    def heading_bias_rad(self) -> float:
        """
        This unit's heading error, rad.
        """
def ahrs_settings(sensor: mvp_gnc._core.config.Sensor) -> AhrsSettings:
    """
    AhrsSettings of a vehicle's ahrs sensor.
    
    Parameters
    ----------
    sensor : Sensor
        A vehicle's sensor of type ahrs (Vehicle.sensors).
    
    Returns
    -------
    AhrsSettings
        Its noise, rate and mounting as the simulator and the filter use them.
    """
def default_magnetic_field() -> dict:
    """
    The simulator's field where GeographicLib's magnetic model data is not installed (dict as magnetic_model_field).
    """
def depth_settings(sensor: mvp_gnc._core.config.Sensor) -> DepthSettings:
    """
    DepthSettings of a vehicle's depth sensor.
    
    Parameters
    ----------
    sensor : Sensor
        A vehicle's sensor of type depth (Vehicle.sensors).
    
    Returns
    -------
    DepthSettings
        Its noise, rate and mounting as the simulator and the filter use them.
    """
def dvl_settings(sensor: mvp_gnc._core.config.Sensor) -> DvlSettings:
    """
    DvlSettings of a vehicle's dvl sensor.
    
    Parameters
    ----------
    sensor : Sensor
        A vehicle's sensor of type dvl (Vehicle.sensors).
    
    Returns
    -------
    DvlSettings
        Its noise, rate and mounting as the simulator and the filter use them.
    """
def earth_magnetic_field(lat_deg: typing.SupportsFloat | typing.SupportsIndex, lon_deg: typing.SupportsFloat | typing.SupportsIndex, h_m: typing.SupportsFloat | typing.SupportsIndex, year: typing.SupportsFloat | typing.SupportsIndex) -> dict:
    """
    magnetic_model_field where its data is installed, else default_magnetic_field() (the simulator's field).
    
    Parameters
    ----------
    lat_deg, lon_deg, h_m : float
        WGS84 latitude and longitude (degrees) and height above the ellipsoid (m).
    year : float
        Decimal year.
    
    Returns
    -------
    dict
        field_ned_T (3,) T, declination_rad, inclination_rad, total_T, source (which of the two).
    """
def given_magnetic_field(declination_rad: typing.SupportsFloat | typing.SupportsIndex, inclination_rad: typing.SupportsFloat | typing.SupportsIndex, total_T: typing.SupportsFloat | typing.SupportsIndex, source: str = 'given') -> dict:
    """
    The field of a given declination, inclination (rad) and intensity (T), as magnetic_model_field's dict.
    """
def gps_settings(sensor: mvp_gnc._core.config.Sensor) -> GpsSettings:
    """
    GpsSettings of a vehicle's gps sensor.
    
    Parameters
    ----------
    sensor : Sensor
        A vehicle's sensor of type gps (Vehicle.sensors).
    
    Returns
    -------
    GpsSettings
        Its noise, rate and mounting as the simulator and the filter use them.
    """
def imu_settings(sensor: mvp_gnc._core.config.Sensor) -> ImuSettings:
    """
    ImuSettings of a vehicle's imu sensor (preset, then specs).
    
    Parameters
    ----------
    sensor : Sensor
        A vehicle's sensor of type imu (Vehicle.sensors).
    
    Returns
    -------
    ImuSettings
        Its noise, rate and mounting as the simulator and the filter use them.
    """
def magnetic_model_field(lat_deg: typing.SupportsFloat | typing.SupportsIndex, lon_deg: typing.SupportsFloat | typing.SupportsIndex, h_m: typing.SupportsFloat | typing.SupportsIndex, year: typing.SupportsFloat | typing.SupportsIndex) -> typing.Any:
    """
    The Earth's main field from GeographicLib's MagneticModel (its default model and data path, or
    $GEOGRAPHICLIB_MAGNETIC_PATH), or None when its data is not installed.
    
    Parameters
    ----------
    lat_deg, lon_deg, h_m : float
        WGS84 latitude and longitude (degrees) and height above the ellipsoid (m).
    year : float
        Decimal year.
    
    Returns
    -------
    dict or None
        field_ned_T (3,) T, declination_rad (east of true north +), inclination_rad (down +),
        total_T, source.
    """
def magnetometer_settings(sensor: mvp_gnc._core.config.Sensor) -> MagnetometerSettings:
    """
    MagnetometerSettings of a vehicle's magnetometer sensor (preset, then specs).
    
    Parameters
    ----------
    sensor : Sensor
        A vehicle's sensor of type magnetometer (Vehicle.sensors).
    
    Returns
    -------
    MagnetometerSettings
        Its noise, per-run iron figures, rate and mounting as the simulator uses them.
    """
def sensor_truth(simulator: Simulator) -> dict:
    """
    The simulator's true motion, as the sensor models take it.
    
    Parameters
    ----------
    simulator : Simulator
    
    Returns
    -------
    dict
        time_s, position_m (3,) NED, quaternion_wxyz (4,), velocity (6,) body, linear_acceleration_body
        (3,) = v̇ + ω × v, m/s², angular_acceleration_body (3,), rad/s².
    """
def usbl_settings(sensor: mvp_gnc._core.config.Sensor) -> UsblSettings:
    """
    UsblSettings of a vehicle's usbl sensor.
    
    Parameters
    ----------
    sensor : Sensor
        A vehicle's sensor of type usbl (Vehicle.sensors).
    
    Returns
    -------
    UsblSettings
        Its noise, rate and mounting as the simulator and the filter use them.
    """
