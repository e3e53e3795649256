"""The nonlinear three-degree-of-freedom model of the upper frame (thesis 3.5-3.9).

States (eq. 3.15, :class:`State`): the earth-frame heave z_e of O and the body heave
velocity v_bz, roll phi and body roll rate r, pitch theta and body pitch rate p of the upper
frame, and the angle differences phi_d = phi - phi_l, theta_d = theta - theta_l to the lower
frame. The thesis lists the body heave z_b as the first state; we integrate the first row of
3.9 (z_e' = v_bz cos(phi) cos(theta)) instead so that the heave is a position the strokes
can be computed from; the two agree at rest and to first order.

The lower frame's motion is the disturbance (3.7, :class:`Dist`): its heave, roll and pitch
in the earth frame and their rates, and (beyond the thesis, issue 17) its longitudinal and
lateral acceleration a_x, a_y at the mount, which the rods impose on O.

Equations of motion about O (3.16-3.17), with the CG of the cabin h_cab above O:

    m v_bz'       = sum(F_i) c - m g cos(phi) cos(theta) + m_cab h_cab (r^2 + p^2)
    M [r', p']^T  = [sum(y_i F_i) c + T_phi + (g m_cab h_cab cos(theta) + coeff_rod) sin(phi)
                     - m_cab h_cab v_bz r,
                     -sum(x_i F_i) c + T_theta + (g m_cab h_cab + coeff_rod) sin(theta)
                     - m_cab h_cab v_bz p]^T
    z_e', phi', theta' from eq. 3.9;  phi_d' = phi' - phi_l',  theta_d' = theta' - theta_l'

with c = cos(phi_d) cos(theta_d), the cylinders pushing along the lower frame's normal
(3.18), the bushing torques (3.20-3.23, in their conservative form below)

    T_phi   = -d_1 (r - r_l) - k_1 phi_d
    T_theta = -d_2 (p - p_l) - k_1 phi_d sin(phi) tan(theta) - k_2 theta_d cos(phi),

gravity (3.19), the centrifugal force (3.32) and the inclination torques (3.33-3.36). M is
the 2x2 inertia about O. Notes on the print:

- 3.18's heave row lacks the factor c its torque rows carry; a force along the lower
  frame's normal has the body-z component F c, so the plant applies it to all three rows.
  (The allocation of chapter 4 keeps the row of ones of 4.3: it allocates axial forces.)
- 3.35 writes m g h_cab sin(phi); about O the tipping torque is m_cab g h_cab sin(phi)
  cos(theta): the frame's own CG lies in the joint plane, so only the cabin's mass tips,
  and gravity's body-y component carries the cos(theta).
- 3.36 has a stray factor c on T_theta_rod.
- Beyond the print: the moments about O carry the transport term -m_cab h_cab v_bz (r, p)
  (m c x a_O with a_O = v_bz' e_z + omega x v_bz e_z). It is the counterpart of the
  centrifugal force 3.32 (same order); without it the model would create energy.
- 3.20-3.21 apply the bushings' elastic torques -k_1 phi_d, -k_2 theta_d about the body
  axes, on the body rates r, p, while the deflections of 3.22-3.23 are differences of Euler
  angles, which integrate the Euler rates of 3.9 (phi' = r + sin(phi) tan(theta) p,
  theta' = cos(phi) p). The torques' power -k_1 phi_d r - k_2 theta_d p is then not the
  potential's rate of change, V = (k_1 phi_d^2 + k_2 theta_d^2) / 2: the model exchanged
  energy with nothing (3e-5 of it, at 0.1 rad of roll and pitch). The potential's
  generalised forces Q = -dV/d(phi, theta) act on the Euler angles; on the body rates they
  are the torques E^T Q, with E = [[1, sin(phi) tan(theta)], [0, cos(phi)]] the map of 3.9
  from (r, p) to (phi', theta') (:func:`bushing_torques`): the same to first order, and
  conservative. The dampers keep 3.20-3.21's body rates (they only dissipate).

The base's horizontal acceleration (beyond the thesis, whose measured drive had none). The
rods hold O on the lower frame in x and y (3.1), so O shares its horizontal acceleration
a_h = (a_x, a_y, 0) (earth frame); in the frame translating with O every mass element
feels the inertial field -a_h beside gravity's (0, 0, -g). Its potential is that of the
cabin's CG, h_cab along the body's z axis R e_z = (s_th c_phi, -s_phi, c_th c_phi)
(R = R_y(theta) R_x(phi), yaw held by the rods):

    V_h = m_cab h_cab (a_x s_th c_phi - a_y s_phi)

(the frame's own CG lies in the joint plane; O moves only vertically, z_e' of 3.9, so the
field does no work on the heave: no heave force). Its generalised forces Q = -dV_h/d(phi,
theta) act on the body rates through 3.9's phi' = r + s_phi t_th p, theta' = c_phi p
(power Q . (phi', theta') = M . (r, p)), as gravity's do (3.33-3.34 follow from m_cab g
h_cab c_th c_phi the same way):

    roll moment    M_phi   = m_cab h_cab (a_x s_th s_phi + a_y c_phi)
    pitch moment   M_theta = M_phi s_phi t_th - m_cab h_cab a_x c_th c_phi^2

At rest, m_cab h_cab a_y and -m_cab h_cab a_x: a lateral acceleration to the right
(a_y > 0) rolls the cab to the left (phi > 0 lifts the right side), a longitudinal one
backward (a_x > 0, x points backward) pitches it forward. (The moment h_cab e_z x (-m_cab
R^T a_h) of the d'Alembert force at the CG has the same roll moment and differs in pitch
at second order in the angles, by the body's yaw rate that 3.9 leaves out; that form would
create energy.) The rods carry the horizontal force m a_h, and, in the joint plane, no
moment about O.

Every function here is a numba kernel over flat arrays (:mod:`activecab.params.flat`).
"""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np
from numba import njit

