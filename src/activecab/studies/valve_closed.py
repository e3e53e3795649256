"""The valve-closed study (thesis 1.4, 3.10.1, fig. 3.5): with every valve closed the upper
frame must follow the lower frame.

The plant is the nonlinear 3-DOF model (:mod:`activecab.mechanics.frame`) carried by four
sealed cylinders (:mod:`activecab.hydraulics.locked`) that hold the static load at
mid-stroke; the lower frame moves as a :class:`~activecab.excitation.motion.LowerFrameMotion`.
The study reports how closely the upper frame follows: per axis the largest difference,
and for a sine the amplitude ratio and phase of upper over lower.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit

from activecab.excitation.motion import AXES, LowerFrameMotion
from activecab.hydraulics.locked import holding_pressures, oil_column_stiffness, valve_closed_force
from activecab.mechanics.frame import (Dist, State, cylinder_displacements,
                                       cylinder_velocities, frame_derivatives, static_forces)
from activecab.numerics.rk4 import rk4_combine, rk4_point
from activecab.params.flat import cylinder_array, mechanics_array
from activecab.params.schema import ParameterSet

__all__ = ["ValveClosedResult", "valve_closed_response", "MODEL"]

MODEL = ("nonlinear 3-DOF upper frame (eqs. 3.15-3.36) on four sealed cylinders "
         "(P = P0 - beta ln V/V0, eq. 5.5)")

_AXIS_STATE = (State.Z_E, State.PHI, State.THETA)

_NW = int(Dist.SIZE)  # the disturbance's columns (numba takes no enum in np.empty)


@dataclass(frozen=True)
class ValveClosedResult:
    """Time series and tracking metrics of a valve-closed run.

    Attributes
    ----------
    t : ndarray (N,)
    lower, upper : ndarray (N, 3)
        Heave (m), roll and pitch (rad) of the lower and the upper frame (earth frame).
    strokes : ndarray (N, 4)
        Cylinder displacements from mid-stroke (m).
    forces : ndarray (N, 4)
        Cylinder forces (N).
    max_abs_error : dict
        Per axis, max |upper - lower| (m or rad).
    relative_error : dict
        Per axis, max |upper - lower| over max |lower| (NaN for an axis at rest).
    gain, phase_deg : dict
        Per axis, amplitude ratio and phase of upper over lower at the excitation
        frequency (only for a sine; NaN otherwise).
    params, excitation, model : str
        Provenance.
    """

    t: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    strokes: np.ndarray
    forces: np.ndarray
    max_abs_error: dict
    relative_error: dict
    gain: dict
    phase_deg: dict
    params: str
    excitation: str
    model: str = MODEL
    oil_column_stiffness_n_per_m: float = field(default=float("nan"))


@njit(cache=True)
def _rhs(x, w, pm, pc, x0, pa0, pb0, z, zd, F, dx):
    cylinder_displacements(x, w, pm, z)
    cylinder_velocities(x, w, pm, zd)
    for i in range(4):
        F[i] = valve_closed_force(x0 + z[i], zd[i], x0, pa0[i], pb0[i], pc)
    frame_derivatives(x, F, w, pm, dx)


@njit(cache=True)
def _integrate(x_init, w, n_sub, h, pm, pc, x0, pa0, pb0, xs, zs, fs):
    """Fixed-step RK4 (:mod:`activecab.numerics.rk4`) with ``n_sub`` steps per disturbance sample (linear interpolation)."""
    n = w.shape[0]
    x = x_init.copy()
    k1 = np.empty(8)
    k2 = np.empty(8)
    k3 = np.empty(8)
    k4 = np.empty(8)
    tmp = np.empty(8)
    wa = np.empty(_NW)
    z = np.empty(4)
    zd = np.empty(4)
    F = np.empty(4)
    for k in range(n):
        xs[k] = x
        _rhs(x, w[k], pm, pc, x0, pa0, pb0, z, zd, F, k1)
        zs[k] = z
        fs[k] = F
        if k == n - 1:
            break
        for j in range(n_sub):
            s0 = j / n_sub
            sm = (j + 0.5) / n_sub
            s1 = (j + 1.0) / n_sub
            for i in range(_NW):
                wa[i] = w[k, i] + s0 * (w[k + 1, i] - w[k, i])
            _rhs(x, wa, pm, pc, x0, pa0, pb0, z, zd, F, k1)
            for i in range(_NW):
                wa[i] = w[k, i] + sm * (w[k + 1, i] - w[k, i])
            rk4_point(x, k1, 0.5, h, tmp)
            _rhs(tmp, wa, pm, pc, x0, pa0, pb0, z, zd, F, k2)
            rk4_point(x, k2, 0.5, h, tmp)
            _rhs(tmp, wa, pm, pc, x0, pa0, pb0, z, zd, F, k3)
            for i in range(_NW):
                wa[i] = w[k, i] + s1 * (w[k + 1, i] - w[k, i])
            rk4_point(x, k3, 1.0, h, tmp)
            _rhs(tmp, wa, pm, pc, x0, pa0, pb0, z, zd, F, k4)
            rk4_combine(x, k1, k2, k3, k4, h, x)


def _sine_fit(t, y, freq_hz):
    """Complex amplitude of ``y`` at ``freq_hz`` by least squares (with an offset)."""
    w = 2 * np.pi * freq_hz
    basis = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    (a, b, _), *_ = np.linalg.lstsq(basis, y, rcond=None)
    return complex(a, b)


def valve_closed_response(params: ParameterSet, motion: LowerFrameMotion,
                          max_step: float = 1e-4, rod_pressure: float | None = None
                          ) -> ValveClosedResult:
    """Simulate the suspension with every valve closed, driven by the lower frame.

    Parameters
    ----------
    params : ParameterSet
    motion : LowerFrameMotion
        The lower frame's motion; the upper frame starts level at mid-stroke moving with it.
    max_step : float
        Largest integration step (s); the oil column's natural frequencies are tens of Hz,
        so 1e-4 s resolves them with RK4 (see the convergence test).
    rod_pressure : float, optional
        Rod-side pressure when the valve closed (Pa); default half the supply pressure. The
        piston side holds the static load with it.
    """
    pm = mechanics_array(params)
    pc = cylinder_array(params)
    x_mid = 0.5 * params.geometry.stroke
    p_b = 0.5 * params.hydraulics.P_s if rod_pressure is None else rod_pressure
    pa0, pb0 = holding_pressures(static_forces(params), p_b, pc)

    motion = motion.whole()  # a short sine: all of it
    w = np.ascontiguousarray(motion.disturbance())
    n_sub = max(1, int(np.ceil(motion.dt / max_step - 1e-9)))
    h = motion.dt / n_sub
    x_init = np.zeros(State.SIZE)
    x_init[State.Z_E] = w[0, Dist.Z_L]
    x_init[State.PHI] = w[0, Dist.PHI_L]
    x_init[State.THETA] = w[0, Dist.THETA_L]
    x_init[State.V_BZ] = w[0, Dist.Z_L_DOT]
    x_init[State.R] = w[0, Dist.PHI_L_DOT]
    x_init[State.P] = w[0, Dist.THETA_L_DOT]
    n = w.shape[0]
    xs, zs, fs = np.empty((n, State.SIZE)), np.empty((n, 4)), np.empty((n, 4))
    _integrate(x_init, w, n_sub, h, pm, pc, x_mid, pa0, pb0, xs, zs, fs)

    upper = xs[:, list(_AXIS_STATE)]
    lower = motion.position
    err = np.abs(upper - lower).max(axis=0)
    peak = np.abs(lower).max(axis=0)
    freq = motion.meta.get("freq_hz") if motion.meta.get("generator") == "sine" else None
    gain, phase = {}, {}
    for j, axis in enumerate(AXES):
        if freq and peak[j] > 0:
            ratio = _sine_fit(motion.t, upper[:, j], freq) / _sine_fit(motion.t, lower[:, j], freq)
            gain[axis], phase[axis] = abs(ratio), float(np.degrees(np.angle(ratio)))
        else:
            gain[axis], phase[axis] = float("nan"), float("nan")
    return ValveClosedResult(
        t=motion.t, lower=lower, upper=upper, strokes=zs, forces=fs,
        max_abs_error=dict(zip(AXES, err.tolist())),
        relative_error={a: (e / p if p > 0 else float("nan"))
                        for a, e, p in zip(AXES, err.tolist(), peak.tolist())},
        gain=gain, phase_deg=phase, params=params.name, excitation=motion.label,
        oil_column_stiffness_n_per_m=oil_column_stiffness(x_mid, pc))
