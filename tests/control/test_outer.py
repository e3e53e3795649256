"""The outer loops on the nonlinear 3-DOF model with ideal force actuators."""

import numpy as np
import pytest

from activecab.control.allocation import force_bounds
from activecab.control.outer import controller_array, simulate
from activecab.excitation.signals import sine
from activecab.mechanics.frame import Dist, State, frame_rhs, static_forces
from activecab.params import default
from activecab.params.flat import mechanics_array
from activecab.mechanics.frame import rk4_frame_step
from activecab.studies.design import sine_amplitude

FRAME = default("frame")
CABIN = default("cabin")
SUB = 10
DT = 0.02 / SUB / 2


@pytest.fixture(scope="module")
def ctl_cabin():
    return {fl: controller_array(CABIN, fl) for fl in (True, False)}


def test_rk4_step_is_fourth_order():
    p = mechanics_array(CABIN)
    F = static_forces(CABIN) + np.array([300.0, -200.0, 100.0, 50.0])
    w = np.zeros(Dist.SIZE)
    x0 = np.array([0.0, 0.0, 0.02, 0.1, -0.01, 0.05, 0.02, -0.01])

    def run(h, n):
        x = x0.copy()
        work = np.zeros((5, 8))
        for _ in range(n):
            rk4_frame_step(x, F, w, w, w, p, h, work, x)
        return x

    ref = run(0.0005, 800)
    e1 = np.abs(run(0.02, 20) - ref).max()
    e2 = np.abs(run(0.01, 40) - ref).max()
    assert 12 < e1 / e2 < 20  # 2^4 = 16
    # one step agrees with the derivative to first order
    x1 = run(1e-6, 1)
    np.testing.assert_allclose((x1 - x0) / 1e-6, frame_rhs(x0, F, w, p), rtol=1e-4,
                               atol=1e-6)


def test_rest_stays_at_rest(ctl_cabin):
    motion = sine("roll", 0.0, 1.0, 2.0, dt=DT)
    run = simulate(CABIN, motion, ctl_cabin[True], substeps=SUB)
    assert np.abs(run.x).max() < 1e-9
    np.testing.assert_allclose(run.forces[-1], static_forces(CABIN), rtol=1e-9)


@pytest.mark.parametrize("fl", [True, False])
def test_cabin_tilt_recovers_without_and_with_feedback_linearisation(ctl_cabin, fl):
    """Open-loop unstable (inverted pendulum): the loop must bring a 3 deg tilt back."""
    x0 = np.zeros(State.SIZE)
    x0[State.PHI] = x0[State.PHI_D] = np.radians(3.0)
    x0[State.THETA] = x0[State.THETA_D] = np.radians(-2.0)
    motion = sine("roll", 0.0, 1.0, 4.0, dt=DT)
    run = simulate(CABIN, motion, ctl_cabin[fl], substeps=SUB, x0=x0)
    late = run.t > 3.0
    assert np.abs(run.x[late][:, [State.PHI, State.THETA]]).max() < 2e-3
    lo, hi = force_bounds(CABIN)
    assert run.forces.min() > lo[0] and run.forces.max() < hi[0]
    assert np.abs(run.strokes).max() < 0.1


@pytest.mark.parametrize("params,fl", [(FRAME, True), (CABIN, False)])
def test_roll_follows_slow_and_attenuates_near_2_hz(params, fl):
    ctl = controller_array(params, fl)
    ratio = {}
    for f in (0.5, 2.0):
        run = simulate(params, sine("roll", np.radians(2.0), f, 10.0, dt=DT), ctl,
                       substeps=SUB)
        sel = run.t > 5.0
        ratio[f] = (sine_amplitude(run.t[sel], run.x[sel, State.PHI], f)[0]
                    / sine_amplitude(run.t[sel], run.lower[sel, 2], f)[0])
    assert ratio[0.5] > 0.75
    assert ratio[2.0] < 0.6


@pytest.mark.parametrize("params,fl,axis,f,rtol", [
    (FRAME, True, "roll", 2.0, 1e-3), (FRAME, True, "heave", 4.0, 1e-3),
    (CABIN, False, "pitch", 3.0, 1e-3), (CABIN, False, "heave", 0.5, 1e-3),
    # with feedback linearisation the sampled cancellation of the tipping torque leaves a
    # small residual between samples that the linear prediction ignores
    (CABIN, True, "roll", 3.0, 1e-2)])
def test_small_sines_match_the_linear_sampled_data_prediction(params, fl, axis, f, rtol):
    from activecab.control.design import transmissibility

    col, lower = {"roll": (State.PHI, 2), "pitch": (State.THETA, 4),
                  "heave": (State.Z_E, 0)}[axis]
    run = simulate(params, sine(axis, 1e-4, f, 10.0, dt=DT), controller_array(params, fl),
                   substeps=SUB)
    sel = run.t > 5.0
    a_u, ph_u = sine_amplitude(run.t[sel], run.x[sel, col], f)
    a_l, ph_l = sine_amplitude(run.t[sel], run.lower[sel, lower], f)
    T = transmissibility(params, axis, f, feedback_linearisation=fl)
    assert a_u / a_l == pytest.approx(abs(T), rel=rtol)
    assert np.radians(ph_u - ph_l) == pytest.approx(np.angle(T), abs=5 * rtol)


def test_heave_follows_slow_ground_and_attenuates_in_the_band():
    ctl = controller_array(FRAME)
    ratio = {}
    for f in (0.5, 2.0):
        run = simulate(FRAME, sine("heave", 0.02, f, 10.0, dt=DT), ctl, substeps=SUB)
        sel = run.t > 5.0
        ratio[f] = (sine_amplitude(run.t[sel], run.x[sel, State.Z_E], f)[0]
                    / sine_amplitude(run.t[sel], run.lower[sel, 0], f)[0])
        assert np.abs(run.strokes).max() < 0.1
    assert ratio[0.5] > 0.85 and ratio[2.0] < 0.7
