"""The simplified model of 5.4.1: steady-state flow, load pressure P_L (eqs. 5.10-5.31).

Valve dynamics neglected (x_v = K U, 5.9) and the compression flow of the chambers
ignored in the flow law (5.10): the flow continuity alpha Q_A = -Q_B through the valve
(5.13) fixes both chamber pressures as functions of the load pressure
P_L = F_L / A_A = P_A - alpha P_B (5.18), and the flow becomes (5.26-5.28)

    Q_A = K_L U sqrt(P_s - alpha P_t - P_L)        U >= 0
    Q_A = K_L U sqrt(P_L + alpha P_s - P_t)        U < 0

with K_L = sigma R_va K / sqrt(alpha^3 + sigma^2).

The load pressure builds up as (5.29-5.31)

    P_L' = beta / (V_A1 Gamma) [(Gamma + alpha^2) Q_A - (Gamma + alpha) Q_C
                                - (Gamma + alpha^2) A_A x']

with V_A1 = V_A0 + A_A x, V_B1 = V_B0 - A_B x and Gamma = V_B1 / V_A1 (5.30), and the load
m x'' = A_A P_L - d x' - f_e (5.5). States (:class:`Simp`): x, x', P_L.

Slips in the print (each checked numerically in tests/hydraulics/test_simplified.py by
inserting the pressures back into 5.13 and 5.18):

- 5.21-5.22 print P_A = (alpha^3 P_s + alpha sigma^2 P_T + sigma^2 P_T)/... and
  P_B = (alpha^2 P_s + sigma^2 P_T + alpha^2 P_T)/...; solving 5.15-5.16 with 5.18 gives
  P_A = (alpha^3 P_s + alpha sigma^2 P_t + sigma^2 P_L) / (alpha^3 + sigma^2) and
  P_B = (alpha^2 P_s + sigma^2 P_t - alpha^2 P_L) / (alpha^3 + sigma^2): the last term
  carries P_L, not P_T (and its sign is minus in P_B).
- 5.23, 5.25 print sqrt((...)/alpha^3 + sigma^2): the denominator is (alpha^3 + sigma^2).
- Leakage: 5.31 uses C_L P_L; with the laminar cross-port leakage Q_C = C_L (P_A - P_B) of
  :mod:`~activecab.hydraulics.orifice` and the steady-state pressures above,
  Q_C = C_L (P_A - P_B)(P_L), whose slope dQ_C/dP_L = C_L (sigma^2 + alpha^2) /
  (alpha^3 + sigma^2) is the same for both spool directions.
"""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np
from numba import njit

from activecab.hydraulics.cylinder import end_stop, working_volumes
from activecab.hydraulics.single import Load
from activecab.params.flat import Cyl, Hyd
from activecab.params.schema import ParameterSet

__all__ = ["Simp", "flow_gain", "steady_pressures", "load_flow", "simplified_rhs",
           "simplified_leakage", "initial_state"]


class Simp(IntEnum):
    """State of the simplified model."""

    X = 0
    V = 1
    P_L = 2
    SIZE = 3


@njit(cache=True)
def _ratios(c, h):
    alpha = c[Cyl.A_B] / c[Cyl.A_A]
    sigma = h[Hyd.R_VB] / h[Hyd.R_VA]
    return alpha, sigma


@njit(cache=True)
def flow_gain(c, h):
    """K_L = sigma R_va K / sqrt(alpha^3 + sigma^2) (m^3/(s V sqrt(Pa))), eq. 5.26.

    Parameters
    ----------
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    """
    alpha, sigma = _ratios(c, h)
    return sigma * h[Hyd.R_VA] * h[Hyd.K_V] / math.sqrt(alpha**3 + sigma * sigma)


