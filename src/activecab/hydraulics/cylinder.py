"""The asymmetric cylinder: chamber volumes (thesis 5.2-5.3).

The cylinder position x runs from 0 (fully retracted) to the stroke; mid-stroke is the
rest position of the suspension. Case I of 5.3 (variable volumes, hoses neglected):
V_A = A_A (dead_A + x), V_B = A_B (stroke + dead_B - x).
"""

from __future__ import annotations

from numba import njit

from activecab.params.flat import Cyl

__all__ = ["chamber_volumes"]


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