from activecab.numerics.rk4 import rk4_combine, rk4_point
from activecab.mechanics.kinematics import (body_rates, euler_rates_of, stroke_rates_of,
                                            strokes_of)
from activecab.params.flat import Mech
from activecab.params.schema import ParameterSet

__all__ = [
    "State",
    "rk4_frame_step",
    "Dist",
    "frame_derivatives",
    "frame_derivatives_of",
    "frame_trig",
    "frame_rhs",
    "bushing_torques",
    "generalized_forces",
    "input_matrix",
    "cylinder_displacements",
    "cylinder_displacements_of",
    "cylinder_velocities",
    "cylinder_velocities_of",
    "static_forces",
    "mechanical_energy",
]


class State(IntEnum):
    """Indices of the state vector of eq. 3.15."""

    Z_E = 0
    V_BZ = 1
    PHI = 2
    R = 3
    THETA = 4
    P = 5
    PHI_D = 6
    THETA_D = 7
    SIZE = 8


class Dist(IntEnum):
    """Indices of the lower-frame disturbance vector (earth frame): heave, roll and pitch
    with their rates (position, rate pairs), then the horizontal accelerations."""

    Z_L = 0
    Z_L_DOT = 1
    PHI_L = 2
    PHI_L_DOT = 3
    THETA_L = 4
    THETA_L_DOT = 5
    A_X = 6           # longitudinal acceleration of the mount (m/s^2, x backward)
    A_Y = 7           # lateral acceleration of the mount (m/s^2, y right)
    SIZE = 8


@njit(cache=True)
def generalized_forces(F, phi_d, theta_d, p):
    """Body-frame heave force and roll and pitch torques of the four cylinders (eq. 3.18).

    Parameters
    ----------
    F : ndarray, shape (4,)
        Cylinder forces (N), positive pushing the frames apart.
    phi_d, theta_d : float
        Angle differences between the frames (rad).
    p : ndarray
        Mechanical parameters (:func:`activecab.params.flat.mechanics_array`).

    Returns
    -------
    F_z, tau_phi, tau_theta : float
    """
    return _forces_of(F, math.cos(phi_d) * math.cos(theta_d), p)


@njit(cache=True)
def _forces_of(F, c, p):
    """:func:`generalized_forces` with c = cos(phi_d) cos(theta_d) given."""
    fz = 0.0
    t_phi = 0.0
    t_theta = 0.0
    for i in range(4):
        fz += F[i]
        t_phi += p[Mech.Y1 + i] * F[i]
        t_theta -= p[Mech.X1 + i] * F[i]
    return fz * c, t_phi * c, t_theta * c


def input_matrix(params: ParameterSet, phi_d: float = 0.0, theta_d: float = 0.0,
                 project_heave: bool = False) -> np.ndarray:
    """The 3x4 matrix from cylinder forces to [U_z, U_phi, U_theta] (eqs. 3.18, 4.3).

    Parameters
    ----------
    params : ParameterSet
    phi_d, theta_d : float
        Angle differences between the frames (rad).
    project_heave : bool
        ``False`` (the thesis' A_eq of 4.3): the heave row is all ones. ``True``: it carries
        the same factor cos(phi_d) cos(theta_d) as the torque rows, as the plant applies it.
    """
    x, y = params.geometry.joints()
    c = math.cos(phi_d) * math.cos(theta_d)
    return np.vstack([np.full(4, c if project_heave else 1.0), y * c, -x * c])


