"""Underwater colour correction (mvp_gnc.analysis.colour, C++ on OpenCV): the stages against numpy
oracles on synthetic images whose answer is known, the whole method against the numpy peer, file
handling (16-bit, EXIF orientation, grey, 1 x 1, huge, unreadable files, empty folders), the CLI,
and the shared underwater images."""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np
import pytest

import mvp_gnc

if not mvp_gnc.HAVE_IMAGING:  # pragma: no cover
    pytest.skip("mvp_gnc built without OpenCV (imaging off)", allow_module_level=True)

from mvp_gnc import analysis  # noqa: E402
from mvp_gnc.analysis import chart, colour, colour_numpy, image_metrics  # noqa: E402
from mvp_gnc.cli import main  # noqa: E402

#: Water transmittance per channel (r, g, b) over the scene distance of the synthetic images:
#: red is absorbed most, as in the open ocean (exp(-beta d) with beta_r >> beta_g > beta_b).
TRANSMITTANCE = np.array([0.15, 0.75, 0.6])
#: Veiling light (backscatter) colour of the synthetic water.
BACKSCATTER = np.array([0.02, 0.35, 0.3])


def scene(h: int = 120, w: int = 160, seed: int = 1) -> np.ndarray:
    """A colourful grey-world scene: smooth blobs of random colour whose channel means are equal."""
    rng = np.random.default_rng(seed)
    yy, xx = np.mgrid[0:h, 0:w]
    img = np.full((h, w, 3), 0.45)
    for _ in range(25):
        cy, cx, r = rng.uniform(0, h), rng.uniform(0, w), rng.uniform(6, 25)
        colour_ = rng.uniform(0.05, 0.95, 3)
        mask = (yy - cy) ** 2 + (xx - cx) ** 2 < r * r
        img[mask] = colour_
    img += rng.normal(0, 0.01, img.shape)
    img *= img.reshape(-1, 3).mean() / img.reshape(-1, 3).mean(axis=0)  # exact grey world
    return np.clip(img, 0, 1)


def underwater(img: np.ndarray) -> np.ndarray:
    """The image formation model I = J t + B (1 - t), as 8-bit."""
    degraded = img * TRANSMITTANCE + BACKSCATTER * (1 - TRANSMITTANCE)
    return np.round(np.clip(degraded, 0, 1) * 255).astype(np.uint8)


def channel_means(img: np.ndarray) -> np.ndarray:
    return img.reshape(-1, 3).astype(np.float64).mean(axis=0)


# ---- stages ----------------------------------------------------------------------------------------

def test_compensation_matches_the_numpy_oracle():
    img = underwater(scene())
    unit = img.astype(np.float64) / 255.0
    for alpha in (1.0, 0.4):
        got = colour.compensate_channels(img, colour.make_settings(red_alpha=alpha))
        assert got.dtype == np.float32 and got.shape == img.shape
        m = unit.reshape(-1, 3).mean(axis=0)
        want_r = unit[..., 0] + alpha * (m[1] - m[0]) * (1 - unit[..., 0]) * unit[..., 1]
        np.testing.assert_allclose(got[..., 0], want_r, atol=2e-6)
        np.testing.assert_allclose(got[..., 1:], unit[..., 1:], atol=1e-7)  # green, blue untouched
    both = colour.compensate_channels(img, colour.make_settings(compensate_blue=True, blue_alpha=0.5))
    np.testing.assert_allclose(both[..., 2], unit[..., 2] + 0.5 * (m[1] - m[2]) * (1 - unit[..., 2])
                               * unit[..., 1], atol=2e-6)


def test_gray_world_removes_a_known_cast():
    img = underwater(scene())
    before = channel_means(img)
    assert before[1] / before[0] > 4.0  # strongly green: red attenuated to 15 %
    wb = colour.gray_world(img)
    # Gray-World works in linear light: there the three channel means become the grey mean.
    lin_before = channel_means(colour_numpy.srgb_to_linear(img / 255.0))
    after = channel_means(colour_numpy.srgb_to_linear(wb.astype(np.float64)))
    np.testing.assert_allclose(after, lin_before.mean(), rtol=2e-3)  # clipping aside, exact
    np.testing.assert_allclose(wb, colour_numpy.gray_world(img / 255.0), atol=2e-6)
    # A cast that multiplies linear intensities, on a neutral scene, is removed pixel by pixel.
    grey = np.repeat(scene()[..., :1], 3, axis=2)
    cast = colour_numpy.linear_to_srgb(colour_numpy.srgb_to_linear(grey) * TRANSMITTANCE)
    neutral = colour.gray_world(cast.astype(np.float32))
    assert np.abs(neutral - neutral[..., 1:2]).max() < 1e-5


