"""The nonlinear 3-DOF model: equilibrium, signs, passivity, invariants (3.15-3.36)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from activecab.mechanics.frame import (Dist, State, frame_rhs, generalized_forces, input_matrix,
                                       mechanical_energy, static_forces)
from activecab.params import default, from_mapping
from activecab.params.flat import mechanics_array


@pytest.mark.parametrize("config", ["frame", "cabin"])
def test_static_forces_hold_the_body_at_rest(config):
    p = default(config)
    dx = frame_rhs(np.zeros(8), static_forces(p), np.zeros(Dist.SIZE), mechanics_array(p))
    assert np.abs(dx).max() < 1e-12


def test_static_forces_with_an_offset_cg_balance_the_torques():
    p = from_mapping({"geometry": {"l_w1": 0.4, "l_w2": 0.56, "l_l1": 1.1, "l_l2": 0.8}})
    f0 = static_forces(p)
    assert input_matrix(p) @ f0 == pytest.approx([p.mass * p.environment.g, 0, 0], abs=1e-8)
    # the CG sits nearer the left (l_w1 < l_w2) and the rear (l_l2 < l_l1) joints
    assert np.argmax(f0) == 2 and np.argmin(f0) == 1
    dx = frame_rhs(np.zeros(8), f0, np.zeros(Dist.SIZE), mechanics_array(p))
    assert np.abs(dx).max() < 1e-10


@given(F=st.lists(st.floats(-1e4, 1e4), min_size=4, max_size=4),
       phi_d=st.floats(-0.2, 0.2), theta_d=st.floats(-0.1, 0.1))
def test_generalized_forces_equal_the_input_matrix(F, phi_d, theta_d):
    p = default("cabin")
    got = generalized_forces(np.array(F), phi_d, theta_d, mechanics_array(p))
    want = input_matrix(p, phi_d, theta_d, project_heave=True) @ np.array(F)
    assert np.allclose(got, want, rtol=1e-12, atol=1e-9)


def test_signs_of_eq_3_18():
    p = default("frame")
    pm = mechanics_array(p)
    right = frame_rhs(np.zeros(8), np.array([0, 1.0, 0, 1.0]) * 100, np.zeros(Dist.SIZE), pm)
    front = frame_rhs(np.zeros(8), np.array([1.0, 1.0, 0, 0]) * 100, np.zeros(Dist.SIZE), pm)
    assert right[State.R] > 0 and abs(right[State.P]) < 1e-15  # right side up: +roll
    assert front[State.P] > 0 and abs(front[State.R]) < 1e-15  # front up: +pitch


def test_cabin_tips_over_without_control_the_frame_does_not():
    """Gravity's tipping stiffness m_cab g h_cab exceeds the bushings' (3.9)."""
    x = np.zeros(8)
    x[State.PHI] = x[State.PHI_D] = 0.01
    for config, sign in (("cabin", 1.0), ("frame", -1.0)):
        p = default(config)
        dx = frame_rhs(x, static_forces(p), np.zeros(Dist.SIZE), mechanics_array(p))
        assert np.sign(dx[State.R]) == sign


def _run(p, x0, t_end=6.0, w=None):
    pm = mechanics_array(p)
    w = np.zeros(Dist.SIZE) if w is None else w
    sol = solve_ivp(lambda t, x: frame_rhs(x, np.zeros(4), w, pm), (0, t_end), x0,
                    rtol=1e-11, atol=1e-13, max_step=0.01)
    return sol


def _no_gravity(config, **bushings):
    data = {"base": config, "environment": {"g": 0.0}}
    if bushings:
        data["bushings"] = bushings
    return from_mapping(data)


@pytest.mark.parametrize("config", ["frame", "cabin"])
@pytest.mark.parametrize("axis", [State.PHI, State.THETA])
def test_passivity_single_axis_large_amplitude(config, axis):
    """Gravity and cylinder forces absent: the bushings only ever take energy out."""
    p = _no_gravity(config)
    x0 = np.zeros(8)
    x0[axis] = x0[State.PHI_D if axis == State.PHI else State.THETA_D] = 0.2
    x0[State.R if axis == State.PHI else State.P] = 0.3
    E = mechanical_energy(_run(p, x0).y.T, p)
    assert np.diff(E).max() <= 1e-9 * E[0]
    assert E[-1] < E[0]


@settings(max_examples=8)
@given(st.lists(st.floats(-1.0, 1.0), min_size=6, max_size=6))
def test_passivity_coupled_small_amplitude(u):
    """Coupled roll, pitch and heave, with the bushings' dampers."""
    p = _no_gravity("cabin")
    x0 = np.zeros(8)
    x0[State.V_BZ] = 0.1 * u[0]
    x0[State.PHI] = x0[State.PHI_D] = 0.02 * u[1]
    x0[State.THETA] = x0[State.THETA_D] = 0.01 * u[2]
    x0[State.R], x0[State.P] = 0.05 * u[3], 0.05 * u[4]
    E = mechanical_energy(_run(p, x0).y.T, p)
    assert np.diff(E).max() <= 1e-9 * max(E[0], 1e-12)


