"""
mvp-gnc C++ core (use the mvp_gnc package, which re-exports it).
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import os
import typing
from . import navigation
from . import calibration
from . import tuning
from . import reference
from . import imaging
__all__: list[str] = ['AhrsModel', 'AhrsSettings', 'AllocationResult', 'Allocator', 'AllocatorSettings', 'AltitudeBehavior', 'AntiWindup', 'Articulation', 'Behavior', 'BehaviorInput', 'BehaviorOutput', 'BehaviorParams', 'BehaviorStatus', 'ConfigError', 'ConfigIssue', 'ConstantVelocityFilter', 'ConstantVelocityUpdate', 'ControlMode', 'ControlOutput', 'Controller', 'ControllerSettings', 'DEFAULT_CONTROL_RATE_HZ', 'DEFAULT_PHYSICS_RATE_HZ', 'DEFAULT_THRUSTER_TIME_CONSTANT_S', 'DOF_NAMES', 'DenseQpSolver', 'DepthBehavior', 'DepthModel', 'DepthSettings', 'Dof', 'DvlModel', 'DvlSettings', 'GpsModel', 'GpsSettings', 'HAVE_CALIBRATION', 'HAVE_IMAGING', 'HAVE_REFERENCE', 'HAVE_TUNING', 'Helm', 'HoldPositionBehavior', 'Hull', 'HullShape', 'Hydrodynamics', 'ImuModel', 'ImuSettings', 'Limits', 'MAX_CONFIG_FILE_BYTES', 'MAX_CURVE_PIECES', 'MIN_COS_PITCH', 'MagnetometerSettings', 'Mission', 'MissionFaults', 'MotorLinkFault', 'MountErrors', 'PathFollowingBehavior', 'PeriodicSurfacingBehavior', 'Pid', 'PidGains', 'PidOutput', 'PidSettings', 'Pose', 'QpSettings', 'QpStatus', 'ReadingCalibration', 'RigidBody', 'SIMULATED_MAGNETIC_EPOCH', 'Sensor', 'SensorEnvironment', 'SensorFault', 'SensorTimeoutBehavior', 'SensorType', 'SimState', 'SimulatedLoop', 'Simulator', 'SimulatorSettings', 'Status', 'TeleoperationBehavior', 'ThrustCommand', 'ThrustCurve', 'ThrustCurveCurrent', 'ThrustCurvePieces', 'ThrustCurveShape', 'ThrustCurveSpec', 'Thruster', 'ThrusterFault', 'ThrusterKind', 'TimerBehavior', 'UsblModel', 'UsblSettings', 'Vehicle', 'ahrs_settings', 'behavior_types', 'calibration', 'chi_square_quantile', 'default_magnetic_field', 'depth_settings', 'dvl_settings', 'earth_magnetic_field', 'euler_from_quaternion', 'euler_from_rotation', 'euler_rate_matrix', 'given_magnetic_field', 'gps_settings', 'imaging', 'imu_settings', 'load_mission', 'load_mission_from_string', 'load_vehicle', 'load_vehicle_string', 'magnetic_model_field', 'magnetometer_settings', 'navigation', 'parse_dof', 'quaternion_from_euler', 'read_config_file', 'reference', 'register_behavior', 'rotation_from_euler', 'save_vehicle', 'sensor_truth', 'tuning', 'usbl_settings', 'wrap_angle']
class ConfigIssue:
    """
    One configuration error or warning: `path = value: expected`.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: ConfigIssue) -> bool:
        ...
    def __init__(self, path: str, value: str, expected: str) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __str__(self) -> str:
        ...
    @property
    def expected(self) -> str:
        """
        What was expected.
        """
    @property
    def path(self) -> str:
        """
        Where, e.g. `thrusters[2].limits_N.max`.
        """
    @property
    def value(self) -> str:
        """
        What came, as written.
        """
class ConfigError(ValueError):
    """
    A configuration that violates the schema (a ValueError). str() lists every violation, one per line, in the form `path = value: expected`; `.issues` holds them as ConfigIssue objects.
    """
