"""The linear design model of heave, roll and pitch for the model-based laws (LQG, MPC).

After the outer loop's feedback linearisation (:func:`activecab.control.outer.
linearised_allocation` cancels the weight and the tipping torques and allocates a net
force and two torques to the four cylinders), each axis q of heave z, roll phi and pitch
theta is, about rest, one body of mass or inertia I (:func:`~activecab.control.design.
axis_inertia`) on the axis's bushings k_b, d_b (roll and pitch; none on heave), driven by
the actuated force or torque U_a and by the lower frame's motion q_l:

    q_r' = v_u - v_l                                   (relative pose, from the strokes)
    I v_u' = U_a - k_b q_r - d_b (v_u - v_l)           (v_u the upper frame's absolute rate)
    U_a = G_f(s) U,  G_f = 1 / (lambda s + 1)^n        (the force loops, 5.6; n = imc_order)

with U the law's net force or torque held over the outer sample T_s and lambda the force
loops' time constant (:func:`activecab.control.force.default_lambda`). The lower frame's
motion is a stable coloured-noise model (what a state-feedback design can see of a
disturbance it cannot control): heave v_l' = -a v_l + w, roll and pitch q_l' = v_l, v_l' =
-a^2 q_l - 2 zeta_d a v_l + w (zeta_d = 1), a = 2 pi ``control.lqg_drift_hz``. The cost
outputs are the seat's ISO 2631-1 weighted accelerations (:mod:`activecab.comfort.seat`,
linearised: seat point (s_x, s_y, s_z) from O):

- heave: the seat's vertical acceleration v_u', weighted Wk;
- roll: the lateral one g (q_r + q_l) - s_z v_u' (the tilt's gravity and the tangential
  term), weighted Wd and multiplied by the directive's 1.4, and its share s_y v_u' of the
  seat's vertical acceleration, weighted Wk;
- pitch: the fore-aft one -g (q_r + q_l) + s_z v_u', Wd times 1.4, and -s_x v_u', Wk.

The weighting filters are :func:`activecab.comfort.iso2631.analog_sections` without the
band-limiting 100 Hz low-pass (far above the 25 Hz Nyquist frequency of the outer loop),
as state-space blocks driven by the accelerations above (functions of the state, so the
weighted outputs are too). Neglected: the couplings between the axes (the seat's
offsets make the heave and roll costs share the seat's vertical acceleration; the
design keeps each axis's own share), the oil columns and valves beyond G_f, the
estimator's dynamics. The model is continuous (:class:`AxisModel`) and sampled with a
zero-order hold on U (:meth:`AxisModel.discrete`).

State order: the measured states first (:attr:`AxisModel.n_measured`: q_r, v_u, [q_l,]
v_l, all from the state estimate), then the force loop's lag (n states, U_a the last),
then the weighting filters' states.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from activecab.comfort.iso2631 import K_HEALTH, analog_sections
from activecab.control.design import axis_inertia
from activecab.errors import InputError
from activecab.params.schema import ParameterSet

__all__ = ["AXES", "AxisModel", "axis_model", "axis_models", "stroke_scale", "force_scale",
           "weighting_ss"]

AXES = ("heave", "roll", "pitch")


def weighting_ss(name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The ISO 2631-1 weighting ``name`` without its 100 Hz band limit, as (A, B, C, D).

    Parameters
    ----------
    name : {"Wk", "Wd"}

    Returns
    -------
    A, B, C, D : ndarray
        Continuous state space, one input (m/s^2), one output (weighted m/s^2).
    """
    from scipy import signal
    from scipy.linalg import matrix_balance

    secs = analog_sections(name)
    num, den = np.array([1.0]), np.array([1.0])
    for i, (b, a) in enumerate(secs):
        if i == 1:  # the band-limiting low-pass at f2 = 100 Hz
            continue
        num, den = np.polymul(num, b), np.polymul(den, a)
    A, B, C, D = signal.tf2ss(num, den)
    # the companion form's states differ by orders of magnitude (the weighted output is
    # ~1e10 times the last state): a diagonal similarity balances them
    _, (scale, _) = matrix_balance(A, permute=False, separate=True)
    return A * (scale[None, :] / scale[:, None]), B / scale[:, None], C * scale[None, :], D


