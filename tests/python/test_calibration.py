"""mvp_gnc.calibration: readers, the monotone thrust fit, the curve block, the T200 figures."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

import mvp_gnc  # noqa: E402

if not mvp_gnc.HAVE_CALIBRATION:  # pragma: no cover
    pytest.skip("mvp_gnc built without Ceres (calibration off)", allow_module_level=True)

from mvp_gnc import calibration as cal  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "tests" / "data" / "thrusters"
SHARED = Path(os.environ.get("MVP_SHARED_DATA_DIR", REPO / ".." / "shared" / "data"))
T200_DIR = SHARED / "thrusters"
T200_VOLTS = (10, 12, 14, 16, 18, 20)


def need_shared():
    if not (T200_DIR / "T200_12V.csv").exists():
        pytest.skip(f"shared T200 data absent ({T200_DIR})")


@pytest.fixture(scope="module")
def t12():
    return cal.read_thrust_csv(DATA / "T200_12V.csv")


@pytest.fixture(scope="module")
def fit12(t12):
    return cal.fit_thrust(t12)


# ---- readers ---------------------------------------------------------------------------------

def test_csv_reader_units_and_mapping(t12):
    assert len(t12) == 201
    assert set(t12["voltage_V"]) == {12.0}
    np.testing.assert_allclose(t12["command"], (t12["pwm_us"] - 1500) / 400)
    # kgf -> N: the 1100 µs row is -2.90374478666667 kgf.
    row = t12[t12["pwm_us"] == 1100].iloc[0]
    assert row["force_N"] == pytest.approx(-2.90374478666667 * 9.80665)


def test_units_named_by_user_and_lbf(tmp_path):
    p = tmp_path / "t100.csv"
    p.write_text("pwm_width,thrust_lbs\n1100,-3.89\n1300,-1.0\n1500,0\n1700,1.5\n1900,5.1\n")
    t = cal.read_thrust_csv(p)
    assert t["force_N"].iloc[0] == pytest.approx(-3.89 * 4.4482216152605)
    p2 = tmp_path / "plain.csv"
    p2.write_text("command,force\n-1,-10\n0,0\n1,12\n")
    t2 = cal.read_thrust_csv(p2, force_unit="kgf")
    assert t2["force_N"].iloc[2] == pytest.approx(12 * 9.80665)
    assert math.isnan(t2["pwm_us"].iloc[0])


def bad(path: Path, text: str, **kw):
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ValueError) as e:
        cal.read_thrust_csv(path, **kw)
    return str(e.value)


def test_bad_input_messages(tmp_path):
    p = tmp_path / "x.csv"
    assert "empty file" in bad(p, "")
    assert "no data rows" in bad(p, " PWM (µs), Force (Kg f)\n")
    msg = bad(p, " PWM (µs), RPM\n1500,0\n")
    assert "force column" in msg and "(missing)" in msg
    msg = bad(p, " PWM (µs), Force (Kg f)\n1500,0\n1504,abc\n")
    assert "row 3" in msg and "Force (Kg f)" in msg and "'abc'" in msg and "expected a number" in msg
    msg = bad(p, " PWM (µs), Force (Kg f)\n1500,0\n1504,1\n", force_unit="N")
    assert "force_unit = N" in msg and "kgf" in msg
    msg = bad(p, "pwm,force\n1500,0\n1504,1\n")
    assert "no unit" in msg
    msg = bad(p, " PWM (µs), Force (N)\n1500,0\n", force_unit="stone")
    assert "force_unit = 'stone'" in msg
    msg = bad(p, " PWM (µs), Force (N)\n1100,-3\n1500,0\n1900,3\n",
              mapping=cal.CommandMapping(1000.0, 400.0))
    assert msg.startswith("neutral_us = 1000") and "1100..1900" in msg
    msg = bad(p, "command,force (N)\n-1,-1\n1500,0\n")
    assert "normalised commands in [-1, 1]" in msg


def test_single_point_and_sign_errors():
    with pytest.raises(ValueError, match=r"data = 1 point: expected at least"):
        cal.fit_thrust(cal.table_from_arrays([0.5], [3.0]))
    u = np.linspace(-1, 1, 41)
    with pytest.raises(ValueError, match=r"force_N \(forward\).*sign"):
        cal.fit_thrust(cal.table_from_arrays(u, -10 * u))


def test_fit_options_errors():
    with pytest.raises(ValueError, match=r"options.degree = 16"):
        cal.make_options(degree=16).degree and cal.fit_thrust(
            cal.table_from_arrays(np.linspace(-1, 1, 41), 10 * np.linspace(-1, 1, 41)), degree=16)
    with pytest.raises(ValueError, match="loss = 'l3'"):
        cal.make_options(loss="l3")


# ---- the fit on the shipped T200 12 V data ----------------------------------------------------

def test_fit_12V_meets_figures_and_round_trips(t12, fit12):
    curve = fit12.curve()
    r = cal.curve_figures(curve.force, t12["command"], t12["force_N"], dead_band=curve.dead_band,
                          usable=(curve.min_usable_command, curve.max_usable_command))
    assert r["max_fwd_pct"] <= 1.0 and r["max_rev_pct"] <= 1.0
    assert r["max_rel_pct"] <= 5.0
    assert r["dead_band_err_us"] <= 8.0
    assert r["monotone"]
    # The monomial curve the config carries matches the Bernstein surface.
    u = np.linspace(-1, 1, 2001)
    np.testing.assert_allclose(curve.force(u), fit12.force(u), atol=1e-8)
    assert np.all(np.diff(curve.force(u)) >= 0)
    assert curve.max_usable_command == pytest.approx(1.0, abs=1e-3)
    assert curve.min_usable_command == pytest.approx(-1.0, abs=1e-3)


def test_mvp_polynomial_is_not_monotone():
    c = mvp_gnc.ThrustCurve(list(cal.MVP_T200_POLYNOMIAL))
    assert c.max_usable_command == pytest.approx(0.92, abs=0.01)


def test_two_voltage_surface_writes_loadable_table(tmp_path):
    table = cal.read_thrust_data([DATA / "T200_12V.csv", DATA / "T200_16V.csv"])
    fit = cal.fit_thrust(table, degree=10, degree_voltage=1)
    assert fit.voltage_aware and fit.voltages_V == [12.0, 16.0]
    spec = fit.spec()
    assert [s.voltage_V for s in spec.shapes] == [12.0, 14.0, 16.0]
    out = tmp_path / "curve.yaml"
    cal.write_curve_yaml(out, spec, ["test"])
    # Load it back through the vehicle loader: splice it into the BlueROV2 example.
    vehicle = (REPO / "examples" / "bluerov2_heavy" / "vehicle.yaml")
    v2 = tmp_path / "v.yaml"
    v2.write_bytes(vehicle.read_bytes())
    cal.update_vehicle_thruster(v2, "t1_front_stbd", spec)
    th = mvp_gnc.load_vehicle(str(v2)).thruster("t1_front_stbd")
    curve = th.curve()
    assert curve.voltage_aware
    for v in (12.0, 16.0):
        curve.set_voltage(v)
        u = np.linspace(-1, 1, 401)
        np.testing.assert_allclose(curve.force(u), fit.force(u, v), atol=1e-7)
        assert np.all(np.diff(curve.force(u)) >= 0)
    curve.set_voltage(13.3)  # interpolated slices stay monotone
    assert np.all(np.diff(curve.force(np.linspace(-1, 1, 2001))) >= -1e-12)


def test_in_place_update_keeps_other_bytes(tmp_path, fit12):
    src = REPO / "examples" / "bluerov2_heavy" / "vehicle.yaml"
    v = tmp_path / "vehicle.yaml"
    v.write_bytes(src.read_bytes())
    before = v.read_text()
    new = cal.update_vehicle_thruster(v, "t3_rear_stbd", fit12.spec())
    assert new == v.read_text()
    # One of the eight identical T200 blocks (force fit, voltage, bench current), up to limits_N.
    start = before.index("    thrust_curve:\n      coefficients: [0.06165")
    key = before[start:before.index("    limits_N:", start)]
    # Exactly one (the third) of the eight identical blocks is replaced.
    assert before.count(key) == 8 and new.count(key) == 7
    i = before.index("name: t3_rear_stbd")
    j = before.index(key, i)
    assert new.startswith(before[:j]) and new.endswith(before[j + len(key):])
    vehicle = mvp_gnc.load_vehicle(str(v))
    assert vehicle.thruster("t3_rear_stbd").thrust_curve.shapes[0].forward_pieces == \
        fit12.spec().shapes[0].forward_pieces
    with pytest.raises(ValueError, match="thruster = 'nope'"):
        cal.update_vehicle_thruster(v, "nope", fit12.spec())


def table_figures(table, tf):
    """Figures of the config table (runtime ThrustCurve at set_voltage(V)) at each data voltage."""
    curve = tf.curve()
    rows = []
    for v in tf.voltages_V:
        t = table[table["voltage_V"] == v]
        curve.set_voltage(v)
        r = cal.curve_figures(curve.force, t["command"], t["force_N"], dead_band=curve.dead_band,
                              usable=(curve.min_usable_command, curve.max_usable_command))
        rows.append(dict(voltage_V=v, **r))
    return pd.DataFrame(rows).set_index("voltage_V")


def assert_interpolation_monotone(tf, step=0.1):
    curve = tf.curve()
    u = np.linspace(-1, 1, 4001)
    for v in np.arange(tf.voltages_V[0], tf.voltages_V[-1] + 1e-9, step):
        curve.set_voltage(v)
        assert np.all(np.diff(curve.force(u)) >= -1e-9), f"{v:g} V"
        assert curve.max_usable_command >= 1 - 1e-3 and curve.min_usable_command <= -1 + 1e-3


def test_config_table_12_16V_meets_figures_and_loads(tmp_path):
    """Shipped data (always runs): the table fit-thrust writes, at each data voltage."""
    table = cal.read_thrust_data([DATA / "T200_12V.csv", DATA / "T200_16V.csv"])
    tf = cal.fit_thrust_table(table)
    spec = tf.spec(14.8)
    assert [s.voltage_V for s in spec.shapes] == [12.0, 16.0] and spec.nominal_voltage_V == 14.8
    df = table_figures(table, tf)
    print(df.to_string())
    assert (df["max_fwd_pct"] <= 1.0).all() and (df["max_rev_pct"] <= 1.0).all()
    assert (df["max_rel_pct"] <= 5.0).all() and (df["dead_band_err_us"] <= 8.0).all()
    assert df["monotone"].all()
    assert_interpolation_monotone(tf)
    # The entry at a data voltage is that voltage's own fit (the same curve as fitting it alone,
    # where its certificate needs no extension to the neighbour's dead band).
    alone = cal.fit_thrust(table, voltage_V=16.0).curve()
    c = tf.curve()
    c.set_voltage(16.0)
    u = np.linspace(-1, 1, 801)
    assert np.max(np.abs(c.force(u) - alone.force(u))) <= 0.01 * 51.5
    v2 = tmp_path / "v.yaml"
    v2.write_bytes((REPO / "examples" / "bluerov2_heavy" / "vehicle.yaml").read_bytes())
    cal.update_vehicle_thruster(v2, "t1_front_stbd", spec)
    back = mvp_gnc.load_vehicle(str(v2)).thruster("t1_front_stbd").curve()
    back.set_voltage(12.0)
    c.set_voltage(12.0)
    np.testing.assert_allclose(back.force(u), c.force(u), atol=1e-9)


def test_xlsx_reader_and_t200_config_table_each_voltage():
    need_shared()
    wb = T200_DIR / "T200-Public-Performance-Data-10-20V-September-2019.xlsx"
    xl = cal.read_thrust_xlsx(wb)
    csv = cal.read_thrust_data(sorted(T200_DIR.glob("T200_*V.csv")))
    assert sorted(set(xl["voltage_V"])) == [float(v) for v in T200_VOLTS]
    assert len(xl) == len(csv) == 6 * 201
    for v in T200_VOLTS:
        a = xl[xl["voltage_V"] == v].sort_values("pwm_us")
        b = csv[csv["voltage_V"] == v].sort_values("pwm_us")
        np.testing.assert_allclose(a["force_N"].to_numpy(), b["force_N"].to_numpy(), rtol=1e-12)
    tf = cal.fit_thrust_table(csv)
    assert tf.voltages_V == [float(v) for v in T200_VOLTS]
    df = table_figures(csv, tf)
    print(df.to_string())
    assert df["monotone"].all()
    assert (df["dead_band_err_us"] <= 8.0).all()
    assert (df["max_rel_pct"] <= 5.0).all()
    # The figure, with margin, on every voltage and branch (the one-polynomial fit of
    # before reached 1.18 % on the 18 V reverse branch).
    assert (df["max_fwd_pct"] <= 0.9).all() and (df["max_rev_pct"] <= 0.9).all()
    # 18 V reverse: no polynomial of degree <= 15 (runtime's limit), monotone or not, does better
    # than 0.97 % of full reverse thrust on these data (LP bound, report.polynomial_bound_pct; the
    # 1124 -> 1128 µs step of 1.73 N, three samples' worth of slope): the entry is piecewise and
    # beats that bound.
    from mvp_gnc.calibration import report
    t18 = csv[csv["voltage_V"] == 18.0]
    bound = report.polynomial_bound_pct(t18["command"], t18["force_N"])["rev"]
    assert bound >= 0.95
    assert df.loc[18.0, "max_rev_pct"] < bound - 0.1
    e18 = tf.entries[tf.voltages_V.index(18.0)]
    assert len(e18.fit.reverse.pieces) >= 2
    assert not tf.spec().shapes[tf.voltages_V.index(18.0)].reverse_pieces.empty()
    iso = report.isotonic_bound_pct(t18["command"], t18["force_N"])["rev"]
    assert iso == pytest.approx(100 * 0.5 * (41.012569838296 - 40.879123298692) / 45.015966, rel=1e-6)
    assert_interpolation_monotone(tf, step=0.05)


def test_piecewise_fit_writes_a_block_the_loader_reads(tmp_path):
    """A table with a step one polynomial cannot follow (as the T200 18 V reverse one): the fit
    adds knots, the block is written piecewise, and the vehicle loader reads back the same curve."""
    u = np.linspace(-1, 1, 201)
    f = np.where(u > 0.09, 0.4 + 40 * np.clip((u - 0.09) / 0.91, 0, 1) ** 1.6, 0.0)
    f = np.where(u < -0.08, -(0.3 + 30 * np.clip((-u - 0.08) / 0.92, 0, 1) ** 1.5), f)
    f = f - np.where(u < -0.935, 1.2, 0.0)  # a 1.2 N step (4 % of full thrust) in reverse
    table = cal.table_from_arrays(u, f)
    one = cal.fit_thrust(table, degree=12, max_pieces=1)
    fit = cal.fit_thrust(table, degree=12)
    full = np.max(np.abs(f[u < 0]))

    def worst(x):
        m = u < -0.1
        return float(np.max(np.abs(x.force(u[m]) - f[m]))) / full

    assert worst(one) > 0.012
    assert worst(fit) <= 0.008
    assert len(fit.fit.reverse.pieces) >= 2 and len(fit.fit.forward.pieces) == 1
    spec = fit.spec()
    shape = spec.shapes[0]
    # The forward branch is one Bernstein piece on [base, 1] (the fit's own basis), not monomials.
    assert not shape.forward and len(shape.forward_pieces.bernstein) == 1
    assert list(shape.forward_pieces.knots) == [fit.fit.forward.base, 1.0]
    assert np.all(np.diff(shape.forward_pieces.bernstein[0]) >= 0)
    knots = list(shape.reverse_pieces.knots)
    assert knots[-1] == -1.0 and np.all(np.diff(knots) < 0)
    b = np.concatenate(shape.reverse_pieces.bernstein)
    assert np.all(np.diff(b) <= 0)  # coefficients move away from 0: monotone
    text = cal.format_curve_block(spec, indent=4)
    assert "reverse:\n" in text and "knots: [" in text and "bernstein:" in text
    v2 = tmp_path / "v.yaml"
    v2.write_bytes((REPO / "examples" / "bluerov2_heavy" / "vehicle.yaml").read_bytes())
    cal.update_vehicle_thruster(v2, "t1_front_stbd", spec)
    back = mvp_gnc.load_vehicle(str(v2)).thruster("t1_front_stbd").curve()
    x = np.linspace(-1, 1, 2001)
    np.testing.assert_allclose(back.force(x), fit.curve().force(x), atol=1e-12)
    np.testing.assert_allclose(back.force(x), fit.force(x), atol=1e-9)
    assert np.all(np.diff(back.force(x)) >= 0)
    for target in (-31.0, -25.0, -5.0, 20.0):
        c = back.command(target)
        assert not c.saturated and back.force(c.command) == pytest.approx(target, abs=1e-9)


def test_notebook_runs(tmp_path):
    need_shared()
    nbformat = pytest.importorskip("nbformat")
    pytest.importorskip("nbclient")
    from conftest import notebook_images, run_notebook

    path = REPO / "notebooks" / "fit_t200_thrust_curve.ipynb"
    stored = nbformat.read(path, as_version=4)
    assert len(notebook_images(stored)) >= 2, "store the notebook with its figures (GitHub shows them)"
    nb = run_notebook(path, cwd=tmp_path)  # from another working directory than notebooks/
    assert len(notebook_images(nb)) >= 2  # figures inline, not swallowed by a non-GUI backend


_NUMBER = r"-?\d+\.\d*(?:e[-+]?\d+)?|-?\d+e[-+]?\d+"


def _round_text(text: str, digits: int = 4) -> str:
    """Every decimal number in ``text`` rounded to ``digits`` significant digits."""
    import re
    return re.sub(_NUMBER, lambda m: repr(float(f"{float(m.group()):.{digits - 1}e}")), text)


def _rounded_curve(tmp_path, spec):
    """(curve as written, curve with every stored number rounded to 4 significant digits), both
    loaded through the vehicle loader from a copy of the BlueROV2 example."""
    v = tmp_path / "rounding.yaml"
    v.write_bytes((REPO / "examples" / "bluerov2_heavy" / "vehicle.yaml").read_bytes())
    text = cal.update_vehicle_thruster(v, "t1_front_stbd", spec)
    exact = mvp_gnc.load_vehicle(str(v)).thruster("t1_front_stbd").curve()
    block = cal.format_curve_block(spec, indent=4)
    assert text.count(block) == 1
    v.write_text(text.replace(block, _round_text(block)), encoding="utf-8")
    rounded = mvp_gnc.load_vehicle(str(v)).thruster("t1_front_stbd").curve()
    return exact, rounded


def rounding_shift_pct(exact, rounded, voltages=(math.nan,)) -> float:
    """Largest |F_rounded − F| over 200001 commands in [−1, 1] outside both curves' dead bands, in %
    of full thrust (the larger of |min force| and max force), over the given voltages."""
    u = np.linspace(-1.0, 1.0, 200001)
    worst = 0.0
    for v in voltages:
        if not math.isnan(v):
            exact.set_voltage(v)
            rounded.set_voltage(v)
        fe, fr = exact.force(u), rounded.force(u)
        both = (fe != 0.0) & (fr != 0.0)  # a dead-band edge moved by rounding is not a curve change
        full = max(exact.max_force_N, -exact.min_force_N)
        worst = max(worst, 100.0 * float(np.max(np.abs(fr[both] - fe[both]))) / full)
    return worst


def monomial_rounding_shift_pct(spec) -> float:
    """The same figure for the monomial form the fit wrote before (Σ cᵢ uⁱ per branch, the same
    polynomial expanded), its coefficients rounded to 4 significant digits."""
    from mvp_gnc._core.calibration import bernstein_to_monomial
    shape = spec.shapes[0]
    worst, full = 0.0, 0.0
    for pieces, sign in ((shape.forward_pieces, 1.0), (shape.reverse_pieces, -1.0)):
        assert len(pieces.bernstein) == 1
        k0, k1 = pieces.knots
        mono = np.polynomial.Polynomial(bernstein_to_monomial(pieces.bernstein[0]))
        in_u = mono(np.polynomial.Polynomial([-k0 / (k1 - k0), 1.0 / (k1 - k0)]))
        rounded = np.array([float(f"{c:.3e}") for c in in_u.coef])
        edge = shape.dead_band_max if sign > 0 else shape.dead_band_min
        u = np.linspace(edge, k1, 100001)[1:]
        f = in_u(u)
        full = max(full, float(np.max(np.abs(f))))
        worst = max(worst, float(np.max(np.abs(np.polynomial.polynomial.polyval(u, rounded) - f))))
    return 100.0 * worst / full


def test_rounding_the_written_curve_to_4_digits_moves_it_under_0p1_pct(tmp_path, fit12):
    """The fit writes Bernstein coefficients (forces, N): rounding every stored number of the block
    (coefficients, knots, dead band) to 4 significant digits moves the curve by < 0.1 % of full
    thrust; the same polynomial as monomial coefficients moves far more."""
    spec = fit12.spec()
    exact, rounded = _rounded_curve(tmp_path, spec)
    shift = rounding_shift_pct(exact, rounded)
    print(f"12 V fit: rounding to 4 digits moves the curve by {shift:.4f} % of full thrust "
          f"(monomial form: {monomial_rounding_shift_pct(spec):.3f} %)")
    assert shift < 0.1
    assert monomial_rounding_shift_pct(spec) > 1.0  # what the form replaces could not be rounded
    # The loaded block is the fit itself (the Bernstein form is the fit's basis: no conversion).
    u = np.linspace(-1, 1, 2001)
    np.testing.assert_allclose(exact.force(u), fit12.curve().force(u), atol=1e-12)


def test_rounding_a_voltage_table_and_pieces_to_4_digits(tmp_path):
    """The same bound for a voltage table (every entry and an interpolated voltage) and for a
    piecewise branch."""
    table = cal.read_thrust_data([DATA / "T200_12V.csv", DATA / "T200_16V.csv"])
    fit = cal.fit_thrust(table, degree=10, degree_voltage=1)
    exact, rounded = _rounded_curve(tmp_path, fit.spec())
    shift = rounding_shift_pct(exact, rounded, voltages=(12.0, 13.3, 14.0, 16.0))
    print(f"12/16 V table: {shift:.4f} % of full thrust")
    assert shift < 0.1
    u = np.linspace(-1, 1, 201)
    f = np.where(u > 0.09, 0.4 + 40 * np.clip((u - 0.09) / 0.91, 0, 1) ** 1.6, 0.0)
    f = np.where(u < -0.08, -(0.3 + 30 * np.clip((-u - 0.08) / 0.92, 0, 1) ** 1.5), f)
    f = f - np.where(u < -0.935, 1.2, 0.0)
    pieces = cal.fit_thrust(cal.table_from_arrays(u, f), degree=12)
    assert len(pieces.fit.reverse.pieces) >= 2
    exact, rounded = _rounded_curve(tmp_path, pieces.spec())
    shift = rounding_shift_pct(exact, rounded)
    print(f"piecewise: {shift:.4f} % of full thrust")
    assert shift < 0.1
