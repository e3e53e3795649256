"""What forces the cylinders can reach from their present chamber pressures (MPC bounds).

A cylinder's force F = P_A A_A - P_B A_B moves as fast as its valve can fill and drain the
chambers. With the spool fully open either way (x_v = +/- x_v,max, the valve's port flows
q_A, q_B of :func:`activecab.hydraulics.valve.valve_flows` at the measured pressures) and
the piston at its measured position x and stroke rate x' (eqs. 5.7 and 5.9-5.10,
:func:`activecab.hydraulics.cylinder.pressure_rates`, no leakage), the force rates

    F'_up   = A_A P_A'(+x_v,max) - A_B P_B'(+x_v,max)     (the fastest rise, N/s)
    F'_down = A_B P_B'(-x_v,max) - A_A P_A'(-x_v,max)     (the fastest fall)

bound where the force can be j outer samples on,

    F - F'_down t_j  <=  F_j  <=  F + F'_up t_j,     t_j = (j + 1) T_s,

within the static limits of the supply, -P_s A_B + P_t A_A <= F_j <= P_s A_A - P_t A_B
(:func:`static_limits`), and the force rate between two samples by the same rates. The
MPC (:mod:`activecab.control.mpc`) refreshes these bounds from the pressure sensors and
the state estimate at every outer sample. With the default hardware (150 l/min valves,
a stiff oil column) the rates are some 10^7 N/s, a few hundred kN per 20 ms sample: the
bounds bind for small valves, soft oil or a cylinder moving at its flow limit.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from activecab.hydraulics.cylinder import pressure_rates
from activecab.hydraulics.valve import valve_flows
from activecab.params.flat import Cyl
from activecab.params.schema import ParameterSet

__all__ = ["force_rates", "force_rates_into", "rest_force_rates", "static_limits", "reach",
           "reach_into"]


def force_rates(params: ParameterSet, pa, pb, x, xdot) -> tuple[np.ndarray, np.ndarray]:
    """The fastest rise and fall of each cylinder's force (N/s, both >= 0).

    Parameters
    ----------
    params : ParameterSet
    pa, pb : array_like, shape (4,)
        Chamber pressures (Pa, absolute).
    x : array_like, shape (4,)
        Piston positions from fully retracted (m).
    xdot : array_like, shape (4,)
        Stroke rates (m/s, positive extending).
    """
    from activecab.params.flat import cylinder_array, hydraulics_array

    up, down = np.empty(4), np.empty(4)
    force_rates_into(cylinder_array(params), hydraulics_array(params),
                     params.hydraulics.x_v_max, *(np.ascontiguousarray(v, dtype=float)
                                                  for v in (pa, pb, x, xdot)), up, down)
    return up, down


@njit(cache=True)
def force_rates_into(c, h, x_v_max, pa, pb, x, xdot, up, down):
    """:func:`force_rates` on the flat cylinder and valve arrays, into ``up`` and ``down``.

    Parameters
    ----------
    c, h : ndarray
        :func:`~activecab.params.flat.cylinder_array`,
        :func:`~activecab.params.flat.hydraulics_array`.
    x_v_max : float
        The spool's full opening (m).
    pa, pb, x, xdot : ndarray, shape (4,)
        As :func:`force_rates`.
    up, down : ndarray, shape (4,)
        Receive the rates (N/s).
    """
    for i in range(4):
        for sign in (1.0, -1.0):
            q_a, q_b, _, _ = valve_flows(sign * x_v_max, pa[i], pb[i], h)
            dpa, dpb = pressure_rates(x[i], xdot[i], pa[i], pb[i], q_a, q_b, 0.0, c)
            rate = c[Cyl.A_A] * dpa - c[Cyl.A_B] * dpb
            if sign > 0.0:
                up[i] = max(rate, 0.0)
            else:
                down[i] = max(-rate, 0.0)


def rest_force_rates(params: ParameterSet) -> tuple[np.ndarray, np.ndarray]:
    """:func:`force_rates` at rest: static forces and pressures, mid-stroke, still.

    Parameters
    ----------
    params : ParameterSet
    """
    from activecab.hydraulics.single import static_pressures
    from activecab.mechanics.frame import static_forces

    hy = params.hydraulics
    pa, pb = np.array([static_pressures(params, f / hy.A_A) for f in static_forces(params)]).T
    return force_rates(params, pa, pb, np.full(4, 0.5 * params.geometry.stroke), np.zeros(4))


def static_limits(params: ParameterSet) -> tuple[float, float]:
    """The force a cylinder holds at most, pulling and pushing (N): chambers at P_s or P_t.

    Parameters
    ----------
    params : ParameterSet
    """
    hy = params.hydraulics
    return (-hy.P_s * hy.A_B + hy.P_t * hy.A_A, hy.P_s * hy.A_A - hy.P_t * hy.A_B)


def reach(force, up, down, ts: float, n: int, lo: float, hi: float
          ) -> tuple[np.ndarray, np.ndarray]:
    """Bounds (n, 4) on the forces of the next ``n`` samples (module docstring).

    Parameters
    ----------
    force : array_like, shape (4,)
        The forces now (N).
    up, down : array_like, shape (4,)
        :func:`force_rates`.
    ts : float
        Sample time (s).
    n : int
        Samples.
    lo, hi : float
        :func:`static_limits`.

    Returns
    -------
    lower, upper : ndarray, shape (n, 4)
        lower <= upper everywhere (a force beyond the static limits is bounded at the
        limit it passed).
    """
    lower, upper = np.empty(8 * n - 4), np.empty(8 * n - 4)
    reach_into(*(np.ascontiguousarray(v, dtype=float) for v in (force, up, down)), float(ts),
               int(n), float(lo), float(hi), np.zeros(4), 0, lower, upper)
    return lower[:4 * n].reshape(n, 4), upper[:4 * n].reshape(n, 4)


@njit(cache=True)
def reach_into(force, up, down, ts, n, lo, hi, f0, start, lower, upper):
    """:func:`reach` less ``f0``, written into the rows of a QP's bounds.

    Rows ``start + 4 j + i`` of ``lower``/``upper`` get cylinder i's bounds at step j
    (deviations from the static forces ``f0``), the ``4 (n - 1)`` rows after them the
    force rates' bounds over one sample, -down ts and up ts (the MPC's force and
    force-rate rows, :meth:`activecab.control.mpc.MpcDesign.bounds`).

    Parameters
    ----------
    force, up, down : ndarray, shape (4,)
    ts : float
    n : int
    lo, hi : float
        :func:`static_limits`.
    f0 : ndarray, shape (4,)
    start : int
    lower, upper : ndarray
        Modified in place.
    """
    for j in range(n):
        t = ts * (j + 1)
        for i in range(4):
            u = min(max(force[i] + up[i] * t, lo), hi)
            d = min(max(force[i] - down[i] * t, lo), hi)
            k = start + 4 * j + i
            lower[k] = min(d, u) - f0[i]
            upper[k] = u - f0[i]
    rate = start + 4 * n
    for j in range(n - 1):
        for i in range(4):
            lower[rate + 4 * j + i] = -down[i] * ts
            upper[rate + 4 * j + i] = up[i] * ts
