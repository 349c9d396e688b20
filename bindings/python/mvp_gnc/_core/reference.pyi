"""
Offline Ipopt reference for articulated-thruster allocation (not for the vehicle loop): the
non-convex problem that the real-time Allocator convexifies — signed thruster forces and servo
angles as variables, the servo rate limit over a receding horizon of a few cycles — and the
comparison that reports what the convex formulation gives up (see
cpp/include/mvp/reference/articulated_reference.hpp).
"""
from __future__ import annotations
import mvp_gnc._core.allocation
import mvp_gnc._core.config
import numpy
import numpy.typing
import typing
__all__: list[str] = ['ArticulatedReference', 'ReferenceSettings', 'ReferenceThrust', 'articulated_auv_manoeuvres', 'compare', 'run_convex']
class ReferenceThrust:
    """
    Thrust directions allowed to articulated thrusters.
    
    Members:
    
      as_configured
    
      forward_only
    
      reversible
    """
    __members__: typing.ClassVar[dict[str, ReferenceThrust]]
    as_configured: typing.ClassVar[ReferenceThrust]
    forward_only: typing.ClassVar[ReferenceThrust]
    reversible: typing.ClassVar[ReferenceThrust]
    @typing.overload
    def __eq__(self, other: ReferenceThrust) -> bool:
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
    def __ne__(self, other: ReferenceThrust) -> bool:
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
class ReferenceSettings:
    """
    Settings of the Ipopt reference.
    """
    convex_seed: bool
    target_seed: bool
    thrust: ReferenceThrust
    def __init__(self, horizon: typing.SupportsInt | typing.SupportsIndex = 4, thrust: typing.Any = 'reversible', allocator: mvp_gnc._core.allocation.AllocatorSettings = ..., convex_seed: bool = True, target_seed: bool = True, max_iterations: typing.SupportsInt | typing.SupportsIndex = 200, tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-08, print_level: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    @property
    def allocator(self) -> mvp_gnc._core.allocation.AllocatorSettings:
        """
        W, ε and the convex seed's settings (as the Allocator's).
        """
    @allocator.setter
    def allocator(self, arg0: mvp_gnc._core.allocation.AllocatorSettings) -> None:
        ...
    @property
    def horizon(self) -> int:
        """
        Cycles per window H (>= 1).
        """
    @horizon.setter
    def horizon(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        ...
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def print_level(self) -> int:
        ...
    @print_level.setter
    def print_level(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def tolerance(self) -> float:
        ...
    @tolerance.setter
    def tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ArticulatedReference:
    """
    Receding-horizon Ipopt solution of the articulated allocation problem for a vehicle:
    minimise Σ_t ‖W(τ*_t − M(α_t) F_t)‖² + ε‖F_t‖² over signed forces F and servo angles α, with force
    limits, angle limits and |α_t − α_{t−1}| ≤ ω δt. W and ε as the Allocator's.
    """
    def __init__(self, vehicle: mvp_gnc._core.config.Vehicle, settings: ReferenceSettings = ...) -> None:
        ...
    def angle_limits(self, thruster: typing.SupportsInt | typing.SupportsIndex) -> tuple[float, float]:
        """
        (min, max) rad.
        """
    def force_limits(self, thruster: typing.SupportsInt | typing.SupportsIndex) -> tuple[float, float]:
        """
        (min, max) N in this reference's thrust mode.
        """
    def run(self, wrenches: numpy.typing.ArrayLike, dofs: typing.Any, attitudes: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), dt: typing.SupportsFloat | typing.SupportsIndex = 0.1, initial_angles_rad: numpy.typing.ArrayLike = None) -> dict:
        """
        Receding horizon over T cycles. wrenches: (T, 12) desired wrenches, DOF order (N, N·m); dofs: a control mode name or DOF names; attitudes: (3,) or (T, 3) rad; dt: control period, s; initial_angles_rad: (N,) or None (all 0). Returns a dict: forces_N (T, N), servo_angles_rad (T, N), wrench_achieved (T, 12), residual (T, 12), weighted_error (T,), rms_error, max_error, max_rate_violation, max_angle_violation, max_force_violation, windows, unsolved_windows, iterations, time_s.
        """
    def solve_window(self, wrenches: numpy.typing.ArrayLike, dofs: typing.Any, attitudes: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), dt: typing.SupportsFloat | typing.SupportsIndex = 0.1, angles_rad: numpy.typing.ArrayLike = None, previous_forces_N: numpy.typing.ArrayLike = None) -> dict:
        """
        One window of H = len(wrenches) cycles from servo angles angles_rad (N,). Returns a dict: forces_N (H, N), servo_angles_rad (H, N), weighted_error (H,), objective, start, ipopt_status, iterations, solved.
        """
    @property
    def dof_weights(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
    @property
    def settings(self) -> ReferenceSettings:
        ...
def articulated_auv_manoeuvres(cycles: typing.SupportsInt | typing.SupportsIndex = 60, dt: typing.SupportsFloat | typing.SupportsIndex = 0.1) -> list:
    """
    The seven manoeuvres for examples/articulated_auv (mode flight5): list of dicts with name, description, wrenches (cycles, 12), attitudes (3,) or (cycles, 3).
    """
def compare(vehicle: mvp_gnc._core.config.Vehicle, dofs: typing.Any = 'flight5', manoeuvres: typing.Any = None, dt: typing.SupportsFloat | typing.SupportsIndex = 0.1, cycles: typing.SupportsInt | typing.SupportsIndex = 60, settings: ReferenceSettings = ...) -> list:
    """
    Per manoeuvre: (a) the real-time convex Allocator as configured, (b) the Ipopt reference with
    reversible thrusters, (c) the Ipopt reference with forward thrust only, all from servo angles 0.
    manoeuvres: None (articulated_auv_manoeuvres(cycles, dt)) or a list of dicts with wrenches (T, 12)
    and optional name, attitudes. Returns one record per manoeuvre (pandas.DataFrame-ready scalars:
    demand_rms, convex_rms/max, reference_rms/max, forward_rms/max — weighted wrench errors ‖W(τ* − τ)‖
    — ratio_rms = convex_rms / reference_rms (errors below 1e-6 (1 + demand_rms) count as 0: inf when
    only the reference meets the demand, 1 when both do),
    violations, times, and the full runs under convex, reference, reference_forward).
    """
def run_convex(vehicle: mvp_gnc._core.config.Vehicle, wrenches: numpy.typing.ArrayLike, dofs: typing.Any, attitudes: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), dt: typing.SupportsFloat | typing.SupportsIndex = 0.1, settings: mvp_gnc._core.allocation.AllocatorSettings = ..., initial_angles_rad: numpy.typing.ArrayLike = None) -> dict:
    """
    The real-time convex Allocator run cycle by cycle (vehicle as configured); the same dict as ArticulatedReference.run (windows = iterations = 0).
    """
