"""
Configuration: the vehicle description (thrusters, body, sensors, control modes) and its YAML.
"""
from __future__ import annotations
import collections.abc
import mvp_gnc._core.actuators
import mvp_gnc._core.core
import numpy
import numpy.typing
import os
import typing
__all__: list[str] = ['Articulation', 'ControlMode', 'DEFAULT_CONTROL_RATE_HZ', 'DEFAULT_PHYSICS_RATE_HZ', 'DEFAULT_THRUSTER_TIME_CONSTANT_S', 'Hull', 'HullShape', 'Hydrodynamics', 'Limits', 'MAX_CONFIG_FILE_BYTES', 'PidGains', 'Pose', 'ReadingCalibration', 'RigidBody', 'Sensor', 'SensorType', 'Thruster', 'ThrusterKind', 'Vehicle', 'load_vehicle', 'load_vehicle_string', 'read_config_file', 'save_vehicle']
class Limits:
    """
    A closed interval [min, max].
    """
    def __init__(self, min: typing.SupportsFloat | typing.SupportsIndex, max: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def __iter__(self) -> collections.abc.Iterator:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def max(self) -> float:
        ...
    @property
    def min(self) -> float:
        ...
class Pose:
    """
    A frame's pose in its parent: p_parent = position_m + R·p_child.
    """
    @property
    def position_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Origin in the parent frame, m, shape (3,).
        """
    @property
    def quaternion_wxyz(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        Orientation (w, x, y, z), shape (4,).
        """
    @property
    def rotation(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        Rotation matrix child → parent (3, 3).
        """
    @property
    def rpy(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        ZYX Euler angles (roll, pitch, yaw), rad.
        """
class ThrusterKind:
    """
    Members:
    
      fixed
    
      articulated
    """
    __members__: typing.ClassVar[dict[str, ThrusterKind]]
    articulated: typing.ClassVar[ThrusterKind]
    fixed: typing.ClassVar[ThrusterKind]
    @typing.overload
    def __eq__(self, other: ThrusterKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ThrusterKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class Articulation:
    """
    The servo of an articulated thruster.
    """
    @property
    def angle_limits_rad(self) -> Limits:
        ...
    @property
    def axis(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Servo axis (unit) in the thruster's base frame.
        """
    @property
    def reversible(self) -> bool:
        ...
    @property
    def speed_rad_s(self) -> float:
        """
        Servo slew rate, rad/s.
        """
class Thruster:
    """
    A thruster of the vehicle (body frame, FRD, about the CG).
    """
    def curve(self) -> mvp_gnc._core.actuators.ThrustCurve:
        """
        A ThrustCurve built from this thruster's block.
        """
    @property
    def articulation(self) -> Articulation | None:
        """
        Servo, or None when fixed.
        """
    @property
    def direction(self) -> numpy.typing.NDArray[typing.Any]:
        """
        Unit thrust direction in the body frame, shape (3,), read-only (it follows from the pose).
        """
    @property
    def effective_limits_N(self) -> Limits:
        """
        Force limits within what the thrust curve can give, N.
        """
    @property
    def kind(self) -> ThrusterKind:
        ...
    @property
    def limits_N(self) -> Limits:
        """
        Force limits as configured, N.
        """
    @property
    def name(self) -> str:
        ...
    @property
    def pose(self) -> Pose:
        """
        Pose in the body frame; thrust along its +x (base frame at servo angle 0).
        """
    @property
    def slew_N_per_s(self) -> float:
        """
        Largest change of force per second (inf: unlimited).
        """
    @property
    def thrust_curve(self) -> mvp_gnc._core.actuators.ThrustCurveSpec:
        """
        The thrust-curve block.
        """
class HullShape:
    """
    Members:
    
      cylinder
    
      box
    """
    __members__: typing.ClassVar[dict[str, HullShape]]
    box: typing.ClassVar[HullShape]
    cylinder: typing.ClassVar[HullShape]
    @typing.overload
    def __eq__(self, other: HullShape) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: HullShape) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class Hull:
    """
    Hull dimensions, m (a cylinder lies along body x).
    """
    @property
    def diameter_m(self) -> float:
        ...
    @property
    def height_m(self) -> float:
        ...
    @property
    def length_m(self) -> float:
        ...
    @property
    def shape(self) -> HullShape:
        ...
    @property
    def width_m(self) -> float:
        ...
class RigidBody:
    """
    Mass properties about the CG, body frame.
    """
    @property
    def buoyancy_N(self) -> float:
        """
        Buoyancy fully submerged, N.
        """
    @property
    def cb_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Centre of buoyancy relative to the CG, m, shape (3,).
        """
    @property
    def hull(self) -> Hull:
        ...
    @property
    def inertia_kg_m2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        Inertia about the CG, kg m², shape (3, 3).
        """
    @property
    def mass_kg(self) -> float:
        ...
    @property
    def volume_m3(self) -> float:
        """
        Displaced volume, m³.
        """
    @property
    def water_density_kg_m3(self) -> float:
        ...
    @property
    def weight_N(self) -> float:
        ...
class Hydrodynamics:
    """
    Fossen's matrices over (u v w p q r), positive magnitudes, (6, 6).
    """
    @property
    def added_mass(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 6]"]:
        ...
    @property
    def linear_damping(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 6]"]:
        ...
    @property
    def quadratic_damping(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 6]"]:
        ...
class SensorType:
    """
    Members:
    
      imu
    
      dvl
    
      depth
    
      gps
    
      ahrs
    
      usbl
    
      camera
    
      magnetometer
    """
    __members__: typing.ClassVar[dict[str, SensorType]]
    ahrs: typing.ClassVar[SensorType]
    camera: typing.ClassVar[SensorType]
    depth: typing.ClassVar[SensorType]
    dvl: typing.ClassVar[SensorType]
    gps: typing.ClassVar[SensorType]
    imu: typing.ClassVar[SensorType]
    magnetometer: typing.ClassVar[SensorType]
    usbl: typing.ClassVar[SensorType]
    @typing.overload
    def __eq__(self, other: SensorType) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: SensorType) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class ReadingCalibration:
    """
    What a calibration found about a sensor's readings (a vehicle file sensor entry's ``calibration:``,
    written by ``mvp-gnc calibrate-sensors``); the navigation filter undoes them on every reading, the
    simulator's sensor models do not read them. Defaults: no correction.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: ReadingCalibration) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Keyword arguments named as the fields; the others keep their defaults (scale_factor=1, zero_offset_m=0, time_offset_s=0, gyro_bias_rad_s=[0, 0, 0], accel_bias_m_s2=[0, 0, 0]).
        """
    def __repr__(self) -> str:
        ...
    def is_default(self) -> bool:
        ...
    @property
    def accel_bias_m_s2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        IMU: (3,) its accelerometer reads the true specific force plus this, m/s², sensor frame; each in [-1, 1].
        """
    @accel_bias_m_s2.setter
    def accel_bias_m_s2(self, arg1: typing.Any) -> None:
        ...
    @property
    def gyro_bias_rad_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        IMU: (3,) its gyro reads the true rate plus this, rad/s, sensor frame; each in [-0.1, 0.1].
        """
    @gyro_bias_rad_s.setter
    def gyro_bias_rad_s(self, arg1: typing.Any) -> None:
        ...
    @property
    def scale_factor(self) -> float:
        """
        DVL: it reads scale_factor x the true velocity (1.01: +1 %), in [0.5, 1.5].
        """
    @scale_factor.setter
    def scale_factor(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def time_offset_s(self) -> float:
        """
        Stamp minus true time of each reading, s (> 0: stamped late), in [-1, 1].
        """
    @time_offset_s.setter
    def time_offset_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def zero_offset_m(self) -> float:
        """
        Depth: it reads the true depth plus this, m, in [-10, 10].
        """
    @zero_offset_m.setter
    def zero_offset_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class Sensor:
    """
    A sensor and its mount in the body frame.
    """
    @property
    def calibration(self) -> ReadingCalibration:
        """
        Corrections of its readings (ReadingCalibration; defaults: none).
        """
    @property
    def mount(self) -> Pose:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def preset(self) -> str:
        ...
    @property
    def rate_Hz(self) -> float:
        ...
    @property
    def specs(self) -> dict:
        ...
    @property
    def type(self) -> SensorType:
        ...
class PidGains:
    """
    PID gains of one DOF.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: PidGains) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Keyword arguments named as the fields; the others keep their defaults (p=0, i=0, d=0, integral_limit=inf, output_limit=inf).
        """
    def __repr__(self) -> str:
        ...
    @property
    def d(self) -> float:
        """
        Derivative gain, >= 0 (output units per unit of error rate).
        """
    @d.setter
    def d(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def i(self) -> float:
        """
        Integral gain, >= 0 (output units per unit of error and second).
        """
    @i.setter
    def i(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def integral_limit(self) -> float:
        """
        Bound of the integral term, > 0, output units (inf: none).
        """
    @integral_limit.setter
    def integral_limit(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def output_limit(self) -> float:
        """
        Bound of the output, > 0, N or N·m (inf: none).
        """
    @output_limit.setter
    def output_limit(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def p(self) -> float:
        """
        Proportional gain, >= 0 (output units per unit of error).
        """
    @p.setter
    def p(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ControlMode:
    """
    A named set of DOFs with PID gains per DOF.
    """
    @property
    def dofs(self) -> list:
        """
        Canonical DOF names in DOF order.
        """
    @property
    def gains(self) -> dict:
        """
        DOF name → PidGains.
        """
    @property
    def name(self) -> str:
        ...
class Vehicle:
    """
    A vehicle description loaded from YAML (see docs/vehicle_config.md): body frame FRD with its origin
    at the CG, SI units. `warnings` lists suspicious but legal values (`path = value: expected`).
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: Vehicle) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def mode(self, name: str) -> ControlMode:
        """
        A control mode by name.
        
        Parameters
        ----------
        name : str
            The mode's name as in control_modes.
        
        Returns
        -------
        ControlMode
            Its DOFs and PID gains (a copy). ValueError, listing the defined modes, if there is none.
        """
    def thruster(self, name: str) -> Thruster:
        """
        A thruster by name.
        
        Parameters
        ----------
        name : str
            The thruster's name as in thrusters[].
        
        Returns
        -------
        Thruster
            Its pose, curve, limits (a copy); ``.curve()`` gives the ThrustCurve. ValueError if unknown.
        """
    def to_yaml(self) -> str:
        """
        The vehicle as canonical YAML.
        
        Returns
        -------
        str
            YAML with poses in the body frame; loading it gives the same vehicle.
        """
    @property
    def body(self) -> RigidBody:
        ...
    @property
    def control_modes(self) -> list[ControlMode]:
        ...
    @property
    def description(self) -> str:
        ...
    @property
    def hydrodynamics(self) -> Hydrodynamics:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def num_allocation_columns(self) -> int:
        """
        N fixed + 2 M articulated thrusters (paper Eq. 5).
        """
    @property
    def sensors(self) -> list[Sensor]:
        ...
    @property
    def thrusters(self) -> list[Thruster]:
        ...
    @property
    def warnings(self) -> list[mvp_gnc._core.core.ConfigIssue]:
        ...
def load_vehicle(path: os.PathLike | str | bytes) -> Vehicle:
    """
    Load and validate a vehicle YAML file (docs/vehicle_config.md).
    
    Parameters
    ----------
    path : str or os.PathLike
        The vehicle file.
    
    Returns
    -------
    Vehicle
        Body, hydrodynamics, thrusters, sensors, control_modes; ``warnings`` lists legal but suspicious
        values (each ``path = value: expected``).
    
    Raises
    ------
    ConfigError
        Listing every violation, each as ``path = value: expected``.
    """
def load_vehicle_string(text: str, source: str = '<string>') -> Vehicle:
    """
    Load and validate a vehicle from YAML text.
    
    Parameters
    ----------
    text : str
        The vehicle YAML.
    source : str
        Name used in error messages.
    
    Returns
    -------
    Vehicle
        As load_vehicle(); ConfigError on violations.
    """
def read_config_file(path: os.PathLike | str | bytes) -> bytes:
    """
    The bytes of a config file: only a regular file (not a device, pipe or folder) of at most MAX_CONFIG_FILE_BYTES. Raises ConfigError (path `file`) otherwise, never echoing content.
    """
def save_vehicle(vehicle: Vehicle, path: os.PathLike | str | bytes) -> None:
    """
    Write the vehicle's canonical YAML to a file.
    
    Parameters
    ----------
    vehicle : Vehicle
        The vehicle to save.
    path : str or os.PathLike
        The file to write (replaced).
    """
DEFAULT_CONTROL_RATE_HZ: float = 20.0
DEFAULT_PHYSICS_RATE_HZ: float = 1000.0
DEFAULT_THRUSTER_TIME_CONSTANT_S: float = 0.05
MAX_CONFIG_FILE_BYTES: int = 4194304
