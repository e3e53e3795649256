"""ISO 2631-1 weightings and metrics against the standards' tables and known signals."""

import math

import control
import numpy as np
import pytest
from comfort_reference_tables import (
    ISO2631_TABLE3,
    ISO2631_TABLE3_WF,
    ISO2631_TABLE4,
    ISO8041_ANNEX_B,
    ISO8041_TOLERANCE,
    ISO8041_TRANSITIONS,
    NOMINAL,
    WF_NOMINAL,
)
from hypothesis import given
from hypothesis import strategies as st
from scipy import integrate

from activecab.comfort import iso2631 as w
from activecab.errors import InputError

NAMES = ("Wk", "Wd", "Wc", "We", "Wf")


def _annex_b(name):
    n0, values = ISO8041_ANNEX_B[name]
    n = np.arange(n0, n0 + len(values))
    return 10.0 ** (n / 10.0), np.array(values)


# ---- analog weighting against the printed tables ----------------------------------------

@pytest.mark.parametrize("name", ["Wk", "Wd", "Wc", "We"])
def test_analog_matches_iso2631_tables_3_and_4(name):
    table = {**ISO2631_TABLE3, **ISO2631_TABLE4}[name]
    f, ref = np.array(NOMINAL), np.array(table) / 1000.0
    dev = np.abs(np.abs(w.analog_response(name, f)) / ref - 1.0)
    if name == "Wd":
        # Table 3 prints 212 at 10 Hz; the Annex A formula and ISO 8041-1 Table B.3
        # (0.2017 at 10 Hz) give 202: a misprint in the table, 5 %, still inside the
        # ISO 8041 tolerance (+12 %/-11 %) of that band
        i = NOMINAL.index(10.0)
        assert dev[i] == pytest.approx(0.0486, abs=0.001)
        dev[i] = 0.0
    # three printed figures at nominal (not exact) band frequencies
    assert dev.max() < 0.005


def test_analog_wf_matches_iso2631_table_3():
    f, ref = np.array(WF_NOMINAL), np.array(ISO2631_TABLE3_WF) / 1000.0
    h = np.abs(w.analog_response("Wf", f))
    # two printed figures at the smallest entries: half a unit of the last printed digit
    last_digit = 10.0 ** (np.floor(np.log10(ref)) - 2)
    last_digit[ref < 0.001] *= 10.0
    assert np.all(np.abs(h - ref) <= 0.5 * last_digit + 0.005 * ref)


@pytest.mark.parametrize("name", NAMES)
def test_analog_matches_iso8041_annex_b(name):
    f, ref = _annex_b(name)
    dev = np.abs(np.abs(w.analog_response(name, f)) / ref - 1.0)
    assert dev.max() < 6e-4  # four significant figures


@pytest.mark.parametrize("name", NAMES)
def test_python_control_tf_equals_sections(name):
    f = np.geomspace(0.01, 300, 50)
    tf = w.weighting_tf(name)
    h_tf = np.array([complex(tf(2j * math.pi * fi)) for fi in f])
    np.testing.assert_allclose(h_tf, w.analog_response(name, f), rtol=1e-9)
    assert isinstance(tf, control.TransferFunction)


# ---- digital against analog --------------------------------------------------------------

@pytest.mark.parametrize("name", ["Wk", "Wd", "Wc", "We"])
@pytest.mark.parametrize("fs, method, bound", [
    (200, "matched", 0.04), (250, "matched", 0.04), (400, "matched", 0.014),
    (500, "matched", 0.007), (1000, "matched", 0.0005), (2000, "matched", 0.0005),
    (500, "bilinear", 0.06), (1000, "bilinear", 0.015), (2000, "bilinear", 0.004)])
def test_digital_close_to_analog_0p5_to_80hz(name, fs, method, bound):
    f = np.geomspace(0.5, 80.0, 300)
    hd = w.digital_response(w.weighting_sos(name, fs, method), f, fs)
    ha = w.analog_response(name, f)
    assert np.max(np.abs(np.abs(hd) / np.abs(ha) - 1.0)) < bound


@pytest.mark.parametrize("fs", [200, 500, 1000])
def test_digital_wf_close_to_analog(fs):
    f = np.geomspace(0.02, 4.0, 200)
    hd = w.digital_response(w.weighting_sos("Wf", fs), f, fs)
    assert np.max(np.abs(np.abs(hd) / np.abs(w.analog_response("Wf", f)) - 1.0)) < 1e-3


