"""The acoustic-fix study tool (mvp_gnc.analysis.navigation_data, `mvp-gnc nav-fixes`): on data this test
makes (a known track, known noise, a known vendor lag, injected outliers) the figures must come
out as constructed; on the real Water Linked log they must stay within the bounds stated here."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import mvp_gnc
from mvp_gnc.analysis import navigation_data as nd
from mvp_gnc.cli import main

LOG = Path("logs") / "dtu_bluerov2_ugps" / "waterlinked_raw_and_filtered.csv"


def synthetic_log(path: Path, lag_s: float = 0.5, sigma: float = 0.3, q: float = 0.2,
                  outliers: int = 6, seed: int = 4) -> Path:
    """A 240 s constant-velocity track (white acceleration q) sampled at 4 Hz: raw = truth + N(0, σ²)
    (std_m = σ) with `outliers` 6 m jumps in its first 40 s; vendor = truth delayed by lag_s."""
    rng = np.random.default_rng(seed)
    dt, n = 0.25, 961
    t = np.arange(n) * dt
    p = np.zeros((n, 2))
    v = np.zeros(2)
    for k in range(1, n):
        w = rng.multivariate_normal([0, 0, 0, 0], q * np.kron(
            np.array([[dt**3 / 3, dt**2 / 2], [dt**2 / 2, dt]]), np.eye(2)))
        p[k] = p[k - 1] + dt * v + w[[0, 2]]
        v = v + w[[1, 3]]
    raw = p + sigma * rng.standard_normal((n, 2))
    hit = rng.choice(np.arange(20, 160), size=outliers, replace=False)
    raw[hit] += 6.0
    vendor = np.column_stack([np.interp(t - lag_s, t, p[:, i]) for i in range(2)])
    rows = []
    for k in range(n):
        for stream, xy in (("filtered", vendor[k]), ("raw", raw[k])):
            rows.append({"stream": stream, "header_stamp_s": 1000.0 + t[k], "x_m": xy[0],
                         "y_m": xy[1], "z_m": 1.0 + 0.2 * rng.standard_normal(), "std_m": sigma})
    pd.DataFrame(rows).to_csv(path, index=False)
    return path


def test_figures_on_a_track_with_known_lag_noise_and_outliers(tmp_path: Path) -> None:
    table = nd.load_waterlinked(synthetic_log(tmp_path / "log.csv"))
    f = nd.compare(table, acceleration_noise_m2_s3=0.2, depth_std_m=0.2).figures
    assert f["fixes_raw"] == 961 and f["fixes_new"] == 961
    track = nd.compare(table, acceleration_noise_m2_s3=0.2, depth_std_m=0.2).track
    assert int((track["nis"] > 100).sum()) == 6          # the six 6 m jumps (20σ) ...
    assert not track["fused"][track["nis"] > 100].any()  # ... are all gated
    assert f["fixes_rejected"] <= 12                     # plus a few good fixes at a 0.999 gate
    assert f["calm_lag_vendor_behind_raw_s"] == pytest.approx(0.5, abs=0.05)
    # The filter lags the truth a little, so the vendor is less than 0.5 s behind it, but later.
    assert 0.2 < f["calm_lag_vendor_behind_track_s"] < 0.55
    # The model is the truth's, so the calm fixes' mean NIS sits in its χ² interval (widened by 10 %).
    assert 0.9 * f["calm_nis_mean_95_low"] < f["calm_nis_mean"] < 1.1 * f["calm_nis_mean_95_high"]
    assert f["calm_std_scale"] == pytest.approx(1.0, abs=0.15)
    assert f["calm_rms_track_vs_vendor_lag_removed_m"] < f["calm_rms_raw_vs_vendor_m"]


def test_repeated_fixes_are_skipped_and_bad_files_fail(tmp_path: Path) -> None:
    path = synthetic_log(tmp_path / "log.csv", outliers=0)
    df = pd.read_csv(path)
    raw_rows = df.index[df["stream"] == "raw"]
    df.loc[raw_rows[11], ["x_m", "y_m", "z_m"]] = df.loc[raw_rows[10], ["x_m", "y_m", "z_m"]].to_numpy()
    df.to_csv(path, index=False)
    table = nd.load_waterlinked(path)
    assert int(table.raw["repeat"].sum()) == 1
    assert len(nd.fuse_fixes(table)) == 960
    df.drop(columns=["std_m"]).to_csv(tmp_path / "bad.csv", index=False)
    with pytest.raises(ValueError, match=r"columns = \['std_m'\] missing"):
        nd.load_waterlinked(tmp_path / "bad.csv")


def test_real_waterlinked_log_figures_stay_within_bounds(shared_data: Path) -> None:
    table = nd.load_waterlinked(shared_data / LOG)
    f = nd.compare(table).figures
    # The log: 903 fixes over 225 s, 713 of them new; a multipath stretch (~20–50 s) where raw fixes
    # jump 4–6 m between clusters faster than a BlueROV2 can move.
    assert f["fixes_raw"] == 903 and f["fixes_new"] == 713
    assert 15 <= f["fixes_rejected"] <= 60
    # The vendor's track is the raw fixes, barely delayed: it follows the multipath jumps.
    assert abs(f["calm_lag_vendor_behind_raw_s"]) < 0.1
    assert f["rms_raw_vs_vendor_m"] < 0.35  # 0.30 m, multipath included
    # Ours gates the jumps, so over the whole log it differs from the vendor's by metres RMS, but the
    # two agree to centimetres most of the time and over the calm stretch.
    assert f["median_track_vs_vendor_m"] < 0.1
    assert f["calm_end_s"] - f["calm_start_s"] > 100.0
    assert f["calm_rms_track_vs_vendor_m"] < 0.15
    assert -0.3 < f["calm_lag_vendor_behind_track_s"] < 0.05  # our smoothing costs < 0.3 s of lag
    # Innovations: the system's std_m overstates the noise of its good fixes (median NIS far below
    # χ²₃'s 2.37), while the multipath makes the all-fix mean NIS heavy-tailed.
    assert f["calm_std_scale"] < 0.5
    assert f["calm_nis_mean"] < f["calm_nis_mean_95_low"]
    assert f["nis_mean_all"] > f["calm_nis_mean"]


def test_cli_prints_figures_and_plots(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["nav-fixes", "--help"])
    assert "cross-correlation" in capsys.readouterr().out
    log = synthetic_log(tmp_path / "log.csv")
    png = tmp_path / "tracks.png"
    assert main(["nav-fixes", str(log), "--json", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    figures = json.loads(out[: out.rindex("}") + 1])
    assert figures["fixes_raw"] == 961
    assert png.stat().st_size > 10_000


def test_filter_python_surface() -> None:
    f = mvp_gnc.ConstantVelocityFilter(acceleration_noise_m2_s3=0.1)
    u = f.update(0.0, [1.0, 2.0, 3.0], np.eye(3))
    assert u.status == mvp_gnc.Status.ok and u.reason == "initialised"
    u = f.update(1.0, [1.1, 2.0, 3.0], np.eye(3))
    assert u.nis > 0 and u.innovation_m.shape == (3,)
    assert f.covariance.shape == (6, 6) and f.fused == 2
    with pytest.raises(ValueError, match=r"covariance_m2 = shape \(2, 2\): expected shape \(3, 3\)"):
        f.update(2.0, [0, 0, 0], np.eye(2))
    with pytest.raises(ValueError, match=r"position_m = shape \(4, 2\): expected shape \(4, 3\)"):
        f.run(np.arange(4.0), np.zeros((4, 2)), np.zeros((4, 3, 3)))
    with pytest.raises(mvp_gnc.ConfigError, match="gate_probability = 2"):
        mvp_gnc.ConstantVelocityFilter(gate_probability=2.0)
    assert mvp_gnc.chi_square_quantile(3, 0.95) == pytest.approx(7.814728, abs=1e-5)
    assert math.isfinite(f.gate_threshold)
