"""
Guidance: behaviors (Python subclasses work), the helm, missions and their faults.
"""
from __future__ import annotations
import collections.abc
import mvp_gnc._core.config
import numpy
import numpy.typing
import typing
__all__: list[str] = ['AltitudeBehavior', 'Behavior', 'BehaviorInput', 'BehaviorOutput', 'BehaviorParams', 'BehaviorStatus', 'DepthBehavior', 'Helm', 'HoldPositionBehavior', 'Mission', 'MissionFaults', 'MotorLinkFault', 'MountErrors', 'PathFollowingBehavior', 'PeriodicSurfacingBehavior', 'SensorFault', 'SensorTimeoutBehavior', 'TeleoperationBehavior', 'ThrusterFault', 'TimerBehavior', 'behavior_types', 'load_mission', 'load_mission_from_string', 'register_behavior']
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
    def build_helm(self, vehicle: mvp_gnc._core.config.Vehicle) -> Helm:
        """
        A new helm for this mission on `vehicle` (behaviors from the registry).
        """
    def vehicle(self) -> mvp_gnc._core.config.Vehicle:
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
def behavior_types() -> list[str]:
    """
    Behavior types a mission may name.
    
    Returns
    -------
    list of str
        The built-ins and the registered plugins.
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
