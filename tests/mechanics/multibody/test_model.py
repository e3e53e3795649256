"""The MuJoCo model: signs, prescribed lower frame, locked cylinders, loop closure,
time-step convergence, and agreement with the 3-DOF model and the linkage kinematics."""

import cmath
import math

import mujoco
import numpy as np
import pytest

from activecab.errors import InputError
from activecab.excitation.motion import SIX_AXES
from activecab.mechanics.frame import Dist, State, input_matrix
from activecab.mechanics.multibody.compare import base_sine_response, sine_response, valve_closed
from activecab.mechanics.multibody.linkage import bushing_rates, rotation_zyx, solve_pose
from activecab.mechanics.multibody.model import (LOWER_AXES, DetailedModel, Numerics,
                                                 lower_feedforward)
from activecab.params import default


@pytest.fixture(scope="module")
def frame():
    return default("frame")


def test_positive_tendon_force_pushes_the_frames_apart(frame):
    m = DetailedModel(frame, gravity_compensated=True)
    m.set_cylinder_forces([50.0] * 4)
    m.step(0.02)
    x = m.read()
    z, rate = m.strokes()
    assert x[State.V_BZ] > 0 and x[State.Z_E] > 0
    assert (z > 0).all() and (rate > 0).all()
    # cylinder 2 (front right) alone: positive roll (right up) and pitch (front up)
    m.reset()
    m.set_cylinder_forces([0.0, 50.0, 0.0, 0.0])
    m.step(0.02)
    x = m.read()
    assert x[State.R] > 0 and x[State.P] > 0 and x[State.PHI] > 0 and x[State.THETA] > 0


def _carry_upper(m, pos, vel):
    """Put the upper frame where the lower frame's pose takes it at mid-stroke (O on the
    lower frame's reference point, no relative rotation), moving with it: the rods and
    cylinders are then undeformed and the lower frame feels no reaction."""
    R = rotation_zyx(pos[3], pos[4], pos[5])
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, R.ravel())
    psi, theta = pos[5], pos[4]
    a_psi = np.array([0.0, 0.0, 1.0])
    a_theta = np.array([-math.sin(psi), math.cos(psi), 0.0])
    a_phi = np.array([math.cos(psi) * math.cos(theta), math.sin(psi) * math.cos(theta),
                      -math.sin(theta)])
    omega = vel[5] * a_psi + vel[4] * a_theta + vel[3] * a_phi
    m.data.qpos[m._uq:m._uq + 7] = np.concatenate([pos[:3], quat])
    m.data.qvel[m._uv:m._uv + 6] = np.concatenate([vel[:3], R.T @ omega])


def test_feedforward_drive_gives_the_prescribed_acceleration(frame):
    """All six axes of the lower frame (x, y, z, roll, pitch, yaw), at a pose with yaw and
    pitch, where its joint-space inertia is not diagonal (lower_feedforward): the joints
    accelerate as prescribed, to the suspension's reaction over the huge mass; the
    three-axis form means (heave, roll, pitch). The overwrite drive leaves the body unforced: no translational and no angular
    acceleration (a torque-free isotropic body keeps its omega), though its Euler angles
    accelerate."""
    assert LOWER_AXES == SIX_AXES
    pos = np.array([0.03, -0.02, 0.01, 0.05, -0.04, 0.06])
    vel = np.array([0.3, 0.2, 0.1, 0.4, -0.3, 0.5])
    acc = np.array([0.7, -1.2, 2.0, 1.5, -0.8, 0.6])  # m/s^2 and rad/s^2
    for drive in ("feedforward", "overwrite"):
        m = DetailedModel(frame, drive=drive, gravity_compensated=True)
        _carry_upper(m, pos, vel)
        m.set_lower_frame(pos, vel, acc)
        m.step()
        got = m.lower_frame()
        qacc = np.empty(6)
        qacc[[0, 1, 2, 5, 4, 3]] = m.data.qacc[m._lv]     # joints x, y, z, yaw, pitch, roll
        if drive == "feedforward":
            assert np.allclose(qacc, acc, atol=1e-6 * np.abs(acc).max())
        else:  # the forces that would give qacc: none
            assert np.abs(lower_feedforward(got[0], got[1], qacc, 1.0, 1.0)).max() < 1e-6
            assert np.abs(qacc[3:]).max() > 0.1
        h = m.model.opt.timestep
        assert np.allclose(got[0], pos + vel * h + 0.5 * acc * h * h, atol=1e-15)
        assert np.allclose(got[1], vel + acc * h, atol=1e-15)
        w = m.disturbance()
        assert w[Dist.PHI_L] == pytest.approx(pos[3] + vel[3] * h + 0.5 * acc[3] * h * h)
        assert w[Dist.Z_L_DOT] == pytest.approx(vel[2] + acc[2] * h)
        assert (w[Dist.A_X], w[Dist.A_Y]) == (acc[0], acc[1])
    m = DetailedModel(frame)
    m.set_lower_frame([0.01, 0.02, -0.01], [0.1, 0.2, 0.1], [2.0, 1.5, -0.8])
    assert np.array_equal(m._drive.acc, [0.0, 0.0, 2.0, 1.5, -0.8, 0.0])
    with pytest.raises(InputError):
        m.set_lower_frame([0.0] * 6, [0.0] * 3)


