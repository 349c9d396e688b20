"""Image metrics (mvp_gnc.analysis.image_metrics): CIEDE2000 on Sharma, Wu & Dalal's test pairs,
UCIQE and UIQM against public reference implementations, sRGB -> L*a*b* anchors."""

from __future__ import annotations

import numpy as np
import pytest

from mvp_gnc.analysis import image_metrics as m

# Sharma, Wu & Dalal, Color Res. Appl. 30(1), 2005, Table 1: L1 a1 b1 L2 a2 b2 dE00.
SHARMA_2005 = np.array([
    (50.0000, 2.6772, -79.7751, 50.0000, 0.0000, -82.7485, 2.0425),
    (50.0000, 3.1571, -77.2803, 50.0000, 0.0000, -82.7485, 2.8615),
    (50.0000, 2.8361, -74.0200, 50.0000, 0.0000, -82.7485, 3.4412),
    (50.0000, -1.3802, -84.2814, 50.0000, 0.0000, -82.7485, 1.0000),
    (50.0000, -1.1848, -84.8006, 50.0000, 0.0000, -82.7485, 1.0000),
    (50.0000, -0.9009, -85.5211, 50.0000, 0.0000, -82.7485, 1.0000),
    (50.0000, 0.0000, 0.0000, 50.0000, -1.0000, 2.0000, 2.3669),
    (50.0000, -1.0000, 2.0000, 50.0000, 0.0000, 0.0000, 2.3669),
    (50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0009, 7.1792),
    (50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0010, 7.1792),
    (50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0011, 7.2195),
    (50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0012, 7.2195),
    (50.0000, -0.0010, 2.4900, 50.0000, 0.0009, -2.4900, 4.8045),
    (50.0000, -0.0010, 2.4900, 50.0000, 0.0010, -2.4900, 4.8045),
    (50.0000, -0.0010, 2.4900, 50.0000, 0.0011, -2.4900, 4.7461),
    (50.0000, 2.5000, 0.0000, 50.0000, 0.0000, -2.5000, 4.3065),
    (50.0000, 2.5000, 0.0000, 73.0000, 25.0000, -18.0000, 27.1492),
    (50.0000, 2.5000, 0.0000, 61.0000, -5.0000, 29.0000, 22.8977),
    (50.0000, 2.5000, 0.0000, 56.0000, -27.0000, -3.0000, 31.9030),
    (50.0000, 2.5000, 0.0000, 58.0000, 24.0000, 15.0000, 19.4535),
    (50.0000, 2.5000, 0.0000, 50.0000, 3.1736, 0.5854, 1.0000),
    (50.0000, 2.5000, 0.0000, 50.0000, 3.2972, 0.0000, 1.0000),
    (50.0000, 2.5000, 0.0000, 50.0000, 1.8634, 0.5757, 1.0000),
    (50.0000, 2.5000, 0.0000, 50.0000, 3.2592, 0.3350, 1.0000),
    (60.2574, -34.0099, 36.2677, 60.4626, -34.1751, 39.4387, 1.2644),
    (63.0109, -31.0961, -5.8663, 62.8187, -29.7946, -4.0864, 1.2630),
    (61.2901, 3.7196, -5.3901, 61.4292, 2.2480, -4.9620, 1.8731),
    (35.0831, -44.1164, 3.7933, 35.0232, -40.0716, 1.5901, 1.8645),
    (22.7233, 20.0904, -46.6940, 23.0331, 14.9730, -42.5619, 2.0373),
    (36.4612, 47.8580, 18.3852, 36.2715, 50.5065, 21.2231, 1.4146),
    (90.8027, -2.0831, 1.4410, 91.1528, -1.6435, 0.0447, 1.4441),
    (90.9257, -0.5406, -0.9208, 88.6381, -0.8985, -0.7239, 1.5381),
    (6.7747, -0.2908, -2.4247, 5.8714, -0.0985, -2.2286, 0.6377),
    (2.0776, 0.0795, -1.1350, 0.9033, -0.0636, -0.5514, 0.9082),
])

# Values of the public reference implementations on the top-left 256 x 256 px of shared images
# (uint8 RGB as Pillow reads them), computed once outside the test suite (the references need
# scikit-image and Python-2 integer division, which the project does not carry):
#   UIQM: xahidbuffon/FUnIE-GAN Evaluation/uqim_utils.py at 8f934c834c94e007b00866186b9ee624dc2b7b69,
#         getUIQM(x) and eme(sobel(x_c) * x_c, 10) per channel, run under Python 3 with its two
#         `shape / window_size` written `//` (what Python 2 computed).
#   UCIQE: Amruth-sagar/Shallow-water-Image-Enhancement src/evaluation/uciqe_metric.py at
#          7559496ad4eb760a360bea4f7add6059dc68194f, uciqe(x) (scikit-image 0.26 rgb2lab).
REFERENCE = {
    "lsui_paired/raw/30.jpg": dict(uiqm=0.286183275, uicm=0.047861192, uiconm=0.061892097,
                                   emes=(0.05646564, 0.238448289, 0.405243986), uciqe=1.870460858),
    "lsui_paired/raw/44.jpg": dict(uiqm=2.670927856, uicm=2.577321081, uiconm=0.358107195,
                                   emes=(4.366628254, 4.373525423, 4.097643389), uciqe=5.347734716),
    "lsui_paired/reference/30.jpg": dict(uiqm=1.662043769, uicm=0.041376082, uiconm=0.348615288,
                                         emes=(1.777259896, 1.151768784, 1.361638551),
                                         uciqe=1.474825261),
    "colorchart/calib_1_under.png": dict(uiqm=1.028073297, uicm=3.659684316, uiconm=0.198374992,
                                         emes=(0.823616764, 0.622842799, 0.821547743),
                                         uciqe=5.73620864),
}
#: FUnIE-GAN's UISM weights blue by 0.144; Panetta et al. (and this module) by 0.114.
REFERENCE_LAMBDA_B = 0.144


