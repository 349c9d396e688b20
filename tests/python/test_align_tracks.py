"""``mvp-gnc align-tracks`` (mvp_gnc.calibration.tracks): a dead-reckoned track against lat/lon fixes
with a known rotation, scale, translation and time offset comes back within its sigmas; the DTU
BlueROV2 log's raw fixes against the vendor's filtered track; bad input names the column."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import mvp_gnc
import mvp_gnc.navigation

if not getattr(mvp_gnc._core, "HAVE_CALIBRATION", False):
    pytest.skip("mvp_gnc built without Ceres (calibration off)", allow_module_level=True)

from mvp_gnc import calibration as cal  # noqa: E402

TRUTH = {"rotation_deg": 7.5, "scale": 0.985, "translation_m": (12.0, -30.0), "time_offset_s": 1.7}


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "mvp_gnc", "align-tracks", *args], capture_output=True,
                          text=True, timeout=900)


def _synthetic_csv(tmp_path: Path, seed: int = 0) -> Path:
    """One CSV: a 10 Hz dead-reckoned track (dr_n, dr_e, stamped 1.7 s late) and, every 2 s on other
    rows, USBL fixes as lat/lon of the truth turned, scaled and shifted, 0.4 m noise, 5 % outliers."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 900.0, 0.1)

    def path(tt):  # a 60 m box survey at 0.8 m/s with a slow sway
        s = (0.8 * tt) % 240.0
        n = np.where(s < 60, s, np.where(s < 120, 60, np.where(s < 180, 180 - s, 0)))
        e = np.where(s < 60, 0, np.where(s < 120, s - 60, np.where(s < 180, 60, 240 - s)))
        return np.column_stack([n + 0.5 * np.sin(tt / 20.0), e + 0.5 * np.cos(tt / 17.0)])

    dr = path(t - TRUTH["time_offset_s"])
    tau = np.arange(5.0, 890.0, 2.0)
    th, s = math.radians(TRUTH["rotation_deg"]), TRUTH["scale"]
    x = path(tau)
    ref = np.column_stack([s * (math.cos(th) * x[:, 0] - math.sin(th) * x[:, 1]),
                           s * (math.sin(th) * x[:, 0] + math.cos(th) * x[:, 1])]) + TRUTH["translation_m"]
    ref += rng.normal(0.0, 0.4, ref.shape)
    bad = rng.random(len(ref)) < 0.05
    ref[bad] += rng.normal(0.0, 15.0, (int(bad.sum()), 2))
    datum = mvp_gnc.navigation.LocalNed(55.70, 12.55, 0.0)
    geo = np.array([datum.to_geodetic(np.array([n, e, 0.0])) for n, e in ref])
    rows = pd.concat([pd.DataFrame({"t": t, "dr_n": dr[:, 0], "dr_e": dr[:, 1]}),
                      pd.DataFrame({"t": tau + 0.05, "lat": geo[:, 0], "lon": geo[:, 1]})]).sort_values("t")
    # The fixes' times are shifted by 0.05 s above; move the truth's reference accordingly.
    path_csv = tmp_path / "survey.csv"
    rows.to_csv(path_csv, index=False)
    return path_csv


