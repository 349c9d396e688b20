"""``mvp-gnc mosaic``: a photomosaic of survey frames, aided by the navigation log when given."""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import time
from pathlib import Path
from typing import Optional, Sequence

import numpy as np

from .colour import collect_images, correct_colour, read_image, write_image
from .colour_cli import _Progress
from .mosaic import (MosaicSettings, PairModel, build_mosaic, camera_from_vehicle, frame_footprints,
                     make_settings, plane_transforms, write_footprints, write_world_file)

MOSAIC_PNG = "mosaic.png"
_NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?")


def frame_times(files: Sequence[Path], times_csv: Optional[str]) -> np.ndarray:
    """Capture time (s, the log's clock) of each frame: from ``times_csv`` (``name,time_s`` rows,
    name = file name or stem) or else the last number in each file's stem (``t12.50.png``)."""
    if times_csv:
        table = {}
        for line in Path(times_csv).read_text().splitlines():
            parts = [p.strip() for p in line.split(",")]
            if len(parts) < 2 or parts[0] in ("name", ""):
                continue
            try:
                table[parts[0]] = float(parts[1])
            except ValueError:
                raise ValueError(f"{times_csv}: {line!r}: expected name,time_s") from None
        out = []
        for f in files:
            t = table.get(f.name, table.get(f.stem))
            if t is None:
                raise ValueError(f"{times_csv}: {f.name} = (missing): expected a time_s for every frame")
            out.append(t)
        return np.array(out)
    out = []
    for f in files:
        nums = _NUMBER.findall(f.stem)
        if not nums:
            raise ValueError(f"frames[{f.name}] = no number in the name: expected the capture time in "
                             "the file name (t12.50.png) or --frame-times CSV")
        out.append(float(nums[-1]))
    return np.array(out)


