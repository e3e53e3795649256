"""Kinematics: pose <-> strokes round trips, rigid-body conditions, Euler rates (3.9-3.14)."""

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from activecab.mechanics.kinematics import (body_rates, euler_rates, pose_to_strokes,
                                            rigid_body_residual, stroke_rates, strokes_to_pose)
from activecab.params import default, from_mapping

GEOMETRIES = [default("frame").geometry,
              from_mapping({"geometry": {"l_w1": 0.40, "l_w2": 0.56, "l_l1": 1.1,
                                         "l_l2": 0.8}}).geometry]


def strokes(geom, z, phi, theta):
    x, y = geom.joints()
    return pose_to_strokes(z, phi, theta, x, y, np.empty(4))


poses = st.tuples(st.floats(-0.05, 0.05), st.floats(-0.1, 0.1), st.floats(-0.05, 0.05))


@pytest.mark.parametrize("geom", GEOMETRIES, ids=["central CG", "offset CG"])
@given(pose=poses)
def test_round_trip_pose_strokes_pose(geom, pose):
    x, y = geom.joints()
    z = strokes(geom, *pose)
    assume(np.all(np.abs(z) <= geom.stroke / 2))  # within the stroke limits
    back = strokes_to_pose(z, x, y)
    assert np.allclose(back, pose, atol=1e-12)


@pytest.mark.parametrize("geom", GEOMETRIES, ids=["central CG", "offset CG"])
@given(pose=poses)
def test_rigid_body_conditions_hold(geom, pose):
    r1, r2 = rigid_body_residual(strokes(geom, *pose))
    assert abs(r1) < 1e-14 and abs(r2) < 1e-14


@given(z=st.lists(st.floats(-0.1, 0.1), min_size=4, max_size=4))
def test_round_trip_strokes_pose_strokes_for_rigid_strokes(z):
    geom = GEOMETRIES[1]
    x, y = geom.joints()
    z = np.array(z)
    z[3] = z[2] - (z[0] - z[1])  # impose 3.10 (then 3.11 holds too)
    pose = strokes_to_pose(z, x, y)
    assert np.allclose(strokes(geom, *pose), z, atol=1e-12)


def test_thesis_formulas_are_the_special_cases():
    geom = GEOMETRIES[0]
    x, y = geom.joints()
    # zero pitch: eq. 3.12 as printed, arcsin((z2 - z1) / l_width)
    z = strokes(geom, 0.01, 0.08, 0.0)
    assert strokes_to_pose(z, x, y)[1] == pytest.approx(math.asin((z[1] - z[0]) / geom.l_width))
    # pitch: eq. 3.13 with the sign of 3.18, arcsin((z1 - z3) / l_length)
    z = strokes(geom, 0.0, 0.05, 0.04)
    assert strokes_to_pose(z, x, y)[2] == pytest.approx(math.asin((z[0] - z[2]) / geom.l_length))
    # central CG: eq. 3.14, the plain mean
    assert strokes_to_pose(z, x, y)[0] == pytest.approx(z.mean(), abs=1e-15)


def test_signs_positive_roll_lifts_right_positive_pitch_lifts_front():
    geom = GEOMETRIES[0]
    z = strokes(geom, 0.0, 0.05, 0.0)
    assert z[1] > 0 and z[3] > 0 and z[0] < 0 and z[2] < 0
    z = strokes(geom, 0.0, 0.0, 0.05)
    assert z[0] > 0 and z[1] > 0 and z[2] < 0 and z[3] < 0


@given(pose=poses, rates=st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)))
def test_stroke_rates_are_the_derivative_of_the_strokes(pose, rates):
    geom = GEOMETRIES[1]
    x, y = geom.joints()
    h = 1e-6
    ahead = strokes(geom, *(p + h * r for p, r in zip(pose, rates)))
    behind = strokes(geom, *(p - h * r for p, r in zip(pose, rates)))
    analytic = stroke_rates(pose[1], pose[2], *rates, x, y, np.empty(4))
    assert np.allclose(analytic, (ahead - behind) / (2 * h), atol=1e-8)


@given(phi=st.floats(-0.3, 0.3), theta=st.floats(-0.3, 0.3), r=st.floats(-2, 2),
       p=st.floats(-2, 2))
def test_body_rates_invert_euler_rates(phi, theta, r, p):
    _, phi_dot, theta_dot = euler_rates(phi, theta, 0.0, r, p)
    assert np.allclose(body_rates(phi, theta, phi_dot, theta_dot), (r, p), atol=1e-12)


def test_euler_rates_of_eq_3_9():
    phi, theta = 0.1, 0.2
    z_dot, phi_dot, theta_dot = euler_rates(phi, theta, 1.0, 0.5, 0.3)
    assert z_dot == pytest.approx(math.cos(phi) * math.cos(theta))
    assert phi_dot == pytest.approx(0.5 + math.sin(phi) * math.tan(theta) * 0.3)
    assert theta_dot == pytest.approx(math.cos(phi) * 0.3)


@given(phi=st.floats(-0.3, 0.3), theta=st.floats(-0.3, 0.3),
       rates=st.lists(st.floats(-1, 1), min_size=6, max_size=6))
def test_euler_accelerations_are_the_derivative_of_eq_3_9(phi, theta, rates):
    from activecab.mechanics.kinematics import euler_accelerations
    v, r, p, vd, rd, pd = rates
    h = 1e-6

    def rates_at(s):
        ph, th = phi + s * euler_rates(phi, theta, v, r, p)[1], theta + s * euler_rates(
            phi, theta, v, r, p)[2]
        return np.array(euler_rates(ph, th, v + s * vd, r + s * rd, p + s * pd))

    numeric = (rates_at(h) - rates_at(-h)) / (2 * h)
    assert np.allclose(euler_accelerations(phi, theta, v, r, p, vd, rd, pd), numeric,
                       atol=1e-6)