def stroke_scale(params: ParameterSet, axis: str) -> float:
    """Relative pose per metre of a cylinder's stroke for ``axis`` (1, or rad per m).

    Heave moves all four strokes alike; roll (pitch) of q_r moves the left (front) and
    right (rear) cylinders by q_r times half the track (wheelbase) of the joints.
    """
    if axis == "heave":
        return 1.0
    geo = params.geometry
    return 2.0 / (geo.l_width if axis == "roll" else geo.l_length)


def force_scale(params: ParameterSet, axis: str) -> float:
    """Net force (N) or torque (N m) on ``axis`` per newton of each cylinder's force."""
    x, y = params.geometry.joints()
    if axis == "heave":
        return 4.0
    return float(np.sum(np.abs(y))) if axis == "roll" else float(np.sum(np.abs(x)))


@dataclass(frozen=True)
class AxisModel:
    """One axis of the design model (module docstring), continuous.

    Attributes
    ----------
    axis : str
    A, B, E : ndarray
        x' = A x + B U + E w, w the lower frame's driving noise.
    C_cost : ndarray
        Rows: the weighted seat accelerations of the cost (m/s^2), times their
        directive factors.
    C_stroke : ndarray
        One row: the relative pose q_r.
    states : tuple of str
    n_measured : int
        The leading states the law reads from the estimate.
    n_force : int
        States of the force loop's lag (U_a is state ``n_measured + n_force - 1``).
    ts : float
        Outer sample time (s), for :meth:`discrete`.
    inertia, k_b, d_b, lam : float
        The axis's mass or inertia, bushing stiffness and damping, force-loop lambda.
    """

    axis: str
    A: np.ndarray
    B: np.ndarray
    E: np.ndarray
    C_cost: np.ndarray
    C_stroke: np.ndarray
    states: tuple[str, ...]
    n_measured: int
    n_force: int
    ts: float
    inertia: float
    k_b: float
    d_b: float
    lam: float

    @property
    def n(self) -> int:
        """Number of states."""
        return self.A.shape[0]

    def discrete(self) -> tuple[np.ndarray, np.ndarray]:
        """(A_d, B_d): the model sampled at ``ts`` with a zero-order hold on U."""
        from scipy.linalg import expm

        n = self.n
        m = np.zeros((n + 1, n + 1))
        m[:n, :n] = self.A * self.ts
        m[:n, n:] = self.B * self.ts
        e = expm(m)
        return e[:n, :n], e[:n, n:]

    def index(self, name: str) -> int:
        """Position of the state ``name`` in :attr:`states`."""
        return self.states.index(name)


