"""The linear model (3.31, 4.12-4.15): thesis gains, finite differences, python-control."""

import control
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from activecab.mechanics.frame import Dist, State, frame_rhs, input_matrix, static_forces
from activecab.mechanics.linear import (AXES, axis_plant, linear_model, linearisation_error,
                                        linearize)
from activecab.params import default
from activecab.params.flat import mechanics_array


def coeffs(G):
    return np.asarray(G.num[0][0], float), np.asarray(G.den[0][0], float)


def test_design_roll_plant_of_eq_4_14():
    num, den = coeffs(axis_plant(default("frame"), "roll"))
    assert num == pytest.approx([0.03782], rel=1e-12)
    assert den == pytest.approx([1.0, 0.0, 0.0])


@pytest.mark.parametrize("config", ["frame", "cabin"])
def test_design_heave_plant_of_eq_4_15(config):
    p = default(config)
    num, den = coeffs(axis_plant(p, "heave"))
    assert num == pytest.approx([1.0 / p.mass]) and den == pytest.approx([1.0, 0.0, 0.0])


@pytest.mark.parametrize("config", ["frame", "cabin"])
def test_analytic_linearisation_equals_finite_differences(config):
    assert linearisation_error(default(config)) < 1e-6


def test_with_bushings_natural_frequency():
    p = default("frame")
    poles = axis_plant(p, "roll", "with_bushings").poles()
    wn = np.sqrt(p.bushings.k_roll / p.inertia[0, 0])
    assert np.abs(poles) == pytest.approx([wn, wn], rel=1e-9)
    assert np.all(poles.real < 0)


def test_cabin_open_loop_is_unstable_frame_is_not():
    for axis in ("roll", "pitch"):
        assert max(axis_plant(default("cabin"), axis, "open_loop").poles().real) > 0
        assert max(axis_plant(default("frame"), axis, "open_loop").poles().real) < 0
    # the unstable pole is where m_cab g h_cab - k says
    p = default("cabin")
    k_net = p.environment.g * p.static_moment - p.bushings.k_roll
    assert max(axis_plant(p, "roll", "open_loop").poles().real) == pytest.approx(
        np.sqrt(k_net / p.inertia[0, 0]), rel=0.02)


def test_exports_are_python_control_objects_with_named_signals():
    p = default("cabin")
    sys = linear_model(p)
    assert isinstance(sys, control.StateSpace)
    assert sys.input_labels[:3] == ["U_z", "U_phi", "U_theta"]
    assert sys.output_labels[State.PHI] == "phi"
    for axis in AXES:
        assert isinstance(axis_plant(p, axis), control.TransferFunction)


def test_per_axis_plant_equals_the_state_space_channel():
    """The decoupled TF is the MIMO model's U_phi -> phi channel (I_xy = 0)."""
    p = default("frame")
    lin = linearize(p)
    ss = control.ss(lin.A, lin.B[:, [1]], np.eye(8)[[State.PHI]], 0)
    for w in (0.5, 3.0, 20.0):
        assert complex(np.squeeze(ss(1j * w))) == pytest.approx(
            complex(axis_plant(p, "roll", "with_bushings")(1j * w)), rel=1e-9)


def test_linear_and_nonlinear_responses_agree_at_small_amplitude():
    """15 N m roll torque at 1 Hz (the 3.10.3 case): python-control vs the nonlinear ODE."""
    p = default("frame")
    pm = mechanics_array(p)
    f0 = static_forces(p)
    alloc = np.linalg.pinv(input_matrix(p))
    t = np.linspace(0, 4, 2001)

    def torque(tt):
        return 15.0 * np.sin(2 * np.pi * tt)

    G = axis_plant(p, "roll", "with_bushings")
    lin = control.forced_response(G, t, torque(t)).outputs
    sol = solve_ivp(lambda tt, x: frame_rhs(x, f0 + alloc @ [0, torque(tt), 0], np.zeros(Dist.SIZE), pm),
                    (0, 4), np.zeros(8), t_eval=t, rtol=1e-10, atol=1e-12)
    nonlin = sol.y[State.PHI]
    assert np.abs(nonlin - lin).max() < 2e-3 * np.abs(lin).max()
