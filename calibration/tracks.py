"""2-D track-to-track alignment for logs where only tracks exist: the rotation, scale, translation
and time offset that carry a track (dead-reckoned, or a vendor's filtered track) onto a reference
track (USBL or GNSS fixes), robust to acoustic outliers, with the 1-sigma of each
(mvp/calibration/track_alignment.hpp; ``mvp-gnc align-tracks``).

>>> from mvp_gnc import calibration as cal
>>> res = cal.align_track_file("run.csv", track=("dr_n", "dr_e"), reference=("lat", "lon"),
...                            reference_frame="latlon", time="t")        # doctest: +SKIP
>>> print(res.summary_text())                                             # doctest: +SKIP

Model (north, east in m): reference(t) = scale * R(rotation) * track(t + time_offset) + translation,
rotation positive clockwise seen from above (about NED +z: north turns toward east), time_offset the
track's stamp minus the reference's clock (> 0: the track is stamped late, or lags).
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Any, Optional, Sequence, Union

import numpy as np

from .._core import calibration as _cal

PathLike = Union[str, Path]
REFERENCE_FRAMES = ("local", "latlon")


class TrackInputError(ValueError):
    """A track file or a column choice that cannot be aligned; the message names the column or file."""


@dataclasses.dataclass
class TrackAlignmentResult:
    """The alignment (``alignment``: a TrackAlignment) and what it was computed from: the track and
    reference samples used (north, east in m; times in s or None), the columns and the frame."""

    alignment: Any
    track_ne_m: np.ndarray
    reference_ne_m: np.ndarray
    track_time_s: Optional[np.ndarray]
    reference_time_s: Optional[np.ndarray]
    columns: dict
    reference_frame: str
    datum: Optional[tuple]
    source: str

    def to_json(self) -> dict:
        """rotation_deg, scale, translation_m (north, east), time_offset_s (timed tracks), each with
        its ``_std``; then the fit's figures."""
        a = self.alignment
        out = {"rotation_deg": math.degrees(a.rotation_rad), "rotation_deg_std": math.degrees(a.rotation_std_rad),
               "scale": a.scale, "scale_std": a.scale_std,
               "translation_m": [float(x) for x in a.translation_m],
               "translation_m_std": [float(x) for x in a.translation_std_m]}
        if a.time_offset_estimated:
            out.update(time_offset_s=a.time_offset_s, time_offset_s_std=a.time_offset_std_s)
        out.update(pairs=a.pairs, outliers=a.outliers, noise_m=a.noise_m, rms_before_m=a.rms_before_m,
                   rms_after_m=a.rms_after_m, median_after_m=a.median_after_m, chi2_scale=a.chi2_scale,
                   correlation={"names": ["rotation", "scale", "north", "east", "time_offset"],
                                "matrix": np.asarray(a.correlation).round(4).tolist()},
                   convention="reference = scale * R(rotation) * track(t + time_offset) + translation; rotation "
                   "clockwise seen from above (NED +z); time_offset = track stamp - reference clock",
                   reference_frame=self.reference_frame, columns=self.columns, source=self.source,
                   iterations=a.iterations, termination=a.termination)
        if self.datum is not None:
            out["datum"] = {"lat_deg": self.datum[0], "lon_deg": self.datum[1]}
        return out

    def summary_text(self) -> str:
        """A short human summary (rounded, with units and 1-sigma), then the fit's figures."""
        a = self.alignment
        c = self.columns
        lines = [f"align-tracks {self.source}: track {','.join(c['track'])} ({len(self.track_ne_m)} samples) onto "
                 f"reference {','.join(c['reference'])} ({len(self.reference_ne_m)} fixes, {self.reference_frame})"]
        lines.append(f"  rotation {math.degrees(a.rotation_rad):+.3f} deg +- {math.degrees(a.rotation_std_rad):.3f} "
                     "(clockwise seen from above)")
        lines.append(f"  scale {a.scale:.5f} +- {a.scale_std:.5f} ({100 * (a.scale - 1):+.3f} %)")
        lines.append(f"  translation north {a.translation_m[0]:+.3f} +- {a.translation_std_m[0]:.3f} m, east "
                     f"{a.translation_m[1]:+.3f} +- {a.translation_std_m[1]:.3f} m")
        if a.time_offset_estimated:
            late = "the track stamped late or lagging" if a.time_offset_s > 0 else "the track stamped early or leading"
            lines.append(f"  time offset {a.time_offset_s:+.3f} +- {a.time_offset_std_s:.3f} s ({late})")
        lines.append(f"  {a.pairs} fixes used, {a.outliers} outliers (beyond 4 sigma), fix noise {a.noise_m:.3f} m; "
                     f"residual RMS {a.rms_before_m:.3f} m as logged -> {a.rms_after_m:.3f} m aligned (inliers)")
        strong = [(n1, n2, a.correlation[i, j]) for i, n1 in enumerate(("rotation", "scale", "north", "east", "time offset"))
                  for j, n2 in enumerate(("rotation", "scale", "north", "east", "time offset"))
                  if i < j and abs(a.correlation[i, j]) > 0.9]
        for n1, n2, r in strong:
            lines.append(f"  note: {n1} and {n2} correlate ({r:+.2f}): the track's shape barely separates them")
        return "\n".join(lines)