class Status:
    """
    Runtime outcome shared by every module.
    
    Members:
    
      ok : as requested
    
      saturated : the best within the limits
    
      fallback : no usable solution or bad input: a safe output
    
      rejected : a measurement that was not used
    """
    __members__: typing.ClassVar[dict[str, Status]]
    fallback: typing.ClassVar[Status]
    ok: typing.ClassVar[Status]
    rejected: typing.ClassVar[Status]
    saturated: typing.ClassVar[Status]
    @typing.overload
    def __eq__(self, other: Status) -> bool:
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
    def __ne__(self, other: Status) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class Dof:
    """
    The 12 DOFs in MVP's order: x y z roll pitch yaw u v w p q r.
    
    Members:
    
      x
    
      y
    
      z
    
      roll
    
      pitch
    
      yaw
    
      u
    
      v
    
      w
    
      p
    
      q
    
      r
    """
    __members__: typing.ClassVar[dict[str, Dof]]
    p: typing.ClassVar[Dof]
    pitch: typing.ClassVar[Dof]
    q: typing.ClassVar[Dof]
    r: typing.ClassVar[Dof]
    roll: typing.ClassVar[Dof]
    u: typing.ClassVar[Dof]
    v: typing.ClassVar[Dof]
    w: typing.ClassVar[Dof]
    x: typing.ClassVar[Dof]
    y: typing.ClassVar[Dof]
    yaw: typing.ClassVar[Dof]
    z: typing.ClassVar[Dof]
    @typing.overload
    def __eq__(self, other: Dof) -> bool:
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
    def __ne__(self, other: Dof) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def is_angle(self) -> bool:
        """
        roll, pitch or yaw (errors wrap at ±π)
        """
    @property
    def is_world(self) -> bool:
        """
        x .. yaw, world (NED) frame; else a body (FRD) velocity
        """
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class ThrustCurvePieces:
    """
    A piecewise thrust-curve branch in Bernstein form (YAML: ``forward: {knots, bernstein}``).
    
    knots: commands k0..kP from the dead-band side outwards (increasing forward, decreasing reverse),
    the last the end of the command range; bernstein[j]: coefficients (N) of the piece between k_j and
    k_j+1, F = sum_i b_i C(n, i) s^i (1 - s)^(n - i) with s = (u - k_j) / (k_j+1 - k_j). Coefficients
    moving away from 0 make the branch monotone; consecutive pieces share their end coefficient.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: ThrustCurvePieces) -> bool:
        ...
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, knots: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], bernstein: collections.abc.Sequence[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]]) -> None:
        ...
    def empty(self) -> bool:
        """
        True when not used.
        """
    @property
    def bernstein(self) -> list[list[float]]:
        """
        Bernstein coefficients of each piece, N.
        """
    @bernstein.setter
    def bernstein(self, arg0: collections.abc.Sequence[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]]) -> None:
        ...
    @property
    def knots(self) -> list[float]:
        """
        Commands between the pieces.
        """
    @knots.setter
    def knots(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
class ThrustCurveCurrent:
    """
    Supply current against command at one voltage (YAML: ``current: {command, current_A}``), from a
    bench table's current column: linear between rows, held at the end rows.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: ThrustCurveCurrent) -> bool:
        ...
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, command: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], current_A: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    def empty(self) -> bool:
        """
        True when not given.
        """
    @property
    def command(self) -> list[float]:
        """
        Commands (normalised), strictly increasing.
        """
    @command.setter
    def command(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def current_A(self) -> list[float]:
        """
        Supply current at each command, A.
        """
    @current_A.setter
    def current_A(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
class ThrustCurveShape:
    """
    A thrust curve at one supply voltage, as in the vehicle YAML.
    """
    def __init__(self) -> None:
        ...
    @property
    def coefficients(self) -> list[float]:
        """
        One polynomial for both directions: N per u^i, low -> high degree.
        """
    @coefficients.setter
    def coefficients(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def current(self) -> ThrustCurveCurrent:
        """
        Supply current against command at voltage_V (empty: no power model).
        """
    @current.setter
    def current(self, arg0: ThrustCurveCurrent) -> None:
        ...
    @property
    def dead_band_max(self) -> float:
        """
        Command, >= 0.
        """
    @dead_band_max.setter
    def dead_band_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dead_band_min(self) -> float:
        """
        Command, <= 0.
        """
    @dead_band_min.setter
    def dead_band_min(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def forward(self) -> list[float]:
        """
        Forward-branch polynomial.
        """
    @forward.setter
    def forward(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def forward_pieces(self) -> ThrustCurvePieces:
        """
        Forward branch as pieces (instead of the polynomial; empty: not used).
        """
    @forward_pieces.setter
    def forward_pieces(self, arg0: ThrustCurvePieces) -> None:
        ...
    @property
    def reverse(self) -> list[float]:
        """
        Reverse-branch polynomial.
        """
    @reverse.setter
    def reverse(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def reverse_pieces(self) -> ThrustCurvePieces:
        """
        Reverse branch as pieces (instead of the polynomial; empty: not used).
        """
    @reverse_pieces.setter
    def reverse_pieces(self, arg0: ThrustCurvePieces) -> None:
        ...
    @property
    def voltage_V(self) -> float:
        """
        Supply voltage, V (nan: unstated).
        """
    @voltage_V.setter
    def voltage_V(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ThrustCurveSpec:
    """
    The `thrust_curve` block of a thruster.
    """
    def __init__(self) -> None:
        ...
    @property
    def command_max(self) -> float:
        ...
    @command_max.setter
    def command_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def command_min(self) -> float:
        ...
    @command_min.setter
    def command_min(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def nominal_voltage_V(self) -> float:
        ...
    @nominal_voltage_V.setter
    def nominal_voltage_V(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def shapes(self) -> list[ThrustCurveShape]:
        """
        One shape (plain curve) or several at increasing voltage_V.
        """
    @shapes.setter
    def shapes(self, arg0: collections.abc.Sequence[ThrustCurveShape]) -> None:
        ...
    @property
    def voltage_aware(self) -> bool:
        ...
class ThrustCommand:
    """
    What ThrustCurve.command() gives.
    """
    def __iter__(self) -> collections.abc.Iterator:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def command(self) -> float:
        """
        Command to send (normalised).
        """
    @property
    def force_N(self) -> float:
        """
        Force that command gives, N.
        """
    @property
    def saturated(self) -> bool:
        """
        True when the requested force was not reachable.
        """
    @property
    def status(self) -> Status:
        ...
class ThrustCurve:
    """
    Static thrust curve F(u) of a thruster: force in N for a normalised command u.
    
    F is a polynomial in u (coefficients low -> high degree, paper Eq. 4), or separate forward and
    reverse branches (polynomials, or piecewise Bernstein: ThrustCurvePieces), with an optional dead band [d-, d+] of commands that give no thrust. Only the
    monotone part of each branch next to the dead band is used for inversion; its ends give the
    achievable range [min_force_N, max_force_N]. command(F) inverts exactly (1e-9 N) where F is
    reachable, else returns the nearest reachable force flagged saturated; 0 N gives u = 0.
    """
    @typing.overload
    def __init__(self, coefficients: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], command_range: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex] = (-1.0, 1.0), dead_band: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex] = (0.0, 0.0)) -> None:
        """
        A polynomial curve.
        
        Parameters
        ----------
        coefficients : sequence of float
            N per uⁱ, low -> high degree (|c| <= 1e9).
        command_range : (float, float)
            (min, max) command, min <= 0 <= max.
        dead_band : (float, float)
            (min, max) commands with no thrust.
        
        Raises
        ------
        ConfigError
            On a bad curve, naming the field.
        """
    @typing.overload
    def __init__(self, spec: ThrustCurveSpec, path: str = 'thrust_curve') -> None:
        """
        A curve from a vehicle's thrust-curve block.
        
        Parameters
        ----------
        spec : ThrustCurveSpec
            Shapes (polynomial or Bernstein branches, dead band, voltage), command range.
        path : str
            Named in the ConfigError of a bad curve.
        """
    def __repr__(self) -> str:
        ...
    def command(self, force_N: typing.SupportsFloat | typing.SupportsIndex) -> ThrustCommand:
        """
        The command for a force request.
        
        Parameters
        ----------
        force_N : float
            Requested force, N (along the thrust axis; negative in reverse).
        
        Returns
        -------
        ThrustCommand
            (command, force_N achieved, saturated): an unreachable force gives the nearest reachable one,
            flagged; exact to 1e-9 N otherwise.
        """
    def command_array(self, force_N: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.bool]]:
        """
        Vectorised command().
        
        Parameters
        ----------
        force_N : array_like, shape (n,)
            Requested forces, N.
        
        Returns
        -------
        tuple of numpy.ndarray, each shape (n,)
            Commands, achieved forces (N) and saturated flags.
        """
    def current_A(self, command: numpy.typing.ArrayLike) -> typing.Any:
        """
        Supply current the thruster draws at a command.
        
        Parameters
        ----------
        command : float or array_like
            Normalised command u (clamped to the command range).
        
        Returns
        -------
        float or numpy.ndarray
            Current, A: the shape's current table interpolated linearly in u (and between the two nearest
            voltages of a voltage-aware curve); NaN when the curve has no current table (has_current).
        """
    def force(self, command: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64] | float:
        """
        Force for a command.
        
        Parameters
        ----------
        command : float or array_like
            Normalised command u; clamped to the command range first.
        
        Returns
        -------
        float or numpy.ndarray
            F(u), N (same shape as command; 0 inside the dead band and at u = 0).
        """
    def power_W(self, command: numpy.typing.ArrayLike) -> typing.Any:
        """
        Electrical power the thruster draws at a command.
        
        Parameters
        ----------
        command : float or array_like
            Normalised command u.
        
        Returns
        -------
        float or numpy.ndarray
            current_A(u) times the curve's voltage (voltage_V), W; NaN without a current table or a voltage.
        """
    def set_voltage(self, voltage_V: typing.SupportsFloat | typing.SupportsIndex) -> Status:
        """
        Re-evaluate a voltage-aware curve at a supply voltage (a plain curve ignores it).
        
        Parameters
        ----------
        voltage_V : float
            Supply voltage, V.
        
        Returns
        -------
        Status
            ok; saturated outside the table's voltages (the nearest is used); fallback for a non-finite V
            (curve unchanged).
        """
    def slope(self, command: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64] | float:
        """
        Slope of the curve.
        
        Parameters
        ----------
        command : float or array_like
            Normalised command u.
        
        Returns
        -------
        float or numpy.ndarray
            dF/du, N per unit command (0 inside the dead band).
        """
    @property
    def command_range(self) -> tuple[float, float]:
        ...
    @property
    def dead_band(self) -> tuple[float, float]:
        """
        (min, max) commands of the dead band at the current voltage.
        """
    @property
    def has_current(self) -> bool:
        """
        True when the curve carries current tables (a power model).
        """
    @property
    def max_force_N(self) -> float:
        """
        Largest force, N.
        """
    @property
    def max_reverse_force_N(self) -> float:
        """
        Force at the reverse dead-band edge, N.
        """
    @property
    def max_usable_command(self) -> float:
        """
        Command where max_force_N is reached.
        """
    @property
    def min_force_N(self) -> float:
        """
        Most negative force, N.
        """
    @property
    def min_forward_force_N(self) -> float:
        """
        Force at the forward dead-band edge, N.
        """
    @property
    def min_usable_command(self) -> float:
        """
        Command where min_force_N is reached.
        """
    @property
    def spec(self) -> ThrustCurveSpec:
        ...
    @property
    def voltage_V(self) -> float:
        """
        Current supply voltage, V.
        """
    @property
    def voltage_aware(self) -> bool:
        ...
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
    def curve(self) -> ThrustCurve:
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
    def thrust_curve(self) -> ThrustCurveSpec:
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
        Keyword arguments named as the fields; the others keep their defaults (scale_factor=1, zero_offset_m=0, time_offset_s=0).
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
    def accel_bias_m_s2(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def gyro_bias_rad_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        IMU: (3,) its gyro reads the true rate plus this, rad/s, sensor frame; each in [-0.1, 0.1].
        """
    @gyro_bias_rad_s.setter
    def gyro_bias_rad_s(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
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
    def warnings(self) -> list[ConfigIssue]:
        ...
class QpStatus:
    """
    Outcome of the dense QP solver.
    
    Members:
    
      optimal
    
      iteration_limit
    
      infeasible
    
      invalid_input
    """
    __members__: typing.ClassVar[dict[str, QpStatus]]
    infeasible: typing.ClassVar[QpStatus]
    invalid_input: typing.ClassVar[QpStatus]
    iteration_limit: typing.ClassVar[QpStatus]
    optimal: typing.ClassVar[QpStatus]
    @typing.overload
    def __eq__(self, other: QpStatus) -> bool:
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
    def __ne__(self, other: QpStatus) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class QpSettings:
    def __init__(self, max_iterations: typing.SupportsInt | typing.SupportsIndex = 200, primal_tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-10, dual_tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-12) -> None:
        ...
    @property
    def dual_tolerance(self) -> float:
        ...
    @dual_tolerance.setter
    def dual_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        ...
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def primal_tolerance(self) -> float:
        ...
    @primal_tolerance.setter
    def primal_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class DenseQpSolver:
    """
    Dense dual active-set QP solver (Goldfarb-Idnani, bounds handled natively, warm-started):
        minimise ½ xᵀHx + fᵀx  subject to  lb ≤ x ≤ ub,  A x ≤ b.
    H must be symmetric positive definite. Sized once at construction; solve() allocates nothing.
    """
    def __init__(self, max_variables: typing.SupportsInt | typing.SupportsIndex, max_inequalities: typing.SupportsInt | typing.SupportsIndex, settings: QpSettings = ...) -> None:
        ...
    def reset_warm_start(self) -> None:
        ...
    def solve(self, H: numpy.typing.ArrayLike, f: numpy.typing.ArrayLike, lb: numpy.typing.ArrayLike, ub: numpy.typing.ArrayLike, A: numpy.typing.ArrayLike = None, b: numpy.typing.ArrayLike = None, warm_start: bool = True) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], QpStatus]:
        """
        Solve; returns (x (n,), QpStatus). Arrays are copied (this wrapper is for tests and scripting; the C++ call itself allocates nothing).
        """
    @property
    def iterations(self) -> int:
        ...
    @property
    def max_violation(self) -> float:
        ...
    @property
    def objective(self) -> float:
        ...
class AllocatorSettings:
    """
    Settings of the thruster allocator.
    """
    qp: QpSettings
    def __init__(self) -> None:
        ...
    @property
    def dof_weights(self) -> typing.Annotated[list[float], "FixedSize(12)"]:
        """
        Per-DOF weights (12, DOF order); nan = default (1 forces, 1/lever arm moments).
        """
    @dof_weights.setter
    def dof_weights(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(12)"]) -> None:
        ...
    @property
    def polygon_sides(self) -> int:
        """
        Sides of the polygon inscribed in |F| ≤ T_max (articulated thrusters).
        """
    @polygon_sides.setter
    def polygon_sides(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def regularization(self) -> float:
        """
        ε relative to max diag(MᵀW²M): least-norm tie-breaking.
        """
    @regularization.setter
    def regularization(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tolerance(self) -> float:
        """
        Relative wrench error below which the status is ok.
        """
    @tolerance.setter
    def tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class AllocationResult:
    """
    Outputs of one allocation cycle.
    """
    def __repr__(self) -> str:
        ...
    @property
    def achieved_forces_N(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (N,) forces the commands give, N.
        """
    @property
    def commands(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (N,) thruster commands through the thrust curves.
        """
    @property
    def dofs(self) -> list:
        ...
    @property
    def forces_N(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (N,) signed force along each thruster's direction, N.
        """
    @property
    def qp_iterations(self) -> int:
        ...
    @property
    def qp_status(self) -> QpStatus:
        ...
    @property
    def reason(self) -> str:
        ...
    @property
    def residual(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        (12,) desired − achieved on the controlled DOFs, 0 elsewhere.
        """
    @property
    def servo_angles_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (N,) servo angles after this cycle, rad (0 for fixed thrusters).
        """
    @property
    def status(self) -> Status:
        ...
    @property
    def variables(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (N + 2M,) QP solution (X, Y for articulated thrusters).
        """
    @property
    def wrench_achieved(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        (12,) wrench the commands give, DOF order (N, N·m).
        """
    @property
    def wrench_desired(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
class Allocator:
    """
    Thruster allocator for a vehicle (paper Eqs. 1-8): allocation matrix 12 × (N + 2M) from the thruster
    poses, a weighted least-squares QP with least-norm tie-breaking, hard force limits, servo angle and
    rate limits (the fan), slew limits and failed thrusters, then thrust-curve commands.
    """
    def __init__(self, vehicle: Vehicle, settings: AllocatorSettings = ...) -> None:
        """
        An allocator for a vehicle.
        
        Parameters
        ----------
        vehicle : Vehicle
            From load_vehicle(): its thrusters' poses, curves, limits and articulations.
        settings : AllocatorSettings, optional
            DOF weights, tie-breaking, servo fan and polygon settings (docs/vehicle_config.md).
        """
    def allocate(self, tau_desired: numpy.typing.ArrayLike, mode_or_dofs: typing.Any = None, attitude: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), dt: typing.Any = None, **kwargs) -> AllocationResult:
        """
        One allocation cycle: thruster forces, servo angles and commands for a desired wrench.
        
        Parameters
        ----------
        tau_desired : array_like, shape (12,)
            Desired wrench in DOF order: world rows x..yaw and body rows u..r, N and N·m.
        mode_or_dofs : str or sequence of str
            A control mode of the vehicle ("flight") or DOF names (["u", "yaw"]); aliases accepted. The
            former keyword ``dofs=`` is still taken.
        attitude : array_like, shape (3,)
            Roll, pitch, yaw, rad (the world rows are rotated into the body with it).
        dt : float, optional
            Control period, s (servo rate and slew limits). Default: the closed loop's, 1/20 Hz = 0.05 s.
        
        Returns
        -------
        AllocationResult
            A copy: forces_N, commands, servo_angles_rad (N,), wrench_achieved, residual (12,), status.
        """
    def allocation_matrix(self, attitude: numpy.typing.ArrayLike = (0.0, 0.0, 0.0)) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        The allocation matrix.
        
        Parameters
        ----------
        attitude : array_like, shape (3,)
            Roll, pitch, yaw, rad (rotates the world rows into the body).
        
        Returns
        -------
        numpy.ndarray, shape (12, N + 2M)
            Wrench per allocation variable at that attitude and the current servo angles (paper Eqs. 1, 5).
        """
    def column(self, thruster: typing.SupportsInt | typing.SupportsIndex) -> int:
        """
        Column of a thruster's (first) allocation variable.
        
        Parameters
        ----------
        thruster : int
            Index.
        
        Returns
        -------
        int
            Column in allocation_matrix() (an articulated thruster has two: this and the next).
        """
    def failed(self, thruster: typing.Any) -> bool:
        """
        Whether a thruster is marked failed.
        
        Parameters
        ----------
        thruster : str or int
            Name or index.
        
        Returns
        -------
        bool
        """
    def qp_problem(self, tau_desired: numpy.typing.ArrayLike, mode_or_dofs: typing.Any = None, attitude: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), dt: typing.Any = None, **kwargs) -> dict:
        """
        The QP that allocate() would solve this cycle, without solving it.
        
        Parameters
        ----------
        tau_desired, mode_or_dofs, attitude, dt
            As for allocate().
        
        Returns
        -------
        dict
            H (n, n), f (n,), lb, ub (n,), A (m, n), b (m,) of min ½xᵀHx + fᵀx, lb ≤ x ≤ ub, Ax ≤ b. The
            allocator's state (servo angles, slew reference) is not changed.
        """
    def reset(self) -> None:
        ...
    def set_failed(self, thruster: typing.Any, failed: bool = True) -> None:
        """
        Mark a thruster failed (forced to 0) or healthy.
        
        Parameters
        ----------
        thruster : str or int
            Name or index.
        failed : bool
            True: failed; False: healthy again.
        """
    def set_servo_angles(self, servo_angles_rad: numpy.typing.ArrayLike) -> None:
        """
        Set the servo angles, e.g. from servo feedback.
        
        Parameters
        ----------
        servo_angles_rad : array_like, shape (N,)
            Per thruster, rad (ignored for fixed thrusters).
        """
    @property
    def dof_weights(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
    @property
    def lever_arm_m(self) -> float:
        ...
    @property
    def num_columns(self) -> int:
        ...
    @property
    def num_thrusters(self) -> int:
        """
        Number of thrusters N.
        """
    @property
    def polygon_loss(self) -> float:
        """
        Worst-case loss of reach of the inscribed polygon, 1 − cos(π/sides).
        """
class AntiWindup:
    """
    How a PID's integral is kept from winding up (pid.hpp).
    
    Members:
    
      back_calculation : track the achieved value with Kt = c / Tt (default)
    
      conditional : stop integrating while the error pushes the output further into the limit; no tracking (no tail after a shortfall when Ki is small)
    """
    __members__: typing.ClassVar[dict[str, AntiWindup]]
    back_calculation: typing.ClassVar[AntiWindup]
    conditional: typing.ClassVar[AntiWindup]
    @typing.overload
    def __eq__(self, other: AntiWindup) -> bool:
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
    def __ne__(self, other: AntiWindup) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PidSettings:
    """
    Settings of one PID loop (see Pid).
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: PidSettings) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Keyword arguments named as the fields; the others keep their defaults (derivative_filter_s=0.05, back_calculation_gain=1, anti_windup=<AntiWindup.back_calculation: 0>, max_dt_s=1, angle=False).
        """
    def __repr__(self) -> str:
        ...
    @property
    def angle(self) -> bool:
        """
        Wrap the error and the difference to (-pi, pi].
        """
    @angle.setter
    def angle(self, arg0: bool) -> None:
        ...
    @property
    def anti_windup(self) -> AntiWindup:
        """
        AntiWindup.back_calculation (default) or .conditional (back_calculation_gain unused).
        """
    @anti_windup.setter
    def anti_windup(self, arg0: AntiWindup) -> None:
        ...
    @property
    def back_calculation_gain(self) -> float:
        """
        c in Kt = c / Tt, Tt = sqrt(Kd/Ki) (PID) or Kp/Ki (PI), per DOF; 0 = clamp the integral only (MVP).
        """
    @back_calculation_gain.setter
    def back_calculation_gain(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def derivative_filter_s(self) -> float:
        """
        Tf of the first-order filter on the measured derivative, s (>= 0; 0: no filter).
        """
    @derivative_filter_s.setter
    def derivative_filter_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_dt_s(self) -> float:
        """
        dt above this is a restart (no derivative, no integration), s.
        """
    @max_dt_s.setter
    def max_dt_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PidOutput:
    """
    What one Pid step produced.
    """
    @property
    def d(self) -> float:
        ...
    @property
    def error(self) -> float:
        """
        setpoint − measurement (wrapped when angle).
        """
    @property
    def feedback_limited(self) -> bool:
        ...
    @property
    def feedforward(self) -> float:
        ...
    @property
    def filtered_rate(self) -> float:
        ...
    @property
    def i(self) -> float:
        ...
    @property
    def output(self) -> float:
        """
        u = clip(v, ±output_limit).
        """
    @property
    def p(self) -> float:
        ...
    @property
    def reason(self) -> str:
        ...
    @property
    def restarted(self) -> bool:
        ...
    @property
    def status(self) -> Status:
        ...
    @property
    def unsaturated(self) -> float:
        """
        v = p + i + d + feedforward.
        """
class Pid:
    """
    One PID loop (cpp/include/mvp/control/pid.hpp): derivative on the measurement through a first-order
    filter, back-calculation anti-windup from the achieved value given to feedback(), integral and output
    limits, restart when dt > max_dt_s. Discretisation (dt from the caller's clock):
        I   = clip(I + Ki·e_prev·dt + min(Kt·dt, 1)·(a_prev − v_prev), ±integral_limit)
              (settings.anti_windup = AntiWindup.conditional: no tracking term, and Ki·e_prev·dt is
              skipped while a_prev fell short of v_prev and e_prev pushes the same way)
        ẏf  = (Tf·ẏf + dt·rate) / (Tf + dt)   or   (Tf·ẏf + (y − y_prev)) / (Tf + dt)
        v   = Kp·e + I − Kd·ẏf + feedforward,  u = clip(v, ±output_limit)
    Pid(gains, settings) or Pid(p=..., i=..., d=..., integral_limit=inf, output_limit=inf, settings=...).
    """
    @typing.overload
    def __init__(self, gains: PidGains, settings: PidSettings = ...) -> None:
        """
        A PID loop.
        
        Parameters
        ----------
        gains : PidGains
            p, i, d, integral_limit, output_limit (output units: N, N·m).
        settings : PidSettings, optional
            Derivative filter, anti-windup, angle wrapping.
        """
    @typing.overload
    def __init__(self, p: typing.SupportsFloat | typing.SupportsIndex = 0.0, i: typing.SupportsFloat | typing.SupportsIndex = 0.0, d: typing.SupportsFloat | typing.SupportsIndex = 0.0, integral_limit: typing.SupportsFloat | typing.SupportsIndex = ..., output_limit: typing.SupportsFloat | typing.SupportsIndex = ..., settings: PidSettings = ...) -> None:
        """
        A PID loop from its gains.
        
        Parameters
        ----------
        p, i, d : float
            Gains (≥ 0).
        integral_limit, output_limit : float
            Bounds of the integral term and of the output, output units (inf: unbounded).
        settings : PidSettings, optional
            Derivative filter, anti-windup, angle wrapping.
        """
    def feedback(self, achieved: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        What the actuators achieved for the last output (back-calculation anti-windup).
        
        Parameters
        ----------
        achieved : float
            Output units (N, N·m).
        """
    def reset(self) -> None:
        ...
    def set_gains(self, gains: PidGains) -> None:
        """
        Replace the gains (bumpless).
        
        Parameters
        ----------
        gains : PidGains
            p, i, d, integral_limit, output_limit.
        """
    def step(self, setpoint: typing.SupportsFloat | typing.SupportsIndex, measurement: typing.SupportsFloat | typing.SupportsIndex, dt_s: typing.SupportsFloat | typing.SupportsIndex, feedforward: typing.SupportsFloat | typing.SupportsIndex = 0.0, rate: typing.Any = None) -> PidOutput:
        """
        One PID step.
        
        Parameters
        ----------
        setpoint, measurement : float
            In the loop's unit (m, rad, m/s ...); angles wrap when the settings say ``angle``.
        dt_s : float
            Time since the last step, s (caller's clock).
        feedforward : float
            Added to the output, output units.
        rate : float, optional
            Measured derivative of the measurement; None: a filtered finite difference.
        
        Returns
        -------
        PidOutput
            A copy: output, error, P/I/D terms, status.
        """
    @property
    def filtered_rate(self) -> float:
        ...
    @property
    def gains(self) -> PidGains:
        ...
    @property
    def integral(self) -> float:
        """
        I, in output units.
        """
    @property
    def last(self) -> PidOutput:
        ...
    @property
    def primed(self) -> bool:
        ...
    @property
    def settings(self) -> PidSettings:
        ...
    @property
    def tracking_gain(self) -> float:
        """
        Kt, 1/s.
        """
class ControllerSettings:
    """
    Settings of the Controller.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: ControllerSettings) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Keyword arguments named as the fields; the others keep their defaults (derivative_filter_s=0.05, back_calculation_gain=1, anti_windup=<AntiWindup.back_calculation: 0>, max_dt_s=1, restoring_feedforward=False, bumpless_transfer=True).
        """
    def __repr__(self) -> str:
        ...
    @property
    def anti_windup(self) -> AntiWindup:
        """
        AntiWindup.back_calculation (default) or .conditional (back_calculation_gain unused).
        """
    @anti_windup.setter
    def anti_windup(self, arg0: AntiWindup) -> None:
        ...
    @property
    def back_calculation_gain(self) -> float:
        """
        c in Kt = c / Tt, Tt = sqrt(Kd/Ki) (PID) or Kp/Ki (PI), per DOF; 0 = clamp the integral only (MVP).
        """
    @back_calculation_gain.setter
    def back_calculation_gain(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def bumpless_transfer(self) -> bool:
        """
        On a mode switch the integral absorbs a staying DOF's change of gains.
        """
    @bumpless_transfer.setter
    def bumpless_transfer(self, arg0: bool) -> None:
        ...
    @property
    def derivative_filter_s(self) -> float:
        """
        Tf of the first-order filter on the measured derivative, s (>= 0; 0: no filter).
        """
    @derivative_filter_s.setter
    def derivative_filter_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_dt_s(self) -> float:
        """
        dt above this is a restart (no derivative, no integration), s.
        """
    @max_dt_s.setter
    def max_dt_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def restoring_feedforward(self) -> bool:
        """
        Add g(eta) (cancels weight and buoyancy) on the mode's DOFs.
        """
    @restoring_feedforward.setter
    def restoring_feedforward(self, arg0: bool) -> None:
        ...
class ControlOutput:
    """
    One Controller step (arrays (12,), DOF order).
    """
    @property
    def dofs(self) -> list:
        ...
    @property
    def error(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        (12,) setpoint − state on the mode's DOFs (angles wrapped).
        """
    @property
    def feedforward(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
    @property
    def integral(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
    @property
    def reason(self) -> str:
        ...
    @property
    def restarted(self) -> bool:
        ...
    @property
    def status(self) -> Status:
        ...
    @property
    def tau(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        (12,) desired wrench on the mode's DOFs, 0 elsewhere: world rows x y z (N, NED) and roll pitch yaw (Euler-axis N·m), body rows u v w (N) and p q r (N·m). The allocator's tau_desired.
        """
    @property
    def unsaturated(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
class Controller:
    """
    PID per DOF of the active control mode (gains from the vehicle's control_modes), see
    cpp/include/mvp/control/controller.hpp. World DOFs (x y z roll pitch yaw) act in the world frame with
    derivatives from the state's velocities; body DOFs (u v w p q r) in the body frame. Mode switches are
    bumpless; DOFs leaving a mode are reset. Starts in the vehicle's first mode.
    """
    def __init__(self, vehicle: Vehicle, settings: ControllerSettings = ...) -> None:
        """
        A controller for a vehicle's control modes.
        
        Parameters
        ----------
        vehicle : Vehicle
            From load_vehicle(): its control_modes (PID gains per DOF) and body (restoring feed-forward).
        settings : ControllerSettings, optional
            Derivative filter, anti-windup, feed-forward, bumpless transfer.
        """
    def feedback(self, achieved: numpy.typing.ArrayLike) -> None:
        """
        Anti-windup: what the allocator achieved for the last tau.
        
        Parameters
        ----------
        achieved : array_like, shape (12,)
            AllocationResult.wrench_achieved, N and N·m, DOF order.
        """
    def pid(self, dof: typing.Any) -> Pid:
        """
        One DOF's PID.
        
        Parameters
        ----------
        dof : str or Dof
            Name or alias.
        
        Returns
        -------
        Pid
            A copy (its state and gains).
        """
    def reset(self) -> None:
        """
        Integrals and filters to zero; keeps mode and setpoint.
        """
    def restoring_feedforward(self, attitude: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        The restoring feed-forward g(η).
        
        Parameters
        ----------
        attitude : array_like, shape (3,)
            Roll, pitch, yaw, rad.
        
        Returns
        -------
        numpy.ndarray, shape (12,)
            Weight/buoyancy wrench on every DOF's row, N and N·m.
        """
    def set_mode(self, mode: typing.Any) -> None:
        """
        Switch the control mode.
        
        Parameters
        ----------
        mode : str or int
            Name or index in vehicle.control_modes; ValueError, listing the modes, if there is none.
        """
    def set_setpoint(self, setpoint: numpy.typing.ArrayLike) -> None:
        """
        Set the setpoint (keeps the integrals).
        
        Parameters
        ----------
        setpoint : array_like, shape (12,), or dict
            DOF order (world pose NED m / ZYX Euler rad, body velocities m/s, rad/s), or a dict
            {DOF name or alias: value} that changes only those DOFs. Only the mode's DOFs are used.
        """
    def step(self, state: numpy.typing.ArrayLike, dt_s: typing.SupportsFloat | typing.SupportsIndex) -> ControlOutput:
        """
        One control cycle.
        
        Parameters
        ----------
        state : array_like, shape (12,)
            x y z (NED, m) roll pitch yaw (ZYX Euler, rad) u v w (m/s) p q r (rad/s, body FRD).
        dt_s : float
            Time since the last step, s (caller's clock).
        
        Returns
        -------
        ControlOutput
            A copy: tau (12,), the allocator's desired wrench (world rows in NED, body rows in FRD), the
            errors, integrals and status.
        """
    @property
    def dofs(self) -> list:
        ...
    @property
    def integrals(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        (12,) every DOF's integral term (0 outside the mode).
        """
    @property
    def last(self) -> ControlOutput:
        ...
    @property
    def mode(self) -> str:
        ...
    @property
    def mode_index(self) -> int:
        ...
    @property
    def modes(self) -> list:
        ...
    @property
    def setpoint(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
    @property
    def settings(self) -> ControllerSettings:
        ...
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
    def __init__(self, vehicle: Vehicle, dt: typing.SupportsFloat | typing.SupportsIndex = 0.001, thruster_time_constant: typing.SupportsFloat | typing.SupportsIndex = 0.05, current: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), seed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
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
    def __init__(self, vehicle: Vehicle, settings: SimulatorSettings) -> None:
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
    def set_commands(self, commands: numpy.typing.ArrayLike, servo_setpoints: numpy.typing.ArrayLike = None) -> Status:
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
    def step(self, duration: typing.SupportsFloat | typing.SupportsIndex) -> Status:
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
    def mount(self) -> Pose:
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
    def mount(self) -> Pose:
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
    def mount(self) -> Pose:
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
    def mount(self) -> Pose:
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
    def mount(self) -> Pose:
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
    def mount(self) -> Pose:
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
    def mount(self) -> Pose:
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
class BehaviorStatus:
    """
    Outcome of a behavior's cycle.
    
    Members:
    
      running
    
      done
    
      failed
    """
    __members__: typing.ClassVar[dict[str, BehaviorStatus]]
    done: typing.ClassVar[BehaviorStatus]
    failed: typing.ClassVar[BehaviorStatus]
    running: typing.ClassVar[BehaviorStatus]
    @typing.overload
    def __eq__(self, other: BehaviorStatus) -> bool:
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
    def __ne__(self, other: BehaviorStatus) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class BehaviorInput:
    """
    What a behavior sees each cycle: state (12,) = x y z roll pitch yaw (NED m, ZYX Euler rad) then
    u v w p q r (FRD body m/s, rad/s); time_s (mission clock, s); dt_s (control period, s);
    state_time_s (time in the helm's current state, s); altitude_m (above the seabed, m; NaN unknown);
    position_std_m (horizontal 1-sigma of the navigation estimate, m; 0 unknown).
    """
    def __init__(self) -> None:
        ...
    def value(self, dof: str) -> float:
        """
        The state of one DOF (canonical name or alias).
        """
    @property
    def altitude_m(self) -> float:
        ...
    @altitude_m.setter
    def altitude_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dt_s(self) -> float:
        ...
    @dt_s.setter
    def dt_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def has_last_setpoint(self) -> bool:
        ...
    @property
    def last_setpoint(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        (12,) the helm's setpoints of the previous cycle (valid when has_last_setpoint).
        """
    @property
    def position_std_m(self) -> float:
        ...
    @position_std_m.setter
    def position_std_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def state(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        (12,) navigation state in DOF order.
        """
    @state.setter
    def state(self, arg1: typing.Any) -> None:
        ...
    @property
    def state_time_s(self) -> float:
        ...
    @state_time_s.setter
    def state_time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def time_s(self) -> float:
        ...
    @time_s.setter
    def time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class BehaviorOutput:
    """
    A behavior's proposal for one cycle: set(dof, value) per DOF it sets (SI units, rad; only DOFs the
    behavior declared count), status (BehaviorStatus) and reason (text), progress (an index, -1 none),
    cross_track_m (m, positive to starboard of the followed leg while on its line; NaN: none — the health
    watchdog's corridor judges it).
    """
    reason: str
    status: BehaviorStatus
    def __init__(self) -> None:
        ...
    def set(self, dof: str, value: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Propose `value` for `dof` this cycle.
        """
    @property
    def cross_track_m(self) -> float:
        ...
    @cross_track_m.setter
    def cross_track_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def progress(self) -> int:
        ...
    @progress.setter
    def progress(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def setpoint(self) -> dict:
        """
        {dof: value} proposed this cycle.
        """
class Behavior:
    """
    Base class of guidance behaviors. Subclass it in Python:
    
        class Cruise(mvp_gnc.Behavior):
            def __init__(self, name, speed_m_s):
                super().__init__("cruise", name, ["u"])   # type, instance name, DOFs it may set
                self.speed_m_s = speed_m_s
            def request(self, inp, out):                  # BehaviorInput, BehaviorOutput
                out.set("u", self.speed_m_s)
    
    The helm may own the object (it stays alive while the helm refers to it). An exception in
    request() becomes a failed status with the exception text as reason.
    """
    def __init__(self, type: str, name: str, dofs: typing.Any) -> None:
        ...
    def activate(self, inp: BehaviorInput) -> None:
        """
        Called on entering a state that attaches it.
        """
    def on_sensor(self, sensor: str, time_s: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def request(self, inp: BehaviorInput) -> BehaviorOutput:
        """
        One cycle; returns a BehaviorOutput (Python subclasses override request(inp, out)).
        """
    @property
    def dofs(self) -> list:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def type(self) -> str:
        ...
class PathFollowingBehavior(Behavior):
    """
    Integral LOS path following (guidance/behaviors.hpp).
    """
    line_start_fraction: typing.ClassVar[float] = 0.25
    @property
    def acceptance_radius_m(self) -> float:
        ...
    @property
    def cross_track_m(self) -> float:
        ...
    @property
    def final_acceptance_sigma(self) -> float:
        ...
    @property
    def lookahead_m(self) -> float:
        ...
    @property
    def lookahead_max_m(self) -> float:
        ...
    @property
    def on_line(self) -> bool:
        """
        On the active leg's line: along-track in [line_start_fraction · length, length − acceptance_radius_m] (the part the corridor and the track figures judge).
        """
    @property
    def points(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (n, 3) segment end points in use, NED m (the start position first when from_start).
        """
    @property
    def segment(self) -> int:
        ...
    @property
    def segments(self) -> int:
        ...
    @property
    def waypoints_missed(self) -> int:
        ...
    @property
    def waypoints_reached(self) -> int:
        ...
class PeriodicSurfacingBehavior(Behavior):
    @property
    def surfacing(self) -> bool:
        ...
    @property
    def surfacings(self) -> int:
        ...
class TeleoperationBehavior(Behavior):
    def command(self, values: dict, time_s: typing.SupportsFloat | typing.SupportsIndex) -> bool:
        """
        Operator input {dof: value} (SI units, clamped to the limits) at time_s; False if not finite.
        """
class TimerBehavior(Behavior):
    pass
class DepthBehavior(Behavior):
    pass
class AltitudeBehavior(Behavior):
    pass
class SensorTimeoutBehavior(Behavior):
    pass
class HoldPositionBehavior(Behavior):
    pass
class BehaviorParams:
    """
    A behavior's parameters as the mission gives them, read strictly: every key a factory does not ask
    for is an error, every missing required one too (units in the names).
    """
    def boolean_or(self, key: str, fallback: bool, what: str = 'true or false') -> bool:
        ...
    def error(self, key: str, value: str, expected: str) -> None:
        ...
    def keys(self) -> list:
        ...
    def number(self, key: str, what: str = 'a number') -> float:
        ...
    def number_or(self, key: str, fallback: typing.SupportsFloat | typing.SupportsIndex, what: str = 'a number') -> float:
        ...
    def table(self, key: str, columns: typing.SupportsInt | typing.SupportsIndex, min_rows: typing.SupportsInt | typing.SupportsIndex = 1, what: str = 'a table') -> list[list[float]]:
        ...
    def text(self, key: str, what: str = 'text') -> str:
        ...
    @property
    def path(self) -> str:
        ...
class Helm:
    """
    The helm FSM: states (each a control mode + behaviors at priorities), per-DOF priority arbitration,
    unowned mode DOFs held (declared hold or last setpoint, never 0), transitions by behaviors
    (on_done / on_failed), by the operator (request_transition) and by timeouts. Build it from a mission
    (Mission.build_helm) and give it to SimulatedLoop.set_helm, or step it yourself.
    """
    def behavior(self, name: str) -> Behavior:
        """
        A behavior of the helm.
        
        Parameters
        ----------
        name : str
            The behavior's name in the mission.
        
        Returns
        -------
        Behavior
        """
    def behavior_status(self, name: str) -> tuple[BehaviorStatus, str]:
        """
        What a behavior reported in the last step.
        
        Parameters
        ----------
        name : str
            The behavior's name.
        
        Returns
        -------
        tuple of (BehaviorStatus, str)
            (status, reason).
        """
    def owner(self, dof: str) -> str:
        """
        Who set a DOF in the last cycle.
        
        Parameters
        ----------
        dof : str
            DOF name or alias.
        
        Returns
        -------
        str
            A behavior name, 'hold', 'last' or 'none'.
        """
    def owner_code_name(self, code: typing.SupportsInt | typing.SupportsIndex) -> str:
        """
        Name of an owner code.
        
        Parameters
        ----------
        code : int
            As in the log column helm_owner (-1 last, -2 hold, -3 none).
        
        Returns
        -------
        str
        """
    def request_transition(self, state: str) -> tuple[bool, str]:
        """
        Operator request for a state change (applied at the next step).
        
        Parameters
        ----------
        state : str
            The helm state to go to.
        
        Returns
        -------
        tuple of (bool, str)
            (accepted, reason).
        """
    def sensor_update(self, sensor: str, time_s: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Report a sensor's reading (for sensor-timeout behaviors).
        
        Parameters
        ----------
        sensor : str
            The sensor's name.
        time_s : float
            Time of the reading, s.
        """
    def set_entry_hook(self, state: str, hook: collections.abc.Callable) -> None:
        """
        Call a hook on entering a state.
        
        Parameters
        ----------
        state : str
            The helm state.
        hook : callable
            hook(from_state, to_state, cause).
        """
    def set_exit_hook(self, state: str, hook: collections.abc.Callable) -> None:
        """
        Call a hook on leaving a state.
        
        Parameters
        ----------
        state : str
            The helm state.
        hook : callable
            hook(from_state, to_state, cause).
        """
    def start(self, state: numpy.typing.ArrayLike, time_s: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Enter the initial state.
        
        Parameters
        ----------
        state : array_like, shape (12,)
            The vehicle's state in DOF order (NED pose, ZYX Euler rad, body velocities).
        time_s : float
            Mission time, s.
        """
    def step(self, state: numpy.typing.ArrayLike, time_s: typing.SupportsFloat | typing.SupportsIndex, dt_s: typing.SupportsFloat | typing.SupportsIndex, altitude_m: typing.SupportsFloat | typing.SupportsIndex = ...) -> dict:
        """
        One helm cycle: behaviors, arbitration, transitions.
        
        Parameters
        ----------
        state : array_like, shape (12,)
            The vehicle's (estimated) state in DOF order.
        time_s, dt_s : float
            Mission time and time since the last step, s.
        altitude_m : float
            Height above the seabed, m (NaN: unknown).
        
        Returns
        -------
        dict
            {state, mode, progress, transitioned, setpoint: {dof: value}, owners: {dof: name}}.
        """
    @property
    def behaviors(self) -> list[Behavior]:
        ...
    @property
    def history(self) -> list:
        """
        Transitions: (time_s, from, to, cause, reason).
        """
    @property
    def owner_names(self) -> list:
        """
        Behavior names by owner code (log column helm_owner); -1 last, -2 hold, -3 none.
        """
    @property
    def state(self) -> str:
        ...
    @property
    def states(self) -> list:
        ...
class ThrusterFault:
    """
    A thruster that gives no thrust from from_s until to_s (s from the start; simulation only).
    """
    def __init__(self, thruster: str, from_s: typing.Any = 0.0, to_s: typing.Any = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def from_s(self) -> float:
        ...
    @property
    def thruster(self) -> str:
        ...
    @property
    def to_s(self) -> float:
        ...
class SensorFault:
    """
    A sensor's outage (offset None) or offset (depth m; DVL m/s in its frame; AHRS rpy rad; USBL NED m) from from_s until to_s (s from the start; simulation only).
    """
    def __init__(self, sensor: str, from_s: typing.Any = 0.0, to_s: typing.Any = ..., offset: typing.Any = None) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def from_s(self) -> float:
        ...
    @property
    def kind(self) -> str:
        ...
    @property
    def offset(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def sensor(self) -> str:
        ...
    @property
    def to_s(self) -> float:
        ...
class MotorLinkFault:
    """
    The motor-controller link carrying nothing either way from from_s until to_s (s from the start; simulation only): the board keeps its last commands for its channel timeout (3 s), then neutral; the loop declares the link lost after 0.4 s without telemetry, goes to the helm's fail state and holds thrust at zero.
    """
    def __init__(self, from_s: typing.Any = 0.0, to_s: typing.Any = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def from_s(self) -> float:
        ...
    @property
    def to_s(self) -> float:
        ...
class MissionFaults:
    """
    The faults a simulated mission injects (simulation.faults).
    """
    def __init__(self, thrusters: collections.abc.Sequence[ThrusterFault] = [], sensors: collections.abc.Sequence[SensorFault] = [], motor_link: collections.abc.Sequence[MotorLinkFault] = []) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def motor_link(self) -> list[MotorLinkFault]:
        ...
    @property
    def sensors(self) -> list[SensorFault]:
        ...
    @property
    def thrusters(self) -> list[ThrusterFault]:
        ...
class MountErrors:
    """
    The simulated sensors' true mountings' departure from the vehicle file's (simulation.mount_errors;
    simulation only: the navigation filter keeps the file's mountings). dvl_rpy_rad: roll, pitch, yaw
    (rad) of the true DVL mount after the file's (R_true = R_file · Rz Ry Rx); dvl_scale: added to the
    DVL's scale-factor error (0.01 = +1 %); dvl_time_offset_s: stamp minus true time of each DVL
    velocity, s (> 0: stamped late); gps_lever_arm_m: true antenna minus the file's, body frame, m;
    depth_offset_m: zero offset added to the pressure sensor's depth, m; mag_rpy_rad: roll, pitch, yaw
    of the true magnetometer mount after the file's; mag_hard_iron_T: hard iron added to the unit's,
    its frame, T; mag_soft_iron: (3, 3) symmetric soft-iron deviation added to the unit's (W = I + D).
    """
    def __init__(self, dvl_rpy_rad: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), dvl_scale: typing.SupportsFloat | typing.SupportsIndex = 0.0, dvl_time_offset_s: typing.SupportsFloat | typing.SupportsIndex = 0.0, gps_lever_arm_m: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), depth_offset_m: typing.SupportsFloat | typing.SupportsIndex = 0.0, mag_rpy_rad: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), mag_hard_iron_T: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), mag_soft_iron: numpy.typing.ArrayLike = None) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def any(self) -> bool:
        """
        Whether any error is non-zero.
        """
    @property
    def depth_offset_m(self) -> float:
        ...
    @property
    def dvl_rpy_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def dvl_scale(self) -> float:
        ...
    @property
    def dvl_time_offset_s(self) -> float:
        ...
    @property
    def gps_lever_arm_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def mag_hard_iron_T(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def mag_rpy_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def mag_soft_iron(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
class Mission:
    """
    A mission file (docs/missions.md), loaded strictly.
    """
    def build_helm(self, vehicle: Vehicle) -> Helm:
        """
        A new helm for this mission on `vehicle` (behaviors from the registry).
        """
    def vehicle(self) -> Vehicle:
        """
        The mission's vehicle (its file), thruster slew limits removed when simulation.slew_limits is false.
        """
    @property
    def behaviors(self) -> list:
        """
        [(instance name, type)].
        """
    @property
    def datum(self) -> typing.Any:
        """
        (lat_deg, lon_deg, h_m) or None.
        """
    @property
    def health(self) -> dict:
        """
        The vehicle-health watchdog (docs/missions.md, health); fail_state '' = off.
        """
    @property
    def initial(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def simulation(self) -> dict:
        """
        How `mvp-gnc sim` runs it (docs/missions.md, simulation).
        """
    @property
    def source(self) -> str:
        ...
    @property
    def states(self) -> list:
        ...
    @property
    def vehicle_path(self) -> str:
        ...
    @property
    def waypoints(self) -> dict:
        """
        {list name: (n, 3) NED m about the datum}.
        """
class SimulatedLoop:
    """
    The vehicle loop against the simulator, in C++: the vehicle's GNC loop (navigation → helm →
    controller → allocator, runtime/vehicle_loop.hpp) fed by the simulated plant and sensors, at
    control_rate_Hz, with the plant integrated at physics_rate_Hz (RK4). Use mvp_gnc.sim and
    mvp_gnc.missions for the Python face.
    """
    def __init__(self, vehicle: Vehicle, control_rate_Hz: typing.SupportsFloat | typing.SupportsIndex = 20.0, physics_rate_Hz: typing.SupportsFloat | typing.SupportsIndex = 1000.0, thruster_time_constant_s: typing.SupportsFloat | typing.SupportsIndex = 0.05, current_ned_m_s: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), restoring_feedforward: bool = True, seabed_depth_m: typing.SupportsFloat | typing.SupportsIndex = ..., navigation: str = 'truth', nav_seed: typing.SupportsInt | typing.SupportsIndex = 0, nav_initialisation: str = 'truth', imu_preset: str = '', dvl_preset: str = '', ahrs_preset: str = '', initial_position_std_m: numpy.typing.ArrayLike = (0.5, 0.5, 0.1), initial_velocity_std_m_s: numpy.typing.ArrayLike = (0.05, 0.05, 0.05), initial_attitude_std_rad: numpy.typing.ArrayLike = (0.005, 0.005, 0.01), nav_seafloor_depth_m: typing.SupportsFloat | typing.SupportsIndex = 30.0, sensor_constant_errors: bool = True, faults: MissionFaults = ..., plant_mass_scale: typing.SupportsFloat | typing.SupportsIndex = 1.0, plant_damping_scale: typing.SupportsFloat | typing.SupportsIndex = 1.0, mount_errors: MountErrors = ..., record_readings: bool = False) -> None:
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
    def set_helm(self, helm: Helm) -> None:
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
    def helm(self) -> Helm:
        ...
    @property
    def navigation_counts(self) -> dict:
        """
        Navigation counters since it started: imu_samples, predict_failed, accepted, rejected, nis_sum and nis_dimensions (sum of NIS and of the update dimensions over every computed innovation, gated ones too), nis_mean = their ratio (~1 when consistent) and per-sensor EKF health ('sensors'); empty counts without navigation.
        """
    @property
    def time_s(self) -> float:
        ...
class ConstantVelocityUpdate:
    """
    Outcome of one position fix.
    """
    def __repr__(self) -> str:
        ...
    @property
    def innovation_covariance_m2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        (3, 3) S = P_pp + R, m².
        """
    @property
    def innovation_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) y = z − p̂ at the fix time, m.
        """
    @property
    def nis(self) -> float:
        """
        Normalised innovation squared yᵀS⁻¹y.
        """
    @property
    def reason(self) -> str:
        ...
    @property
    def status(self) -> Status:
        """
        ok (fused) or rejected.
        """
class ConstantVelocityFilter:
    """
    Constant-velocity Kalman filter for position fixes (USBL / acoustic positions): state (p, v) in the
    fixes' Cartesian frame (m, m/s), white-noise acceleration of spectral density
    acceleration_noise_m2_s3 per axis, fixes z = p + n with their own 3×3 covariance, χ²₃ gate on the
    normalised innovation (on by default), Joseph-form update. The first fix initialises (v = 0,
    σ_v = initial_velocity_std_m_s). Fixes must come in time order. Equations in
    cpp/include/mvp/navigation/constant_velocity.hpp.
    """
    def __init__(self, acceleration_noise_m2_s3: typing.SupportsFloat | typing.SupportsIndex = 0.05, initial_velocity_std_m_s: typing.SupportsFloat | typing.SupportsIndex = 1.0, gating: bool = True, gate_probability: typing.SupportsFloat | typing.SupportsIndex = 0.999) -> None:
        """
        A constant-velocity position filter.
        
        Parameters
        ----------
        acceleration_noise_m2_s3 : float
            White-acceleration spectral density, m²/s³.
        initial_velocity_std_m_s : float
            Velocity uncertainty at the first fix, m/s.
        gating : bool
            Reject fixes whose NIS exceeds the χ² gate.
        gate_probability : float
            The gate's probability (3 DOF χ² quantile).
        """
    def predict(self, time_s: typing.SupportsFloat | typing.SupportsIndex) -> Status:
        """
        Predict to a later time.
        
        Parameters
        ----------
        time_s : float
            s.
        
        Returns
        -------
        Status
            ok; fallback for an earlier or non-finite time.
        """
    def reset(self) -> None:
        """
        Forget everything; the next fix initialises.
        """
    def run(self, time_s: numpy.typing.ArrayLike, position_m: numpy.typing.ArrayLike, covariance_m2: numpy.typing.ArrayLike) -> dict:
        """
        Fuse N fixes in order.
        
        Parameters
        ----------
        time_s : array_like, shape (N,)
            s.
        position_m : array_like, shape (N, 3)
            m.
        covariance_m2 : array_like, shape (N, 3, 3)
            m².
        
        Returns
        -------
        dict
            position_m and velocity_m_s (N, 3) (the estimate after each fix), innovation_m (N, 3),
            nis (N,), fused (N,) bool, reason (list of N str).
        """
    def update(self, time_s: typing.SupportsFloat | typing.SupportsIndex, position_m: numpy.typing.ArrayLike, covariance_m2: numpy.typing.ArrayLike) -> ConstantVelocityUpdate:
        """
        Fuse one position fix.
        
        Parameters
        ----------
        time_s : float
            Time of the fix, s.
        position_m : array_like, shape (3,)
            Position, m (the fixes' frame, e.g. local NED).
        covariance_m2 : array_like, shape (3, 3)
            Its covariance, m² (symmetric positive definite).
        
        Returns
        -------
        ConstantVelocityUpdate
            Status (ok: fused, rejected), reason, innovation and NIS.
        """
    @property
    def covariance(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 6]"]:
        """
        (6, 6) covariance of (p, v).
        """
    @property
    def fused(self) -> int:
        """
        Fixes fused so far.
        """
    @property
    def gate_threshold(self) -> float:
        """
        χ²₃ quantile of gate_probability.
        """
    @property
    def initialized(self) -> bool:
        ...
    @property
    def position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) m.
        """
    @property
    def rejected(self) -> int:
        """
        Fixes rejected so far.
        """
    @property
    def state(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 1]"]:
        """
        (6,) (p, v).
        """
    @property
    def time_s(self) -> float:
        """
        Filter time, s.
        """
    @property
    def velocity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) m/s.
        """
def ahrs_settings(sensor: Sensor) -> AhrsSettings:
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
def behavior_types() -> list[str]:
    """
    Behavior types a mission may name.
    
    Returns
    -------
    list of str
        The built-ins and the registered plugins.
    """
def chi_square_quantile(dof: typing.SupportsInt | typing.SupportsIndex, probability: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    Quantile of the χ² distribution.
    
    Parameters
    ----------
    dof : int
        Degrees of freedom, 1, 2 or 3.
    probability : float
        In (0, 1).
    
    Returns
    -------
    float
        x with P(χ²_dof ≤ x) = probability.
    """
def default_magnetic_field() -> dict:
    """
    The simulator's field where GeographicLib's magnetic model data is not installed (dict as magnetic_model_field).
    """
def depth_settings(sensor: Sensor) -> DepthSettings:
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
def dvl_settings(sensor: Sensor) -> DvlSettings:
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
def euler_from_quaternion(quaternion_wxyz: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    ZYX Euler angles of a quaternion.
    
    Parameters
    ----------
    quaternion_wxyz : array_like, shape (4,)
        (w, x, y, z), non-zero (normalised here), body to world.
    
    Returns
    -------
    numpy.ndarray, shape (3,)
        Roll, pitch, yaw, rad.
    """
def euler_from_rotation(rotation: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    ZYX Euler angles of a rotation matrix.
    
    Parameters
    ----------
    rotation : array_like, shape (3, 3)
        Body-to-world rotation.
    
    Returns
    -------
    numpy.ndarray, shape (3,)
        Roll, pitch, yaw, rad; pitch in [-π/2, π/2]; at gimbal lock roll = 0.
    """
def euler_rate_matrix(rpy: numpy.typing.ArrayLike, min_cos_pitch: typing.SupportsFloat | typing.SupportsIndex = 0.008726535498373935) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"], bool]:
    """
    Euler-rate matrix T(Θ) (Fossen Eq. 2.41), Θ̇ = T·(p, q, r); the paper's J in Eq. 1.
    
    Parameters
    ----------
    rpy : array_like, shape (3,)
        Roll, pitch, yaw, rad.
    min_cos_pitch : float
        |cos pitch| is kept at least this, so that T stays finite near ±90° pitch.
    
    Returns
    -------
    tuple of (numpy.ndarray, bool)
        T, shape (3, 3), and whether the pitch guard acted.
    """
def given_magnetic_field(declination_rad: typing.SupportsFloat | typing.SupportsIndex, inclination_rad: typing.SupportsFloat | typing.SupportsIndex, total_T: typing.SupportsFloat | typing.SupportsIndex, source: str = 'given') -> dict:
    """
    The field of a given declination, inclination (rad) and intensity (T), as magnetic_model_field's dict.
    """
def gps_settings(sensor: Sensor) -> GpsSettings:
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
def imu_settings(sensor: Sensor) -> ImuSettings:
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
def load_mission(path: str) -> Mission:
    """
    Loads a mission YAML strictly (raises ConfigError listing every violation).
    """
def load_mission_from_string(yaml: str, source: str = '<string>', base_dir: str = '.') -> Mission:
    """
    Load and validate a mission from YAML text (see load_mission for files).
    
    Parameters
    ----------
    yaml : str or bytes
        The mission YAML.
    source : str
        Name used in error messages.
    base_dir : str
        Folder the mission's relative paths (its vehicle file) are resolved against.
    
    Returns
    -------
    Mission
        ConfigError, listing every violation, otherwise.
    """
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
def magnetometer_settings(sensor: Sensor) -> MagnetometerSettings:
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
def parse_dof(name: str) -> Dof:
    """
    The DOF of a name.
    
    Parameters
    ----------
    name : str
        Canonical (x y z roll pitch yaw u v w p q r) or an alias (surge=u, sway=v, heave=w, depth=z,
        heading=yaw).
    
    Returns
    -------
    Dof
        ValueError, listing the names, otherwise.
    """
def quaternion_from_euler(rpy: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
    """
    Quaternion of ZYX Euler angles.
    
    Parameters
    ----------
    rpy : array_like, shape (3,)
        Roll, pitch, yaw, rad.
    
    Returns
    -------
    numpy.ndarray, shape (4,)
        Unit quaternion (w, x, y, z) of R(rpy) (body to world).
    """
def read_config_file(path: os.PathLike | str | bytes) -> bytes:
    """
    The bytes of a config file: only a regular file (not a device, pipe or folder) of at most MAX_CONFIG_FILE_BYTES. Raises ConfigError (path `file`) otherwise, never echoing content.
    """
def register_behavior(type: str, factory: typing.Any, description: str = '', replace: bool = False) -> None:
    """
    Registers a behavior type for missions.
    
    Parameters
    ----------
    type : str
        The name missions use (``type:`` of a behavior).
    factory : callable
        factory(name, params: BehaviorParams) -> Behavior; read every parameter through params
        (strict: unknown or missing ones are named in the error).
    description : str
        One line for ``behavior_types`` listings.
    replace : bool
        Replace an existing type of that name (else ValueError).
    """
def rotation_from_euler(rpy: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Rotation matrix of ZYX Euler angles.
    
    Parameters
    ----------
    rpy : array_like, shape (3,)
        Roll, pitch, yaw, rad.
    
    Returns
    -------
    numpy.ndarray, shape (3, 3)
        R = Rz(yaw)·Ry(pitch)·Rx(roll): rotates body (FRD) vectors into the world (NED) frame.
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
def usbl_settings(sensor: Sensor) -> UsblSettings:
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
def wrap_angle(angle: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64] | float:
    """
    Wrap angles.
    
    Parameters
    ----------
    angle : float or array_like
        Angle(s), rad.
    
    Returns
    -------
    float or numpy.ndarray
        The same angle(s) in (-π, π].
    """
DEFAULT_CONTROL_RATE_HZ: float = 20.0
DEFAULT_PHYSICS_RATE_HZ: float = 1000.0
DEFAULT_THRUSTER_TIME_CONSTANT_S: float = 0.05
DOF_NAMES: tuple = ('x', 'y', 'z', 'roll', 'pitch', 'yaw', 'u', 'v', 'w', 'p', 'q', 'r')
HAVE_CALIBRATION: bool = True
HAVE_IMAGING: bool = True
HAVE_REFERENCE: bool = True
HAVE_TUNING: bool = True
MAX_CONFIG_FILE_BYTES: int = 4194304
MAX_CURVE_PIECES: int = 4
MIN_COS_PITCH: float = 0.008726535498373935
SIMULATED_MAGNETIC_EPOCH: float = 2025.0
__version__: str = '0.1.0'