def _translate(m, axis, a, n, h=1e-3):
    """Lower frame from rest at a constant acceleration ``a`` along x (0) or y (1) for n
    steps of h."""
    for k in range(n):
        t = k * h
        pos, vel, acc = np.zeros(6), np.zeros(6), np.zeros(6)
        pos[axis], vel[axis], acc[axis] = 0.5 * a * t * t, a * t, a
        m.set_lower_frame(pos, vel, acc)
        m.step(h)


def test_lateral_base_acceleration_on_the_locked_cab():
    """Lower frame accelerating at a_y = 1 m/s^2 to the right (+y), cylinders locked at
    mid-stroke, gravity compensated: the upper frame and cabin follow through the rods
    (their lateral acceleration the base's, O lagging by the closures' give), and the
    locks hold the roll moment of the cabin's inertial force about the joint plane.

    By hand: D'Alembert's force -m_cab a_y e_y at the cabin's CG, h_cab above O, has the
    moment h_cab e_z x (-m_cab a_y e_y) = +m_cab h_cab a_y e_x about O (positive roll,
    right side up: the cabin leans away from the acceleration); the frame's own CG is at
    O and the rods lie in the joint plane (geometry.rod_z = 0), so neither adds one. The
    locks react it: sum(y_i F_i) = -m_cab h_cab a_y = -875 N m (1750 kg, 0.5 m), heave
    and pitch unloaded."""
    p = default("cabin")
    a = 1.0
    m = DetailedModel(p, gravity_compensated=True)
    m.lock_cylinders(True)
    _translate(m, 1, a, 400)
    x_j, y_j = p.geometry.joints()
    F = m.lock_forces()
    expect = -p.cabin.mass * p.cabin.h_cab * a
    assert y_j @ F == pytest.approx(expect, rel=5e-3)
    assert abs(F.sum()) < 1.0 and abs(x_j @ F) < 1.0
    assert m.data.qacc[m._uv + 1] == pytest.approx(a, rel=2e-3)
    rel = m.relative_pose()
    assert -2e-5 < rel[1] < 0.0          # O lags the base by the closures' give (um)
    assert np.abs(rel[3:]).max() < 1e-6  # and neither rolls nor pitches on the locks


@pytest.mark.parametrize("axis", [1, 0])
def test_horizontal_base_acceleration_tilts_the_free_cab(axis):
    """Cylinders without force, gravity compensated: a step of base acceleration a = 1
    m/s^2 starts the cab rolling (lateral, +y) at +m_cab h_cab a / I_xx,O or pitching
    (longitudinal, +x backward) at -m_cab h_cab a / I_yy,O (the moment of the cabin's
    inertial force about O, pitch about y: h e_z x (-m a e_x) = -m h a e_y), I_O the
    frame's and cabin's inertia about O; the bushings have not yet deflected."""
    p = default("cabin")
    c, f = p.cabin, p.frame
    m = DetailedModel(p, gravity_compensated=True)
    _translate(m, axis, 1.0, 40)
    if axis == 1:
        expect = c.mass * c.h_cab / (f.I_xx + c.I_xx + c.mass * c.h_cab**2)
        got, other = m.data.qacc[m._uv + 3], m.data.qacc[m._uv + 4]
    else:
        expect = -c.mass * c.h_cab / (f.I_yy + c.I_yy + c.mass * c.h_cab**2)
        got, other = m.data.qacc[m._uv + 4], m.data.qacc[m._uv + 3]
    assert got == pytest.approx(expect, rel=0.01)
    assert abs(other) < 1e-3 * abs(expect)


