"""The logged accelerations the seat comfort is made of are the logged trajectory's own.

On a heave sine of the locked cab, the earth-frame heave acceleration of
:func:`activecab.simulation.summary.upper_motion` (from the logged ``v_bz_dot``, what
:func:`~activecab.simulation.summary.comfort_of` weights) has at the drive frequency the
amplitude of the second difference of the logged heave z_e (divided by its exact gain
(2 - 2 cos(w T)) / (w T)^2 at the log's step T, so it is the spectral derivative there).
The two agree to second order in the integration step h: within 3 (w h)^2, at h = 0.25 ms
(the locked run's default) and at half of it. The log held f(t, y(t)) before, and the
drive's lower frame was interpolated linearly: 0.675 % low at every frequency, half from
each (``kernel.run_segment``, ``excitation.motion.lower_frame_at``).
"""

import math

import pytest

from activecab.excitation.signals import sine
from activecab.params import default
from activecab.simulation.cascade import Cascade, Settings
from activecab.simulation.summary import upper_motion
from activecab.studies.sine_transmissibility import fundamental


def _heave_acceleration_error(f_hz, locked_n_sub):
    """|a_logged| / |a_trajectory| - 1 at the drive frequency, and w h."""
    settle, periods = 1.0, 8
    motion = sine("heave", 1.0 / (2 * math.pi * f_hz) ** 2, f_hz, settle + periods / f_hz)
    settings = Settings(locked_n_sub=locked_n_sub)
    run = Cascade(default("cabin"), motion, "locked", 0, settings)
    ts = run.run().result()
    z, _, acc = upper_motion(ts)
    big_t = ts.t[1] - ts.t[0]
    w = 2 * math.pi * f_hz
    second = (z[2:, 0] - 2 * z[1:-1, 0] + z[:-2, 0]) / big_t**2
    second /= (2 - 2 * math.cos(w * big_t)) / (w * big_t) ** 2
    t = ts.t[1:-1]
    keep = t >= settle
    a_log = fundamental(t[keep], acc[1:-1, 0][keep], f_hz)
    a_traj = fundamental(t[keep], second[keep], f_hz)
    return abs(a_log) / abs(a_traj) - 1.0, w * run.ts / locked_n_sub


@pytest.mark.parametrize("locked_n_sub", [8, 16])
def test_the_comfort_acceleration_is_the_trajectorys_to_second_order(locked_n_sub):
    err, wh = _heave_acceleration_error(8.0, locked_n_sub)
    assert abs(err) < 3 * wh**2  # 4.7e-4 at 0.25 ms; f(t, y) was 6.75e-3 low