@njit(cache=True)
def frame_trig(x):
    """The cosines, sines and tangent of a state's angles, each computed once.

    Parameters
    ----------
    x : ndarray, shape (8,) or longer
        State (:class:`State`).

    Returns
    -------
    tuple of float
        cos(phi), sin(phi), cos(theta), sin(theta), tan(theta) of the upper frame and
        cos(phi_d), sin(phi_d), cos(theta_d), sin(theta_d) of the angle differences: what
        :func:`frame_derivatives_of`, :func:`cylinder_displacements_of` and
        :func:`cylinder_velocities_of` take (one plant evaluation computes them once, not
        25 times over its functions).
    """
    phi, theta = x[State.PHI], x[State.THETA]
    phi_d, theta_d = x[State.PHI_D], x[State.THETA_D]
    return (math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta), math.tan(theta),
            math.cos(phi_d), math.sin(phi_d), math.cos(theta_d), math.sin(theta_d))


@njit(cache=True)
def frame_derivatives(x, F, w, p, dx):
    """Right-hand side of the nonlinear 3-DOF model, written into ``dx``.

    :func:`frame_derivatives_of` with the angles' functions of :func:`frame_trig`.

    Parameters
    ----------
    x : ndarray, shape (8,) or longer
        State (:class:`State`) in its first eight entries (the integrated plant passes its
        whole state, the chamber pressures after the frame's).
    F : ndarray, shape (4,)
        Cylinder forces (N).
    w : ndarray, shape (8,)
        Lower-frame disturbance (:class:`Dist`).
    p : ndarray
        Mechanical parameters (:class:`activecab.params.flat.Mech`).
    dx : ndarray, shape (8,) or longer
        Receives the time derivative of the state in its first eight entries.
    """
    return frame_derivatives_of(x, F, w, p, dx, frame_trig(x))


@njit(cache=True, inline="always")
def bushing_torques(r_d, p_d, phi_d, theta_d, s_phi, c_phi, t_th, p):
    """The bushings' torques about the upper frame's body x and y axes (eqs. 3.20-3.23).

    The dampers act on the body rates' differences as 3.20-3.21 print them; the springs'
    potential V = (k_1 phi_d^2 + k_2 theta_d^2) / 2 of the Euler-angle differences 3.22-3.23
    gives the generalised forces Q = -(k_1 phi_d, k_2 theta_d) on (phi, theta), and they act
    on the body rates as E^T Q, E the map (r, p) -> (phi', theta') of eq. 3.9:

        T_phi   = -d_1 r_d - k_1 phi_d
        T_theta = -d_2 p_d - k_1 phi_d sin(phi) tan(theta) - k_2 theta_d cos(phi)

    so that T . (r, p) = Q . (phi', theta'): with the lower frame at rest the springs' work
    is -dV exactly and the model conserves kinetic plus bushing energy
    (:func:`mechanical_energy`). To first order this is 3.20-3.21.

    Parameters
    ----------
    r_d, p_d : float
        Body roll and pitch rates of the upper frame less the lower frame's (rad/s).
    phi_d, theta_d : float
        Roll and pitch of the upper frame less the lower frame's (rad).
    s_phi, c_phi, t_th : float
        sin(phi), cos(phi), tan(theta) of the upper frame.
    p : ndarray
        Mechanical parameters (:class:`activecab.params.flat.Mech`).

    Returns
    -------
    T_phi, T_theta : float
        N m.
    """
    q_phi = -p[Mech.K_ROLL] * phi_d
    q_theta = -p[Mech.K_PITCH] * theta_d
    t_phi = -p[Mech.D_ROLL] * r_d + q_phi
    t_theta = -p[Mech.D_PITCH] * p_d + s_phi * t_th * q_phi + c_phi * q_theta
    return t_phi, t_theta


