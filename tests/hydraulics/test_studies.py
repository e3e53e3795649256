"""Chapter-5 studies: flow demand and the near-to-reality valve comparison."""

import numpy as np
import pytest

from activecab.params import default
from activecab.studies.hydraulics import LPM, flow_demand, real_valve_comparison

P = default("cabin")


def test_flow_demand_follows_the_kinematics_where_nothing_saturates():
    """At 4 Hz the loop tracks 7500 N: the supply flow is A_A times the mass's velocity
    amplitude F0 / |d + j m w|, and retraction draws less (annulus area)."""
    row = flow_demand(P, freqs_hz=(4.0,))[0]
    assert not row.hit_end_stop and row.saturated_fraction == 0.0
    assert row.peak_extend_lpm == pytest.approx(row.kinematic_extend_lpm, rel=0.15)
    assert row.peak_retract_lpm < row.peak_extend_lpm


def test_flow_demand_is_bounded_by_the_open_valve():
    hy = P.hydraulics
    row = flow_demand(P, freqs_hz=(0.5,))[0]
    q_max = hy.R_va * hy.x_v_max * np.sqrt(hy.P_s - hy.P_t) * LPM
    assert row.peak_extend_lpm <= q_max
    assert row.peak_extend_lpm > 0.7 * q_max   # the valve saturates


def test_real_valve_motion_agrees_pressures_show_the_leakage():
    """5.5.2: the calibrated valve moves the cylinder as the orifice law does; the
    closed landings' leakage shows in the chamber pressures near the spool's null."""
    r = real_valve_comparison(P, t_end=1.0)
    assert r.max_diff["x"] < 1e-3
    assert np.ptp(r.real.data["x"]) > 0.01      # it moved
    assert 1e5 < r.max_diff["pa"] < 0.1 * P.hydraulics.P_s
    tight = P.model_copy(update={"hydraulics": P.hydraulics.model_copy(
        update={"real_valve_area_leak": 1e-12})})
    assert real_valve_comparison(tight, t_end=1.0).max_diff["pa"] < 0.05 * r.max_diff["pa"]