def test_centrifugal_force_and_its_transport_moment_conserve_energy():
    """No bushings, no gravity: heave and rotation exchange energy through 3.32, none lost."""
    p = _no_gravity("cabin", k_roll=0.0, k_pitch=0.0, d_roll=0.0, d_pitch=0.0)
    x0 = np.zeros(8)
    x0[State.V_BZ], x0[State.R], x0[State.P] = 0.2, 0.4, -0.3
    sol = _run(p, x0, t_end=2.0)
    E = mechanical_energy(sol.y.T, p)
    assert np.abs(E - E[0]).max() < 1e-8 * E[0]
    assert np.ptp(sol.y[State.V_BZ]) > 1e-3  # the exchange does happen


@pytest.mark.parametrize("config", ["frame", "cabin"])
def test_the_bushing_springs_conserve_energy_at_large_coupled_angles(config):
    """No gravity, no dampers, no cylinders: kinetic plus bushing energy is constant.

    0.1 rad of roll and pitch deflection with heave, roll and pitch rates: the springs'
    torques are their potential's generalised forces mapped onto the body rates
    (``bushing_torques``). Applied about the body axes as 3.20-3.21 print them, the energy
    wandered by 3e-5 (cabin) and 3e-6 (frame) of itself here.
    """
    p = _no_gravity(config, d_roll=0.0, d_pitch=0.0)
    pm = mechanics_array(p)
    x0 = np.zeros(8)
    x0[State.PHI] = x0[State.PHI_D] = 0.1
    x0[State.THETA] = x0[State.THETA_D] = 0.1
    x0[State.V_BZ], x0[State.R], x0[State.P] = 0.05, 0.2, -0.15
    sol = solve_ivp(lambda t, x: frame_rhs(x, np.zeros(4), np.zeros(Dist.SIZE), pm), (0, 5.0), x0,
                    method="DOP853", rtol=1e-10, atol=1e-12, max_step=0.01)
    E = mechanical_energy(sol.y.T, p)
    assert np.abs(E - E[0]).max() < 1e-8 * E[0]
    elastic = mechanical_energy(sol.y.T * np.r_[1, 0, 1, 0, 1, 0, 1, 1], p)
    assert np.ptp(elastic) > 0.5 * E[0]  # the springs do exchange it with the motion


def test_angle_differences_stay_consistent_with_the_angles():
    """phi_d = phi - phi_l and theta_d = theta - theta_l are invariants of the model."""
    p = default("frame")
    pm = mechanics_array(p)
    f0 = static_forces(p)
    om = 2 * np.pi

    def lower(t):
        w = np.zeros(Dist.SIZE)
        w[Dist.PHI_L], w[Dist.PHI_L_DOT] = 0.05 * np.sin(om * t), 0.05 * om * np.cos(om * t)
        w[Dist.THETA_L], w[Dist.THETA_L_DOT] = 0.03 * np.sin(2 * om * t), 0.06 * om * np.cos(
            2 * om * t)
        return w

    sol = solve_ivp(lambda t, x: frame_rhs(x, f0 + np.array([50, -30, 20, 10.0]), lower(t), pm),
                    (0, 2.0), np.zeros(8), rtol=1e-10, atol=1e-12, dense_output=True)
    for t in np.linspace(0, 2, 21):
        x, w = sol.sol(t), lower(t)
        assert x[State.PHI_D] == pytest.approx(x[State.PHI] - w[Dist.PHI_L], abs=1e-8)
        assert x[State.THETA_D] == pytest.approx(x[State.THETA] - w[Dist.THETA_L], abs=1e-8)


def _accel(p, x, a_x=0.0, a_y=0.0):
    """Heave force (N) and the roll and pitch moments (N m) the base's horizontal
    acceleration adds at state ``x``: the change of m v_bz' and of I [r', p']."""
    pm = mechanics_array(p)
    w = np.zeros(Dist.SIZE)
    still = frame_rhs(x, static_forces(p), w, pm)
    w[Dist.A_X], w[Dist.A_Y] = a_x, a_y
    moved = frame_rhs(x, static_forces(p), w, pm)
    d = moved - still
    return p.mass * d[State.V_BZ], p.inertia @ d[[State.R, State.P]]


