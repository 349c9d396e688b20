"""Real acoustic-positioning data: fuse raw position fixes with the constant-velocity Kalman filter
(``mvp_gnc.ConstantVelocityFilter``) and compare the result with the vendor's own filtered track.

Made for the Water Linked Underwater GPS log of a BlueROV2 (DTU Aqua, ``dtu_bluerov2_ugps``:
``waterlinked_raw_and_filtered.csv``, one ``raw`` and one ``filtered`` row per acoustic fix, the
position ``x_m, y_m`` in the topside's local horizontal frame, ``z_m`` the locator's depth, ``std_m``
the system's own 1σ estimate), but any table with those columns works.

Figures (``compare``):
  * lag of the vendor's track behind ours (and behind the raw fixes): the shift τ that maximises the
    cross-correlation of the de-meaned horizontal positions, vendor(t) ≈ track(t − τ) (a 0.05 s
    search, then 0.005 s around the peak, then a parabola); τ > 0 means the vendor's track is late;
  * RMS horizontal difference to the vendor's track, as logged and after removing the lag;
  * innovation statistics: mean NIS against its χ²₃ expectation 3 with the 95 % interval of a mean
    of n independent χ²₃ values, the median against χ²₃'s, the fraction outside the filter's gate,
    the number rejected;
over the whole log and over its calm stretch (the longest run without a gate rejection), because a
stretch of multipath jumps dominates whole-log correlations and RMS figures.

Why here (and not in bench/): this is a post-dive analysis tool a user runs on their own logs
(``mvp-gnc nav-fixes LOG``); bench/ is for timing figures.

Units: s, m, m/s; the log's horizontal frame is kept as it is (x, y), z down.
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import _core

DEFAULT_ACCELERATION_NOISE_M2_S3 = 0.2
DEFAULT_DEPTH_STD_M = 0.2
CHI2_3_MEDIAN = 2.365973884375338


@dataclass
class FixTable:
    """Raw and vendor-filtered fixes from one log, times in s from the first fix."""

    raw: Any       # pandas.DataFrame: t_s, x_m, y_m, z_m, std_m, repeat (bool)
    vendor: Any    # pandas.DataFrame: t_s, x_m, y_m, z_m, std_m
    t0_s: float = 0.0
    source: str = ""


def load_waterlinked(path: str | Path) -> FixTable:
    """Read a Water Linked raw-and-filtered CSV (columns stream, header_stamp_s, x_m, y_m, z_m,
    std_m). Times are the fixes' own header stamps, in s from the first. ``repeat`` marks a raw fix
    identical to the one before (the system republishes its last fix when no new one came)."""
    import pandas as pd

    df = pd.read_csv(path)
    need = {"stream", "header_stamp_s", "x_m", "y_m", "z_m", "std_m"}
    missing = sorted(need - set(df.columns))
    if missing:
        raise ValueError(f"{path}: columns = {missing} missing: expected {sorted(need)}")
    t0 = float(df["header_stamp_s"].min())

    def part(name: str):
        p = df[df["stream"] == name].sort_values("header_stamp_s").reset_index(drop=True)
        out = pd.DataFrame({"t_s": p["header_stamp_s"].to_numpy() - t0,
                            "x_m": p["x_m"], "y_m": p["y_m"], "z_m": p["z_m"], "std_m": p["std_m"]})
        return out

    raw, vendor = part("raw"), part("filtered")
    if raw.empty or vendor.empty:
        raise ValueError(f"{path}: stream = {sorted(df['stream'].unique())}: expected raw and filtered rows")
    xyz = raw[["x_m", "y_m", "z_m"]].to_numpy()
    raw["repeat"] = np.r_[False, np.all(xyz[1:] == xyz[:-1], axis=1)]
    return FixTable(raw=raw, vendor=vendor, t0_s=t0, source=str(path))


def fuse_fixes(table: FixTable, acceleration_noise_m2_s3: float = DEFAULT_ACCELERATION_NOISE_M2_S3,
               depth_std_m: float = DEFAULT_DEPTH_STD_M, gate_probability: float = 0.999,
               gating: bool = True, skip_repeats: bool = True):
    """Run the constant-velocity filter over the raw fixes (each with covariance
    diag(std_m², std_m², depth_std_m²)). Returns a DataFrame, one row per fused-or-rejected fix:
    t_s, x_m, y_m, z_m (estimate after the fix), vx_m_s, vy_m_s, vz_m_s, nis, fused, reason."""
    import pandas as pd

    raw = table.raw[~table.raw["repeat"]] if skip_repeats else table.raw
    n = len(raw)
    cov = np.zeros((n, 3, 3))
    s = raw["std_m"].to_numpy()
    cov[:, 0, 0] = cov[:, 1, 1] = s * s
    cov[:, 2, 2] = depth_std_m ** 2
    f = _core.navigation.ConstantVelocityFilter(acceleration_noise_m2_s3=acceleration_noise_m2_s3,
                                     gating=gating, gate_probability=gate_probability)
    r = f.run(raw["t_s"].to_numpy(), raw[["x_m", "y_m", "z_m"]].to_numpy(), cov)
    p, v = r["position_m"], r["velocity_m_s"]
    return pd.DataFrame({"t_s": raw["t_s"].to_numpy(), "x_m": p[:, 0], "y_m": p[:, 1],
                         "z_m": p[:, 2], "vx_m_s": v[:, 0], "vy_m_s": v[:, 1], "vz_m_s": v[:, 2],
                         "nis": r["nis"], "fused": r["fused"], "reason": r["reason"]})


def _interp_xy(t_src: np.ndarray, xy: np.ndarray, t: np.ndarray) -> np.ndarray:
    return np.column_stack([np.interp(t, t_src, xy[:, 0]), np.interp(t, t_src, xy[:, 1])])


def estimate_lag(t_ref: np.ndarray, xy_ref: np.ndarray, t_trk: np.ndarray, xy_trk: np.ndarray,
                 max_lag_s: float = 5.0, step_s: float = 0.05) -> float:
    """τ maximising the cross-correlation of ref(t) with trk(t − τ) (both de-meaned, x and y
    pooled, on a grid of step_s) over |τ| ≤ max_lag_s: a search at step_s, then at step_s / 10
    around the peak, refined by a parabola through the best three. τ > 0: ref is late."""
    lo, hi = max(t_ref[0], t_trk[0]) + max_lag_s, min(t_ref[-1], t_trk[-1]) - max_lag_s
    if hi <= lo:
        raise ValueError(f"overlap = {hi - lo:.3g} s: expected tracks longer than 2 max_lag_s")
    t = np.arange(lo, hi, step_s)
    a = _interp_xy(t_ref, xy_ref, t)
    a -= a.mean(axis=0)
    na = math.sqrt(np.sum(a * a))

    def corr(tau: float) -> float:
        b = _interp_xy(t_trk, xy_trk, t - tau)
        b -= b.mean(axis=0)
        return float(np.sum(a * b) / (na * math.sqrt(np.sum(b * b))))

    coarse = np.arange(-max_lag_s, max_lag_s + step_s / 2, step_s)
    best = coarse[int(np.argmax([corr(x) for x in coarse]))]
    fine_step = step_s / 10
    fine = best + fine_step * np.arange(-10, 11)
    c = np.array([corr(x) for x in fine])
    k = int(np.argmax(c))
    if 0 < k < len(fine) - 1:
        den = c[k - 1] - 2 * c[k] + c[k + 1]
        if den < 0:
            return float(fine[k] + 0.5 * fine_step * (c[k - 1] - c[k + 1]) / den)
    return float(fine[k])


def _rms_xy(t_ref, xy_ref, t_trk, xy_trk, shift_s: float = 0.0) -> float:
    """RMS horizontal distance between ref(t) and trk(t − shift) at ref's times inside trk's span."""
    t = t_ref[(t_ref - shift_s >= t_trk[0]) & (t_ref - shift_s <= t_trk[-1])]
    a = _interp_xy(t_ref, xy_ref, t)
    b = _interp_xy(t_trk, xy_trk, t - shift_s)
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


@dataclass
class Comparison:
    figures: dict = field(default_factory=dict)
    track: Any = None  # DataFrame from fuse_fixes


def calm_segment(track, min_length_s: float = 30.0) -> tuple[float, float]:
    """The longest stretch of the track between two gate rejections (or the log's ends), s."""
    t = track["t_s"].to_numpy()
    bounds = np.r_[t[0], t[~track["fused"].to_numpy()], t[-1]]
    k = int(np.argmax(np.diff(bounds)))
    lo, hi = float(bounds[k]), float(bounds[k + 1])
    if hi - lo < min_length_s:
        raise ValueError(f"calm segment = {hi - lo:.3g} s: expected at least {min_length_s} s "
                         "without a gate rejection")
    return lo, hi


def _chi2_mean_interval(n: int, dof: int = 3) -> tuple[float, float]:
    """95 % interval of the mean of n independent χ²_dof values (χ²_{dof·n} / n, Wilson–Hilferty)."""
    k = dof * n
    z = 1.959963985
    q = [k * (1 - 2 / (9 * k) + s * z * math.sqrt(2 / (9 * k))) ** 3 / n for s in (-1, 1)]
    return q[0], q[1]


def compare(table: FixTable, **fuse_kwargs) -> Comparison:
    """Fuse the raw fixes and compare with the vendor's track; figures as in the module doc, over
    the whole log and over its calm segment (the longest stretch without a gate rejection, where
    neither track is dominated by outliers)."""
    track = fuse_fixes(table, **fuse_kwargs)
    raw = table.raw[~table.raw["repeat"]]
    ven = table.vendor
    tv, xyv = ven["t_s"].to_numpy(), ven[["x_m", "y_m"]].to_numpy()
    tr, xyr = raw["t_s"].to_numpy(), raw[["x_m", "y_m"]].to_numpy()
    tt, xyt = track["t_s"].to_numpy(), track[["x_m", "y_m"]].to_numpy()
    fused = track["fused"].to_numpy()
    nis_all = track["nis"].to_numpy()
    gate = _core.core.chi_square_quantile(3, fuse_kwargs.get("gate_probability", 0.999))
    d = _interp_xy(tt, xyt, tv) - xyv
    lo, hi = calm_segment(track)
    mv, mr, mt = ((tv >= lo) & (tv <= hi)), ((tr >= lo) & (tr <= hi)), ((tt > lo) & (tt < hi))
    lag_calm = estimate_lag(tv[mv], xyv[mv], tt[mt], xyt[mt], max_lag_s=3.0)
    nis_calm = nis_all[mt & fused]
    nis_calm = nis_calm[nis_calm > 0]  # not the initialising fix
    low, high = _chi2_mean_interval(len(nis_calm))
    med = float(np.median(nis_calm))
    figures = {
        "fixes_raw": int(len(table.raw)),
        "fixes_new": int(len(raw)),
        "fixes_fused": int(fused.sum()),
        "fixes_rejected": int((~fused).sum()),
        "duration_s": float(tv[-1] - tv[0]),
        "acceleration_noise_m2_s3": float(fuse_kwargs.get("acceleration_noise_m2_s3",
                                                          DEFAULT_ACCELERATION_NOISE_M2_S3)),
        "gate_nis": float(gate),
        "rms_track_vs_vendor_m": float(np.sqrt(np.mean(np.sum(d * d, axis=1)))),
        "median_track_vs_vendor_m": float(np.median(np.hypot(d[:, 0], d[:, 1]))),
        "rms_raw_vs_vendor_m": _rms_xy(tv, xyv, tr, xyr),
        "lag_vendor_behind_track_s": estimate_lag(tv, xyv, tt, xyt),
        "lag_vendor_behind_raw_s": estimate_lag(tv, xyv, tr, xyr),
        "calm_start_s": lo,
        "calm_end_s": hi,
        "calm_lag_vendor_behind_track_s": lag_calm,
        "calm_lag_vendor_behind_raw_s": estimate_lag(tv[mv], xyv[mv], tr[mr], xyr[mr], max_lag_s=3.0),
        "calm_rms_track_vs_vendor_m": _rms_xy(tv[mv], xyv[mv], tt[mt], xyt[mt]),
        "calm_rms_track_vs_vendor_lag_removed_m": _rms_xy(tv[mv], xyv[mv], tt[mt], xyt[mt], lag_calm),
        "calm_rms_raw_vs_vendor_m": _rms_xy(tv[mv], xyv[mv], tr[mr], xyr[mr]),
        "calm_nis_mean": float(np.mean(nis_calm)),
        "nis_expected": 3.0,
        "calm_nis_mean_95_low": low,
        "calm_nis_mean_95_high": high,
        "calm_nis_median": med,
        "nis_median_expected": CHI2_3_MEDIAN,
        # The factor by which std_m would have to be multiplied for the calm fixes' median NIS to be
        # χ²₃'s median (< 1: the system's own std_m overstates the noise of its good fixes).
        "calm_std_scale": math.sqrt(med / CHI2_3_MEDIAN),
        "nis_mean_all": float(np.mean(nis_all[1:])),
        "fraction_nis_above_gate": float(np.mean(nis_all[1:] > gate)),
        "raw_std_m_median": float(np.median(raw["std_m"])),
    }
    return Comparison(figures=figures, track=track)


def plot_tracks(table: FixTable, comparison: Comparison, path: str | Path) -> Path:
    """Saves :func:`tracks_figure` to ``path`` (PNG) and returns the path."""
    out = Path(path)
    tracks_figure(table, comparison).savefig(out, dpi=110)
    return out


def tracks_figure(table: FixTable, comparison: Comparison):
    """Plan view of raw fixes, the vendor's track and ours; x and y against time; NIS against time.

    Parameters
    ----------
    table : FixTable
        The log (:func:`load_waterlinked`).
    comparison : Comparison
        Its :func:`compare`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    track, raw, ven = comparison.track, table.raw[~table.raw["repeat"]], table.vendor
    fig = Figure(figsize=(12, 8), layout="constrained")
    ax = fig.add_subplot(2, 2, (1, 3))
    ax.plot(raw["y_m"], raw["x_m"], ".", ms=3, color="0.6", label="raw fixes")
    ax.plot(ven["y_m"], ven["x_m"], "-", lw=1.2, label="vendor filtered")
    ax.plot(track["y_m"], track["x_m"], "-", lw=1.2, label="constant-velocity KF (ours)")
    ax.set_xlabel("y [m]")
    ax.set_ylabel("x [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best")
    ax.set_title("plan view")
    ax2 = fig.add_subplot(2, 2, 2)
    for col, name in (("x_m", "x"), ("y_m", "y")):
        ax2.plot(raw["t_s"], raw[col], ".", ms=2, color="0.6")
        ax2.plot(ven["t_s"], ven[col], "-", lw=1, label=f"vendor {name}")
        ax2.plot(track["t_s"], track[col], "-", lw=1, label=f"ours {name}")
    ax2.set_xlabel("time [s]")
    ax2.set_ylabel("position [m]")
    ax2.legend(loc="best", fontsize=7)
    f = comparison.figures
    ax2.set_title(f"calm {f['calm_start_s']:.0f}–{f['calm_end_s']:.0f} s: vendor lag "
                  f"{f['calm_lag_vendor_behind_track_s']:+.2f} s, RMS diff "
                  f"{f['calm_rms_track_vs_vendor_m']:.3f} m (all: {f['rms_track_vs_vendor_m']:.2f} m)")
    ax3 = fig.add_subplot(2, 2, 4)
    ax3.semilogy(track["t_s"], np.maximum(track["nis"], 1e-3), ".", ms=3)
    ax3.axhline(3.0, color="k", lw=1, label="E[NIS] = 3")
    ax3.axhline(f["gate_nis"], color="r", lw=1, label="gate")
    ax3.set_xlabel("time [s]")
    ax3.set_ylabel("NIS [-]")
    ax3.set_title(f"mean NIS {f['nis_mean_all']:.2f} "
                  f"(calm: {f['calm_nis_mean']:.2f}, 95 % if consistent: "
                  f"{f['calm_nis_mean_95_low']:.2f}–{f['calm_nis_mean_95_high']:.2f})")
    ax3.legend(loc="best", fontsize=7)
    fig.suptitle(f"acoustic fixes of {Path(table.source).name or 'the log'}: raw, vendor-filtered "
                 "and our constant-velocity Kalman filter")
    return fig


def format_figures(figures: dict) -> str:
    """Every figure, one per line (the details under :func:`format_summary`)."""
    return "\n".join(f"{k:>40}: {v:.4g}" if isinstance(v, float) else f"{k:>40}: {v}"
                     for k, v in figures.items())


def nis_verdict(figures: dict) -> tuple[bool, str]:
    """(consistent, hint): whether the calm stretch's mean NIS lies in its 95 % interval, and what
    to change when not."""
    f = figures
    ok = f["calm_nis_mean_95_low"] <= f["calm_nis_mean"] <= f["calm_nis_mean_95_high"]
    if ok:
        return True, ""
    scale = f["calm_std_scale"]
    if f["calm_nis_mean"] > f["calm_nis_mean_95_high"]:
        return False, (f"the innovations are larger than the fixes' std_m and the motion model "
                       f"allow: raise --acceleration-noise (now {f['acceleration_noise_m2_s3']:g} "
                       f"m^2/s^3), or the fixes' noise is about {scale:.2f} x their std_m")
    return False, (f"the innovations are smaller than predicted: the fixes' std_m overstates their "
                   f"noise (about {scale:.2f} x would fit the calm fixes' median NIS), or "
                   f"--acceleration-noise (now {f['acceleration_noise_m2_s3']:g} m^2/s^3) is too high")


def format_summary(figures: dict) -> str:
    """The human summary ``mvp-gnc nav-fixes`` prints first: counts, the vendor's lag and the RMS
    differences, the calm stretch, and a verdict on the filter's consistency (NIS)."""
    from ..describe import figure, verdict

    f = figures
    ok, hint = nis_verdict(f)
    lines = [
        f"acoustic fixes over {figure(f['duration_s'], 's')}: {f['fixes_raw']} raw rows, "
        f"{f['fixes_new']} new fixes, {f['fixes_fused']} fused, {f['fixes_rejected']} rejected by "
        f"the gate (NIS > {figure(f['gate_nis'])})",
        f"  vendor track vs ours: lags by {figure(f['lag_vendor_behind_track_s'], 's')} "
        f"(behind the raw fixes {figure(f['lag_vendor_behind_raw_s'], 's')}), RMS difference "
        f"{figure(f['rms_track_vs_vendor_m'], 'm')}",
        f"  calm stretch = the longest run of fixes without a gate rejection: "
        f"{figure(f['calm_start_s'], 's')} .. {figure(f['calm_end_s'], 's')}; there the vendor "
        f"lags by {figure(f['calm_lag_vendor_behind_track_s'], 's')}, RMS difference "
        f"{figure(f['calm_rms_track_vs_vendor_m'], 'm')} "
        f"({figure(f['calm_rms_track_vs_vendor_lag_removed_m'], 'm')} with the lag removed)",
        f"  calm mean NIS {figure(f['calm_nis_mean'])} (expected {figure(f['nis_expected'])}, "
        f"95 % interval {figure(f['calm_nis_mean_95_low'])} .. {figure(f['calm_nis_mean_95_high'])})",
        "  " + verdict(ok, "consistent: the filter's covariance matches its innovations",
                       "NIS OUTSIDE its 95 % interval", hint),
    ]
    return "\n".join(lines)


def _run(args: argparse.Namespace) -> int:
    table = load_waterlinked(args.log)
    cmp = compare(table, acceleration_noise_m2_s3=args.acceleration_noise,
                  depth_std_m=args.depth_std, gate_probability=args.gate_probability)
    if args.json:
        print(json.dumps(cmp.figures, indent=2))
        if args.plot:
            plot_tracks(table, cmp, args.plot)
        return 0
    print(format_summary(cmp.figures))
    if args.plot:
        print(f"  wrote {plot_tracks(table, cmp, args.plot)}")
    print("details (s, m, m^2/s^3; NIS dimensionless):")
    print(format_figures(cmp.figures))
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """The ``mvp-gnc nav-fixes`` subcommand."""
    p = sub.add_parser("nav-fixes", help="fuse acoustic position fixes, compare with the vendor's track",
                       description="Run the constant-velocity Kalman filter over the raw fixes of a "
                       "Water Linked raw-and-filtered CSV and print a summary with a verdict, then "
                       "the details: the vendor track's lag behind "
                       "ours and behind the raw fixes (cross-correlation), RMS horizontal "
                       "differences, over the whole log and its calm stretch (the longest run of "
                       "fixes without a gate rejection), and the innovation statistics (mean NIS against its chi-square "
                       "expectation and 95 % interval, gate rejections).")
    p.add_argument("log", help="waterlinked_raw_and_filtered.csv")
    p.add_argument("--acceleration-noise", type=float, default=DEFAULT_ACCELERATION_NOISE_M2_S3,
                   help="white-acceleration spectral density q, m^2/s^3 "
                   f"(default {DEFAULT_ACCELERATION_NOISE_M2_S3})")
    p.add_argument("--depth-std", type=float, default=DEFAULT_DEPTH_STD_M,
                   help=f"1-sigma of the depth of a fix, m (default {DEFAULT_DEPTH_STD_M})")
    p.add_argument("--gate-probability", type=float, default=0.999,
                   help="chi-square gate probability (default 0.999)")
    p.add_argument("--plot", default="", help="write the tracks and NIS plot to this PNG")
    p.add_argument("--json", action="store_true", help="print the figures as JSON")
    p.set_defaults(func=_run)