@njit(cache=True)
def frame_derivatives_of(x, F, w, p, dx, trig):
    """Right-hand side of the nonlinear 3-DOF model, written into ``dx``.

    Parameters
    ----------
    x : ndarray, shape (8,) or longer
        State (:class:`State`) in its first eight entries (the integrated plant passes its
        whole state, the chamber pressures after the frame's).
    F : ndarray, shape (4,)
        Cylinder forces (N).
    w : ndarray, shape (8,)
        Lower-frame disturbance (:class:`Dist`).
    p : ndarray
        Mechanical parameters (:class:`activecab.params.flat.Mech`).
    dx : ndarray, shape (8,) or longer
        Receives the time derivative of the state in its first eight entries.
    trig : tuple of float
        :func:`frame_trig` of ``x``.
    """
    c_phi, s_phi, c_th, s_th, t_th, c_phd, _, c_thd, _ = trig
    r = x[State.R]
    q = x[State.P]
    phi_d = x[State.PHI_D]
    theta_d = x[State.THETA_D]

    fz, u_phi, u_theta = _forces_of(F, c_phd * c_thd, p)                  # 3.18
    r_l, p_l = body_rates(w[Dist.PHI_L], w[Dist.THETA_L], w[Dist.PHI_L_DOT],
                          w[Dist.THETA_L_DOT])
    t_phi, t_theta = bushing_torques(r - r_l, q - p_l, phi_d, theta_d, s_phi, c_phi, t_th,
                                     p)                                     # 3.20-3.23

    m = p[Mech.MASS]
    g = p[Mech.G]
    s = p[Mech.STATIC_MOMENT]
    gravity_z = -m * g * c_phi * c_th                                       # 3.19
    centrifugal = s * (r * r + q * q)                                       # 3.32
    tip_phi = (g * s * c_th + p[Mech.COEFF_ROD]) * s_phi                    # 3.33, 3.35
    tip_theta = (g * s + p[Mech.COEFF_ROD]) * s_th                          # 3.34, 3.36

    a_x, a_y = w[Dist.A_X], w[Dist.A_Y]           # the rods' horizontal acceleration of O
    base_phi = s * (a_x * s_th * s_phi + a_y * c_phi)
    base_theta = base_phi * s_phi * t_th - s * a_x * c_th * c_phi * c_phi

    v = x[State.V_BZ]
    m_phi = u_phi + t_phi + tip_phi + base_phi - s * v * r   # transport moment of 3.32's pair
    m_theta = u_theta + t_theta + tip_theta + base_theta - s * v * q
    ixx = p[Mech.I_XX]
    ixy = p[Mech.I_XY]
    iyy = p[Mech.I_YY]
    det = ixx * iyy - ixy * ixy

    z_dot, phi_dot, theta_dot = euler_rates_of(c_phi, s_phi, c_th, t_th, v, r, q)  # 3.9
    dx[State.Z_E] = z_dot
    dx[State.V_BZ] = (fz + gravity_z + centrifugal) / m
    dx[State.PHI] = phi_dot
    dx[State.R] = (iyy * m_phi - ixy * m_theta) / det
    dx[State.THETA] = theta_dot
    dx[State.P] = (ixx * m_theta - ixy * m_phi) / det
    dx[State.PHI_D] = phi_dot - w[Dist.PHI_L_DOT]
    dx[State.THETA_D] = theta_dot - w[Dist.THETA_L_DOT]
    return dx


def frame_rhs(x, F, w, p) -> np.ndarray:
    """Allocating convenience form of :func:`frame_derivatives`.

    Parameters
    ----------
    x, F, w, p : array_like
        State, cylinder forces, disturbance and mechanical parameters, as for
        :func:`frame_derivatives`.

    Returns
    -------
    ndarray, shape (8,)
        The time derivative of the state.
    """
    w = np.asarray(w, float)
    if w.shape != (Dist.SIZE,):  # the compiled kernel does not check its bounds
        raise ValueError(f"disturbance of shape {w.shape}, not ({Dist.SIZE},) (Dist)")
    dx = np.empty(State.SIZE)
    return frame_derivatives(np.asarray(x, float), np.asarray(F, float), w, p, dx)


@njit(cache=True)
def cylinder_displacements(x, w, p, out):
    """Cylinder displacements z_1..z_4 from mid-stroke (m) for a state and disturbance.

    Parameters
    ----------
    x, w, p : ndarray
        State, lower-frame disturbance and mechanical parameters (see
        :func:`frame_derivatives`).
    out : ndarray, shape (4,)
        Receives the displacements.
    """
    return cylinder_displacements_of(x, w, p, out, frame_trig(x))


@njit(cache=True)
def cylinder_displacements_of(x, w, p, out, trig):
    """:func:`cylinder_displacements` with the angles' functions given (eqs. 3.12-3.14).

    Parameters
    ----------
    x, w, p : ndarray
        State, lower-frame disturbance and mechanical parameters.
    out : ndarray, shape (4,)
        Receives the displacements.
    trig : tuple of float
        :func:`frame_trig` of ``x``.
    """
    return strokes_of(x[State.Z_E] - w[Dist.Z_L], trig[6] * trig[7], trig[8],
                      p[Mech.X1:Mech.X1 + 4], p[Mech.Y1:Mech.Y1 + 4], out)


