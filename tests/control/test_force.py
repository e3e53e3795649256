"""The IMC force loop (5.6): design, discretisation, the compiled kernel, tracking."""

import math

import control
import numpy as np
import pytest

from activecab.control.force import (Imc, bandwidth_hz, closed_loop, design_imc,
                                     filter_bandwidth_hz, imc_step, new_controller_state)
from activecab.params import default
from activecab.studies.hydraulics import force_loop

P = default("cabin")


def test_filter_bandwidth_formula():
    # third order: omega lambda = sqrt(2^(1/3) - 1); lambda = 0.012 s gives 6.76 Hz
    assert filter_bandwidth_hz(0.012, 3) == pytest.approx(6.76, abs=0.01)
    g = control.tf([1], [0.012, 1]) ** 3
    assert bandwidth_hz(g) == pytest.approx(filter_bandwidth_hz(0.012, 3), rel=1e-5)


def test_nominal_loop_is_the_filter():
    """With the plant equal to the process model the IMC loop is Gp Gc = Gf (sampled)."""
    d = design_imc(P, lam=0.012)
    t = closed_loop(d, P, with_valve=False)
    gf = control.tf([1], [0.012, 1]) ** 3
    for f in (0.5, 2.0, 5.0):
        z = np.exp(2j * math.pi * f * d.ts)
        ratio = complex(np.squeeze(t(z))) / complex(np.squeeze(gf(2j * math.pi * f)))
        assert abs(ratio) == pytest.approx(1.0, abs=0.02)
        assert abs(np.angle(ratio, deg=True)) < 0.6 * 360 * f * d.ts + 0.5  # ~ half a sample


@pytest.mark.parametrize("lam, target", [(None, 15.0), (0.012, 8.1)])
def test_bandwidth_where_the_design_says(lam, target):
    """Default lambda (schema, derived) meets inner_bandwidth_hz = 15 Hz with the valve;
    the printed 0.012 s gives ~8.1 Hz with the valve, ~6.6 Hz on the model alone."""
    d = design_imc(P, lam=lam)
    t = closed_loop(d, P)
    assert np.all(np.abs(t.poles()) < 1.0)
    assert bandwidth_hz(t) == pytest.approx(target, abs=0.15)
    if lam == 0.012:
        assert bandwidth_hz(closed_loop(d, P, with_valve=False)) == pytest.approx(6.6, abs=0.2)


def test_kernel_reproduces_the_linear_loop():
    """imc_step driving the sampled process model gives the response python-control
    computes for Gp_d Gc_d / (1 + Gc_d (Gp_d - Gp_d)) = Gp_d Gc_d."""
    d = design_imc(P)
    s = new_controller_state(d, 1)[0]
    a, b = np.asarray(d.gp_d.A), np.asarray(d.gp_d.B).ravel()
    cm = np.asarray(d.gp_d.C).ravel()
    n = 200
    r = np.full(n, 100.0)          # a 100 N force step (deviation)
    xp = np.zeros(2)
    y_kernel = np.zeros(n)
    u_q = d.packed[Imc.U_Q]
    for k in range(n):
        y_kernel[k] = cm @ xp
        u = imc_step(d.packed, s, r[k], y_kernel[k])
        xp = a @ xp + b * (u - u_q)
    t_ref = closed_loop(d, P, with_valve=False)
    y_ref = control.forced_response(t_ref, T=np.arange(n) * d.ts, U=r).outputs
    np.testing.assert_allclose(y_kernel, y_ref, atol=1e-6 * 100)


def test_command_stays_within_u_max():
    d = design_imc(P)
    s = new_controller_state(d, 1)[0]
    us = [imc_step(d.packed, s, 1e6, 0.0) for _ in range(50)]
    assert max(abs(u) for u in us) <= P.hydraulics.U_max


def test_tracking_on_the_nonlinear_model():
    fl = force_loop(P)
    assert fl.stable
    assert fl.gain_at_bandwidth_nonlinear == pytest.approx(1 / math.sqrt(2), abs=0.07)
    for tr in fl.tracking:
        assert 0.95 < tr.gain < 1.05
        assert -20.0 < tr.phase_deg < 0.0
        assert tr.max_abs_voltage_v < P.hydraulics.U_max


def test_the_force_loops_lambda_is_derived_from_the_bandwidth():
    """Derived, never stored: a sweep over control.inner_bandwidth_hz changes the
    simulated force loop; the fast solution meets the bandwidth on python-control's loop."""
    from activecab.control.force import bandwidth_hz, closed_loop, default_lambda
    from activecab.excitation.signals import sine
    from activecab.params import from_mapping
    from activecab.simulation.cascade import Cascade, Settings

    lam15 = default_lambda(P)
    assert bandwidth_hz(closed_loop(design_imc(P, lam=lam15), P)) == pytest.approx(15.0,
                                                                                    abs=1e-3)
    slow = from_mapping({"control": {"inner_bandwidth_hz": 10.0}})
    lam10 = default_lambda(slow)
    assert lam10 > 1.3 * lam15
    assert bandwidth_hz(closed_loop(design_imc(slow, lam=lam10), slow)) == pytest.approx(
        10.0, abs=1e-3)
    run = Cascade(slow, sine("heave", 0.001, 1.0, 0.1), "active", settings=Settings(settle_s=0.1))
    assert run.imc_design.lam == lam10
    pinned = from_mapping({"control": {"force_loop_lambda": 0.012}})
    assert default_lambda(pinned) == 0.012
