"""Sensor-offset calibration from raw sensor streams: the DVL's mounting rotation, scale factor,
lever arm and time offset, the GNSS antenna's (or USBL transponder's) lever arm, the pressure
sensor's zero offset and scale, and the magnetometer's hard and soft iron, mount rotation and
heading correction, by batch least squares in C++ (Ceres; the models and their residuals are in
``mvp/calibration/sensor_calibration.hpp``), after Kinsey & Whitcomb (IEEE JOE 2007) for the DVL.

>>> from mvp_gnc.analysis import logs
>>> from mvp_gnc import calibration as cal, load_vehicle
>>> streams = logs.read_sensor_streams("run/")                         # doctest: +SKIP
>>> res = cal.calibrate_sensors(streams, load_vehicle("vehicle.yaml"))  # doctest: +SKIP
>>> print(res.summary_text())                                           # doctest: +SKIP

Frames and units: NED world, FRD body; angles rad (reports in degrees); the DVL's mounting error
R_e is about the DVL's own axes (its true mount is the file's followed by R_e); the time offset is
the DVL's stamp minus the true time of its velocity, s; the DVL scale error s makes it read
(1 + s) times the true velocity; the depth zero offset b and scale k make the sensor read
(1 + k) · depth + b (depth from pressure with the vehicle's water density and 101325 Pa); the
magnetometer reads m = W R_mᵀ Rᵀ B + h (T, its frame): W the soft iron (positive definite), h the
hard iron; its heading is tilt-compensated with the attitude's roll and pitch, declination added.

Every estimated parameter has a weak prior about the vehicle file's value, so a parameter the log
cannot observe comes out with σ close to its prior σ: the observability report says so (and which
manoeuvre would observe it), and such a parameter is not written into the vehicle file.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any, Optional, Sequence, Union

import numpy as np

from .. import _core, load_vehicle
from ..analysis.logs import rotation_from_rpy  # noqa: F401  (the one vectorised ZYX rotation; yaml_io imports it from here)

PathLike = Union[str, Path]

#: Standard gravity (core/types.hpp kGravity) and the atmosphere the depth conversion assumes.
GRAVITY_M_S2 = 9.80665
ATMOSPHERE_PA = 101325.0
#: What ``only`` may name, and the parameter groups each switches on.
GROUPS = {
    "dvl": ("dvl_rotation", "dvl_scale", "dvl_time_offset"),
    "gnss": ("reference_lever_arm",),
    "depth": ("depth_offset", "depth_scale"),
    # Not in the defaults: the fixes see only the DVL's lever arm relative to the antenna's, and
    # the vertical components hardly at all (sensor_calibration.hpp).
    "dvl-lever-arm": ("dvl_lever_arm",),
    "vertical": ("vertical_lever_arms",),
    # The magnetometer's own fit (calibrate_magnetometer): no flag of the DVL fit.
    "mag": (),
    # The IMU's biases and mount (calibration/imu.py): no flag of the DVL fit either.
    "imu": (),
}
DEFAULT_GROUPS = ("dvl", "gnss", "depth", "imu")
#: A parameter is "not observed" when its σ is above this fraction of its prior σ, "weak" above
#: WEAK_FRACTION; a pair is "correlated" above CORRELATED.
UNOBSERVED_FRACTION = 0.5
WEAK_FRACTION = 0.1
CORRELATED = 0.9

#: The manoeuvre that observes each parameter (by name suffix).
ADVICE = {
    "dvl.roll": "sway or roll motion (a torpedo AUV that barely rolls cannot observe it: keep the file's value)",
    "dvl.pitch": "dives and climbs at speed (the depth sensor sees the DVL's vertical velocity)",
    "dvl.yaw": "straight legs in several headings between fixes (a box, a figure-eight)",
    "dvl.scale": "long straight legs between fixes; dives whose depth change the pressure sensor measures",
    "dvl.lever_arm_x": "the fixes see only its difference from the antenna's: measure it on the drawing",
    "dvl.lever_arm_y": "the fixes see only its difference from the antenna's: measure it on the drawing",
    "dvl.lever_arm_z": "roll and pitch rates (nearly unobservable level: measure it on the drawing)",
    "dvl.time_offset": ("changes of the body velocity the depth sensor sees: a yo-yo at alternating speeds (a "
                        "steady turn does not change the DVL's reading, so it does not observe the offset)"),
    "lever_arm_x": "turns at the surface (the antenna swings about the centre of gravity)",
    "lever_arm_y": "turns at the surface (the antenna swings about the centre of gravity)",
    "lever_arm_z": "pitch and roll at the surface, and GNSS heights (weak: measure it on the drawing)",
    "depth.offset": ("floating at rest at the surface (the draft known) before the run, or in air on deck; "
                     "else GNSS heights (limited by their vertical noise)"),
    "imu.gyro_bias_x": "the vehicle at rest (floating, on deck, on the seabed) for a minute or more",
    "imu.gyro_bias_y": "the vehicle at rest (floating, on deck, on the seabed) for a minute or more",
    "imu.gyro_bias_z": "the vehicle at rest (floating, on deck, on the seabed) for a minute or more",
    "imu.accel_bias_x": "rest with an independent tilt reference, and turns for the IMU's mount (else it is the tilt)",
    "imu.accel_bias_y": "rest with an independent tilt reference, and turns for the IMU's mount (else it is the tilt)",
    "imu.accel_bias_z": "the vehicle at rest (the component along gravity)",
    "imu.roll": "turns (yaw rate: the IMU's x and y gyros see it through a tilted mount)",
    "imu.pitch": "turns (yaw rate: the IMU's x and y gyros see it through a tilted mount)",
    "imu.yaw": "pitch and roll rates (dives and climbs, pitched turns): level turns do not observe it",
    "depth.scale": "dives over a larger depth range",
    "magnetometer.hard_iron_x": "turns in place (a full turn sweeps the field through the sensor's x and y)",
    "magnetometer.hard_iron_y": "turns in place (a full turn sweeps the field through the sensor's x and y)",
    "magnetometer.hard_iron_z": "turns at several pitch angles (a level turn does not sweep the vertical axis)",
    "magnetometer.soft_iron_xx": "turns in place",
    "magnetometer.soft_iron_yy": "turns in place",
    "magnetometer.soft_iron_xy": "turns in place",
    "magnetometer.soft_iron_zz": "turns at several pitch angles (a level turn cannot observe the vertical terms)",
    "magnetometer.soft_iron_xz": "turns at several pitch angles (a level turn cannot observe the vertical terms)",
    "magnetometer.soft_iron_yz": "turns at several pitch angles (a level turn cannot observe the vertical terms)",
    "magnetometer.roll": "turns in place with an attitude reference",
    "magnetometer.pitch": "turns in place with an attitude reference",
    "magnetometer.yaw": "turns in place with a heading reference (its yaw is relative to the attitude source's)",
    "magnetometer.inclination": "turns at several pitch angles",
}
#: The Earth's field where neither GeographicLib's model nor the log says: the magnetometer's fit
#: then needs the declination given (the intensity only scales W, the inclination is estimated).
MAG_GROUP = "mag"
IMU_GROUP = "imu"


class CalibrationInputError(ValueError):
    """The streams or the vehicle lack what the calibration needs; the message names it."""


# ---- rotations (vectorised) ---------------------------------------------------------------------

def rpy_from_rotation(r: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotation matrices -> (n, 3) ZYX roll, pitch, yaw, rad."""
    r = np.asarray(r, dtype=float).reshape(-1, 3, 3)
    roll = np.arctan2(r[:, 2, 1], r[:, 2, 2])
    pitch = np.arcsin(np.clip(-r[:, 2, 0], -1.0, 1.0))
    yaw = np.arctan2(r[:, 1, 0], r[:, 0, 0])
    return np.column_stack([roll, pitch, yaw])


def _sensor(vehicle: Any, kind: str) -> Any:
    for s in vehicle.sensors:
        if str(s.type).split(".")[-1] == kind:
            return s
    return None


