"""Valve closed (3.10.1, fig. 3.5): the upper frame follows the lower frame."""

import math

import numpy as np
import pytest

from activecab.excitation.signals import sine
from activecab.hydraulics.locked import (holding_pressures, oil_column_stiffness,
                                         sealed_pressures, valve_closed_force)
from activecab.params import default, from_mapping
from activecab.params.flat import cylinder_array
from activecab.studies.valve_closed import valve_closed_response


@pytest.mark.parametrize("config", ["frame", "cabin"])
@pytest.mark.parametrize("axis,amp", [("roll", math.radians(3)), ("pitch", math.radians(2)),
                                      ("heave", 0.02)])
def test_upper_follows_lower(config, axis, amp):
    res = valve_closed_response(default(config), sine(axis, amp, 0.5, 4.0))
    assert res.gain[axis] == pytest.approx(1.0, abs=2e-3)
    assert abs(res.phase_deg[axis]) < 0.05
    assert res.relative_error[axis] < 3e-3
    others = [a for a in ("heave", "roll", "pitch") if a != axis]
    scale = {"heave": 1.0, "roll": 1.0, "pitch": 1.0}
    for other in others:  # no cross-talk beyond the oil column's compliance
        assert res.max_abs_error[other] < 1e-3 * amp / scale[other]


def test_heave_gain_is_the_base_excited_oil_column():
    """Four sealed columns of stiffness k carry m: |x/x_b| = 1 / |1 - (w/w_n)^2| (light damping)."""
    p = from_mapping({"base": "frame", "hydraulics": {"viscous_friction": 0.0}})
    k = oil_column_stiffness(0.1, cylinder_array(p))
    wn = math.sqrt(4 * k / p.mass)
    for f in (2.0, 3.0):
        res = valve_closed_response(p, sine("heave", 0.01, f, 3.0))
        want = 1.0 / (1.0 - (2 * math.pi * f / wn) ** 2)
        assert res.gain["heave"] == pytest.approx(want, rel=2e-4)


def test_time_step_convergence():
    p = default("cabin")
    motion = sine("roll", math.radians(3), 3.0, 2.0)
    coarse = valve_closed_response(p, motion, max_step=1e-4)
    fine = valve_closed_response(p, motion, max_step=5e-5)
    assert np.abs(coarse.upper - fine.upper).max() < 1e-6 * math.radians(3)


def test_sealed_chamber_pressure_law():
    """Closed valve, no leakage: dP = -beta dV / V, the continuity of 5.7 with Q = 0."""
    c = cylinder_array(default("cabin"))
    x0, dx = 0.1, 1e-4
    p_a, p_b = sealed_pressures(x0 + dx, x0, 100e5, 120e5, c)
    a_a, a_b, beta = c[0], c[1], c[2]
    v_a, v_b = a_a * (0.001 + x0), a_b * (0.205 - x0)
    assert p_a - 100e5 == pytest.approx(-beta * a_a * dx / v_a, rel=1e-3)
    assert p_b - 120e5 == pytest.approx(beta * a_b * dx / v_b, rel=1e-3)
    k = (valve_closed_force(x0 - dx, 0, x0, 100e5, 120e5, c)
         - valve_closed_force(x0 + dx, 0, x0, 100e5, 120e5, c)) / (2 * dx)
    assert k == pytest.approx(oil_column_stiffness(x0, c), rel=1e-6)


def test_pressures_never_negative():
    c = cylinder_array(default("cabin"))
    p_a, p_b = sealed_pressures(0.2, 0.0, 10e5, 10e5, c)  # extended far: A expands
    assert p_a >= c[7] > 0


def test_holding_pressures_hold_the_load():
    c = cylinder_array(default("cabin"))
    p_a, p_b = holding_pressures([4905.0] * 4, 120e5, c)
    assert np.allclose(p_a * c[0] - p_b * c[1], 4905.0)
