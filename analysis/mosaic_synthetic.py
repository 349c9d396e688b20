"""Synthetic photomosaic cases with known truth.

A lawnmower survey of the ALPHA vehicle (examples/alpha/vehicle.yaml) is flown by the project's
simulator with the EKF in the loop (``mvp_gnc.missions.run_mission``); a downward pinhole camera
(:data:`CAMERA`: 480 x 360 px, f = 380 px, mounted 0.3 m forward of the CG, image top towards the bow)
takes a frame every ``frame_interval_s`` of a procedurally textured flat seafloor, rendered from the
*true* poses with lens vignetting (cos^4), a blue-green colour cast with backscatter, and noise.
The mosaic is built from the frames alone and with the navigation prior from the *EKF's* poses
(navigation error is the prior's only error source: the seafloor depth and the camera are known),
and its placement compared with the truth after the best similarity alignment of the whole mosaic
(:func:`mvp_gnc.analysis.mosaic.registration_error`), in pixels at the frames' native ground
sampling distance and in metres.

Two seafloors: ``textured`` (pebbles and multi-scale albedo, ~25 % contrast) and ``sand`` (1.5 %
grain under the frames' noise and vignetting: little for features to hold on to).

``python -m mvp_gnc.analysis.mosaic_synthetic`` prints the table of docs/mosaics.md.
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path
from typing import Any, Optional

import numpy as np

from .mosaic import Camera, build_mosaic, ground_homographies, ground_to_plane, make_settings, \
    plane_transforms, registration_error

#: The synthetic camera: 480 x 360 px, f = 380 px (64 deg x 51 deg field of view), looking down,
#: image top towards the bow, 0.3 m forward of and 0.15 m below the CG.
CAMERA = Camera(480, 360, 380.0, 380.0, 239.5, 179.5, position_body_m=np.array([0.3, 0.0, 0.15]))
SEABED_DEPTH_M = 7.0
SURVEY_DEPTH_M = 4.0
#: Line length (north), spacing (east) and count of the lawnmower.
LINE_M, SPACING_M, LINES = 14.0, 2.2, 4
TEXTURE_RES_M = 0.005


def alpha_vehicle() -> Path:
    """examples/alpha/vehicle.yaml of the mvp-gnc checkout: beside this file's source tree, else
    under the working directory (an installed package carries no examples)."""
    for root in (Path(__file__).resolve().parents[1], Path.cwd()):
        path = root / "examples" / "alpha" / "vehicle.yaml"
        if path.is_file():
            return path
    raise FileNotFoundError("examples/alpha/vehicle.yaml: not found beside the package or in the working "
                            "directory; run from the mvp-gnc checkout")


def mission_yaml(vehicle_path: Path) -> str:
    """The lawnmower mission (docs/missions.md) at SURVEY_DEPTH_M over a flat seafloor."""
    pts = []
    for k in range(LINES):
        e = k * SPACING_M
        a, b = (0.0, LINE_M) if k % 2 == 0 else (LINE_M, 0.0)
        pts += [[a, e, SURVEY_DEPTH_M], [b, e, SURVEY_DEPTH_M]]
    points = "\n".join(f"      - [{p[0]:.2f}, {p[1]:.2f}, {p[2]:.2f}]" for p in pts)
    return f"""name: mosaic_lawnmower
vehicle: {vehicle_path}
datum: {{lat_deg: 41.4906, lon_deg: -71.4197, h_m: 0.0}}
waypoints:
  lines:
    frame: ned
    points:
{points}
behaviors:
  lines:
    type: path_following
    waypoints: lines
    surge_speed_m_s: 0.4
    lookahead_min_m: 1.5
    lookahead_max_m: 3.0
    lookahead_gamma_per_m: 0.5
    integral_gain: 0.3
    acceptance_radius_m: 1.0
    yaw_rate_max_rad_s: 0.3
    timeout_s: 900.0
states:
  survey:
    mode: flight
    behaviors:
      lines: {{priority: 10, on_done: finished, on_failed: finished}}
    transitions: [finished]
  finished:
    mode: flight
    hold: {{pitch: 0.0, u: 0.0}}
