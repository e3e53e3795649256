"""The thesis' outer loops (chapters 4-5): set-point weighted PIDs on roll, pitch and the
relative heave, centring feedback, feedback linearisation and the closed-form allocation.

The design is :func:`activecab.control.outer.controller_array` (Tables 4.1-4.3, with the
heave loop designed on the cascade unless ``control.heave_design_plant = "ideal"``); the
computation per outer sample is :func:`activecab.control.outer.thesis_forces` on the
estimate: roll and pitch (complementary filter), body rates (gyros), the pose relative to
the lower frame and the strokes (position sensors), and the lower frame's acceleration
(its accelerometer, for the heave reference).
"""

from __future__ import annotations

from numba import njit

from activecab.control.estimate import Est
from activecab.control.interface import LAW_STEP, BuiltLaw, Law
from activecab.control.outer import (controller_array, controller_state, thesis_forces,
                                     thesis_reset)
from activecab.params.schema import ParameterSet

__all__ = ["LAW", "build", "reset", "step"]


def build(params: ParameterSet, options) -> BuiltLaw:
    """The outer loops' coefficients from the design procedure, and a zero state.

    Parameters
    ----------
    params : ParameterSet
    options : Settings
        ``feedback_linearisation`` is read.
    """
    return BuiltLaw(controller_array(params, options.feedback_linearisation),
                    controller_state())


@njit(cache=True)
def reset(coef, state, meas, est, pm):
    """PIDs and filters settled on the first estimate (see :func:`thesis_reset`).

    Parameters
    ----------
    coef, state : ndarray
        Coefficients and state (reset in place).
    meas : ndarray
        Measurement vector (unused).
    est : ndarray
        State estimate (:data:`~activecab.control.estimate.Est`).
    pm : ndarray
        Mechanical parameters.
    """
    thesis_reset(coef, state, est[Est.PHI], est[Est.THETA], est[Est.Z_REL], est[Est.PHI_D],
                 est[Est.THETA_D], est[Est.S1:Est.S1 + 4])


@njit(LAW_STEP, cache=True)
def step(coef, state, meas, est, pm, forces):
    """One outer sample: the four force references from the estimate.

    Parameters
    ----------
    coef, state : ndarray
        Coefficients and state.
    meas : ndarray
        Measurement vector (unused: the law reads the estimate).
    est : ndarray
        State estimate (:data:`~activecab.control.estimate.Est`).
    pm : ndarray
        Mechanical parameters.
    forces : ndarray, shape (4,)
        Receives the force references (N).
    """
    thesis_forces(coef, state, est[Est.PHI], est[Est.THETA], est[Est.R], est[Est.P],
                  est[Est.Z_REL], est[Est.PHI_D], est[Est.THETA_D], est[Est.A_LOWER],
                  est[Est.S1:Est.S1 + 4], pm, forces)


def _transmissibility(params: ParameterSet, axis: str, f_hz):
    """The sampled loop's linear prediction (:func:`activecab.control.design.transmissibility`)."""
    from activecab.control.design import transmissibility

    return transmissibility(params, axis, f_hz)


LAW = Law(
    name="thesis",
    description="the thesis' cascade (chapters 4-5): sPID on roll, pitch and relative "
                "heave, centring feedback, feedback linearisation, closed-form allocation",
    build=build, reset=reset, step=step,
    design_keys=("control.outer_bandwidth", "control.pid_damping",
                 "control.pid_integral_ratio", "control.pid_setpoint_weight",
                 "control.reference_lag_max_deg", "control.heave_hp_hz",
                 "control.heave_lp_hz"),
    transmissibility=_transmissibility)
