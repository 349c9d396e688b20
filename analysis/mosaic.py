"""Navigation-aided photomosaics of downward-looking survey frames.

The registration, the global adjustment (Ceres) and the blending (OpenCV stitching) are C++
(``mvp/imaging/mosaic.hpp``, which states the method); this module is their numpy face and adds the
geometry that turns the vehicle's navigation into the prior: a pinhole camera mounted on the body,
looking at a flat seafloor.

Frames
    Camera frame: OpenCV's optical frame (x right, y down in the image, z along the optical axis).
    Body frame: FRD. World: NED, metres. A camera looking straight down with the image top towards
    the bow has ``rotation_body_camera = Rz(+90 deg)`` (camera x = body starboard, y = aft, z = down).
Mosaic plane
    With navigation: north-up pixels at ``gsd_m`` metres per pixel, ``u = (E - E0) / gsd``,
    ``v = (N0 - N) / gsd`` (so a world file maps them to local east/north metres). Without: the
    pixels of the first frame of the largest registered set.

>>> from mvp_gnc.analysis import mosaic
>>> priors = mosaic.plane_transforms(positions_ned, rpy, camera, seabed_depth_m=10.0,
...                                  gsd_m=0.008, origin_ne=(0.0, 0.0))   # doctest: +SKIP
>>> out = mosaic.build_mosaic(frames, priors)                                 # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any, Callable, Optional, Sequence

import numpy as np

from .._core import imaging as _im
from ._settings import fields_of, with_overrides
from .logs import rotation_from_rpy

MosaicSettings = _im.MosaicSettings
PairModel = _im.PairModel
register_pair = _im.register_pair

#: Field names of MosaicSettings, in the C++ struct's order.
SETTINGS_FIELDS = fields_of(MosaicSettings)


@dataclasses.dataclass
class Camera:
    """A pinhole camera mounted on the vehicle.

    Attributes
    ----------
    width_px, height_px : int
        Image size, px.
    fx_px, fy_px, cx_px, cy_px : float
        Focal lengths and principal point, px (OpenCV's K).
    distortion : ndarray, shape (5,)
        OpenCV's (k1, k2, p1, p2, k3); zeros: none.
    rotation_body_camera : ndarray, shape (3, 3)
        The camera frame's axes in the body frame (FRD): x_body = R @ x_camera.
    position_body_m : ndarray, shape (3,)
        The camera's optical centre in the body frame (lever arm from the CG), m.
    """

    width_px: int
    height_px: int
    fx_px: float
    fy_px: float
    cx_px: float
    cy_px: float
    distortion: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(5))
    rotation_body_camera: np.ndarray = dataclasses.field(
        default_factory=lambda: np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]))
    position_body_m: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(3))

    @property
    def K(self) -> np.ndarray:
        """(3, 3) intrinsic matrix."""
        return np.array([[self.fx_px, 0.0, self.cx_px], [0.0, self.fy_px, self.cy_px], [0.0, 0.0, 1.0]])

    def gsd_m(self, altitude_m: float) -> float:
        """Ground sampling distance (m per px) at the image centre looking straight down."""
        return float(altitude_m) / (0.5 * (self.fx_px + self.fy_px))


def camera_from_vehicle(vehicle: Any, name: Optional[str] = None) -> Camera:
    """The Camera of a vehicle's ``camera`` sensor (docs/vehicle_config.md).

    Parameters
    ----------
    vehicle : mvp_gnc.Vehicle
        A loaded vehicle.
    name : str, optional
        The sensor's name (default: the only camera).

    Raises
    ------
    ValueError
        No camera (or several and no name), or a camera without its intrinsics.
    """
    cams = [s for s in vehicle.sensors if str(s.type).split(".")[-1] == "camera"
            and (name is None or s.name == name)]
    if len(cams) != 1:
        raise ValueError(f"vehicle.sensors = {len(cams)} camera(s) named {name or 'any'}: expected "
                         "exactly one camera sensor (docs/vehicle_config.md)")
    s = cams[0]
    spec = dict(s.specs)
    need = ("width_px", "height_px", "fx_px", "fy_px", "cx_px", "cy_px")
    missing = [k for k in need if k not in spec]
    if missing:
        raise ValueError(f"sensors[{s.name}].specs = missing {', '.join(missing)}: expected the "
                         "camera's intrinsics")
    dist = np.array([spec.get(k, 0.0) for k in ("k1", "k2", "p1", "p2", "k3")])
    mount = s.mount
    return Camera(int(spec["width_px"]), int(spec["height_px"]), spec["fx_px"], spec["fy_px"],
                  spec["cx_px"], spec["cy_px"], dist, np.asarray(mount.rotation, dtype=float),
                  np.asarray(mount.position_m, dtype=float).ravel())


def ground_homographies(positions_ned_m: np.ndarray, rpy_rad: np.ndarray, camera: Camera,
                        seabed_depth_m: float | np.ndarray) -> np.ndarray:
    """Pixel -> seafloor (north, east) maps of a camera on the vehicle, one per pose.

    Parameters
    ----------
    positions_ned_m : ndarray, shape (n, 3)
        Body (CG) positions, NED, m.
    rpy_rad : ndarray, shape (n, 3)
        Body attitude, ZYX roll, pitch, yaw, rad (body FRD -> NED).
    camera : Camera
    seabed_depth_m : float or ndarray, shape (n,)
        Depth of the flat seafloor under each frame, m (e.g. the vehicle's depth + DVL altitude).

    Returns
    -------
    ndarray, shape (n, 3, 3)
        Homographies H with (north, east, 1) ~ H @ (x, y, 1) for pixel (x, y) (undistorted).
    """
    p = _rows(positions_ned_m, 3, "positions_ned_m")
    a = _rows(rpy_rad, 3, "rpy_rad")
    if len(a) != len(p):
        raise ValueError(f"rpy_rad = shape {a.shape}: expected ({len(p)}, 3), one row per position")
    depth = np.broadcast_to(np.asarray(seabed_depth_m, dtype=float), (len(p),))
    r_wb = rotation_from_rpy(a)
    r_wc = r_wb @ camera.rotation_body_camera
    centre = p + r_wb @ camera.position_body_m
    m = r_wc @ np.linalg.inv(camera.K)  # pixel -> ray in NED
    d = depth - centre[:, 2]
    if np.any(d <= 0):
        k = int(np.argmax(d <= 0))
        raise ValueError(f"seabed_depth_m[{k}] = {depth[k]:g}: expected below the camera "
                         f"(camera depth {centre[k, 2]:g} m)")
    aff = np.zeros((len(p), 3, 3))
    aff[:, 0, 0] = d
    aff[:, 1, 1] = d
    aff[:, 0, 2] = centre[:, 0]
    aff[:, 1, 2] = centre[:, 1]
    aff[:, 2, 2] = 1.0
    rows = np.stack([m[:, 0], m[:, 1], m[:, 2]], axis=1)
    return aff @ rows


def ground_to_plane(gsd_m: float, origin_ne: Sequence[float]) -> np.ndarray:
    """(3, 3) map (north, east, 1) -> north-up mosaic-plane pixel (u, v, 1) at ``gsd_m`` m/px with
    (north, east) = origin_ne at pixel (0, 0)."""
    if not gsd_m > 0:
        raise ValueError(f"gsd_m = {gsd_m!r}: expected > 0")
    n0, e0 = float(origin_ne[0]), float(origin_ne[1])
    return np.array([[0.0, 1.0 / gsd_m, -e0 / gsd_m], [-1.0 / gsd_m, 0.0, n0 / gsd_m], [0.0, 0.0, 1.0]])


def plane_transforms(positions_ned_m: np.ndarray, rpy_rad: np.ndarray, camera: Camera,
                     seabed_depth_m: float | np.ndarray, gsd_m: float,
                     origin_ne: Sequence[float] = (0.0, 0.0)) -> np.ndarray:
    """Frame pixel -> mosaic-plane pixel transforms (n, 3, 3): the navigation prior of
    :func:`build_mosaic` (:func:`ground_homographies` then :func:`ground_to_plane`)."""
    h = ground_homographies(positions_ned_m, rpy_rad, camera, seabed_depth_m)
    return ground_to_plane(gsd_m, origin_ne) @ h


def make_settings(settings: Optional[MosaicSettings] = None, **overrides: Any) -> MosaicSettings:
    """Settings with ``overrides`` applied by name (``None`` ignored), validated.

    Raises
    ------
    ValueError
        An unknown field or a value out of range (the message names the field).
    """
    return with_overrides(MosaicSettings() if settings is None else settings, SETTINGS_FIELDS, overrides)


def build_mosaic(frames: Sequence[np.ndarray], priors: Optional[np.ndarray] = None,
                 settings: Optional[MosaicSettings] = None,
                 progress: Optional[Callable[[str, int, int], None]] = None,
                 compose: bool = True) -> dict:
    """Registers, adjusts and blends frames into one mosaic (C++ ``mvp::build_mosaic``).

    Parameters
    ----------
    frames : sequence of ndarray
        At least 2 frames, all (height, width) grey or all (height, width, 3) RGB, uint8.
    priors : ndarray, shape (n, 3, 3), optional
        Frame pixel -> mosaic-plane pixel per frame, from the navigation
        (:func:`plane_transforms`); None: registration alone.
    settings : MosaicSettings, optional
    progress : callable (stage, done, total), optional
    compose : bool
        Also warp, compensate and blend (False: placement only).

    Returns
    -------
    dict
        ``transforms`` (n, 3, 3) frame pixel -> mosaic-plane pixel, ``placed`` (n,) bool, ``pairs``,
        ``attempted_pairs``, ``mean_error_px`` and ``rms_error_px`` (inlier distances on the mosaic
        plane after the adjustment, px), ``initial_rms_px``, and with compose ``image`` (H, W, 3)
        uint8, ``mask`` (H, W) uint8, ``origin`` (2,) mosaic-plane coordinates of the image's
        top-left corner, ``scale`` (output px per mosaic-plane px).

    Raises
    ------
    ValueError
        Fewer than 2 frames, mixed shapes or dtypes, priors of the wrong shape, no overlapping pair.
    """
    if isinstance(frames, np.ndarray):
        frames = list(frames)
    if priors is not None:
        priors = np.asarray(priors, dtype=float)
        if priors.shape != (len(frames), 3, 3):
            raise ValueError(f"priors = shape {priors.shape}: expected ({len(frames)}, 3, 3), one "
                             "frame -> mosaic transform per frame")
    return _im.build_mosaic(list(frames), priors, settings or MosaicSettings(), progress, compose)


def frame_footprints(transforms: np.ndarray, width_px: int, height_px: int) -> np.ndarray:
    """(n, 4, 2) mosaic-plane corners (top-left, top-right, bottom-right, bottom-left) of frames
    placed by ``transforms`` (n, 3, 3)."""
    t = np.asarray(transforms, dtype=float)
    c = np.array([[0, 0, 1], [width_px, 0, 1], [width_px, height_px, 1], [0, height_px, 1]], float)
    q = np.einsum("nij,kj->nki", t, c)
    return q[..., :2] / q[..., 2:3]


def similarity_fit(src: np.ndarray, dst: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Least-squares similarity dst ~ s R src + t (Umeyama 1991, no reflection).

    Parameters
    ----------
    src, dst : ndarray, shape (m, 2)

    Returns
    -------
    (s, R (2, 2), t (2,))
    """
    src = np.asarray(src, float)
    dst = np.asarray(dst, float)
    ms, md = src.mean(0), dst.mean(0)
    a, b = src - ms, dst - md
    u, sig, vt = np.linalg.svd(b.T @ a / len(a))
    d = np.diag([1.0, np.sign(np.linalg.det(u @ vt))])
    r = u @ d @ vt
    s = float(np.trace(np.diag(sig) @ d) / (a ** 2).sum(1).mean())
    return s, r, md - s * r @ ms


def registration_error(transforms: np.ndarray, truth: np.ndarray, placed: np.ndarray,
                       width_px: int, height_px: int, grid: int = 5) -> dict:
    """Registration error of placed frames against the true frame -> plane maps, after the best
    similarity alignment of the whole mosaic onto the truth.

    Parameters
    ----------
    transforms, truth : ndarray, shape (n, 3, 3)
        Estimated and true frame pixel -> plane maps (truth in native-GSD pixels).
    placed : ndarray, shape (n,) of bool
    width_px, height_px : int
    grid : int
        Points per side of the grid sampled in each frame.

    Returns
    -------
    dict
        ``rms_px``, ``max_px`` (in the truth's pixels), ``placed`` (count), ``scale`` (of the
        alignment).
    """
    placed = np.asarray(placed, bool)
    xs, ys = np.meshgrid(np.linspace(0, width_px, grid), np.linspace(0, height_px, grid))
    pts = np.stack([xs.ravel(), ys.ravel(), np.ones(xs.size)], axis=1)

    def project(t):
        q = np.einsum("nij,kj->nki", t, pts)
        return (q[..., :2] / q[..., 2:3]).reshape(-1, 2)

    est, tru = project(np.asarray(transforms)[placed]), project(np.asarray(truth)[placed])
    s, r, t = similarity_fit(est, tru)
    err = np.linalg.norm(est @ (s * r).T + t - tru, axis=1)
    return {"rms_px": float(np.sqrt(np.mean(err ** 2))), "max_px": float(err.max()),
            "placed": int(placed.sum()), "scale": s}


def write_world_file(path: str | Path, origin_px: Sequence[float], scale: float, gsd_m: float,
                     origin_ne: Sequence[float]) -> Path:
    """ESRI world file (.pgw beside a PNG) for a mosaic image on the north-up plane: six lines
    (x size, 0, 0, -y size, easting and northing of the top-left pixel's centre), local east/north
    metres from the navigation origin."""
    px = gsd_m / scale
    e = float(origin_ne[1]) + (float(origin_px[0]) + 0.5 / scale) * gsd_m
    n = float(origin_ne[0]) - (float(origin_px[1]) + 0.5 / scale) * gsd_m
    path = Path(path)
    path.write_text(f"{px:.9f}\n0.0\n0.0\n{-px:.9f}\n{e:.6f}\n{n:.6f}\n")
    return path


def write_footprints(path: str | Path, names: Sequence[str], transforms: np.ndarray,
                     placed: np.ndarray, width_px: int, height_px: int,
                     gsd_m: Optional[float] = None, origin_ne: Sequence[float] = (0.0, 0.0),
                     datum: Optional[dict] = None) -> Path:
    """GeoJSON FeatureCollection of the placed frames' footprints (one Polygon each).

    With ``gsd_m`` (the mosaic plane is north-up, ``origin_ne`` its navigation origin, m) and a
    ``datum`` (lat_deg, lon_deg[, h_m], the NED frame's geodetic origin), coordinates are
    [longitude, latitude] in WGS84 degrees as RFC 7946 requires, so GIS tools place them; with
    ``gsd_m`` alone they are [east, north] local metres from the NED origin (not placeable on the
    Earth: say so in the collection's properties); without navigation, mosaic-plane pixels [u, v].
    Rings run counter-clockwise on the map (RFC 7946's right-hand rule).
    """
    corners = frame_footprints(transforms, width_px, height_px)
    local = None
    if gsd_m is not None and datum is not None:
        from ..navigation import LocalNed
        d = [float(x) for x in datum]
        if len(d) not in (2, 3):
            raise ValueError(f"datum = {datum!r}: expected (lat_deg, lon_deg[, h_m])")
        local = LocalNed(d[0], d[1], d[2] if len(d) == 3 else 0.0)
    feats = []
    for k, (name, quad) in enumerate(zip(names, corners)):
        if not placed[k]:
            continue
        if gsd_m is not None:
            ring = [[float(origin_ne[1]) + u * gsd_m, float(origin_ne[0]) - v * gsd_m] for u, v in quad]
            if local is not None:
                ring = [[round(float(g[1]), 9), round(float(g[0]), 9)]
                        for g in (local.to_geodetic([n, e, 0.0]) for e, n in ring)]
        else:
            ring = [[float(u), float(v)] for u, v in quad]
        # Counter-clockwise in x-right, y-up axes (east/north, lon/lat); pixel rows run down, so
        # the pixel rings are left as they are.
        if gsd_m is not None and _signed_area(ring) < 0:
            ring = ring[::-1]
        ring.append(ring[0])
        feats.append({"type": "Feature", "properties": {"frame": str(name), "index": k},
                      "geometry": {"type": "Polygon", "coordinates": [ring]}})
    if local is not None:
        what = "WGS84 longitude, latitude, degrees (RFC 7946)"
    elif gsd_m is not None:
        what = "local east/north, m, from the navigation origin (no datum given: not WGS84)"
    else:
        what = "mosaic-plane pixels (no navigation)"
    doc = {"type": "FeatureCollection",
           "properties": {"coordinates": what, "datum": list(datum) if datum is not None else None},
           "features": feats}
    path = Path(path)
    path.write_text(json.dumps(doc, indent=1))
    return path


def _signed_area(ring: Sequence[Sequence[float]]) -> float:
    """Shoelace area of a closed-or-open polygon, > 0 when counter-clockwise (x right, y up)."""
    x = np.array([p[0] for p in ring])
    y = np.array([p[1] for p in ring])
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _rows(a: Any, cols: int, name: str) -> np.ndarray:
    arr = np.asarray(a, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != cols or len(arr) == 0:
        raise ValueError(f"{name} = shape {arr.shape}: expected (n, {cols}) with n >= 1")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} = non-finite values: expected finite numbers")
    return arr