def test_range_normalisation_removes_a_known_veil():
    truth = scene().astype(np.float32)
    lo, hi = truth.min(), truth.max()
    veiled = (0.3 + 0.45 * (truth - lo) / (hi - lo)).astype(np.float32)  # blacks lifted, whites dimmed
    np.testing.assert_allclose(colour.normalize_range(veiled, 0.0), (truth - lo) / (hi - lo), atol=2e-6)
    for clip, gain in ((1.0, np.inf), (2.5, 4.0), (1.0, 1.5)):
        np.testing.assert_allclose(colour.normalize_range(veiled, clip, gain),
                                   colour_numpy.normalize_range(veiled.astype(np.float64), clip, gain),
                                   atol=2e-6)
    flat = np.full((5, 5, 3), 0.3, np.float32)
    np.testing.assert_array_equal(colour.normalize_range(flat), flat)  # nothing to stretch
    with pytest.raises(ValueError, match=r"^clip_percent = 50: must be in \[0, 50\)"):
        colour.normalize_range(flat, 50.0)
    with pytest.raises(ValueError, match=r"^settings.range_clip_percent = -1: must be in \[0, 50\)"):
        colour.make_settings(range_clip_percent=-1)


def test_laplacian_pyramid_reconstructs_its_input():
    img = scene(67, 93).astype(np.float32)
    for levels in (1, 3, 6):
        pyr = colour.laplacian_pyramid(img, levels)
        assert len(pyr) == levels and pyr[0].shape == img.shape
        np.testing.assert_allclose(colour.collapse_pyramid(pyr), img, atol=1e-6, rtol=0)
    # Levels halve (rounding up), as pyrDown does.
    assert [p.shape[:2] for p in colour.gaussian_pyramid(img, 4)] == [(67, 93), (34, 47), (17, 24), (9, 12)]
    np.testing.assert_allclose(colour_numpy.collapse(colour_numpy.laplacian_pyramid(img, 5)), img, atol=1e-12)


def test_weights_match_the_numpy_oracle_and_normalise_to_one():
    img = colour.gray_world(underwater(scene()))
    lap, sal, sat = colour.weight_maps(img)
    assert lap.shape == img.shape[:2] and lap.dtype == np.float32
    # OpenCV's float L*a*b* conversion (tabulated curves, its own D65 white) differs from the
    # formula by ~0.1 in L*; the Laplacian weight amplifies that to ~0.01 at a few pixels.
    diff = np.abs(lap + sal + sat - colour_numpy.weights(img.astype(np.float64)))
    assert diff.max() < 0.02 and diff.mean() < 2e-3, (diff.max(), diff.mean())
    w = colour.normalized_weights([colour.fusion_weight(img), colour.fusion_weight(img ** 2)], 0.1)
    np.testing.assert_allclose(w[0] + w[1], 1.0, atol=1e-6)
    assert min(w[0].min(), w[1].min()) > 0.0
    for sigma, clip in ((2.0, 0.0), (5.0, 1.0)):
        np.testing.assert_allclose(colour.sharpened_input(img, sigma, clip),
                                   colour_numpy.sharpened(img.astype(np.float64), sigma, clip), atol=1e-5)


# ---- the whole method -----------------------------------------------------------------------------

