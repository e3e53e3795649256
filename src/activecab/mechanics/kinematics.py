"""Kinematics of the upper frame (thesis 3.4, eqs. 3.5-3.14).

Conventions (see :mod:`activecab.params.schema`): x backward, y right, z up; Euler angles
roll phi about x and pitch theta about y in the z-y-x order of vehicle dynamics (yaw is
suppressed by the rods, 3.1). A body point (x, y, 0) of the upper frame, rotated by the
relative angles (phi_d, theta_d) and lifted by the relative heave z_d, stands at the height

    z_i = z_d + y_i sin(phi_d) cos(theta_d) - x_i sin(theta_d)

above its mid-stroke position in the lower frame: this is the forward map from the pose to
the four cylinder displacements z_1..z_4 (thesis 3.4.2) used throughout, with the cylinders
taken perpendicular to the lower frame (3.1, assumption 2). Its inverse is
:func:`strokes_to_pose`; the thesis' eqs. 3.12-3.14 are its special case (see the notes
there). All functions are compiled with numba and run as plain Python under
``NUMBA_DISABLE_JIT=1``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "pose_to_strokes",
    "strokes_of",
    "stroke_rates",
    "stroke_rates_of",
    "pose_from_strokes",
    "strokes_to_pose",
    "rigid_body_residual",
    "euler_rates",
    "euler_rates_of",
    "euler_accelerations",
    "body_rates",
]


@njit(cache=True)
def pose_to_strokes(z_d, phi_d, theta_d, x, y, out):
    """Cylinder displacements from mid-stroke for a relative pose (inverse of 3.12-3.14).

    Parameters
    ----------
    z_d, phi_d, theta_d : float
        Relative heave (m), roll and pitch (rad) of the upper frame over the lower frame.
    x, y : ndarray, shape (4,)
        Body coordinates of the upper cylinder joints (m), cylinders 1-4.
    out : ndarray, shape (4,)
        Receives z_1..z_4 (m), positive when the cylinder is extended.
    """
    return strokes_of(z_d, math.sin(phi_d) * math.cos(theta_d), math.sin(theta_d), x, y, out)


@njit(cache=True)
def strokes_of(z_d, s_roll, s_pitch, x, y, out):
    """:func:`pose_to_strokes` from sin(phi_d) cos(theta_d) and sin(theta_d).

    The form a caller takes that has the angles' sines and cosines already (the plant's
    right-hand side computes them once per evaluation).

    Parameters
    ----------
    z_d : float
        Relative heave (m).
    s_roll, s_pitch : float
        sin(phi_d) cos(theta_d) and sin(theta_d).
    x, y : ndarray, shape (4,)
        Body coordinates of the upper cylinder joints (m).
    out : ndarray, shape (4,)
        Receives z_1..z_4 (m).
    """
    for i in range(4):
        out[i] = z_d + y[i] * s_roll - x[i] * s_pitch
    return out


@njit(cache=True)
def stroke_rates(phi_d, theta_d, z_d_dot, phi_d_dot, theta_d_dot, x, y, out):
    """Time derivative of :func:`pose_to_strokes` (m/s), written into ``out``.

    Parameters
    ----------
    phi_d, theta_d : float
        Relative roll and pitch (rad).
    z_d_dot, phi_d_dot, theta_d_dot : float
        Their rates and the relative heave rate (m/s, rad/s).
    x, y : ndarray, shape (4,)
        Body coordinates of the upper joints (m).
    out : ndarray, shape (4,)
        Receives the four extension rates.
    """
    return stroke_rates_of(math.cos(phi_d), math.sin(phi_d), math.cos(theta_d),
                           math.sin(theta_d), z_d_dot, phi_d_dot, theta_d_dot, x, y, out)


@njit(cache=True)
def stroke_rates_of(c_phi, s_phi, c_th, s_th, z_d_dot, phi_d_dot, theta_d_dot, x, y, out):
    """:func:`stroke_rates` from the cosines and sines of phi_d and theta_d.

    Parameters
    ----------
    c_phi, s_phi, c_th, s_th : float
        cos(phi_d), sin(phi_d), cos(theta_d), sin(theta_d).
    z_d_dot, phi_d_dot, theta_d_dot : float
        The relative heave rate (m/s) and the angles' rates (rad/s).
    x, y : ndarray, shape (4,)
        Body coordinates of the upper joints (m).
    out : ndarray, shape (4,)
        Receives the four extension rates.
    """
    roll_rate = c_phi * c_th * phi_d_dot - s_phi * s_th * theta_d_dot
    pitch_rate = c_th * theta_d_dot
    for i in range(4):
        out[i] = z_d_dot + y[i] * roll_rate - x[i] * pitch_rate
    return out


@njit(cache=True)
def pose_from_strokes(z, x, y):
    """Relative heave, roll and pitch from four cylinder displacements (3.12-3.14).

    The exact inverse of :func:`pose_to_strokes` for a rigid upper frame, using all four
    cylinders (a least-squares fit where 3.10-3.11 do not hold exactly):

    - theta_d = arcsin(((z1 + z2) - (z3 + z4)) / (2 l_length)), eq. 3.13 with the sign of
      3.18 (positive pitch lifts the front); the print has z3 - z1.
    - phi_d = arcsin(((z2 - z1) + (z4 - z3)) / (2 l_width cos theta_d)), eq. 3.12; the print
      omits the cos theta_d, exact only at zero pitch.
    - z_d = mean(z) - mean(y) sin(phi_d) cos(theta_d) + mean(x) sin(theta_d), eq. 3.14,
      which is the plain mean of the print only when the CG is central (l_w1 = l_w2,
      l_l1 = l_l2).

    Parameters
    ----------
    z : ndarray, shape (4,)
        Cylinder displacements from mid-stroke (m).
    x, y : ndarray, shape (4,)
        Body coordinates of the upper joints (m).

    Returns
    -------
    z_d, phi_d, theta_d : float
    """
    l_length = x[2] - x[0]
    l_width = y[1] - y[0]
    s_pitch = ((z[0] + z[1]) - (z[2] + z[3])) / (2.0 * l_length)
    theta_d = math.asin(min(max(s_pitch, -1.0), 1.0))
    s_roll = ((z[1] - z[0]) + (z[3] - z[2])) / (2.0 * l_width) / math.cos(theta_d)
    phi_d = math.asin(min(max(s_roll, -1.0), 1.0))
    z_d = (0.25 * (z[0] + z[1] + z[2] + z[3])
           - 0.25 * (y[0] + y[1] + y[2] + y[3]) * math.sin(phi_d) * math.cos(theta_d)
           + 0.25 * (x[0] + x[1] + x[2] + x[3]) * math.sin(theta_d))
    return z_d, phi_d, theta_d


def strokes_to_pose(z, x, y):
    """:func:`pose_from_strokes` for one set (4,) or many (N, 4) of displacements.

    Parameters
    ----------
    z : array_like, shape (4,) or (N, 4)
        Cylinder displacements from mid-stroke (m).
    x, y : ndarray, shape (4,)
        Body coordinates of the upper joints (m).

    Returns
    -------
    z_d, phi_d, theta_d : float or ndarray
    """
    z = np.asarray(z, dtype=float)
    x, y = np.asarray(x, float), np.asarray(y, float)
    if z.ndim == 1:
        return pose_from_strokes(z, x, y)
    out = np.array([pose_from_strokes(np.ascontiguousarray(row), x, y) for row in z])
    return out[:, 0], out[:, 1], out[:, 2]


def rigid_body_residual(z):
    """Residuals of the rigid-body conditions 3.10 and 3.11 (m).

    Returns ``(z1 - z2) - (z3 - z4)`` and ``(z1 - z3) - (z2 - z4)``; both vanish for any
    displacements a rigid upper frame can take.

    Parameters
    ----------
    z : array_like, shape (4,) or (N, 4)
        Cylinder displacements (m).
    """
    z = np.asarray(z, dtype=float)
    return ((z[..., 0] - z[..., 1]) - (z[..., 2] - z[..., 3]),
            (z[..., 0] - z[..., 2]) - (z[..., 1] - z[..., 3]))


@njit(cache=True)
def euler_rates(phi, theta, v_bz, r, p):
    """Earth-frame rates from body-frame velocities, eq. 3.9.

    Parameters
    ----------
    phi, theta : float
        Roll and pitch of the upper frame (rad).
    v_bz : float
        Heave velocity along body z (m/s).
    r, p : float
        Roll and pitch rates about the body axes (rad/s); the thesis names the roll rate r
        and the pitch rate p. Yaw rate is zero.

    Returns
    -------
    z_e_dot, phi_dot, theta_dot : float
    """
    return euler_rates_of(math.cos(phi), math.sin(phi), math.cos(theta), math.tan(theta),
                          v_bz, r, p)


@njit(cache=True)
def euler_rates_of(c_phi, s_phi, c_th, t_th, v_bz, r, p):
    """:func:`euler_rates` from cos(phi), sin(phi), cos(theta) and tan(theta).

    Parameters
    ----------
    c_phi, s_phi, c_th, t_th : float
        cos(phi), sin(phi), cos(theta), tan(theta) of the upper frame.
    v_bz : float
        Heave velocity along body z (m/s).
    r, p : float
        Body roll and pitch rates (rad/s).

    Returns
    -------
    z_e_dot, phi_dot, theta_dot : float
    """
    z_dot = c_phi * c_th * v_bz
    phi_dot = r + s_phi * t_th * p
    theta_dot = c_phi * p
    return z_dot, phi_dot, theta_dot


@njit(cache=True)
def body_rates(phi, theta, phi_dot, theta_dot):
    """Body roll and pitch rates (r, p) from Euler angle rates: the inverse of eq. 3.9.

    Parameters
    ----------
    phi, theta : float
        Roll and pitch (rad).
    phi_dot, theta_dot : float
        Their time derivatives (rad/s).
    """
    p = theta_dot / math.cos(phi)
    r = phi_dot - math.sin(phi) * math.tan(theta) * p
    return r, p


def euler_accelerations(phi, theta, v_bz, r, p, v_dot, r_dot, p_dot):
    """Second time derivatives of (z_e, phi, theta): the time derivative of eq. 3.9.

    Parameters
    ----------
    phi, theta : array_like
        Roll and pitch (rad).
    v_bz, r, p : array_like
        Body heave velocity (m/s) and body roll and pitch rates (rad/s).
    v_dot, r_dot, p_dot : array_like
        Their time derivatives.

    Returns
    -------
    z_e_ddot, phi_ddot, theta_ddot : ndarray
    """
    phi, theta = np.asarray(phi, float), np.asarray(theta, float)
    c_phi, s_phi = np.cos(phi), np.sin(phi)
    c_th, t_th = np.cos(theta), np.tan(theta)
    phi_dot = r + s_phi * t_th * p
    theta_dot = c_phi * p
    z_dd = v_dot * c_phi * c_th - v_bz * (s_phi * c_th * phi_dot + c_phi * np.sin(theta)
                                          * theta_dot)
    phi_dd = r_dot + p_dot * s_phi * t_th + p * (c_phi * t_th * phi_dot
                                                 + s_phi / c_th**2 * theta_dot)
    theta_dd = p_dot * c_phi - p * s_phi * phi_dot
    return z_dd, phi_dd, theta_dd