def test_recovers_a_known_alignment_from_lat_lon_fixes(tmp_path):
    csv = _synthetic_csv(tmp_path)
    proc = run(str(csv), "--track", "dr_n,dr_e", "--reference", "lat,lon", "--reference-frame", "latlon",
               "--time", "t", "--datum", "55.70,12.55", "--json", "--report", str(tmp_path / "report"))
    assert proc.returncode == 0, proc.stderr
    got = json.loads(proc.stdout)
    # The fixes are stamped 0.05 s after the truth they show, so the track's offset against their
    # clock is 1.7 - 0.05 s.
    want = dict(TRUTH, time_offset_s=TRUTH["time_offset_s"] - 0.05)
    for key in ("rotation_deg", "scale", "time_offset_s"):
        assert abs(got[key] - want[key]) < 4 * got[key + "_std"], (key, got[key], got[key + "_std"])
    for k in range(2):
        assert abs(got["translation_m"][k] - want["translation_m"][k]) < 4 * got["translation_m_std"][k]
    # The figures (sigma about 0.08 deg, 0.07 %, 0.06 s, 5 cm for 0.4 m fixes every 2 s for 15 min).
    assert abs(got["rotation_deg"] - 7.5) < 0.25 and abs(got["scale"] - 0.985) < 2e-3
    assert abs(got["time_offset_s"] - 1.65) < 0.2
    assert got["noise_m"] == pytest.approx(0.4, rel=0.25)
    assert got["outliers"] >= 10 and got["rms_after_m"] < 0.7 < got["rms_before_m"]
    assert (tmp_path / "report" / "tracks.png").stat().st_size > 20_000
    assert json.loads((tmp_path / "report" / "summary.json").read_text())["scale"] == got["scale"]
    text = run(str(csv), "--track", "dr_n,dr_e", "--reference", "lat,lon", "--reference-frame", "latlon",
               "--time", "t").stdout
    assert text.startswith("align-tracks ")  # the summary first, rounded, with units and sigma
    assert re.search(r"rotation \+7\.[3-6]\d\d deg \+- 0\.0\d\d", text) and re.search(r"time offset \+1\.\d\d\d \+- 0\.0", text)


def test_the_dtu_log_raw_fixes_against_the_vendors_filtered_track(shared_data):
    """What the tool finds on the DTU BlueROV2 log: the vendor's filtered positions carry the raw
    fixes' stamps (no time offset), the same frame (no rotation, no translation) and a track
    within 0.5 % of the raw one's size; most filtered positions equal the raw ones within
    centimetres, a quarter differ (where the vendor's filter smoothed or rejected a fix)."""
    f = shared_data / "logs" / "dtu_bluerov2_ugps" / "waterlinked_raw_and_filtered.csv"
    if not f.is_file():
        pytest.skip(f"{f} absent")
    res = cal.align_track_file(f, "x_m,y_m", "x_m,y_m", time="header_stamp_s", track_rows="stream=filtered",
                               reference_rows="stream=raw")
    a = res.alignment
    assert a.pairs > 890
    assert abs(math.degrees(a.rotation_rad)) < 0.2 and abs(a.scale - 1.0) < 0.005
    assert np.linalg.norm(a.translation_m) < 0.02 and abs(a.time_offset_s) < 0.01
    assert a.noise_m < 0.05 and 0.15 < a.outliers / a.pairs < 0.4


def test_bad_input_names_the_column_or_file(tmp_path):
    csv = _synthetic_csv(tmp_path)
    proc = run(str(csv), "--track", "dr_n,dr_x", "--reference", "lat,lon", "--time", "t")
    assert proc.returncode == 2 and "no column 'dr_x'" in proc.stderr and "Traceback" not in proc.stderr
    proc = run(str(csv), "--track", "dr_n", "--reference", "lat,lon")
    assert proc.returncode == 2 and "--track = 'dr_n': expected two column names" in proc.stderr
    proc = run(str(csv), "--track", "dr_n,dr_e", "--reference", "t,dr_e", "--reference-frame", "latlon")  # t up to 900
    assert proc.returncode == 2 and "expected latitude and longitude in degrees" in proc.stderr
    proc = run(str(tmp_path / "none.csv"), "--track", "a,b", "--reference", "c,d")
    assert proc.returncode == 2 and "file = " in proc.stderr and "expected an existing CSV file" in proc.stderr
    dup = pd.read_csv(csv)
    dup.loc[dup.index[:2], "t"] = 0.0  # two track samples at one time
    dup.to_csv(tmp_path / "dup.csv", index=False)
    proc = run(str(tmp_path / "dup.csv"), "--track", "dr_n,dr_e", "--reference", "lat,lon",
               "--reference-frame", "latlon", "--time", "t")
    assert proc.returncode == 2 and "repeats (column 't')" in proc.stderr
    # The fit's own checks: far clocks leave nothing overlapping.
    far = pd.read_csv(csv)
    far.loc[far["lat"].notna(), "t"] += 1e5
    far.to_csv(tmp_path / "far.csv", index=False)
    with pytest.raises(ValueError, match="fixes overlapping the track"):
        cal.align_track_file(tmp_path / "far.csv", "dr_n,dr_e", "lat,lon", reference_frame="latlon", time="t")
