"""Settings structs bound from their C++ field lists (bindings/cpp/field_binding.hpp): keyword
construction with the C++ defaults, typed errors naming the field, equality and repr over the fields."""

import pytest

import mvp_gnc


def test_reading_calibration_keywords_defaults_equality_repr():
    c = mvp_gnc.ReadingCalibration()
    assert (c.scale_factor, c.zero_offset_m, c.time_offset_s) == (1.0, 0.0, 0.0) and c.is_default()
    d = mvp_gnc.ReadingCalibration(scale_factor=1.01, time_offset_s=0.15)
    assert (d.scale_factor, d.zero_offset_m, d.time_offset_s) == (1.01, 0.0, 0.15)
    assert not d.is_default() and d != c
    assert d == mvp_gnc.ReadingCalibration(time_offset_s=0.15, scale_factor=1.01)
    assert repr(d) == ("ReadingCalibration(scale_factor=1.01, zero_offset_m=0, time_offset_s=0.15, "
                       "gyro_bias_rad_s=[0, 0, 0], accel_bias_m_s2=[0, 0, 0])")
    d.zero_offset_m = -0.2
    assert d.zero_offset_m == -0.2
    assert "in [0.5, 1.5]" in mvp_gnc.ReadingCalibration.scale_factor.__doc__


def test_unknown_keyword_and_wrong_type_name_the_field():
    with pytest.raises(ValueError, match=r"scale = 1\.1: unknown keyword of ReadingCalibration \(expected one of: "
                                         r"scale_factor, zero_offset_m, time_offset_s, gyro_bias_rad_s, "
                                         r"accel_bias_m_s2\)"):
        mvp_gnc.ReadingCalibration(scale=1.1)
    with pytest.raises(ValueError, match=r"^scale_factor = 'fast'"):
        mvp_gnc.ReadingCalibration(scale_factor="fast")
    with pytest.raises(ValueError, match=r"^angle = 'yes'"):
        mvp_gnc.PidSettings(angle="yes")


def test_pid_and_controller_settings_share_the_loop_fields_and_their_checks():
    p, c = mvp_gnc.PidSettings(), mvp_gnc.ControllerSettings()
    for name in ("derivative_filter_s", "back_calculation_gain", "anti_windup", "max_dt_s"):
        assert getattr(p, name) == getattr(c, name), name
    assert (p.derivative_filter_s, p.back_calculation_gain, p.max_dt_s, p.angle) == (0.05, 1.0, 1.0, False)
    assert (c.restoring_feedforward, c.bumpless_transfer) == (False, True)
    with pytest.raises(mvp_gnc.ConfigError, match=r"settings\.derivative_filter_s = -1: must be finite and >= 0 \(s\)"):
        mvp_gnc.PidSettings(derivative_filter_s=-1.0)
    with pytest.raises(mvp_gnc.ConfigError, match=r"settings\.max_dt_s = 0: must be finite and > 0 \(s\)"):
        mvp_gnc.ControllerSettings(max_dt_s=0.0)
    assert mvp_gnc.ControllerSettings(max_dt_s=2.0) == mvp_gnc.ControllerSettings(max_dt_s=2.0)
    assert mvp_gnc.ControllerSettings(max_dt_s=2.0) != c


def test_pid_gains_from_keywords_and_from_a_vehicle():
    g = mvp_gnc.PidGains(p=2.0, i=0.5)
    assert (g.p, g.i, g.d, g.integral_limit, g.output_limit) == (2.0, 0.5, 0.0, float("inf"), float("inf"))
    pid = mvp_gnc.Pid(g)
    assert pid.gains == g and pid.step(1.0, 0.0, 0.1).output == 2.0
    assert repr(g) == "PidGains(p=2, i=0.5, d=0, integral_limit=inf, output_limit=inf)"