def _columns(text: Union[str, Sequence[str]], flag: str) -> tuple:
    cols = [c.strip() for c in (text.split(",") if isinstance(text, str) else text)]
    if len(cols) != 2 or not all(cols):
        raise TrackInputError(f"{flag} = {text!r}: expected two column names, NORTH,EAST (or LAT,LON)")
    return tuple(cols)


def _row_filter(frame: Any, spec: Optional[str], flag: str) -> np.ndarray:
    """Rows where COL == VALUE (``spec`` "COL=VALUE"), or all rows."""
    if not spec:
        return np.ones(len(frame), dtype=bool)
    if "=" not in spec:
        raise TrackInputError(f"{flag} = {spec!r}: expected COL=VALUE (e.g. stream=raw)")
    col, value = (x.strip() for x in spec.split("=", 1))
    if col not in frame.columns:
        raise TrackInputError(f"{flag} = {spec!r}: no column {col!r} (columns: {', '.join(map(str, frame.columns))})")
    return (frame[col].astype(str) == value).to_numpy()


def _numeric(frame: Any, col: str, flag: str) -> np.ndarray:
    import pandas as pd

    if col not in frame.columns:
        raise TrackInputError(f"{flag}: no column {col!r} (columns: {', '.join(map(str, frame.columns))})")
    return pd.to_numeric(frame[col], errors="coerce").to_numpy(dtype=float)


