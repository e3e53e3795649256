"""Pressure build-up (continuity), the pressure floor and the end stops (5.1, 5.7-5.8,
figs. 5.6-5.8)."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from activecab.hydraulics.cylinder import (chamber_volumes, end_stop, pressure_rates,
                                           working_volumes)
from activecab.hydraulics.single import One, load_array, new_work, ros2_step
from activecab.params import default
from activecab.params.flat import Cyl, cylinder_array, hydraulics_array
from activecab.studies.hydraulics import end_stop_response

P = default("cabin")
NO_LEAK = P.model_copy(update={"hydraulics": P.hydraulics.model_copy(
    update={"C_L": 0.0, "viscous_friction": 0.0})})


def test_continuity_prescribed_motion_matches_bulk_modulus():
    """Valve closed, no leakage: P = P0 - beta ln(V / V0) in each chamber, exactly."""
    c = cylinder_array(NO_LEAK)
    x0, amp, w = 0.1, 0.001, 2 * math.pi * 3.0

    def f(t, p):
        x = x0 + amp * math.sin(w * t)
        xdot = amp * w * math.cos(w * t)
        return pressure_rates(x, xdot, p[0], p[1], 0.0, 0.0, 0.0, c)

    p0 = np.array([1.5e7, 1.5e7])
    t = np.linspace(0, 0.5, 200)
    sol = solve_ivp(f, (0, 0.5), p0, t_eval=t, rtol=1e-11, atol=1e-3)
    va0, vb0 = chamber_volumes(x0, c)
    va, vb = chamber_volumes(x0 + amp * np.sin(w * t), c)
    beta = c[Cyl.BETA]
    np.testing.assert_allclose(sol.y[0], p0[0] - beta * np.log(va / va0), rtol=1e-7)
    np.testing.assert_allclose(sol.y[1], p0[1] - beta * np.log(vb / vb0), rtol=1e-7)


def test_continuity_along_the_integrated_plant():
    """The full one-cylinder plant (ROS2) with the valve closed: the pressures stay on the
    bulk-modulus curves of the piston position while the oil column oscillates."""
    c, h = cylinder_array(NO_LEAK), hydraulics_array(NO_LEAK)
    m = 500.0
    y = np.zeros(One.SIZE)
    y[One.X], y[One.V], y[One.PA], y[One.PB] = 0.1, 0.05, 1.0e7, 1.0e7
    load = load_array(m, y[One.PA] * c[Cyl.A_A] - y[One.PB] * c[Cyl.A_B])
    va0, vb0 = chamber_volumes(0.1, c)
    w = new_work()
    xs = []
    for _ in range(2000):
        ros2_step(y, 0.0, 2e-5, c, h, load, w)
        va, vb = chamber_volumes(y[One.X], c)
        assert y[One.PA] == pytest.approx(1e7 - c[Cyl.BETA] * math.log(va / va0), rel=1e-6)
        assert y[One.PB] == pytest.approx(1e7 - c[Cyl.BETA] * math.log(vb / vb0), rel=1e-6)
        xs.append(y[One.X])
    assert np.ptp(xs) > 1e-4  # it did oscillate


def test_case_two_volumes_are_the_largest_and_constant():
    p2 = P.model_copy(update={"hydraulics": P.hydraulics.model_copy(update={"volume_case": 2})})
    c2, c1 = cylinder_array(p2), cylinder_array(P)
    assert working_volumes(0.03, c2) == working_volumes(0.17, c2)
    va_max = chamber_volumes(P.geometry.stroke, c1)[0]
    vb_max = chamber_volumes(0.0, c1)[1]
    assert working_volumes(0.1, c2) == pytest.approx((va_max, vb_max))


def test_pressure_floor_holds_a_chamber_under_tension():
    c = cylinder_array(P)
    floor = c[Cyl.P_FLOOR]
    dpa, dpb = pressure_rates(0.1, 1.0, floor, floor, 0.0, 0.0, 0.0, c)
    assert dpa == 0.0 and dpb > 0.0


def test_end_stop_logic():
    c = cylinder_array(P)
    s = c[Cyl.STROKE]
    assert end_stop(s, 0.3, 2.0, c) == (0.0, 0.0)
    assert end_stop(s, 0.0, -2.0, c) == (0.0, -2.0)     # leaves at once
    assert end_stop(0.0, -0.1, -5.0, c) == (0.0, 0.0)
    assert end_stop(0.05, -0.1, -5.0, c) == (-0.1, -5.0)


def test_end_stops_hold_without_overshoot_or_windup():
    r = end_stop_response(P)
    x = r.run.data["x"]
    assert r.max_overshoot_m == 0.0
    assert np.max(x) == pytest.approx(P.geometry.stroke)   # it reached the stop
    assert r.v_at_stop_max == 0.0
    # it leaves the stop once the reversed valve has turned the net force (spool + oil
    # column, a few ms), not after paying back an integrated velocity
    assert r.leave_delay_s < 0.03
    assert np.all(np.isfinite(r.run.data["pa"]))
    assert np.max(r.run.data["pa"]) < 1.01 * P.hydraulics.P_s
