"""
Model identification from logs with Ceres (use mvp_gnc.tuning).
"""
from __future__ import annotations
import collections.abc
import mvp_gnc._core.calibration
import mvp_gnc._core.config
import numpy
import numpy.typing
import typing
__all__: list[str] = ['HAVE_AUTOTUNE', 'IdentificationData', 'IdentificationOptions', 'IdentificationResult', 'IdentifiedModel', 'ScenarioFigures', 'TuningAlgorithm', 'TuningEvaluation', 'TuningOptions', 'TuningResult', 'TuningStep', 'apply_model', 'available_wrench', 'corner_vehicle', 'default_tuning_steps', 'evaluate_gains', 'gains_array', 'identify_model', 'model_acceleration', 'simc_gains', 'simulate_model', 'tune_mode', 'with_gains', 'with_mode']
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
class TuningStep:
    """
    One step of the tuning set and its bounds: dof (name), step (m, rad, m/s or rad/s), settle_s (2 %
    band, s), overshoot_percent (% of the step), sse (steady-state error bound, the DOF's unit),
    duration_s (run after the step, s; 0: 1.4 settle_s + 2 s).
    """
    dof: str
    def __init__(self, dof: str, step: typing.SupportsFloat | typing.SupportsIndex, settle_s: typing.SupportsFloat | typing.SupportsIndex = 30.0, overshoot_percent: typing.SupportsFloat | typing.SupportsIndex = 10.0, sse: typing.SupportsFloat | typing.SupportsIndex = 0.01, duration_s: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def duration_s(self) -> float:
        ...
    @duration_s.setter
    def duration_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def overshoot_percent(self) -> float:
        ...
    @overshoot_percent.setter
    def overshoot_percent(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def settle_s(self) -> float:
        ...
    @settle_s.setter
    def settle_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sse(self) -> float:
        ...
    @sse.setter
    def sse(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def step(self) -> float:
        ...
    @step.setter
    def step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class TuningAlgorithm:
    """
    NLopt algorithm of tune_mode().
    
    Members:
    
      cobyla : LN_COBYLA: the constraints taken directly
    
      auglag_bobyqa : AUGLAG around LN_BOBYQA
    """
    __members__: typing.ClassVar[dict[str, TuningAlgorithm]]
    auglag_bobyqa: typing.ClassVar[TuningAlgorithm]
    cobyla: typing.ClassVar[TuningAlgorithm]
    @typing.overload
    def __eq__(self, other: TuningAlgorithm) -> bool:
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
    def __ne__(self, other: TuningAlgorithm) -> bool:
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
class TuningOptions:
    """
    Settings of tune_mode() and TuningObjective (mvp/tuning/autotune.hpp). Spreads are relative
    half-widths of the robustness corners per velocity DOF u v w p q r, arrays of shape (6,).
    """
    algorithm: TuningAlgorithm
    mode: str
    def __init__(self) -> None:
        ...
    @property
    def control_rate_Hz(self) -> float:
        ...
    @control_rate_Hz.setter
    def control_rate_Hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def corners(self) -> bool:
        """
        Fly the four robustness corners too.
        """
    @corners.setter
    def corners(self, arg0: bool) -> None:
        ...
    @property
    def current_duration_s(self) -> float:
        """
        s (0: no disturbance run).
        """
    @current_duration_s.setter
    def current_duration_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def current_ned_m_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Disturbance current, NED, m/s, shape (3,).
        """
    @current_ned_m_s.setter
    def current_ned_m_s(self, arg1: typing.Any) -> None:
        ...
    @property
    def dof_evaluations(self) -> int:
        """
        Stage 1 budget per DOF (its gains alone on its step and the disturbance).
        """
    @dof_evaluations.setter
    def dof_evaluations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def dof_initial_step(self) -> float:
        """
        Stage 1's NLopt initial step in ln(gain).
        """
    @dof_initial_step.setter
    def dof_initial_step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def effort_weight(self) -> float:
        ...
    @effort_weight.setter
    def effort_weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gain_floor(self) -> float:
        ...
    @gain_floor.setter
    def gain_floor(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gain_range(self) -> float:
        ...
    @gain_range.setter
    def gain_range(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def held_angle_rad(self) -> float:
        ...
    @held_angle_rad.setter
    def held_angle_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def held_position_m(self) -> float:
        ...
    @held_position_m.setter
    def held_position_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def initial_step(self) -> float:
        """
        Stage 2's NLopt initial step in ln(gain).
        """
    @initial_step.setter
    def initial_step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def itae_ratio(self) -> float:
        """
        Per step and model, ITAE <= itae_ratio x the config gains' (tune_mode; 0: no such constraint).
        """
    @itae_ratio.setter
    def itae_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_evaluations(self) -> int:
        """
        Stage 2 budget (every gain on every scenario; 0: no joint stage).
        """
    @max_evaluations.setter
    def max_evaluations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def physics_rate_Hz(self) -> float:
        ...
    @physics_rate_Hz.setter
    def physics_rate_Hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def settle_s(self) -> float:
        """
        Settling bound of the default steps, s.
        """
    @settle_s.setter
    def settle_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def spread_inertia(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 1]"]:
        ...
    @spread_inertia.setter
    def spread_inertia(self, arg1: typing.Any) -> None:
        ...
    @property
    def spread_linear_damping(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 1]"]:
        ...
    @spread_linear_damping.setter
    def spread_linear_damping(self, arg1: typing.Any) -> None:
        ...
    @property
    def spread_quadratic_damping(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 1]"]:
        ...
    @spread_quadratic_damping.setter
    def spread_quadratic_damping(self, arg1: typing.Any) -> None:
        ...
    @property
    def step_time_s(self) -> float:
        ...
    @step_time_s.setter
    def step_time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def steps(self) -> list[TuningStep]:
        """
        list[TuningStep]; empty: default_tuning_steps().
        """
    @steps.setter
    def steps(self, arg0: collections.abc.Sequence[TuningStep]) -> None:
        ...
    @property
    def threads(self) -> int:
        ...
    @threads.setter
    def threads(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def thruster_time_constant_s(self) -> float:
        ...
    @thruster_time_constant_s.setter
    def thruster_time_constant_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def xtol_rel(self) -> float:
        ...
    @xtol_rel.setter
    def xtol_rel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ScenarioFigures:
    """
    Figures of one run: itae (s^2, error over the step), overshoot_percent, settling_time_s (nan: never),
    steady_state_error (the DOF's unit), effort_s, max_held_deviation (disturbance, per bound),
    max_thrust_N; corner 0 nominal, 1..4 M+D-, M-D+, M+D+, M-D-.
    """
    @property
    def corner(self) -> int:
        ...
    @property
    def disturbance(self) -> bool:
        ...
    @property
    def dof(self) -> str:
        ...
    @property
    def effort_s(self) -> float:
        ...
    @property
    def itae(self) -> float:
        ...
    @property
    def max_held_deviation(self) -> float:
        ...
    @property
    def max_thrust_N(self) -> float:
        ...
    @property
    def met(self) -> bool:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def overshoot_percent(self) -> float:
        ...
    @property
    def settling_time_s(self) -> float:
        ...
    @property
    def steady_state_error(self) -> float:
        ...
class TuningEvaluation:
    """
    Judgement of a set of gains: objective (mean over the models of sum ITAE + effort_weight effort),
    constraints (figure / bound - 1 per step: overshoot, settling, sse; then held; then per step ITAE /
    (itae_ratio x the reference's) - 1, -1 without a reference), max_violation, met (the bounds),
    runs (list[ScenarioFigures]), itae_nominal (per mode DOF, s^2; nan: not stepped).
    """
    @property
    def constraints(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def itae_nominal(self) -> list[float]:
        ...
    @property
    def max_violation(self) -> float:
        ...
    @property
    def met(self) -> bool:
        ...
    @property
    def objective(self) -> float:
        ...
    @property
    def runs(self) -> list[ScenarioFigures]:
        ...
class TuningResult:
    """
    What tune_mode() found: initial (config), simc and tuned ControlMode with their evaluations;
    evaluations (objective evaluations; stage 1's fly one DOF's step and the disturbance),
    full_evaluations (of which on every scenario), simulations (runs flown), reused (runs taken from
    those flown already: each (gains, model, run) is flown once), seconds (wall), algorithm,
    termination, start ("config" or "simc"), history (objective per evaluation).
    """
    @property
    def algorithm(self) -> str:
        ...
    @property
    def dofs(self) -> list[str]:
        ...
    @property
    def evaluations(self) -> int:
        ...
    @property
    def full_evaluations(self) -> int:
        ...
    @property
    def history(self) -> list[float]:
        ...
    @property
    def initial(self) -> mvp_gnc._core.config.ControlMode:
        ...
    @property
    def initial_eval(self) -> TuningEvaluation:
        ...
    @property
    def mode(self) -> str:
        ...
    @property
    def reused(self) -> int:
        ...
    @property
    def seconds(self) -> float:
        ...
    @property
    def simc(self) -> mvp_gnc._core.config.ControlMode:
        ...
    @property
    def simc_eval(self) -> TuningEvaluation:
        ...
    @property
    def simulations(self) -> int:
        ...
    @property
    def start(self) -> str:
        ...
    @property
    def steps(self) -> list[TuningStep]:
        ...
    @property
    def termination(self) -> str:
        ...
    @property
    def tuned(self) -> mvp_gnc._core.config.ControlMode:
        ...
    @property
    def tuned_eval(self) -> TuningEvaluation:
        ...
def apply_model(vehicle: mvp_gnc._core.config.Vehicle, model: IdentifiedModel) -> mvp_gnc._core.config.Vehicle:
    """
    A copy of the vehicle with the model's DOFs' added mass (M_ii - M_RB,ii), linear and quadratic damping diagonal terms replaced.
    """
def available_wrench(vehicle: mvp_gnc._core.config.Vehicle, mode: str) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    Largest wrench the allocator gives on each DOF of the mode, at rest and level: shape (12,), N or N m (0 outside the mode).
    """
def corner_vehicle(vehicle: mvp_gnc._core.config.Vehicle, mode: str, options: TuningOptions, corner: typing.SupportsInt | typing.SupportsIndex, dofs: collections.abc.Sequence[str] = []) -> mvp_gnc._core.config.Vehicle:
    """
    The vehicle on robustness corner 0 (nominal) .. 4 (M+D-, M-D+, M+D+, M-D-) for the mode's velocity DOFs (or those of `dofs`, e.g. all six), spreads from options.
    """
def default_tuning_steps(vehicle: mvp_gnc._core.config.Vehicle, mode: str, settle_s: typing.SupportsFloat | typing.SupportsIndex = 30.0) -> list[TuningStep]:
    """
    One step per DOF of the mode with the control_figures bounds (list[TuningStep]).
    """
def evaluate_gains(vehicle: mvp_gnc._core.config.Vehicle, options: TuningOptions, gains: numpy.typing.ArrayLike) -> TuningEvaluation:
    """
    Fly every scenario of the objective with gains (n_dofs, 3) and judge them (TuningEvaluation).
    """
def gains_array(mode: mvp_gnc._core.config.ControlMode) -> numpy.typing.NDArray[numpy.float64]:
    """
    p, i, d per DOF of a ControlMode (DOF order): shape (n_dofs, 3).
    """
def identify_model(vehicle: mvp_gnc._core.config.Vehicle, data: IdentificationData, options: IdentificationOptions) -> IdentificationResult:
    """
    Fit the simulator's model of options.dofs to the data, starting from the vehicle's values (mvp/tuning/identification.hpp). Raises ValueError naming the field on bad input.
    """
def model_acceleration(vehicle: mvp_gnc._core.config.Vehicle, model: IdentifiedModel, velocity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[6, 1]"], pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[6, 1]"], wrench: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[6, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    The model's acceleration of its DOFs at one state (velocity (6,), pose (6,), lagged wrench (6,)).
    """
def simc_gains(vehicle: mvp_gnc._core.config.Vehicle, mode: str, steps: collections.abc.Sequence[TuningStep] = [], control_rate_Hz: typing.SupportsFloat | typing.SupportsIndex = 20.0, thruster_time_constant_s: typing.SupportsFloat | typing.SupportsIndex = 0.05) -> numpy.typing.NDArray[numpy.float64]:
    """
    SIMC (Skogestad 2003) p, i, d per DOF of the mode on a first-order-plus-delay fit of the model: shape (n_dofs, 3).
    """
def simulate_model(vehicle: mvp_gnc._core.config.Vehicle, data: IdentificationData, model: IdentifiedModel, begin: typing.SupportsInt | typing.SupportsIndex, end: typing.SupportsInt | typing.SupportsIndex, substep_s: typing.SupportsFloat | typing.SupportsIndex = 0.025) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    Open-loop prediction of the model's DOFs over samples [begin, end), from the measured velocity at begin: shape (end - begin, len(model.dofs)).
    """
def tune_mode(vehicle: mvp_gnc._core.config.Vehicle, options: TuningOptions, progress: typing.Any = None) -> TuningResult:
    """
    Tune the p, i, d of options.mode on the vehicle's model with NLopt; progress(evaluation, objective, max_violation) after each evaluation. Raises ValueError naming the field on bad input (unknown mode, a step outside the mode).
    """
def with_gains(vehicle: mvp_gnc._core.config.Vehicle, mode: str, gains: numpy.typing.ArrayLike) -> mvp_gnc._core.config.Vehicle:
    """
    A copy of the vehicle with the mode's p, i, d replaced by gains (n_dofs, 3) in DOF order.
    """
def with_mode(vehicle: mvp_gnc._core.config.Vehicle, mode: mvp_gnc._core.config.ControlMode) -> mvp_gnc._core.config.Vehicle:
    """
    A copy of the vehicle with mode.name's gains (p, i, d and limits) replaced by mode's.
    """
HAVE_AUTOTUNE: bool = True
