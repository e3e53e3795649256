"""The linearised model (5.32-5.38) against the simplified one."""

import numpy as np
import pytest

from activecab.hydraulics.linear import (finite_difference_jacobian, linearize,
                                         operating_point)
from activecab.hydraulics.simplified import Simp, simplified_rhs
from activecab.hydraulics.single import load_array
from activecab.params import default
from activecab.params.flat import cylinder_array, hydraulics_array
from activecab.studies.hydraulics import bulk_modulus_bode, linearisation_check

P = default("cabin")


def test_operating_point_is_an_equilibrium_of_the_simplified_model():
    op = operating_point(P)
    out = np.zeros(Simp.SIZE)
    simplified_rhs(np.array([op.x, 0.0, op.p_l]), op.u, cylinder_array(P),
                   hydraulics_array(P), load_array(op.mass, op.f_ext), out)
    assert abs(out[Simp.V]) < 1e-9
    assert abs(out[Simp.P_L]) < 1e-6 * op.p_l
    assert op.p_l == pytest.approx(P.mass / 4 * 9.81 / P.hydraulics.A_A)


@pytest.mark.parametrize("config", ["cabin", "frame"])
def test_linear_model_matches_finite_differences(config):
    p = default(config)
    lin = linearize(p)
    a, b = finite_difference_jacobian(p, lin.point)
    np.testing.assert_allclose(lin.A, a, rtol=1e-5, atol=1e-9)
    np.testing.assert_allclose(lin.B, b, rtol=1e-5)


def test_operating_command_vanishes_without_leakage():
    p = P.model_copy(update={"hydraulics": P.hydraulics.model_copy(update={"C_L": 0.0})})
    assert operating_point(p).u == 0.0


def test_small_step_agrees_and_large_step_departs():
    chk = linearisation_check(P, t_end=0.3)
    assert chk.small.error_p_l < 0.01 and chk.small.error_v < 0.01
    assert chk.large.error_p_l > 5 * chk.small.error_p_l


def test_stiffer_oil_raises_the_resonance():
    b = bulk_modulus_bode(P)
    r = list(b.resonance_hz.values())
    assert r[1] / r[0] == pytest.approx(np.sqrt(1000.0), rel=0.05)
