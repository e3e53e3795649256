"""Flow, power and pump-deficit analysis of flow records; the flows-directory format."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from activecab.errors import InputError
from activecab.params import default
from activecab.sizing.flow import (FlowSeries, flow_stats, power_stats, pump_deficit,
                                   read_flow_dir, supply_flow, thesis_demand,
                                   write_flow_dir)

LPM = 60000.0


def test_sine_flows_mean_and_peak(sine_series):
    s = sine_series()
    f = flow_stats(s)
    # |sin| averages 2/pi; a half sine averages 2/pi of its peak while positive
    assert f.mean_abs == pytest.approx(np.full(4, 2e-3 * 2 / np.pi), rel=1e-5)
    assert f.mean_extension_while == pytest.approx(np.full(4, 2e-3 * 2 / np.pi), rel=1e-5)
    assert f.mean_retraction_while == pytest.approx(np.full(4, 2e-3 * 2 / np.pi),
                                                    rel=1e-5)
    assert f.peak_extension == pytest.approx(np.full(4, 2e-3), rel=1e-5)
    assert f.supply_mean == pytest.approx(4 * 2e-3 * 2 / np.pi, rel=1e-5)
    # supply = extending + retracting cylinders
    assert f.supply_mean == pytest.approx(f.extension_total_mean + f.retraction_total_mean)


def test_power_supply_and_delivered(sine_series):
    p = default()
    h = p.hydraulics
    s = sine_series()
    v = np.where(s.q > 0, s.q / h.A_A, s.q / h.A_B)
    force = 1000.0 * np.sign(v)          # a pure damper: power always delivered
    sf = FlowSeries(s.t, s.q, force)
    pw = power_stats(sf, h.P_s, h.A_A, h.A_B)
    assert pw.supply_mean == pytest.approx(h.P_s * flow_stats(s).supply_mean)
    assert pw.delivered_mean == pytest.approx(1000.0 * np.abs(v).sum(axis=1).mean(),
                                              rel=1e-3)
    assert 0 < pw.efficiency < 1
    assert power_stats(s, h.P_s, h.A_A, h.A_B).delivered_mean is None


def test_triangle_deficit_exact():
    # supply ramps 0 -> Qpk over T: the volume above Qp is (Qpk - Qp)^2 T / (2 Qpk)
    p = default()
    s = thesis_demand(p, "kinematic")
    qpk = supply_flow(s.q)[-1]
    T = p.sizing.thesis_event_duration
    for qp in (p.hydraulics.pump_flow_min, p.hydraulics.pump_flow_max):
        d = pump_deficit(s, qp)
        expected = (qpk - qp) ** 2 * T / (2 * qpk)
        assert d.storage_m3 == pytest.approx(expected, rel=1e-9)
        assert len(d.events) == 1
        assert d.worst_event.volume_m3 == pytest.approx(expected, rel=1e-9)
        assert d.worst_event.duration_s == pytest.approx(T * (1 - qp / qpk))
    # peak flow of the stated motion: A_A * 2 s / T = 156 l/min per cylinder
    assert qpk / 4 * LPM == pytest.approx(156.0)


def test_thesis_rectangular_demand():
    p = default()
    s = thesis_demand(p)
    f = flow_stats(s)
    assert f.supply_peak * LPM == pytest.approx(600.0)
    d = pump_deficit(s, p.hydraulics.pump_flow_min)
    assert d.peak_deficit_m3_s * LPM == pytest.approx(380.0)
    assert d.storage_m3 == pytest.approx(380 / LPM * 0.2, rel=1e-5)


def test_recharge_between_events():
    # square wave: 2 q_p for 1 s, 0.5 q_p for 1 s, repeated: each event 1 s x q_p,
    # each pause refills only 0.5 q_p x 1 s, so the storage needed grows
    qp = 4e-3
    t, q = [], []
    for k in range(3):
        t += [2 * k, 2 * k + 1e-9, 2 * k + 1, 2 * k + 1 + 1e-9]
        q += [0.5 * qp, 2 * qp, 2 * qp, 0.5 * qp]
    t += [6.0]
    q += [0.5 * qp]
    qq = np.zeros((len(t), 4))
    qq[:, 0] = q
    d = pump_deficit(FlowSeries(np.array(t), qq), qp)
    assert len(d.events) == 3
    assert d.worst_event.volume_m3 == pytest.approx(qp * 1.0, rel=1e-6)
    # drawn 1 qp-s, refilled 0.5, three times: 1 + 0.5 + 0.5 = 2 qp-s
    assert d.storage_m3 == pytest.approx(2 * qp, rel=1e-6)
    assert pump_deficit(FlowSeries(np.array(t), qq), 10 * qp).events == ()


@given(st.lists(st.floats(-5e-3, 5e-3), min_size=3, max_size=40),
       st.floats(1e-4, 1e-2))
def test_deficit_bounds(values, qp):
    q = np.zeros((len(values), 4))
    q[:, 1] = values
    s = FlowSeries(np.arange(len(values), dtype=float) * 0.01, q)
    d = pump_deficit(s, qp)
    total = sum(e.volume_m3 for e in d.events)
    worst = d.worst_event.volume_m3 if d.events else 0.0
    assert worst - 1e-15 <= d.storage_m3 <= total + 1e-15
    # the events hold exactly the volume above the pump
    from activecab.sizing.flow import _positive_integral
    assert total == pytest.approx(_positive_integral(s.t, supply_flow(q) - qp),
                                  rel=1e-9, abs=1e-18)
    assert 0 <= d.time_fraction <= 1


def test_read_flow_dir_matches_own_flows(tmp_path, sine_series, write_dir):
    s = sine_series(periods=2, n=401)
    force = np.full_like(s.q, 500.0)
    write_dir(tmp_path, FlowSeries(s.t, s.q, force),
              {"label": "test run", "params": "cabin", "excitation": "sine 2 Hz"})
    r = read_flow_dir(tmp_path)
    assert r.label == "test run" and r.meta["excitation"] == "sine 2 Hz"
    np.testing.assert_allclose(r.q, s.q, rtol=0, atol=0)
    assert r.force is not None
    a, b = flow_stats(r), flow_stats(s)
    assert a.supply_peak == b.supply_peak
    np.testing.assert_array_equal(a.peak_extension, s.q.max(axis=0))


def test_write_flow_dir_round_trip(tmp_path, sine_series):
    s = sine_series(n=101)
    s = FlowSeries(s.t, s.q, -2.0 * s.q * 1e6)
    write_flow_dir(tmp_path, s, {"label": "written", "model": "test"})
    r = read_flow_dir(tmp_path)
    np.testing.assert_array_equal(r.t, s.t)
    np.testing.assert_array_equal(r.q, s.q)
    np.testing.assert_array_equal(r.force, s.force)
    assert r.label == "written" and r.meta["model"] == "test"


@pytest.mark.parametrize("text, expect", [
    ("time_s,q1_m3_s,q2_m3_s,q3_m3_s\n0,0,0,0\n", "missing q4_m3_s"),
    ("time_s,q1_m3_s,q2_m3_s,q3_m3_s,q4_m3_s\n0,0,0,0,0\n0.1,0,x,0,0\n",
     "line 3, q2_m3_s"),
    ("time_s,q1_m3_s,q2_m3_s,q3_m3_s,q4_m3_s\n0,0,0,0,0\n0,0,0,0,0\n", "increasing"),
    ("time_s,q1_m3_s,q2_m3_s,q3_m3_s,q4_m3_s\n0,0,0,0,0\n", "at least 2"),
    ("time_s,q1_m3_s,q2_m3_s,q3_m3_s,q4_m3_s\n0,0,0,0,0\n0.1,0,nan,0,0\n", "finite"),
    ("time_s,q1_m3_s,q2_m3_s,q3_m3_s,q4_m3_s\n0,0,0,0,0\n0.1,0,0\n", "5 comma"),
])
def test_bad_flows_refused_with_one_line(tmp_path, text, expect):
    (tmp_path / "flows.csv").write_text(text)
    with pytest.raises(InputError) as err:
        read_flow_dir(tmp_path)
    assert expect in str(err.value) and "\n" not in str(err.value)


def test_bad_directory_and_summary(tmp_path, sine_series, write_dir):
    with pytest.raises(InputError, match="not a directory"):
        read_flow_dir(tmp_path / "nope")
    with pytest.raises(InputError, match="cannot read"):
        read_flow_dir(tmp_path)
    write_dir(tmp_path, sine_series(n=11))
    (tmp_path / "summary.json").write_text("[1, 2]")
    with pytest.raises(InputError, match="a JSON object"):
        read_flow_dir(tmp_path)


def test_from_velocities():
    p = default().hydraulics
    t = np.array([0.0, 1.0])
    v = np.array([[0.1, -0.1, 0.0, 0.2], [0.1, -0.1, 0.0, 0.2]])
    s = FlowSeries.from_velocities(t, v, p.A_A, p.A_B)
    assert s.q[0] == pytest.approx([0.1 * p.A_A, -0.1 * p.A_B, 0.0, 0.2 * p.A_A])
    assert math.isclose(flow_stats(s).supply_mean, 0.3 * p.A_A + 0.1 * p.A_B)
