"""What an accelerometer and a gyroscope fixed to the cabin at the operator's seat measure.

Input: the upper frame's heave z (m, earth frame, of O), roll phi and pitch theta (rad)
with their first and second time derivatives, the columns of the (N, 3) arrays the
simulation keeps (as :class:`~activecab.excitation.motion.LowerFrameMotion` does for the
lower frame). The attitude is R = R_y(theta) R_x(phi) (z-y-x Euler angles, yaw held at
zero by the rods: thesis 3.1, :mod:`activecab.mechanics.kinematics`), body axes x
backward, y right, z up. A body point r = (seat_x, seat_y, seat_z) (schema
``Cabin.seat_x/seat_y/seat_z``, from O) is then at p = z e_z + R r.

Body angular velocity and acceleration (from R' = R [omega]x):

    omega = (phi',  theta' cos(phi),  -theta' sin(phi))
    alpha = (phi'', theta'' cos(phi) - theta' phi' sin(phi),
             -theta'' sin(phi) - theta' phi' cos(phi))

An accelerometer measures the specific force, the acceleration minus gravity
(g_vec = -g e_z), along its own axes:

    f = R^T (p'' + g e_z) = (z'' + g) u + alpha x r + omega x (omega x r),
    u = R^T e_z = (-sin(theta), sin(phi) cos(theta), cos(phi) cos(theta))

the heave's acceleration and gravity along the tilted axes, the tangential term alpha x r
and the centripetal term omega x (omega x r). Where the lower frame also moves
horizontally (issue 17: the forwarder's sway and surge at the mount), the rods carry O
with it, p'' gains its acceleration a_h = (a_x, a_y, 0) (earth frame), and f gains

    R^T a_h = a_x (cos(theta), sin(theta) sin(phi), sin(theta) cos(phi))
              + a_y (0, cos(phi), -sin(phi)). The reported translational accelerations
are f - g e_z: the static 1 g on the z axis is removed, so a level cabin at rest reads
zero; the **gravity component of the tilt stays in**, g sin(phi) cos(theta) on y and
-g sin(theta) on x (and g (cos phi cos theta - 1) on z), as a real accelerometer on a
tilting cabin sees it: the operator feels it as lateral and fore-aft acceleration at the
frequencies of roll and pitch. The rotations are the body angular accelerations alpha.

Seat axes (ISO 2631-1 Figure 1, seated: x back-to-chest = forward, y right-to-left =
left, z up) from the body axes (x backward, y right, z up), a half-turn about z:

    x_iso = -f_x,  y_iso = -f_y,  z_iso = f_z;  rx = -alpha_x,  ry = -alpha_y,  rz = alpha_z

so positive rx (ISO roll about the forward axis) is our negative roll, positive ry our
negative pitch. Signs do not change any r.m.s. or dose value, only time series.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from activecab.errors import InputError
from activecab.params.schema import Environment

__all__ = ["SeatMotion", "seat_point", "seat_motion", "seat_accelerations", "SEAT_AXES"]

SEAT_AXES = ("x", "y", "z", "rx", "ry", "rz")
"""The columns of :func:`seat_accelerations`: ISO translations (m/s^2), rotations (rad/s^2)."""


@dataclass(frozen=True)
class SeatMotion:
    """Accelerations at the seat point, in the seat's ISO axes.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Time (s), uniformly sampled.
    x, y, z : ndarray, shape (N,)
        Translational accelerations (m/s^2) along ISO x (forward), y (left), z (up),
        static 1 g removed, tilt gravity included.
    rx, ry, rz : ndarray, shape (N,)
        Angular accelerations (rad/s^2) about the ISO axes.
    point : tuple of float
        The seat point (m) in the body axes of the upper frame (x backward, y right, z up).
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    rx: np.ndarray
    ry: np.ndarray
    rz: np.ndarray
    point: tuple[float, float, float]

    @property
    def fs(self) -> float:
        """Sample rate (Hz)."""
        return 1.0 / float(self.t[1] - self.t[0])

    @property
    def duration(self) -> float:
        """Record length N / fs (s)."""
        return self.t.size / self.fs


def seat_point(params) -> np.ndarray:
    """The seat reference point (m, body axes) of a parameter set with a cabin."""
    if params.cabin is None:
        raise InputError("params.cabin", None, "a configuration with a cabin (the seat "
                         "point is Cabin.seat_x/seat_y/seat_z), e.g. 'cabin'")
    c = params.cabin
    return np.array([c.seat_x, c.seat_y, c.seat_z])


