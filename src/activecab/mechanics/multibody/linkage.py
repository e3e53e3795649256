"""Geometry of the linkage and its exact kinematics (thesis 1.4.1, 3.1, eqs. 3.1-3.4).

The upper frame is held by three rods with a bushing at each end (two lateral rods, one
longitudinal rod) and carried by four cylinders with spherical ends. Each rod keeps the
distance between its two bushings, so the rods fix the three motions the 3-DOF model
neglects (longitudinal x, lateral y, yaw psi) as functions of the three it keeps (heave
z_d, roll phi_d, pitch theta_d). This module gives

- :func:`linkage_geometry`: the joint and bushing positions from the parameter set;
- :func:`solve_pose`: the exact x, y, yaw for a relative heave, roll and pitch (a 3x3
  nonlinear solve of the rod-length conditions, independent of MuJoCo, used to check the
  multibody model and to quantify what 3.1's approximations neglect);
- :func:`cylinder_inclinations`: each cylinder's angle to the lower frame's normal;
- :func:`bushing_rates`: the per-bushing conical stiffness and damping that reproduce the
  thesis' lumped k_roll, k_pitch, d_roll, d_pitch (eqs. 3.20-3.28) on this linkage.

Frames: the lower frame's reference point coincides with O (the upper frame's CG in the
joint plane) at mid-stroke; x backward, y right, z up; the relative rotation is
R = Rz(psi) Ry(theta_d) Rx(phi_d) (z-y-x Euler angles, as :mod:`activecab.mechanics.kinematics`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import fsolve

from activecab.errors import InputError
from activecab.params.schema import ParameterSet

__all__ = [
    "ROD_NAMES",
    "Linkage",
    "linkage_geometry",
    "rotation_zyx",
    "euler_zyx",
    "solve_pose",
    "cylinder_inclinations",
    "conical_axes",
    "BushingRates",
    "bushing_rates",
]

ROD_NAMES = ("lateral_front", "lateral_rear", "longitudinal")


@dataclass(frozen=True)
class Linkage:
    """Joint and bushing positions at mid-stroke (m), lower frame at rest.

    Attributes
    ----------
    upper_joints : ndarray, shape (4, 3)
        Cylinder joints on the upper frame, in its body frame (cylinders 1-4).
    lower_joints : ndarray, shape (4, 3)
        Cylinder joints on the lower frame, in its body frame: ``cylinder_length`` below the
        upper joints, so the cylinders stand perpendicular at mid-stroke (3.1, item 2).
    rod_upper, rod_lower : ndarray, shape (3, 3)
        Each rod's bushing on the upper frame (upper body frame) and on the lower frame
        (lower body frame), rods in the order of :data:`ROD_NAMES`.
    rod_length : ndarray, shape (3,)
    cylinder_length : float
        Joint-to-joint length of a cylinder at mid-stroke (m).
    """

    upper_joints: np.ndarray
    lower_joints: np.ndarray
    rod_upper: np.ndarray
    rod_lower: np.ndarray
    rod_length: np.ndarray
    cylinder_length: float

    @property
    def rod_direction(self) -> np.ndarray:
        """Unit vectors from each rod's lower bushing to its upper bushing at mid-stroke."""
        v = self.rod_upper - self.rod_lower
        return v / np.linalg.norm(v, axis=1)[:, None]


def linkage_geometry(params: ParameterSet) -> Linkage:
    """The linkage of the parameter set's :class:`~activecab.params.schema.Geometry`."""
    g = params.geometry
    x, y = g.joints()
    upper = np.column_stack([x, y, np.zeros(4)])
    lower = upper - np.array([0.0, 0.0, g.cylinder_length])
    rod_upper = np.array([[g.lateral_rod_x_front, g.lateral_rod_y_upper, g.rod_z],
                          [g.lateral_rod_x_rear, g.lateral_rod_y_upper, g.rod_z],
                          [g.long_rod_x_upper, g.long_rod_y, g.rod_z]])
    lengths = np.array([g.short_rod_length, g.short_rod_length, g.long_rod_length])
    rod_lower = rod_upper + np.array([[0.0, lengths[0], 0.0], [0.0, lengths[1], 0.0],
                                      [lengths[2], 0.0, 0.0]])
    if abs(g.lateral_rod_x_rear - g.lateral_rod_x_front) < 1e-3:
        raise InputError("geometry.lateral_rod_x_rear", g.lateral_rod_x_rear,
                         "must differ from geometry.lateral_rod_x_front by > 1 mm: two "
                         "lateral rods at one x cannot hold the yaw")
    return Linkage(upper, lower, rod_upper, rod_lower, lengths, g.cylinder_length)