initial: survey
simulation:
  duration_s: 400.0
  control_rate_Hz: 20.0
  physics_rate_Hz: 500.0
  initial_state: {{x: -2.0, z: {SURVEY_DEPTH_M}}}
  seabed_depth_m: {SEABED_DEPTH_M}
  slew_limits: false
  end_state: finished
"""


def simulate_survey(nav_seed: int = 0, frame_interval_s: float = 2.0) -> dict[str, np.ndarray]:
    """Flies the lawnmower with the EKF in the loop; the poses at each frame's time.

    Returns
    -------
    dict
        ``time_s`` (n,), ``true_position`` / ``nav_position`` (n, 3) NED m, ``true_rpy`` /
        ``nav_rpy`` (n, 3) rad, for the frames taken on the lines (after the vehicle reaches the
        first line's start).
    """
    from ..missions import run_mission
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "mission.yaml"
        path.write_text(mission_yaml(alpha_vehicle()))
        res = run_mission(path, navigation="ekf", nav_seed=nav_seed)
    log = res.log
    t = log.time_s
    true_p = np.stack([log.true(d) for d in ("x", "y", "z")], axis=1)
    true_a = np.stack([log.true(d) for d in ("roll", "pitch", "yaw")], axis=1)
    nav_p = np.stack([log.estimate(d) for d in ("x", "y", "z")], axis=1)
    nav_a = np.stack([log.estimate(d) for d in ("roll", "pitch", "yaw")], axis=1)
    start = int(np.argmax(true_p[:, 0] > -0.5))  # first line reached
    end = len(t) - 1 - int(np.argmax(np.linalg.norm(np.diff(true_p[::-1, :2], axis=0), axis=1) > 1e-3))
    idx = np.arange(start, end, max(1, int(round(frame_interval_s / (t[1] - t[0])))))
    return {"time_s": t[idx], "true_position": true_p[idx], "true_rpy": true_a[idx],
            "nav_position": nav_p[idx], "nav_rpy": nav_a[idx]}


def _noise_octave(shape: tuple[int, int], cells: tuple[int, int], rng: np.random.Generator) -> np.ndarray:
    from scipy import ndimage
    g = rng.standard_normal((cells[0] + 3, cells[1] + 3))
    z = ndimage.zoom(g, ((shape[0] + 2) / (cells[0] + 3) * 1.0001, (shape[1] + 2) / (cells[1] + 3) * 1.0001),
                     order=3)
    return z[1:shape[0] + 1, 1:shape[1] + 1]


def seafloor(kind: str, extent_ne_m: tuple[tuple[float, float], tuple[float, float]],
             res_m: float = TEXTURE_RES_M, seed: int = 1) -> np.ndarray:
    """Albedo (rows = north, cols = east) of a procedural seafloor, float32 in [0, 1].

    kind: ``textured`` (multi-scale noise and pebbles) or ``sand`` (faint grain).
    """
    from scipy import ndimage
    rng = np.random.default_rng(seed)
    (n0, n1), (e0, e1) = extent_ne_m
    shape = (int(math.ceil((n1 - n0) / res_m)), int(math.ceil((e1 - e0) / res_m)))
    if kind == "textured":
        a = np.zeros(shape, np.float32)
        for cell_m, amp in ((2.0, 0.08), (0.5, 0.06), (0.12, 0.05), (0.03, 0.04)):
            cells = (max(2, int(shape[0] * res_m / cell_m)), max(2, int(shape[1] * res_m / cell_m)))
            a += amp * _noise_octave(shape, cells, rng).astype(np.float32)
        a += 0.45
        # Pebbles: discs of 1-6 cm, darker or lighter, with a soft edge.
        n = int(3.0 * (n1 - n0) * (e1 - e0) / 0.05)
        rr = rng.uniform(0.01, 0.06, n) / res_m
        cy, cx = rng.uniform(0, shape[0], n), rng.uniform(0, shape[1], n)
        val = rng.uniform(-0.25, 0.3, n)
        peb = np.zeros(shape, np.float32)
        for y, x, r, v in zip(cy, cx, rr, val):
            y0, y1 = int(max(0, y - r)), int(min(shape[0], y + r + 1))
            x0, x1 = int(max(0, x - r)), int(min(shape[1], x + r + 1))
            if y1 <= y0 or x1 <= x0:
                continue
            yy, xx = np.ogrid[y0:y1, x0:x1]
            disc = ((yy - y) ** 2 + (xx - x) ** 2) <= r * r
            peb[y0:y1, x0:x1][disc] = v
        a += ndimage.gaussian_filter(peb, 1.0)
    elif kind == "sand":
        grain = ndimage.gaussian_filter(rng.standard_normal(shape).astype(np.float32), 1.2)
        grain /= grain.std()
        cells = (max(2, int(shape[0] * res_m / 3.0)), max(2, int(shape[1] * res_m / 3.0)))
        a = 0.55 + 0.015 * grain + 0.03 * _noise_octave(shape, cells, rng).astype(np.float32)
    else:
        raise ValueError(f"kind = {kind!r}: expected 'textured' or 'sand'")
    return np.clip(a, 0.0, 1.0).astype(np.float32)


def render_frames(albedo: np.ndarray, origin_ne: tuple[float, float], res_m: float,
                  positions: np.ndarray, rpy: np.ndarray, camera: Camera = CAMERA,
                  seabed_depth_m: float = SEABED_DEPTH_M, noise: float = 0.01,
                  seed: int = 2) -> list[np.ndarray]:
    """(height, width, 3) uint8 RGB frames of the seafloor seen from ``positions`` / ``rpy``
    (NED, rad), with cos^4 vignetting, a colour cast, backscatter and Gaussian noise of ``noise``
    (fraction of full scale)."""
    from scipy import ndimage
    rng = np.random.default_rng(seed)
    h = ground_homographies(positions, rpy, camera, seabed_depth_m)
    ys, xs = np.mgrid[0:camera.height_px, 0:camera.width_px].astype(float)
    pix = np.stack([xs.ravel(), ys.ravel(), np.ones(xs.size)])
    r2 = ((xs - camera.cx_px) / camera.fx_px) ** 2 + ((ys - camera.cy_px) / camera.fy_px) ** 2
    vignette = (1.0 / (1.0 + r2)) ** 2  # cos^4 of the off-axis angle
    cast = np.array([0.35, 0.78, 0.70])     # red absorbed most
    backscatter = np.array([0.02, 0.07, 0.09])
    smooth = ndimage.gaussian_filter(albedo, 0.6)  # the pixel footprint (GSD ~1.6 texels)
    frames = []
    for hk in h:
        g = hk @ pix
        n, e = g[0] / g[2], g[1] / g[2]
        rows, cols = (n - origin_ne[0]) / res_m, (e - origin_ne[1]) / res_m
        a = ndimage.map_coordinates(smooth, [rows, cols], order=1, mode="reflect").reshape(xs.shape)
        img = (a[..., None] * cast[None, None, :] * 1.6 + backscatter) * vignette[..., None]
        img = img + rng.normal(0.0, noise, img.shape)
        frames.append(np.round(np.clip(img, 0, 1) * 255).astype(np.uint8))
    return frames


def run_case(kind: str, survey: dict[str, np.ndarray], with_prior: bool,
             frames: Optional[list[np.ndarray]] = None, compose: bool = False,
             settings: Any = None) -> dict:
    """Mosaic of one case; its registration error against the truth (px at native GSD and m)."""
    gsd = CAMERA.gsd_m(SEABED_DEPTH_M - SURVEY_DEPTH_M - CAMERA.position_body_m[2])
    if frames is None:
        frames = synthetic_frames(kind, survey)
    truth = plane_transforms(survey["true_position"], survey["true_rpy"], CAMERA, SEABED_DEPTH_M, gsd)
    priors = None
    if with_prior:
        priors = plane_transforms(survey["nav_position"], survey["nav_rpy"], CAMERA, SEABED_DEPTH_M, gsd)
    s = settings or make_settings(prior_sigma_px=0.3 / gsd)
    t0 = time.perf_counter()
    try:
        out = build_mosaic(frames, priors, s, compose=compose)
    except ValueError as err:
        if with_prior or "no overlapping pair" not in str(err):
            raise
        # Frames alone: not one pair verified, so no frame can be placed.
        return {"kind": kind, "prior": False, "frames": len(frames), "placed": 0, "pairs": 0,
                "rms_px": float("nan"), "max_px": float("nan"), "rms_m": float("nan"),
                "max_m": float("nan"), "seconds": time.perf_counter() - t0,
                "inlier_mean_px": float("nan"), "gsd_m": gsd, "out": None}
    seconds = time.perf_counter() - t0
    err = registration_error(out["transforms"], truth, out["placed"], CAMERA.width_px, CAMERA.height_px)
    res = {"kind": kind, "prior": with_prior, "frames": len(frames), "placed": err["placed"],
           "pairs": len(out["pairs"]), "rms_px": err["rms_px"], "max_px": err["max_px"],
           "rms_m": err["rms_px"] * gsd, "max_m": err["max_px"] * gsd, "seconds": seconds,
           "inlier_mean_px": out["mean_error_px"], "gsd_m": gsd, "out": out}
    if with_prior:
        nav = registration_error(priors, truth, np.ones(len(frames), bool), CAMERA.width_px,
                                 CAMERA.height_px)
        res["nav_rms_px"] = nav["rms_px"]
        res["nav_rms_m"] = nav["rms_px"] * gsd
    return res


def synthetic_frames(kind: str, survey: dict[str, np.ndarray], seed: int = 1) -> list[np.ndarray]:
    """Frames of the ``kind`` seafloor along the survey's true poses."""
    p = survey["true_position"]
    margin = 4.0
    origin = (float(p[:, 0].min() - margin), float(p[:, 1].min() - margin))
    extent = ((origin[0], float(p[:, 0].max() + margin)), (origin[1], float(p[:, 1].max() + margin)))
    albedo = seafloor(kind, extent, TEXTURE_RES_M, seed=seed)
    return render_frames(albedo, origin, TEXTURE_RES_M, p, survey["true_rpy"], seed=seed + 1)


def main(argv: Optional[list[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--nav-seed", type=int, default=0)
    ap.add_argument("--frames", type=int, default=None, metavar="N",
                    help="the survey's first N frames only (docs/mosaics.md's table: 50)")
    ap.add_argument("--out", default=None, help="folder for the mosaics and frames (PNG)")
    args = ap.parse_args(argv)
    survey = simulate_survey(args.nav_seed)
    if args.frames is not None:
        if args.frames < 2:
            ap.error(f"--frames = {args.frames}: expected at least 2")
        survey = {k: v[:args.frames] for k, v in survey.items()}
    print(f"survey: {len(survey['time_s'])} frames over {survey['time_s'][-1] - survey['time_s'][0]:.0f} s, "
          f"GSD {CAMERA.gsd_m(SEABED_DEPTH_M - SURVEY_DEPTH_M - CAMERA.position_body_m[2]) * 1000:.2f} mm")
    print(f"{'seafloor':10s} {'prior':6s} {'placed':>8s} {'pairs':>6s} {'RMS px':>8s} {'max px':>8s} "
          f"{'RMS m':>8s} {'nav RMS m':>9s} {'s':>6s}")
    for kind in ("textured", "sand"):
        frames = synthetic_frames(kind, survey)
        for prior in (False, True):
            r = run_case(kind, survey, prior, frames, compose=args.out is not None)
            nav = f"{r['nav_rms_m']:9.3f}" if prior else f"{'-':>9s}"
            print(f"{kind:10s} {'yes' if prior else 'no':6s} {r['placed']:>3d}/{r['frames']:<4d} "
                  f"{r['pairs']:6d} {r['rms_px']:8.2f} {r['max_px']:8.2f} {r['rms_m']:8.4f} {nav} "
                  f"{r['seconds']:6.1f}")
            if args.out and r["out"] is not None:
                from .colour import write_image
                out = Path(args.out)
                out.mkdir(parents=True, exist_ok=True)
                write_image(out / f"{kind}_{'prior' if prior else 'noprior'}.png", r["out"]["image"])
                write_image(out / f"{kind}_frame0.png", frames[0])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
