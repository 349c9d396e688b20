"""
Navigation: geodesy (geodetic <-> local NED), the measurement structs, the error-state EKF (IMU-driven; DVL, depth, GPS, AHRS and USBL updates) and the constant-velocity position-fix filter. World NED, body FRD, SI, radians.
"""
from __future__ import annotations
import mvp_gnc._core.config
import mvp_gnc._core.core
import numpy
import numpy.typing
import typing
__all__: list[str] = ['AttitudeMeasurement', 'ConstantVelocityFilter', 'ConstantVelocityUpdate', 'DepthMeasurement', 'DvlMeasurement', 'Ekf', 'EkfInitialState', 'EkfSettings', 'GpsFix', 'HeadingMeasurement', 'ImuSample', 'LocalNed', 'NavSensor', 'NavSensorSettings', 'PositionFix', 'PositionFrame', 'SensorHealth', 'UpdateResult']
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
    def status(self) -> mvp_gnc._core.core.Status:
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
    def predict(self, time_s: typing.SupportsFloat | typing.SupportsIndex) -> mvp_gnc._core.core.Status:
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
class LocalNed:
    """
    Local NED (north, east, down; m) coordinates about a WGS84 datum, exact (ECEF via GeographicLib,
    rotated into the datum's tangent frame).
    
    LocalNed(lat_deg, lon_deg, h_m): latitude in [-90, 90], longitude in [-180, 180] degrees, height above
    the ellipsoid in m. ValueError naming the field otherwise.
    """
    def __init__(self, lat_deg: typing.SupportsFloat | typing.SupportsIndex, lon_deg: typing.SupportsFloat | typing.SupportsIndex, h_m: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def to_geodetic(self, ned_m: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) lat_deg, lon_deg, h_m of a (3,) NED point, m.
        """
    def to_ned(self, lat_deg: typing.SupportsFloat | typing.SupportsIndex, lon_deg: typing.SupportsFloat | typing.SupportsIndex, h_m: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) NED position, m, of a geodetic point (degrees, m).
        """
    def to_ned_array(self, geodetic: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        (N, 3) NED, m, of (N, 3) rows lat_deg, lon_deg, h_m.
        """
    @property
    def datum(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) lat_deg, lon_deg, h_m of the datum.
        """
class ImuSample:
    """
    IMU sample: mean angular rate (rad/s) and specific force (m/s², at rest (0, 0, -g)) over the interval ending at time_s, in the IMU frame.
    """
    def __init__(self, time_s: typing.SupportsFloat | typing.SupportsIndex, angular_rate_rad_s: numpy.typing.ArrayLike, specific_force_m_s2: numpy.typing.ArrayLike) -> None:
        ...
    @property
    def angular_rate_rad_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) rad/s, IMU frame.
        """
    @angular_rate_rad_s.setter
    def angular_rate_rad_s(self, arg1: typing.Any) -> None:
        ...
    @property
    def specific_force_m_s2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) m/s², IMU frame.
        """
    @specific_force_m_s2.setter
    def specific_force_m_s2(self, arg1: typing.Any) -> None:
        ...
    @property
    def time_s(self) -> float:
        ...
    @time_s.setter
    def time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class DvlMeasurement:
    """
    DVL bottom-track velocity of the DVL origin, DVL frame, m/s: v_dvl = R_mᵀ (Rᵀ v + ω × r).
    """
    bottom_lock: bool
    def __init__(self, time_s: typing.SupportsFloat | typing.SupportsIndex, velocity_m_s: numpy.typing.ArrayLike, std_m_s: numpy.typing.ArrayLike = (0.01, 0.01, 0.01), valid: numpy.typing.ArrayLike = (True, True, True), bottom_lock: bool = True) -> None:
        ...
    @property
    def std_m_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) 1-sigma per axis, m/s.
        """
    @std_m_s.setter
    def std_m_s(self, arg1: typing.Any) -> None:
        ...
    @property
    def time_s(self) -> float:
        ...
    @time_s.setter
    def time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def valid(self) -> tuple:
        """
        Per-axis validity (3 bools).
        """
    @valid.setter
    def valid(self, arg1: typing.Any) -> None:
        ...
    @property
    def velocity_m_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) DVL frame, m/s.
        """
    @velocity_m_s.setter
    def velocity_m_s(self, arg1: typing.Any) -> None:
        ...
