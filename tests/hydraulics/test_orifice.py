"""The valve flow law: both spool directions, regularisation, calibration (5.2-5.4, 5.5.1)."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from activecab.hydraulics.orifice import leakage, orifice_flows, sqrt_reg
from activecab.hydraulics.real_valve import real_flow, real_valve_cd, rated_flow
from activecab.hydraulics.valve import valve_flows
from activecab.params import default
from activecab.params.flat import Hyd, hydraulics_array

P = default("cabin")
H0 = hydraulics_array(P, law=0)
H1 = hydraulics_array(P, law=1)
XV = P.hydraulics.x_v_max
pressure = st.floats(1e5, 3.0e7)
spool = st.floats(-XV, XV)


@given(spool, pressure, pressure, st.sampled_from([0, 1]))
def test_mirror_symmetry(xv, pa, pb, law):
    """Reversing the spool and swapping the chambers swaps the flows (R_va = R_vb)."""
    h = H0 if law == 0 else H1
    qa, qb, qpa, qpb = valve_flows(xv, pa, pb, h)
    qa2, qb2, qpa2, qpb2 = valve_flows(-xv, pb, pa, h)
    assert qa2 == pytest.approx(qb, rel=1e-12, abs=1e-18)
    assert qb2 == pytest.approx(qa, rel=1e-12, abs=1e-18)
    assert qpa2 == pytest.approx(qpb, rel=1e-12, abs=1e-18)


@given(st.floats(1e-5, XV), st.floats(2e6, 2.0e7), st.floats(2e6, 2.0e7))
def test_matches_thesis_orifice_law_far_from_zero_drop(x, pa, pb):
    """Eqs. 5.2-5.3 for x_v >= 0 and x_v < 0 where the drops are large (>= 9.5 p_tr, where the
    regularisation is within 0.3 %)."""
    hy = P.hydraulics
    qa, qb, _, _ = valve_flows(x, pa, pb, H0)
    assert qa == pytest.approx(hy.R_va * x * math.sqrt(hy.P_s - pa), rel=3e-3)
    assert -qb == pytest.approx(hy.R_vb * x * math.sqrt(pb - hy.P_t), rel=3e-3)
    qa, qb, _, _ = valve_flows(-x, pa, pb, H0)
    assert qa == pytest.approx(-hy.R_va * x * math.sqrt(pa - hy.P_t), rel=3e-3)
    assert qb == pytest.approx(hy.R_vb * x * math.sqrt(hy.P_s - pb), rel=3e-3)


@given(st.floats(-1e8, 1e8))
def test_sqrt_reg_odd_monotone_and_bounded_slope(dp):
    p_tr = P.hydraulics.p_transition
    assert sqrt_reg(-dp, p_tr) == -sqrt_reg(dp, p_tr)
    assert abs(sqrt_reg(dp, p_tr)) <= math.sqrt(abs(dp)) + 1e-12
    e = 1.0 + 1e-6 * abs(dp)
    assert sqrt_reg(dp + e, p_tr) > sqrt_reg(dp, p_tr)


def test_sqrt_reg_laminar_at_zero():
    p_tr = P.hydraulics.p_transition
    slope = (sqrt_reg(1.0, p_tr) - sqrt_reg(-1.0, p_tr)) / 2.0
    assert slope == pytest.approx(1.0 / math.sqrt(p_tr), rel=1e-9)


def test_closed_valve_passes_nothing_and_leakage_is_laminar():
    assert valve_flows(0.0, 1e7, 5e6, H0) == (0.0, 0.0, 0.0, 0.0)
    assert orifice_flows(0.0, 1e7, 5e6, H0) == (0.0, 0.0, 0.0, 0.0)
    assert leakage(7.1e6, 0.1e6, H0) == pytest.approx(P.hydraulics.C_L * 7.0e6)


def test_real_valve_calibrated_to_rated_flow():
    hy = P.hydraulics
    q = real_flow(hy.x_v_max, hy.real_valve_dp_rated, H1)
    assert q == pytest.approx(rated_flow(P), rel=1e-9)
    assert rated_flow(P) * 60000 == pytest.approx(65.0, abs=0.5)
    assert 0 < real_valve_cd(P) < 1
    # area proportional to opening (plus the leakage area): flow in proportion
    q2 = real_flow(0.5 * hy.x_v_max, hy.real_valve_dp_rated, H1)
    a_max, a_leak = hy.real_valve_area_max, hy.real_valve_area_leak
    assert q2 / q == pytest.approx((0.5 * a_max + a_leak) / (a_max + a_leak), rel=1e-3)
    assert H1[Hyd.LAW] == 1.0


def test_flow_grows_like_square_root():
    qs = [valve_flows(XV, ps, 1e5, H0)[0] for ps in (P.hydraulics.P_s - 4e6,
                                                      P.hydraulics.P_s - 16e6)]
    assert qs[1] / qs[0] == pytest.approx(2.0, rel=1e-3)
    assert np.isfinite(qs).all()