# ---- inputs -------------------------------------------------------------------------------------

def _body_attitude(ahrs: dict, s_ahrs: Any) -> tuple:
    """(time_s, rpy (n, 3), R (n, 3, 3)) of the body from the AHRS stream, its mount applied
    (R_body = R_ahrs · R_mountᵀ)."""
    r_body = rotation_from_rpy(ahrs["rpy"]) @ s_ahrs.mount.rotation.T
    return np.asarray(ahrs["time_s"], dtype=float), rpy_from_rotation(r_body), r_body

def prepare_inputs(streams: Any, vehicle: Any, only: Sequence[str] = DEFAULT_GROUPS,
                   surface_height_m: Optional[float] = None) -> dict:
    """The arrays of ``_core.calibration.calibrate_sensors`` from raw streams
    (:class:`mvp_gnc.analysis.logs.SensorStreams`) and the vehicle (its mounts and noise figures).

    The attitude source is the AHRS (its mount applied: R_body = R_ahrs · R_mountᵀ), the body rate
    the IMU's gyro (its mount applied, interpolated onto the AHRS times; without an IMU, finite
    differences of the attitude). Fixes: GNSS (lat, lon, h -> NED about the log's datum, or the
    first fix) and USBL (NED). Raises :class:`CalibrationInputError` naming what is missing."""
    from ..analysis.logs import LogError

    only = tuple(only)
    unknown = [g for g in only if g not in GROUPS]
    if unknown or not only:
        raise CalibrationInputError(f"only = {','.join(only) or '(empty)'}: expected a comma list of "
                                    f"{', '.join(GROUPS)}")
    try:
        ahrs = streams.require("ahrs", "the attitude source (the DVL's velocities are rotated by it)")
        dvl = streams.require("dvl", "dead reckoning against the fixes (every calibrated parameter)")
    except LogError as err:
        raise CalibrationInputError(str(err)) from None
    s_ahrs, s_dvl = _sensor(vehicle, "ahrs"), _sensor(vehicle, "dvl")
    if s_ahrs is None or s_dvl is None:
        missing = "ahrs" if s_ahrs is None else "dvl"
        raise CalibrationInputError(f"vehicle {vehicle.name}: sensors.{missing} = (missing): expected a "
                                    f"{missing} sensor entry with its mount")
    t_att, rpy, r_body = _body_attitude(ahrs, s_ahrs)
    imu = streams.streams.get("imu")
    s_imu = _sensor(vehicle, "imu")
    if imu is not None and len(imu["time_s"]) > 1 and s_imu is not None:
        w_body = np.asarray(imu["gyro"]) @ s_imu.mount.rotation.T
        rate = np.column_stack([np.interp(t_att, imu["time_s"], w_body[:, j]) for j in range(3)])
    else:  # ω from the attitude: vee((RₖᵀRₖ₊₁ − RₖᵀRₖ₊₁ᵀ) / 2) / Δt
        d = np.einsum("nji,njk->nik", r_body[:-1], r_body[1:])
        w = np.column_stack([d[:, 2, 1] - d[:, 1, 2], d[:, 0, 2] - d[:, 2, 0], d[:, 1, 0] - d[:, 0, 1]]) / 2
        w /= np.diff(t_att)[:, None]
        rate = np.vstack([w, w[-1:]])
    ahrs_spec = _core.simulation.ahrs_settings(s_ahrs)
    dvl_spec = _core.simulation.dvl_settings(s_dvl)
    valid = np.asarray(dvl["valid"], dtype=bool)
    if valid.sum() < 10:
        raise CalibrationInputError(f"{streams.source}: dvl.valid = {int(valid.sum())} valid pings: expected "
                                    "at least 10 bottom-track velocities (is the DVL in bottom lock?)")
    inputs: dict = {
        "attitude_time_s": t_att, "attitude_rpy_rad": rpy, "attitude_rate_rad_s": rate,
        "attitude_noise_rad": max(float(ahrs_spec.attitude_noise_rad), 1e-4),
        "heading_noise_rad": max(float(ahrs_spec.heading_noise_rad), 1e-4),
        "dvl_time_s": np.asarray(dvl["time_s"])[valid], "dvl_velocity_m_s": np.asarray(dvl["velocity"])[valid],
        "dvl_noise_m_s": max(float(dvl_spec.velocity_noise_m_s), 1e-3),
        "dvl_mount_position_m": np.asarray(s_dvl.mount.position_m), "dvl_mount_rpy_rad": np.asarray(s_dvl.mount.rpy),
    }
    refs = []
    datum = streams.datum
    surface_z = 0.0
    gps = streams.streams.get("gps")
    s_gps = _sensor(vehicle, "gps")
    if gps is not None and len(gps["time_s"]) > 0:
        if s_gps is None:
            raise CalibrationInputError(f"vehicle {vehicle.name}: sensors.gps = (missing): the log has GNSS "
                                        "fixes; the vehicle file must give the antenna's mount")
        if datum is None:
            h0 = float(surface_height_m) if surface_height_m is not None else float(gps["alt_m"][0])
            datum = (float(gps["lat_deg"][0]), float(gps["lon_deg"][0]), h0)
        elif surface_height_m is not None:
            surface_z = -(float(surface_height_m) - float(datum[2]))
        ned = _core.navigation.LocalNed(*datum).to_ned_array(np.column_stack([gps["lat_deg"], gps["lon_deg"], gps["alt_m"]]))
        have_height = streams.datum is not None or surface_height_m is not None
        refs.append({"name": "gps", "time_s": np.asarray(gps["time_s"], dtype=float), "position_ned_m": ned,
                     "horizontal_std_m": np.asarray(gps["horizontal_std_m"], dtype=float),
                     "height_std_m": np.asarray(gps["vertical_std_m"], dtype=float) if have_height else None,
                     "lever_arm_m": np.asarray(s_gps.mount.position_m)})
    usbl = streams.streams.get("usbl")
    s_usbl = _sensor(vehicle, "usbl")
    if usbl is not None and len(usbl["time_s"]) > 0 and s_usbl is not None:
        refs.append({"name": "usbl", "time_s": np.asarray(usbl["time_s"], dtype=float),
                     "position_ned_m": np.asarray(usbl["position"], dtype=float),
                     "horizontal_std_m": np.asarray(usbl["std_m"], dtype=float), "height_std_m": None,
                     "lever_arm_m": np.asarray(s_usbl.mount.position_m)})
    if not refs:
        raise CalibrationInputError(f"{streams.source}: streams gps and usbl = (missing or empty): expected "
                                    "position fixes (GNSS at the surface or USBL) to calibrate against")
    inputs["references"] = refs
    inputs["surface_z_m"] = surface_z
    estimate = {k: False for g in GROUPS.values() for k in g}
    for g in only:
        for k in GROUPS[g]:
            estimate[k] = True
    if "depth" in only:
        depth = streams.streams.get("depth")
        s_depth = _sensor(vehicle, "depth")
        if depth is None or len(depth["time_s"]) < 10 or s_depth is None:
            raise CalibrationInputError(f"{streams.source}: stream depth = (missing, or no depth sensor in the "
                                        "vehicle file): needed for the depth offset and scale; leave it out "
                                        "with --only dvl,gnss")
        rho_g = float(vehicle.body.water_density_kg_m3) * GRAVITY_M_S2
        inputs["depth_time_s"] = np.asarray(depth["time_s"], dtype=float)
        inputs["depth_m"] = (np.asarray(depth["pressure_Pa"], dtype=float) - ATMOSPHERE_PA) / rho_g
        inputs["depth_noise_m"] = max(float(_core.simulation.depth_settings(s_depth).noise_m), 1e-3)
        inputs["depth_lever_arm_m"] = np.asarray(s_depth.mount.position_m)
    inputs["estimate"] = estimate
    inputs["datum"] = datum
    return inputs


