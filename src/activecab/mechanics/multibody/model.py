"""The detailed multibody model of the suspension on MuJoCo (thesis 3.10.2).

The thesis checks its 3-DOF model against a SimMechanics model generated from the CAD file;
this is its counterpart, generated from the parameter set (:func:`mjcf`):

- **lower frame**: a body on six driven joints, all six axes of
  :data:`~activecab.excitation.motion.SIX_AXES`: three slides along the world x, y, z
  (longitudinal, lateral, heave of its reference point, which coincides with O at
  mid-stroke), then hinges about z, y, x (yaw, pitch, roll), so its rotation is
  Rz(psi_l) Ry(theta_l) Rx(phi_l), the z-y-x Euler angles of
  :mod:`activecab.mechanics.kinematics` (MuJoCo composes a body's joints in order, each
  hinge's axis turned by those before it). Its motion is prescribed with the right
  acceleration inside every step by the large-mass method: the body has a huge isotropic
  mass and inertia (:attr:`Numerics.lower_mass`, centre of mass at its joint origin,
  gravity compensated); at each step its qpos and qvel are set to the prescribed values
  and the generalized force of the prescribed acceleration is applied
  (:func:`lower_feedforward`: m a on the slides and I J^T omega' on the hinges, exact for
  an isotropic body, whose joint-space inertia I J^T J is diagonal only without yaw), so
  its acceleration is the prescribed one to a relative error of (suspension reaction) / m.
  Overwriting qpos/qvel alone (``drive="overwrite"``) leaves a zero acceleration inside
  the step: with the cylinders locked the upper frame still follows (the stiff locks
  absorb the velocity jumps), but everything hanging on the lower frame (the rods) feels
  no inertial drive, and the bushing-transmitted roll at 2 Hz comes out 3.3 % low at any
  step (:func:`~activecab.mechanics.multibody.compare.drive_check` measures both).
  A mocap body welded to the lower frame would be another soft constraint in the loop.
- **upper frame** (+ cabin, CG h_cab above O): a free body with the parameter set's mass
  and inertia.
- **rods**: two lateral rods and one longitudinal rod (steel tubes, mass and inertia from
  the tube), each on a gimbal of three hinges (torsion, two conical) at each end: the
  rubber bushings, as the thesis' gimbal blocks. The conical hinges carry the stiffness
  and damping of :func:`~activecab.mechanics.multibody.linkage.bushing_rates` (lumped to
  the thesis' k_roll, k_pitch, d_roll, d_pitch); torsion is free (the shaft slips, 3.6).
  Each rod ends in a small body welded to the upper frame: the loop closure, with a stiff
  solref/solimp (:class:`Numerics`). All rod hinges carry armature, without which the
  free spin of a rod about its axis is unstable.
- **cylinders**: four spatial tendons from the lower to the upper joint (spherical ends:
  line-force elements along the actual, inclined joint-to-joint line), each driven by a
  motor actuator of gear +1: a positive force pushes the frames apart, as the cylinder
  force of eq. 3.18 (MuJoCo applies J^T F with J the gradient of the tendon length, so a
  positive actuator force on a tendon extends it). Their length and rate are the stroke
  sensors. A tendon equality per cylinder, off by default, locks it at its current
  length (valve closed, 3.10.1); its polycoef[0] is an offset from the length at qpos0.

:class:`DetailedModel` is the step-wise face an outer simulation loop drives:
``set_lower_frame`` (six axes, or the three of the 3-DOF model), ``set_cylinder_forces``,
``step``, ``read`` (the state in the 3-DOF model's terms,
:class:`~activecab.mechanics.frame.State`), ``strokes``, ``lower_frame`` (its six-axis
pose and rates now), ``lock_forces`` (what locked cylinders carry).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from xml.sax.saxutils import quoteattr

import mujoco
import numpy as np

from activecab.errors import InputError
from activecab.mechanics.frame import Dist, State
from activecab.mechanics.multibody.linkage import (ROD_NAMES, Linkage, bushing_rates,
                                                   conical_axes, euler_zyx,
                                                   linkage_geometry)
from activecab.params.schema import ParameterSet

__all__ = ["Numerics", "mjcf", "DetailedModel", "DRIVES", "LOWER_AXES", "lower_feedforward"]

DRIVES = ("feedforward", "overwrite")
LOWER_AXES: tuple[str, ...] = ("longitudinal", "lateral", "heave", "roll", "pitch", "yaw")
"""Columns of the lower frame's six-axis pose :meth:`DetailedModel.set_lower_frame` takes:
x, y, z (m), roll, pitch, yaw (rad), the order of
:data:`~activecab.excitation.motion.SIX_AXES` (a layer above; a test checks they agree)."""
_JOINTS = ("lower_x", "lower_y", "lower_z", "lower_yaw", "lower_pitch", "lower_roll")
_JOINT_AXIS = np.array([0, 1, 2, 5, 4, 3])  # column of LOWER_AXES each joint takes
_THREE = np.array([2, 3, 4])  # (heave, roll, pitch) of the three-axis form in LOWER_AXES


@dataclass(frozen=True)
class Numerics:
    """Numerical settings of the MuJoCo model (not physical parameters).

    Attributes
    ----------
    timestep : float
        MuJoCo time step (s).
    integrator : str
        ``"implicitfast"`` treats the bushing damping implicitly.
    closure_timeconst : float
        solref time constant of the loop closures and cylinder locks, in time steps
        (MuJoCo needs >= 2 for stability); damping ratio 1.
    solimp : tuple
        solimp of the loop closures and locks: impedance 0.9999 (MuJoCo's maximum) at
        any violation, nearly hard. With the 1 ms time constant the closures give by
        ~1 um under the 3.10.3 inputs and ~12 um under the static bushing torques of an
        8 deg roll plus the rods' weight; only a smaller time step tightens them.
    rod_armature : float
        Armature (kg m^2) on every rod hinge. Measured on the drive check (lower frame
        rolling 5 deg at 2 Hz): with 0 the answer depends on the step (0.0171 rad at
        0.5 ms, 0.0183 rad at 0.25 ms; 0.0252 rad with the overwrite drive); with 1e-3
        it converges but the closures twist by 1.3 mrad; with 1e-2 it converges and they
        hold to 0.25 mrad, at the cost of ~1 % more response through the rods.
    end_mass : float
        Mass (kg) of the small body at each rod's upper end that is welded to the frame.
    lower_mass : float
        Mass (kg) and isotropic inertia (kg m^2) of the driven lower frame.
    """

    timestep: float = 5e-4
    integrator: str = "implicitfast"
    closure_timeconst: float = 2.0
    solimp: tuple = (0.9999, 0.9999, 0.001, 0.5, 2.0)
    rod_armature: float = 0.01
    end_mass: float = 0.05
    lower_mass: float = 1.0e9

    def solref(self) -> str:
        return f"{self.closure_timeconst * self.timestep:.9g} 1"

    def solimp_str(self) -> str:
        return " ".join(f"{v:.9g}" for v in self.solimp)


def _v(a) -> str:
    return " ".join(f"{float(x):.9g}" for x in np.ravel(a))


def _tube_inertia(m: float, r_o: float, r_i: float, length: float, e: np.ndarray):
    """Full inertia (xx yy zz xy xz yz) about the centre of a tube along unit ``e``."""
    i_ax = 0.5 * m * (r_o**2 + r_i**2)
    i_tr = m * (3.0 * (r_o**2 + r_i**2) + length**2) / 12.0
    inertia = i_tr * np.eye(3) + (i_ax - i_tr) * np.outer(e, e)
    return inertia[[0, 1, 2, 0, 0, 1], [0, 1, 2, 1, 2, 2]]


def mjcf(params: ParameterSet, numerics: Numerics = Numerics(),
         gravity_compensated: bool = False) -> str:
    """The MJCF text of the suspension for a parameter set.

    Parameters
    ----------
    params : ParameterSet
        Geometry, masses and inertias, bushings, gravity.
    numerics : Numerics
    gravity_compensated : bool
        Compensate gravity on every suspended body (``gravcomp``), as the thesis does for
        the model comparison of 3.10.3.
    """
    g = params.geometry
    link = linkage_geometry(params)
    rates = bushing_rates(params, link)
    gc = ' gravcomp="1"' if gravity_compensated else ""
    solref, solimp = numerics.solref(), numerics.solimp_str()
    L = g.cylinder_length
    f = params.frame
    half_w = 0.5 * (g.l_w1 + g.l_w2)
    half_l = 0.5 * (g.l_l1 + g.l_l2)
    cx = 0.5 * (g.l_l2 - g.l_l1)
    cy = 0.5 * (g.l_w2 - g.l_w1)
    beam = 0.04
    floor_z = -L - 0.35

    out = []
    w = out.append
    w(f'<mujoco model={quoteattr("activecab suspension: " + params.name)}>')
    w('  <compiler angle="radian" autolimits="true"/>')
    w(f'  <option timestep="{numerics.timestep:.9g}" integrator="{numerics.integrator}" '
      f'gravity="0 0 {-params.environment.g:.9g}"/>')
    w('  <visual><global offwidth="1280" offheight="960"/>'
      '<quality shadowsize="4096"/><headlight ambient="0.35 0.35 0.35"/></visual>')
    w('  <default><geom contype="0" conaffinity="0"/><site size="0.015" rgba="1 1 1 1"/>'
      '</default>')
    w('  <asset>')
    w('    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.86" '
      'rgb2="0.72 0.74 0.77" width="512" height="512"/>')
    w('    <material name="floor" texture="grid" texrepeat="6 6"/>')
    w('    <material name="lower" rgba="0.25 0.28 0.32 1"/>')
    w('    <material name="upper" rgba="0.95 0.55 0.10 1"/>')
    w('    <material name="rod" rgba="0.55 0.6 0.65 1"/>')
    w('    <material name="bushing" rgba="0.08 0.08 0.08 1"/>')
    w('    <material name="cabin" rgba="0.2 0.45 0.25 0.25"/>')
    w('  </asset>')
    w('  <worldbody>')
    w('    <light pos="1.5 -2 4" dir="-0.3 0.5 -1" diffuse="0.8 0.8 0.8" castshadow="true"/>')
    w(f'    <geom name="floor" type="plane" pos="0 0 {floor_z:.6g}" size="4 4 0.1" '
      'material="floor"/>')
    w('    <camera name="iso" pos="1.9 -2.1 1.0" xyaxes="0.75 0.66 0 -0.3 0.34 0.89"/>')
    w('    <camera name="wide" pos="3.6 -4.0 2.6" xyaxes="0.75 0.66 0 -0.3 0.34 0.89"/>')
    # ---- lower frame: driven, large-mass --------------------------------------------
    M = numerics.lower_mass
    w('    <body name="lower" pos="0 0 0" gravcomp="1">')
    w(f'      <inertial pos="0 0 0" mass="{M:.9g}" diaginertia="{M:.9g} {M:.9g} {M:.9g}"/>')
    w('      <joint name="lower_x" type="slide" axis="1 0 0"/>')
    w('      <joint name="lower_y" type="slide" axis="0 1 0"/>')
    w('      <joint name="lower_z" type="slide" axis="0 0 1"/>')
    w('      <joint name="lower_yaw" type="hinge" axis="0 0 1"/>')
    w('      <joint name="lower_pitch" type="hinge" axis="0 1 0"/>')
    w('      <joint name="lower_roll" type="hinge" axis="1 0 0"/>')
    zl = -L - beam
    for side in (-g.l_w1, g.l_w2):
        w(f'      <geom type="box" pos="{cx:.6g} {side:.6g} {zl:.6g}" '
          f'size="{half_l + 0.1:.6g} {beam:.6g} {beam:.6g}" material="lower"/>')
    for end in (-g.l_l1, g.l_l2):
        w(f'      <geom type="box" pos="{end:.6g} {cy:.6g} {zl:.6g}" '
          f'size="{beam:.6g} {half_w:.6g} {beam:.6g}" material="lower"/>')
    for i, p in enumerate(link.lower_joints):
        w(f'      <site name="cyl{i + 1}_lo" pos="{_v(p)}"/>')
    for j, name in enumerate(ROD_NAMES):
        lo = link.rod_lower[j]
        # bracket from the lower frame up to the rod's lower bushing
        h = lo[2] - zl
        if h > 0.01:
            w(f'      <geom type="box" pos="{lo[0]:.6g} {lo[1]:.6g} {zl + h / 2:.6g}" '
              f'size="{beam / 2:.6g} {beam / 2:.6g} {h / 2:.6g}" material="lower"/>')
    # rods as children of the lower frame (their dynamics couple to the driven body only
    # through its huge inertia)
    r_o, r_i = g.rod_outer_radius, g.rod_outer_radius - g.rod_wall
    e_all = link.rod_direction
    arm = numerics.rod_armature
    for j, name in enumerate(ROD_NAMES):
        lo, up, e, length = link.rod_lower[j], link.rod_upper[j], e_all[j], link.rod_length[j]
        k, d = ((rates.k_lateral, rates.d_lateral) if j < 2
                else (rates.k_longitudinal, rates.d_longitudinal))
        a1, a2 = conical_axes(e)
        mass = g.steel_density * math.pi * (r_o**2 - r_i**2) * length
        w(f'      <body name="rod_{name}" pos="{_v(lo)}"{gc}>')
        w(f'        <inertial pos="{_v(0.5 * (up - lo))}" mass="{mass:.9g}" '
          f'fullinertia="{_v(_tube_inertia(mass, r_o, r_i, length, e))}"/>')
        w(f'        <joint name="{name}_lo_twist" type="hinge" axis="{_v(e)}" '
          f'armature="{arm:.6g}"/>')
        for c, a in (("c1", a1), ("c2", a2)):
            w(f'        <joint name="{name}_lo_{c}" type="hinge" axis="{_v(a)}" '
              f'stiffness="{k:.9g}" damping="{d:.9g}" armature="{arm:.6g}"/>')
        w(f'        <geom type="capsule" fromto="0 0 0 {_v(up - lo)}" size="{r_o:.6g}" '
          'material="rod"/>')
        w(f'        <geom type="cylinder" fromto="{_v(-0.03 * e)} {_v(0.03 * e)}" '
          f'size="{1.6 * r_o:.6g}" material="bushing"/>')
        me = numerics.end_mass
        ie = me * r_o**2
        w(f'        <body name="rod_{name}_end" pos="{_v(up - lo)}"{gc}>')
        w(f'          <inertial pos="0 0 0" mass="{me:.9g}" diaginertia="{ie:.9g} {ie:.9g} '
          f'{ie:.9g}"/>')
        for c, a in (("c1", a1), ("c2", a2)):
            w(f'          <joint name="{name}_up_{c}" type="hinge" axis="{_v(a)}" '
              f'stiffness="{k:.9g}" damping="{d:.9g}" armature="{arm:.6g}"/>')
        w(f'          <joint name="{name}_up_twist" type="hinge" axis="{_v(e)}" '
          f'armature="{arm:.6g}"/>')
        w(f'          <geom type="cylinder" fromto="{_v(-0.03 * e)} {_v(0.03 * e)}" '
          f'size="{1.6 * r_o:.6g}" material="bushing"/>')
        w('        </body>')
        w('      </body>')
    w('    </body>')
    # ---- upper frame and cabin --------------------------------------------------------
    w(f'    <body name="upper" pos="0 0 0"{gc}>')
    w('      <freejoint name="upper"/>')
    w(f'      <inertial pos="0 0 0" mass="{f.mass:.9g}" fullinertia="{f.I_xx:.9g} '
      f'{f.I_yy:.9g} {f.I_zz:.9g} {f.I_xy:.9g} 0 0"/>')
    for side in (-g.l_w1, g.l_w2):
        w(f'      <geom type="box" pos="{cx:.6g} {side:.6g} {beam:.6g}" '
          f'size="{half_l + 0.1:.6g} {beam:.6g} {beam:.6g}" material="upper"/>')
    for end in (-g.l_l1, g.l_l2):
        w(f'      <geom type="box" pos="{end:.6g} {cy:.6g} {beam:.6g}" '
          f'size="{beam:.6g} {half_w:.6g} {beam:.6g}" material="upper"/>')
    for i, p in enumerate(link.upper_joints):
        w(f'      <site name="cyl{i + 1}_up" pos="{_v(p)}"/>')
    for j, name in enumerate(ROD_NAMES):
        a = link.rod_upper[j]
        w(f'      <site name="anchor_{name}" pos="{_v(a)}"/>')
        # a cross member of the upper frame carrying the rod's bushing, and its stub
        w(f'      <geom type="box" pos="{a[0]:.6g} {cy:.6g} {beam:.6g}" '
          f'size="{beam / 2:.6g} {half_w:.6g} {beam / 2:.6g}" material="upper"/>')
        if abs(a[2] - beam) > 0.01:
            w(f'      <geom type="capsule" fromto="{_v(a)} {a[0]:.6g} {a[1]:.6g} {beam:.6g}" '
              f'size="{beam / 2:.6g}" material="upper"/>')
    if params.cabin is not None:
        c = params.cabin
        w(f'      <body name="cabin" pos="0 0 {c.h_cab:.9g}"{gc}>')
        w(f'        <inertial pos="0 0 0" mass="{c.mass:.9g}" diaginertia="{c.I_xx:.9g} '
          f'{c.I_yy:.9g} {c.I_zz:.9g}"/>')
        w(f'        <geom type="box" pos="0 0 {0.9 - c.h_cab:.6g}" size="0.8 0.7 0.9" '
          'material="cabin"/>')
        w(f'        <site name="seat" pos="{c.seat_x:.6g} {c.seat_y:.6g} '
          f'{c.seat_z - c.h_cab:.6g}" size="0.04" rgba="0.9 0.1 0.1 1"/>')
        w('      </body>')
    w('    </body>')
    w('  </worldbody>')
    w('  <tendon>')
    for i in range(4):
        w(f'    <spatial name="cyl{i + 1}" width="0.035" rgba="0.15 0.35 0.8 1">'
          f'<site site="cyl{i + 1}_lo"/><site site="cyl{i + 1}_up"/></spatial>')
    w('  </tendon>')
    w('  <equality>')
    for name in ROD_NAMES:
        w(f'    <weld name="close_{name}" body1="rod_{name}_end" body2="upper" '
          f'solref="{solref}" solimp="{solimp}"/>')
    for i in range(4):
        w(f'    <tendon name="lock{i + 1}" tendon1="cyl{i + 1}" polycoef="0 0 0 0 0" '
          f'active="false" solref="{solref}" solimp="{solimp}"/>')
    w('  </equality>')
    w('  <actuator>')
    for i in range(4):
        w(f'    <motor name="F{i + 1}" tendon="cyl{i + 1}" gear="1"/>')
    w('  </actuator>')
    w('  <sensor>')
    for i in range(4):
        w(f'    <tendonpos name="length{i + 1}" tendon="cyl{i + 1}"/>')
    for i in range(4):
        w(f'    <tendonvel name="rate{i + 1}" tendon="cyl{i + 1}"/>')
    w('  </sensor>')
    w('</mujoco>')
    return "\n".join(out) + "\n"


def lower_feedforward(pos, vel, acc, mass: float, inertia: float) -> np.ndarray:
    """Generalized forces that give the driven lower frame a prescribed acceleration.

    The lower frame is a rigid body of mass m and isotropic inertia I about its centre of
    mass, at the joints' origin, on the joints of :func:`mjcf` (slides x, y, z, then
    hinges about z, y, x). Its angular velocity is omega = psi' a_psi + theta' a_theta +
    phi' a_phi with the hinge axes a_psi = e_z, a_theta = Rz(psi) e_y and a_phi =
    Rz(psi) Ry(theta) e_x, so

        omega' = psi'' a_psi + theta'' a_theta + phi'' a_phi + theta' psi' (a_psi x a_theta)
                 + phi' (psi' a_psi + theta' a_theta) x a_phi,

    and, as I omega is the whole angular momentum of an isotropic body (no gyroscopic
    term), the generalized forces are m a on the slides and I a_j . omega' on hinge j
    (virtual work of the torque I omega'). Without yaw this is I (theta'', phi''), the
    feedforward of the three-joint model.

    Parameters
    ----------
    pos, vel, acc : array_like, shape (6,)
        Pose, rates and accelerations in the order of :data:`LOWER_AXES`.
    mass, inertia : float
        m (kg) and I (kg m^2) of the lower frame.

    Returns
    -------
    ndarray, shape (6,)
        The forces (N) and torques (N m) on the joints in the order of :func:`mjcf`
        (x, y, z, yaw, pitch, roll).
    """
    psi, theta = pos[5], pos[4]
    d_phi, d_theta, d_psi = vel[3], vel[4], vel[5]
    cp, sp, ct, st = math.cos(psi), math.sin(psi), math.cos(theta), math.sin(theta)
    a_psi = np.array([0.0, 0.0, 1.0])
    a_theta = np.array([-sp, cp, 0.0])
    a_phi = np.array([cp * ct, sp * ct, -st])
    wdot = (acc[5] * a_psi + acc[4] * a_theta + acc[3] * a_phi
            + d_theta * d_psi * np.cross(a_psi, a_theta)
            + d_phi * np.cross(d_psi * a_psi + d_theta * a_theta, a_phi))
    return np.array([mass * acc[0], mass * acc[1], mass * acc[2], inertia * (a_psi @ wdot),
                     inertia * (a_theta @ wdot), inertia * (a_phi @ wdot)])


def _six(a, name: str) -> np.ndarray:
    """A six-axis vector (:data:`LOWER_AXES`) of a three- or six-axis one."""
    a = np.asarray(a, float)
    if a.shape == (3,):  # (heave, roll, pitch) of LowerFrameMotion.position
        out = np.zeros(6)
        out[_THREE] = a
        return out
    if a.shape != (6,) or not np.isfinite(a).all():
        raise InputError(f"lower frame {name}", np.asarray(a).tolist(), "three (heave, "
                         "roll, pitch) or six (x, y, z, roll, pitch, yaw) finite numbers")
    return a.copy()


@dataclass
class _Drive:
    pos: np.ndarray = field(default_factory=lambda: np.zeros(6))
    vel: np.ndarray = field(default_factory=lambda: np.zeros(6))
    acc: np.ndarray = field(default_factory=lambda: np.zeros(6))


class DetailedModel:
    """The multibody suspension, stepped by an outer loop.

    Parameters
    ----------
    params : ParameterSet
    numerics : Numerics, optional
    gravity_compensated : bool
        See :func:`mjcf`.
    drive : {"feedforward", "overwrite"}
        How the lower frame's prescribed motion enters each step: ``"feedforward"`` (set
        qpos, qvel and apply the force giving the prescribed acceleration) or
        ``"overwrite"`` (set qpos, qvel only; kept to measure its error).

    Examples
    --------
    >>> from activecab.params import default
    >>> m = DetailedModel(default("frame"), gravity_compensated=True)
    >>> m.set_cylinder_forces([100.0, 100.0, 100.0, 100.0])
    >>> m.step(0.01)
    >>> bool(m.read()[State.V_BZ] > 0)       # pushing apart lifts the frame
    True
    """

    def __init__(self, params: ParameterSet, numerics: Numerics = Numerics(),
                 gravity_compensated: bool = False, drive: str = "feedforward"):
        if drive not in DRIVES:
            raise InputError("drive", drive, f"one of {DRIVES}")
        self.params = params
        self.numerics = numerics
        self.drive = drive
        self.linkage: Linkage = linkage_geometry(params)
        self.xml = mjcf(params, numerics, gravity_compensated)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        m = self.model
        jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in _JOINTS]
        self._lq = np.array([m.jnt_qposadr[j] for j in jid])
        self._lv = np.array([m.jnt_dofadr[j] for j in jid])
        up = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "upper")
        self._uq, self._uv = m.jnt_qposadr[up], m.jnt_dofadr[up]
        self._upper = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "upper")
        self._lower = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "lower")
        self._ends = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"rod_{n}_end")
                      for n in ROD_NAMES]
        self._locks = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_EQUALITY,
                                                  f"lock{i + 1}") for i in range(4)])
        self._sens_len = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, "length1")
        self._sens_rate = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, "rate1")
        self._rv = np.zeros(3)
        self.reset()

    # ---- set-up ----------------------------------------------------------------------
    def reset(self) -> None:
        """Back to mid-stroke, everything at rest, forces zero, cylinders unlocked."""
        mujoco.mj_resetData(self.model, self.data)
        self._drive = _Drive()
        self._F = np.zeros(4)
        mujoco.mj_forward(self.model, self.data)

    @property
    def time(self) -> float:
        return float(self.data.time)

    def set_lower_frame(self, position, velocity, acceleration=None) -> None:
        """Prescribe the lower frame's pose, rates and accelerations.

        Six axes in the order of :data:`LOWER_AXES` (x, y, z of its reference point in m,
        roll, pitch, yaw in rad: :meth:`~activecab.excitation.motion.LowerFrameMotion.six_axis`),
        or three, (heave, roll, pitch) as
        :attr:`~activecab.excitation.motion.LowerFrameMotion.position`, the others then
        zero. Values hold at the current time; within :meth:`step` they are extrapolated
        with constant acceleration (default zero).

        Raises
        ------
        InputError
            If an argument is not three or six finite numbers, or their lengths differ.
        """
        pos, vel = _six(position, "position"), _six(velocity, "velocity")
        acc = (np.zeros(6) if acceleration is None
               else _six(acceleration, "acceleration"))
        if len({np.size(a) for a in (position, velocity, acceleration)
                if a is not None}) > 1:
            raise InputError("lower frame", (np.size(position), np.size(velocity),
                                             np.size(acceleration)),
                             "position, velocity and acceleration of the same axes")
        self._drive = _Drive(pos, vel, acc)

    def set_cylinder_forces(self, F) -> None:
        """Cylinder forces F_1..F_4 (N), positive pushing the frames apart (eq. 3.18)."""
        F = np.asarray(F, float)
        if F.shape != (4,) or not np.isfinite(F).all():
            raise InputError("cylinder forces", F.tolist(), "four finite numbers (N)")
        self._F = F.copy()

    def lock_cylinders(self, locked: bool = True) -> None:
        """Lock (valve closed) or release the cylinders at their present lengths."""
        if locked:
            mujoco.mj_forward(self.model, self.data)
            self.set_lock_lengths(self.data.ten_length[:4])
        self.data.eq_active[self._locks] = 1 if locked else 0

    def set_lock_lengths(self, lengths) -> None:
        """Joint-to-joint lengths (m) the locked cylinders hold.

        A MuJoCo tendon equality holds L - L_0 = polycoef[0], L_0 the length at qpos0
        (mid-stroke), so the offset is stored, not the length.
        """
        self.model.eq_data[self._locks, 0] = (np.asarray(lengths, float)
                                              - self.model.tendon_length0[:4])

    def place_upper(self, z_d: float, phi_d: float, theta_d: float,
                    settle_steps: int = 400) -> None:
        """Put the upper frame at rest at a relative heave (m), roll and pitch (rad) over
        the lower frame at rest, with the x, y and yaw its rods impose
        (:func:`~activecab.mechanics.multibody.linkage.solve_pose`); the rods are then
        stepped, the frame held, until they have closed on it."""
        from activecab.mechanics.multibody.linkage import rotation_zyx, solve_pose

        x, y, psi = solve_pose(self.linkage, z_d, phi_d, theta_d)
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, rotation_zyx(phi_d, theta_d, psi).ravel())
        d = self.data
        q = np.concatenate([[x, y, z_d], quat])
        for _ in range(settle_steps):
            d.qpos[self._uq:self._uq + 7] = q
            d.qvel[:] = 0.0
            mujoco.mj_step(self.model, d)
        d.qpos[self._uq:self._uq + 7] = q
        d.qvel[:] = 0.0
        mujoco.mj_forward(self.model, d)

    # ---- stepping ----------------------------------------------------------------------
    def _apply_drive(self, tau: float) -> None:
        d, dr = self.data, self._drive
        pos = dr.pos + dr.vel * tau + 0.5 * dr.acc * tau * tau
        vel = dr.vel + dr.acc * tau
        d.qpos[self._lq] = pos[_JOINT_AXIS]
        d.qvel[self._lv] = vel[_JOINT_AXIS]
        m = self.numerics.lower_mass
        d.qfrc_applied[self._lv] = (lower_feedforward(pos, vel, dr.acc, m, m)
                                    if self.drive == "feedforward" else 0.0)

    def step(self, dt: float | None = None) -> None:
        """Advance by ``dt`` (s), a whole number of MuJoCo steps (default: one)."""
        h = self.model.opt.timestep
        n = 1 if dt is None else int(round(dt / h))
        if n < 1 or abs(n * h - (dt if dt is not None else h)) > 1e-9 * max(h, 1.0):
            raise InputError("dt", dt, f"a positive multiple of the time step {h:g} s")
        self.data.ctrl[:4] = self._F
        t0 = self.data.time
        for _ in range(n):
            self._apply_drive(self.data.time - t0)
            mujoco.mj_step(self.model, self.data)
        self._drive = _Drive(self._drive.pos + self._drive.vel * n * h
                             + 0.5 * self._drive.acc * (n * h) ** 2,
                             self._drive.vel + self._drive.acc * n * h, self._drive.acc)
        self._apply_drive(0.0)
        mujoco.mj_forward(self.model, self.data)

    # ---- reading -----------------------------------------------------------------------
    def read(self) -> np.ndarray:
        """The state in the 3-DOF model's terms (:class:`~activecab.mechanics.frame.State`).

        z_e is the earth heave of O, v_bz its velocity along the body z axis, phi and
        theta the z-y-x Euler roll and pitch of the upper frame, r and p its body roll and
        pitch rates, phi_d = phi - phi_l and theta_d = theta - theta_l. What the 3-DOF
        model has no room for (x, y, yaw) is in :meth:`extra`.
        """
        d = self.data
        x = np.empty(State.SIZE)
        R = np.empty(9)
        mujoco.mju_quat2Mat(R, d.qpos[self._uq + 3:self._uq + 7])
        R = R.reshape(3, 3)
        phi, theta, _ = euler_zyx(R)
        v_world = d.qvel[self._uv:self._uv + 3]
        w_body = d.qvel[self._uv + 3:self._uv + 6]
        x[State.Z_E] = d.qpos[self._uq + 2]
        x[State.V_BZ] = (R.T @ v_world)[2]
        x[State.PHI], x[State.THETA] = phi, theta
        x[State.R], x[State.P] = w_body[0], w_body[1]
        x[State.PHI_D] = phi - d.qpos[self._lq[5]]
        x[State.THETA_D] = theta - d.qpos[self._lq[4]]
        return x

    def disturbance(self) -> np.ndarray:
        """The lower frame's present motion as the 3-DOF disturbance (:class:`Dist`): heave,
        roll, pitch and their rates, and the prescribed longitudinal and lateral
        acceleration (``A_X``, ``A_Y``)."""
        d = self.data
        w = np.empty(Dist.SIZE)
        w[Dist.Z_L], w[Dist.Z_L_DOT] = d.qpos[self._lq[2]], d.qvel[self._lv[2]]
        w[Dist.PHI_L], w[Dist.PHI_L_DOT] = d.qpos[self._lq[5]], d.qvel[self._lv[5]]
        w[Dist.THETA_L], w[Dist.THETA_L_DOT] = d.qpos[self._lq[4]], d.qvel[self._lv[4]]
        w[Dist.A_X], w[Dist.A_Y] = self._drive.acc[0], self._drive.acc[1]
        return w

    def lower_frame(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The lower frame's present six-axis pose, rates and prescribed accelerations
        (:data:`LOWER_AXES`)."""
        d = self.data
        pos, vel = np.empty(6), np.empty(6)
        pos[_JOINT_AXIS] = d.qpos[self._lq]
        vel[_JOINT_AXIS] = d.qvel[self._lv]
        return pos, vel, self._drive.acc.copy()

    def lock_forces(self) -> np.ndarray:
        """The forces (N) the locked cylinders carry, positive pushing the frames apart
        (as :meth:`set_cylinder_forces`): the tendon equalities' constraint forces at the
        present state (each :meth:`step` ends with a forward pass), zero for an unlocked
        cylinder. MuJoCo applies J^T f to the system with
        J the gradient of the constraint L - L_0 - polycoef[0], that of the tendon
        length, so a positive f extends the cylinder."""
        d = self.data
        out = np.zeros(4)
        rows = np.flatnonzero(d.efc_type[:d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY)
        for i, eq in enumerate(self._locks):
            out[i] = d.efc_force[rows[d.efc_id[rows] == eq]].sum()
        return out

    def strokes(self) -> tuple[np.ndarray, np.ndarray]:
        """Stroke sensors: cylinder displacement from mid-stroke (m) and rate (m/s)."""
        s = self.data.sensordata
        length = s[self._sens_len:self._sens_len + 4]
        rate = s[self._sens_rate:self._sens_rate + 4]
        return length - self.linkage.cylinder_length, rate.copy()

    def relative_pose(self) -> np.ndarray:
        """Upper frame relative to the lower: x, y, z (m) of O and roll, pitch, yaw (rad),
        in the lower frame's axes."""
        d = self.data
        Rl = d.xmat[self._lower].reshape(3, 3)
        Ru = d.xmat[self._upper].reshape(3, 3)
        p = Rl.T @ (d.xpos[self._upper] - d.xpos[self._lower])
        return np.concatenate([p, euler_zyx(Rl.T @ Ru)])

    def cylinder_inclinations(self) -> np.ndarray:
        """Angle (rad) of each cylinder's line to the lower frame's normal."""
        d = self.data
        Rl = d.xmat[self._lower].reshape(3, 3)
        v = np.empty((4, 3))
        for i in range(4):
            top = d.site(f"cyl{i + 1}_up").xpos
            bottom = d.site(f"cyl{i + 1}_lo").xpos
            v[i] = Rl.T @ (top - bottom)
        return np.arctan2(np.hypot(v[:, 0], v[:, 1]), v[:, 2])

    def closure_error(self) -> tuple[float, float]:
        """Largest loop-closure violation: position (m) and orientation (rad) over the
        three welds of the rods' ends to the upper frame."""
        d = self.data
        Ru = d.xmat[self._upper].reshape(3, 3)
        pos_err, ang_err = 0.0, 0.0
        for j, b in enumerate(self._ends):
            anchor = d.xpos[self._upper] + Ru @ self.linkage.rod_upper[j]
            pos_err = max(pos_err, float(np.linalg.norm(d.xpos[b] - anchor)))
            mujoco.mju_subQuat(self._rv, d.xquat[b], d.xquat[self._upper])  # 0 if closed
            ang_err = max(ang_err, float(np.linalg.norm(self._rv)))
        return pos_err, ang_err

    def extra(self) -> dict:
        """What the 3-DOF model neglects, now: x, y (m), yaw (rad), cylinder angles."""
        rel = self.relative_pose()
        return {"x": rel[0], "y": rel[1], "yaw": rel[5],
                "cylinder_inclination": self.cylinder_inclinations()}