@njit(cache=True)
def steady_pressures(p_l, u, c, h):
    """Chamber pressures (P_A, P_B) of the steady flow at load pressure ``p_l`` (corrected
    5.21-5.22; for ``u < 0`` the corresponding relations of 5.4.1.2).

    Parameters
    ----------
    p_l : float
        Load pressure (Pa).
    u : float
        Valve command (V); its sign selects the spool direction.
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    """
    alpha, sigma = _ratios(c, h)
    s2 = sigma * sigma
    den = alpha**3 + s2
    ps, pt = h[Hyd.P_S], h[Hyd.P_T]
    if u >= 0.0:
        pa = (s2 * p_l + alpha * s2 * pt + alpha**3 * ps) / den
        pb = (alpha * alpha * ps + s2 * pt - alpha * alpha * p_l) / den
    else:
        pb = (alpha * alpha * pt + s2 * ps - alpha * alpha * p_l) / den
        pa = p_l + alpha * pb
    return pa, pb


@njit(cache=True)
def load_flow(u, p_l, c, h):
    """Flow into chamber A of the simplified model (m^3/s), eqs. 5.27-5.28.

    ``u`` is saturated at +/- U_max; a negative square-root argument (the load pressure
    beyond what the supply can move) gives no flow.

    Parameters
    ----------
    u : float
        Valve command (V).
    p_l : float
        Load pressure (Pa).
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    """
    alpha, _ = _ratios(c, h)
    us = min(max(u, -h[Hyd.U_MAX]), h[Hyd.U_MAX])
    ps, pt = h[Hyd.P_S], h[Hyd.P_T]
    if us >= 0.0:
        arg = ps - alpha * pt - p_l
    else:
        arg = p_l + alpha * ps - pt
    return flow_gain(c, h) * us * math.sqrt(max(arg, 0.0))


@njit(cache=True)
def simplified_leakage(p_l, u, c, h):
    """Q_C = C_L (P_A - P_B) at the steady-state pressures of ``p_l`` (m^3/s).

    Parameters
    ----------
    p_l : float
        Load pressure (Pa).
    u : float
        Valve command (V); its sign selects the spool direction.
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    """
    pa, pb = steady_pressures(p_l, u, c, h)
    return h[Hyd.C_L] * (pa - pb)


@njit(cache=True)
def simplified_rhs(y, u, c, h, load, out):
    """Derivative of the simplified model's state ``y`` (:class:`Simp`), in place (5.31).

    Parameters
    ----------
    y : ndarray
        State (:class:`Simp`).
    u : float
        Valve command (V).
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    load : ndarray
        The load (:class:`~activecab.hydraulics.single.Load`).
    out : ndarray
        Receives the derivative, same layout as ``y``.
    """
    alpha, _ = _ratios(c, h)
    x, v, p_l = y[Simp.X], y[Simp.V], y[Simp.P_L]
    a_a = c[Cyl.A_A]
    acc = (a_a * p_l - c[Cyl.FRICTION] * v - load[Load.F_EXT]) / load[Load.MASS]
    xdot, acc = end_stop(x, v, acc, c)
    v_a1, v_b1 = working_volumes(x, c)
    gam = v_b1 / v_a1
    q_a = load_flow(u, p_l, c, h)
    q_c = simplified_leakage(p_l, u, c, h)
    out[Simp.X] = xdot
    out[Simp.V] = acc
    out[Simp.P_L] = c[Cyl.BETA] / (v_a1 * gam) * ((gam + alpha**2) * q_a
                                                    - (gam + alpha) * q_c
                                                    - (gam + alpha**2) * a_a * xdot)


def initial_state(params: ParameterSet, p_l: float, x: float | None = None) -> np.ndarray:
    """A simplified-model state at rest at load pressure ``p_l`` (default mid-stroke).

    Parameters
    ----------
    params : ParameterSet
    p_l : float
        Load pressure (Pa).
    x : float, optional
        Piston position (m).
    """
    y = np.zeros(Simp.SIZE)
    y[Simp.X] = 0.5 * params.geometry.stroke if x is None else x
    y[Simp.P_L] = p_l
    return y
