"""The cylinder with its valve closed (thesis 1.4, 3.10.1): a sealed, compressible column.

With the zero-lapped valve closed and no leakage, each chamber keeps its mass of oil. For a
constant bulk modulus, beta = -V dP/dV integrates to

    P = P_0 - beta ln(V / V_0)

so the force F = P_A A_A - P_B A_B - c x' (eq. 5.5 with viscous friction c) is an exact,
nonlinear function of the displacement from the position x_0 where the valve closed: no
extra states. Its small-displacement stiffness is the familiar oil-column stiffness
beta (A_A^2 / V_A + A_B^2 / V_B). The thesis models "valve closed" by copying the lower
frame's acceleration onto the upper frame (3.10.1); this law lets the upper frame follow
the lower one through the oil's real compliance instead, so the study can show how closely.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from activecab.hydraulics.cylinder import chamber_volumes
from activecab.params.flat import Cyl

__all__ = ["sealed_pressures", "valve_closed_force", "oil_column_stiffness",
           "holding_pressures"]


@njit(cache=True)
def sealed_pressures(x, x0, p_a0, p_b0, c):
    """Chamber pressures (P_A, P_B) in Pa of a sealed cylinder moved from ``x0`` to ``x``.

    Pressures are floored at the cavitation floor ``c[Cyl.P_FLOOR]``, never negative.

    Parameters
    ----------
    x, x0 : float
        Cylinder position now and where the valve closed (m, from fully retracted).
    p_a0, p_b0 : float
        Chamber pressures when the valve closed (Pa).
    c : ndarray
        Cylinder parameters (:func:`activecab.params.flat.cylinder_array`).
    """
    v_a, v_b = chamber_volumes(x, c)
    v_a0, v_b0 = chamber_volumes(x0, c)
    beta = c[Cyl.BETA]
    p_a = max(p_a0 - beta * math.log(v_a / v_a0), c[Cyl.P_FLOOR])
    p_b = max(p_b0 - beta * math.log(v_b / v_b0), c[Cyl.P_FLOOR])
    return p_a, p_b


@njit(cache=True)
def valve_closed_force(x, x_dot, x0, p_a0, p_b0, c):
    """Force (N) of a cylinder whose valve closed at ``x0`` with pressures ``p_a0, p_b0``.

    Parameters
    ----------
    x, x_dot : float
        Cylinder position from fully retracted (m) and its rate (m/s).
    x0 : float
        Position where the valve closed (m).
    p_a0, p_b0 : float
        Chamber pressures at ``x0`` (Pa).
    c : ndarray
        Cylinder parameters (:func:`activecab.params.flat.cylinder_array`).
    """
    p_a, p_b = sealed_pressures(x, x0, p_a0, p_b0, c)
    return p_a * c[Cyl.A_A] - p_b * c[Cyl.A_B] - c[Cyl.FRICTION] * x_dot


def oil_column_stiffness(x, c) -> float:
    """Small-displacement stiffness beta (A_A^2/V_A + A_B^2/V_B) of a sealed cylinder (N/m).

    Parameters
    ----------
    x : float
        Cylinder position (m, from fully retracted).
    c : ndarray
        Cylinder parameters (:func:`activecab.params.flat.cylinder_array`).
    """
    v_a, v_b = chamber_volumes(x, c)
    return float(c[Cyl.BETA] * (c[Cyl.A_A] ** 2 / v_a + c[Cyl.A_B] ** 2 / v_b))


def holding_pressures(force, p_b, c) -> tuple[np.ndarray, np.ndarray]:
    """Piston-side pressures that hold ``force`` with a given rod-side pressure.

    Parameters
    ----------
    force : array_like
        Cylinder forces to hold (N).
    p_b : float or array_like
        Rod-side pressures (Pa).
    c : ndarray
        Cylinder parameters (:func:`activecab.params.flat.cylinder_array`).

    Returns
    -------
    p_a, p_b : ndarray
        Piston-side and rod-side pressures (Pa).
    """
    force = np.asarray(force, float)
    p_b = np.broadcast_to(np.asarray(p_b, float), force.shape)
    return (force + p_b * c[Cyl.A_B]) / c[Cyl.A_A], p_b.copy()