def test_correction_restores_the_colour_balance_of_a_synthetic_underwater_image():
    truth = scene()
    img = underwater(truth)
    out = analysis.correct_colour(img)
    assert out.dtype == np.uint8 and out.shape == img.shape
    before, after = channel_means(img), channel_means(out)
    assert before[1] / before[0] > 4.0
    assert abs(after[1] / after[0] - 1) < 0.1 and abs(after[1] / after[2] - 1) < 0.1
    # The hue of the scene comes back: the chroma of the result correlates with the truth's far
    # better than the cast image's does.
    def ab(x):
        return image_metrics.srgb_to_lab(x)[..., 1:].ravel()
    assert np.corrcoef(ab(out), ab(truth))[0, 1] > np.corrcoef(ab(img), ab(truth))[0, 1] + 0.1
    assert image_metrics.uciqe(out) > image_metrics.uciqe(img) + 1.0
    assert image_metrics.uiqm(out) > image_metrics.uiqm(img) + 0.3
    # The veiling light goes with the range normalisation: the colours are nearer the truth's and
    # the lightness spans what the truth's does, which the paper's pipeline without it does not.
    def delta_e(x):
        return float(image_metrics.ciede2000(image_metrics.srgb_to_lab(x),
                                             image_metrics.srgb_to_lab(truth)).mean())
    def span(x):
        return np.ptp(np.percentile(image_metrics.srgb_to_lab(x)[..., 0], [1, 99]))
    veiled = analysis.correct_colour(img, stretch_range=False)
    assert delta_e(out) < delta_e(veiled) - 2.0, (delta_e(out), delta_e(veiled))
    assert span(out) > 0.85 * span(truth) > span(veiled), (span(out), span(truth), span(veiled))


def test_same_output_as_the_numpy_peer():
    img = underwater(scene(96, 128))
    ours = analysis.correct_colour(img).astype(int)
    peer = colour_numpy.correct_colour(img).astype(int)
    diff = np.abs(ours - peer)
    assert diff.mean() < 0.1 and diff.max() <= 2, (diff.mean(), diff.max())


def test_deterministic_and_dtype_preserving():
    img = underwater(scene())
    np.testing.assert_array_equal(analysis.correct_colour(img), analysis.correct_colour(img))
    img16 = (img.astype(np.uint16) * 257)
    out16 = analysis.correct_colour(img16)
    assert out16.dtype == np.uint16
    assert np.abs(out16 / 257.0 - analysis.correct_colour(img)).max() < 3
    f = analysis.correct_colour(img.astype(np.float32) / 255)
    assert f.dtype == np.float32 and 0 <= f.min() and f.max() <= 1


def test_edge_case_images():
    assert analysis.correct_colour(np.array([[[10, 200, 120]]], dtype=np.uint8)).shape == (1, 1, 3)
    grey = np.full((30, 20, 3), 128, dtype=np.uint8)
    g = analysis.correct_colour(grey)
    assert np.array_equal(g[..., 0], g[..., 1]) and np.array_equal(g[..., 1], g[..., 2])
    assert not analysis.correct_colour(np.zeros((8, 8, 3), np.uint8)).any()
    strip = underwater(scene(3, 5000))
    assert analysis.correct_colour(strip).shape == (3, 5000, 3)
    # A non-contiguous view is accepted and gives the same result as its copy.
    big = underwater(scene(64, 64))
    view = big[::2, ::2]
    np.testing.assert_array_equal(analysis.correct_colour(view), analysis.correct_colour(view.copy()))


def test_bad_arrays_and_settings_name_the_argument():
    with pytest.raises(ValueError, match=r"^image = shape \(4, 4\): expected \(height, width, 3\)"):
        analysis.correct_colour(np.zeros((4, 4), np.uint8))
    with pytest.raises(ValueError, match=r"^image = shape \(0, 4, 3\)"):
        analysis.correct_colour(np.zeros((0, 4, 3), np.uint8))
    with pytest.raises(ValueError, match=r"^image = dtype float64: expected uint8, uint16 or float32"):
        analysis.correct_colour(np.zeros((4, 4, 3)))
    with pytest.raises(ValueError, match=r"^image = \[1, 2, 3\]: expected a numpy array"):
        analysis.correct_colour([1, 2, 3])
    with pytest.raises(ValueError, match=r"^settings.gamma = -1: must be finite and > 0"):
        analysis.correct_colour(np.zeros((4, 4, 3), np.uint8), gamma=-1)
    with pytest.raises(ValueError, match=r"^settings.levels = -1"):
        colour.make_settings(levels=-1)
    with pytest.raises(ValueError, match=r"^settings.colour = 3: unknown field"):
        colour.make_settings(colour=3)
    with pytest.raises(ValueError, match=r"^weights\[1\] = shape \(3, 3, 3\)"):
        colour.normalized_weights([np.ones((3, 3), np.float32), np.ones((3, 3, 3), np.float32)])


