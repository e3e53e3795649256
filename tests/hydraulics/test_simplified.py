"""The simplified model's steady-state relations (5.13-5.28, corrected)."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from activecab.hydraulics.valve import valve_flows
from activecab.hydraulics.simplified import flow_gain, load_flow, steady_pressures
from activecab.params import default
from activecab.params.flat import cylinder_array, hydraulics_array

P = default("cabin")
C, H = cylinder_array(P), hydraulics_array(P)
HY = P.hydraulics


@given(st.floats(-0.5 * HY.alpha * HY.P_s, 0.9 * HY.P_s), st.sampled_from([1.0, -1.0]))
def test_steady_pressures_satisfy_continuity_and_load(p_l, sign):
    pa, pb = steady_pressures(p_l, sign, C, H)
    assert pa - HY.alpha * pb == pytest.approx(p_l, rel=1e-9, abs=1e-3)        # 5.18
    if sign > 0:  # the turbulent landings P->A and B->T carry alpha Q_A = -Q_B (5.13)
        assert HY.alpha * math.sqrt(HY.P_s - pa) == pytest.approx(math.sqrt(pb - HY.P_t),
                                                                   rel=1e-9)
    else:
        assert HY.alpha * math.sqrt(pa - HY.P_t) == pytest.approx(math.sqrt(HY.P_s - pb),
                                                                   rel=1e-9)


@given(st.floats(0.5, 10.0), st.floats(0.0, 0.5 * HY.P_s), st.sampled_from([1.0, -1.0]))
def test_load_flow_equals_orifice_flow_at_the_steady_pressures(u, p_l, sign):
    u = sign * u
    pa, pb = steady_pressures(p_l, u, C, H)
    qa = valve_flows(HY.K_v * u, pa, pb, H)[0]
    assert load_flow(u, p_l, C, H) == pytest.approx(qa, rel=2e-3)


def test_flow_gain():
    assert flow_gain(C, H) == pytest.approx(
        HY.R_va * HY.K_v / math.sqrt(HY.alpha**3 + 1.0), rel=1e-12)