class DepthMeasurement:
    """
    Absolute pressure at the sensor, Pa; depth = (P − P_atm)/(ρ g) with the filter's water density and atmospheric pressure.
    """
    def __init__(self, time_s: typing.SupportsFloat | typing.SupportsIndex, pressure_Pa: typing.SupportsFloat | typing.SupportsIndex, std_Pa: typing.SupportsFloat | typing.SupportsIndex = 100.0) -> None:
        ...
    @property
    def pressure_Pa(self) -> float:
        ...
    @pressure_Pa.setter
    def pressure_Pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def std_Pa(self) -> float:
        ...
    @std_Pa.setter
    def std_Pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def time_s(self) -> float:
        ...
    @time_s.setter
    def time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class GpsFix:
    """
    GNSS fix of the antenna: WGS84 degrees, height m (datum's reference).
    """
    def __init__(self, time_s: typing.SupportsFloat | typing.SupportsIndex, lat_deg: typing.SupportsFloat | typing.SupportsIndex, lon_deg: typing.SupportsFloat | typing.SupportsIndex, alt_m: typing.SupportsFloat | typing.SupportsIndex = 0.0, horizontal_std_m: typing.SupportsFloat | typing.SupportsIndex = 2.0, vertical_std_m: typing.SupportsFloat | typing.SupportsIndex = 4.0) -> None:
        ...
    @property
    def alt_m(self) -> float:
        ...
    @alt_m.setter
    def alt_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def horizontal_std_m(self) -> float:
        ...
    @horizontal_std_m.setter
    def horizontal_std_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def lat_deg(self) -> float:
        ...
    @lat_deg.setter
    def lat_deg(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def lon_deg(self) -> float:
        ...
    @lon_deg.setter
    def lon_deg(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def time_s(self) -> float:
        ...
    @time_s.setter
    def time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def vertical_std_m(self) -> float:
        ...
    @vertical_std_m.setter
    def vertical_std_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class HeadingMeasurement:
    """
    Heading (ZYX yaw) of the sensor frame in NED, rad, true north.
    """
    def __init__(self, time_s: typing.SupportsFloat | typing.SupportsIndex, heading_rad: typing.SupportsFloat | typing.SupportsIndex, std_rad: typing.SupportsFloat | typing.SupportsIndex = 0.02) -> None:
        ...
    @property
    def heading_rad(self) -> float:
        ...
    @heading_rad.setter
    def heading_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def std_rad(self) -> float:
        ...
    @std_rad.setter
    def std_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def time_s(self) -> float:
        ...
    @time_s.setter
    def time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class AttitudeMeasurement:
    """
    AHRS attitude: ZYX (roll, pitch, yaw) of the sensor frame in NED, rad.
    """
    def __init__(self, time_s: typing.SupportsFloat | typing.SupportsIndex, rpy_rad: numpy.typing.ArrayLike, std_rad: numpy.typing.ArrayLike = (0.005, 0.005, 0.02)) -> None:
        ...
    @property
    def rpy_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) roll, pitch, yaw, rad.
        """
    @rpy_rad.setter
    def rpy_rad(self, arg1: typing.Any) -> None:
        ...
    @property
    def std_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) 1-sigma per angle, rad.
        """
    @std_rad.setter
    def std_rad(self, arg1: typing.Any) -> None:
        ...
    @property
    def time_s(self) -> float:
        ...
    @time_s.setter
    def time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PositionFrame:
    """
    Frame of a PositionFix's position.
    
    Members:
    
      ned : local NED m about the filter's datum
    
      geodetic : (lat_deg, lon_deg, h_m), WGS84
    """
    __members__: typing.ClassVar[dict[str, PositionFrame]]
    geodetic: typing.ClassVar[PositionFrame]
    ned: typing.ClassVar[PositionFrame]
    @typing.overload
    def __eq__(self, other: PositionFrame) -> bool:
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
    def __ne__(self, other: PositionFrame) -> bool:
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
class PositionFix:
    """
    External position fix (e.g. USBL) of the sensor's mount origin; covariance NED, m².
    """
    frame: PositionFrame
    def __init__(self, time_s: typing.SupportsFloat | typing.SupportsIndex, position: numpy.typing.ArrayLike, covariance_m2: numpy.typing.ArrayLike = ..., frame: PositionFrame = ...) -> None:
        ...
    @property
    def covariance_m2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        (3, 3) NED covariance, m².
        """
    @covariance_m2.setter
    def covariance_m2(self, arg1: typing.Any) -> None:
        ...
    @property
    def position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) NED m, or lat_deg, lon_deg, h_m.
        """
    @position.setter
    def position(self, arg1: typing.Any) -> None:
        ...
    @property
    def time_s(self) -> float:
        ...
    @time_s.setter
    def time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class NavSensor:
    """
    The filter's aiding-sensor slots.
    
    Members:
    
      dvl
    
      depth
    
      gps
    
      attitude
    
      heading
    
      position
    """
    __members__: typing.ClassVar[dict[str, NavSensor]]
    attitude: typing.ClassVar[NavSensor]
    depth: typing.ClassVar[NavSensor]
    dvl: typing.ClassVar[NavSensor]
    gps: typing.ClassVar[NavSensor]
    heading: typing.ClassVar[NavSensor]
    position: typing.ClassVar[NavSensor]
    @typing.overload
    def __eq__(self, other: NavSensor) -> bool:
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
    def __ne__(self, other: NavSensor) -> bool:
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
class NavSensorSettings:
    """
    Settings of one aiding sensor.
    """
    enabled: bool
    def set_mount(self, position_m: numpy.typing.ArrayLike, rpy_rad: numpy.typing.ArrayLike = (0.0, 0.0, 0.0)) -> None:
        """
        Mount: lever arm (3,) m and ZYX rpy (3,) rad in the body frame.
        """
    @property
    def calibration(self) -> mvp_gnc._core.config.ReadingCalibration:
        """
        Corrections undone on each reading (ReadingCalibration: the stamp less time_offset_s, the DVL velocity / scale_factor, the depth - zero_offset_m).
        """
    @calibration.setter
    def calibration(self, arg0: mvp_gnc._core.config.ReadingCalibration) -> None:
        ...
    @property
    def mask(self) -> tuple:
        """
        Axes to fuse (3 bools): DVL x y z; GPS / position n e d; attitude roll pitch yaw; depth and heading use the first.
        """
    @mask.setter
    def mask(self, arg1: typing.Any) -> None:
        ...
    @property
    def mount(self) -> mvp_gnc._core.config.Pose:
        """
        Pose of the sensor in the body frame.
        """
    @property
    def timeout_s(self) -> float:
        """
        No accepted measurement for longer: unhealthy, s.
        """
    @timeout_s.setter
    def timeout_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class EkfSettings:
    """
    Settings of the error-state EKF, defaults for a MEMS IMU. Noise densities: gyro rad/s/√Hz, accel
    m/s²/√Hz; bias random walks rad/s²/√Hz and m/s³/√Hz. validate() (also done by Ekf) raises ConfigError
    listing every violation.
    """
    @staticmethod
    def from_vehicle(vehicle: mvp_gnc._core.config.Vehicle) -> EkfSettings:
        """
        Mounts, IMU figures and the DVL scale / AHRS heading bias / depth offset 1-sigma (each sensor's preset, then its specs, as the simulator reads them) from a vehicle's sensors list.
        """
    @staticmethod
    def preset(name: str) -> EkfSettings:
        """
        IMU presets, the same units as ImuSettings.preset: 'mems' (Xsens MTi-630 class, the defaults) or 'tactical' (Honeywell HG1700 class: ARW 0.125 deg/sqrt(h), gyro bias 1 deg/h).
        """
    def __init__(self) -> None:
        ...
    def sensor(self, sensor: typing.Any) -> NavSensorSettings:
        """
        The settings of a sensor slot (NavSensor or its name), editable in place.
        """
    def set_imu_mount(self, position_m: numpy.typing.ArrayLike, rpy_rad: numpy.typing.ArrayLike = (0.0, 0.0, 0.0)) -> None:
        ...
    def validate(self) -> None:
        ...
    @property
    def accel_bias_std_m_s2(self) -> float:
        ...
    @accel_bias_std_m_s2.setter
    def accel_bias_std_m_s2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def accel_bias_walk_m_s3_sqrtHz(self) -> float:
        ...
    @accel_bias_walk_m_s3_sqrtHz.setter
    def accel_bias_walk_m_s3_sqrtHz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def accel_noise_m_s2_sqrtHz(self) -> float:
        ...
    @accel_noise_m_s2_sqrtHz.setter
    def accel_noise_m_s2_sqrtHz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def atmospheric_pressure_Pa(self) -> float:
        ...
    @atmospheric_pressure_Pa.setter
    def atmospheric_pressure_Pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def datum(self) -> typing.Any:
        """
        None or (3,) lat_deg, lon_deg, h_m of the local NED datum.
        """
    @datum.setter
    def datum(self, arg1: typing.Any) -> None:
        ...
    @property
    def depth_bias_std_m(self) -> float:
        """
        Initial 1-sigma of the depth sensor's offset, m (0: not estimated).
        """
    @depth_bias_std_m.setter
    def depth_bias_std_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def depth_bias_walk_m_s_sqrtHz(self) -> float:
        """
        Random walk density of the depth offset, m/s/sqrt(Hz) (>= 0).
        """
    @depth_bias_walk_m_s_sqrtHz.setter
    def depth_bias_walk_m_s_sqrtHz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dvl_scale_factor_std(self) -> float:
        """
        Initial 1-sigma of the DVL scale factor s (0.01 = 1 %; 0: not estimated).
        """
    @dvl_scale_factor_std.setter
    def dvl_scale_factor_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dvl_scale_factor_walk_1_s_sqrtHz(self) -> float:
        """
        Random walk density of s, 1/sqrt(s) (>= 0).
        """
    @dvl_scale_factor_walk_1_s_sqrtHz.setter
    def dvl_scale_factor_walk_1_s_sqrtHz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gate_probability(self) -> float:
        """
        Chi-square quantile, (0, 1).
        """
    @gate_probability.setter
    def gate_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gating(self) -> bool:
        """
        Mahalanobis gate on every update.
        """
    @gating.setter
    def gating(self, arg0: bool) -> None:
        ...
    @property
    def gravity_m_s2(self) -> float:
        ...
    @gravity_m_s2.setter
    def gravity_m_s2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gyro_bias_std_rad_s(self) -> float:
        ...
    @gyro_bias_std_rad_s.setter
    def gyro_bias_std_rad_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gyro_bias_walk_rad_s2_sqrtHz(self) -> float:
        ...
    @gyro_bias_walk_rad_s2_sqrtHz.setter
    def gyro_bias_walk_rad_s2_sqrtHz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gyro_noise_rad_s_sqrtHz(self) -> float:
        ...
    @gyro_noise_rad_s_sqrtHz.setter
    def gyro_noise_rad_s_sqrtHz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def heading_bias_std_rad(self) -> float:
        """
        Initial 1-sigma of the AHRS / compass heading bias, rad (0: not estimated).
        """
    @heading_bias_std_rad.setter
    def heading_bias_std_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def heading_bias_walk_rad_s_sqrtHz(self) -> float:
        """
        Random walk density of the heading bias, rad/s/sqrt(Hz) (>= 0).
        """
    @heading_bias_walk_rad_s_sqrtHz.setter
    def heading_bias_walk_rad_s_sqrtHz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def heading_std_includes_bias(self) -> bool:
        """
        The reported yaw sigma is the whole budget, bias included: the filter fuses sqrt(sigma^2 - heading_bias_std_rad^2) (floored at sigma/10).
        """
    @heading_std_includes_bias.setter
    def heading_std_includes_bias(self, arg0: bool) -> None:
        ...
    @property
    def history_length(self) -> int:
        """
        IMU samples kept for replay.
        """
    @history_length.setter
    def history_length(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def imu_calibration(self) -> mvp_gnc._core.config.ReadingCalibration:
        """
        The IMU's ReadingCalibration: gyro_bias_rad_s and accel_bias_m_s2 (sensor frame) subtracted from every sample.
        """
    @imu_calibration.setter
    def imu_calibration(self, arg0: mvp_gnc._core.config.ReadingCalibration) -> None:
        ...
    @property
    def imu_mount(self) -> mvp_gnc._core.config.Pose:
        ...
    @property
    def imu_timeout_s(self) -> float:
        ...
    @imu_timeout_s.setter
    def imu_timeout_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def measurement_history_length(self) -> int:
        ...
    @measurement_history_length.setter
    def measurement_history_length(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def replay(self) -> bool:
        """
        Fuse late measurements by rewind and replay.
        """
    @replay.setter
    def replay(self, arg0: bool) -> None:
        ...
    @property
    def water_density_kg_m3(self) -> float:
        ...
    @water_density_kg_m3.setter
    def water_density_kg_m3(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class EkfInitialState:
    """
    A known initial state for Ekf.initialise.
    """
    def __init__(self, time_s: typing.SupportsFloat | typing.SupportsIndex = 0.0, position_m: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), velocity_m_s: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), quaternion_wxyz: numpy.typing.ArrayLike = (1.0, 0.0, 0.0, 0.0), position_std_m: numpy.typing.ArrayLike = (1.0, 1.0, 1.0), velocity_std_m_s: numpy.typing.ArrayLike = (0.1, 0.1, 0.1), attitude_std_rad: numpy.typing.ArrayLike = (0.02, 0.02, 0.02)) -> None:
        ...
    @property
    def accel_bias_m_s2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) body, m/s².
        """
    @accel_bias_m_s2.setter
    def accel_bias_m_s2(self, arg1: typing.Any) -> None:
        ...
    @property
    def attitude_std_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) 1-sigma, rad.
        """
    @attitude_std_rad.setter
    def attitude_std_rad(self, arg1: typing.Any) -> None:
        ...
    @property
    def depth_bias_m(self) -> float:
        """
        Depth sensor offset, m.
        """
    @depth_bias_m.setter
    def depth_bias_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dvl_scale_factor(self) -> float:
        """
        DVL scale factor s (1-sigma: EkfSettings.dvl_scale_factor_std).
        """
    @dvl_scale_factor.setter
    def dvl_scale_factor(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gyro_bias_rad_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) body, rad/s.
        """
    @gyro_bias_rad_s.setter
    def gyro_bias_rad_s(self, arg1: typing.Any) -> None:
        ...
    @property
    def heading_bias_rad(self) -> float:
        """
        Heading bias, rad.
        """
    @heading_bias_rad.setter
    def heading_bias_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def position_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) CG, NED, m.
        """
    @position_m.setter
    def position_m(self, arg1: typing.Any) -> None:
        ...
    @property
    def position_std_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) 1-sigma, m.
        """
    @position_std_m.setter
    def position_std_m(self, arg1: typing.Any) -> None:
        ...
    @property
    def quaternion_wxyz(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        (4,) body → NED (w, x, y, z).
        """
    @quaternion_wxyz.setter
    def quaternion_wxyz(self, arg1: typing.Any) -> None:
        ...
    @property
    def time_s(self) -> float:
        ...
    @time_s.setter
    def time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def velocity_m_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) CG, NED, m/s.
        """
    @velocity_m_s.setter
    def velocity_m_s(self, arg1: typing.Any) -> None:
        ...
    @property
    def velocity_std_m_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) 1-sigma, m/s.
        """
    @velocity_std_m_s.setter
    def velocity_std_m_s(self, arg1: typing.Any) -> None:
        ...