def axis_model(params: ParameterSet, axis: str, lam: float | None = None) -> AxisModel:
    """The design model of one axis (module docstring).

    Parameters
    ----------
    params : ParameterSet
        ``control.lqg_drift_hz``, ``control.imc_order``, ``control.outer_ts``, the
        bushings, the seat point and the suspended body are read.
    axis : {"heave", "roll", "pitch"}
    lam : float, optional
        Force-loop time constant (s); default
        :func:`activecab.control.force.default_lambda`.

    Returns
    -------
    AxisModel
    """
    from activecab.control.force import default_lambda

    if axis not in AXES:
        raise InputError("axis", axis, f"one of {', '.join(AXES)}")
    ctl = params.control
    lam = default_lambda(params) if lam is None else float(lam)
    n_f = int(ctl.imc_order)
    inertia = axis_inertia(params, axis)
    k_b, d_b = params.bushings.of_axis(axis)
    a = 2.0 * math.pi * ctl.lqg_drift_hz
    g = params.environment.g
    cab = params.cabin
    sx, sy, sz = (cab.seat_x, cab.seat_y, cab.seat_z) if cab else (0.0, 0.0, 0.0)
    rotational = axis != "heave"
    meas = ["q_r", "v_u"] + (["q_l"] if rotational else []) + ["v_l"]
    n_m = len(meas)
    forces = [f"f{i + 1}" for i in range(n_f)]
    # the cost's accelerations, as (weighting, factor on v_u', factor on the tilt q_r + q_l)
    if axis == "heave":
        outputs = [("Wk", K_HEALTH["z"], 0.0)]
    else:
        sign = 1.0 if axis == "roll" else -1.0
        k_h = K_HEALTH["y" if axis == "roll" else "x"]
        lever = sy if axis == "roll" else -sx
        outputs = [("Wd", k_h * -sign * sz, k_h * sign * g)]
        if abs(lever) > 1e-9:
            outputs.append(("Wk", K_HEALTH["z"] * lever, 0.0))
    filters = [weighting_ss(name) for name, _, _ in outputs]
    n_w = sum(f[0].shape[0] for f in filters)
    n = n_m + n_f + n_w
    A = np.zeros((n, n))
    B = np.zeros((n, 1))
    E = np.zeros((n, 1))
    iq, iv = 0, 1
    il = 2 if rotational else None
    ivl = n_m - 1
    iu = n_m + n_f - 1                       # the actuated force U_a
    # mechanics: row of v_u' (acceleration) as a combination of the states
    acc = np.zeros(n)
    acc[iu] = 1.0 / inertia
    acc[iq] = -k_b / inertia
    acc[iv] = -d_b / inertia
    acc[ivl] = d_b / inertia
    A[iq, iv], A[iq, ivl] = 1.0, -1.0
    A[iv] = acc
    if rotational:
        A[il, ivl] = 1.0
        A[ivl, il], A[ivl, ivl] = -a * a, -2.0 * a
    else:
        A[ivl, ivl] = -a
    E[ivl, 0] = 1.0
    # force loop: n first-order lags 1/(lam s + 1) in series
    for j in range(n_f):
        r = n_m + j
        A[r, r] = -1.0 / lam
        if j == 0:
            B[r, 0] = 1.0 / lam
        else:
            A[r, r - 1] = 1.0 / lam
    # weighting filters driven by their accelerations
    C_cost = np.zeros((len(outputs), n))
    row = n_m + n_f
    names = []
    for k, ((name, f_acc, f_tilt), (fa, fb, fc, fd)) in enumerate(zip(outputs, filters)):
        drive = f_acc * acc
        if f_tilt:
            drive = drive.copy()
            drive[iq] += f_tilt
            drive[il] += f_tilt
        m = fa.shape[0]
        A[row:row + m, row:row + m] = fa
        A[row:row + m] += np.outer(fb[:, 0], drive)
        C_cost[k, row:row + m] = fc[0]
        C_cost[k] += fd[0, 0] * drive
        names += [f"{name.lower()}{k}_{i + 1}" for i in range(m)]
        row += m
    C_stroke = np.zeros((1, n))
    C_stroke[0, iq] = 1.0
    return AxisModel(axis=axis, A=A, B=B, E=E, C_cost=C_cost, C_stroke=C_stroke,
                     states=tuple(meas + forces + names), n_measured=n_m, n_force=n_f,
                     ts=ctl.inner_ts * round(ctl.outer_ts / ctl.inner_ts), inertia=inertia,
                     k_b=k_b, d_b=d_b, lam=lam)


def axis_models(params: ParameterSet, lam: float | None = None) -> dict[str, AxisModel]:
    """:func:`axis_model` of heave, roll and pitch.

    Parameters
    ----------
    params : ParameterSet
    lam : float, optional
        Force-loop time constant (s).
    """
    return {axis: axis_model(params, axis, lam) for axis in AXES}