# ---- files -----------------------------------------------------------------------------------------

def test_sixteen_bit_png_round_trip(tmp_path):
    img = (np.arange(4 * 5 * 3, dtype=np.uint16).reshape(4, 5, 3) * 1000)
    analysis.write_image(tmp_path / "x.png", img)
    back = analysis.read_image(tmp_path / "x.png")
    assert back.dtype == np.uint16
    np.testing.assert_array_equal(back, img)
    with pytest.raises(ValueError, match="image.dtype = float32"):
        analysis.write_image(tmp_path / "f.png", img.astype(np.float32))


def test_exif_orientation_is_applied(tmp_path):
    Image = pytest.importorskip("PIL.Image")
    pixels = np.zeros((20, 40, 3), np.uint8)
    pixels[:, :20] = (255, 0, 0)  # red on the left as stored
    exif = Image.Exif()
    exif[0x0112] = 6  # rotate 90 degrees clockwise to view
    Image.fromarray(pixels).save(tmp_path / "rot.jpg", exif=exif.tobytes(), quality=95)
    img = analysis.read_image(tmp_path / "rot.jpg")
    assert img.shape == (40, 20, 3)               # upright: portrait
    assert img[5, 10, 0] > 200 and img[35, 10, 0] < 60  # the stored left is now the top