def rotation_zyx(phi: float, theta: float, psi: float = 0.0) -> np.ndarray:
    """R = Rz(psi) Ry(theta) Rx(phi).

    Parameters
    ----------
    phi, theta, psi : float
        z-y-x Euler angles (rad): roll about x, pitch about y, yaw about z (default 0).

    Returns
    -------
    ndarray, shape (3, 3)
        Maps body-frame vectors to the reference frame.
    """
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    rx = np.array([[1, 0, 0], [0, cf, -sf], [0, sf, cf]])
    ry = np.array([[ct, 0, st], [0, 1, 0], [-st, 0, ct]])
    rz = np.array([[cp, -sp, 0], [sp, cp, 0], [0, 0, 1]])
    return rz @ ry @ rx


def euler_zyx(R: np.ndarray) -> tuple[float, float, float]:
    """(phi, theta, psi) of a rotation matrix R = Rz(psi) Ry(theta) Rx(phi)."""
    theta = -math.asin(max(-1.0, min(1.0, R[2, 0])))
    phi = math.atan2(R[2, 1], R[2, 2])
    psi = math.atan2(R[1, 0], R[0, 0])
    return phi, theta, psi


def _rod_residual(u, link: Linkage, z_d, phi_d, theta_d):
    x, y, psi = u
    R = rotation_zyx(phi_d, theta_d, psi)
    ends = link.rod_upper @ R.T + np.array([x, y, z_d])
    return np.linalg.norm(ends - link.rod_lower, axis=1) - link.rod_length


def solve_pose(link: Linkage, z_d: float, phi_d: float, theta_d: float
               ) -> tuple[float, float, float]:
    """The longitudinal x, lateral y (m) and yaw psi (rad) the rods impose on a pose.

    Solves |R(phi_d, theta_d, psi) u_j + (x, y, z_d) - l_j| = rod length_j for the three
    rods j, from the mid-stroke guess (0, 0, 0), where u_j and l_j are the rod's upper
    and lower bushings. x, y are the displacement of O relative to the lower frame.

    Parameters
    ----------
    link : Linkage
        From :func:`linkage_geometry`.
    z_d : float
        Relative heave of O over its mid-stroke position (m).
    phi_d, theta_d : float
        Relative roll and pitch of the upper frame (rad).

    Raises
    ------
    InputError
        When the rods cannot reach the pose (residual above 1e-10 m).
    """
    sol, info, ier, msg = fsolve(_rod_residual, np.zeros(3), args=(link, z_d, phi_d,
                                 theta_d), xtol=1e-12, full_output=True)
    if np.abs(_rod_residual(sol, link, z_d, phi_d, theta_d)).max() > 1e-10:
        raise InputError("pose", (z_d, phi_d, theta_d), f"the rods cannot reach it ({msg})")
    return float(sol[0]), float(sol[1]), float(sol[2])


def cylinder_inclinations(link: Linkage, z_d: float, phi_d: float, theta_d: float,
                          x: float = 0.0, y: float = 0.0, psi: float = 0.0) -> np.ndarray:
    """Angle (rad) of each cylinder's joint-to-joint line to the lower frame's normal.

    Returns shape (4, 3): the total angle, and its components in the lower frame's y-z
    plane ("roll" of the cylinder, 3.3) and x-z plane ("pitch", 3.4).

    Parameters
    ----------
    link : Linkage
        From :func:`linkage_geometry`.
    z_d : float
        Relative heave of O over its mid-stroke position (m).
    phi_d, theta_d : float
        Relative roll and pitch of the upper frame (rad).
    x, y : float
        Longitudinal and lateral displacement of O relative to the lower frame (m);
        default 0, usually those :func:`solve_pose` gives for the pose.
    psi : float
        Relative yaw (rad); default 0.
    """
    R = rotation_zyx(phi_d, theta_d, psi)
    top = link.upper_joints @ R.T + np.array([x, y, z_d])
    v = top - link.lower_joints
    total = np.arctan2(np.hypot(v[:, 0], v[:, 1]), v[:, 2])
    return np.column_stack([total, np.arctan2(v[:, 1], v[:, 2]),
                            np.arctan2(v[:, 0], v[:, 2])])