def magnetic_reference(streams: Any, declination_rad: Optional[float] = None, year: Optional[float] = None) -> dict:
    """The Earth's field the magnetometer is calibrated against: GeographicLib's MagneticModel at
    the log's datum where its data is installed, else the field the log states (a simulated run's
    ``sensors.json``, or its streams' ``magnetic_field``), with ``declination_rad`` given overriding
    the declination. Returns a dict
    (declination_rad, inclination_rad or None, total_T or None, source). Raises
    :class:`CalibrationInputError` when nothing gives the declination."""
    import datetime

    if year is None:
        now = datetime.datetime.now(datetime.timezone.utc)
        year = now.year + (now.timetuple().tm_yday - 1) / 365.25
    ref = None
    if streams.datum is not None:
        model = _core.simulation.magnetic_model_field(float(streams.datum[0]), float(streams.datum[1]), float(streams.datum[2]),
                                           float(year))
        if model is not None:
            ref = {k: model[k] for k in ("declination_rad", "inclination_rad", "total_T", "source")}
    if ref is None and streams.magnetic_field is not None:
        f = streams.magnetic_field
        ref = {"declination_rad": float(f["declination_rad"]), "inclination_rad": float(f["inclination_rad"]),
               "total_T": float(f["total_T"]), "source": f"the log's field ({f.get('source', '?')})"}
    if declination_rad is not None:
        if not math.isfinite(declination_rad):
            raise CalibrationInputError(f"declination = {declination_rad}: expected a finite angle, rad")
        base = ref or {"inclination_rad": None, "total_T": None}
        ref = dict(base, declination_rad=float(declination_rad),
                   source=f"given (declination {declination_rad:+.4f} rad)"
                   + (f"; inclination and intensity from {ref['source']}" if ref else ""))
    if ref is None:
        raise CalibrationInputError(
            f"{streams.source}: declination = (not given): GeographicLib's magnetic model data is not installed "
            "(or the log has no datum) and the log does not state its field; give it (--declination RAD, east "
            "of true north positive)")
    return ref


