"""The fixed-step integrator of the one-cylinder plant: convergence under the force loop."""

import numpy as np
import pytest

from activecab.control.force import design_imc
from activecab.params import default
from activecab.studies.hydraulics import DT_DEFAULT, _fit, run_closed_loop

P = default("cabin")


def test_refined_step_changes_the_response_little_and_at_second_order():
    """Closed loop at 2 Hz, 1 kN: the step 1e-4 s against 5e-5 and 2.5e-5 s.

    Tolerance: the force differs by < 0.2 % of the amplitude over the whole run and the
    tracking gain by < 0.05 %; halving the step divides the error by about 4.
    """
    d = design_imc(P)
    f0, fr = 1000.0, 2.0
    runs = [run_closed_loop(P, d, f0, fr, 1.5, dt=dt) for dt in
            (DT_DEFAULT, DT_DEFAULT / 2, DT_DEFAULT / 4)]
    e1 = np.max(np.abs(runs[0].data["force"] - runs[2].data["force"]))
    e2 = np.max(np.abs(runs[1].data["force"] - runs[2].data["force"]))
    assert e1 / f0 < 0.002
    assert 2.5 < e1 / e2 < 6.0   # (1 - 1/4) / (1/4 - 1/16) = 4 for a second-order method
    n = int(round(1.0 / fr / d.ts))

    def gain(run):
        w = 2 * np.pi * fr
        return abs(_fit(run.t[-n:], run.data["force"][-n:], w)
                   / _fit(run.t[-n:], run.data["ref"][-n:], w))

    assert gain(runs[0]) == pytest.approx(gain(runs[2]), rel=5e-4)


def test_jacobian_once_per_sample_matches_every_step():
    """ROS2 is second order for any Jacobian: refreshing it once per 500 Hz sample changes
    the smooth closed-loop response by far less than the step error itself."""
    from activecab.control.force import new_controller_state, run_force_loops
    from activecab.hydraulics.single import Log, One, load_array, new_work, rest_state
    from activecab.params.flat import cylinder_array, hydraulics_array
    from activecab.studies.hydraulics import sine_reference

    d = design_imc(P)
    c, h = cylinder_array(P), hydraulics_array(P)
    m = P.mass / 4
    n = 500
    ref = sine_reference(m * 9.81, 1000.0, 2.0, np.arange(n) * d.ts, 1.0).reshape(n, 1)
    out = []
    for every in (1, 20):
        y = rest_state(P, m).reshape(1, One.SIZE)
        log = np.zeros((n, 1, Log.SIZE))
        run_force_loops(y, d.packed, new_controller_state(d, 1), ref, 20, d.ts / 20, c, h,
                        load_array(m, m * 9.81).reshape(1, 2), new_work()[None],
                        log, every)
        out.append(log[:, 0, Log.FORCE])
    assert np.max(np.abs(out[0] - out[1])) < 1e-4 * 1000.0