def _skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def conical_axes(e: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit axes perpendicular to the rod direction ``e`` (the conical bushing axes)."""
    ref = np.array([0.0, 0.0, 1.0]) if abs(e[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    a1 = np.cross(ref, e)
    a1 /= np.linalg.norm(a1)
    return a1, np.cross(e, a1)


def _bushing_jacobians(link: Linkage) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per rod, the 2x3 maps from (z_d, phi_d, theta_d) to the conical rotations of its
    lower and upper bushings, to first order about mid-stroke.

    A small twist (dp, dw) of the upper frame moves a rod's upper bushing by
    dp + dw x u_j; the rods' length conditions e_j . (dp + dw x u_j) = 0 fix dp_x, dp_y,
    dw_z. The rod (no spin) turns by e_j x du_j / l_j; its lower bushing turns by that,
    its upper one by dw minus that; the conical part is the projection on the two axes
    perpendicular to e_j (torsion slips and is free, 3.6).
    """
    e = link.rod_direction
    rows = np.array([np.concatenate([e[j], -e[j] @ _skew(link.rod_upper[j])])
                     for j in range(3)])           # e.(dp + dw x u) = e.dp - e.(u x dw)
    given, unknown = [2, 3, 4], [0, 1, 5]
    T = np.zeros((6, 3))
    T[given, :] = np.eye(3)
    T[unknown, :] = -np.linalg.solve(rows[:, unknown], rows[:, given])
    out = []
    for j in range(3):
        du = T[:3] - _skew(link.rod_upper[j]) @ T[3:]     # dp + dw x u = dp - u x dw
        w_rod = _skew(e[j]) @ du / link.rod_length[j]
        a1, a2 = conical_axes(e[j])
        P = np.vstack([a1, a2])
        out.append((P @ w_rod, P @ (T[3:] - w_rod)))
    return out


@dataclass(frozen=True)
class BushingRates:
    """Conical stiffness (N m/rad) and damping (N m s/rad) of each bushing axis.

    ``lateral`` applies to both conical axes of the four lateral-rod bushings,
    ``longitudinal`` to those of the two longitudinal-rod bushings. ``stiffness`` and
    ``damping`` are the resulting lumped 3x3 matrices on (z_d, phi_d, theta_d) at
    mid-stroke (N/m, N, N m/rad mixed as their rows and columns).
    """

    k_lateral: float
    k_longitudinal: float
    d_lateral: float
    d_longitudinal: float
    stiffness: np.ndarray
    damping: np.ndarray


def bushing_rates(params: ParameterSet, link: Linkage | None = None) -> BushingRates:
    """Per-bushing rates that give the lumped roll and pitch rates of eqs. 3.25-3.28.

    The thesis lumps the six bushings into k_1 = K_conical / 2 and k_2 = K_conical about
    roll and pitch (3.25-3.26) without saying how they combine; here the conical rates of
    the lateral-rod and longitudinal-rod bushings are the two unknowns of the 2x2 linear
    system K_phi_phi = k_roll, K_theta_theta = k_pitch, K the linearised bushing
    stiffness of :func:`_bushing_jacobians`; the same for damping. The heave rate and the
    coupling terms of K are what the 3-DOF model neglects (3.10.3 blames "the torsion of
    rubber bushing caused by heave movement" for the heave error at 0.5 Hz).
    """
    link = link or linkage_geometry(params)
    jac = _bushing_jacobians(link)
    unit = [sum(lo.T @ lo + up.T @ up for lo, up in jac[:2]),
            jac[2][0].T @ jac[2][0] + jac[2][1].T @ jac[2][1]]
    A = np.array([[unit[0][1, 1], unit[1][1, 1]], [unit[0][2, 2], unit[1][2, 2]]])
    b = params.bushings
    try:
        k = np.linalg.solve(A, [b.k_roll, b.k_pitch])
        d = np.linalg.solve(A, [b.d_roll, b.d_pitch])
    except np.linalg.LinAlgError:
        raise InputError("geometry (rods)", None, "the rod layout must let the bushings "
                         "resist both roll and pitch") from None
    if (k < 0).any() or (d < 0).any():
        raise InputError("bushings.k_roll / k_pitch", (b.k_roll, b.k_pitch),
                         "this rod layout cannot reproduce them with non-negative "
                         f"bushing rates (would need {k[0]:.4g}, {k[1]:.4g} N m/rad)")
    return BushingRates(float(k[0]), float(k[1]), float(d[0]), float(d[1]),
                        k[0] * unit[0] + k[1] * unit[1], d[0] * unit[0] + d[1] * unit[1])