def _huge_png(path: Path, side: int) -> None:
    """A PNG whose header claims side x side px (no pixel data): decoders must refuse it early."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    ihdr = struct.pack(">IIBBBBB", side, side, 8, 2, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b""))
                     + chunk(b"IEND", b""))


def test_bad_files(tmp_path):
    (tmp_path / "text.png").write_text("not an image")
    with pytest.raises(ValueError, match=r"text.png = \(not decodable\)"):
        analysis.read_image(tmp_path / "text.png")
    with pytest.raises(ValueError, match=r"nothere.png = \(missing\)"):
        analysis.read_image(tmp_path / "nothere.png")
    with pytest.raises(ValueError, match=r"= \(not a regular file\)"):
        analysis.read_image(tmp_path)
    _huge_png(tmp_path / "huge.png", 1 << 17)
    with pytest.raises(ValueError, match=r"huge.png = \(not decodable\).*2\^30 pixels"):
        analysis.read_image(tmp_path / "huge.png")
    (tmp_path / "empty").mkdir()
    with pytest.raises(ValueError, match=r"empty = \(folder\): no image file in it"):
        colour.collect_images([tmp_path / "empty"])


def test_a_grey_file_becomes_rgb_and_stays_grey(tmp_path):
    Image = pytest.importorskip("PIL.Image")
    g = (np.linspace(0, 255, 30 * 40).reshape(30, 40)).astype(np.uint8)
    Image.fromarray(g, mode="L").save(tmp_path / "grey.png")
    img = analysis.read_image(tmp_path / "grey.png")
    assert img.shape == (30, 40, 3)
    out = analysis.correct_colour(img)
    assert np.array_equal(out[..., 0], out[..., 1]) and np.array_equal(out[..., 1], out[..., 2])


# ---- CLI -------------------------------------------------------------------------------------------

def test_cli_corrects_files_and_folders_with_a_contact_sheet(tmp_path, capsys):
    src = tmp_path / "in"
    src.mkdir()
    for i in range(3):
        analysis.write_image(src / f"img{i}.png", underwater(scene(40 + 10 * i, 60, seed=i)))
    single = tmp_path / "single.jpg"
    analysis.write_image(single, underwater(scene(50, 50, seed=9)))
    out = tmp_path / "out"
    assert main(["color-correct", str(src), str(single), "--out", str(out), "--jobs", "2"]) == 0
    text = capsys.readouterr().out
    assert "4 image(s) corrected, 0 failed" in text
    names = sorted(p.name for p in out.iterdir())
    assert names == ["contact_sheet.png", "img0.png", "img1.png", "img2.png", "single.jpg"]
    for i in range(3):  # lossless PNG: exactly what the library returns
        np.testing.assert_array_equal(analysis.read_image(out / f"img{i}.png"),
                                      analysis.correct_colour(analysis.read_image(src / f"img{i}.png")))
    sheet = analysis.read_image(out / "contact_sheet.png")
    assert sheet.shape == (4 * (60 + 4) + 4, 2 * 60 + 3 * 4, 3)  # 4 rows of the largest (60 px) + gaps
    means = channel_means(analysis.read_image(out / "img0.png"))
    assert abs(means[1] / means[0] - 1) < 0.15
    # The paper's pipeline as printed, without the range normalisation, by its flag.
    plain = tmp_path / "plain"
    assert main(["color-correct", str(src / "img0.png"), "--out", str(plain), "--no-sheet",
                 "--no-stretch-range"]) == 0
    want = analysis.correct_colour(analysis.read_image(src / "img0.png"), stretch_range=False)
    np.testing.assert_array_equal(analysis.read_image(plain / "img0.png"), want)
    assert np.abs(want.astype(int) - analysis.read_image(out / "img0.png")).max() > 10


def test_cli_reports_bad_inputs(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    assert main(["color-correct", str(tmp_path / "empty"), "--out", str(tmp_path / "o")]) == 1
    assert "no image file in it" in capsys.readouterr().err
    mixed = tmp_path / "mixed"
    mixed.mkdir()
    (mixed / "broken.png").write_bytes(b"\x89PNG broken")
    analysis.write_image(mixed / "good.png", underwater(scene(20, 20)))
    assert main(["color-correct", str(mixed), "--out", str(tmp_path / "o2"), "--no-sheet"]) == 1
    captured = capsys.readouterr()
    assert "1 image(s) corrected, 1 failed" in captured.out
    assert "broken.png = (not decodable)" in captured.err
    assert (tmp_path / "o2" / "good.png").is_file()
    assert not (tmp_path / "o2" / "contact_sheet.png").exists()
    assert main(["color-correct", str(mixed / "good.png"), "--out", str(tmp_path / "o3"),
                 "--gamma", "0"]) == 1
    assert "settings.gamma = 0: must be finite and > 0" in capsys.readouterr().err
    assert main(["color-correct", str(mixed / "good.png"), "--out", str(tmp_path / "o4"),
                 "--range-clip", "60"]) == 1
    assert "settings.range_clip_percent = 60: must be in [0, 50)" in capsys.readouterr().err


# ---- shared underwater images --------------------------------------------------------------------

def test_real_images_are_balanced_and_gain_uiqm_and_uciqe(shared_data):
    raw_uiqm, out_uiqm, raw_uciqe, out_uciqe = [], [], [], []
    for name in ("30", "44", "47", "49"):
        raw = analysis.read_image(shared_data / "images" / "lsui_paired" / "raw" / f"{name}.jpg")
        out = analysis.correct_colour(raw)
        raw_m, m = channel_means(raw), channel_means(out)
        assert raw_m.max() / raw_m.min() > 1.6, (name, raw_m)  # a strong cast before
        assert m.max() / m.min() < 1.05, (name, m)             # grey-world after
        raw_uiqm.append(image_metrics.uiqm(raw))
        out_uiqm.append(image_metrics.uiqm(out))
        raw_uciqe.append(image_metrics.uciqe(raw))
        out_uciqe.append(image_metrics.uciqe(out))
    # Both rise on average (docs/colour_correction.md shows the table): UIQM by its sharpness and
    # contrast terms, UCIQE by the lightness contrast the range normalisation gives back, although
    # the neutral result has less chroma than the cast.
    assert np.mean(out_uiqm) > np.mean(raw_uiqm) + 0.1, (raw_uiqm, out_uiqm)
    assert np.mean(out_uciqe) > np.mean(raw_uciqe) + 3.0, (raw_uciqe, out_uciqe)


def test_chart_is_located_in_air_and_under_water_and_the_correction_lowers_delta_e(shared_data):
    d = shared_data / "images" / "colorchart"
    air, under = analysis.read_image(d / "calib_1_above.png"), analysis.read_image(d / "calib_1_under.png")
    ca, cu = chart.locate_chart(air), chart.locate_chart(under)
    for c in (ca, cu):
        assert 90 < c.pitch_px < 100 and c.candidates >= 12
        L = c.lab[..., 0]
        assert np.all(np.diff(L[-1]) < 0)  # the grey ramp, white to black
    # Patch centres of the two shots agree to within a quarter pitch after the small shift.
    shift = (cu.centres_px - ca.centres_px).reshape(-1, 2)
    assert np.abs(shift - np.median(shift, axis=0)).max() < 0.25 * ca.pitch_px
    raw_de = chart.chart_delta_e(ca.rgb, cu.rgb).mean()
    ours_de = chart.chart_delta_e(ca.rgb, chart.sample_patches(analysis.correct_colour(under), cu)).mean()
    assert ours_de < raw_de - 5.0, (raw_de, ours_de)


def synthetic_chart(pitch: int = 40, margin: int = 50, rotation_deg: float = 3.0) -> tuple:
    """A 6 x 4 chart of known colours (greys on the bottom row, white to black) on a dark board,
    slightly rotated; returns the image and the true patch centres (4, 6, 2) as (x, y)."""
    rng = np.random.default_rng(5)
    colours = rng.uniform(0.15, 0.95, (4, 6, 3))
    colours[3] = np.linspace(0.95, 0.05, 6)[:, None]
    h, w = 2 * margin + 4 * pitch, 2 * margin + 6 * pitch
    yy, xx = np.mgrid[0:h, 0:w].astype(float)
    c, s = np.cos(np.radians(rotation_deg)), np.sin(np.radians(rotation_deg))
    cx, cy = w / 2, h / 2
    u = c * (xx - cx) + s * (yy - cy) + 3 * pitch   # chart coordinates, origin top-left corner
    v = -s * (xx - cx) + c * (yy - cy) + 2 * pitch
    img = np.full((h, w, 3), 0.08)
    col, row = np.floor(u / pitch), np.floor(v / pitch)
    inside = (col >= 0) & (col < 6) & (row >= 0) & (row < 4)
    fu, fv = u / pitch - col, v / pitch - row
    patch = inside & (fu > 0.12) & (fu < 0.88) & (fv > 0.12) & (fv < 0.88)
    img[patch] = colours[row[patch].astype(int), col[patch].astype(int)]
    centres = np.zeros((4, 6, 2))
    for r in range(4):
        for k in range(6):
            pu, pv = (k + 0.5) * pitch - 3 * pitch, (r + 0.5) * pitch - 2 * pitch
            centres[r, k] = (cx + c * pu - s * pv, cy + s * pu + c * pv)
    return np.round(img * 255).astype(np.uint8), centres, colours


def test_chart_location_on_a_synthetic_chart_under_a_cast():
    img, centres, colours = synthetic_chart()
    cast = np.round(img * TRANSMITTANCE + 255 * BACKSCATTER * (1 - TRANSMITTANCE)).astype(np.uint8)
    for shot in (img, cast):
        found = chart.locate_chart(shot)
        assert np.abs(found.centres_px - centres).max() < 1.5, np.abs(found.centres_px - centres).max()
        assert found.pitch_px == pytest.approx(40, abs=1)
    np.testing.assert_allclose(chart.locate_chart(img).rgb, np.round(colours * 255) / 255, atol=0.01)
    with pytest.raises(ValueError, match="patch-like regions: expected at least 6"):
        chart.locate_chart(np.zeros((50, 50, 3), np.uint8))


def test_the_speed_study_compares_the_same_output():
    from mvp_gnc.analysis import colour_study

    s = colour_study.speed(underwater(scene(60, 80)), repeats=1)
    assert s["megapixels"] == pytest.approx(60 * 80 / 1e6)
    assert s["max_diff"] <= 2 and s["mean_diff"] < 0.1
    assert s["ours_mp_s"] > 0 and s["numpy_mp_s"] > 0
