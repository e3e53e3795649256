"""Backward-Euler PID and filters: the compiled state updates realise exactly the
python-control transfer functions, and those are backward Euler of the continuous ones."""

import math

import control
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from activecab.control import discrete as d

TS = 0.02


@pytest.mark.filterwarnings("ignore::scipy.signal.BadCoefficients")  # kp = ki = kd = 0 cases
@given(st.floats(0, 5e4), st.floats(0, 1e5), st.floats(0, 5e3), st.floats(0.001, 0.1),
       st.floats(0, 1), st.floats(0, 1))
def test_pid_step_equals_its_transfer_functions(kp, ki, kd, tf, b, c):
    coef = d.pid_coefficients(kp, ki, kd, tf, TS, b=b, c=c)
    s = d.new_state(coef)
    rng = np.random.default_rng(3)
    r, y = rng.normal(size=60), rng.normal(size=60)
    u = np.array([d.pid_step(coef, s, r[k], y[k]) for k in range(60)])
    t = np.arange(60) * TS
    ur = control.forced_response(d.pid_tf(coef, "reference"), t, r).outputs
    uy = control.forced_response(d.pid_tf(coef, "feedback"), t, y).outputs
    np.testing.assert_allclose(u, ur - uy, atol=1e-9 * (1 + kp + ki + kd / tf))


def test_backward_euler_maps_s_to_one_minus_inverse_z_over_ts():
    G = control.tf([2.0, 3.0], [0.5, 1.0, 4.0])
    Gd = d.backward_euler(G.num[0][0], G.den[0][0], TS)
    for w in (0.3, 3.0, 30.0):
        z = np.exp(1j * w * TS)
        s = (1 - 1 / z) / TS
        assert complex(Gd(z)) == pytest.approx(complex(G(s)), rel=1e-12)


def test_integrator_and_filtered_derivative_responses():
    # PID with ki only: a unit error ramps by ki ts per sample (backward Euler: first
    # sample already integrated)
    coef = d.pid_coefficients(0.0, 10.0, 0.0, 0.01, TS)
    s = d.new_state(coef)
    out = [d.pid_step(coef, s, 1.0, 0.0) for _ in range(5)]
    np.testing.assert_allclose(out, 10.0 * TS * np.arange(1, 6))
    # derivative part on a unit step of the measurement: -kd/(tf+ts), then decays by
    # tf/(tf+ts) per sample
    coef = d.pid_coefficients(0.0, 0.0, 2.0, 0.03, TS, c=0.0)
    s = d.new_state(coef)
    out = np.array([d.pid_step(coef, s, 0.0, 1.0) for _ in range(4)])
    a = 0.03 / (0.03 + TS)
    np.testing.assert_allclose(out, -2.0 / (0.03 + TS) * a ** np.arange(4))


@pytest.mark.parametrize("coef", [d.lowpass(1.4, TS), d.highpass(0.3, TS),
                                  d.bandpass(0.3, 8.0, TS, order_hp=2),
                                  d.heave_reference_filter(0.3, 8.0, TS)])
def test_chain_step_equals_its_transfer_function(coef):
    s = d.new_state(coef)
    u = np.random.default_rng(7).normal(size=80)
    y = np.array([d.chain_step(coef, s, x) for x in u])
    ref = control.forced_response(d.chain_tf(coef), np.arange(80) * TS, u).outputs
    np.testing.assert_allclose(y, ref, atol=1e-12)


def test_lowpass_corner_and_dc_gain():
    coef = d.lowpass(1.0, TS)
    G = d.chain_tf(coef)
    assert float(G.dcgain()) == pytest.approx(1.0)
    Gc = d.chain_continuous(coef)
    assert abs(complex(Gc(2j * math.pi))) == pytest.approx(1 / math.sqrt(2))


def test_heave_reference_filter_is_bandpass_over_s_squared():
    f_hp, f_lp = 0.3, 8.0
    G = d.chain_continuous(d.heave_reference_filter(f_hp, f_lp, TS))
    B = d.chain_continuous(d.bandpass(f_hp, f_lp, TS, order_hp=2))
    for w in (0.5, 5.0, 50.0):
        assert complex(G(1j * w)) == pytest.approx(complex(B(1j * w)) / (1j * w) ** 2)
    # steady state for a constant acceleration is finite (no drift)
    s = d.new_state(d.heave_reference_filter(f_hp, f_lp, TS))
    coef = d.heave_reference_filter(f_hp, f_lp, TS)
    for _ in range(5000):
        y = d.chain_step(coef, s, 1.0)
    tau = 1 / (2 * math.pi * f_hp)
    assert y == pytest.approx(tau**2, rel=1e-6)