def _region(f, ft):
    """ISO 8041-1 Table 5 region: 0 f <= ft1, 1 (ft1, ft2), 2 [ft2, ft3], 3 (ft3, ft4),
    4 f >= ft4 (with a relative slack for the transition frequencies themselves)."""
    eps = 1e-9
    if f <= ft[0] * (1 + eps):
        return 0
    if f < ft[1] * (1 - eps):
        return 1
    if f <= ft[2] * (1 + eps):
        return 2
    if f < ft[3] * (1 - eps):
        return 3
    return 4


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("fs", [200, 500, 1000])
def test_digital_inside_iso8041_tolerances(name, fs):
    f, ref = _annex_b(name)
    keep = f < 0.45 * fs
    f, ref = f[keep], ref[keep]
    h = np.abs(w.digital_response(w.weighting_sos(name, fs), f, fs))
    region = np.array([_region(fi, ISO8041_TRANSITIONS[name]) for fi in f])
    upper = np.array([ISO8041_TOLERANCE[i][0] for i in region])
    lower = np.array([ISO8041_TOLERANCE[i][1] for i in region])
    assert np.all(h <= ref * (1 + upper)) and np.all(h >= ref * (1 - lower))
    # and in fact far tighter than the tolerance in the band of interest
    band = (f >= 0.5) & (f <= 80.0) if name != "Wf" else f <= 4.0
    assert np.max(np.abs(h[band] / ref[band] - 1.0)) < 0.04


def test_digital_sections_are_stable():
    for name in NAMES:
        for fs in (200, 1000):
            for row in w.weighting_sos(name, fs):
                assert np.all(np.abs(np.roots(row[3:])) < 1.0)


def test_bilinear_refuses_a_corner_at_nyquist():
    with pytest.raises(InputError, match="matched"):
        w.weighting_sos("Wk", 200, "bilinear")


def test_bad_names_and_rates_are_input_errors():
    with pytest.raises(InputError):
        w.weighting_sos("Wz", 500)
    with pytest.raises(InputError):
        w.weighting_sos("Wk", -1.0)
    with pytest.raises(InputError):
        w.weighting_sos("Wk", 500, "impulse")


# ---- known signals through the digital weighting ---------------------------------------

TABLE_FREQS = (0.5, 1.0, 2.0, 4.0, 6.3, 8.0, 12.5, 16.0, 31.5, 63.0)


@given(name=st.sampled_from(["Wk", "Wd", "We"]), f=st.sampled_from(TABLE_FREQS),
       amp=st.floats(0.01, 10.0), fs=st.sampled_from([200, 500, 1000]))
