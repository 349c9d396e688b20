"""
Ceres fits of the calibration tools (use mvp_gnc.calibration).
"""
from __future__ import annotations
import collections.abc
import mvp_gnc._core.actuators
import numpy
import numpy.typing
import typing
__all__: list[str] = ['MIN_INCREMENT', 'RobustLoss', 'ThrustBranchFit', 'ThrustFit', 'ThrustFitOptions', 'ThrustObjective', 'TrackAlignment', 'TrackAlignmentOptions', 'align_tracks', 'apply_alignment', 'bernstein_to_monomial', 'calibrate_magnetometer', 'calibrate_sensors', 'fit_thrust_curve']
class RobustLoss:
    """
    Robust loss of the thrust fit.
    
    Members:
    
      none : plain least squares
    
      huber : quadratic below the scale, linear above
    
      cauchy : log(1 + r²/a²): strong outlier rejection
    
      soft_l1 : smooth L1
    """
    __members__: typing.ClassVar[dict[str, RobustLoss]]
    cauchy: typing.ClassVar[RobustLoss]
    huber: typing.ClassVar[RobustLoss]
    none: typing.ClassVar[RobustLoss]
    soft_l1: typing.ClassVar[RobustLoss]
    @typing.overload
    def __eq__(self, other: RobustLoss) -> bool:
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
    def __ne__(self, other: RobustLoss) -> bool:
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
class ThrustObjective:
    """
    What the final thrust fit minimises.
    
    Members:
    
      least_squares : the robust least-squares cost
    
      minimax : the largest error over the inliers (Lawson's reweighting after the robust fit)
    """
    __members__: typing.ClassVar[dict[str, ThrustObjective]]
    least_squares: typing.ClassVar[ThrustObjective]
    minimax: typing.ClassVar[ThrustObjective]
    @typing.overload
    def __eq__(self, other: ThrustObjective) -> bool:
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
    def __ne__(self, other: ThrustObjective) -> bool:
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
class ThrustFitOptions:
    """
    Settings of fit_thrust_curve().
    """
    def __init__(self) -> None:
        ...
    @property
    def command_max(self) -> float:
        """
        Highest command (> 0).
        """
    @command_max.setter
    def command_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def command_min(self) -> float:
        """
        Lowest command (<= 0).
        """
    @command_min.setter
    def command_min(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def continuous_at_dead_band(self) -> bool:
        """
        Force -> 0 at the dead-band edge (no jump).
        """
    @continuous_at_dead_band.setter
    def continuous_at_dead_band(self, arg0: bool) -> None:
        ...
    @property
    def dead_band_degree_voltage(self) -> int:
        """
        Degree (0 or 1) of the dead-band edges in V.
        """
    @dead_band_degree_voltage.setter
    def dead_band_degree_voltage(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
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
    def degree(self) -> int:
        """
        Bernstein degree in u per branch (1..15); 0: chosen by cross-validation.
        """
    @degree.setter
    def degree(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def degree_tolerance(self) -> float:
        """
        Lowest degree whose CV score is within (1 + tol) x the best.
        """
    @degree_tolerance.setter
    def degree_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def degree_voltage(self) -> int:
        """
        Polynomial degree of the surface in V; -1: min(2, voltages - 1).
        """
    @degree_voltage.setter
    def degree_voltage(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def fit_dead_band(self) -> bool:
        """
        Fit the dead band (False: use dead_band_min/max).
        """
    @fit_dead_band.setter
    def fit_dead_band(self, arg0: bool) -> None:
        ...
    @property
    def folds(self) -> int:
        """
        K of the K-fold cross-validation.
        """
    @folds.setter
    def folds(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def loss(self) -> RobustLoss:
        """
        RobustLoss.
        """
    @loss.setter
    def loss(self, arg0: RobustLoss) -> None:
        ...
    @property
    def loss_scale(self) -> float:
        """
        Robust-loss scale, a fraction of the branch's full thrust.
        """
    @loss_scale.setter
    def loss_scale(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_degree(self) -> int:
        """
        Highest degree tried by CV (<= 15).
        """
    @max_degree.setter
    def max_degree(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        """
        Ceres iterations per solve.
        """
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_pieces(self) -> int:
        """
        Most pieces per branch (1: one polynomial); single-voltage fits only.
        """
    @max_pieces.setter
    def max_pieces(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_degree(self) -> int:
        """
        Lowest degree tried by CV.
        """
    @min_degree.setter
    def min_degree(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def minimax_absolute(self) -> float:
        """
        Minimax tolerance band: sigma = clip(relative |F|, absolute / 4, absolute), fractions of full thrust.
        """
    @minimax_absolute.setter
    def minimax_absolute(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def minimax_iterations(self) -> int:
        """
        Lawson iterations of the minimax refinement.
        """
    @minimax_iterations.setter
    def minimax_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def minimax_relative(self) -> float:
        ...
    @minimax_relative.setter
    def minimax_relative(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def monotone_from_forward(self) -> float:
        """
        |command| from which the forward branch is certified monotone (at most its dead-band edge; nan: the edge).
        """
    @monotone_from_forward.setter
    def monotone_from_forward(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def monotone_from_reverse(self) -> float:
        """
        |command| from which the reverse branch is certified monotone (nan: the edge).
        """
    @monotone_from_reverse.setter
    def monotone_from_reverse(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def objective(self) -> ThrustObjective:
        """
        ThrustObjective.
        """
    @objective.setter
    def objective(self, arg0: ThrustObjective) -> None:
        ...
    @property
    def outlier_threshold(self) -> float:
        """
        Minimax: robust-fit residuals above this fraction of full thrust are outliers.
        """
    @outlier_threshold.setter
    def outlier_threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def piece_target(self) -> float:
        """
        Knots are added while the branch's max error over its inliers exceeds this fraction of full thrust.
        """
    @piece_target.setter
    def piece_target(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ThrustBranchFit:
    """
    One fitted branch (forward u > 0 or reverse u < 0): F = sign * sum_kj C[k, j] B_k^n(s) B_j^p(t),
    s = (|u| - base) / (extent - base), t = (V - V_lo) / (V_hi - V_lo); 0 inside the dead band.
    """
    @property
    def base(self) -> float:
        """
        |command| where the Bernstein domain starts.
        """
    @property
    def coefficients_N(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Bernstein coefficients C, N, shape (n + 1, p + 1); non-decreasing in k.
        """
    @property
    def cv_degrees(self) -> list[int]:
        """
        Degrees tried (empty: given).
        """
    @property
    def cv_scores(self) -> list[float]:
        """
        Mean held-out robust loss of each degree (units of full thrust squared).
        """
    @property
    def dead_band_coefficients(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        |dead-band edge|(t), monomial coefficients in t.
        """
    @property
    def dead_band_estimates(self) -> list[float]:
        """
        |command| of each voltage's profiled dead-band edge.
        """
    @property
    def dead_band_voltages_V(self) -> list[float]:
        ...
    @property
    def degree(self) -> int:
        """
        Bernstein degree n in u.
        """
    @property
    def degree_voltage(self) -> int:
        """
        Degree p in V.
        """
    @property
    def extent(self) -> float:
        """
        |command| at the end of the range.
        """
    @property
    def force_scale_N(self) -> float:
        """
        Largest |F| in the data, N.
        """
    @property
    def iterations(self) -> int:
        ...
    @property
    def knots(self) -> list[float]:
        """
        |command| knots base < ... < extent of the pieces (two: one piece).
        """
    @property
    def max_abs_N(self) -> float:
        """
        Largest |residual| on this side, N.
        """
    @property
    def outliers(self) -> int:
        """
        Samples left out of the minimax refinement.
        """
    @property
    def pieces(self) -> list[list[float]]:
        """
        Bernstein coefficients (N, sign * F) of each piece (single-voltage fits).
        """
    @property
    def present(self) -> bool:
        """
        False: no branch (one-way thruster).
        """
    @property
    def rms_N(self) -> float:
        """
        RMS residual on this side, N.
        """
    @property
    def samples(self) -> int:
        ...
    @property
    def sign(self) -> float:
        """
        +1 forward, -1 reverse.
        """
    @property
    def termination(self) -> str:
        """
        Ceres termination message.
        """
class ThrustFit:
    """
    A fitted thrust surface F(u, V) (see fit_thrust_curve).
    """
    def dead_band(self, voltage_V: typing.SupportsFloat | typing.SupportsIndex = ...) -> tuple[float, float]:
        """
        (min, max) commands of the dead band at V.
        """
    def force(self, command: numpy.typing.ArrayLike, voltage_V: typing.SupportsFloat | typing.SupportsIndex = ...) -> numpy.typing.NDArray[numpy.float64] | float:
        """
        F(u, V) in N (command scalar or array; V in volts, ignored without voltages).
        """
    def shape(self, voltage_V: typing.SupportsFloat | typing.SupportsIndex = ...) -> mvp_gnc._core.actuators.ThrustCurveShape:
        """
        The slice at V as a ThrustCurveShape (monomial forward/reverse in u, low -> high).
        """
    def spec(self, voltages: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex] = [], nominal_voltage_V: typing.SupportsFloat | typing.SupportsIndex = ...) -> mvp_gnc._core.actuators.ThrustCurveSpec:
        """
        A ThrustCurveSpec: one shape, or a voltage table at `voltages` (V, increasing; default: the data voltages).
        """
    @property
    def command_range(self) -> tuple[float, float]:
        ...
    @property
    def forward(self) -> ThrustBranchFit:
        ...
    @property
    def reverse(self) -> ThrustBranchFit:
        ...
    @property
    def voltage_aware(self) -> bool:
        ...
    @property
    def voltage_range(self) -> tuple[float, float]:
        """
        (min, max) data voltage, V (nan: single unknown voltage).
        """
    @property
    def voltages_V(self) -> list[float]:
        """
        Distinct data voltages, V.
        """
class TrackAlignmentOptions:
    """
    Settings of align_tracks().
    """
    def __init__(self) -> None:
        ...
    @property
    def estimate_time_offset(self) -> bool:
        """
        estimate the time offset (timed tracks only)
        """
    @estimate_time_offset.setter
    def estimate_time_offset(self, arg0: bool) -> None:
        ...
    @property
    def loss(self) -> RobustLoss:
        """
        robust loss on each fix
        """
    @loss.setter
    def loss(self, arg0: RobustLoss) -> None:
        ...
    @property
    def loss_scale(self) -> float:
        """
        robust-loss scale, units of sigma
        """
    @loss_scale.setter
    def loss_scale(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_time_offset_s(self) -> float:
        """
        |time offset| searched and bounded, s
        """
    @max_time_offset_s.setter
    def max_time_offset_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_track_gap_s(self) -> float:
        """
        a fix is used where the track's samples around it are at most this far apart, s
        """
    @max_track_gap_s.setter
    def max_track_gap_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_pairs(self) -> int:
        """
        fewest fixes overlapping the track
        """
    @min_pairs.setter
    def min_pairs(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def noise_m(self) -> float:
        """
        1 sigma of a fix per axis, m; 0: estimated from the residuals (MAD)
        """
    @noise_m.setter
    def noise_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def outlier_sigmas(self) -> float:
        """
        a residual beyond this many sigma after the fit is an outlier
        """
    @outlier_sigmas.setter
    def outlier_sigmas(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class TrackAlignment:
    """
    The similarity and time offset that carry a track onto a reference (see align_tracks): reference =
    scale * R(rotation) * track(t + time_offset) + translation, rotation positive clockwise seen from
    above (about NED +z), north, east in m.
    """
    @property
    def chi2_scale(self) -> float:
        """
        factor applied to the covariance (>= 1)
        """
    @property
    def correlation(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[5, 5]"]:
        """
        (5, 5) of rotation, scale, north, east, time offset
        """
    @property
    def iterations(self) -> int:
        ...
    @property
    def median_after_m(self) -> float:
        ...
    @property
    def noise_m(self) -> float:
        """
        the fix sigma used (given or estimated), m
        """
    @property
    def outlier(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 1]"]:
        """
        (reference rows,) 1 for an outlier
        """
    @property
    def outliers(self) -> int:
        ...
    @property
    def pairs(self) -> int:
        """
        fixes used (overlapping the track)
        """
    @property
    def residual_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (reference rows,) |residual| after, m; NaN: unused
        """
    @property
    def rms_after_m(self) -> float:
        """
        residual RMS over the inliers after, m
        """
    @property
    def rms_before_m(self) -> float:
        """
        residual RMS of the tracks as logged, m
        """
    @property
    def rotation_rad(self) -> float:
        """
        track frame -> reference frame, rad
        """
    @property
    def rotation_std_rad(self) -> float:
        ...
    @property
    def scale(self) -> float:
        ...
    @property
    def scale_std(self) -> float:
        ...
    @property
    def termination(self) -> str:
        ...
    @property
    def time_offset_estimated(self) -> bool:
        ...
    @property
    def time_offset_s(self) -> float:
        """
        the track's stamp minus the reference's clock, s (0 when not estimated)
        """
    @property
    def time_offset_std_s(self) -> float:
        ...
    @property
    def translation_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        (2,) north, east, m
        """
    @property
    def translation_std_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        (2,) m
        """
def align_tracks(track_ne_m: typing.Any, reference_ne_m: typing.Any, track_time_s: typing.Any = None, reference_time_s: typing.Any = None, options: TrackAlignmentOptions = ...) -> TrackAlignment:
    """
    2-D track-to-track alignment with Ceres (mvp/calibration/track_alignment.hpp): the rotation, scale,
    translation and time offset that carry the track onto the reference, robust to outlying fixes,
    with the 1 sigma of each.
    
    track_ne_m: (n, 2) north, east, m; reference_ne_m: (m, 2) north, east, m (the fixes);
    track_time_s, reference_time_s: (n,), (m,) strictly increasing, s, on clocks within
    options.max_time_offset_s of each other, or both None (then row k pairs with row k). Returns a
    TrackAlignment. Raises ValueError naming the field on bad input. mvp_gnc.calibration.align_tracks
    reads them from a CSV.
    """
def apply_alignment(alignment: TrackAlignment, ne_m: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    (n, 2) north, east in the reference's frame, m, of (n, 2) track positions.
    """
def bernstein_to_monomial(bernstein: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> list[float]:
    """
    Bernstein coefficients on [0, 1] -> monomial coefficients, low -> high.
    """
def calibrate_magnetometer(attitude_time_s: numpy.typing.ArrayLike, attitude_rpy_rad: numpy.typing.ArrayLike, attitude_noise_rad: typing.SupportsFloat | typing.SupportsIndex, heading_noise_rad: typing.SupportsFloat | typing.SupportsIndex, mag_time_s: numpy.typing.ArrayLike, mag_field_T: numpy.typing.ArrayLike, mag_noise_T: typing.SupportsFloat | typing.SupportsIndex, mag_mount_rpy_rad: numpy.typing.ArrayLike, field_T: typing.SupportsFloat | typing.SupportsIndex, declination_rad: typing.SupportsFloat | typing.SupportsIndex, inclination_rad: typing.SupportsFloat | typing.SupportsIndex, prior_inclination_rad: typing.SupportsFloat | typing.SupportsIndex = 0.1, rotation: bool = True, loss: RobustLoss = ..., loss_scale: typing.SupportsFloat | typing.SupportsIndex = 3.0, min_samples: typing.SupportsInt | typing.SupportsIndex = 100) -> dict:
    """
    The magnetometer's calibration (mvp/calibration/sensor_calibration.hpp): the ellipsoid (hard iron h
    and a positive-definite soft iron W, Ceres) and the mount rotation to the body through the attitude
    source (declination given, inclination estimated). Use mvp_gnc.calibration.calibrate_sensors with
    only=("mag",), which builds these arrays from sensor streams. Returns a dict: parameters (with σ),
    correlation, hard_iron_T (3,), soft_iron (3, 3), correction (3, 3) = W⁻¹, mount_rpy_rad,
    mount_error_rpy_rad, inclination_rad, per sample time_s, raw_T and calibrated_T (n, 3) T, the
    tilt-compensated heading before / after and the attitude's (rad), the radius RMS before / after
    (T), the stages' reduced χ², converged, message. Raises ValueError naming what is missing.
    """
def calibrate_sensors(attitude_time_s: numpy.typing.ArrayLike, attitude_rpy_rad: numpy.typing.ArrayLike, attitude_rate_rad_s: numpy.typing.ArrayLike, attitude_noise_rad: typing.SupportsFloat | typing.SupportsIndex, dvl_time_s: numpy.typing.ArrayLike, dvl_velocity_m_s: numpy.typing.ArrayLike, dvl_noise_m_s: typing.SupportsFloat | typing.SupportsIndex, dvl_mount_position_m: numpy.typing.ArrayLike, dvl_mount_rpy_rad: numpy.typing.ArrayLike, references: list, depth_time_s: numpy.typing.ArrayLike = None, depth_m: numpy.typing.ArrayLike = None, depth_noise_m: typing.SupportsFloat | typing.SupportsIndex = 0.01, depth_lever_arm_m: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), estimate: dict = {}, loss: RobustLoss = ..., loss_scale: typing.SupportsFloat | typing.SupportsIndex = 3.0, surface_z_m: typing.SupportsFloat | typing.SupportsIndex = 0.0, max_time_offset_s: typing.SupportsFloat | typing.SupportsIndex = 1.0, max_dvl_gap_s: typing.SupportsFloat | typing.SupportsIndex = 2.0, min_fixes: typing.SupportsInt | typing.SupportsIndex = 20, heading_noise_rad: typing.SupportsFloat | typing.SupportsIndex = 0.0035, knot_spacing_s: typing.SupportsFloat | typing.SupportsIndex = 10.0, depth_window_s: typing.SupportsFloat | typing.SupportsIndex = 10.0) -> dict:
    """
    Batch calibration of the DVL mounting (rotation error on SO(3), scale, lever arm, time offset), the
    position references' lever arms and the depth sensor's zero offset and scale, with Ceres
    (mvp/calibration/sensor_calibration.hpp). Use mvp_gnc.calibration.calibrate_sensors, which builds
    these arrays from sensor streams. Returns a dict of the estimates, per-parameter σ, correlations
    and residuals before/after. Raises ValueError naming what is missing on bad input.
    """
def fit_thrust_curve(command: numpy.typing.ArrayLike, force_N: numpy.typing.ArrayLike, voltage_V: numpy.typing.ArrayLike = None, options: ThrustFitOptions = ...) -> ThrustFit:
    """
    Fit a monotone thrust surface F(u, V) with Ceres.
    
    command: normalised commands u, shape (n,); force_N: forces in N, shape (n,), negative in
    reverse; voltage_V: supply voltage of each sample in V, shape (n,), or None (one unknown voltage).
    Returns a ThrustFit. Raises ValueError naming the problem on bad input.
    """
MIN_INCREMENT: float = 1e-07
