"""The log's columns as named series: what each column of a run's log is, with its unit.

:func:`log_series` turns rows of the compiled loop's log
(:data:`~activecab.simulation.kernel.Log`, optionally followed by the state estimate) into
a :class:`~activecab.simulation.results.TimeSeries`: the whole log of a run
(:meth:`activecab.simulation.cascade.Cascade.result`) or one chunk of it as it comes
(:mod:`activecab.simulation.stream`).
"""

from __future__ import annotations

import numpy as np

from activecab.control.estimate import ESTIMATE_UNITS, Est
from activecab.mechanics.frame import Dist, State
from activecab.simulation.kernel import Log
from activecab.simulation.results import TimeSeries

__all__ = ["log_series"]


def log_series(L: np.ndarray, attrs: dict | None = None) -> TimeSeries:
    """Rows of the log as named series with units and descriptions.

    Parameters
    ----------
    L : ndarray, shape (N, Log.SIZE) or (N, Log.SIZE + Est.SIZE)
        Log rows (the wider form holds the state estimate after the log's columns).
    attrs : dict, optional
        The run's provenance.
    """
    attrs = {} if attrs is None else attrs
    ts = TimeSeries(L[:, Log.T].copy(), attrs=dict(attrs))
    f = lambda i: L[:, Log.FRAME + i]  # noqa: E731
    d = lambda i: L[:, Log.DFRAME + i]  # noqa: E731
    ts.add("z_e", f(State.Z_E), "m", "upper-frame heave of O, earth frame")
    ts.add("v_bz", f(State.V_BZ), "m/s", "upper-frame heave velocity, body frame")
    ts.add("phi", f(State.PHI), "rad", "upper-frame roll")
    ts.add("r", f(State.R), "rad/s", "upper-frame body roll rate")
    ts.add("theta", f(State.THETA), "rad", "upper-frame pitch")
    ts.add("p", f(State.P), "rad/s", "upper-frame body pitch rate")
    ts.add("phi_delta", f(State.PHI_D), "rad", "roll of upper over lower frame")
    ts.add("theta_delta", f(State.THETA_D), "rad", "pitch of upper over lower frame")
    rate = "of the logged trajectory (a central difference, second order)"
    ts.add("v_bz_dot", d(State.V_BZ), "m/s^2", f"body heave acceleration {rate}")
    ts.add("r_dot", d(State.R), "rad/s^2", f"body roll acceleration {rate}")
    ts.add("p_dot", d(State.P), "rad/s^2", f"body pitch acceleration {rate}")
    w = L[:, Log.W:Log.W + Dist.SIZE]
    ts.add("z_l", w[:, Dist.Z_L], "m", "lower-frame heave")
    ts.add("z_l_dot", w[:, Dist.Z_L_DOT], "m/s", "lower-frame heave velocity")
    ts.add("phi_l", w[:, Dist.PHI_L], "rad", "lower-frame roll")
    ts.add("phi_l_dot", w[:, Dist.PHI_L_DOT], "rad/s", "lower-frame roll rate")
    ts.add("theta_l", w[:, Dist.THETA_L], "rad", "lower-frame pitch")
    ts.add("theta_l_dot", w[:, Dist.THETA_L_DOT], "rad/s", "lower-frame pitch rate")
    ts.add("z_l_ddot", L[:, Log.A_L], "m/s^2", "lower-frame heave acceleration")
    ts.add("x_l_ddot", w[:, Dist.A_X], "m/s^2",
           "lower-frame longitudinal acceleration at the mount (x backward)")
    ts.add("y_l_ddot", w[:, Dist.A_Y], "m/s^2",
           "lower-frame lateral acceleration at the mount (y right)")
    four = "cylinders 1 FL, 2 FR, 3 RL, 4 RR"
    ts.add("x_cyl", L[:, Log.X:Log.X + 4], "m", f"cylinder positions from retracted; {four}")
    ts.add("force", L[:, Log.F:Log.F + 4], "N", f"cylinder forces on the frame; {four}")
    ts.add("force_ref", L[:, Log.F_REF:Log.F_REF + 4], "N", f"force references; {four}")
    ts.add("u_valve", L[:, Log.U:Log.U + 4], "V", f"valve commands; {four}")
    ts.add("p_a", L[:, Log.PA:Log.PA + 4], "Pa", f"piston-side pressures; {four}")
    ts.add("p_b", L[:, Log.PB:Log.PB + 4], "Pa", f"rod-side pressures; {four}")
    ts.add("q_a", L[:, Log.Q_A:Log.Q_A + 4], "m^3/s", f"flows into A; {four}")
    ts.add("q_supply", L[:, Log.Q_SUP:Log.Q_SUP + 4], "m^3/s",
           f"flows drawn from the supply; {four}")
    if L.shape[1] >= Log.SIZE + Est.SIZE:
        e = L[:, Log.SIZE:]
        for name, unit in ESTIMATE_UNITS.items():
            i = int(Est[name])
            wide = name in ("S1", "SD1", "F1")
            ts.add(f"est_{name.lower().rstrip('1')}", e[:, i:i + 4] if wide else e[:, i],
                   unit, f"state estimate {name} (control.estimate)"
                   + (f"; {four}" if wide else ""))
    return ts
