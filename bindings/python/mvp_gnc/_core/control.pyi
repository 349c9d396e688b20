"""
Control: PID per DOF with anti-windup and the vehicle's controller.
"""
from __future__ import annotations
import mvp_gnc._core.config
import mvp_gnc._core.core
import numpy
import numpy.typing
import typing
__all__: list[str] = ['AntiWindup', 'ControlOutput', 'Controller', 'ControllerSettings', 'Pid', 'PidOutput', 'PidSettings']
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
    def status(self) -> mvp_gnc._core.core.Status:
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
    def __init__(self, gains: mvp_gnc._core.config.PidGains, settings: PidSettings = ...) -> None:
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
    def set_gains(self, gains: mvp_gnc._core.config.PidGains) -> None:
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
    def gains(self) -> mvp_gnc._core.config.PidGains:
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
    def status(self) -> mvp_gnc._core.core.Status:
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
    def __init__(self, vehicle: mvp_gnc._core.config.Vehicle, settings: ControllerSettings = ...) -> None:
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