@njit(cache=True)
def cylinder_velocities(x, w, p, out):
    """Cylinder extension rates (m/s): the time derivative of the displacements.

    Parameters
    ----------
    x, w, p : ndarray
        State, lower-frame disturbance and mechanical parameters (see
        :func:`frame_derivatives`).
    out : ndarray, shape (4,)
        Receives the rates.
    """
    return cylinder_velocities_of(x, w, p, out, frame_trig(x))


@njit(cache=True)
def cylinder_velocities_of(x, w, p, out, trig):
    """:func:`cylinder_velocities` with the angles' functions given.

    Parameters
    ----------
    x, w, p : ndarray
        State, lower-frame disturbance and mechanical parameters.
    out : ndarray, shape (4,)
        Receives the rates.
    trig : tuple of float
        :func:`frame_trig` of ``x``.
    """
    c_phi, s_phi, c_th, _, t_th, c_phd, s_phd, c_thd, s_thd = trig
    z_dot, phi_dot, theta_dot = euler_rates_of(c_phi, s_phi, c_th, t_th, x[State.V_BZ],
                                               x[State.R], x[State.P])
    return stroke_rates_of(c_phd, s_phd, c_thd, s_thd, z_dot - w[Dist.Z_L_DOT],
                           phi_dot - w[Dist.PHI_L_DOT], theta_dot - w[Dist.THETA_L_DOT],
                           p[Mech.X1:Mech.X1 + 4], p[Mech.Y1:Mech.Y1 + 4], out)


def static_forces(params: ParameterSet) -> np.ndarray:
    """The least-norm cylinder forces that hold the suspended body level at rest (N).

    Solves A_eq F = [m g, 0, 0] (eq. 4.3 at zero angles) in the least-squares sense of 4.2.
    """
    a_eq = input_matrix(params)
    target = np.array([params.mass * params.environment.g, 0.0, 0.0])
    return np.linalg.pinv(a_eq) @ target


def mechanical_energy(x, params: ParameterSet) -> np.ndarray:
    """Kinetic plus bushing energy (J) of states ``x`` (..., 8), with gravity excluded.

    Used to check passivity: with gravity and cylinder forces absent, the bushings can only
    dissipate, and without their dampers the model conserves it (the springs' torques are
    the generalised forces of this potential, :func:`bushing_torques`). The gravity
    potential is left out on purpose: callers set g = 0.

    Parameters
    ----------
    x : array_like, shape (..., 8)
        States.
    params : ParameterSet
    """
    x = np.asarray(x, float)
    m = params.mass
    inertia = params.inertia
    omega = x[..., [State.R, State.P]]
    kinetic = 0.5 * m * x[..., State.V_BZ] ** 2 + 0.5 * np.einsum(
        "...i,ij,...j->...", omega, inertia, omega)
    b = params.bushings
    elastic = 0.5 * (b.k_roll * x[..., State.PHI_D] ** 2 + b.k_pitch * x[..., State.THETA_D] ** 2)
    return kinetic + elastic



@njit(cache=True)
def rk4_frame_step(x, F, w0, wm, w1, p, h, work, out):
    """One RK4 step (:mod:`activecab.numerics.rk4`) of :func:`frame_derivatives`.

    The cylinder forces are held over the step (zero-order hold of a controller) and the
    lower-frame disturbance is given at the start, middle and end of the step. Nothing is
    allocated: the caller passes a (5, 8) scratch array.

    Parameters
    ----------
    x : ndarray, shape (8,)
        State at t (:class:`State`).
    F : ndarray, shape (4,)
        Cylinder forces (N), held over the step.
    w0, wm, w1 : ndarray, shape (8,)
        Lower-frame disturbance at t, t + h/2 and t + h.
    p : ndarray
        Mechanical parameters (:func:`activecab.params.flat.mechanics_array`).
    h : float
        Step (s).
    work : ndarray, shape (5, 8)
        Scratch space.
    out : ndarray, shape (8,)
        Receives the state at t + h (may be ``x`` itself).
    """
    k1, k2, k3, k4, tmp = work[0], work[1], work[2], work[3], work[4]
    frame_derivatives(x, F, w0, p, k1)
    rk4_point(x, k1, 0.5, h, tmp)
    frame_derivatives(tmp, F, wm, p, k2)
    rk4_point(x, k2, 0.5, h, tmp)
    frame_derivatives(tmp, F, wm, p, k3)
    rk4_point(x, k3, 1.0, h, tmp)
    frame_derivatives(tmp, F, w1, p, k4)
    rk4_combine(x, k1, k2, k3, k4, h, out)
    return out