class UpdateResult:
    """
    Outcome of one predict or update.
    """
    def __bool__(self) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def dimension(self) -> int:
        """
        Rows fused after mask and validity.
        """
    @property
    def gate(self) -> float:
        """
        Chi-square threshold compared with.
        """
    @property
    def mahalanobis_sq(self) -> float:
        """
        rᵀ S⁻¹ r (NIS).
        """
    @property
    def reason(self) -> str:
        ...
    @property
    def replayed(self) -> bool:
        """
        Late, fused by rewind and replay.
        """
    @property
    def status(self) -> mvp_gnc._core.core.Status:
        ...
class SensorHealth:
    """
    Counters and health of one aiding sensor.
    """
    @property
    def accepted(self) -> int:
        ...
    @property
    def healthy(self) -> bool:
        ...
    @property
    def last_accepted_time_s(self) -> float:
        ...
    @property
    def last_nis(self) -> float:
        ...
    @property
    def rejected_gate(self) -> int:
        ...
    @property
    def rejected_invalid(self) -> int:
        ...
    @property
    def rejected_late(self) -> int:
        ...
    @property
    def rejected_other(self) -> int:
        ...
    @property
    def replayed(self) -> int:
        ...
class Ekf:
    """
    Error-state EKF: nominal p, v (NED, CG), q (body → NED), gyro and accelerometer biases (body), the
    DVL scale factor, the AHRS heading bias and the depth offset; 18-dim error state (δp, δv, δθ local,
    δb_g, δb_a, δs, δb_ψ, δb_d). predict() integrates an IMU sample; update_*() fuse DVL,
    depth (pressure), GPS, attitude, heading and position fixes with their mounts, masks, a chi-square
    gate and late-measurement replay. Every predict / update returns an UpdateResult (status, reason).
    The equations are in cpp/include/mvp/navigation/ekf.hpp.
    
    Ekf(settings=EkfSettings())
    """
    def __init__(self, settings: EkfSettings = ...) -> None:
        """
        An EKF.
        
        Parameters
        ----------
        settings : EkfSettings, optional
            Noise densities, initial uncertainties, gates, mounts (validated: ConfigError naming the field).
        """
    def gate(self, dimension: typing.SupportsInt | typing.SupportsIndex) -> float:
        """
        The chi-square gate.
        
        Parameters
        ----------
        dimension : int
            Rows of the measurement, 1..3.
        
        Returns
        -------
        float
            NIS threshold.
        """
    def health(self, sensor: typing.Any) -> SensorHealth:
        """
        A sensor's health at the filter time.
        
        Parameters
        ----------
        sensor : NavSensor or str
        
        Returns
        -------
        SensorHealth
        """
    def imu_healthy(self, now_s: typing.SupportsFloat | typing.SupportsIndex) -> bool:
        """
        Whether IMU samples arrive.
        
        Parameters
        ----------
        now_s : float
            s.
        
        Returns
        -------
        bool
        """
    def initialise(self, initial: EkfInitialState) -> None:
        """
        Start from a known state.
        
        Parameters
        ----------
        initial : EkfInitialState
            Position (NED m), velocity, attitude, biases and their uncertainties.
        """
    def initialise_from_gps(self, fix: GpsFix, attitude: AttitudeMeasurement, velocity_std_m_s: typing.SupportsFloat | typing.SupportsIndex = 0.2) -> None:
        """
        Start at rest at the surface from a GPS fix and an attitude.
        
        Parameters
        ----------
        fix : GpsFix
            Sets the datum to the fix if none is set.
        attitude : AttitudeMeasurement
            AHRS roll, pitch, yaw.
        velocity_std_m_s : float
            Initial velocity uncertainty, m/s.
        
        Returns
        -------
        UpdateResult
            status, reason.
        """
    def predict(self, imu: ImuSample) -> UpdateResult:
        """
        Integrate one IMU sample to its time.
        
        Parameters
        ----------
        imu : ImuSample
            time_s, angular_rate_rad_s (3,) and specific_force_m_s2 (3,), IMU frame.
        
        Returns
        -------
        UpdateResult
            status, reason.
        """
    def predict_many(self, time_s: numpy.typing.ArrayLike, angular_rate_rad_s: numpy.typing.ArrayLike, specific_force_m_s2: numpy.typing.ArrayLike) -> int:
        """
        predict() over many IMU samples.
        
        Parameters
        ----------
        time_s : array_like, shape (N,)
            s.
        angular_rate_rad_s : array_like, shape (N, 3)
            rad/s, IMU frame.
        specific_force_m_s2 : array_like, shape (N, 3)
            m/s², IMU frame.
        
        Returns
        -------
        int
            How many predictions were ok.
        """
    def update_attitude(self, m: AttitudeMeasurement) -> UpdateResult:
        """
        Fuse a attitude measurement (late ones replayed).
        
        Parameters
        ----------
        m : AttitudeMeasurement
            roll, pitch, yaw, rad.
        
        Returns
        -------
        UpdateResult
            status (ok, rejected by the gate or the mask, fallback) and reason.
        """
    def update_depth(self, m: DepthMeasurement) -> UpdateResult:
        """
        Fuse a depth measurement (late ones replayed).
        
        Parameters
        ----------
        m : DepthMeasurement
            pressure or depth.
        
        Returns
        -------
        UpdateResult
            status (ok, rejected by the gate or the mask, fallback) and reason.
        """
    def update_dvl(self, m: DvlMeasurement) -> UpdateResult:
        """
        Fuse a dvl measurement (late ones replayed).
        
        Parameters
        ----------
        m : DvlMeasurement
            bottom velocity, DVL frame, m/s.
        
        Returns
        -------
        UpdateResult
            status (ok, rejected by the gate or the mask, fallback) and reason.
        """
    def update_gps(self, m: GpsFix) -> UpdateResult:
        """
        Fuse a gps measurement (late ones replayed).
        
        Parameters
        ----------
        m : GpsFix
            latitude, longitude, height and their uncertainty.
        
        Returns
        -------
        UpdateResult
            status (ok, rejected by the gate or the mask, fallback) and reason.
        """
    def update_heading(self, m: HeadingMeasurement) -> UpdateResult:
        """
        Fuse a heading measurement (late ones replayed).
        
        Parameters
        ----------
        m : HeadingMeasurement
            yaw, rad.
        
        Returns
        -------
        UpdateResult
            status (ok, rejected by the gate or the mask, fallback) and reason.
        """
    def update_position(self, m: PositionFix) -> UpdateResult:
        """
        Fuse a position measurement (late ones replayed).
        
        Parameters
        ----------
        m : PositionFix
            NED or geodetic position and covariance.
        
        Returns
        -------
        UpdateResult
            status (ok, rejected by the gate or the mask, fallback) and reason.
        """
    @property
    def accel_bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) body, m/s².
        """
    @property
    def angular_rate(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) bias-corrected body rate of the last IMU sample, rad/s.
        """
    @property
    def covariance(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[18, 18]"]:
        """
        (18, 18) error-state covariance, blocks δp δv δθ δb_g δb_a (3 each), then δs (DVL scale), δb_ψ (heading bias, rad), δb_d (depth offset, m).
        """
    @property
    def datum(self) -> typing.Any:
        """
        None or (3,) lat_deg, lon_deg, h_m of the datum in use.
        """
    @property
    def depth_bias(self) -> float:
        """
        Estimated depth sensor offset (added to its depth), m.
        """
    @property
    def depth_bias_std(self) -> float:
        """
        1-sigma of the depth offset, m.
        """
    @property
    def dvl_scale_factor(self) -> float:
        """
        Estimated DVL scale factor s (the DVL reads (1 + s) times the truth).
        """
    @property
    def dvl_scale_factor_std(self) -> float:
        """
        1-sigma of s.
        """
    @property
    def gyro_bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) body, rad/s.
        """
    @property
    def heading_bias(self) -> float:
        """
        Estimated heading bias of the AHRS / compass (added to its yaw), rad.
        """
    @property
    def heading_bias_std(self) -> float:
        """
        1-sigma of the heading bias, rad.
        """
    @property
    def initialised(self) -> bool:
        ...
    @property
    def position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) CG position, NED, m.
        """
    @property
    def quaternion_wxyz(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        (4,) body → NED (w, x, y, z).
        """
    @property
    def replay_horizon_s(self) -> float:
        """
        Earliest stamp a late measurement may carry, s.
        """
    @property
    def rpy(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) ZYX roll, pitch, yaw, rad.
        """
    @property
    def settings(self) -> EkfSettings:
        ...
    @property
    def state12(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        (12,) x y z roll pitch yaw (NED, rad) and u v w p q r (body).
        """
    @property
    def time_s(self) -> float:
        """
        Filter time (of the last IMU sample), s.
        """
    @property
    def velocity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) CG velocity, NED, m/s.
        """
