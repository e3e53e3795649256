"""Spool dynamics of the proportional valve (thesis 5.2.2, eq. 5.6).

First order:  x_v' = (K U - x_v) / t
Second order: x_v'' = K omega_v^2 U - 2 zeta omega_v x_v' - omega_v^2 x_v

with K = x_vmax / U_max = 8.3333e-4 m/V, omega_v = 2 pi 70 Hz, zeta = 1. The command is
saturated at +/- U_max, and the spool cannot travel past +/- x_vmax (an end stop: at the
limit the spool velocity is zeroed, see :func:`clamp_spool`).

Time constant: 5.2.2 prints t = 1/(zeta omega_v) = 0.00318 s, but with omega_v = 70 Hz =
439.8 rad/s, 1/omega_v = 0.00227 s (0.00318 s is 1/(2 pi 50 Hz)). We use
t = 1/(2 pi 70 Hz) = 0.00227 s (``hydraulics.valve_tau``), so that the first-order model has
the same 70 Hz corner as the second-order one.
"""

from __future__ import annotations

import functools
import math

import control
import numpy as np
from numba import njit
from scipy.linalg import expm

from activecab.hydraulics.orifice import orifice_flows
from activecab.hydraulics.real_valve import real_valve_flows
from activecab.params.flat import Hyd
from activecab.params.schema import ParameterSet

__all__ = ["saturate", "valve_rhs", "clamp_spool", "valve_tf", "valve_flows",
           "valve_step_matrices", "valve_advance"]


@njit(cache=True)
def saturate(u, h):
    """The valve command clipped to +/- U_max (V).

    Parameters
    ----------
    u : float
        Valve command (V).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    """
    u_max = h[Hyd.U_MAX]
    return min(max(u, -u_max), u_max)


@njit(cache=True)
def valve_rhs(xv, xvd, u, h):
    """Spool derivatives (x_v', x_v'') of eq. 5.6 for the command ``u`` (V).

    The command is saturated at +/- U_max. For the first-order model the second state is
    unused and its derivative is 0. At the travel limit +/- x_vmax a motion further out is
    stopped (no wind-up: the spool leaves the limit as soon as the command reverses).

    Parameters
    ----------
    xv : float
        Spool displacement (m).
    xvd : float
        Spool velocity (m/s).
    u : float
        Valve command (V).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    """
    us = saturate(u, h)
    k = h[Hyd.K_V]
    xmax = h[Hyd.X_VMAX]
    if h[Hyd.ORDER] == 1.0:
        d1 = (k * us - xv) / h[Hyd.TAU_V]
        if (xv >= xmax and d1 > 0.0) or (xv <= -xmax and d1 < 0.0):
            d1 = 0.0
        return d1, 0.0
    w = h[Hyd.OMEGA_V]
    d2 = w * w * (k * us - xv) - 2.0 * h[Hyd.ZETA_V] * w * xvd
    if (xv >= xmax and xvd >= 0.0 and d2 > 0.0) or (xv <= -xmax and xvd <= 0.0 and d2 < 0.0):
        return 0.0, 0.0
    return xvd, d2


@njit(cache=True)
def clamp_spool(xv, xvd, h):
    """Project the spool state onto its travel: |x_v| <= x_vmax, outward velocity zeroed.

    Parameters
    ----------
    xv : float
        Spool displacement (m).
    xvd : float
        Spool velocity (m/s).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    """
    xmax = h[Hyd.X_VMAX]
    if xv > xmax:
        return xmax, min(xvd, 0.0)
    if xv < -xmax:
        return -xmax, max(xvd, 0.0)
    return xv, xvd


