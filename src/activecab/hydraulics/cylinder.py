"""The asymmetric cylinder: chamber volumes, pressure build-up, force, end stops
(thesis 5.2-5.3, eqs. 5.1, 5.4-5.5, 5.7-5.8, figs. 5.6-5.8).

The cylinder position x runs from 0 (fully retracted) to the stroke; mid-stroke is the
rest position of the suspension. Case I of 5.3 (variable volumes, hoses neglected):
V_A = A_A (dead_A + x), V_B = A_B (stroke + dead_B - x). Case II (eq. 5.8): the constant
volumes V_01 = A_A (dead_A + stroke), V_02 = A_B (stroke + dead_B), the largest of each
chamber (5.3.2).

Pressure build-up (continuity, eq. 5.1 with 5.4/5.7):

    P_A' = beta / V_A (Q_A - A_A x' - Q_C)
    P_B' = beta / V_B (Q_B + A_B x' + Q_C)

with Q_A, Q_B the flows *into* the chambers (:func:`~activecab.hydraulics.orifice.valve_flows`)
and Q_C the leakage from A to B. Eq. 5.8 as printed has both the valve term and the piston
term of P_B' with the wrong sign (R_vb x_v sqrt(P_B - P_t) - x' A_B ...): for x_v > 0 the
B->T landing drains B, and extending compresses B, so P_B' = beta/V_02 (-R_vb x_v
sqrt(P_B - P_t) + x' A_B + Q_C), as in 5.7. Checked by the continuity test (valve closed:
P_B rises as the piston extends, exactly as beta ln(V_B0 / V_B)).

Pressure floor: a chamber cannot hold tension; below ``p_floor`` (near cavitation) the
oil column breaks, and the pressure is held at the floor instead of going negative
(:func:`pressure_rates` stops a further fall, :func:`clamp_pressure` projects after a
step). Friction: 5.2 assumption 6 neglects it; ``viscous_friction`` (N s/m) adds the seals'
viscous friction f_f = d x' of eq. 5.5 (set it to 0 for the thesis' model).

End stops (figs. 5.6-5.8): at x = 0 or x = stroke, a velocity or acceleration pushing
further out is set to zero (:func:`end_stop`, :func:`clamp_stroke`); nothing integrates
behind the stop, so the piston leaves the stop as soon as the net force reverses.
"""

from __future__ import annotations

from numba import njit

from activecab.params.flat import Cyl

__all__ = ["chamber_volumes", "working_volumes", "pressure_rates", "piston_force",
           "end_stop", "clamp_stroke", "clamp_pressure"]


@njit(cache=True)
def chamber_volumes(x, c):
    """Chamber volumes (V_A, V_B) in m^3 at cylinder position ``x`` (m), case I of 5.3.2.

    Parameters
    ----------
    x : float
        Cylinder position from fully retracted (m).
    c : ndarray
        Cylinder parameters (:func:`activecab.params.flat.cylinder_array`).
    """
    v_a = c[Cyl.A_A] * (c[Cyl.DEAD_A] + x)
    v_b = c[Cyl.A_B] * (c[Cyl.STROKE] + c[Cyl.DEAD_B] - x)
    return v_a, v_b


@njit(cache=True)
def working_volumes(x, c):
    """The chamber volumes the pressure build-up uses: case I (eq. 5.7) or II (eq. 5.8).

    ``c[Cyl.VOLUME_CASE]`` selects: 1 the variable volumes of :func:`chamber_volumes`
    (clipped to the stroke), 2 the constant V_01 = A_A (dead_A + stroke) and
    V_02 = A_B (stroke + dead_B).

    Parameters
    ----------
    x : float
        Piston position from fully retracted (m).
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    """
    if c[Cyl.VOLUME_CASE] == 2.0:
        return (c[Cyl.A_A] * (c[Cyl.DEAD_A] + c[Cyl.STROKE]),
                c[Cyl.A_B] * (c[Cyl.STROKE] + c[Cyl.DEAD_B]))
    xs = min(max(x, 0.0), c[Cyl.STROKE])
    return chamber_volumes(xs, c)


@njit(cache=True)
def pressure_rates(x, xdot, pa, pb, q_a, q_b, q_c, c):
    """Chamber pressure derivatives (P_A', P_B') in Pa/s (eqs. 5.1, 5.7 / 5.8).

    Parameters
    ----------
    x, xdot : float
        Cylinder position (m) and velocity (m/s, positive extending).
    pa, pb : float
        Chamber pressures (Pa, absolute).
    q_a, q_b : float
        Valve flows into chambers A and B (m^3/s).
    q_c : float
        Leakage from A to B (m^3/s).
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    """
    v_a, v_b = working_volumes(x, c)
    beta = c[Cyl.BETA]
    dpa = beta / v_a * (q_a - c[Cyl.A_A] * xdot - q_c)
    dpb = beta / v_b * (q_b + c[Cyl.A_B] * xdot + q_c)
    floor = c[Cyl.P_FLOOR]
    if pa <= floor and dpa < 0.0:
        dpa = 0.0
    if pb <= floor and dpb < 0.0:
        dpb = 0.0
    return dpa, dpb


@njit(cache=True)
def piston_force(pa, pb, xdot, c):
    """Net cylinder force on the load, P_A A_A - P_B A_B - d x' (N), eq. 5.5.

    Parameters
    ----------
    pa, pb : float
        Chamber pressures (Pa, absolute).
    xdot : float
        Piston velocity (m/s).
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    """
    return pa * c[Cyl.A_A] - pb * c[Cyl.A_B] - c[Cyl.FRICTION] * xdot


@njit(cache=True)
def end_stop(x, v, a, c):
    """Velocity and acceleration at the end stops (the logic of fig. 5.6).

    Returns (x', v'): at x <= 0 a velocity or acceleration into the stop is zeroed, and
    likewise at x >= stroke; elsewhere (v, a).

    Parameters
    ----------
    x : float
        Piston position from fully retracted (m).
    v : float
        Piston velocity (m/s).
    a : float
        Piston acceleration without the stops (m/s^2).
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    """
    if x <= 0.0 and v <= 0.0:
        return 0.0, max(a, 0.0)
    if x >= c[Cyl.STROKE] and v >= 0.0:
        return 0.0, min(a, 0.0)
    return v, a


@njit(cache=True)
def clamp_stroke(x, v, c):
    """Project (x, v) onto the stroke: x in [0, stroke], velocity into a stop zeroed.

    Parameters
    ----------
    x : float
        Piston position from fully retracted (m).
    v : float
        Piston velocity (m/s).
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    """
    if x <= 0.0:
        return 0.0, max(v, 0.0)
    if x >= c[Cyl.STROKE]:
        return c[Cyl.STROKE], min(v, 0.0)
    return x, v


@njit(cache=True)
def clamp_pressure(p, c):
    """A chamber pressure held at or above the floor ``p_floor`` (Pa).

    Parameters
    ----------
    p : float
        Chamber pressure (Pa).
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    """
    return max(p, c[Cyl.P_FLOOR])
