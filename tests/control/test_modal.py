"""Modal force control: the effective masses and the warp loop's plant gain."""

import math

import numpy as np
import pytest

from activecab.control.modal import MODES, force_rate_gain, modal_masses, warp_gains
from activecab.hydraulics.single import static_pressures
from activecab.mechanics.frame import static_forces
from activecab.params import default


def test_modes_are_orthogonal_and_warp_is_the_null_space_of_a_eq():
    assert np.allclose(MODES @ MODES.T, 4 * np.eye(4))
    from activecab.mechanics.frame import input_matrix
    assert np.allclose(input_matrix(default("cabin")) @ MODES[3], 0.0)


def test_effective_masses_of_a_central_cg():
    p = default("cabin")
    g = p.geometry
    m = modal_masses(p)
    assert m["heave"] == pytest.approx(p.mass / 4)
    assert m["roll"] == pytest.approx(p.inertia[0, 0] / (4 * g.l_w1**2))
    assert m["pitch"] == pytest.approx(p.inertia[1, 1] / (4 * g.l_l1**2))
    assert m["roll"] > 2.5 * m["heave"]  # why one per-cylinder design cannot fit all modes


def test_force_rate_gain_is_the_oil_column_fed_by_the_valve():
    """dF/dt per volt: beta R K (A_A sqrt(dp_A) / V_A + A_B sqrt(dp_B) / V_B), averaged over
    the extending (P->A, B->T) and retracting (A->T, P->B) landings."""
    p = default("cabin")
    h = p.hydraulics
    pa, pb = static_pressures(p, float(np.mean(static_forces(p))) / h.A_A)
    x = 0.5 * p.geometry.stroke
    v_a, v_b = h.A_A * (h.dead_length_A + x), h.A_B * (p.geometry.stroke + h.dead_length_B - x)
    extend = h.A_A * math.sqrt(h.P_s - pa) / v_a + h.A_B * math.sqrt(pb - h.P_t) / v_b
    retract = h.A_A * math.sqrt(pa - h.P_t) / v_a + h.A_B * math.sqrt(h.P_s - pb) / v_b
    analytic = h.beta * h.R_va * h.K_v * 0.5 * (extend + retract)
    assert force_rate_gain(p) == pytest.approx(analytic, rel=0.01)
    kp, ki = warp_gains(p)
    assert kp * force_rate_gain(p) == pytest.approx(2 * math.pi * p.control.warp_bandwidth_hz)
    assert ki == pytest.approx(kp * 2 * math.pi * p.control.warp_integral_hz)