def test_ciede2000_reproduces_the_34_published_pairs():
    got = m.ciede2000(SHARMA_2005[:, :3], SHARMA_2005[:, 3:6])
    assert got.shape == (34,)
    np.testing.assert_allclose(got, SHARMA_2005[:, 6], atol=1e-4, rtol=0)
    # Symmetric, zero on identical colours, and the pairs that straddle the hue discontinuity
    # (rows 9-12) come out different, as published.
    np.testing.assert_allclose(m.ciede2000(SHARMA_2005[:, 3:6], SHARMA_2005[:, :3]), got, atol=1e-12)
    assert m.ciede2000([50.0, 10.0, -20.0], [50.0, 10.0, -20.0]) == 0.0
    assert got[10] - got[9] > 0.04


def test_srgb_to_lab_anchors():
    lab = m.srgb_to_lab(np.array([[255, 255, 255], [0, 0, 0], [255, 0, 0]], dtype=np.uint8))
    # White: L* 100; a*, b* within 0.005 of 0 (scikit-image's white and matrix rows differ in the
    # 5th digit, and this module keeps its constants).
    np.testing.assert_allclose(lab[0], [100.0, 0.0, 0.0], atol=5e-3)
    np.testing.assert_allclose(lab[1], [0.0, 0.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(lab[2], [53.24, 80.09, 67.20], atol=0.02)  # sRGB red, D65
    np.testing.assert_allclose(m.srgb_to_lab(np.array([65535, 65535, 65535], dtype=np.uint16)),
                               [100.0, 0.0, 0.0], atol=5e-3)


def _strided_con_l(image: np.ndarray) -> float:
    """The reference UCIQE's luminance term: every n-th sorted L* from the top minus from the
    bottom (n = 1 % of the pixels), written here to show the one place the conventions differ."""
    L = m.srgb_to_lab(image)[..., 0].ravel()
    n = int(round(0.01 * L.size))
    s = np.sort(L)
    return float(np.mean(s[::-1][::n]) - np.mean(s[::n]))


@pytest.mark.parametrize("name", sorted(REFERENCE))
def test_uiqm_and_uciqe_match_the_reference_implementations(shared_data, name):
    import mvp_gnc

    if not mvp_gnc.HAVE_IMAGING:  # pragma: no cover
        pytest.skip("mvp_gnc built without OpenCV (no image reader)")
    from mvp_gnc.analysis import read_image

    x = np.ascontiguousarray(read_image(shared_data / "images" / name)[:256, :256])
    ref = REFERENCE[name]
    terms = m.uiqm_terms(x)
    emes = m.uism_channel_emes(x.astype(np.float64))
    np.testing.assert_allclose(emes, ref["emes"], atol=1e-6)
    assert terms.uiconm == pytest.approx(ref["uiconm"], abs=1e-6)
    assert terms.uicm == pytest.approx(ref["uicm"], abs=1e-3)  # alpha-trimmed-mean indexing
    c1, c2, c3 = m.UIQM_WEIGHTS
    same_lambda = terms.uiqm + c2 * (REFERENCE_LAMBDA_B - m.UISM_LAMBDAS[2]) * emes[2]
    assert same_lambda == pytest.approx(ref["uiqm"], abs=1e-3)

    u = m.uciqe_terms(x)
    k1, k2, k3 = m.UCIQE_WEIGHTS
    assert k1 * u.sigma_c + k2 * _strided_con_l(x) + k3 * u.mu_s == pytest.approx(ref["uciqe"], abs=1e-3)
    # Our luminance contrast is the paper's top-1 % minus bottom-1 %: far larger than the strided one.
    assert u.con_l > 10 * _strided_con_l(x)


def test_metrics_rank_a_washed_out_image_below_the_original():
    rng = np.random.default_rng(3)
    scene = rng.uniform(0.0, 1.0, (64, 64, 3))
    scene[:, :32] *= np.array([1.0, 0.3, 0.2])  # a red half
    washed = 0.5 + 0.2 * (scene - 0.5)             # low contrast and colour
    for metric in (m.uciqe, m.uiqm):
        assert metric(scene) > metric(washed) + 0.1


def test_metric_inputs_are_checked():
    with pytest.raises(ValueError, match=r"image = shape \(5, 5\): expected \(height, width, 3\)"):
        m.uciqe(np.zeros((5, 5)))
    with pytest.raises(ValueError, match=r"image = shape \(8, 8, 3\).*>= 10"):
        m.uiqm(np.zeros((8, 8, 3), dtype=np.uint8))
    with pytest.raises(ValueError, match="image = dtype int64"):
        m.srgb_to_lab(np.zeros((4, 4, 3), dtype=np.int64))
    with pytest.raises(ValueError, match=r"lab1 = shape \(2,\)"):
        m.ciede2000(np.zeros(2), np.zeros(3))
