"""Spool dynamics of eq. 5.6: analytic step responses, saturation, travel limit."""

import math

import numpy as np
import pytest

from activecab.hydraulics.valve import clamp_spool, valve_rhs, valve_tf
from activecab.params import default
from activecab.params.flat import Hyd, hydraulics_array

P = default("cabin")


def _simulate(h, u, t_end, dt=1e-6):
    xv, xvd = 0.0, 0.0
    n = int(round(t_end / dt))
    for _ in range(n):  # RK4 on the (smooth) linear spool model
        k1 = valve_rhs(xv, xvd, u, h)
        k2 = valve_rhs(xv + 0.5 * dt * k1[0], xvd + 0.5 * dt * k1[1], u, h)
        k3 = valve_rhs(xv + 0.5 * dt * k2[0], xvd + 0.5 * dt * k2[1], u, h)
        k4 = valve_rhs(xv + dt * k3[0], xvd + dt * k3[1], u, h)
        xv += dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        xvd += dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        xv, xvd = clamp_spool(xv, xvd, h)
    return xv, n * dt


def test_second_order_critically_damped_step():
    h = hydraulics_array(P)
    w, k = h[Hyd.OMEGA_V], h[Hyd.K_V]
    xv, t = _simulate(h, 2.0, 0.004, dt=2e-6)
    assert xv == pytest.approx(k * 2.0 * (1 - (1 + w * t) * math.exp(-w * t)), rel=1e-6)


def test_first_order_step_uses_70hz_time_constant():
    p = P.model_copy(update={"hydraulics": P.hydraulics.model_copy(update={"valve_order": 1})})
    h = hydraulics_array(p)
    tau = 1 / (2 * math.pi * 70.0)
    assert h[Hyd.TAU_V] == pytest.approx(tau)
    xv, t = _simulate(h, 1.0, tau, dt=2e-6)
    assert xv == pytest.approx(h[Hyd.K_V] * (1 - math.exp(-t / tau)), rel=1e-6)


def test_command_saturates_at_u_max_and_spool_at_x_vmax():
    h = hydraulics_array(P)
    assert _simulate(h, 50.0, 0.05, dt=1e-5)[0] == pytest.approx(P.hydraulics.x_v_max, rel=1e-6)
    xv, xvd = clamp_spool(2 * h[Hyd.X_VMAX], 1.0, h)
    assert (xv, xvd) == (h[Hyd.X_VMAX], 0.0)


def test_transfer_function_dc_gain_and_corner():
    g = valve_tf(P)
    assert float(np.real(g(0))) == pytest.approx(P.hydraulics.K_v)
    g1 = valve_tf(P, order=1, unit_gain=True)
    assert abs(complex(g1(2j * math.pi * 70.0))) == pytest.approx(1 / math.sqrt(2), rel=1e-9)


@pytest.mark.parametrize("order", [1, 2])
def test_exact_spool_step_matches_the_ode(order):
    """valve_advance over 1 ms equals a fine RK4 integration of valve_rhs."""
    from activecab.hydraulics.valve import valve_advance, valve_rhs, valve_step_matrices
    from activecab.params import from_mapping
    from activecab.params.flat import hydraulics_array
    h = hydraulics_array(from_mapping({"hydraulics": {"valve_order": order}}))
    dt, u = 1e-3, 3.0
    step = valve_step_matrices(h, dt)
    xv, xvd = 1e-3, (0.2 if order == 2 else 0.0)
    exact = valve_advance(xv, xvd, u, step, h)
    y = np.array([xv, xvd])
    n = 2000
    for _ in range(n):
        def f(s):
            return np.array(valve_rhs(s[0], s[1], u, h))
        k1 = f(y); k2 = f(y + dt / n / 2 * k1); k3 = f(y + dt / n / 2 * k2); k4 = f(y + dt / n * k3)
        y = y + dt / n / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert exact[0] == pytest.approx(y[0], rel=1e-9, abs=1e-12)
    assert exact[1] == pytest.approx(y[1], rel=1e-7, abs=1e-9)