def align_track_file(path: PathLike, track: Union[str, Sequence[str]], reference: Union[str, Sequence[str]], *,
                     reference_frame: str = "local", time: Optional[str] = None, track_rows: Optional[str] = None,
                     reference_rows: Optional[str] = None, datum: Optional[Sequence[float]] = None,
                     max_time_offset_s: float = 10.0, noise_m: float = 0.0, loss: str = "cauchy") -> TrackAlignmentResult:
    """Aligns two tracks read from one CSV (see the module docstring).

    Parameters
    ----------
    path : str or Path
        The CSV.
    track, reference : "COL,COL" or (col, col)
        The track's north, east columns (m); the reference's north, east (m) or lat, lon (degrees,
        ``reference_frame="latlon"``, converted to local north, east about ``datum``, default the
        first fix).
    time : str, optional
        Time column, s (both tracks); without it row k of the track pairs with row k of the
        reference and no time offset is estimated.
    track_rows, reference_rows : "COL=VALUE", optional
        Rows of each track where the file holds several streams in one column set (e.g.
        ``stream=filtered`` and ``stream=raw``). Rows with an empty or non-numeric cell in a
        track's columns are not that track's.
    max_time_offset_s : float
        |time offset| searched, s.
    noise_m : float
        1-sigma of a fix per axis, m (0: estimated from the residuals).
    loss : {'cauchy', 'huber', 'soft_l1', 'none'}
        The robust loss on each fix.

    Raises
    ------
    TrackInputError (a ValueError) naming the file or column; ValueError from the fit naming the field.
    """
    import pandas as pd

    path = Path(path)
    if not path.is_file():
        raise TrackInputError(f"file = {path}: expected an existing CSV file")
    if reference_frame not in REFERENCE_FRAMES:
        raise TrackInputError(f"reference_frame = {reference_frame!r}: expected one of {', '.join(REFERENCE_FRAMES)}")
    tcols, rcols = _columns(track, "--track"), _columns(reference, "--reference")
    try:
        frame = pd.read_csv(path, low_memory=False)
    except (pd.errors.ParserError, UnicodeDecodeError, pd.errors.EmptyDataError) as err:
        raise TrackInputError(f"file = {path}: not a readable CSV ({err})") from None
    t_all = _numeric(frame, time, "--time") if time else None

    def take(cols: tuple, rows: Optional[str], flag: str) -> tuple:
        a, b = _numeric(frame, cols[0], flag), _numeric(frame, cols[1], flag)
        keep = _row_filter(frame, rows, flag + "-rows") & np.isfinite(a) & np.isfinite(b)
        if t_all is not None:
            keep &= np.isfinite(t_all)
        return keep, np.column_stack([a, b])

    tkeep, tvals = take(tcols, track_rows, "--track")
    rkeep, rvals = take(rcols, reference_rows, "--reference")
    if t_all is None:  # rows pair by index: the rows that hold both
        tkeep = rkeep = tkeep & rkeep
    for name, keep in (("track", tkeep), ("reference", rkeep)):
        if keep.sum() < 3:
            raise TrackInputError(f"{name} = {int(keep.sum())} rows with numbers in its columns: expected at least 3")
    used_datum = None
    ref_ne = rvals[rkeep]
    if reference_frame == "latlon":
        from .._core.navigation import LocalNed

        if np.any(np.abs(ref_ne[:, 0]) > 90) or np.any(np.abs(ref_ne[:, 1]) > 180):
            raise TrackInputError(f"--reference {','.join(rcols)}: expected latitude and longitude in degrees "
                                  "(|lat| <= 90, |lon| <= 180); for metres use --reference-frame local")
        lat0, lon0 = (float(datum[0]), float(datum[1])) if datum is not None else (float(ref_ne[0, 0]), float(ref_ne[0, 1]))
        ned = LocalNed(lat0, lon0, 0.0).to_ned_array(np.column_stack([ref_ne, np.zeros(len(ref_ne))]))
        ref_ne = np.asarray(ned)[:, :2]
        used_datum = (lat0, lon0)

    def times(keep: np.ndarray, flag: str) -> Optional[np.ndarray]:
        if t_all is None:
            return None
        t = t_all[keep]
        order = np.argsort(t, kind="stable")
        if np.any(np.diff(t[order]) <= 0):
            k = int(np.argmax(np.diff(t[order]) <= 0))
            raise TrackInputError(f"{flag} rows: time {t[order][k + 1]!r} s repeats (column {time!r}): expected one "
                                  "sample per time in each track (select the rows with --track-rows/--reference-rows)")
        return order

    torder, rorder = times(tkeep, "--track"), times(rkeep, "--reference")
    track_ne, track_t = tvals[tkeep], None
    ref_t = None
    if t_all is not None:
        track_ne, track_t = track_ne[torder], t_all[tkeep][torder]
        ref_ne, ref_t = ref_ne[rorder], t_all[rkeep][rorder]
    o = _cal.TrackAlignmentOptions()
    o.max_time_offset_s = float(max_time_offset_s)
    o.noise_m = float(noise_m)
    if loss not in _cal.RobustLoss.__members__:
        raise TrackInputError(f"loss = {loss!r}: expected one of {', '.join(_cal.RobustLoss.__members__)}")
    o.loss = _cal.RobustLoss.__members__[loss]
    a = _cal.align_tracks(track_ne, ref_ne, track_t, ref_t, o)
    return TrackAlignmentResult(a, track_ne, ref_ne, track_t, ref_t,
                                {"track": list(tcols), "reference": list(rcols), "time": time,
                                 "track_rows": track_rows, "reference_rows": reference_rows},
                                reference_frame, used_datum, str(path))


