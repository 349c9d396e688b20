"""
Actuators: thrust curves (command <-> force; shapes, Bernstein pieces, current) and thrust commands.
"""
from __future__ import annotations
import collections.abc
import mvp_gnc._core.core
import numpy
import numpy.typing
import typing
__all__: list[str] = ['MAX_CURVE_PIECES', 'ThrustCommand', 'ThrustCurve', 'ThrustCurveCurrent', 'ThrustCurvePieces', 'ThrustCurveShape', 'ThrustCurveSpec']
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
    def status(self) -> mvp_gnc._core.core.Status:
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
    def set_voltage(self, voltage_V: typing.SupportsFloat | typing.SupportsIndex) -> mvp_gnc._core.core.Status:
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
MAX_CURVE_PIECES: int = 4