def test_a_lateral_base_acceleration_rolls_the_cab_by_m_cab_h_cab_a_y():
    """By hand: the cabin's 1750 kg with its CG 0.5 m above the joints, 1 m/s^2 to the right:
    875 N m of roll moment, lifting the right side (the cab leans left), no pitch, no heave;
    1 m/s^2 backward pitches it forward by the same; the frame alone (CG in the joint plane)
    feels none."""
    cab = default("cabin")
    assert cab.cabin.mass * cab.cabin.h_cab == pytest.approx(875.0)
    fz, m = _accel(cab, np.zeros(8), a_y=1.0)
    assert m == pytest.approx([875.0, 0.0], abs=1e-9) and fz == pytest.approx(0.0, abs=1e-9)
    fz, m = _accel(cab, np.zeros(8), a_x=1.0)
    assert m == pytest.approx([0.0, -875.0], abs=1e-9) and fz == pytest.approx(0.0, abs=1e-9)
    _, m = _accel(default("frame"), np.zeros(8), a_x=0.7, a_y=-1.3)
    assert m == pytest.approx([0.0, 0.0], abs=1e-9)


def _potential_moments(V, phi, theta, eps=1e-6):
    """The body moments (M_phi, M_theta) of a potential V(phi, theta) through 3.9's
    phi' = r + sin(phi) tan(theta) p, theta' = cos(phi) p (equal power)."""
    q_phi = -(V(phi + eps, theta) - V(phi - eps, theta)) / (2 * eps)
    q_theta = -(V(phi, theta + eps) - V(phi, theta - eps)) / (2 * eps)
    return q_phi, q_phi * np.sin(phi) * np.tan(theta) + q_theta * np.cos(phi)


@given(phi=st.floats(-0.3, 0.3), theta=st.floats(-0.3, 0.3), a_x=st.floats(-3, 3),
       a_y=st.floats(-3, 3))
def test_the_horizontal_terms_derive_from_the_fields_potential_as_gravitys_do(
        phi, theta, a_x, a_y):
    """The moments the base's acceleration adds are those of the potential of the field
    -a_h at the cabin's CG, V_h = m_cab h_cab (a_x s_th c_phi - a_y s_phi), through 3.9; and
    gravity's tipping moments (3.33-3.34) are those of m_cab g h_cab c_th c_phi the same way;
    no heave force (O moves vertically)."""
    cab = default("cabin")
    s = cab.static_moment
    x = np.zeros(8)
    x[State.PHI], x[State.THETA] = phi, theta
    fz, m = _accel(cab, x, a_x=a_x, a_y=a_y)
    want = _potential_moments(
        lambda f, t: s * (a_x * np.sin(t) * np.cos(f) - a_y * np.sin(f)), phi, theta)
    assert m == pytest.approx(want, rel=1e-7, abs=1e-6) and fz == pytest.approx(0.0, abs=1e-9)
    g = cab.environment.g
    tip = _potential_moments(lambda f, t: s * g * np.cos(t) * np.cos(f), phi, theta)
    assert tip == pytest.approx((g * s * np.cos(theta) * np.sin(phi),
                                 g * s * np.sin(theta)), rel=1e-7, abs=1e-6)


def test_energy_with_a_constant_base_acceleration_is_conserved():
    """No bushings, no gravity, a constant lateral and longitudinal base acceleration:
    kinetic energy plus the field's potential V_h is constant (to the integrator's
    tolerance), and the exchange does happen (the cab tips in the field)."""
    p = _no_gravity("cabin", k_roll=0.0, k_pitch=0.0, d_roll=0.0, d_pitch=0.0)
    pm = mechanics_array(p)
    a_x, a_y = 0.4, -0.6
    w = np.zeros(Dist.SIZE)
    w[Dist.A_X], w[Dist.A_Y] = a_x, a_y
    x0 = np.zeros(8)
    x0[State.V_BZ], x0[State.R], x0[State.P] = 0.1, 0.05, -0.04
    sol = solve_ivp(lambda t, x: frame_rhs(x, np.zeros(4), w, pm), (0, 3.0), x0, rtol=1e-11,
                    atol=1e-13, max_step=0.01)
    x = sol.y.T
    phi, theta = x[:, State.PHI], x[:, State.THETA]
    potential = p.static_moment * (a_x * np.sin(theta) * np.cos(phi) - a_y * np.sin(phi))
    kinetic = mechanical_energy(x, p)
    energy = kinetic + potential
    assert np.abs(energy - energy[0]).max() < 1e-8 * kinetic[0]
    assert np.ptp(potential) > kinetic[0]