@pytest.mark.parametrize("config, axis, amplitude, bound", [
    ("frame", "roll", math.radians(5.0), 1e-4),
    ("cabin", "roll", math.radians(5.0), 1e-3),
    ("frame", "heave", 0.05, 1e-4),
])
def test_locked_cylinders_upper_follows_lower(config, axis, amplitude, bound):
    """Valve closed (3.10.1-3.10.2): the upper frame moves with the lower frame."""
    r = valve_closed(default(config), axis, amplitude, 1.0, duration=1.0, settle=0.2)
    assert r.max_follow_error_rel < bound
    assert abs(r.base) < 1e-3 * (1.0 if axis == "heave" else 0.1)   # locked at mid-stroke
    assert np.abs(r.upper).max() == pytest.approx(amplitude, rel=0.02)


def test_loop_closure_and_timestep_convergence(frame):
    """A 15 N m roll sine for 2 s: the welds of the rods' ends hold to < 10 um and
    < 1 mrad, and halving the MuJoCo step changes the roll by < 0.1 % of its peak."""
    alloc = np.linalg.pinv(input_matrix(frame))[:, 1]
    out = {}
    for ts in (5e-4, 2.5e-4):
        m = DetailedModel(frame, Numerics(timestep=ts), gravity_compensated=True)
        phi, pos_err, ang_err = [], 0.0, 0.0
        for k in range(1000):
            m.set_cylinder_forces(15.0 * math.sin(2 * math.pi * 1.0 * k * 2e-3) * alloc)
            m.step(2e-3)
            phi.append(m.read()[State.PHI])
            e = m.closure_error()
            pos_err, ang_err = max(pos_err, e[0]), max(ang_err, e[1])
        out[ts] = np.array(phi)
        assert pos_err < 1e-5 and ang_err < 1e-3
    peak = np.abs(out[5e-4]).max()
    assert peak > 0.01
    assert np.abs(out[5e-4] - out[2.5e-4]).max() < 1e-3 * peak


def test_agrees_with_the_exact_linkage_kinematics(frame):
    """Lock the cylinders and move the locks to the lengths of a pose: MuJoCo's linkage
    settles to the x, y and yaw that the rod-length conditions give."""
    pose = (0.04, math.radians(6.0), math.radians(-3.0))
    m = DetailedModel(frame, gravity_compensated=True)
    x, y, psi = solve_pose(m.linkage, *pose)
    from activecab.mechanics.multibody.linkage import rotation_zyx
    R = rotation_zyx(pose[1], pose[2], psi)
    lengths = np.linalg.norm(m.linkage.upper_joints @ R.T + [x, y, pose[0]]
                             - m.linkage.lower_joints, axis=1)
    m.lock_cylinders(True)
    start = m.strokes()[0] + m.linkage.cylinder_length
    for k in range(1, 201):        # move the locks to the pose's lengths over 0.4 s
        m.set_lock_lengths(start + min(1.0, k / 150) * (lengths - start))
        m.step(2e-3)
    rel = m.relative_pose()
    assert rel[2] == pytest.approx(pose[0], abs=2e-5)
    assert rel[3] == pytest.approx(pose[1], abs=1e-4)
    assert rel[4] == pytest.approx(pose[2], abs=1e-4)
    assert rel[0] == pytest.approx(x, abs=2e-5)
    assert rel[1] == pytest.approx(y, abs=2e-5)
    assert rel[5] == pytest.approx(psi, abs=1e-4)


@pytest.mark.parametrize("axis", ["roll", "pitch"])
def test_models_agree_at_low_frequency(frame, axis):
    """3.10.3: at 0.5 Hz the two models give the same amplitude (within 5 %) and phase
    (within 2 deg) in roll and pitch."""
    r = sine_response(frame, axis, 0.5, duration=11.0)
    assert r.amplitude_ratio == pytest.approx(1.0, abs=0.05)
    assert abs(r.phase_diff_deg) < 2.0
    assert r.closure_pos_m < 1e-5


