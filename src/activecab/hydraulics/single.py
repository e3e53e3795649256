"""One cylinder carrying a mass: the nonlinear model of 5.3.5 (fig. 5.5), and its
fixed-step integrator.

"The mechanical system is ... a mass whose weight is evenly distributed among the four
cylinders" (5.3.5): each cylinder carries a quarter of the suspended mass m and its weight
f_e = m g (eq. 5.5: m x'' = P_A A_A - P_B A_B - f_f - f_e). The state (:class:`One`) is
the piston position and velocity, the chamber pressures and the spool state. The
right-hand side :func:`single_rhs` composes the physics functions of
:mod:`~activecab.hydraulics.valve`, :mod:`~activecab.hydraulics.orifice` and
:mod:`~activecab.hydraulics.cylinder`; the integrated simulation composes the same
functions with the frame instead of the mass.

Integrator (:func:`ros2_step`): the plant is stiff. The oil column resonates at
omega_h^2 = beta A_A^2 (1/V_A + alpha^2/V_B) / m: about 32 Hz at mid-stroke for the
500 kg quarter mass, but some 250 Hz near the end of stroke (V_A = A_A * 1 mm), and the
flow law's pressure feedback dQ/dP beta / V reaches 1e6 1/s when a nearly empty chamber
sits at the supply pressure with the valve open, far beyond an explicit RK4's stability
limit at any affordable step. We use the two-stage, second-order, L-stable Rosenbrock
method ROS2 (Verwer, Spee, Blom & Hundsdorfer, SIAM J. Sci. Comput. 20, 1999), which is
second order for any Jacobian approximation, with a forward-difference Jacobian per step.
The end stops, the spool travel and the pressure floor are projections after each step.
The convergence test (tests/hydraulics/test_single.py) checks the order: under the
500 Hz force loop (2 Hz, 1 kN, ramped in from rest) the step of 1e-4 s changes the force
by 0.05 % of the amplitude against 1e-6 s; each halving of the step divides the error
by 4.
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np
from numba import njit

from activecab.hydraulics.cylinder import (clamp_pressure, clamp_stroke, end_stop,
                                           piston_force, pressure_rates)
from activecab.hydraulics.orifice import leakage
from activecab.hydraulics.valve import clamp_spool, valve_flows, valve_rhs
from activecab.numerics.ros2 import iteration_matrix, ros2_first, ros2_second
from activecab.params.flat import Cyl, Hyd
from activecab.params.schema import ParameterSet

__all__ = ["One", "Load", "Log", "load_array", "actuator_rhs", "actuator_rhs_flows",
           "chamber_rhs_flows", "single_rhs",
           "ros2_step",
           "new_work", "log_sample", "track_peaks", "simulate_open_loop", "static_pressures",
           "rest_state"]


class One(IntEnum):
    """State of one cylinder with its spool."""

    X = 0       # piston position from fully retracted (m)
    V = 1       # piston velocity (m/s)
    PA = 2      # piston-side pressure (Pa)
    PB = 3      # rod-side pressure (Pa)
    XV = 4      # spool displacement (m)
    XVD = 5     # spool velocity (m/s); unused (0) by the first-order valve
    SIZE = 6


class Load(IntEnum):
    """The load of one cylinder in the one-cylinder model."""

    MASS = 0    # carried mass (kg)
    F_EXT = 1   # external force opposing extension (N), e.g. its weight m g
    SIZE = 2


class Log(IntEnum):
    """Columns of the logged samples."""

    X = 0
    V = 1
    PA = 2
    PB = 3
    XV = 4
    U = 5           # valve command as applied, after saturation (V)
    FORCE = 6       # hydraulic force P_A A_A - P_B A_B (N)
    Q_A = 7         # flow into A (m^3/s)
    Q_B = 8         # flow into B (m^3/s)
    QPA_MAX = 9     # peak supply flow P->A over the sample interval (m^3/s)
    QPB_MAX = 10    # peak supply flow P->B over the sample interval (m^3/s)
    SIZE = 11


def load_array(mass: float, f_ext: float) -> np.ndarray:
    """Flat load array (:class:`Load`).

    Parameters
    ----------
    mass : float
        Carried mass (kg).
    f_ext : float
        External force opposing extension (N).
    """
    p = np.zeros(Load.SIZE)
    p[Load.MASS], p[Load.F_EXT] = mass, f_ext
    return p


@njit(cache=True)
def actuator_rhs(x, xdot, pa, pb, xv, xvd, u, c, h):
    """Derivatives (P_A', P_B', x_v', x_v'') of one actuator moved at ``xdot`` (eqs. 5.6-5.8).

    The hydraulic half of every plant: the one-cylinder model below adds a mass, the
    integrated simulation adds the frame (the piston kinematics come from the frame's
    strokes and stroke rates, the force :func:`~activecab.hydraulics.cylinder.piston_force`
    goes back to it). :func:`actuator_rhs_flows` also returns the port flows.

    Parameters
    ----------
    x, xdot : float
        Piston position (m) and velocity (m/s), the velocity after the end stops.
    pa, pb : float
        Chamber pressures (Pa, absolute).
    xv, xvd : float
        Spool displacement (m) and velocity (m/s).
    u : float
        Valve command (V).
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    """
    dpa, dpb, dxv, dxvd, _, _, _, _ = actuator_rhs_flows(x, xdot, pa, pb, xv, xvd, u, c, h)
    return dpa, dpb, dxv, dxvd


@njit(cache=True)
def actuator_rhs_flows(x, xdot, pa, pb, xv, xvd, u, c, h):
    """:func:`actuator_rhs` and the port flows (q_a, q_b, q_pa, q_pb) of
    :func:`~activecab.hydraulics.valve.valve_flows`, from one evaluation.

    Parameters
    ----------
    x, xdot : float
        Piston position (m) and velocity (m/s).
    pa, pb : float
        Chamber pressures (Pa, absolute).
    xv, xvd : float
        Spool displacement (m) and velocity (m/s).
    u : float
        Valve command (V).
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    """
    dpa, dpb, q_a, q_b, q_pa, q_pb = chamber_rhs_flows(x, xdot, pa, pb, xv, c, h)
    dxv, dxvd = valve_rhs(xv, xvd, u, h)
    return dpa, dpb, dxv, dxvd, q_a, q_b, q_pa, q_pb


@njit(cache=True)
def chamber_rhs_flows(x, xdot, pa, pb, xv, c, h):
    """Chamber pressure derivatives (P_A', P_B') and the port flows at spool position ``xv``.

    The actuator without its spool dynamics (eqs. 5.2-5.4, 5.7): for a plant that moves
    the spool exactly (:func:`activecab.hydraulics.valve.valve_advance`).

    Parameters
    ----------
    x, xdot : float
        Piston position (m) and velocity (m/s).
    pa, pb : float
        Chamber pressures (Pa, absolute).
    xv : float
        Spool displacement (m).
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).

    Returns
    -------
    dpa, dpb, q_a, q_b, q_pa, q_pb : float
    """
    q_a, q_b, q_pa, q_pb = valve_flows(xv, pa, pb, h)
    q_c = leakage(pa, pb, h)
    dpa, dpb = pressure_rates(x, xdot, pa, pb, q_a, q_b, q_c, c)
    return dpa, dpb, q_a, q_b, q_pa, q_pb


@njit(cache=True)
def single_rhs(y, u, c, h, load, out):
    """Derivative of the one-cylinder state ``y`` for the valve command ``u`` (V), in place.

    Eqs. 5.5 (with the end stops of fig. 5.6), 5.6 and 5.7/5.8; see the module docstring.

    Parameters
    ----------
    y : ndarray
        One-cylinder state (:class:`One`).
    u : float
        Valve command (V).
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    load : ndarray
        The load (:class:`Load`).
    out : ndarray
        Receives the derivative, same layout as ``y``.
    """
    x, v, pa, pb = y[One.X], y[One.V], y[One.PA], y[One.PB]
    f = piston_force(pa, pb, v, c)
    xdot, a = end_stop(x, v, (f - load[Load.F_EXT]) / load[Load.MASS], c)
    dpa, dpb, dxv, dxvd = actuator_rhs(x, xdot, pa, pb, y[One.XV], y[One.XVD], u, c, h)
    out[One.X] = xdot
    out[One.V] = a
    out[One.PA] = dpa
    out[One.PB] = dpb
    out[One.XV] = dxv
    out[One.XVD] = dxvd


def new_work() -> np.ndarray:
    """Scratch array for :func:`ros2_step` (allocate once per cylinder, reuse)."""
    return np.zeros((19, One.SIZE))  # row 18: ROS2's time-derivative term, zero here


@njit(cache=True)
def _scale(j, c, h):
    # typical magnitude of state j, for the finite-difference increment
    if j == One.X:
        return c[Cyl.STROKE]
    if j == One.V:
        return 0.1
    if j == One.PA or j == One.PB:
        return h[Hyd.P_S]
    if j == One.XV:
        return h[Hyd.X_VMAX]
    return h[Hyd.X_VMAX] * h[Hyd.OMEGA_V]


@njit(cache=True)
def ros2_step(y, u, dt, c, h, load, work, refresh=True):
    """Advance the one-cylinder state ``y`` by ``dt`` (s) in place, command ``u`` held.

    Verwer's ROS2 (see the module docstring): (I - g dt J) k1 = f(y),
    (I - g dt J) k2 = f(y + dt k1) - 2 k1, y <- y + dt (3 k1 + k2) / 2, g = 1 + 1/sqrt(2),
    then the projections onto the end stops, the spool travel and the pressure floor.
    ``work`` is :func:`new_work`'s scratch array; it keeps the factorised iteration matrix,
    which ``refresh=False`` reuses (ROS2 stays second order with any Jacobian, so a
    Jacobian refreshed once per controller sample costs no accuracy order; the step
    ``dt`` must be the same as at the last refresh).

    Parameters
    ----------
    y : ndarray
        One-cylinder state (:class:`One`), advanced in place.
    u : float
        Valve command (V).
    dt : float
        Integration step (s).
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    load : ndarray
        The load (:class:`~activecab.hydraulics.single.Load`).
    work : ndarray
        Scratch array of :func:`new_work`.
    refresh : bool
        Recompute the Jacobian and its factorisation.
    """
    single_rhs(y, u, c, h, load, work[0])
    if refresh:
        _factor(y, u, dt, c, h, load, work)
    _ros2_stages(y, u, dt, c, h, load, work)


@njit(cache=True)
def _factor(y, u, dt, c, h, load, work):
    # forward-difference Jacobian at y (f(y) already in work[0]) and LU of I - g dt J
    n = One.SIZE
    f0, yt, ft, piv = work[0], work[3], work[4], work[17]
    jac = work[5:11]
    w = work[11:17]
    for j in range(n):
        eps = 1e-7 * max(abs(y[j]), _scale(j, c, h))
        for i in range(n):
            yt[i] = y[i]
        yt[j] += eps
        single_rhs(yt, u, c, h, load, ft)
        for i in range(n):
            jac[i, j] = (ft[i] - f0[i]) / eps
    iteration_matrix(jac, dt, w, piv, n)


@njit(cache=True)
def _ros2_stages(y, u, dt, c, h, load, work):
    n = One.SIZE
    f0, k1, k2, yt, ft, piv, d = (work[0], work[1], work[2], work[3], work[4], work[17],
                                  work[18])
    w = work[11:17]
    ros2_first(w, piv, f0, d, dt, y, k1, yt, n)
    single_rhs(yt, u, c, h, load, ft)
    ros2_second(w, piv, ft, k1, d, dt, y, k2, n)
    y[One.X], y[One.V] = clamp_stroke(y[One.X], y[One.V], c)
    y[One.PA] = clamp_pressure(y[One.PA], c)
    y[One.PB] = clamp_pressure(y[One.PB], c)
    y[One.XV], y[One.XVD] = clamp_spool(y[One.XV], y[One.XVD], h)


@njit(cache=True)
def log_sample(y, u, c, h, row):
    """Fill the logged columns (:class:`Log`) of one sample from the state, in place.

    Parameters
    ----------
    y : ndarray
        One-cylinder state (:class:`~activecab.hydraulics.single.One`).
    u : float
        Valve command (V), logged after saturation.
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    row : ndarray
        The log row (:class:`Log`).
    """
    q_a, q_b, _, _ = valve_flows(y[One.XV], y[One.PA], y[One.PB], h)
    row[Log.X] = y[One.X]
    row[Log.V] = y[One.V]
    row[Log.PA] = y[One.PA]
    row[Log.PB] = y[One.PB]
    row[Log.XV] = y[One.XV]
    row[Log.U] = min(max(u, -h[Hyd.U_MAX]), h[Hyd.U_MAX])
    row[Log.FORCE] = y[One.PA] * c[Cyl.A_A] - y[One.PB] * c[Cyl.A_B]
    row[Log.Q_A] = q_a
    row[Log.Q_B] = q_b


@njit(cache=True)
def track_peaks(y, h, row):
    """Raise the peak supply-flow columns of a log row to the flows at state ``y``.

    Parameters
    ----------
    y : ndarray
        One-cylinder state (:class:`One`).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    row : ndarray
        The log row (:class:`Log`) whose columns QPA_MAX and QPB_MAX are updated.
    """
    _, _, q_pa, q_pb = valve_flows(y[One.XV], y[One.PA], y[One.PB], h)
    if q_pa > row[Log.QPA_MAX]:
        row[Log.QPA_MAX] = q_pa
    if q_pb > row[Log.QPB_MAX]:
        row[Log.QPB_MAX] = q_pb


@njit(cache=True)
def simulate_open_loop(y, u_seq, n_sub, dt, c, h, load, work, log, jac_every=1):
    """Open-loop run: the command ``u_seq[k]`` held over sample k of ``n_sub`` steps ``dt``.

    ``y`` is advanced in place; ``log[k]`` receives the sample at the start of interval k
    (and the peak supply flows over it). The Jacobian is refreshed every ``jac_every``
    steps, counted from the start of each sample.

    Parameters
    ----------
    y : ndarray
        One-cylinder state (:class:`One`), advanced in place.
    u_seq : ndarray
        Valve command per sample (V).
    n_sub : int
        Steps per sample.
    dt : float
        Integration step (s).
    c : ndarray
        Cylinder parameters (:class:`~activecab.params.flat.Cyl`).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    load : ndarray
        The load (:class:`Load`).
    work : ndarray
        Scratch array of :func:`new_work`.
    log : ndarray (K, Log.SIZE)
        Receives the samples.
    jac_every : int
        Refresh the Jacobian every ``jac_every`` steps.
    """
    for k in range(u_seq.shape[0]):
        row = log[k]
        log_sample(y, u_seq[k], c, h, row)
        row[Log.QPA_MAX] = 0.0
        row[Log.QPB_MAX] = 0.0
        track_peaks(y, h, row)
        for j in range(n_sub):
            ros2_step(y, u_seq[k], dt, c, h, load, work, j % jac_every == 0)
            track_peaks(y, h, row)


def static_pressures(params: ParameterSet, p_l: float, positive: bool = True
                     ) -> tuple[float, float]:
    """Chamber pressures (P_A, P_B) of the steady flow at load pressure ``p_l`` (Pa).

    The steady-state relations of 5.4.1 (eqs. 5.15-5.22, corrected): with the valve's flow
    continuity alpha Q_A = -Q_B (5.13) through a moving valve (``positive``: x_v > 0),
    P_A = (sigma^2 P_L + alpha sigma^2 P_t + alpha^3 P_s) / (alpha^3 + sigma^2),
    P_B = (alpha^2 P_s + sigma^2 P_t - alpha^2 P_L) / (alpha^3 + sigma^2);
    (x_v < 0) P_B = (alpha^2 P_t + sigma^2 P_s - alpha^2 P_L) / (alpha^3 + sigma^2),
    P_A = P_L + alpha P_B.

    Parameters
    ----------
    params : ParameterSet
    p_l : float
        Load pressure (Pa).
    positive : bool
        Spool direction x_v > 0.
    """
    h = params.hydraulics
    a, s2 = h.alpha, (h.R_vb / h.R_va) ** 2
    den = a**3 + s2
    if positive:
        pa = (s2 * p_l + a * s2 * h.P_t + a**3 * h.P_s) / den
        pb = (a * a * h.P_s + s2 * h.P_t - a * a * p_l) / den
    else:
        pb = (a * a * h.P_t + s2 * h.P_s - a * a * p_l) / den
        pa = p_l + a * pb
    return pa, pb


def rest_state(params: ParameterSet, mass: float, x: float | None = None) -> np.ndarray:
    """The one-cylinder state at rest carrying ``mass`` under gravity (valve centred).

    Position ``x`` (default mid-stroke); the chamber pressures those of
    :func:`static_pressures` at the load pressure m g / A_A, so that a small spool motion
    starts without a pressure jump.

    Parameters
    ----------
    params : ParameterSet
    mass : float
        Carried mass (kg).
    x : float, optional
        Piston position (m).
    """
    y = np.zeros(One.SIZE)
    y[One.X] = 0.5 * params.geometry.stroke if x is None else x
    p_l = mass * params.environment.g / params.hydraulics.A_A
    y[One.PA], y[One.PB] = static_pressures(params, p_l)
    return y
