"""The thesis' outer loops (chapters 4-5): set-point weighted PIDs on roll, pitch and the
relative heave, centring feedback, feedback linearisation and the closed-form allocation.

The design is :func:`activecab.control.outer.controller_array` (Tables 4.1-4.3, with the
heave loop designed on the cascade unless ``control.heave_design_plant = "ideal"``); the
computation per outer sample is :func:`activecab.control.outer.thesis_forces` on the
estimate: roll and pitch (complementary filter), body rates (gyros), the pose relative to
the lower frame and the strokes (position sensors), and the lower frame's acceleration
(its accelerometer, for the heave reference).

Softening (beyond the thesis). When the excitation exceeds the stroke (the forest track at
2 m/s), the printed law strikes its end stops and falls into a limit cycle: its 15 rad/s
roll and pitch loops, with the valves saturated, keep driving the cylinders from stop to
stop (seed 1: A(8) 15 m/s^2 for the rest of the drive). A lower outer bandwidth avoids it
(6 rad/s: 1.65) but costs comfort wherever the strokes suffice. So the law's forces beyond
the static ones F_0 (the weight on each cylinder at rest, mid-stroke) are scaled by the
stroke usage beta of :mod:`activecab.control.stroke_guard` (its envelope of the largest
stroke, its onset and full usage):

    F_i = F_0,i + (1 - sigma beta) (F_law,i - F_0,i),   sigma = ``control.thesis_soften``

a loop gain reduced towards the guard's centring as the strokes run out, and restored as
they come back. Within the onset (40 mm), beta = 0 and the law is the thesis'; sigma = 0
is the law as printed. Measured (60 s, seeds 0 / 1 / 2, A(8) m/s^2): at 2 m/s 2.07 / 14.9
/ 1.19 printed, 1.80 / 1.63 / 1.06 with sigma = 0.8 (seed 1 touches its stops twice,
101 mm, and recovers); at 1 m/s 0.425 / 0.356 / 0.375 and 0.407 / 0.353 / 0.374 (before
the drive's fidelity fixes of issue 17; seed 0 after them 0.426 and 0.408). The
softening is the thesis law's own: applied to the skyhook laws, whose centring is part of
their force, it takes that centring away and makes them strike (2 m/s seed 0: 1.96 -> 7.0).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from activecab.control.estimate import Est
from activecab.control.interface import LAW_STEP, BuiltLaw, Law
from activecab.control.outer import (Ctl, CState, controller_array, controller_state,
                                     thesis_forces, thesis_reset)
from activecab.control.stroke_guard import stroke_usage, usage_coefficients
from activecab.mechanics.frame import static_forces
from activecab.numerics.layout import layout
from activecab.params.schema import ParameterSet

__all__ = ["LAW", "Soft", "SoftState", "build", "reset", "step"]

Soft = layout("Soft", [("SIGMA", 1), ("S_A", 1), ("S_B", 1), ("DECAY", 1), ("F0", 4)],
              "The softening's coefficients, after the outer loops' (Ctl.SIZE on): sigma, "
              "the usage's onset and full usage (m), its decay per outer sample, the static "
              "forces F_0 (N).")
SoftState = layout("SoftState", [("ENV", 1), ("BETA", 1)],
                   "The softening's state, after the outer loops' (CState.SIZE on): the "
                   "stroke envelope (m) and beta.")
_C0, _S0 = int(Ctl.SIZE), int(CState.SIZE)


def build(params: ParameterSet, options) -> BuiltLaw:
    """The outer loops' coefficients from the design procedure, and a zero state.

    Parameters
    ----------
    params : ParameterSet
    options : Settings
        ``feedback_linearisation`` is read.

    Returns
    -------
    BuiltLaw
        Coefficients: the outer loops' (:class:`~activecab.control.outer.Ctl`), then the
        softening's (:data:`Soft`); state likewise (:class:`~activecab.control.outer.CState`,
        :data:`SoftState`).
    """
    soft = np.zeros(Soft.SIZE)
    soft[Soft.SIGMA] = params.control.thesis_soften
    soft[Soft.S_A], soft[Soft.S_B], soft[Soft.DECAY] = usage_coefficients(params)
    soft[Soft.F0:Soft.F0 + 4] = static_forces(params)
    return BuiltLaw(np.concatenate([controller_array(params, options.feedback_linearisation),
                                    soft]),
                    np.concatenate([controller_state(), np.zeros(SoftState.SIZE)]))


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
    state[_S0 + SoftState.ENV] = 0.0
    state[_S0 + SoftState.BETA] = 0.0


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
        Receives the force references (N), softened (module docstring).
    """
    thesis_forces(coef, state, est[Est.PHI], est[Est.THETA], est[Est.R], est[Est.P],
                  est[Est.Z_REL], est[Est.PHI_D], est[Est.THETA_D], est[Est.A_LOWER],
                  est[Est.S1:Est.S1 + 4], pm, forces)
    env, beta = stroke_usage(est, state[_S0 + SoftState.ENV], coef[_C0 + Soft.DECAY],
                             coef[_C0 + Soft.S_A], coef[_C0 + Soft.S_B])
    state[_S0 + SoftState.ENV], state[_S0 + SoftState.BETA] = env, beta
    keep = 1.0 - coef[_C0 + Soft.SIGMA] * beta
    if keep < 1.0:
        for i in range(4):
            f0 = coef[_C0 + Soft.F0 + i]
            forces[i] = f0 + keep * (forces[i] - f0)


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
