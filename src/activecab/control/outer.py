"""The outer loops for roll, pitch and heave (thesis 4.2-4.3, figs. 4.3 and 4.8).

Per outer sample (T_s = ``control.outer_ts``, zero-order hold to the force loop):

1. References. Roll and pitch: the lower frame's angles through the first-order low-pass
   of :func:`activecab.control.design.reference_lowpass_hz` (4.2.2-4.2.3). Heave (4.3):
   the relative heave between the frames (the mean stroke) is controlled; its reference is
   minus the lower frame's band-passed displacement estimated from its accelerometer
   (:func:`activecab.control.discrete.heave_reference_filter`), so that the upper frame
   follows the slow ground and stands still in the band. The thesis says the velocity "of
   cabin" feeds the reference; we take the lower frame's accelerometer, the measurement the
   thesis' data set provides (chapter 6), which makes the heave loop the analogue of the
   roll and pitch ones (documented choice). With the relative heave measured, the lower
   frame enters through the feedback: z_u = T (z_l + r). The reference r = -z_hat of a
   one-degree-of-freedom loop gives z_u = T (1 - BP) z_l; since the sPID weights its
   reference (set-point weight b != 1), we feed z_hat into the measurement instead
   (reference 0, measurement z_rel + z_hat), which gives exactly that response.
2. sPID per axis (:mod:`activecab.control.discrete`) on the absolute roll and pitch angles
   and on the relative heave: the net torque / force for the design plants 4.14-4.15.
3. Centring. Configuration ``frame`` (fig. 4.3): four stroke-feedback PDs, one per
   cylinder, with a low-passed D part, added to the allocated forces (they bypass the
   allocation, as in the thesis). Configuration ``cabin`` (fig. 4.8): angular-difference
   PD feedback on phi_delta, theta_delta added to the net torques, so all effort goes
   through the allocation.
4. Feedback linearisation (3.6, 3.9), switchable: the cylinders push along the lower
   frame's normal, so the body-frame net force is c sum(F) with c = cos(phi_d) cos(theta_d)
   (the torque rows of A_eq carry c already): U_z = (U_z,lin + m g cos(phi) cos(theta)
   - m_cab h_cab (r^2 + p^2)) / c; the cabin's tipping torques (g m_cab h_cab cos(theta) +
   coeff_rod) sin(phi) and (g m_cab h_cab + coeff_rod) sin(theta) are subtracted. Without
   it, only the static weight m g is fed forward and A_eq is taken at zero angles.
5. Allocation: :func:`activecab.control.allocation.closed_form_kernel`.

Everything below runs compiled (:func:`controller_step`, :func:`run_closed_loop`) over
flat arrays built once by :func:`controller_array`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numba import njit

from activecab.control.allocation import closed_form_kernel
from activecab.control.design import (angle_feedback_gains, design_all, reference_lowpass_hz,
                                      stroke_feedback_gains)
from activecab.control.discrete import (Pid, PidState, chain_reset, chain_step,
                                        heave_reference_filter, lowpass, pid_reset, pid_step,
                                        section)
from activecab.errors import InputError
from activecab.excitation.motion import LowerFrameMotion
from activecab.mechanics.frame import Dist, State, cylinder_displacements
from activecab.params.flat import Mech, mechanics_array
from activecab.params.memo import by_params
from activecab.params.schema import ParameterSet
from activecab.mechanics.frame import rk4_frame_step

__all__ = ["Ctl", "CState", "controller_array", "controller_state", "controller_reset",
           "controller_step", "thesis_forces", "thesis_reset", "linearised_allocation",
           "run_closed_loop", "ClosedLoopRun", "simulate"]


class Ctl(IntEnum):
    """Layout of the controller coefficient array."""

    PID_HEAVE = 0                       # Pid.SIZE each
    PID_ROLL = PID_HEAVE + Pid.SIZE
    PID_PITCH = PID_ROLL + Pid.SIZE
    REF_LP = PID_PITCH + Pid.SIZE       # one first-order section (4 values)
    HEAVE_REF = REF_LP + 4              # three sections (12 values)
    D_FILT = HEAVE_REF + 12             # filtered differentiator s / (T_f s + 1)
    MODE = D_FILT + 4                   # 0: frame (stroke feedback), 1: cabin (angle diff.)
    FL = MODE + 1                       # feedback linearisation on (1) or off (0)
    SF_K = FL + 1                       # stroke feedback per cylinder (N/m)
    SF_D = SF_K + 1                     # (N s/m)
    AD_ROLL_K = SF_D + 1                # angular-difference feedback (N m/rad)
    AD_ROLL_D = AD_ROLL_K + 1           # (N m s/rad)
    AD_PITCH_K = AD_ROLL_D + 1
    AD_PITCH_D = AD_PITCH_K + 1
    SIZE = AD_PITCH_D + 1


class CState(IntEnum):
    """Layout of the controller state array."""

    PID_HEAVE = 0                       # PidState.SIZE each
    PID_ROLL = PID_HEAVE + PidState.SIZE
    PID_PITCH = PID_ROLL + PidState.SIZE
    REF_ROLL = PID_PITCH + PidState.SIZE  # 2 per section
    REF_PITCH = REF_ROLL + 2
    HEAVE_REF = REF_PITCH + 2           # 6
    D_STROKE = HEAVE_REF + 6            # 4 filtered differentiators, 2 each
    D_ROLL = D_STROKE + 8
    D_PITCH = D_ROLL + 2
    SIZE = D_PITCH + 2


def controller_array(params: ParameterSet, feedback_linearisation: bool = True,
                     mode: str | None = None, designs=None) -> np.ndarray:
    """Build the flat coefficient array of the outer loops from the design procedure.

    Parameters
    ----------
    params : ParameterSet
    feedback_linearisation : bool
        Step 4 of the module docstring.
    mode : {"frame", "cabin"}, optional
        Centring strategy; default ``params.base``.
    designs : dict, optional
        :func:`activecab.control.design.design_all` of ``params`` (computed if omitted).

    Notes
    -----
    Without ``designs``, computed once per distinct parameter set, ``feedback_linearisation``
    and ``mode`` within a process (:func:`activecab.params.memo.by_params`; each call
    returns a copy of the array).
    """
    if designs is None:
        return _controller_array(params, bool(feedback_linearisation), mode)
    return _controller_array.uncached(params, feedback_linearisation, mode, designs)


@by_params(maxsize=32, copy=np.copy)
def _controller_array(params: ParameterSet, feedback_linearisation: bool = True,
                      mode: str | None = None, designs=None) -> np.ndarray:
    mode = params.base if mode is None else mode
    if mode not in ("frame", "cabin"):
        raise InputError("mode", mode, "'frame' (stroke feedback) or 'cabin' (angular "
                         "difference feedback)")
    ts = params.control.outer_ts
    designs = design_all(params) if designs is None else designs
    c = np.zeros(Ctl.SIZE)
    c[Ctl.PID_HEAVE:Ctl.PID_HEAVE + Pid.SIZE] = designs["heave"].pid
    c[Ctl.PID_ROLL:Ctl.PID_ROLL + Pid.SIZE] = designs["roll"].pid
    c[Ctl.PID_PITCH:Ctl.PID_PITCH + Pid.SIZE] = designs["pitch"].pid
    c[Ctl.REF_LP:Ctl.REF_LP + 4] = lowpass(reference_lowpass_hz(params), ts)
    k = params.control
    c[Ctl.HEAVE_REF:Ctl.HEAVE_REF + 12] = heave_reference_filter(k.heave_hp_hz,
                                                                 k.heave_lp_hz, ts)
    sf_k, sf_d, tf = stroke_feedback_gains(params)
    c[Ctl.D_FILT:Ctl.D_FILT + 4] = section(tf, 1.0, 0.0, ts)
    c[Ctl.MODE] = 0.0 if mode == "frame" else 1.0
    c[Ctl.FL] = 1.0 if feedback_linearisation else 0.0
    c[Ctl.SF_K], c[Ctl.SF_D] = sf_k, sf_d
    c[Ctl.AD_ROLL_K], c[Ctl.AD_ROLL_D], _ = angle_feedback_gains(params, "roll")
    c[Ctl.AD_PITCH_K], c[Ctl.AD_PITCH_D], _ = angle_feedback_gains(params, "pitch")
    return c


def controller_state() -> np.ndarray:
    """A zero controller state."""
    return np.zeros(CState.SIZE)


@njit(cache=True)
def controller_reset(ctl, cs, x, w, p, z):
    """Put the controller at rest on the plant state ``x`` (filters and PIDs settled).

    Parameters
    ----------
    ctl, cs : ndarray
        Coefficients (:func:`controller_array`) and state, reset in place.
    x : ndarray, shape (8,)
        Plant state (:class:`~activecab.mechanics.frame.State`).
    w : ndarray, shape (8,)
        Disturbance (only the lower frame's heave is read).
    p : ndarray
        Mechanical parameters.
    z : ndarray, shape (4,)
        Cylinder displacements from mid-stroke (m).
    """
    thesis_reset(ctl, cs, x[State.PHI], x[State.THETA], x[State.Z_E] - w[Dist.Z_L],
                 x[State.PHI_D], x[State.THETA_D], z)


@njit(cache=True)
def thesis_reset(ctl, cs, phi, theta, z_rel, phi_d, theta_d, z):
    """:func:`controller_reset` on the measured quantities.

    Parameters
    ----------
    ctl, cs : ndarray
        Coefficients and state, reset in place.
    phi, theta : float
        Upper frame's roll and pitch (rad).
    z_rel : float
        Heave of the upper over the lower frame (m).
    phi_d, theta_d : float
        Roll and pitch of the upper over the lower frame (rad).
    z : ndarray, shape (4,)
        Cylinder displacements from mid-stroke (m).
    """
    phi_l = phi - phi_d
    theta_l = theta - theta_d
    pid_reset(ctl[Ctl.PID_HEAVE:Ctl.PID_HEAVE + Pid.SIZE],
              cs[CState.PID_HEAVE:CState.PID_HEAVE + PidState.SIZE], 0.0, z_rel)
    pid_reset(ctl[Ctl.PID_ROLL:Ctl.PID_ROLL + Pid.SIZE],
              cs[CState.PID_ROLL:CState.PID_ROLL + PidState.SIZE], phi_l, phi)
    pid_reset(ctl[Ctl.PID_PITCH:Ctl.PID_PITCH + Pid.SIZE],
              cs[CState.PID_PITCH:CState.PID_PITCH + PidState.SIZE], theta_l, theta)
    lp = ctl[Ctl.REF_LP:Ctl.REF_LP + 4]
    chain_reset(lp, cs[CState.REF_ROLL:CState.REF_ROLL + 2], phi_l)
    chain_reset(lp, cs[CState.REF_PITCH:CState.REF_PITCH + 2], theta_l)
    chain_reset(ctl[Ctl.HEAVE_REF:Ctl.HEAVE_REF + 12],
                cs[CState.HEAVE_REF:CState.HEAVE_REF + 6], 0.0)
    d = ctl[Ctl.D_FILT:Ctl.D_FILT + 4]
    for i in range(4):
        chain_reset(d, cs[CState.D_STROKE + 2 * i:CState.D_STROKE + 2 * i + 2], z[i])
    chain_reset(d, cs[CState.D_ROLL:CState.D_ROLL + 2], phi_d)
    chain_reset(d, cs[CState.D_PITCH:CState.D_PITCH + 2], theta_d)


@njit(cache=True)
def controller_step(ctl, cs, x, w, a_l, z, p, F):
    """One outer-loop sample: measurements to cylinder forces ``F`` (steps 1-5).

    Ideal sensors: the absolute angles and body rates of the upper frame (IMU and
    inclinometer), the angle differences and strokes (cylinder position sensors), the
    lower frame's heave acceleration ``a_l`` (accelerometer).

    Parameters
    ----------
    ctl, cs : ndarray
        Coefficients (:func:`controller_array`) and state (:class:`CState`).
    x : ndarray, shape (8,)
        Plant state; ``w`` the disturbance (only the relative heave z_e - z_l is read).
    w : ndarray, shape (8,)
        Lower-frame disturbance (:class:`activecab.mechanics.frame.Dist`) at this sample;
        only its heave z_l is read.
    a_l : float
        Lower-frame heave acceleration (m/s^2).
    z : ndarray, shape (4,)
        Cylinder displacements from mid-stroke (m).
    p : ndarray
        Mechanical parameters.
    F : ndarray, shape (4,)
        Receives the cylinder forces (N).
    """
    return thesis_forces(ctl, cs, x[State.PHI], x[State.THETA], x[State.R], x[State.P],
                         x[State.Z_E] - w[Dist.Z_L], x[State.PHI_D], x[State.THETA_D], a_l,
                         z, p, F)


@njit(cache=True, inline="always")
def linearised_allocation(fl, u_z, t_phi, t_theta, phi, theta, r, q, phi_d, theta_d, p, F):
    """Steps 4-5: feedback linearisation (switchable) and the closed-form allocation.

    A law that computes a net heave force and two torques for the linear design plants
    4.14-4.15 hands them here: with ``fl`` the cylinders' projection c = cos(phi_d)
    cos(theta_d), the weight, the cabin's centrifugal force (3.32) and its tipping
    torques (3.33-3.36) are compensated; without it only the weight is fed forward and
    A_eq is taken at zero angles.

    Parameters
    ----------
    fl : bool
        Feedback linearisation on.
    u_z, t_phi, t_theta : float
        Net heave force (N) and roll and pitch torques (N m) of the linear design.
    phi, theta : float
        Upper frame's roll and pitch (rad).
    r, q : float
        Its body roll and pitch rates (rad/s).
    phi_d, theta_d : float
        Roll and pitch of the upper over the lower frame (rad).
    p : ndarray
        Mechanical parameters.
    F : ndarray, shape (4,)
        Receives the cylinder forces (N).
    """
    m, g, s = p[Mech.MASS], p[Mech.G], p[Mech.STATIC_MOMENT]
    if fl:
        c = math.cos(phi_d) * math.cos(theta_d)
        u_z = (u_z + m * g * math.cos(phi) * math.cos(theta) - s * (r * r + q * q)) / c
        t_phi -= (g * s * math.cos(theta) + p[Mech.COEFF_ROD]) * math.sin(phi)
        t_theta -= (g * s + p[Mech.COEFF_ROD]) * math.sin(theta)
        closed_form_kernel(u_z, t_phi, t_theta, phi_d, theta_d, p, F)
    else:
        closed_form_kernel(u_z + m * g, t_phi, t_theta, 0.0, 0.0, p, F)


@njit(cache=True)
def thesis_forces(ctl, cs, phi, theta, r, q, z_rel, phi_d, theta_d, a_l, z, p, F):
    """Steps 1-5 on the measured quantities: the four cylinder forces ``F`` (N).

    Parameters
    ----------
    ctl, cs : ndarray
        Coefficients (:func:`controller_array`) and state (:class:`CState`).
    phi, theta : float
        Upper frame's roll and pitch (rad).
    r, q : float
        Its body roll and pitch rates (rad/s).
    z_rel : float
        Heave of the upper over the lower frame (m).
    phi_d, theta_d : float
        Roll and pitch of the upper over the lower frame (rad).
    a_l : float
        Lower-frame heave acceleration (m/s^2).
    z : ndarray, shape (4,)
        Cylinder displacements from mid-stroke (m).
    p : ndarray
        Mechanical parameters.
    F : ndarray, shape (4,)
        Receives the cylinder forces (N).
    """
    lp = ctl[Ctl.REF_LP:Ctl.REF_LP + 4]
    r_phi = chain_step(lp, cs[CState.REF_ROLL:CState.REF_ROLL + 2], phi - phi_d)
    r_theta = chain_step(lp, cs[CState.REF_PITCH:CState.REF_PITCH + 2], theta - theta_d)
    z_hat = chain_step(ctl[Ctl.HEAVE_REF:Ctl.HEAVE_REF + 12],
                       cs[CState.HEAVE_REF:CState.HEAVE_REF + 6], a_l)
    # reference -z_hat of 4.3, moved onto the measurement (see step 1)
    u_z = pid_step(ctl[Ctl.PID_HEAVE:Ctl.PID_HEAVE + Pid.SIZE],
                   cs[CState.PID_HEAVE:CState.PID_HEAVE + PidState.SIZE], 0.0,
                   z_rel + z_hat)
    t_phi = pid_step(ctl[Ctl.PID_ROLL:Ctl.PID_ROLL + Pid.SIZE],
                     cs[CState.PID_ROLL:CState.PID_ROLL + PidState.SIZE], r_phi, phi)
    t_theta = pid_step(ctl[Ctl.PID_PITCH:Ctl.PID_PITCH + Pid.SIZE],
                       cs[CState.PID_PITCH:CState.PID_PITCH + PidState.SIZE], r_theta, theta)
    d = ctl[Ctl.D_FILT:Ctl.D_FILT + 4]
    cabin = ctl[Ctl.MODE] > 0.5
    if cabin:
        dphi = chain_step(d, cs[CState.D_ROLL:CState.D_ROLL + 2], phi_d)
        dtheta = chain_step(d, cs[CState.D_PITCH:CState.D_PITCH + 2], theta_d)
        t_phi -= ctl[Ctl.AD_ROLL_K] * phi_d + ctl[Ctl.AD_ROLL_D] * dphi
        t_theta -= ctl[Ctl.AD_PITCH_K] * theta_d + ctl[Ctl.AD_PITCH_D] * dtheta
    linearised_allocation(ctl[Ctl.FL] > 0.5, u_z, t_phi, t_theta, phi, theta, r, q, phi_d,
                          theta_d, p, F)
    if not cabin:
        for i in range(4):
            zd = chain_step(d, cs[CState.D_STROKE + 2 * i:CState.D_STROKE + 2 * i + 2], z[i])
            F[i] -= ctl[Ctl.SF_K] * z[i] + ctl[Ctl.SF_D] * zd
    return F


_CSTATE_SIZE = int(CState.SIZE)


@njit(cache=True)
def run_closed_loop(x0, w, a_l, p, ctl, substeps, h, xs, Fs, zs):
    """Closed loop: controller at the outer rate (ZOH), RK4 plant ``substeps`` per sample.

    Parameters
    ----------
    x0 : ndarray, shape (8,)
        Initial state.
    w : ndarray, shape (2 N substeps + 1, 6)
        Disturbance sampled every h/2 (RK4 reads the start, middle and end of each step).
    a_l : ndarray, shape (N,)
        Lower-frame heave acceleration at the outer samples.
    p, ctl : ndarray
        Mechanical parameters and controller coefficients.
    substeps : int
        RK4 plant steps per outer sample.
    h : float
        Plant step (s); T_s = substeps h.
    xs : ndarray, shape (N, 8)
        Receives the state at the outer samples.
    Fs, zs : ndarray, shape (N, 4)
        Receive the forces (N) and the strokes (m, from mid-stroke) at the outer samples
        (forces as applied over the following interval).
    """
    n = xs.shape[0]
    x = x0.copy()
    cs = np.zeros(_CSTATE_SIZE)
    F = np.zeros(4)
    z = np.zeros(4)
    work = np.zeros((5, x.size))
    cylinder_displacements(x, w[0], p, z)
    controller_reset(ctl, cs, x, w[0], p, z)
    for k in range(n):
        j = 2 * substeps * k
        cylinder_displacements(x, w[j], p, z)
        controller_step(ctl, cs, x, w[j], a_l[k], z, p, F)
        xs[k] = x
        Fs[k] = F
        zs[k] = z
        for i in range(substeps):
            jj = j + 2 * i
            rk4_frame_step(x, F, w[jj], w[jj + 1], w[jj + 2], p, h, work, x)


@dataclass(frozen=True)
class ClosedLoopRun:
    """A closed-loop simulation at the outer samples.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Time (s).
    x : ndarray, shape (N, 8)
        Plant state (:class:`activecab.mechanics.frame.State`).
    forces, strokes : ndarray, shape (N, 4)
        Cylinder forces (N) and displacements from mid-stroke (m).
    lower : ndarray, shape (N, 6)
        Lower-frame disturbance (:class:`activecab.mechanics.frame.Dist`).
    label : str
        Provenance: parameter set, excitation, model, controller.
    """

    t: np.ndarray
    x: np.ndarray
    forces: np.ndarray
    strokes: np.ndarray
    lower: np.ndarray
    label: str


def simulate(params: ParameterSet, motion: LowerFrameMotion, ctl: np.ndarray | None = None,
             substeps: int | None = None, x0=None) -> ClosedLoopRun:
    """Simulate the outer loops on the nonlinear 3-DOF model with ideal force actuators.

    ``motion`` must be sampled at h/2 with h = T_s / substeps (default: inferred from the
    motion's sample time). Starts at rest (level, mid-stroke) unless ``x0`` is given.

    Parameters
    ----------
    params : ParameterSet
    motion : LowerFrameMotion
        The lower frame's motion, sampled every h/2.
    ctl : ndarray, optional
        :func:`controller_array` (default: designed from ``params``, feedback
        linearisation on).
    substeps : int, optional
        RK4 steps per outer sample.
    x0 : array_like (8,), optional
        Initial state (:class:`activecab.mechanics.frame.State`).

    Returns
    -------
    ClosedLoopRun
    """
    ts = params.control.outer_ts
    motion = motion.whole()  # all of it (a source made in segments, too)
    ctl = controller_array(params) if ctl is None else ctl
    if substeps is None:
        substeps = int(round(ts / (2 * motion.dt)))
    h = ts / substeps
    if abs(motion.dt - h / 2) > 1e-9 * h:
        raise InputError("motion.dt", motion.dt, f"the plant half-step T_s / (2 substeps) "
                         f"= {h / 2:g} s")
    w = motion.disturbance()
    n = (w.shape[0] - 1) // (2 * substeps)
    a_l = motion.acceleration[::2 * substeps, 0][:n].copy()
    p = mechanics_array(params)
    x = np.zeros(State.SIZE) if x0 is None else np.asarray(x0, float).copy()
    xs, Fs, zs = np.zeros((n, State.SIZE)), np.zeros((n, 4)), np.zeros((n, 4))
    run_closed_loop(x, np.ascontiguousarray(w), a_l, p, ctl, substeps, h, xs, Fs, zs)
    t = motion.t[::2 * substeps][:n]
    fl = "on" if ctl[Ctl.FL] > 0.5 else "off"
    mode = "stroke feedback" if ctl[Ctl.MODE] < 0.5 else "angular-difference feedback"
    label = (f"params {params.name}; {motion.label}; nonlinear 3-DOF frame model, ideal "
             f"force actuators, RK4 h = {h:g} s; outer loops T_s = {ts:g} s, {mode}, "
             f"feedback linearisation {fl}")
    return ClosedLoopRun(t, xs, Fs, zs, w[::2 * substeps][:n], label)

