"""The linearised, decoupled model of the upper frame (eq. 3.31) and the design plants of
eqs. 4.12-4.15, as python-control objects.

Linearised about rest (level, mid-stroke, gravity carried by the static cylinder forces of
:func:`~activecab.mechanics.frame.static_forces`), the nonlinear model of
:mod:`activecab.mechanics.frame` becomes ``x' = A x + B u + E w`` with the virtual inputs
u = [U_z, U_phi, U_theta] (deviations from the static load) and the lower-frame disturbance
w of :class:`~activecab.mechanics.frame.Dist`. Per axis, from net force or torque to heave
or angle with the lower frame at rest, three plants are offered:

``design``
    eqs. 4.12-4.15: 1/(m s^2) and I_2/s^2, the bushings left as unmodelled dynamics (and,
    with the cabin, gravity's tipping torque cancelled by feedback linearisation, 3.9).
``with_bushings``
    eq. 3.31: I_2/(s^2 + I_2 d s + I_2 k).
``open_loop``
    the exact linearisation of the nonlinear plant: with the cabin, gravity's tipping
    stiffness m_cab g h_cab (+ coeff_rod) opposes the bushings' and, being larger, makes
    roll and pitch unstable (an inverted pendulum). Equal to ``with_bushings`` for the
    frame alone.

Eq. 3.31 as printed has lost most of its rows in extraction; the rows here are derived
from 3.9, 3.17, 3.20-3.23 and checked against a finite-difference Jacobian of the
nonlinear model by :func:`linearisation_error`.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from activecab.mechanics.frame import Dist, State, frame_rhs, input_matrix, static_forces
from activecab.params.flat import mechanics_array
from activecab.params.schema import ParameterSet
from activecab.names import AXES

__all__ = [
    "PLANT_KINDS",
    "AXES",
    "LinearModel",
    "linearize",
    "linear_model",
    "axis_plant",
    "axis_plants",
    "linearisation_error",
]

PLANT_KINDS = ("design", "with_bushings", "open_loop")
STATE_NAMES = ("z_e", "v_bz", "phi", "r", "theta", "p", "phi_delta", "theta_delta")
INPUT_NAMES = ("U_z", "U_phi", "U_theta")
DIST_NAMES = ("z_l", "z_l_dot", "phi_l", "phi_l_dot", "theta_l", "theta_l_dot", "x_l_ddot",
              "y_l_ddot")


@dataclass(frozen=True)
class LinearModel:
    """Matrices of ``x' = A x + B u + E w`` (SI units)."""

    A: np.ndarray
    B: np.ndarray
    E: np.ndarray


def linearize(params: ParameterSet) -> LinearModel:
    """Analytic linearisation of the nonlinear 3-DOF model at rest (eq. 3.31, coupled).

    The roll-pitch rows keep the product of inertia; with I_xy = 0 they decouple into the
    per-axis plants of :func:`axis_plant`.
    """
    S = State
    m = params.mass
    minv = np.linalg.inv(params.inertia)
    b = params.bushings
    k_tip = params.environment.g * params.static_moment + (
        params.cabin.coeff_rod if params.cabin else 0.0)

    A = np.zeros((S.SIZE, S.SIZE))
    B = np.zeros((S.SIZE, 3))
    E = np.zeros((S.SIZE, Dist.SIZE))
    A[S.Z_E, S.V_BZ] = 1.0
    B[S.V_BZ, 0] = 1.0 / m
    A[S.PHI, S.R] = 1.0
    A[S.THETA, S.P] = 1.0
    A[S.PHI_D, S.R] = 1.0
    A[S.THETA_D, S.P] = 1.0
    E[S.PHI_D, Dist.PHI_L_DOT] = -1.0
    E[S.THETA_D, Dist.THETA_L_DOT] = -1.0
    # generalized moments [M_phi, M_theta] as linear functions of (x, u, w)
    mx = np.zeros((2, S.SIZE))
    mu = np.zeros((2, 3))
    mw = np.zeros((2, Dist.SIZE))
    mx[0, S.R], mx[0, S.PHI_D], mx[0, S.PHI] = -b.d_roll, -b.k_roll, k_tip
    mx[1, S.P], mx[1, S.THETA_D], mx[1, S.THETA] = -b.d_pitch, -b.k_pitch, k_tip
    mu[0, 1] = mu[1, 2] = 1.0
    mw[0, Dist.PHI_L_DOT] = b.d_roll
    mw[1, Dist.THETA_L_DOT] = b.d_pitch
    mw[0, Dist.A_Y] = params.static_moment          # the base's horizontal acceleration
    mw[1, Dist.A_X] = -params.static_moment         # (mechanics.frame), at rest
    A[[S.R, S.P], :] = minv @ mx
    B[[S.R, S.P], :] = minv @ mu
    E[[S.R, S.P], :] = minv @ mw
    return LinearModel(A, B, E)