def plot_alignment(result: TrackAlignmentResult, out_dir: PathLike) -> list:
    """``tracks.png`` in ``out_dir``: the reference fixes (outliers marked), the track as logged and
    aligned (map, north up), and each fix's residual after the alignment against time or row."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    a = result.alignment
    aligned = np.asarray(_cal.apply_alignment(a, result.track_ne_m))
    res = np.asarray(a.residual_m)
    bad = np.asarray(a.outlier).astype(bool)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 5.5), gridspec_kw={"width_ratios": [1.1, 1]})
    ref = result.reference_ne_m
    ax.plot(ref[~bad, 1], ref[~bad, 0], ".", ms=3, color="0.45", label="reference fixes")
    if bad.any():
        ax.plot(ref[bad, 1], ref[bad, 0], "x", ms=5, color="tab:red", label=f"outliers ({int(bad.sum())})")
    ax.plot(result.track_ne_m[:, 1], result.track_ne_m[:, 0], "-", lw=1, color="tab:orange", alpha=0.7, label="track as logged")
    ax.plot(aligned[:, 1], aligned[:, 0], "-", lw=1.2, color="tab:blue", label="track aligned")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=9, loc="best")
    head = (f"rotation {math.degrees(a.rotation_rad):+.2f}°, scale {a.scale:.4f}, translation "
            f"({a.translation_m[0]:+.2f}, {a.translation_m[1]:+.2f}) m")
    if a.time_offset_estimated:
        head += f", time offset {a.time_offset_s:+.2f} s"
    ax.set_title(head, fontsize=10)
    x = result.reference_time_s if result.reference_time_s is not None else np.arange(len(res))
    x = x - x[0] if result.reference_time_s is not None else x
    used = np.isfinite(res)
    bx.plot(x[used & ~bad], res[used & ~bad], ".", ms=3, color="0.3", label="inliers")
    if bad.any():
        bx.plot(x[bad], res[bad], "x", ms=5, color="tab:red", label="outliers")
    bx.axhline(4 * a.noise_m, color="tab:red", lw=0.8, ls="--", label=f"4 sigma ({4 * a.noise_m:.2f} m)")
    bx.set_xlabel("time from the first fix (s)" if result.reference_time_s is not None else "row")
    bx.set_ylabel("|residual| after alignment (m)")
    bx.set_yscale("log")
    bx.grid(alpha=0.3, which="both")
    bx.legend(fontsize=9)
    bx.set_title(f"RMS {a.rms_before_m:.2f} m as logged -> {a.rms_after_m:.2f} m aligned (inliers)", fontsize=10)
    fig.suptitle(f"align-tracks: {Path(result.source).name}", fontsize=11)
    fig.tight_layout()
    path = out / "tracks.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return [path]


def _align(args: Any) -> int:
    import sys

    datum = None
    if args.datum:
        try:
            datum = [float(x) for x in args.datum.split(",")]
            assert len(datum) == 2
        except (ValueError, AssertionError):
            print(f"error: --datum = {args.datum!r}: expected LAT,LON in degrees", file=sys.stderr)
            return 2
    try:
        res = align_track_file(args.file, args.track, args.reference, reference_frame=args.reference_frame,
                               time=args.time, track_rows=args.track_rows, reference_rows=args.reference_rows,
                               datum=datum, max_time_offset_s=args.max_time_offset, noise_m=args.noise,
                               loss=args.loss)
    except ValueError as err:  # TrackInputError (the file, a column) or the fit's InputError (a field)
        print(f"error: {err}", file=sys.stderr)
        return 2
    summary = res.to_json()
    if args.json:
        print(json.dumps(summary, indent=2, default=float))
    else:
        print(res.summary_text())
    if args.report:
        out = Path(args.report)
        out.mkdir(parents=True, exist_ok=True)
        (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float) + "\n")
        files = [out / "summary.json"] + plot_alignment(res, out)
        if not args.json:
            print("  files: " + ", ".join(map(str, files)))
    return 0


def register(subparsers: Any) -> None:
    """Adds ``align-tracks``."""
    p = subparsers.add_parser(
        "align-tracks", help="rotation, scale, translation and time offset between two tracks (e.g. DR vs USBL)",
        description="2-D track-to-track alignment (Ceres, robust loss): the rotation (clockwise seen from above), "
        "scale, translation (north, east) and time offset that carry a track (dead-reckoned, or a vendor's "
        "filtered track) onto a reference track (USBL/GNSS fixes), with the 1-sigma of each, from one CSV. "
        "reference = scale * R(rotation) * track(t + time_offset) + translation; time_offset is the track's "
        "stamp minus the reference's clock. docs/sensor_calibration.md.")
    p.add_argument("file", help="CSV with both tracks' columns")
    p.add_argument("--track", required=True, metavar="NORTH_COL,EAST_COL", help="the track's columns, m")
    p.add_argument("--reference", required=True, metavar="COL,COL",
                   help="the reference's columns: north, east in m, or lat, lon in degrees (--reference-frame latlon)")
    p.add_argument("--reference-frame", default="local", choices=REFERENCE_FRAMES, help="local metres or lat/lon (local)")
    p.add_argument("--time", metavar="COL", help="time column, s; without it rows pair by index and no time offset")
    p.add_argument("--track-rows", metavar="COL=VALUE", help="rows of the track (one file, several streams)")
    p.add_argument("--reference-rows", metavar="COL=VALUE", help="rows of the reference")
    p.add_argument("--datum", metavar="LAT,LON", help="origin of the local frame for lat/lon (default the first fix)")
    p.add_argument("--max-time-offset", type=float, default=10.0, help="|time offset| searched, s (10)")
    p.add_argument("--noise", type=float, default=0.0, help="1-sigma of a fix per axis, m (0: estimated)")
    p.add_argument("--loss", default="cauchy", choices=["cauchy", "huber", "soft_l1", "none"], help="robust loss (cauchy)")
    p.add_argument("--report", metavar="DIR", help="write summary.json and tracks.png here")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(func=_align)