def poses_at(log_path: str, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Navigation poses at ``times``: positions (n, 3) NED m and ZYX rpy (n, 3) rad, interpolated
    from a project log's ``est.*`` columns (``true.*`` when the run had no navigation)."""
    from .logs import read_table
    table = read_table(log_path)
    group = "est" if "est.x" in table else "true"
    if f"{group}.x" not in table:
        raise ValueError(f"{log_path}: est.x = (missing): expected a project log (docs/log_format.md)")
    t = np.asarray(table["time_s"], dtype=float)
    if np.any(times < t[0]) or np.any(times > t[-1]):
        k = int(np.argmax((times < t[0]) | (times > t[-1])))
        raise ValueError(f"frame time = {times[k]:g} s: expected within the log, {t[0]:g} ... {t[-1]:g} s")
    pos = np.stack([np.interp(times, t, np.asarray(table[f"{group}.{d}"], float)) for d in "xyz"], 1)
    rpy = []
    for d in ("roll", "pitch", "yaw"):
        a = np.unwrap(np.asarray(table[f"{group}.{d}"], float))
        rpy.append(np.interp(times, t, a))
    return pos, np.stack(rpy, 1)


def datum_beside(log_path: str) -> Optional[tuple]:
    """The ``datum`` of the ``sensors.json`` in the log's folder (``mvp-gnc sim --sensors``), or None."""
    meta = Path(log_path).parent / "sensors.json"
    if not meta.is_file():
        return None
    try:
        d = json.loads(meta.read_text()).get("datum")
    except (OSError, ValueError, AttributeError):
        return None
    return tuple(float(x) for x in d) if isinstance(d, list) and len(d) in (2, 3) else None


def run(inputs: Sequence[str], out_dir: str | Path, *, log: Optional[str] = None,
        vehicle: Optional[str] = None, seabed_depth_m: Optional[float] = None,
        frame_times_csv: Optional[str] = None, gsd_m: Optional[float] = None,
        colour_correct: bool = False, settings: Optional[MosaicSettings] = None,
        datum: Optional[Sequence[float]] = None, stream=None) -> dict:
    """Builds the mosaic of ``inputs`` into ``out_dir`` (see ``mvp-gnc mosaic -h``).

    ``datum`` (lat_deg, lon_deg[, h_m]): the NED frame's geodetic origin, for footprints in
    longitude and latitude; by default the ``datum`` of a ``sensors.json`` beside the log
    (docs/log_format.md), if there is one.

    Returns a summary dict (frames, placed, pairs, mean/rms inlier error px, footprint size, verdict,
    and the paths written).
    """
    files = collect_images(list(inputs))
    if len(files) < 2:
        raise ValueError(f"FRAMES = {len(files)} image(s): expected at least 2 frames")
    if (log is None) != (vehicle is None):
        raise ValueError("--log/--vehicle = only one given: expected both (the poses and the camera) or neither")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    progress = _Progress(len(files), stream)
    frames = []
    for f in files:
        img = read_image(f)
        if img.dtype == np.uint16:
            img = (img >> 8).astype(np.uint8)
        if colour_correct:
            img = correct_colour(img)
        if not colour_correct and np.array_equal(img[..., 0], img[..., 1]) and np.array_equal(img[..., 1], img[..., 2]):
            img = np.ascontiguousarray(img[..., 0])  # greyscale frames stay grey inside
        frames.append(img)
        progress.step(f"read {f.name}")
    shape = frames[0].shape
    priors, origin_ne, camera = None, (0.0, 0.0), None
    if datum is not None and len(datum) not in (2, 3):
        raise ValueError(f"--datum = {','.join(map(str, datum))}: expected LAT,LON[,H] (degrees, m)")
    if log is not None and datum is None:
        datum = datum_beside(log)
    if log is not None:
        from .. import load_vehicle
        camera = camera_from_vehicle(load_vehicle(vehicle))
        if (camera.height_px, camera.width_px) != shape[:2]:
            raise ValueError(f"camera.width_px x height_px = {camera.width_px} x {camera.height_px}: "
                             f"expected the frames' size, {shape[1]} x {shape[0]}")
        if seabed_depth_m is None:
            raise ValueError("--seabed-depth = (missing): expected the seafloor depth (m) with --log")
        times = frame_times(files, frame_times_csv)
        pos, rpy = poses_at(log, times)
        altitude = float(np.median(seabed_depth_m - pos[:, 2] - camera.position_body_m[2]))
        gsd_m = gsd_m or camera.gsd_m(altitude)
        origin_ne = (float(pos[:, 0].max()), float(pos[:, 1].min()))
        priors = plane_transforms(pos, rpy, camera, seabed_depth_m, gsd_m, origin_ne)
        settings = settings or make_settings(prior_sigma_px=max(5.0, 0.3 / gsd_m))
    settings = settings or MosaicSettings()
    stage_bar: dict = {}

    def on_progress(stage: str, done: int, total: int) -> None:
        if stage not in stage_bar:
            stage_bar[stage] = _Progress(max(1, total), stream)
        bar = stage_bar[stage]
        while bar.done < min(done, bar.total):
            bar.step(stage)

    t0 = time.perf_counter()
    res = build_mosaic(frames, priors, settings, progress=on_progress)
    seconds = time.perf_counter() - t0
    png = out / MOSAIC_PNG
    write_image(png, res["image"] if res["image"].ndim == 3 else np.repeat(res["image"][..., None], 3, 2))
    written = [png]
    placed = res["placed"]
    h, w = shape[:2]
    if priors is not None:
        written.append(write_world_file(png.with_suffix(".pgw"), res["origin"], res["scale"], gsd_m, origin_ne))
    written.append(write_footprints(out / "footprints.geojson", [f.name for f in files], res["transforms"],
                                    placed, w, h, gsd_m if priors is not None else None, origin_ne, datum))
    quads = frame_footprints(res["transforms"][placed], w, h).reshape(-1, 2)
    span = quads.max(0) - quads.min(0)
    unit = "m" if priors is not None else "px"
    if priors is not None:
        span = span * gsd_m
    n_placed = int(placed.sum())
    verdict = ("good" if n_placed == len(files) and res["mean_error_px"] < 2.0 else
               "check" if n_placed >= 0.8 * len(files) and res["mean_error_px"] < 5.0 else "poor")
    return {"frames": len(files), "placed": n_placed, "pairs": len(res["pairs"]),
            "attempted_pairs": res["attempted_pairs"], "mean_error_px": res["mean_error_px"],
            "rms_error_px": res["rms_error_px"], "footprint": (float(span[0]), float(span[1])),
            "footprint_unit": unit, "verdict": verdict, "seconds": seconds, "written": written,
            "navigation": priors is not None,
            "unplaced": [f.name for f, p in zip(files, placed) if not p]}


def _mosaic(args: argparse.Namespace) -> int:
    overrides = {"pair_model": PairModel.homography if args.homography else None,
                 "canvas_scale": args.scale, "blend_bands": args.bands, "min_inliers": args.min_inliers}
    settings = make_settings(**overrides) if any(v is not None for v in overrides.values()) else None
    try:
        s = run(args.frames, args.out, log=args.log, vehicle=args.vehicle, seabed_depth_m=args.seabed_depth,
                frame_times_csv=args.frame_times, gsd_m=args.gsd, colour_correct=args.color_correct,
                settings=settings, datum=args.datum)
    except ValueError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    w, h = s["footprint"]
    unit = s["footprint_unit"]
    print(f"{s['verdict']}: {s['placed']}/{s['frames']} frames placed "
          f"({'with' if s['navigation'] else 'without'} navigation), {s['pairs']} of "
          f"{s['attempted_pairs']} pairs registered, inlier reprojection error mean "
          f"{s['mean_error_px']:.2f} px (RMS {s['rms_error_px']:.2f} px), footprint "
          f"{w:.{2 if unit == 'm' else 0}f} x {h:.{2 if unit == 'm' else 0}f} {unit}, {s['seconds']:.1f} s")
    if s["unplaced"]:
        print(f"not placed (no registered overlap{'' if s['navigation'] else '; give --log to place them by navigation'}): "
              f"{', '.join(s['unplaced'])}")
    for p in s["written"]:
        print(f"wrote {p}")
    return 0 if s["verdict"] != "poor" else 1


def _datum(text: str) -> tuple:
    try:
        d = tuple(float(x) for x in text.split(","))
    except ValueError:
        d = ()
    if len(d) not in (2, 3) or not all(math.isfinite(x) for x in d) or abs(d[0]) > 90 or abs(d[1]) > 180:
        raise argparse.ArgumentTypeError(f"{text!r}: expected LAT,LON[,H] (degrees in [-90, 90] and "
                                         "[-180, 180], m)")
    return d


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "mosaic", help="photomosaic of survey frames (ORB + RANSAC, Ceres adjustment, multi-band blending)",
        description="Mosaic downward-looking frames: ORB features matched and verified by RANSAC, "
        "a global adjustment over all overlaps (Ceres, Huber loss), exposure compensation, seams and "
        "multi-band blending (OpenCV). With --log and --vehicle the navigation (poses at each frame's "
        "time, the vehicle's camera entry) seeds and constrains the matching and georeferences the "
        "result (PNG + world file, footprints as GeoJSON). docs/mosaics.md.")
    p.add_argument("frames", nargs="+", metavar="FRAMES", help="image files or folders of images")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created)")
    p.add_argument("--log", help="navigation log (docs/log_format.md: est.* or true.* columns)")
    p.add_argument("--vehicle", metavar="V.yaml", help="vehicle file with a camera sensor")
    p.add_argument("--seabed-depth", type=float, default=None, metavar="M",
                   help="depth of the (flat) seafloor, m, with --log")
    p.add_argument("--frame-times", metavar="CSV",
                   help="name,time_s of each frame (default: the last number in each file name)")
    p.add_argument("--gsd", type=float, default=None, metavar="M",
                   help="mosaic metres per pixel with --log (default: the frames' native GSD)")
    p.add_argument("--datum", type=_datum, default=None, metavar="LAT,LON[,H]",
                   help="geodetic origin of the log's NED frame (degrees, m): footprints.geojson in "
                        "longitude/latitude (default: a sensors.json beside the log, else local metres)")
    p.add_argument("--color-correct", action="store_true",
                   help="colour-correct each frame first (mvp-gnc color-correct's method)")
    p.add_argument("--homography", action="store_true", help="verify pairs with homographies (default: similarities)")
    p.add_argument("--scale", type=float, default=None, help="output px per mosaic px (default 1)")
    p.add_argument("--bands", type=int, default=None, help="multi-band blending bands (0: feather; default 5)")
    p.add_argument("--min-inliers", dest="min_inliers", type=int, default=None,
                   help="inliers for a pair to count (default 20)")
    p.set_defaults(func=_mosaic)