def _uniform_time(t: np.ndarray) -> None:
    if t.ndim != 1 or t.size < 2:
        raise InputError("t", t.shape, "a 1-D time vector with at least two samples")
    dt = np.diff(t)
    if not np.all(dt > 0) or np.max(np.abs(dt - dt.mean())) > 1e-6 * dt.mean():
        raise InputError("t", None, "uniformly sampled, increasing time (s)")


def seat_motion(t, position, velocity, acceleration, point, g: float = Environment().g,
                base=None) -> SeatMotion:
    """Seat accelerations from the upper frame's heave, roll and pitch (see module doc).

    Parameters
    ----------
    t : array_like, shape (N,)
        Time (s), uniformly sampled.
    position, velocity, acceleration : array_like, shape (N, 3)
        Heave (m) of O in the earth frame, roll and pitch (rad), and their first and second
        time derivatives (columns heave, roll, pitch).
    point : array_like, shape (3,)
        Seat point from O in body axes (m): :func:`seat_point` of a parameter set.
    g : float
        Gravity (m/s^2), ``params.environment.g``.
    base : array_like, shape (N, 2), optional
        The lower frame's horizontal acceleration at the mount, (a_x, a_y) in the earth
        frame (m/s^2, x backward, y right), which the rods impose on O; none by default.

    Returns
    -------
    SeatMotion
    """
    t = np.asarray(t, dtype=float)
    _uniform_time(t)
    q, qd, qdd = (np.asarray(a, dtype=float) for a in (position, velocity, acceleration))
    for name, a in (("position", q), ("velocity", qd), ("acceleration", qdd)):
        if a.shape != (t.size, 3):
            raise InputError(name, a.shape, f"shape ({t.size}, 3): heave, roll, pitch")
        if not np.all(np.isfinite(a)):
            raise InputError(name, None, "finite values")
    if base is not None:
        base = np.asarray(base, dtype=float)
        if base.shape != (t.size, 2) or not np.all(np.isfinite(base)):
            raise InputError("base", base.shape, f"finite values of shape ({t.size}, 2): "
                             "a_x, a_y")
    acc = seat_accelerations(q, qd, qdd, point, g, base)
    r = np.asarray(point, dtype=float).reshape(3)
    x, y, z, rx, ry, rz = (np.ascontiguousarray(acc[:, j]) for j in range(6))
    return SeatMotion(t=t, x=x, y=y, z=z, rx=rx, ry=ry, rz=rz,
                      point=(float(r[0]), float(r[1]), float(r[2])))


def seat_accelerations(position, velocity, acceleration, point,
                       g: float = Environment().g, base=None) -> np.ndarray:
    """The seat's six accelerations, columns :data:`SEAT_AXES`, pointwise (no checks).

    The arithmetic of :func:`seat_motion` without its checks of the time vector, for a
    record that arrives in chunks of any length.

    Parameters
    ----------
    position, velocity, acceleration : ndarray, shape (N, 3)
        Heave, roll, pitch of the upper frame and their derivatives (see
        :func:`seat_motion`).
    point : array_like, shape (3,)
        Seat point from O in body axes (m).
    g : float
        Gravity (m/s^2).
    base : ndarray, shape (N, 2), optional
        The mount's horizontal acceleration (a_x, a_y), earth frame (see
        :func:`seat_motion`).

    Returns
    -------
    ndarray, shape (N, 6)
        ISO x, y, z (m/s^2) and rx, ry, rz (rad/s^2).
    """
    q, qd, qdd = (np.asarray(a, dtype=float) for a in (position, velocity, acceleration))
    r = np.asarray(point, dtype=float).reshape(3)
    phi, th = q[:, 1], q[:, 2]
    dphi, dth = qd[:, 1], qd[:, 2]
    zdd, ddphi, ddth = qdd[:, 0], qdd[:, 1], qdd[:, 2]
    sp, cp, st, ct = np.sin(phi), np.cos(phi), np.sin(th), np.cos(th)
    omega = np.stack([dphi, dth * cp, -dth * sp], axis=1)
    alpha = np.stack([ddphi, ddth * cp - dth * dphi * sp, -ddth * sp - dth * dphi * cp],
                     axis=1)
    u = np.stack([-st, sp * ct, cp * ct], axis=1)
    rr = np.broadcast_to(r, omega.shape)
    f = ((zdd + g)[:, None] * u + np.cross(alpha, rr)
         + np.cross(omega, np.cross(omega, rr)))
    f[:, 2] -= g
    if base is not None:
        a_x, a_y = base[:, 0], base[:, 1]
        f[:, 0] += a_x * ct
        f[:, 1] += a_x * st * sp + a_y * cp
        f[:, 2] += a_x * st * cp - a_y * sp
    return np.column_stack([-f[:, 0], -f[:, 1], f[:, 2], -alpha[:, 0], -alpha[:, 1],
                            alpha[:, 2]])