def test_heave_follows_the_lumped_bushing_stiffness(frame):
    """The 3-DOF heave is a free mass, 1/(m w^2); the detailed heave feels the bushings
    through the rods' swing: 1/|k_zz - m_eff w^2 + i d_zz w|, m_eff the frame plus a
    third of each rod (hinged at one end) plus the rods' end bodies."""
    w = 2 * math.pi * 0.5
    r = sine_response(frame, "heave", 0.5, duration=11.0)
    assert r.simplified.amplitude == pytest.approx(10.0 / (frame.mass * w * w), rel=1e-3)
    b = bushing_rates(frame)
    m = DetailedModel(frame)
    rods = sum(m.model.body_mass[mujoco.mj_name2id(m.model, mujoco.mjtObj.mjOBJ_BODY,
                                                   f"rod_{n}")]
               for n in ("lateral_front", "lateral_rear", "longitudinal"))
    m_eff = frame.mass + rods / 3 + 3 * m.numerics.end_mass
    expect = 10.0 / abs(b.stiffness[0, 0] - m_eff * w * w + 1j * b.damping[0, 0] * w)
    assert r.detailed.amplitude == pytest.approx(expect, rel=0.02)


def test_place_upper_closes_the_loops(frame):
    pose = (-0.03, math.radians(-8.0), math.radians(4.0))
    m = DetailedModel(frame)
    m.place_upper(*pose)
    rel = m.relative_pose()
    assert np.allclose(rel[2:5], pose, atol=1e-12)
    pos_err, ang_err = m.closure_error()
    # static bushing torques (8 deg) and the rods' weight on the welds: measured 12 um
    assert pos_err < 3e-5 and ang_err < 1e-3
    x = m.read()
    assert x[State.PHI_D] == pytest.approx(pose[1], abs=1e-4)
    z, _ = m.strokes()
    from activecab.mechanics.kinematics import strokes_to_pose
    xj, yj = frame.geometry.joints()
    # the 3-DOF inverse kinematics (3.12-3.14) read the pose back from the strokes to
    # within what the neglected x, y and yaw change in the cylinder lengths
    zd, phi, theta = strokes_to_pose(z, xj, yj)
    assert phi == pytest.approx(pose[1], abs=2e-3)
    assert theta == pytest.approx(pose[2], abs=2e-3)
    assert zd == pytest.approx(pose[0], abs=1e-3)


@pytest.mark.parametrize("excitation", ["lateral", "longitudinal"])
def test_base_sine_answers_as_the_cabin_inertial_moment_by_hand(excitation):
    """3.10.3 with the base moving: the lower frame in a 0.5 m/s^2 sine acceleration at
    1 Hz, cylinders without force, gravity off. The cab's roll (lateral) or pitch
    (longitudinal) is the cabin's inertial moment about O on the bushings,
    +/- m_cab h_cab a / (k - I_O w^2 + i d w) (base_reference): roll in antiphase with
    a_y (above the 0.12 Hz bushing mode the cab swings against its moment, which
    leans it away from the acceleration), pitch in phase with a_x; amplitude within 1 %, phase within
    0.5 deg, on MuJoCo and on the 3-DOF model; the other angle, the relative yaw and the
    shift of O stay small on MuJoCo."""
    r = base_sine_response(default("cabin"), excitation, 1.0, duration=11.0)
    ref = r.reference
    assert r.detailed.amplitude == pytest.approx(abs(ref), rel=0.01)
    assert abs(math.degrees(r.detailed.phase - cmath.phase(ref) + math.pi) % 360.0
               - 180.0) < 0.5
    assert abs(abs(math.degrees(cmath.phase(ref))) - (180.0 if excitation == "lateral"
                                                       else 0.0)) < 1.0
    assert r.cross_detailed < 1e-3 * r.detailed.amplitude
    assert r.max_yaw_deg < 0.01 and r.max_relative_mm < 0.1
    assert r.closure_pos_m < 1e-5
    # the 3-DOF model with Dist.A_Y / A_X: the same answer (to 1 %, 0.3 deg)
    assert r.simplified.amplitude == pytest.approx(abs(ref), rel=0.01)
    assert r.amplitude_ratio == pytest.approx(1.0, abs=0.01)
    assert abs(r.phase_diff_deg) < 0.3