def calibrate_magnetometer(streams: Any, vehicle: Any, declination_rad: Optional[float] = None,
                           year: Optional[float] = None, loss: str = "huber", loss_scale: float = 3.0) -> dict:
    """The magnetometer's hard and soft iron (an ellipsoid fit, positive definite), its mount
    rotation to the body through the attitude source and the heading correction
    (``mvp/calibration/sensor_calibration.hpp``), from the magnetometer and AHRS streams.

    Parameters
    ----------
    streams : mvp_gnc.analysis.logs.SensorStreams
        With magnetometer (field (n, 3) T, its frame) and ahrs streams.
    vehicle : mvp_gnc.Vehicle
        Its magnetometer entry (mount, noise) and AHRS entry (mount, noise).
    declination_rad : float, optional
        Given declination, rad (east of true north positive): overrides the model's.
    year : float, optional
        Decimal year for GeographicLib's model (default: now).
    loss, loss_scale : str, float
        Robust loss and its scale in σ.

    Returns
    -------
    dict
        The C++ result (parameters, hard_iron_T, soft_iron, correction, mount_rpy_rad, headings
        before / after / of the attitude, ...) with ``reference`` (the field used and its source)
        and the heading RMS against the attitude source before and after (rad).
    """
    from ..analysis.logs import LogError

    try:
        mag = streams.require("magnetometer", "the magnetometer's calibration (hard and soft iron, its mount)")
        ahrs = streams.require("ahrs", "the magnetometer's rotation to the body and its tilt-compensated heading")
    except LogError as err:
        raise CalibrationInputError(str(err)) from None
    s_mag, s_ahrs = _sensor(vehicle, "magnetometer"), _sensor(vehicle, "ahrs")
    if s_mag is None or s_ahrs is None:
        missing = "magnetometer" if s_mag is None else "ahrs"
        raise CalibrationInputError(f"vehicle {vehicle.name}: sensors.{missing} = (missing): expected a {missing} "
                                    "sensor entry with its mount")
    ref = magnetic_reference(streams, declination_rad, year)
    field = np.asarray(mag["field"], dtype=float)
    total = ref["total_T"] if ref["total_T"] is not None else float(np.median(np.linalg.norm(field, axis=1)))
    incl_known = ref["inclination_rad"] is not None
    t_att, rpy, _ = _body_attitude(ahrs, s_ahrs)
    spec = _core.simulation.ahrs_settings(s_ahrs)
    losses = {"none": _core.calibration.RobustLoss.none, "huber": _core.calibration.RobustLoss.huber,
              "cauchy": _core.calibration.RobustLoss.cauchy, "soft_l1": _core.calibration.RobustLoss.soft_l1}
    try:
        out = _core.calibration.calibrate_magnetometer(
            t_att, rpy, max(float(spec.attitude_noise_rad), 1e-4), max(float(spec.heading_noise_rad), 1e-4),
            np.asarray(mag["time_s"], dtype=float), field,
            max(float(_core.simulation.magnetometer_settings(s_mag).noise_T), 1e-9), np.asarray(s_mag.mount.rpy),
            float(total), float(ref["declination_rad"]),
            float(ref["inclination_rad"]) if incl_known else 1.0, prior_inclination_rad=0.1 if incl_known else 1.0,
            loss=losses[loss], loss_scale=float(loss_scale))
    except ValueError as err:
        raise CalibrationInputError(f"{streams.source}: {err}") from None
    out["reference"] = dict(ref, total_T=float(total),
                            total_source=ref["source"] if ref["total_T"] is not None else "the median |m| of the log")

    def rms(a):
        return float(np.sqrt(np.mean(np.asarray(a) ** 2)))

    wrap = lambda a: (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi  # noqa: E731
    out["heading_rms_before_rad"] = rms(wrap(out["heading_before_rad"] - out["heading_reference_rad"]))
    out["heading_rms_after_rad"] = rms(wrap(out["heading_after_rad"] - out["heading_reference_rad"]))
    return out


def heading_from_magnetometer(field_T: np.ndarray, rpy_rad: np.ndarray, correction: np.ndarray,
                              hard_iron_T: np.ndarray, mount_rpy_rad: Sequence[float],
                              declination_rad: float) -> np.ndarray:
    """Tilt-compensated true heading (rad) of magnetometer samples: c = M (m − h) in the sensor's
    frame, b = R_mount c in the body frame, levelled with the attitude's roll and pitch, declination
    added (as ``calibrate_magnetometer`` computes it). field_T: (n, 3) T; rpy_rad: (n, 3) the body's
    roll, pitch (yaw unused); correction: (3, 3) M = W⁻¹; hard_iron_T: (3,) T."""
    field = np.asarray(field_T, dtype=float).reshape(-1, 3)
    rpy = np.asarray(rpy_rad, dtype=float).reshape(-1, 3)
    c = (field - np.asarray(hard_iron_T, dtype=float)) @ np.asarray(correction, dtype=float).T
    b = c @ rotation_from_rpy(np.asarray(mount_rpy_rad, dtype=float))[0].T
    level = np.einsum("nij,nj->ni", rotation_from_rpy(np.column_stack([rpy[:, 0], rpy[:, 1], np.zeros(len(rpy))])), b)
    return (np.arctan2(-level[:, 1], level[:, 0]) + declination_rad + np.pi) % (2 * np.pi) - np.pi


# ---- the result ---------------------------------------------------------------------------------

@dataclasses.dataclass
class SensorCalibration:
    """What :func:`calibrate_sensors` found.

    parameters: one dict per scalar parameter (name, unit, nominal: the file's value, estimate,
    std: posterior 1σ, prior_std, estimated, status: fixed | observed | weak | not observed);
    correlation: (p, p); raw: the DVL fit's C++ result dict (residuals before/after, tracks; None
    when only the magnetometer was calibrated); findings: the observability report's lines;
    vehicle: the vehicle it was run for; magnetometer: :func:`calibrate_magnetometer`'s dict (None
    when not asked for); imu: :func:`mvp_gnc.calibration.imu.calibrate_imu`'s dict (static
    segments, biases, mount fit, depth zero of the floating segment; None when not asked for or
    skipped)."""

    parameters: list
    correlation: np.ndarray
    raw: Optional[dict]
    findings: list
    vehicle_name: str
    only: tuple
    sources: str = ""
    magnetometer: Optional[dict] = None
    imu: Optional[dict] = None

    def parameter(self, name: str) -> dict:
        for p in self.parameters:
            if p["name"] == name:
                return p
        raise KeyError(name)

    def residual_rms(self) -> dict:
        """Horizontal fix residual RMS (m) and depth-window residual RMS (m) before and after; the
        magnetometer's radius RMS (T) and heading RMS against the attitude source (rad)."""
        out = {}
        if self.magnetometer is not None:
            g = self.magnetometer
            out.update({"mag_radius_rms_before_T": float(g["radius_rms_before_T"]),
                        "mag_radius_rms_after_T": float(g["radius_rms_after_T"]),
                        "mag_heading_rms_before_rad": g["heading_rms_before_rad"],
                        "mag_heading_rms_after_rad": g["heading_rms_after_rad"]})
        if self.raw is None:
            return out
        r = self.raw
        ref = r["fix_reference_ne"]
        # (a fix outside the DVL data once shifted by the estimated time offset is NaN after)
        out.update({"fix_rms_before_m": float(np.sqrt(np.nanmean(np.sum((r["fix_before_ne"] - ref) ** 2, axis=1)))),
                    "fix_rms_after_m": float(np.sqrt(np.nanmean(np.sum((r["fix_after_ne"] - ref) ** 2, axis=1))))})
        # The track's error without the fixes' white noise: residuals averaged over 30 s bins.
        t = r["fix_time_s"]
        bins = np.floor((t - t[0]) / 30.0).astype(int)
        for key, track in (("before", r["fix_before_ne"]), ("after", r["fix_after_ne"])):
            d = track - ref
            means = np.array([np.nanmean(d[bins == b], axis=0) for b in np.unique(bins)])
            out[f"track_rms_{key}_m"] = float(np.sqrt(np.mean(np.sum(means ** 2, axis=1))))
        if len(r["depth_window_before_m"]):
            out["depth_window_rms_before_m"] = float(np.sqrt(np.mean(r["depth_window_before_m"] ** 2)))
            out["depth_window_rms_after_m"] = float(np.sqrt(np.mean(r["depth_window_after_m"] ** 2)))
        if len(r["depth_zero_before_m"]):
            out["depth_zero_rms_before_m"] = float(np.sqrt(np.mean(r["depth_zero_before_m"] ** 2)))
            out["depth_zero_rms_after_m"] = float(np.sqrt(np.mean(r["depth_zero_after_m"] ** 2)))
        return out

    def summary_text(self) -> str:
        """A short human summary first (what changed, how well determined), then the table."""
        rms = self.residual_rms()
        lines = [f"sensor calibration of {self.vehicle_name} ({', '.join(self.only)})"
                 + (f": {len(self.raw['fix_time_s'])} fixes in {self.raw['segments']} DVL segment(s); dead-reckoned "
                    f"track vs the fixes (30 s means) RMS {rms['track_rms_before_m']:.2f} m -> "
                    f"{rms['track_rms_after_m']:.2f} m (each fix: {rms['fix_rms_before_m']:.2f} -> "
                    f"{rms['fix_rms_after_m']:.2f} m)" if self.raw is not None else "")
                 + (f"; depth-window RMS {100 * rms['depth_window_rms_before_m']:.1f} -> "
                    f"{100 * rms['depth_window_rms_after_m']:.1f} cm" if "depth_window_rms_before_m" in rms else "")]
        if self.magnetometer is not None:
            g = self.magnetometer
            lines.append(f"  magnetometer: {len(g['time_s'])} samples; |field| - F RMS "
                         f"{1e6 * rms['mag_radius_rms_before_T']:.2f} -> {1e6 * rms['mag_radius_rms_after_T']:.2f} uT; "
                         f"tilt-compensated heading vs the attitude source RMS "
                         f"{math.degrees(rms['mag_heading_rms_before_rad']):.2f} -> "
                         f"{math.degrees(rms['mag_heading_rms_after_rad']):.2f} deg")
            ref = g["reference"]
            lines.append(f"  declination {math.degrees(ref['declination_rad']):+.2f} deg from {ref['source']}; "
                         f"intensity {1e6 * ref['total_T']:.1f} uT from {ref['total_source']}")
        if self.imu is not None:
            i = self.imu
            still = sum(b - a for a, b in i["segments"])
            lines.append(f"  imu: {len(i['segments'])} static segment(s), {still:.0f} s at rest; mount from "
                         f"{i['mount']['windows']} turning windows of the gyro against the attitude source"
                         + (f"; depth zero {100 * i['depth_zero_m']:+.2f} +- {100 * i['depth_zero_std_m']:.2f} cm "
                            f"floating at rest (draft from {i['draft_source']})" if "depth_zero_m" in i else ""))
        observed = [p for p in self.parameters if p["status"] == "observed"]
        poor = [p for p in self.parameters if p["status"] in ("weak", "not observed")]
        lines.append("  determined: " + (", ".join(f"{p['name']} {_value(p)}" for p in observed) or "nothing"))
        if poor:
            lines.append("  poorly determined (reported with their sigma, not written): "
                         + ", ".join(f"{p['name']} ({p['status']})" for p in poor))
        if self.raw is not None:
            if not self.raw["converged"]:
                lines.append("  WARNING: the solver did not converge: " + self.raw["message"])
            lines.append(f"  variance factor (reduced chi^2) {self.raw['variance_factor']:.2f}"
                         + (" (sigmas scaled up by it)" if self.raw["variance_factor"] > 1 else ""))
        if self.magnetometer is not None:
            g = self.magnetometer
            if not g["converged"]:
                lines.append("  WARNING: the magnetometer's solver did not converge: " + g["message"])
            lines.append(f"  magnetometer variance factors (reduced chi^2): ellipsoid {g['variance_factor_ellipsoid']:.2f}, "
                         f"rotation {g['variance_factor_rotation']:.2f} (sigmas scaled up by those above 1)")
        lines.append("")
        lines.append(f"  {'parameter':<20} {'file':>10} {'estimate':>12} {'1 sigma':>10} {'prior':>8}  status")
        for p in self.parameters:
            if not p["estimated"]:
                continue
            f, u = _display(p)
            lines.append(f"  {p['name']:<20} {f * p['nominal']:>10.4g} {f * p['estimate']:>12.4g} "
                         f"{f * p['std']:>10.3g} {f * p['prior_std']:>8.3g}  {p['status']} ({u})")
        if self.findings:
            lines.append("")
            lines.append("observability:")
            lines += ["  " + f for f in self.findings]
        return "\n".join(lines)

    def to_json(self) -> dict:
        out = {"vehicle": self.vehicle_name, "only": list(self.only), "sources": self.sources,
               "parameters": self.parameters, "residuals": self.residual_rms(), "findings": self.findings,
               "correlation": {"names": [p["name"] for p in self.parameters],
                               "matrix": np.round(self.correlation, 4).tolist()}}
        if self.raw is not None:
            out.update({"variance_factor": self.raw["variance_factor"], "segments": self.raw["segments"],
                        "fixes": int(len(self.raw["fix_time_s"])), "converged": bool(self.raw["converged"])})
        if self.imu is not None:
            i = self.imu
            out["imu"] = {"segments": [list(x) for x in i["segments"]],
                          "gyro_bias_rad_s": np.asarray(i["gyro_bias_rad_s"]).tolist(),
                          "gyro_bias_std_rad_s": np.asarray(i["gyro_bias_std_rad_s"]).tolist(),
                          "accel_bias_m_s2": np.asarray(i["accel_bias_m_s2"]).tolist(),
                          "accel_bias_std_m_s2": np.asarray(i["accel_bias_std_m_s2"]).tolist(),
                          "mount_rpy_rad": np.asarray(i["mount_rpy_rad"]).tolist(),
                          "mount_windows": int(i["mount"]["windows"]), "notes": list(i["notes"])}
            for k in ("depth_zero_m", "depth_zero_std_m", "draft_m", "draft_std_m", "draft_source"):
                if k in i:
                    out["imu"][k] = i[k]
        if self.magnetometer is not None:
            g = self.magnetometer
            out["magnetometer"] = {
                "samples": int(len(g["time_s"])), "hard_iron_T": np.asarray(g["hard_iron_T"]).tolist(),
                "soft_iron": np.asarray(g["soft_iron"]).tolist(), "correction": np.asarray(g["correction"]).tolist(),
                "mount_rpy_rad": np.asarray(g["mount_rpy_rad"]).tolist(), "inclination_rad": float(g["inclination_rad"]),
                "reference": g["reference"], "converged": bool(g["converged"]),
                "variance_factor_ellipsoid": float(g["variance_factor_ellipsoid"]),
                "variance_factor_rotation": float(g["variance_factor_rotation"])}
        return out


def _display(p: dict) -> tuple:
    """Display factor and unit: degrees for angles, % for scales, cm for lever arms, ms for times."""
    if p["unit"] == "rad":
        return 180.0 / math.pi, "deg"
    if p["unit"] == "1":
        return 100.0, "%"
    if p["unit"] == "s":
        return 1000.0, "ms"
    if p["unit"] == "T":
        return 1e6, "uT"
    if p["unit"] == "rad/s":
        return 180.0 / math.pi * 3600.0, "deg/h"
    if p["unit"] == "m/s^2":
        return 1000.0 / GRAVITY_M_S2, "mg"
    return 100.0, "cm"


def _list_text(values: Any, digits: int = 9) -> str:
    return "[" + ", ".join(f"{float(v):.{digits}g}" for v in np.asarray(values, dtype=float).ravel()) + "]"


def _value(p: dict) -> str:
    f, u = _display(p)
    shown = f * (p["estimate"] - p["nominal"]) if p["unit"] == "m" else f * p["estimate"]
    what = "change " if p["unit"] == "m" else ""
    return f"{what}{shown:+.3g} ± {f * p['std']:.2g} {u}"


def _observability(params: list, corr: np.ndarray) -> list:
    """Status of each parameter and the report's lines (poorly determined, correlated, advice)."""
    findings = []
    for p in params:
        if not p["estimated"]:
            p["status"] = "fixed"
            continue
        ratio = p["std"] / p["prior_std"] if p["prior_std"] > 0 else 0.0
        p["status"] = ("not observed" if not math.isfinite(ratio) or ratio > UNOBSERVED_FRACTION
                       else "weak" if ratio > WEAK_FRACTION else "observed")
        if p["status"] != "observed":
            f, u = _display(p)
            findings.append(f"{p['name']}: {p['status']} (sigma {f * p['std']:.3g} {u}, "
                            f"{100 * ratio:.0f} % of its prior): needs {_advice(p['name'])}")
    names = [p["name"] for p in params]
    for i in range(len(params)):
        for j in range(i + 1, len(params)):
            if params[i]["estimated"] and params[j]["estimated"] and abs(corr[i, j]) > CORRELATED:
                findings.append(f"{names[i]} and {names[j]} are correlated ({corr[i, j]:+.2f}): the log cannot "
                                f"tell them apart; separate them with {_advice(names[i])}, or "
                                f"{_advice(names[j])}")
    return findings


def _advice(name: str) -> str:
    if name in ADVICE:
        return ADVICE[name]
    for key, text in ADVICE.items():
        if name.endswith(key):
            return text
    return "more varied motion"


def calibrate_sensors(streams: Any, vehicle: Any, only: Sequence[str] = DEFAULT_GROUPS, *,
                      surface_height_m: Optional[float] = None, loss: str = "huber", loss_scale: float = 3.0,
                      max_time_offset_s: float = 1.0, min_fixes: int = 20,
                      declination_rad: Optional[float] = None, year: Optional[float] = None,
                      earth_rate: bool = True, surface_draft_m: Optional[float] = None,
                      surface_draft_std_m: Optional[float] = None) -> SensorCalibration:
    """Calibrates the sensors' mountings from raw streams.

    Parameters
    ----------
    streams : mvp_gnc.analysis.logs.SensorStreams
        Raw sensor streams (``read_sensor_streams``): ahrs and dvl always, gps and/or usbl fixes,
        imu (body rate; else from the attitude) and depth (for the depth group).
    vehicle : mvp_gnc.Vehicle or path
        The vehicle file the streams were logged with: its mounts are the starting point (and
        the priors' centres), its noise figures weigh the residuals.
    only : sequence of str
        Parameter groups: ``dvl`` (rotation, scale, time offset), ``gnss`` (the position
        reference's horizontal lever arm), ``depth`` (zero offset and scale); and, not by
        default, ``dvl-lever-arm`` (the DVL's horizontal lever arm: the fixes see only its
        difference from the antenna's, so it rests on its prior) and ``vertical`` (the vertical
        components of the lever arms estimated too: on a level vehicle they trade off against the
        depth zero); ``mag``: the magnetometer's hard and soft iron, mount rotation and heading
        correction (:func:`calibrate_magnetometer`; needs only its stream and the AHRS's).
    surface_height_m : float, optional
        The sea surface's height in the GNSS height datum (above the WGS84 ellipsoid), m; the
        depth zero offset needs it when the log's ``sensors.json`` has no datum.
    loss, loss_scale : str, float
        Robust loss (none, huber, cauchy, soft_l1) and its scale in σ of each residual.
    max_time_offset_s : float
        Bound on the DVL time offset, s.
    min_fixes : int
        Fewer fixes while the DVL has bottom lock is an error.
    declination_rad : float, optional
        The magnetic declination, rad (east of true north +), for ``mag``: GeographicLib's model
        at the log's datum where its data is installed, else this, else the log's own statement
        (:func:`magnetic_reference`; the report says which).
    year : float, optional
        Decimal year for the magnetic model (default: now).
    earth_rate : bool
        ``imu``: remove the Earth's rate from the gyro bias (False for this project's simulated
        logs: the simulator neglects the Earth's rotation).
    surface_draft_m, surface_draft_std_m : float, optional
        ``depth`` with ``imu``: the pressure port's depth floating at rest (m) and its 1σ; default
        the vehicle model's hydrostatic draft (calibration/imu.py).

    The ``imu`` group (default): the IMU's gyro and accelerometer biases from static segments and
    its mount rotation from its gyro against the attitude source (:func:`calibrate_imu`); with
    ``depth``, the depth zero from the first static segment floating at the surface, combined
    (inverse variance) with the GNSS heights'. With the default groups a log without an IMU
    stream or a static segment skips it (a finding says so); asked for alone, that is an error.

    Returns
    -------
    SensorCalibration
        Estimates with σ, correlations, residuals before/after and the observability report.

    Raises
    ------
    CalibrationInputError
        A stream, a sensor entry or enough fixes / motion is missing (the message names it).
    """
    if isinstance(vehicle, (str, Path)):
        vehicle = load_vehicle(str(vehicle))
    only = tuple(only)
    unknown = [g for g in only if g not in GROUPS]
    if unknown or not only:
        raise CalibrationInputError(f"only = {','.join(only) or '(empty)'}: expected a comma list of "
                                    f"{', '.join(GROUPS)}")
    losses = {"none": _core.calibration.RobustLoss.none, "huber": _core.calibration.RobustLoss.huber,
              "cauchy": _core.calibration.RobustLoss.cauchy, "soft_l1": _core.calibration.RobustLoss.soft_l1}
    if loss not in losses:
        raise CalibrationInputError(f"loss = {loss}: expected one of {', '.join(losses)}")
    raw = None
    params: list = []
    corr = np.zeros((0, 0))
    dvl_groups = tuple(g for g in only if g not in (MAG_GROUP, IMU_GROUP))
    if dvl_groups:
        inputs = prepare_inputs(streams, vehicle, dvl_groups, surface_height_m)
        inputs.pop("datum")
        try:
            raw = _core.calibration.calibrate_sensors(**inputs, loss=losses[loss], loss_scale=float(loss_scale),
                                                      max_time_offset_s=float(max_time_offset_s),
                                                      min_fixes=int(min_fixes))
        except ValueError as err:
            raise CalibrationInputError(f"{streams.source}: {err}") from None
        params = [dict(p) for p in raw["parameters"]]
        corr = np.asarray(raw["correlation"])
    mag = None
    if MAG_GROUP in only:
        mag = calibrate_magnetometer(streams, vehicle, declination_rad, year, loss, loss_scale)
        m_corr = np.asarray(mag["correlation"])
        both = np.eye(len(params) + len(m_corr))
        both[:len(params), :len(params)] = corr
        both[len(params):, len(params):] = m_corr
        params += [dict(p) for p in mag["parameters"]]
        corr = both
    imu = None
    skipped = []
    if IMU_GROUP in only:
        from .imu import calibrate_imu

        try:
            imu = calibrate_imu(streams, vehicle, earth_rate=earth_rate, depth="depth" in only,
                                surface_draft_m=surface_draft_m, surface_draft_std_m=surface_draft_std_m)
        except ValueError as err:
            if only != DEFAULT_GROUPS:
                raise CalibrationInputError(str(err)) from None
            skipped.append(f"imu: skipped ({err})")
    if imu is not None:
        i_params, i_corr = _imu_parameters(imu, vehicle)
        n0 = len(params)
        _combine_depth_zero(params, imu)
        if len(params) > n0:
            grown = np.eye(len(params))
            grown[:n0, :n0] = corr
            corr = grown
        both = np.eye(len(params) + len(i_params))
        both[:len(params), :len(params)] = corr
        both[len(params):, len(params):] = i_corr
        params += i_params
        corr = both
    findings = skipped + _observability(params, corr)
    if imu is not None:
        findings += imu["notes"]
    return SensorCalibration(params, corr, raw, findings, vehicle.name, only, streams.source, mag, imu)


def _imu_parameters(imu: dict, vehicle: Any) -> tuple:
    """The IMU's parameters (biases, mount error) as parameter dicts, priors the IMU's turn-on σ
    (10 % of a 0.01 rad/s and 0.1 m/s² floor when the spec has none) and 10° per mount axis; and
    their correlation (each bias triple's own, the mount's)."""
    spec = _core.simulation.imu_settings(_sensor(vehicle, "imu"))
    prior_g = float(spec.gyro_turn_on_bias_rad_s) or 0.01
    prior_a = float(spec.accel_turn_on_bias_m_s2) or 0.1
    out = []
    blocks = []
    for key, unit, prior, cov in (("gyro_bias", "rad/s", prior_g, np.diag(imu["gyro_bias_std_rad_s"] ** 2)),
                                  ("accel_bias", "m/s^2", prior_a, imu["accel_bias_covariance"])):
        value = imu[f"{key}_rad_s" if unit == "rad/s" else f"{key}_m_s2"]
        for i, a in enumerate("xyz"):
            out.append({"name": f"imu.{key}_{a}", "unit": unit, "nominal": 0.0, "estimate": float(value[i]),
                        "std": float(math.sqrt(cov[i, i])), "prior_std": prior, "estimated": True})
        blocks.append(cov)
    m = imu["mount"]
    ok = imu["mount_observed"]
    for i, a in enumerate(("roll", "pitch", "yaw")):
        out.append({"name": f"imu.{a}", "unit": "rad", "nominal": 0.0, "estimate": float(m["rpy_error_rad"][i]) if ok else 0.0,
                    "std": float(math.sqrt(m["covariance"][i, i])) if ok else math.radians(10.0),
                    "prior_std": math.radians(10.0), "estimated": True})
    blocks.append(m["covariance"] if ok else np.eye(3))
    corr = np.eye(len(out))
    for k, c in enumerate(blocks):
        d = np.sqrt(np.diag(c))
        with np.errstate(invalid="ignore", divide="ignore"):
            cc = np.nan_to_num(c / np.outer(d, d))
        np.fill_diagonal(cc, 1.0)
        corr[3 * k:3 * k + 3, 3 * k:3 * k + 3] = cc
    return out, corr


def _combine_depth_zero(params: list, imu: dict) -> None:
    """The depth zero: the floating segment's (imu["depth_zero_m"]) and the GNSS heights' (the DVL
    fit's depth.offset, when estimated) combined by inverse variance, in place."""
    if "depth_zero_m" not in imu:
        return
    p = next((q for q in params if q["name"] == "depth.offset" and q["estimated"]), None)
    b, sb = imu["depth_zero_m"], imu["depth_zero_std_m"]
    if p is None:
        params.append({"name": "depth.offset", "unit": "m", "nominal": 0.0, "estimate": b, "std": sb,
                       "prior_std": 1.0, "estimated": True})
        return
    w1, w2 = 1.0 / p["std"] ** 2, 1.0 / sb ** 2
    p["gnss_estimate"], p["gnss_std"] = p["estimate"], p["std"]
    p["estimate"] = (w1 * p["estimate"] + w2 * b) / (w1 + w2)
    p["std"] = math.sqrt(1.0 / (w1 + w2))


# ---- writing the vehicle file ---------------------------------------------------------------------

def mount_updates(result: SensorCalibration, vehicle: Any) -> dict:
    """The new mounts: ``{sensor name: {"position_m": (3,), "rpy_rad": (3,)}}`` for the DVL and the
    position references, each axis changed only where it is observed (status observed or weak is
    not enough: only ``observed``)."""
    ok = {p["name"]: p for p in result.parameters if p["status"] == "observed"}
    out = {}
    s_mag = _sensor(vehicle, "magnetometer")
    if s_mag is not None and result.magnetometer is not None:
        err = np.array([ok[f"magnetometer.{a}"]["estimate"] if f"magnetometer.{a}" in ok else 0.0
                        for a in ("roll", "pitch", "yaw")])
        if np.any(err != 0.0):
            r = s_mag.mount.rotation @ rotation_from_rpy(err)[0]
            out[s_mag.name] = {"position_m": np.asarray(s_mag.mount.position_m), "rpy_rad": rpy_from_rotation(r)[0]}
    s_imu = _sensor(vehicle, "imu")
    if s_imu is not None and result.imu is not None:
        err = np.array([ok[f"imu.{a}"]["estimate"] if f"imu.{a}" in ok else 0.0 for a in ("roll", "pitch", "yaw")])
        if np.any(err != 0.0):
            r = s_imu.mount.rotation @ rotation_from_rpy(err)[0]
            out[s_imu.name] = {"position_m": np.asarray(s_imu.mount.position_m), "rpy_rad": rpy_from_rotation(r)[0]}
    if result.raw is None:
        return out
    s_dvl = _sensor(vehicle, "dvl")
    pos = np.array(s_dvl.mount.position_m, dtype=float)
    err = np.zeros(3)
    changed = False
    for i, axis in enumerate(("roll", "pitch", "yaw")):
        if f"dvl.{axis}" in ok:
            err[i] = ok[f"dvl.{axis}"]["estimate"]
            changed = True
    for i, axis in enumerate("xyz"):
        if f"dvl.lever_arm_{axis}" in ok:
            pos[i] = ok[f"dvl.lever_arm_{axis}"]["estimate"]
            changed = True
    if changed:
        r = s_dvl.mount.rotation @ rotation_from_rpy(err)[0]
        out[s_dvl.name] = {"position_m": pos, "rpy_rad": rpy_from_rotation(r)[0]}
    for kind in ("gps", "usbl"):
        s = _sensor(vehicle, kind)
        if s is None:
            continue
        pos = np.array(s.mount.position_m, dtype=float)
        changed = False
        for i, axis in enumerate("xyz"):
            if f"{kind}.lever_arm_{axis}" in ok:
                pos[i] = ok[f"{kind}.lever_arm_{axis}"]["estimate"]
                changed = True
        if changed:
            out[s.name] = {"position_m": pos, "rpy_rad": np.asarray(s.mount.rpy)}
    return out


#: The fit's parameters that have a field in a sensor entry's ``calibration`` (docs/vehicle_config.md):
#: parameter -> (sensor type, key, the key's value from the estimate, its rounding). The fit
#: estimates each from the raw readings, so the value is the whole error, whatever the file held.
CALIBRATION_FIELDS = {
    "dvl.scale": ("dvl", "scale_factor", lambda s: 1.0 + s, 7),
    "dvl.time_offset": ("dvl", "time_offset_s", lambda d: d, 5),
    "depth.offset": ("depth", "zero_offset_m", lambda b: b, 5),
}


#: The IMU's calibration keys (3-vectors, sensor frame) and their rounding; parameter names
#: ``imu.gyro_bias_x`` ... (the key less its unit, then the axis).
IMU_CALIBRATION_FIELDS = {"gyro_bias_rad_s": 9, "accel_bias_m_s2": 7}


def calibration_updates(result: SensorCalibration, vehicle: Any) -> dict:
    """The new reading calibrations: ``{sensor name: {"scale_factor": x, "time_offset_s": s,
    "zero_offset_m": m}}`` and the IMU's ``{"gyro_bias_rad_s": [3], "accel_bias_m_s2": [3]}``
    (the observed axes, the file's value for the others) (each key only where its parameter is ``observed``, as for the mounts:
    weak and not observed ones are reported, not written). scale_factor: the DVL reads it times the
    truth; time_offset_s: the DVL's stamp minus the true time, s; zero_offset_m: the pressure
    sensor reads the depth plus it, m."""
    out: dict = {}
    for p in result.parameters:
        if p["name"] not in CALIBRATION_FIELDS or p["status"] != "observed":
            continue
        kind, key, value, digits = CALIBRATION_FIELDS[p["name"]]
        s = _sensor(vehicle, kind)
        if s is not None:
            out.setdefault(s.name, {})[key] = round(float(value(p["estimate"])), digits)
    s_imu = _sensor(vehicle, "imu")
    if s_imu is not None and result.imu is not None:
        by_name = {p["name"]: p for p in result.parameters}
        for key, digits in IMU_CALIBRATION_FIELDS.items():
            # each axis where observed, else the file's value
            value = np.array(getattr(s_imu.calibration, key), dtype=float)
            changed = False
            for i, a in enumerate("xyz"):
                p = by_name.get(f"imu.{key.rsplit('_', 2)[0]}_{a}")
                if p is not None and p["status"] == "observed":
                    value[i] = round(float(p["estimate"]), digits)
                    changed = True
            if changed:
                out.setdefault(s_imu.name, {})[key] = [float(x) for x in value]
    return out


def write_vehicle(result: SensorCalibration, vehicle_path: PathLike, out: Optional[PathLike] = None,
                  logs: Sequence[str] = ()) -> dict:
    """Writes the observed mounts and reading calibrations (the DVL's scale factor and time
    offset, the pressure sensor's zero offset) into the vehicle YAML (in place, or ``out``),
    keeping the rest of the file, with a comment above each changed sensor saying where the values
    came from (and what the vehicle file has no field for). Returns the updates written:
    ``{sensor name: {"position_m", "rpy_rad"} (mount_updates) and/or {"calibration": {...}}
    (calibration_updates)}``."""
    import datetime

    from .yaml_io import update_vehicle_sensor_mounts

    vehicle = load_vehicle(str(vehicle_path))
    updates = mount_updates(result, vehicle)
    readings = calibration_updates(result, vehicle)
    when = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    rms = result.residual_rms()
    head = [f"mount from mvp-gnc calibrate-sensors, {when}, logs: {', '.join(map(str, logs)) or result.sources}"]
    comments = {}
    for name in list(updates) + [n for n in readings if n not in updates]:
        kind = next(str(s.type).split(".")[-1] for s in vehicle.sensors if s.name == name)
        lines = list(head)
        if kind == "magnetometer":
            g = result.magnetometer
            lines.append(f"tilt-compensated heading vs the attitude source RMS "
                         f"{math.degrees(rms['mag_heading_rms_before_rad']):.2f} deg -> "
                         f"{math.degrees(rms['mag_heading_rms_after_rad']):.2f} deg; declination "
                         f"{g['reference']['declination_rad']:+.5f} rad from {g['reference']['source']}")
            lines.append("hard_iron_T = " + _list_text(g["hard_iron_T"]) + ", correction M = W^-1 (rows) = "
                         + "; ".join(_list_text(row, 6) for row in np.asarray(g["correction"]))
                         + " (not in the vehicle file: apply c = M (m - h) in the driver)")
        elif kind == "imu":
            i = result.imu
            lines.append(f"biases over {len(i['segments'])} static segment(s) ({sum(b - a for a, b in i['segments']):.0f} s "
                         f"at rest), mount from {i['mount']['windows']} turning windows against the attitude source; "
                         + "; ".join(i["notes"]))
        elif result.raw is not None:
            lines.append(f"dead-reckoned track vs the fixes (30 s means) RMS {rms['track_rms_before_m']:.2f} m -> "
                         f"{rms['track_rms_after_m']:.2f} m")
        for p in result.parameters:
            if p["name"].startswith(kind + ".") and p["estimated"]:
                note = "" if p["status"] == "observed" else f" ({p['status']}: not applied)"
                if p["name"] in CALIBRATION_FIELDS and p["status"] == "observed":
                    note = f" (calibration.{CALIBRATION_FIELDS[p['name']][1]})"
                if kind == "imu" and "_bias_" in p["name"] and p["status"] == "observed":
                    note = " (calibration.{}_bias_{})".format(p["name"].split(".")[1].split("_")[0],
                                                              "rad_s" if "gyro" in p["name"] else "m_s2")
                if p["name"] == "depth.offset" and result.imu is not None and "depth_zero_m" in result.imu:
                    note += (f" (floating at rest {100 * result.imu['depth_zero_m']:+.2f} +- "
                             f"{100 * result.imu['depth_zero_std_m']:.2f} cm, draft from {result.imu['draft_source']}"
                             + (f"; GNSS heights {100 * p['gnss_estimate']:+.2f} +- {100 * p['gnss_std']:.2f} cm" if "gnss_estimate" in p else "")
                             + ")")
                if p["name"] == "depth.scale" or ".hard_iron_" in p["name"] or ".soft_iron_" in p["name"]:
                    note = " (not in the vehicle file: apply it in the driver)"
                if p["name"] == "magnetometer.inclination":
                    note = " (the Earth's field, not a mount)"
                lines.append(f"{p['name']} = {_value(p)}{note}")
        comments[name] = lines
    if updates or readings:
        update_vehicle_sensor_mounts(vehicle_path, updates, comments, out=out, calibration=readings)
    written = {name: dict(u) for name, u in updates.items()}
    for name, r in readings.items():
        written.setdefault(name, {})["calibration"] = r
    return written


# ---- plots --------------------------------------------------------------------------------------

def plot_magnetometer(result: SensorCalibration, out_dir: PathLike) -> Path:
    """``magnetometer.png``: the magnetometer's samples before (raw, with the fitted ellipsoid's
    outline) and after calibration (on the sphere of the field's intensity) in the sensor frame's
    three planes, µT, and its heading error against the attitude source before / after."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    g = result.magnetometer
    raw, cal = 1e6 * np.asarray(g["raw_T"]), 1e6 * np.asarray(g["calibrated_T"])
    h = 1e6 * np.asarray(g["hard_iron_T"])
    w = np.asarray(g["soft_iron"])
    f = 1e6 * g["reference"]["total_T"]
    fig, axes = plt.subplots(2, 3, figsize=(12, 7.5))
    step = max(1, len(raw) // 4000)
    # The fitted ellipsoid's outline in each plane: h + W (F u) for unit u on the great circle there.
    a = np.linspace(0, 2 * np.pi, 200)
    for k, (i, j) in enumerate(((0, 1), (0, 2), (1, 2))):
        ax = axes[0, k]
        ax.plot(raw[::step, i], raw[::step, j], ".", ms=1.5, color="tab:red", alpha=0.4, label="raw")
        ax.plot(cal[::step, i], cal[::step, j], ".", ms=1.5, color="tab:blue", alpha=0.4, label="calibrated")
        u = np.zeros((len(a), 3))
        u[:, i], u[:, j] = np.cos(a), np.sin(a)
        ell = h + (f * u) @ w.T
        ax.plot(ell[:, i], ell[:, j], "-", color="darkred", lw=1, label="fitted ellipsoid (section)")
        ax.plot(f * np.cos(a), f * np.sin(a), "-", color="navy", lw=1, label=f"sphere |B| = {f:.1f} uT")
        ax.set_xlabel(f"m_{'xyz'[i]}, uT")
        ax.set_ylabel(f"m_{'xyz'[j]}, uT")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
        if k == 0:
            ax.legend(fontsize=7, loc="best")
    ax = axes[1, 0]
    ax.remove()
    ax = fig.add_subplot(2, 3, (4, 6))
    t = np.asarray(g["time_s"])
    wrap = lambda x: (x + np.pi) % (2 * np.pi) - np.pi  # noqa: E731
    for key, colour, label in (("heading_before_rad", "tab:red", "before"), ("heading_after_rad", "tab:blue", "after")):
        e = np.degrees(wrap(np.asarray(g[key]) - np.asarray(g["heading_reference_rad"])))
        ax.plot(t[::step], e[::step], ".", ms=1.5, color=colour, alpha=0.5,
                label=f"{label}: RMS {np.sqrt(np.mean(e ** 2)):.2f} deg")
    ax.set_xlabel("time, s")
    ax.set_ylabel("magnetic heading - attitude heading, deg")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.suptitle(f"{result.vehicle_name}: magnetometer before / after calibration (hard iron "
                 f"{np.linalg.norm(h):.1f} uT, soft iron |W - I| {np.linalg.norm(w - np.eye(3), 2):.3f})")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "magnetometer.png"
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_report(result: SensorCalibration, out_dir: PathLike) -> list:
    """``tracks.png`` (the dead-reckoned track before/after against the fixes) and ``residuals.png``
    (horizontal fix residuals and depth-window residuals before/after) under ``out_dir`` when the
    DVL was calibrated; ``magnetometer.png`` (:func:`plot_magnetometer`) when the magnetometer was."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    extra = [plot_magnetometer(result, out)] if result.magnetometer is not None else []
    if result.raw is None:
        return extra
    r = result.raw
    ref, before, after = r["fix_reference_ne"], r["fix_before_ne"], r["fix_after_ne"]
    seg = r["fix_segment"]
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    ax.plot(ref[:, 1], ref[:, 0], ".", ms=2, color="0.6", label="reference fixes")
    for k, s in enumerate(np.unique(seg)):
        m = seg == s
        ax.plot(before[m, 1], before[m, 0], "-", color="tab:red", lw=1, label="dead reckoning, file mounts" if k == 0 else None)
        ax.plot(after[m, 1], after[m, 0], "-", color="tab:blue", lw=1, label="dead reckoning, calibrated" if k == 0 else None)
    ax.set_xlabel("east, m")
    ax.set_ylabel("north, m")
    ax.set_aspect("equal", adjustable="datalim")
    rms = result.residual_rms()
    ax.set_title(f"{result.vehicle_name}: DVL + attitude dead reckoning at the fixes\n"
                 f"track vs fixes (30 s means) RMS {rms['track_rms_before_m']:.2f} m (file) -> "
                 f"{rms['track_rms_after_m']:.2f} m (calibrated)")
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    tracks = out / "tracks.png"
    fig.tight_layout()
    fig.savefig(tracks, dpi=120)
    plt.close(fig)

    has_depth = len(r["depth_window_time_s"]) > 0
    fig, axes = plt.subplots(2 if has_depth else 1, 1, figsize=(9, 6.5 if has_depth else 3.8), squeeze=False)
    a = axes[0, 0]
    t = r["fix_time_s"]
    bins = np.floor((t - t[0]) / 30.0).astype(int)
    for track, colour, label in ((before, "tab:red", "file mounts"), (after, "tab:blue", "calibrated")):
        d = np.linalg.norm(track - ref, axis=1)
        a.plot(t, d, ".", ms=1, color=colour, alpha=0.25)
        mt = np.array([t[bins == b].mean() for b in np.unique(bins)])
        md = np.array([np.linalg.norm(np.nanmean((track - ref)[bins == b], axis=0)) for b in np.unique(bins)])
        a.plot(mt, md, "-o", ms=3, color=colour, label=f"{label}: 30 s mean")
    a.set_ylabel("horizontal fix residual, m")
    a.set_ylim(0, max(2.0, float(np.nanpercentile(np.linalg.norm(before - ref, axis=1), 99))))
    a.set_xlabel("time, s")
    a.legend(fontsize=8)
    a.grid(alpha=0.3)
    a.set_title("residuals before / after calibration")
    if has_depth:
        b = axes[1, 0]
        tw = r["depth_window_time_s"]
        b.plot(tw, 100 * r["depth_window_before_m"], ".", ms=2, color="tab:red", label="file mounts")
        b.plot(tw, 100 * r["depth_window_after_m"], ".", ms=2, color="tab:blue", label="calibrated")
        b.set_ylabel("depth change - DVL vertical, cm")
        b.set_xlabel("time (end of each depth window), s")
        b.legend(fontsize=8)
        b.grid(alpha=0.3)
    residuals = out / "residuals.png"
    fig.tight_layout()
    fig.savefig(residuals, dpi=120)
    plt.close(fig)
    return [tracks, residuals] + extra


# ---- dead reckoning (for the drift figure) ------------------------------------------------------

def dead_reckon(inputs: dict, rpy_error_rad: Sequence[float] = (0.0, 0.0, 0.0), scale: float = 0.0,
                lever_arm_m: Optional[Sequence[float]] = None, time_offset_s: float = 0.0,
                mount_rpy_rad: Optional[Sequence[float]] = None) -> tuple:
    """DVL + attitude dead reckoning of the centre of gravity from :func:`prepare_inputs` arrays,
    with a mounting (error ``rpy_error_rad`` after the file's mount, or an absolute
    ``mount_rpy_rad``), scale error, DVL lever arm (default: the file's) and time offset.

    Returns
    -------
    (time_s, position) : (n,) s and (n, 3) NED displacement from the first DVL sample, m.
    """
    t_dvl = inputs["dvl_time_s"] - time_offset_s
    v = inputs["dvl_velocity_m_s"]
    t_att = inputs["attitude_time_s"]
    keep = (t_dvl >= t_att[0]) & (t_dvl <= t_att[-1])
    t_dvl, v = t_dvl[keep], v[keep]
    rpy = np.column_stack([np.interp(t_dvl, t_att, np.unwrap(inputs["attitude_rpy_rad"][:, j])) for j in range(3)])
    w = np.column_stack([np.interp(t_dvl, t_att, inputs["attitude_rate_rad_s"][:, j]) for j in range(3)])
    r = rotation_from_rpy(rpy)
    base = rotation_from_rpy(mount_rpy_rad if mount_rpy_rad is not None else inputs["dvl_mount_rpy_rad"])[0]
    r_m = base @ rotation_from_rpy(rpy_error_rad)[0]
    arm = np.asarray(inputs["dvl_mount_position_m"] if lever_arm_m is None else lever_arm_m, dtype=float)
    v_body = v @ r_m.T / (1.0 + scale) - np.cross(w, arm)
    v_ned = np.einsum("nij,nj->ni", r, v_body)
    dt = np.diff(t_dvl)
    p = np.vstack([np.zeros(3), np.cumsum(0.5 * (v_ned[1:] + v_ned[:-1]) * dt[:, None], axis=0)])
    return t_dvl, p
