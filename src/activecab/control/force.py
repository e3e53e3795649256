"""The inner-loop force controller: Internal Model Control on the linearised cylinder
(thesis 5.6), discretised and run at 500 Hz.

Design (:func:`design_imc`): the process model Gp is the linearised plant of
:func:`activecab.hydraulics.linear.linearize` from valve command to cylinder force
(eq. 5.37 with F = A_A P_L). The IMC controller is Gc = Gp^-1 Gf with the filter
Gf = 1/(lambda s + 1)^n, n = 3 (``control.imc_order``) so that Gc is proper (Gp has relative
degree 1). Gc and Gp are discretised at ``control.inner_ts`` (500 Hz): Gp by zero-order
hold (exact for the sampled plant), Gc by Tustin (python-control ``sample_system``).

Control law (5.6): U = Gc (R - (F - F_hat)), F_hat = Gp U, the internal model fed with the
*saturated* command, so that a saturated valve does not wind the loop up (Gc itself is
stable: it has no integrator; the integral action comes from the model loop). The command
is U_q + U with the operating-point command U_q of the linearisation.

Bandwidth. With a third-order filter, |Gf| = 1/sqrt(2) at omega lambda =
sqrt(2^(1/3) - 1) = 0.51, so 5.6's lambda = 0.012 s gives about 6.8 Hz, not the 15 Hz the
thesis expects (1/(2 pi lambda) = 13.3 Hz is the corner of one factor only).
:func:`bandwidth_hz` measures the -3 dB bandwidth of the sampled closed loop with the
70 Hz valve that the model omits; :func:`lambda_for_bandwidth` solves for the lambda that
meets ``control.inner_bandwidth_hz`` (the cascade's rule, 4.2.2): :func:`default_lambda`,
computed for each parameter set.

The kernels :func:`imc_step` and :func:`run_force_loops` are numba functions over flat
arrays so that the integrated simulation calls the same code.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

import control
import numpy as np
from numba import njit
from scipy.optimize import brentq

from activecab.hydraulics.linear import LinearHydraulics, linearize
from activecab.hydraulics.single import Log, track_peaks, log_sample, ros2_step, One
from activecab.hydraulics.valve import valve_tf
from activecab.params.flat import Cyl
from activecab.params.memo import by_params
from activecab.params.schema import ParameterSet

__all__ = ["Imc", "ImcDesign", "design_imc", "closed_loop", "bandwidth_hz",
           "lambda_for_bandwidth", "default_lambda", "imc_step", "run_force_loops", "filter_bandwidth_hz",
           "new_controller_state"]


class Imc(IntEnum):
    """Header of the packed controller array; the matrices follow (see :func:`pack`)."""

    NC = 0      # order of the discrete Gc
    NP = 1      # order of the discrete internal model Gp
    U_Q = 2     # operating-point command (V)
    U_MAX = 3   # command saturation (V)
    HEADER = 4


@dataclass(frozen=True)
class ImcDesign:
    """An IMC force-controller design and its discretisation."""

    lam: float                          # filter time constant lambda (s)
    order: int                          # filter order n
    ts: float                           # sample time (s)
    plant: LinearHydraulics             # the linearised process model
    gp: control.TransferFunction        # Gp, command (V) -> force (N)
    gc: control.TransferFunction        # Gc = Gp^-1 Gf
    gp_d: control.StateSpace            # Gp, zero-order hold
    gc_d: control.StateSpace            # Gc, Tustin
    packed: np.ndarray                  # flat array for imc_step

    @property
    def state_size(self) -> int:
        """Length of the controller state vector for :func:`imc_step`."""
        return int(self.packed[Imc.NC] + self.packed[Imc.NP])


def filter_bandwidth_hz(lam: float, order: int) -> float:
    """-3 dB frequency of Gf = 1/(lambda s + 1)^n (Hz): sqrt(2^(1/n) - 1) / (2 pi lambda).

    Parameters
    ----------
    lam : float
        Filter time constant (s).
    order : int
        Filter order n.
    """
    return math.sqrt(2.0 ** (1.0 / order) - 1.0) / (2.0 * math.pi * lam)


def _pack(gc_d: control.StateSpace, gp_d: control.StateSpace, u_q: float,
          u_max: float) -> np.ndarray:
    parts = [np.array([gc_d.nstates, gp_d.nstates, u_q, u_max], float)]
    for sys in (gc_d, gp_d):
        parts += [np.asarray(sys.A, float).ravel(), np.asarray(sys.B, float).ravel(),
                  np.asarray(sys.C, float).ravel(), np.asarray(sys.D, float).ravel()]
    return np.concatenate(parts)


def design_imc(params: ParameterSet, lam: float | None = None, order: int | None = None,
               plant: LinearHydraulics | None = None) -> ImcDesign:
    """Design the IMC force controller of 5.6.

    Parameters
    ----------
    params : ParameterSet
    lam : float, optional
        Filter time constant (s); default :func:`default_lambda`, which meets
        ``control.inner_bandwidth_hz`` (use ``control.imc_lambda`` for the thesis' printed
        design).
    order : int, optional
        Filter order; default ``control.imc_order``.
    plant : LinearHydraulics, optional
        Process model; default :func:`~activecab.hydraulics.linear.linearize` at the
        quarter load.
    """
    ctl = params.control
    lam = default_lambda(params) if lam is None else lam
    order = ctl.imc_order if order is None else order
    plant = linearize(params) if plant is None else plant
    gp = plant.tf
    gp = control.tf(gp.num[0][0], gp.den[0][0])
    gf = control.tf([1.0], [1.0])
    for _ in range(order):
        gf = gf * control.tf([1.0], [lam, 1.0])
    gc = control.tf(gp.den[0][0], gp.num[0][0]) * gf
    gc = control.minreal(gc, verbose=False)
    ts = ctl.inner_ts
    gp_d = control.ss(control.sample_system(control.ss(gp), ts, method="zoh"))
    gc_d = control.ss(control.sample_system(control.ss(gc), ts, method="tustin"))
    packed = _pack(gc_d, gp_d, plant.point.u, params.hydraulics.U_max)
    return ImcDesign(lam=lam, order=order, ts=ts, plant=plant, gp=gp, gc=gc, gp_d=gp_d,
                     gc_d=gc_d, packed=packed)


def closed_loop(design: ImcDesign, params: ParameterSet,
                with_valve: bool = True) -> control.StateSpace:
    """The sampled closed loop reference -> force on the linear plant.

    The "true" plant is the linearised cylinder with (``with_valve``) the spool dynamics of
    eq. 5.6 that the process model omits, sampled with a zero-order hold; the controller is
    the discrete IMC loop Gc / (1 - Gc Gp) of the design.

    Parameters
    ----------
    design : ImcDesign
    params : ParameterSet
    with_valve : bool
        Include the spool dynamics in the true plant.
    """
    gp = design.gp
    if with_valve:
        gp = gp * valve_tf(params, unit_gain=True)
    p_d = control.sample_system(control.ss(gp), design.ts, method="zoh")
    c_eq = control.feedback(design.gc_d, design.gp_d, sign=+1)
    return control.feedback(c_eq * p_d, 1)


def bandwidth_hz(sys: control.LTI, f_max: float | None = None) -> float:
    """-3 dB bandwidth (Hz) relative to the DC gain of a SISO system, by bisection.

    For a discrete system the search stops at the Nyquist frequency (returns ``nan`` if
    the gain stays above -3 dB there).

    Parameters
    ----------
    sys : control.LTI
        SISO system, continuous or discrete.
    f_max : float, optional
        Upper end of the search (Hz).
    """
    dt = sys.dt if sys.isdtime() else None
    f_hi = (0.5 / dt if dt else 1e4) if f_max is None else f_max

    def mag(f):
        return abs(complex(np.squeeze(sys(np.exp(2j * math.pi * f * dt) if dt
                                          else 2j * math.pi * f))))

    g0 = mag(1e-4)
    target = g0 / math.sqrt(2.0)
    grid = np.geomspace(1e-3, f_hi * 0.999, 2000)
    m = np.array([mag(f) for f in grid])
    below = np.nonzero(m < target)[0]
    if below.size == 0:
        return float("nan")
    i = below[0]
    lo, hi = grid[max(i - 1, 0)], grid[i]
    return float(brentq(lambda f: mag(f) - target, lo, hi, xtol=1e-6))


def lambda_for_bandwidth(params: ParameterSet, target_hz: float | None = None,
                         with_valve: bool = True) -> float:
    """The filter time constant whose sampled closed loop has the -3 dB bandwidth
    ``target_hz`` (default ``control.inner_bandwidth_hz``), by Brent's method.

    The loop is that of :func:`closed_loop`, evaluated on a frequency grid without
    building it: Tustin's discretisation of Gc = Gp^-1 Gf is the substitution
    s = (2 / T) (z - 1) / (z + 1), and the zero-order-hold models of the process and of
    the true plant do not depend on lambda, so T(z) = Gc P / (1 - Gc Gp + Gc P) costs a
    few array operations per lambda (:func:`bandwidth_hz` of :func:`closed_loop` agrees,
    tested). The bandwidth is found as :func:`bandwidth_hz` finds it.

    Parameters
    ----------
    params : ParameterSet
    target_hz : float, optional
        Closed-loop -3 dB bandwidth to meet (Hz).
    with_valve : bool
        Include the spool dynamics (as :func:`closed_loop`).
    """
    target = params.control.inner_bandwidth_hz if target_hz is None else target_hz
    order = params.control.imc_order
    ts = params.control.inner_ts
    gp = linearize(params).tf
    num, den = np.asarray(gp.num[0][0], float), np.asarray(gp.den[0][0], float)
    gp_c = control.tf(num, den)
    gp_d = control.sample_system(control.ss(gp_c), ts, method="zoh")
    true = gp_c * valve_tf(params, unit_gain=True) if with_valve else gp_c
    p_d = control.sample_system(control.ss(true), ts, method="zoh")

    def parts(f):
        z = np.exp(2j * math.pi * np.atleast_1d(f) * ts)
        s_t = (2.0 / ts) * (z - 1.0) / (z + 1.0)
        return (s_t, np.polyval(den, s_t) / np.polyval(num, s_t),
                np.atleast_1d(np.squeeze(gp_d(z))), np.atleast_1d(np.squeeze(p_d(z))))

    f_hi = 0.5 / ts
    grid = np.concatenate([[1e-4], np.geomspace(1e-3, f_hi * 0.999, 2000)])
    grid_parts = parts(grid)

    def mag(lam, pr):
        s_t, inv_gp, g_d, q_d = pr
        gc = inv_gp / (lam * s_t + 1.0) ** order
        return np.abs(gc * q_d / (1.0 - gc * g_d + gc * q_d))

    def bandwidth(lam):
        m = mag(lam, grid_parts)
        level = m[0] / math.sqrt(2.0)
        below = np.nonzero(m[1:] < level)[0]
        if below.size == 0:
            return float("nan")
        i = below[0]
        lo, hi = grid[1:][max(i - 1, 0)], grid[1:][i]
        return float(brentq(lambda f: mag(lam, parts(f))[0] - level, lo, hi, xtol=1e-6))

    return float(brentq(lambda lam: bandwidth(lam) - target, 1e-3, 0.05, xtol=1e-7))


@by_params(maxsize=256)
def _solved_lambda(params: ParameterSet) -> float:
    return lambda_for_bandwidth(params)


def default_lambda(params: ParameterSet) -> float:
    """The IMC time constant of the simulated force loops: :func:`lambda_for_bandwidth`.

    Derived, never stored: it follows ``control.inner_bandwidth_hz``, the filter order,
    the sample time and everything the linearised cylinder depends on, unless
    ``control.force_loop_lambda`` pins it. Cached per
    distinct parameter set within a process (:func:`activecab.params.memo.by_params`, as
    the other designs: a sweep designs each set once).

    Parameters
    ----------
    params : ParameterSet
    """
    pinned = params.control.force_loop_lambda
    return pinned if pinned is not None else _solved_lambda(params)


@njit(cache=True)
def imc_step(ctrl, s, r, y):
    """One sample of the IMC law: returns the saturated valve command (V), updates ``s``.

    Parameters
    ----------
    ctrl : ndarray
        Packed design (:attr:`ImcDesign.packed`).
    s : ndarray
        Controller state: the discrete Gc states followed by the internal model's.
    r, y : float
        Force reference and measured force P_A A_A - P_B A_B (N).
    """
    nc = int(ctrl[Imc.NC])
    npl = int(ctrl[Imc.NP])
    o = Imc.HEADER + 0
    ac, bc, cc, dc = o, o + nc * nc, o + nc * nc + nc, o + nc * nc + 2 * nc
    o2 = dc + 1
    ap, bp, cp = o2, o2 + npl * npl, o2 + npl * npl + npl
    dp = cp + npl
    # model output from the model's state (and its feedthrough, zero for ZOH of Gp)
    yhat = 0.0
    for i in range(npl):
        yhat += ctrl[cp + i] * s[nc + i]
    e = r - y + yhat
    du = ctrl[dc] * e
    for i in range(nc):
        du += ctrl[cc + i] * s[i]
    u_max = ctrl[Imc.U_MAX]
    u = min(max(ctrl[Imc.U_Q] + du, -u_max), u_max)
    du_sat = u - ctrl[Imc.U_Q]
    # the model's feedthrough Dp would enter yhat with du_sat; it is zero for a ZOH model
    yhat += ctrl[dp] * du_sat
    # state updates (in place, via a small loop with the old values kept in registers)
    for i in range(nc):
        acc = ctrl[bc + i] * e
        for j in range(nc):
            acc += ctrl[ac + i * nc + j] * s[j]
        s[nc + npl + i] = acc          # scratch area after the states
    for i in range(nc):
        s[i] = s[nc + npl + i]
    for i in range(npl):
        acc = ctrl[bp + i] * du_sat
        for j in range(npl):
            acc += ctrl[ap + i * npl + j] * s[nc + j]
        s[nc + npl + i] = acc
    for i in range(npl):
        s[nc + i] = s[nc + npl + i]
    return u


def new_controller_state(design: ImcDesign, n: int = 1) -> np.ndarray:
    """Zeroed controller states for ``n`` cylinders (with the scratch :func:`imc_step` uses).

    Parameters
    ----------
    design : ImcDesign
    n : int
        Number of cylinders.
    """
    nc, npl = int(design.packed[Imc.NC]), int(design.packed[Imc.NP])
    return np.zeros((n, nc + npl + max(nc, npl)))


@njit(cache=True)
def run_force_loops(y, ctrl, cs, ref, n_sub, dt, c, h, loads, work, log, jac_every=1):
    """Closed-loop force control of N independent cylinders, each carrying its load.

    At each controller sample k (period ``n_sub * dt``) every cylinder's force is measured,
    :func:`imc_step` gives the command, which the valve then sees for ``n_sub`` ROS2 steps
    of ``dt`` (:func:`~activecab.hydraulics.single.ros2_step`).

    Parameters
    ----------
    y : ndarray (N, One.SIZE)
        Cylinder states, advanced in place.
    ctrl : ndarray
        Packed controller design.
    cs : ndarray (N, ...)
        Controller states (:func:`new_controller_state`), updated in place.
    ref : ndarray (K, N)
        Force references per sample (N).
    n_sub : int
    dt : float
        Integration step (s).
    c, h : ndarray
        Cylinder and valve parameters (shared by the cylinders).
    loads : ndarray (N, Load.SIZE)
    work : ndarray (N, rows, One.SIZE)
        ROS2 scratch per cylinder.
    log : ndarray (K, N, Log.SIZE)
        Samples at the start of each interval, with the peak supply flows over it.
    jac_every : int
        Refresh the ROS2 Jacobian every ``jac_every`` steps, counted from each sample
        (``n_sub``: once per controller sample).
    """
    n_cyl = y.shape[0]
    for k in range(ref.shape[0]):
        for i in range(n_cyl):
            yi = y[i]
            f_meas = yi[One.PA] * c[Cyl.A_A] - yi[One.PB] * c[Cyl.A_B]
            u = imc_step(ctrl, cs[i], ref[k, i], f_meas)
            row = log[k, i]
            log_sample(yi, u, c, h, row)
            row[Log.QPA_MAX] = 0.0
            row[Log.QPB_MAX] = 0.0
            track_peaks(yi, h, row)
            for j in range(n_sub):
                ros2_step(yi, u, dt, c, h, loads[i], work[i], j % jac_every == 0)
                track_peaks(yi, h, row)
