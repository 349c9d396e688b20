"""
Core: DOF names and parsing, rotations (ZYX Euler, quaternions), statuses, configuration errors.
"""
from __future__ import annotations
import numpy
import numpy.typing
import typing
__all__: list[str] = ['ConfigError', 'ConfigIssue', 'DOF_NAMES', 'Dof', 'MIN_COS_PITCH', 'Status', 'chi_square_quantile', 'euler_from_quaternion', 'euler_from_rotation', 'euler_rate_matrix', 'parse_dof', 'quaternion_from_euler', 'rotation_from_euler', 'wrap_angle']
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
DOF_NAMES: tuple = ('x', 'y', 'z', 'roll', 'pitch', 'yaw', 'u', 'v', 'w', 'p', 'q', 'r')
MIN_COS_PITCH: float = 0.008726535498373935