def linear_model(params: ParameterSet) -> control.StateSpace:
    """The coupled linear model as a named python-control state space.

    Inputs are ``U_z, U_phi, U_theta`` then the disturbance ``z_l ... y_l_ddot``;
    outputs are the eight states.
    """
    lin = linearize(params)
    return control.ss(lin.A, np.hstack([lin.B, lin.E]), np.eye(State.SIZE),
                      np.zeros((State.SIZE, 3 + Dist.SIZE)),
                      inputs=list(INPUT_NAMES + DIST_NAMES), outputs=list(STATE_NAMES),
                      states=list(STATE_NAMES), name=f"frame_linear[{params.name}]")


def axis_plant(params: ParameterSet, axis: str, kind: str = "design") -> control.TransferFunction:
    """Transfer function from net force (N) or torque (N m) to heave (m) or angle (rad).

    Parameters
    ----------
    params : ParameterSet
    axis : {"heave", "roll", "pitch"}
    kind : {"design", "with_bushings", "open_loop"}
        See the module docstring.

    Examples
    --------
    >>> from activecab.params import default
    >>> G = axis_plant(default("frame"), "roll")
    >>> round(float(G.num[0][0][-1]), 5)
    0.03782
    """
    if axis not in AXES:
        raise ValueError(f"axis must be one of {AXES}, not {axis!r}")
    if kind not in PLANT_KINDS:
        raise ValueError(f"kind must be one of {PLANT_KINDS}, not {kind!r}")
    if axis == "heave":
        return control.tf([1.0 / params.mass], [1.0, 0.0, 0.0], inputs="U_z", outputs="z")
    minv = np.linalg.inv(params.inertia)
    i = 0 if axis == "roll" else 1
    gain = minv[i, i]  # I_2 of eq. 4.13 for roll
    k, d = params.bushings.of_axis(axis)
    k_tip = params.environment.g * params.static_moment + (
        params.cabin.coeff_rod if params.cabin else 0.0)
    den = {"design": [1.0, 0.0, 0.0],
           "with_bushings": [1.0, gain * d, gain * k],
           "open_loop": [1.0, gain * d, gain * (k - k_tip)]}[kind]
    names = {"roll": ("U_phi", "phi"), "pitch": ("U_theta", "theta")}[axis]
    return control.tf([gain], den, inputs=names[0], outputs=names[1])


def axis_plants(params: ParameterSet, kind: str = "design") -> dict[str, control.TransferFunction]:
    """:func:`axis_plant` for heave, roll and pitch.

    Parameters
    ----------
    params : ParameterSet
    kind : {"design", "with_bushings", "open_loop"}
    """
    return {axis: axis_plant(params, axis, kind) for axis in AXES}


def linearisation_error(params: ParameterSet, eps: float = 1e-6) -> float:
    """Largest absolute difference between the analytic A, B, E and central differences.

    The nonlinear model is evaluated at rest with the cylinder forces
    F = F_0 + A_eq^+ u, F_0 the static forces, so that u are the virtual inputs.

    Parameters
    ----------
    params : ParameterSet
    eps : float
        Finite-difference step.
    """
    p = mechanics_array(params)
    f0 = static_forces(params)
    alloc = np.linalg.pinv(input_matrix(params))
    x0, u0, w0 = np.zeros(State.SIZE), np.zeros(3), np.zeros(Dist.SIZE)

    def f(x, u, w):
        return frame_rhs(x, f0 + alloc @ u, w, p)

    def jac(which, n):
        cols = []
        for j in range(n):
            d = np.zeros(n)
            d[j] = eps
            args_p = [x0, u0, w0]
            args_m = [x0, u0, w0]
            args_p[which] = args_p[which] + d
            args_m[which] = args_m[which] - d
            cols.append((f(*args_p) - f(*args_m)) / (2 * eps))
        return np.column_stack(cols)

    lin = linearize(params)
    return float(max(np.abs(jac(0, State.SIZE) - lin.A).max(),
                     np.abs(jac(1, 3) - lin.B).max(),
                     np.abs(jac(2, Dist.SIZE) - lin.E).max()))
