"""
Allocation: body wrench -> thruster forces (weighted QP with limits) and the dense QP solver.
"""
from __future__ import annotations
import collections.abc
import mvp_gnc._core.config
import mvp_gnc._core.core
import numpy
import numpy.typing
import typing
__all__: list[str] = ['AllocationResult', 'Allocator', 'AllocatorSettings', 'DenseQpSolver', 'QpSettings', 'QpStatus']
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
    def status(self) -> mvp_gnc._core.core.Status:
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
    def __init__(self, vehicle: mvp_gnc._core.config.Vehicle, settings: AllocatorSettings = ...) -> None:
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
