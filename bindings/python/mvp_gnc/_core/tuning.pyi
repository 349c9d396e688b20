"""
Model identification from logs with Ceres (use mvp_gnc.tuning).
"""
from __future__ import annotations
import collections.abc
import mvp_gnc._core
import mvp_gnc._core.calibration
import numpy
import numpy.typing
import typing
__all__: list[str] = ['IdentificationData', 'IdentificationOptions', 'IdentificationResult', 'IdentifiedModel', 'apply_model', 'identify_model', 'model_acceleration', 'simulate_model']
class IdentificationData:
    """
    Uniformly sampled log data for identify_model: N samples of period dt_s. pose (N, 6) x y z roll
    pitch yaw (NED, ZYX Euler; m, rad); velocity (N, 6) body u v w p q r (FRD; m/s, rad/s); wrench (N, 6)
    commanded body wrench X Y Z K M N (N, N m); segments: [begin, end) sample ranges to fit.
    """
    def __init__(self) -> None:
        ...
    @property
    def dt_s(self) -> float:
        ...
    @dt_s.setter
    def dt_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def pose(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @pose.setter
    def pose(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"]) -> None:
        ...
    @property
    def segments(self) -> list[tuple[int, int]]:
        ...
    @segments.setter
    def segments(self, arg0: collections.abc.Sequence[tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex]]) -> None:
        ...
    @property
    def velocity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @velocity.setter
    def velocity(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"]) -> None:
        ...
    @property
    def wrench(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @wrench.setter
    def wrench(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"]) -> None:
        ...
class IdentificationOptions:
    """
    Settings of identify_model().
    """
    fit_delay: bool
    fit_inertia: bool
    fit_lag: bool
    fit_linear_damping: bool
    fit_quadratic_damping: bool
    def __init__(self) -> None:
        ...
    @property
    def continuity_weight(self) -> float:
        ...
    @continuity_weight.setter
    def continuity_weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def correlation_threshold(self) -> float:
        ...
    @correlation_threshold.setter
    def correlation_threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def delay_s(self) -> float:
        """
        Initial (or fixed) input delay, s.
        """
    @delay_s.setter
    def delay_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dofs(self) -> list[str]:
        """
        Velocity DOFs identified together (1 to 3 of u v w p q r; aliases accepted).
        """
    @dofs.setter
    def dofs(self, arg1: collections.abc.Sequence[str]) -> None:
        ...
    @property
    def fit_bias(self) -> bool:
        """
        Fit a constant wrench bias per DOF (net buoyancy, trim).
        """
    @fit_bias.setter
    def fit_bias(self, arg0: bool) -> None:
        ...
    @property
    def lag_s(self) -> float:
        """
        Initial (or fixed) thruster lag T, s.
        """
    @lag_s.setter
    def lag_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def loss(self) -> mvp_gnc._core.calibration.RobustLoss:
        """
        mvp_gnc.calibration.RobustLoss.
        """
    @loss.setter
    def loss(self, arg0: mvp_gnc._core.calibration.RobustLoss) -> None:
        ...
    @property
    def loss_scale(self) -> float:
        """
        Units of the noise sigma.
        """
    @loss_scale.setter
    def loss_scale(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_delay_s(self) -> float:
        ...
    @max_delay_s.setter
    def max_delay_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        ...
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_lag_s(self) -> float:
        ...
    @max_lag_s.setter
    def max_lag_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_lag_s(self) -> float:
        ...
    @min_lag_s.setter
    def min_lag_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def shoot_s(self) -> float:
        """
        Multiple-shooting interval, s.
        """
    @shoot_s.setter
    def shoot_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def substep_s(self) -> float:
        """
        Largest RK4 step, s.
        """
    @substep_s.setter
    def substep_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class IdentifiedModel:
    """
    Identified parameters per DOF of `dofs`: inertia M_ii = m_RB + m_A (kg, kg m^2), linear_damping,
    quadratic_damping (positive magnitudes), bias (N, N m); shared lag_s and delay_s (s).
    """
    def __init__(self) -> None:
        ...
    @property
    def bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @bias.setter
    def bias(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    @property
    def delay_s(self) -> float:
        ...
    @delay_s.setter
    def delay_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dofs(self) -> list[str]:
        ...
    @dofs.setter
    def dofs(self, arg1: collections.abc.Sequence[str]) -> None:
        ...
    @property
    def inertia(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @inertia.setter
    def inertia(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    @property
    def lag_s(self) -> float:
        ...
    @lag_s.setter
    def lag_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def linear_damping(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @linear_damping.setter
    def linear_damping(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    @property
    def quadratic_damping(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @quadratic_damping.setter
    def quadratic_damping(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
class IdentificationResult:
    """
    What identify_model() found.
    """
    @property
    def correlation(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def covariance_ok(self) -> bool:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def model(self) -> IdentifiedModel:
        ...
    @property
    def names(self) -> list[str]:
        """
        Parameter names (M_u, Dl_u, Dq_u, b_u, ..., lag_s, delay_s).
        """
    @property
    def noise_std(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        Noise level per DOF used to weight the fit.
        """
    @property
    def not_separable(self) -> list[str]:
        ...
    @property
    def residuals(self) -> int:
        ...
    @property
    def rms_normalised(self) -> float:
        ...
    @property
    def sigma(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        1 sigma; nan where held fixed or undetermined.
        """
    @property
    def termination(self) -> str:
        ...
    @property
    def values(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
def apply_model(vehicle: mvp_gnc._core.Vehicle, model: IdentifiedModel) -> mvp_gnc._core.Vehicle:
    """
    A copy of the vehicle with the model's DOFs' added mass (M_ii - M_RB,ii), linear and quadratic damping diagonal terms replaced.
    """
def identify_model(vehicle: mvp_gnc._core.Vehicle, data: IdentificationData, options: IdentificationOptions) -> IdentificationResult:
    """
    Fit the simulator's model of options.dofs to the data, starting from the vehicle's values (mvp/tuning/identification.hpp). Raises ValueError naming the field on bad input.
    """
def model_acceleration(vehicle: mvp_gnc._core.Vehicle, model: IdentifiedModel, velocity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[6, 1]"], pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[6, 1]"], wrench: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[6, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    The model's acceleration of its DOFs at one state (velocity (6,), pose (6,), lagged wrench (6,)).
    """
def simulate_model(vehicle: mvp_gnc._core.Vehicle, data: IdentificationData, model: IdentifiedModel, begin: typing.SupportsInt | typing.SupportsIndex, end: typing.SupportsInt | typing.SupportsIndex, substep_s: typing.SupportsFloat | typing.SupportsIndex = 0.025) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    Open-loop prediction of the model's DOFs over samples [begin, end), from the measured velocity at begin: shape (end - begin, len(model.dofs)).
    """
