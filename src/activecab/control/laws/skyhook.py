"""Skyhook control of heave, roll and pitch (Karnopp et al. 1974; thesis 9.2).

Per axis (heave z, roll phi, pitch theta), on the state estimate, a net force or torque

    U = -c_s v_abs + c_g v_lower - k_c q_rel - d_c q_rel'

with v_abs the upper frame's absolute velocity (V_ABS; the body rates R, P for roll and
pitch), q_rel the pose relative to the lower frame (Z_REL, PHI_D, THETA_D), q_rel' its
rate, and v_lower = v_abs - q_rel' the lower frame's absolute velocity. The relative rates
come from the estimate's stroke velocities through the linearised inverse of
:func:`~activecab.mechanics.kinematics.pose_from_strokes`: theta_d' = ((sd1 + sd2) -
(sd3 + sd4)) / (2 l_l), phi_d' = ((sd2 - sd1) + (sd4 - sd3)) / (2 l_w), z_d' = mean(sd)
- mean(y) phi_d' + mean(x) theta_d'. Skyhook has c_g = 0; the hybrid law
(:mod:`activecab.control.laws.hybrid`) c_s = alpha G, c_g = (1 - alpha) G.

Gains from target frequencies and damping ratios (``params.control``), with I the axis's
mass or inertia about O (:func:`~activecab.control.design.axis_inertia`) and
w_c = 2 pi ``skyhook_centring_hz``:

- skyhook G = 2 ``skyhook_zeta`` w_c I (0.7 at 1 Hz: 17.6 kN s/m on the cabin's heave);
- centring: the total relative stiffness is I w_c^2 and the relative damping
  2 ``skyhook_centring_zeta`` w_c I; the bushings' k and d (roll, pitch) are subtracted
  (k_c = I w_c^2 - k_bushing, clipped at 0), and without feedback linearisation the
  tipping stiffness g m_cab h_cab + coeff_rod is added.

On the linear heave plant with ideal force actuators, m z_u'' = U, this gives the
transmissibility z_u / z_l = ((c_g + d_c) s + k_c) / (m s^2 + (c_s + d_c) s + k_c).

The cabin is open-loop unstable in roll and pitch (the tipping stiffness g m_cab h_cab =
8.58 kN m/rad exceeds the bushings' 0.69 and 1.38 kN m/rad): as
:func:`activecab.control.outer.thesis_forces` does, the law feeds the tipping torques
(g m_cab h_cab cos(theta) + coeff_rod) sin(phi) and (g m_cab h_cab + coeff_rod)
sin(theta) back (feedback linearisation, ``Settings.feedback_linearisation``) and the net
force U_z, its weight m g cos(phi) cos(theta) and the centrifugal term m_cab h_cab (r^2 +
p^2) over c = cos(phi_d) cos(theta_d); the design also asks that the centring stiffness
alone exceed the tipping stiffness (I w_c^2 = 48 kN m/rad in roll with the cabin), so a
mismatch of the cancellation cannot tip it. The allocation is
:func:`activecab.control.outer.linearised_allocation` (feedback linearisation and the
closed-form allocation, shared with the thesis' law). The law has no state.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from activecab.control.design import axis_inertia
from activecab.control.estimate import Est
from activecab.control.interface import LAW_STEP, BuiltLaw, Law
from activecab.control.outer import linearised_allocation
from activecab.errors import InputError
from activecab.numerics.layout import layout
from activecab.params.flat import Mech
from activecab.params.schema import ParameterSet

__all__ = ["LAW", "Coef", "AXES", "gains", "design", "build", "reset", "step",
           "skyhook_forces", "relative_rates", "transmissibility", "DESIGN_SPACE"]

AXES = ("heave", "roll", "pitch")
Coef = layout("Coef", [("CS", 3), ("CG", 3), ("K", 3), ("D", 3), ("FL", 1)],
              "Coefficients of the skyhook laws: per axis (heave, roll, pitch) skyhook, "
              "groundhook, centring stiffness and damping; feedback linearisation on (1).")


def gains(params: ParameterSet, alpha: float = 1.0,
          feedback_linearisation: bool = True) -> dict:
    """The gains per axis (see the module docstring).

    Parameters
    ----------
    params : ParameterSet
    alpha : float
        Skyhook weight of the hybrid law (1: skyhook).
    feedback_linearisation : bool
        Whether the law cancels the tipping torques.

    Returns
    -------
    dict
        Per axis ``c_sky``, ``c_ground`` (N s/m or N m s/rad), ``k_centring``,
        ``d_centring`` and the ``tipping_stiffness`` (N m/rad) the centring must exceed.
    """
    k = params.control
    w = 2.0 * math.pi * k.skyhook_centring_hz
    tip = params.environment.g * params.static_moment + (
        params.cabin.coeff_rod if params.cabin else 0.0)
    out = {}
    for axis in AXES:
        inertia = axis_inertia(params, axis)
        g_sky = 2.0 * k.skyhook_zeta * w * inertia
        tipping = 0.0 if axis == "heave" else tip
        k_total = inertia * w**2
        if axis != "heave" and k_total <= tipping:
            raise InputError("control.skyhook_centring_hz", k.skyhook_centring_hz,
                             f"a centring frequency whose {axis} stiffness I w^2 exceeds the "
                             f"cabin's tipping stiffness {tipping:.0f} N m/rad")
        k_b, d_b = params.bushings.of_axis(axis)
        k_c = k_total - k_b + (0.0 if feedback_linearisation else tipping)
        d_c = 2.0 * k.skyhook_centring_zeta * w * inertia - d_b
        out[axis] = {"c_sky": alpha * g_sky, "c_ground": (1.0 - alpha) * g_sky,
                     "k_centring": max(k_c, 0.0), "d_centring": max(d_c, 0.0),
                     "tipping_stiffness": tipping}
    return out


def design(params: ParameterSet, options, alpha: float = 1.0) -> BuiltLaw:
    """The coefficients for a skyhook weight ``alpha`` (1 skyhook, below it hybrid).

    Parameters
    ----------
    params : ParameterSet
    options : Settings
        ``feedback_linearisation`` is read.
    alpha : float
        Skyhook weight.
    """
    fl = bool(getattr(options, "feedback_linearisation", True))
    g = gains(params, alpha, fl)
    c = np.zeros(Coef.SIZE)
    for i, axis in enumerate(AXES):
        c[Coef.CS + i] = g[axis]["c_sky"]
        c[Coef.CG + i] = g[axis]["c_ground"]
        c[Coef.K + i] = g[axis]["k_centring"]
        c[Coef.D + i] = g[axis]["d_centring"]
    c[Coef.FL] = 1.0 if fl else 0.0
    return BuiltLaw(c, np.zeros(1), {"gains": g, "alpha": alpha,
                                     "feedback_linearisation": fl})


def build(params: ParameterSet, options) -> BuiltLaw:
    """Skyhook's coefficients (``alpha = 1``) and its (empty) state.

    Parameters
    ----------
    params : ParameterSet
    options : Settings
    """
    return design(params, options, 1.0)


@njit(cache=True)
def relative_rates(est, pm):
    """Relative heave, roll and pitch rates from the estimate's stroke velocities.

    Parameters
    ----------
    est : ndarray
        State estimate (:data:`~activecab.control.estimate.Est`).
    pm : ndarray
        Mechanical parameters (the joints' coordinates).

    Returns
    -------
    z_d_dot, phi_d_dot, theta_d_dot : float
    """
    sd = est[Est.SD1:Est.SD1 + 4]
    x, y = pm[Mech.X1:Mech.X1 + 4], pm[Mech.Y1:Mech.Y1 + 4]
    theta_dot = ((sd[0] + sd[1]) - (sd[2] + sd[3])) / (2.0 * (x[2] - x[0]))
    phi_dot = ((sd[1] - sd[0]) + (sd[3] - sd[2])) / (2.0 * (y[1] - y[0]))
    z_dot = (0.25 * (sd[0] + sd[1] + sd[2] + sd[3])
             - 0.25 * (y[0] + y[1] + y[2] + y[3]) * phi_dot
             + 0.25 * (x[0] + x[1] + x[2] + x[3]) * theta_dot)
    return z_dot, phi_dot, theta_dot


@njit(cache=True)
def skyhook_forces(coef, est, pm, forces):
    """The four force references of the skyhook laws from the estimate.

    Parameters
    ----------
    coef : ndarray
        Coefficients (:data:`Coef`).
    est : ndarray
        State estimate.
    pm : ndarray
        Mechanical parameters.
    forces : ndarray, shape (4,)
        Receives the force references (N).
    """
    z_dot, phi_dot, theta_dot = relative_rates(est, pm)
    v_abs = (est[Est.V_ABS], est[Est.R], est[Est.P])
    rel = (est[Est.Z_REL], est[Est.PHI_D], est[Est.THETA_D])
    rel_dot = (z_dot, phi_dot, theta_dot)
    u0 = 0.0
    u1 = 0.0
    u2 = 0.0
    for i in range(3):
        v_lower = v_abs[i] - rel_dot[i]
        u = (-coef[Coef.CS + i] * v_abs[i] + coef[Coef.CG + i] * v_lower
             - coef[Coef.K + i] * rel[i] - coef[Coef.D + i] * rel_dot[i])
        if i == 0:
            u0 = u
        elif i == 1:
            u1 = u
        else:
            u2 = u
    linearised_allocation(coef[Coef.FL] > 0.5, u0, u1, u2, est[Est.PHI], est[Est.THETA],
                          est[Est.R], est[Est.P], est[Est.PHI_D], est[Est.THETA_D], pm, forces)


@njit(cache=True)
def reset(coef, state, meas, est, pm):
    """Nothing to settle: the law has no state.

    Parameters
    ----------
    coef, state : ndarray
        Coefficients and (unused) state.
    meas : ndarray
        Measurement vector (unused).
    est : ndarray
        State estimate (unused).
    pm : ndarray
        Mechanical parameters (unused).
    """
    state[0] = 0.0


@njit(LAW_STEP, cache=True)
def step(coef, state, meas, est, pm, forces):
    """One outer sample: the four force references from the estimate.

    Parameters
    ----------
    coef, state : ndarray
        Coefficients and (unused) state.
    meas : ndarray
        Measurement vector (unused: the law reads the estimate).
    est : ndarray
        State estimate (:data:`~activecab.control.estimate.Est`).
    pm : ndarray
        Mechanical parameters.
    forces : ndarray, shape (4,)
        Receives the force references (N).
    """
    skyhook_forces(coef, est, pm, forces)


def transmissibility(params: ParameterSet, axis: str, f_hz, alpha: float = 1.0):
    """Linear prediction of upper over lower frame motion (complex) at ``f_hz`` (Hz).

    Ideal force actuators (the force loops' lag neglected), feedback linearisation on, the
    law's force held for the outer sample (zero-order hold Z = (1 - e^{-s T_s}) / (s T_s),
    its images neglected); with the axis's bushings k_b + d_b s:

        q_u / q_l = (Z (c_g s + k_c + d_c s) + k_b + d_b s)
                    / (I s^2 + Z (c_s s + k_c + d_c s) + k_b + d_b s)

    Parameters
    ----------
    params : ParameterSet
    axis : {"heave", "roll", "pitch"}
    f_hz : float or array_like
    alpha : float
        Skyhook weight (1 skyhook; the hybrid law's ``control.hybrid_alpha``).
    """
    g = gains(params, alpha)[axis]
    k_b, d_b = params.bushings.of_axis(axis)
    ts = params.control.outer_ts
    s = 2j * np.pi * np.atleast_1d(np.asarray(f_hz, float))
    z = (1 - np.exp(-s * ts)) / (s * ts)
    rel = g["k_centring"] + g["d_centring"] * s
    num = z * (g["c_ground"] * s + rel) + k_b + d_b * s
    den = axis_inertia(params, axis) * s**2 + z * (g["c_sky"] * s + rel) + k_b + d_b * s
    out = num / den
    return out if np.ndim(f_hz) else complex(out[0])


#: tune's ranges: the centring above the 0.42 Hz where its roll stiffness meets the tipping
#: stiffness, below the 4-8 Hz of Wk's peak
DESIGN_SPACE = {"skyhook_centring_hz": (0.5, 2.5, True), "skyhook_zeta": (0.1, 2.0, True),
                "skyhook_centring_zeta": (0.0, 1.0, False)}

LAW = Law(
    name="skyhook",
    description="skyhook damping of the absolute heave velocity and roll and pitch rates "
                "with a centring spring-damper on the relative pose, feedback "
                "linearisation, closed-form allocation (Karnopp 1974; 9.2)",
    build=build, reset=reset, step=step,
    design_keys=("control.skyhook_centring_hz", "control.skyhook_zeta",
                 "control.skyhook_centring_zeta"),
    transmissibility=transmissibility, design_space=DESIGN_SPACE)
