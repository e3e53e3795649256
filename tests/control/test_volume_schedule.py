"""The force loops' volume schedule (control.volume_schedule): the loop keeps its
mid-stroke margins near the stroke's ends, the kernel applies the tabulated gain, and it
is off by default."""

import numpy as np
import pytest

from activecab.control import volume_schedule as vs
from activecab.control.estimate import Est
from activecab.control.heave_loop import force_loop_gain, margins
from activecab.params import default, from_mapping

FAST = from_mapping({"name": "cabin", "control": {"inner_bandwidth_hz": 40.0,
                                                  "force_loop_schedule": True}})


def test_the_gain_is_one_at_mid_stroke_and_falls_toward_the_ends():
    p = default("cabin")
    stroke = p.geometry.stroke
    sigma = vs.schedule_gain(p, [0.005, 0.03, 0.5 * stroke, stroke - 0.03, stroke - 0.005])
    assert sigma[2] == pytest.approx(1.0, rel=1e-12)
    assert np.all(sigma > 0) and sigma[0] < sigma[1] < 1.0 and sigma[4] < sigma[3] < 1.0


@pytest.mark.parametrize("x", [0.03, 0.19])
def test_the_scheduled_loop_keeps_its_mid_stroke_margins(x):
    """30 mm from retracted and 10 mm from extended the 40 Hz roll loop's peak
    sensitivity is some 20 dB above its mid-stroke 7.6 dB (gain margin 1 dB at 190 mm);
    with the schedule's gain it has at least the mid-stroke margins."""
    mid = margins(force_loop_gain(FAST, "roll"), n=3000)
    raw = margins(force_loop_gain(FAST, "roll", x), n=3000)
    scheduled = margins(force_loop_gain(FAST, "roll", x) * float(vs.schedule_gain(FAST, x)[0]),
                        n=3000)
    assert scheduled["gain_margin_db"] >= mid["gain_margin_db"] - 0.2
    assert scheduled["peak_sensitivity_db"] <= mid["peak_sensitivity_db"] + 0.2
    assert raw["peak_sensitivity_db"] > mid["peak_sensitivity_db"] + 1.0


def test_the_kernel_step_applies_the_tabulated_gain():
    sched = vs.schedule_coefficients(FAST)
    half = 0.5 * FAST.geometry.stroke
    grid = np.linspace(-half, half, vs.GRID)
    est = np.zeros(Est.SIZE)
    est[Est.S1:Est.S1 + 4] = grid[[1, 10, 20, 39]]
    cmd = np.array([1.0, -2.0, 3.0, 0.5])
    u_q = 0.01
    out = cmd.copy()
    vs.schedule_step(sched, est, u_q, 10.0, out)
    sigma = vs.schedule_gain(FAST, grid[[1, 10, 20, 39]] + half)
    assert out == pytest.approx(u_q + sigma * (cmd - u_q), rel=1e-12)
    est[Est.S1] = 0.5 * (grid[1] + grid[2])          # between two grid points: linear
    out = cmd.copy()
    vs.schedule_step(sched, est, u_q, 10.0, out)
    s12 = vs.schedule_gain(FAST, grid[[1, 2]] + half)
    assert out[0] == pytest.approx(u_q + 0.5 * (s12[0] + s12[1]) * (cmd[0] - u_q), rel=1e-9)


def test_off_by_default():
    assert not default("cabin").control.force_loop_schedule
    sched = vs.schedule_coefficients(default("cabin"))
    assert not sched.any()
    cmd = np.array([1.0, -2.0, 3.0, 0.5])
    out = cmd.copy()
    vs.schedule_step(sched, np.zeros(Est.SIZE), 0.0, 10.0, out)
    assert np.array_equal(out, cmd)
