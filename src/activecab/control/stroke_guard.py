"""The stroke guard: stroke-dependent centring every law's forces pass through (beyond the thesis).

An active law isolates the cabin by letting the strokes absorb the lower frame's motion;
when the excitation exceeds the ±100 mm of stroke (the forest track at 2 m/s: the lower
frame's heave swings ±120 mm at about 1 Hz), the cylinders strike their end stops, and the
impacts, each a spike of tens of m/s^2, govern the dose while the IMC loops, with
saturated valves, fall into a limit cycle. No law can isolate what the stroke cannot
hold: the graceful answer is to follow the lower frame more, at low frequency, while the
strokes run out, and to isolate again when they come back.

The guard adds to each cylinder's force reference a centring spring and damper on its own
stroke s_i (the estimate's S_i, SD_i), scaled by the stroke usage beta:

    F_i += -beta (k_c s_i + d_c s_i'),   beta = clip((E - s_a) / (s_b - s_a), 0, 1)

with E the envelope of max_i |s_i| (a peak hold that decays by exp(-T_s / tau), tau =
``control.stroke_guard_hold_s``), s_a = ``control.stroke_guard_mm`` where it starts and
s_b = ``control.stroke_guard_full_mm`` where it is whole. At beta = 1 the heave pattern
(a quarter of the suspended mass per cylinder) sits on the guard at ``control.
stroke_guard_hz`` with damping ratio ``control.stroke_guard_zeta``: k_c = (m / 4) w^2,
d_c = 2 zeta w m / 4 (roll and pitch, with their larger corner masses, sit lower). It runs
at the outer rate after the law (or a Python controller), so every law gets it without
writing it; ``control.stroke_guard = false`` turns it off. While the strokes stay within
s_a, beta stays 0 and the laws are untouched; on the forest track at 1 m/s they reach
60-78 mm, so the guard acts there a little (0-14 % of A(8) at 1 and 1.5 m/s, README).
:func:`stroke_usage` (the envelope and beta) is shared with the thesis law's softening
(:mod:`activecab.control.laws.thesis`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from activecab.control.estimate import Est
from activecab.numerics.layout import layout
from activecab.params.schema import ParameterSet

__all__ = ["Guard", "usage_coefficients", "stroke_usage", "guard_coefficients",
           "guard_forces"]

Guard = layout("Guard", [("ON", 1), ("S_A", 1), ("S_B", 1), ("DECAY", 1), ("K", 1),
                         ("C", 1), ("ENV", 1), ("BETA", 1)],
               "The stroke guard: on (1), onset and full usage (m from mid-stroke), the "
               "envelope's decay per outer sample, centring spring (N/m) and damper "
               "(N s/m) per cylinder; its state: the envelope (m) and beta.")


def usage_coefficients(params: ParameterSet) -> tuple[float, float, float]:
    """The stroke usage's onset s_a and full usage s_b (m) and its decay per outer sample.

    Parameters
    ----------
    params : ParameterSet
        ``control.stroke_guard_mm``, ``stroke_guard_full_mm`` and ``stroke_guard_hold_s``.

    Returns
    -------
    s_a, s_b, decay : float
    """
    from activecab.errors import InputError

    c = params.control
    if c.stroke_guard_full_mm <= c.stroke_guard_mm:
        raise InputError("control.stroke_guard_full_mm", c.stroke_guard_full_mm,
                         f"a stroke above control.stroke_guard_mm = {c.stroke_guard_mm} mm")
    ts = c.inner_ts * round(c.outer_ts / c.inner_ts)
    return 1e-3 * c.stroke_guard_mm, 1e-3 * c.stroke_guard_full_mm, math.exp(
        -ts / c.stroke_guard_hold_s)


@njit(cache=True, inline="always")
def stroke_usage(est, env, decay, s_a, s_b):
    """The envelope E of max_i |s_i| and the usage beta of the module docstring.

    Parameters
    ----------
    est : ndarray
        State estimate (strokes S1..S4).
    env : float
        The envelope at the previous outer sample (m).
    decay, s_a, s_b : float
        :func:`usage_coefficients`.

    Returns
    -------
    env, beta : float
        The envelope now (m) and beta in [0, 1].
    """
    peak = 0.0
    for i in range(4):
        peak = max(peak, abs(est[Est.S1 + i]))
    env = max(peak, env * decay)
    beta = min(max((env - s_a) / (s_b - s_a), 0.0), 1.0)
    return env, beta


def guard_coefficients(params: ParameterSet) -> np.ndarray:
    """The guard's coefficients and state (:data:`Guard`) from ``params.control``.

    Parameters
    ----------
    params : ParameterSet

    Returns
    -------
    ndarray, shape (Guard.SIZE,)
        All zero (off) when ``control.stroke_guard`` is false.
    """
    c = params.control
    g = np.zeros(Guard.SIZE)
    if not c.stroke_guard:
        return g
    w = 2.0 * math.pi * c.stroke_guard_hz
    m_q = 0.25 * params.mass
    g[Guard.ON] = 1.0
    g[Guard.S_A], g[Guard.S_B], g[Guard.DECAY] = usage_coefficients(params)
    g[Guard.K] = m_q * w * w
    g[Guard.C] = 2.0 * c.stroke_guard_zeta * w * m_q
    return g


@njit(cache=True, inline="always")
def guard_forces(guard, est, forces):
    """Update the envelope and add the guard's forces (N) to the references, in place.

    Parameters
    ----------
    guard : ndarray
        Coefficients and state (:data:`Guard`).
    est : ndarray
        State estimate (strokes S1..S4, stroke velocities SD1..SD4).
    forces : ndarray, shape (4,)
        The law's force references, modified.
    """
    if guard[Guard.ON] < 0.5:
        return
    env, beta = stroke_usage(est, guard[Guard.ENV], guard[Guard.DECAY], guard[Guard.S_A],
                             guard[Guard.S_B])
    guard[Guard.ENV], guard[Guard.BETA] = env, beta
    if beta > 0.0:
        k, c = beta * guard[Guard.K], beta * guard[Guard.C]
        for i in range(4):
            forces[i] -= k * est[Est.S1 + i] + c * est[Est.SD1 + i]