def valve_tf(params: ParameterSet, order: int | None = None,
             unit_gain: bool = False) -> control.TransferFunction:
    """The linear spool model of eq. 5.6 from command (V) to spool displacement (m).

    Parameters
    ----------
    params : ParameterSet
    order : {1, 2}, optional
        Model order; default ``hydraulics.valve_order``.
    unit_gain : bool
        DC gain 1 instead of K (fig. 5.3).
    """
    h = params.hydraulics
    order = h.valve_order if order is None else order
    k = 1.0 if unit_gain else h.K_v
    if order == 1:
        return control.tf([k], [h.valve_tau, 1.0])
    w = 2.0 * math.pi * h.valve_freq_hz
    return control.tf([k * w * w], [1.0, 2.0 * h.valve_zeta * w, w * w])


@njit(cache=True)
def valve_flows(xv, pa, pb, h):
    """Port flows (q_a, q_b, q_pa, q_pb) at spool displacement ``xv`` (m).

    q_a, q_b flow into chambers A and B; q_pa, q_pb are drawn from the supply through the
    landings P->A (extension) and P->B (retraction), all in m^3/s. ``h[Hyd.LAW]`` 0: the
    orifice law of eqs. 5.2-5.4; 1: the valve of 5.5.1.

    Parameters
    ----------
    xv : float
        Spool displacement (m).
    pa, pb : float
        Chamber pressures (Pa, absolute).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    """
    if h[Hyd.LAW] == 0.0:
        return orifice_flows(xv, pa, pb, h)
    return real_valve_flows(xv, pa, pb, h)


def valve_step_matrices(h, dt: float) -> np.ndarray:
    """The exact zero-order-hold step of the spool model 5.6 over ``dt``, as a flat array.

    The spool is linear between its limits, so over a step with the command held its state
    s = (x_v, x_v') moves exactly as s(dt) = Phi s(0) + Gamma K u; :func:`valve_advance`
    applies it. Integrated this way, the spool (the plant's fastest linear dynamics, about
    440 rad/s) costs the integrator of the integrated plant neither states nor step size.

    Parameters
    ----------
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    dt : float
        Step (s).

    Returns
    -------
    ndarray, shape (6,)
        Phi (row-major 2x2) and Gamma (2,).

    Notes
    -----
    Computed once per distinct spool model and step in a process (``functools.lru_cache``
    on the four values it reads and ``dt``); each call returns a copy.
    """
    key = (float(h[Hyd.ORDER]), float(h[Hyd.TAU_V]), float(h[Hyd.OMEGA_V]),
           float(h[Hyd.ZETA_V]), float(dt))
    return _valve_step_matrices(*key).copy()


@functools.lru_cache(maxsize=64)
def _valve_step_matrices(order: float, tau_v: float, w: float, z: float,
                         dt: float) -> np.ndarray:
    if order == 1.0:
        a = np.array([[-1.0 / tau_v, 0.0], [0.0, 0.0]])
        b = np.array([1.0 / tau_v, 0.0])
    else:
        a = np.array([[0.0, 1.0], [-w * w, -2.0 * z * w]])
        b = np.array([0.0, w * w])
    m = np.zeros((3, 3))
    m[:2, :2], m[:2, 2] = a * dt, b * dt
    e = expm(m)
    return np.concatenate([e[:2, :2].ravel(), e[:2, 2]])


@njit(cache=True)
def valve_advance(xv, xvd, u, step, h):
    """The spool state after one step of :func:`valve_step_matrices` with ``u`` held.

    The command is saturated (:func:`saturate`) and the result projected onto the spool's
    travel (:func:`clamp_spool`).

    Parameters
    ----------
    xv, xvd : float
        Spool displacement (m) and velocity (m/s) at the start of the step.
    u : float
        Valve command (V), held.
    step : ndarray, shape (6,)
        From :func:`valve_step_matrices`.
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    """
    target = h[Hyd.K_V] * saturate(u, h)
    x1 = step[0] * xv + step[1] * xvd + step[4] * target
    v1 = step[2] * xv + step[3] * xvd + step[5] * target
    return clamp_spool(x1, v1, h)