def test_sine_gives_amplitude_over_sqrt2_times_weighting(name, f, amp, fs):
    periods = max(20, int(math.ceil(10.0 * f)))
    settle = 8.0 + 10.0 / f  # the 0.4 Hz high-pass transient
    t = np.arange(0.0, settle + periods / f, 1.0 / fs)
    y = w.weight(amp * np.sin(2 * np.pi * f * t), fs, name)
    tail = y[t >= settle]
    tail = tail[: int(round(periods * fs / f)) // 1]
    expect = amp / math.sqrt(2.0) * abs(w.analog_response(name, f))
    tol = 0.04 if fs == 200 else 0.01
    assert w.rms(tail) == pytest.approx(expect, rel=tol)


def test_sine_at_table_values():
    # the published factor itself: a 1 m/s^2 sine at 6.3 Hz through Wk reads 1.054/sqrt 2
    fs, f = 500, 6.3
    t = np.arange(0.0, 40.0, 1.0 / fs)
    y = w.weight(np.sin(2 * np.pi * f * t), fs, "Wk")[t >= 10.0]
    y = y[: int(round(63 * fs / f * 4))]
    assert w.rms(y) == pytest.approx(1.054 / math.sqrt(2.0), rel=0.004)


@given(name=st.sampled_from(NAMES), c=st.floats(-20.0, 20.0),
       fs=st.sampled_from([200, 500]))
def test_constant_gives_zero(name, c, fs):
    y = w.weight(np.full(4 * fs, c), fs, name)
    assert np.max(np.abs(y)) <= 1e-9 * max(1.0, abs(c))


def test_constant_step_decays_after_high_pass():
    fs = 500
    x = np.concatenate([np.zeros(fs), np.ones(40 * fs)])
    y = w.weight(x, fs, "Wk")
    assert np.max(np.abs(y[-5 * fs:])) < 1e-3 * np.max(np.abs(y))


@pytest.mark.parametrize("name", ["Wk", "Wd", "We"])
def test_white_noise_gives_integral_of_w_squared(name):
    fs, sigma = 500, 1.0
    rng = np.random.default_rng(2631)
    x = rng.normal(0.0, sigma, 300 * fs)
    y = w.weight(x, fs, name)[10 * fs:]
    # one-sided PSD of the noise: 2 sigma^2 / fs on 0..fs/2
    val, _ = integrate.quad(lambda f: abs(w.analog_response(name, f)) ** 2, 0.0, fs / 2,
                            points=[0.4, 1.0, 2.0, 12.5, 100.0], limit=200)
    expect = math.sqrt(2.0 * sigma**2 / fs * val)
    assert w.rms(y) == pytest.approx(expect, rel=0.02)


def test_all_axes_at_once_equals_each_axis():
    fs = 500
    rng = np.random.default_rng(1)
    x = rng.normal(size=(3, 2000))
    both = w.weight(x, fs, "Wd", axis=1)
    for i in range(3):
        np.testing.assert_allclose(both[i], w.weight(x[i], fs, "Wd"), rtol=1e-12,
                                   atol=1e-14)
    np.testing.assert_allclose(w.weight(x.T, fs, "Wd", axis=0), both.T, rtol=1e-12,
                               atol=1e-14)


# ---- metrics -----------------------------------------------------------------------------

@given(amp=st.floats(0.01, 5.0), f=st.floats(0.5, 20.0), periods=st.integers(5, 60))
def test_vdv_of_a_sine_has_its_closed_form(amp, f, periods):
    fs = 2000.0
    t = np.arange(int(round(periods * fs / f))) / fs
    duration = t.size / fs
    x = amp * np.sin(2 * np.pi * f * t)
    # integral of sin^4 over whole periods is 3T/8
    assert w.vdv(x, fs) == pytest.approx(amp * (3.0 * duration / 8.0) ** 0.25, rel=2e-3)


@given(amp=st.floats(0.01, 5.0), f=st.floats(1.0, 20.0))
def test_sine_crest_factor_and_mtvv(amp, f):
    fs = 2000.0
    t = np.arange(int(round(round(10 * f) / f * fs))) / fs  # whole periods
    x = amp * np.sin(2 * np.pi * f * t)
    assert w.crest_factor(x) == pytest.approx(math.sqrt(2.0), rel=2e-3)
    # the 1 s window of a steady sine: mean of sin^2 over tau is at most
    # 1/2 + |sin(w tau)| / (2 w tau)
    om = 2 * np.pi * f
    expect = amp * math.sqrt(0.5 + abs(math.sin(om * 1.0)) / (2 * om * 1.0))
    assert w.mtvv(x, fs) == pytest.approx(expect, rel=1e-3)


def test_running_rms_linear_and_exponential_of_a_burst():
    fs, tau = 1000.0, 1.0
    x = np.concatenate([np.zeros(1000), np.full(3000, 2.0), np.zeros(5000)])
    lin = w.running_rms(x, fs, tau, "linear")
    exp = w.running_rms(x, fs, tau, "exponential")
    assert lin.max() == pytest.approx(2.0, rel=1e-9)
    # one second after the end of the burst the linear window is empty
    assert lin[4000 + 1000] == pytest.approx(0.0, abs=1e-9)
    # exponential: rises as 2 sqrt(1 - e^(-t/tau)); decays as e^(-t/(2 tau))
    assert exp[3999] == pytest.approx(2.0 * math.sqrt(1 - math.exp(-3.0)), rel=2e-3)
    assert exp[3999 + 1000] / exp[3999] == pytest.approx(math.exp(-0.5), rel=2e-3)
    with pytest.raises(InputError):
        w.running_rms(x, fs, 1.0, "peak")


def test_vibration_total_value_and_factors():
    aw = {"x": 0.3, "y": 0.4, "z": 1.2}
    assert w.vibration_total_value(aw, w.K_HEALTH) == pytest.approx(
        math.sqrt((1.4 * 0.3) ** 2 + (1.4 * 0.4) ** 2 + 1.2**2))
    rot = {"rx": 1.0, "ry": 1.0, "rz": 1.0}
    assert w.vibration_total_value(rot, w.K_COMFORT) == pytest.approx(
        math.sqrt(0.63**2 + 0.4**2 + 0.2**2))
    with pytest.raises(InputError):
        w.vibration_total_value({"q": 1.0}, w.K_HEALTH)
