"""Force loops scheduled on the chamber volumes (beyond the thesis; off by default).

The IMC force loops (:mod:`activecab.control.force`, :mod:`activecab.control.modal`) are
designed on the cylinder linearised at mid-stroke (eq. 5.37). Their plant's gain from
valve command to force rate is the valve's flow gain over the chamber's compliance,
b_2 = C1 C5 of 5.37-5.38 with C1 = 4 beta_e / V_t: it grows as the piston nears an end,
where one chamber's volume shrinks to its dead volume (1 mm of piston side in the
thesis' cylinder). Linearised near the stroke's ends the loops lose their margins: the
roll loop's gain margin falls from 8.2 dB at mid-stroke to 1.6 dB 30 mm from retracted
with 27 Hz loops, and a 40 Hz loop's to 0.9 dB 10 mm from extended
(:func:`activecab.control.heave_loop.force_loop_gain` with the plant's operating point
moved); where a drive takes the strokes to their ends, the loops can fall into a limit
cycle with saturated valves.

The schedule multiplies each cylinder's command deviation from the holding command by

    sigma(x) = b_2(x_mid) / b_2(x),

the mid-stroke gain over the local one (at the quarter load; tabulated on
:data:`GRID` points over the stroke, :func:`schedule_coefficients`, interpolated
linearly at the estimate's stroke, :func:`schedule_step`), so that the loop's gain is
the one it was designed on wherever the piston is: its margins are then at least those
at mid-stroke over the whole stroke (tested). The IMC's internal model is fed with the
unscheduled command, consistent with the plant the schedule makes. The price: near the
ends the loops are slower (sigma 0.31 at 20 mm from the retracted stop and 0.015 at it,
0.53 and 0.13 at the extended end), so a law that lets
the strokes run there holds its forces less well. Measured on the forest track (60 s,
seeds 0-2): with ``examples/lqg_tuned.toml`` (40.3 Hz loops) the MPC with perfect
preview runs 2 m/s without a strike only with the schedule; the lqg and thesis laws,
whose strokes reach the ends, are worse with it (README). ``control.
force_loop_schedule`` turns it on.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from activecab.control.estimate import Est
from activecab.numerics.layout import layout
from activecab.params.schema import ParameterSet

__all__ = ["GRID", "Sched", "schedule_gain", "schedule_coefficients", "schedule_step"]

#: points of the schedule's table over the stroke
GRID = 41

Sched = layout("Sched", [("ON", 1), ("HALF", 1), ("SIGMA", GRID)],
               "The volume schedule: on (1), half the stroke (m), and sigma at GRID strokes "
               "evenly from -HALF to +HALF (from mid-stroke).")


def schedule_gain(params: ParameterSet, x) -> np.ndarray:
    """sigma(x) = b_2(mid-stroke) / b_2(x) at piston positions ``x`` (m from retracted).

    Parameters
    ----------
    params : ParameterSet
    x : array_like
    """
    from activecab.hydraulics.linear import linearize, operating_point

    mass = params.mass / 4.0
    mid = linearize(params, operating_point(params, mass=mass)).B[1, 0]
    return np.array([mid / linearize(params, operating_point(params, mass=mass, x=float(xi))
                                     ).B[1, 0] for xi in np.atleast_1d(x)])


def schedule_coefficients(params: ParameterSet) -> np.ndarray:
    """The schedule's array (:data:`Sched`); all zero (off) unless ``control.force_loop_schedule``.

    Parameters
    ----------
    params : ParameterSet
    """
    sched = np.zeros(Sched.SIZE)
    if not params.control.force_loop_schedule:
        return sched
    stroke = params.geometry.stroke
    sched[Sched.ON] = 1.0
    sched[Sched.HALF] = 0.5 * stroke
    sched[Sched.SIGMA:] = schedule_gain(params, np.linspace(0.0, stroke, GRID))
    return sched


@njit(cache=True, inline="always")
def schedule_step(sched, est, u_q, u_max, cmd):
    """Scale the four commands' deviations from ``u_q`` by sigma at the estimated strokes.

    Parameters
    ----------
    sched : ndarray
        :data:`Sched`.
    est : ndarray
        The state estimate (strokes S1..S4 from mid-stroke, m).
    u_q, u_max : float
        The holding command and the saturation (V).
    cmd : ndarray, shape (4,)
        Valve commands (V), modified and clipped to +/- ``u_max`` (sigma is 1 at
        mid-stroke, at most about 1.02 a little beyond, and falls toward either end).
    """
    if sched[Sched.ON] < 0.5:
        return
    half = sched[Sched.HALF]
    step = 2.0 * half / (GRID - 1)
    for i in range(4):
        s = min(max(est[Est.S1 + i] + half, 0.0), 2.0 * half)
        k = min(int(s / step), GRID - 2)
        f = s / step - k
        sigma = sched[Sched.SIGMA + k] + f * (sched[Sched.SIGMA + k + 1] - sched[Sched.SIGMA + k])
        cmd[i] = min(max(u_q + sigma * (cmd[i] - u_q), -u_max), u_max)
