"""Photomosaics (mvp_gnc.analysis.mosaic, C++ on OpenCV and Ceres): the camera geometry of the
navigation prior, registration of a pair with a known transform, mosaics of rendered frames with and
without the prior (textured and low-texture seafloors), the bad inputs, the CLI and the Skerki
frames."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import mvp_gnc

if not (mvp_gnc.HAVE_IMAGING and hasattr(mvp_gnc._core.imaging, "build_mosaic")):  # pragma: no cover
    pytest.skip("mvp_gnc built without OpenCV or Ceres (mosaics off)", allow_module_level=True)

from mvp_gnc import analysis  # noqa: E402
from mvp_gnc.analysis import mosaic, mosaic_synthetic as syn  # noqa: E402
from mvp_gnc.cli import main  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
CAMERA_ENTRY = """
  - name: camera
    type: camera
    mount: {position_m: [0.3, 0.0, 0.15], rpy_rad: [0.0, 0.0, 1.5707963267948966]}
    rate_Hz: 0.5
    specs: {width_px: 480, height_px: 360, fx_px: 380.0, fy_px: 380.0, cx_px: 239.5, cy_px: 179.5}
"""


def texture(rows: int, cols: int, seed: int = 0) -> np.ndarray:
    from scipy import ndimage
    rng = np.random.default_rng(seed)
    n = rng.random((rows, cols))
    a = 0.5 * ndimage.gaussian_filter(n, 1.5) + 0.5 * ndimage.gaussian_filter(n, 6.0)
    a = (a - a.min()) / (a.max() - a.min())
    return np.round(a * 255).astype(np.uint8)


def line_survey(n: int, spacing_m: float = 0.9, seed: int = 0, nav_error_m: float = 0.0) -> dict:
    """n frames on a straight line north at 4 m depth, level, with a smooth navigation error."""
    rng = np.random.default_rng(seed)
    north = spacing_m * np.arange(n)
    true_p = np.stack([north, 0.05 * np.sin(north), np.full(n, 4.0)], axis=1)
    true_a = np.stack([np.zeros(n), np.zeros(n), 0.02 * np.sin(0.5 * north)], axis=1)
    drift = np.cumsum(rng.normal(0.0, nav_error_m, (n, 2)), axis=0)
    nav_p = true_p.copy()
    nav_p[:, :2] += drift
    return {"true_position": true_p, "true_rpy": true_a, "nav_position": nav_p, "nav_rpy": true_a,
            "time_s": np.arange(n) * 2.0}


def test_prior_geometry_of_a_downward_camera():
    cam = syn.CAMERA
    p = np.array([[10.0, 5.0, 4.0]])
    level = np.zeros((1, 3))
    h = mosaic.ground_homographies(p, level, cam, 7.0)[0]

    def ground(x, y):
        q = h @ np.array([x, y, 1.0])
        return q[:2] / q[2]

    altitude = 7.0 - 4.0 - 0.15
    # The principal point looks straight down from the camera, 0.3 m forward of the CG.
    np.testing.assert_allclose(ground(cam.cx_px, cam.cy_px), [10.3, 5.0], atol=1e-12)
    # Image right is starboard (east, heading north), image up is the bow (north); 1 px = GSD.
    np.testing.assert_allclose(ground(cam.cx_px + 1, cam.cy_px) - ground(cam.cx_px, cam.cy_px),
                               [0.0, altitude / cam.fx_px], atol=1e-12)
    np.testing.assert_allclose(ground(cam.cx_px, cam.cy_px - 1) - ground(cam.cx_px, cam.cy_px),
                               [altitude / cam.fy_px, 0.0], atol=1e-12)
    # Heading east: image up points east.
    east = mosaic.ground_homographies(p, np.array([[0.0, 0.0, np.pi / 2]]), cam, 7.0)[0]
    up = east @ np.array([cam.cx_px, cam.cy_px - 100, 1.0])
    centre = east @ np.array([cam.cx_px, cam.cy_px, 1.0])
    d = up[:2] / up[2] - centre[:2] / centre[2]
    np.testing.assert_allclose(d / np.linalg.norm(d), [0.0, 1.0], atol=1e-12)
    # On the north-up plane at the native GSD, a level frame is a pure shift (scale 1, no rotation).
    t = mosaic.plane_transforms(p, level, cam, 7.0, cam.gsd_m(altitude), origin_ne=(20.0, 0.0))[0]
    t = t / t[2, 2]
    np.testing.assert_allclose(t[:2, :2], np.eye(2), atol=1e-12)
    with pytest.raises(ValueError, match=r"seabed_depth_m\[0\] = 3: expected below the camera"):
        mosaic.ground_homographies(p, level, cam, 3.0)
    with pytest.raises(ValueError, match=r"positions_ned_m = shape \(3,\): expected \(n, 3\)"):
        mosaic.ground_homographies(p[0], level, cam, 7.0)


def test_pair_with_a_known_shift_is_registered_to_a_fraction_of_a_pixel():
    scene = texture(300, 500, seed=3)
    a = scene[20:260, 30:350]
    b = scene[33:273, 147:467]  # frame b is frame a moved 117 px right and 13 px down
    r = mosaic.register_pair(a, b)
    assert r is not None and r["inliers"] > 80
    # h_ij maps frame-j (b) pixels into frame-i (a) pixels: + (117, 13).
    np.testing.assert_allclose(r["h_ij"][:2, :2], np.eye(2), atol=2e-3)
    np.testing.assert_allclose(r["h_ij"][:2, 2], [117.0, 13.0], atol=0.3)
    assert r["rms_px"] < 1.0
    # With a prior 10 px off the search is constrained and finds the same transform.
    prior = np.eye(3)
    prior[:2, 2] = [127.0, 13.0]
    rc = mosaic.register_pair(a, b, prior_ij=prior)
    assert rc is not None and rc["constrained"]
    np.testing.assert_allclose(rc["h_ij"][:2, 2], [117.0, 13.0], atol=0.3)
    # Two unrelated scenes do not verify.
    assert mosaic.register_pair(a, texture(240, 320, seed=99)) is None


def test_frames_that_went_through_pickle_are_taken():
    # An unpickled array's dtype is an equal but distinct object: the type check is numpy's
    # equivalence, not identity (and a byte-swapped float image is refused, not misread).
    import pickle
    a = texture(120, 160, 5)
    b = np.ascontiguousarray(a[10:110, 20:150])
    a2, b2 = pickle.loads(pickle.dumps((a[:100, :130].copy(), b)))
    out = mosaic.register_pair(a2, b2)
    assert out is not None and out["inliers"] >= 20, out
    rgb = (np.repeat(a[..., None], 3, axis=2) / 255.0).astype(">f4")
    with pytest.raises(ValueError, match="dtype"):
        analysis.correct_colour(rgb)


def test_bad_inputs_name_the_argument():
    f = texture(64, 80)
    with pytest.raises(ValueError, match=r"frames = 1 frame\(s\): expected at least 2 frames"):
        mosaic.build_mosaic([f])
    with pytest.raises(ValueError, match=r"frames\[1\] = 80x60x1: expected the size of frames\[0\], 80x64x1"):
        mosaic.build_mosaic([f, f[:60]])
    with pytest.raises(ValueError, match=r"frames\[1\] = dtype float64: expected uint8"):
        mosaic.build_mosaic([f, f.astype(float)])
    with pytest.raises(ValueError, match=r"priors = shape \(1, 3, 3\): expected \(2, 3, 3\)"):
        mosaic.build_mosaic([f, f], priors=np.eye(3)[None])
    with pytest.raises(ValueError, match=r"frames = no overlapping pair among 2 frames"):
        mosaic.build_mosaic([f, texture(64, 80, seed=5)])
    with pytest.raises(ValueError, match=r"settings.canvas_scale = 0: must be in \(0, 4\]"):
        mosaic.make_settings(canvas_scale=0.0)
    with pytest.raises(ValueError, match=r"settings.colour = 1: unknown field"):
        mosaic.make_settings(colour=1)


def _case(kind: str, n: int, nav_error_m: float, seed: int = 0) -> tuple[dict, list]:
    survey = line_survey(n, nav_error_m=nav_error_m, seed=seed)
    p = survey["true_position"]
    origin = (float(p[:, 0].min() - 3.0), float(p[:, 1].min() - 3.0))
    extent = ((origin[0], float(p[:, 0].max() + 3.0)), (origin[1], float(p[:, 1].max() + 3.0)))
    albedo = syn.seafloor(kind, extent, seed=seed + 1)
    frames = syn.render_frames(albedo, origin, syn.TEXTURE_RES_M, p, survey["true_rpy"], seed=seed + 2)
    return survey, frames


def test_textured_line_registers_under_two_pixels_with_and_without_the_prior():
    survey, frames = _case("textured", 6, nav_error_m=0.05)
    for prior in (False, True):
        r = syn.run_case("textured", survey, prior, frames)
        assert r["placed"] == 6
        assert r["rms_px"] < 2.0, r
    # The prior's own error (navigation drift) is larger than the mosaic's: the images correct it.
    assert r["nav_rms_px"] > 3 * r["rms_px"], r


def test_low_texture_sand_places_more_frames_with_the_prior():
    survey, frames = _case("sand", 6, nav_error_m=0.02, seed=4)
    with_prior = syn.run_case("sand", survey, True, frames)
    assert with_prior["placed"] == 6
    # Without navigation, frames that match nothing are left out (here: no pair verifies at all,
    # a typed error); with it every frame is placed and no worse than the navigation alone.
    try:
        without = syn.run_case("sand", survey, False, frames)
    except ValueError as err:
        assert "no overlapping pair among 6 frames" in str(err)
    else:
        assert without["placed"] < 6 or without["rms_px"] > with_prior["rms_px"], (without, with_prior)
    assert with_prior["rms_px"] <= with_prior["nav_rms_px"] * 1.05, with_prior


def test_camera_entry_of_a_vehicle_file(tmp_path):
    text = (REPO / "examples" / "alpha" / "vehicle.yaml").read_text().replace("sensors:\n", "sensors:" + CAMERA_ENTRY, 1)
    path = tmp_path / "vehicle.yaml"
    path.write_text(text)
    cam = mosaic.camera_from_vehicle(mvp_gnc.load_vehicle(str(path)))
    assert (cam.width_px, cam.height_px, cam.fx_px, cam.cx_px) == (480, 360, 380.0, 239.5)
    np.testing.assert_allclose(cam.rotation_body_camera, syn.CAMERA.rotation_body_camera, atol=1e-12)
    np.testing.assert_allclose(cam.position_body_m, [0.3, 0.0, 0.15])
    np.testing.assert_allclose(cam.distortion, np.zeros(5))
    with pytest.raises(ValueError, match=r"vehicle.sensors = 0 camera\(s\) named any"):
        mosaic.camera_from_vehicle(mvp_gnc.load_vehicle(str(REPO / "examples" / "alpha" / "vehicle.yaml")))


def test_cli_builds_a_georeferenced_mosaic_from_frames_and_a_log(tmp_path, capsys):
    survey, frames = _case("textured", 5, nav_error_m=0.03, seed=7)
    src = tmp_path / "frames"
    src.mkdir()
    for t, f in zip(survey["time_s"], frames):
        analysis.write_image(src / f"t{t:07.2f}.png", f)
    # A project log (docs/log_format.md) of the navigation estimate at 10 Hz.
    t = np.arange(0.0, survey["time_s"][-1] + 0.05, 0.1)
    cols = {"time_s": t}
    for j, d in enumerate("xyz"):
        cols[f"est.{d}"] = np.interp(t, survey["time_s"], survey["nav_position"][:, j])
    for j, d in enumerate(("roll", "pitch", "yaw")):
        cols[f"est.{d}"] = np.interp(t, survey["time_s"], survey["nav_rpy"][:, j])
    log = tmp_path / "log.csv"
    log.write_text(",".join(cols) + "\n" + "\n".join(",".join(f"{cols[k][i]:.6f}" for k in cols)
                                                      for i in range(len(t))) + "\n")
    vehicle = tmp_path / "vehicle.yaml"
    vehicle.write_text((REPO / "examples" / "alpha" / "vehicle.yaml").read_text()
                       .replace("sensors:\n", "sensors:" + CAMERA_ENTRY, 1))
    out = tmp_path / "out"
    assert main(["mosaic", str(src), "--log", str(log), "--vehicle", str(vehicle),
                 "--seabed-depth", "7", "--out", str(out)]) == 0
    text = capsys.readouterr().out.splitlines()
    assert text[0].startswith("good: 5/5 frames placed (with navigation)"), text
    img = analysis.read_image(out / "mosaic.png")
    world = [float(x) for x in (out / "mosaic.pgw").read_text().split()]
    gsd = syn.CAMERA.gsd_m(7.0 - 4.0 - 0.15)
    assert world[0] == pytest.approx(gsd, rel=1e-6) and world[3] == pytest.approx(-gsd, rel=1e-6)
    # The mosaic spans the line: 4 x 0.9 m plus one frame's along-track footprint (360 px).
    assert img.shape[0] * gsd == pytest.approx(3.6 + 360 * gsd, abs=0.25)
    geo = json.loads((out / "footprints.geojson").read_text())
    assert len(geo["features"]) == 5
    ring = np.array(geo["features"][0]["geometry"]["coordinates"][0])
    # First frame's footprint centre: ~0.3 m forward of the first pose (north 0), east 0.
    centre = ring[:4].mean(0)
    assert centre == pytest.approx([0.0, 0.3], abs=0.15)
    assert geo["properties"]["coordinates"].startswith("local east/north")
    # With the NED frame's datum beside the log (as `mvp-gnc sim --sensors` writes it) the
    # footprints are WGS84 longitude/latitude (RFC 7946), counter-clockwise: 0.3 m north of the
    # datum is 0.3 / 111 035 m per degree of latitude at 41.49 deg.
    (tmp_path / "sensors.json").write_text(json.dumps({"datum": [41.4906, -71.4197, 0.0]}))
    out2 = tmp_path / "out2"
    assert main(["mosaic", str(src), "--log", str(log), "--vehicle", str(vehicle),
                 "--seabed-depth", "7", "--out", str(out2)]) == 0
    capsys.readouterr()
    geo = json.loads((out2 / "footprints.geojson").read_text())
    assert geo["properties"]["coordinates"].startswith("WGS84 longitude, latitude")
    lonlat = np.array(geo["features"][0]["geometry"]["coordinates"][0])
    lon, lat = lonlat[:4].mean(0)
    m_per_deg_lat, m_per_deg_lon = 111035.0, 111035.0 * math.cos(math.radians(41.4906))
    assert abs(lat - 41.4906) * m_per_deg_lat == pytest.approx(0.3, abs=0.15)
    assert abs(lon + 71.4197) * m_per_deg_lon < 0.15
    x, y = lonlat[:, 0], lonlat[:, 1]
    assert np.sum(x[:-1] * y[1:] - x[1:] * y[:-1]) > 0  # counter-clockwise
    # A bad --datum is refused by the parser.
    with pytest.raises(SystemExit):
        main(["mosaic", str(src), "--datum", "91,0", "--out", str(out2)])
    assert "expected LAT,LON[,H]" in capsys.readouterr().err
    # Bad combination: a log without a vehicle.
    assert main(["mosaic", str(src), "--log", str(log), "--out", str(out)]) == 2
    assert "--log/--vehicle = only one given" in capsys.readouterr().err


def test_skerki_frames_mosaic_with_a_small_reprojection_error(shared_data, tmp_path):
    files = sorted((shared_data / "images" / "mosaic_skerki").glob("*.tif"))
    assert len(files) == 3
    frames = [analysis.read_image(f)[..., 0] for f in files]
    out = mosaic.build_mosaic(frames)
    assert out["placed"].all()
    assert len(out["pairs"]) >= 2
    assert out["mean_error_px"] < 1.5, out["mean_error_px"]
