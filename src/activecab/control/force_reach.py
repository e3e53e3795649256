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

from activecab.params.schema import ParameterSet

__all__ = ["force_rates", "rest_force_rates", "static_limits", "reach"]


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
    from activecab.hydraulics.cylinder import pressure_rates
    from activecab.hydraulics.valve import valve_flows
    from activecab.params.flat import cylinder_array, hydraulics_array

    c, h = cylinder_array(params), hydraulics_array(params)
    hy = params.hydraulics
    up, down = np.empty(4), np.empty(4)
    for i in range(4):
        rates = []
        for xv in (hy.x_v_max, -hy.x_v_max):
            q_a, q_b, _, _ = valve_flows(xv, float(pa[i]), float(pb[i]), h)
            dpa, dpb = pressure_rates(float(x[i]), float(xdot[i]), float(pa[i]),
                                      float(pb[i]), q_a, q_b, 0.0, c)
            rates.append(hy.A_A * dpa - hy.A_B * dpb)
        up[i], down[i] = max(rates[0], 0.0), max(-rates[1], 0.0)
    return up, down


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
    t = ts * np.arange(1, n + 1)[:, None]
    f = np.asarray(force, float)[None, :]
    upper = np.clip(f + np.asarray(up, float)[None, :] * t, lo, hi)
    lower = np.clip(f - np.asarray(down, float)[None, :] * t, lo, hi)
    return np.minimum(lower, upper), upper
