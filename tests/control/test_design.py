"""Outer-loop design: the requirements of 4.2.2 are met, the indices agree with an
independent computation from the compiled discrete loop, and S = 1 / (1 + G F)."""

import math

import control
import numpy as np
import pytest

from activecab.control import design as de
from activecab.control.discrete import pid_reset, pid_step
from activecab.params import default

FRAME = default("frame")
CABIN = default("cabin")


@pytest.fixture(scope="module")
def roll():
    return de.design_axis(FRAME, "roll")


def test_requirements_of_4_2_2(roll):
    ix = de.indices(roll)
    assert ix["bandwidth_rad_s"] == pytest.approx(15.0, rel=1e-6)
    assert ix["overshoot_pct"] < 5.0
    assert ix["gain_margin_db"] > 6.0 and ix["phase_margin_deg"] > 25.0
    assert 1.0 < ix["attenuation_up_to_hz"] < 2.5  # thesis: about 1.5 Hz


def test_step_indices_match_a_simulation_of_the_compiled_loop(roll):
    """Step the sPID kernel against the exact ZOH plant k/s^2 and measure the indices."""
    ts = roll.plant_d.dt
    k = float(roll.plant.num[0][0][-1])
    n = 200
    x = np.zeros(2)  # angle, rate
    s = np.zeros(3)
    pid_reset(roll.pid, s, 0.0, 0.0)
    y = np.zeros(n)
    for i in range(n):
        y[i] = x[0]
        u = pid_step(roll.pid, s, 1.0, x[0])
        x = np.array([x[0] + ts * x[1] + 0.5 * ts**2 * k * u, x[1] + ts * k * u])
    info = control.step_info(roll.T_ry, T=np.arange(n) * ts)
    ref = control.step_response(roll.T_ry, T=np.arange(n) * ts).outputs.ravel()
    np.testing.assert_allclose(y, ref, atol=1e-9)
    overshoot = 100 * (y.max() - 1.0)
    assert info["Overshoot"] == pytest.approx(overshoot, abs=1e-6)
    assert de.indices(roll)["overshoot_pct"] == pytest.approx(overshoot, abs=1e-6)
    t10 = np.argmax(y >= 0.1) * ts
    t90 = np.argmax(y >= 0.9) * ts
    assert de.indices(roll)["rise_time_s"] == pytest.approx(t90 - t10, abs=1e-9)


def test_margins_match_python_control_and_a_direct_evaluation(roll):
    ix = de.indices(roll)
    gm, pm, wpc, wgc = control.margin(roll.L)
    assert ix["gain_margin_db"] == pytest.approx(20 * math.log10(gm))
    assert ix["phase_margin_deg"] == pytest.approx(pm)
    # independently: evaluate G_zoh(z) * C(z) from the formulas, at python-control's
    # crossover frequencies
    ts = roll.plant_d.dt
    k = float(roll.plant.num[0][0][-1])
    kp, ki, kd, tf = roll.pid[:4]

    def loop(w):
        z = np.exp(1j * w * ts)
        g = k * ts**2 * (z + 1) / (2 * (z - 1) ** 2)           # ZOH of k/s^2
        s = (1 - 1 / z) / ts                                   # backward Euler
        return g * (kp + ki / s + kd * s / (tf * s + 1))

    assert abs(loop(wgc)) == pytest.approx(1.0, rel=1e-6)
    assert 180 + math.degrees(np.angle(loop(wgc))) == pytest.approx(pm, abs=1e-4)
    assert 1 / abs(loop(wpc)) == pytest.approx(gm, rel=1e-6)


def test_sensitivity_is_one_over_one_plus_gf(roll):
    w, s_mag, t_mag = de.sensitivity_response(roll, [0.5, 5.0, 9.0, 30.0, 100.0])
    ts = roll.plant_d.dt
    z = np.exp(1j * np.asarray(w) * ts)
    L = np.array([complex(roll.plant_d(x)) * complex(roll.C_y(x)) for x in z])
    np.testing.assert_allclose(s_mag, np.abs(1 / (1 + L)), rtol=1e-9)
    np.testing.assert_allclose(t_mag, np.abs(L / (1 + L)), rtol=1e-9)
    # S + T = 1 (2.5)
    S = np.array([complex(roll.S(x)) for x in z])
    T = np.array([complex(roll.T(x)) for x in z])
    np.testing.assert_allclose(S + T, 1.0, atol=1e-9)


def test_bandwidth_agrees_with_python_control_on_continuous_systems():
    G = control.tf([1.0], [0.1, 1.0]) * control.tf([400.0], [1.0, 28.0, 400.0])
    assert de.bandwidth(G) == pytest.approx(float(control.bandwidth(G)), rel=1e-4)


@pytest.mark.parametrize("axis", ["roll", "pitch"])
def test_cabin_is_open_loop_unstable_and_stabilised_with_margin(axis):
    """Gravity's tipping stiffness m g h_cab exceeds the bushings': without feedback
    linearisation the loop must still be stable, with margin."""
    d = de.design_axis(CABIN, axis)
    rob = de.robustness(CABIN, d, "open_loop")
    assert rob["open_loop_unstable_poles"] == 1
    assert rob["max_pole_abs"] < 0.95
    assert rob["gain_margin_db"] > 6.0 and rob["gain_reduction_margin_db"] < -6.0
    assert rob["phase_margin_deg"] > 25.0
