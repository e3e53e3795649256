"""Seat-point accelerations against hand-derived cases and a finite-difference check."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from activecab.comfort.seat import seat_motion, seat_point
from activecab.errors import InputError
from activecab.params import default

G = 9.81


def _const(n, heave=(0.0, 0.0, 0.0), roll=(0.0, 0.0, 0.0), pitch=(0.0, 0.0, 0.0)):
    """Arrays for a motion constant in time: (value, rate, acceleration) per axis."""
    q = np.tile([heave[0], roll[0], pitch[0]], (n, 1))
    qd = np.tile([heave[1], roll[1], pitch[1]], (n, 1))
    qdd = np.tile([heave[2], roll[2], pitch[2]], (n, 1))
    return q, qd, qdd


T = np.arange(10) * 0.01


def test_level_at_rest_reads_zero():
    s = seat_motion(T, *_const(T.size), point=(0.2, 0.3, 0.9), g=G)
    for a in (s.x, s.y, s.z, s.rx, s.ry, s.rz):
        np.testing.assert_allclose(a, 0.0, atol=1e-15)


@given(phi=st.floats(-0.3, 0.3), theta=st.floats(-0.15, 0.15))
def test_static_tilt_gives_gravity_components(phi, theta):
    s = seat_motion(T, *_const(T.size, roll=(phi, 0, 0), pitch=(theta, 0, 0)),
                    point=(0.1, 0.3, 0.9), g=G)
    # body y (right) reads g sin(phi) cos(theta): ISO y (left) is its negative
    np.testing.assert_allclose(s.y, -G * math.sin(phi) * math.cos(theta), atol=1e-12)
    # body x (backward) reads -g sin(theta): ISO x (forward) reads +g sin(theta)
    np.testing.assert_allclose(s.x, G * math.sin(theta), atol=1e-12)
    np.testing.assert_allclose(s.z, G * (math.cos(phi) * math.cos(theta) - 1), atol=1e-12)


@given(rate=st.floats(-2.0, 2.0), y=st.floats(-1.0, 1.0), z=st.floats(0.0, 1.5))
def test_pure_roll_at_constant_rate_gives_centripetal_term(rate, y, z):
    # at phi = 0: omega = (rate, 0, 0), omega x (omega x r) = -rate^2 (0, y, z)
    s = seat_motion(T, *_const(T.size, roll=(0.0, rate, 0.0)), point=(0.4, y, z), g=G)
    np.testing.assert_allclose(s.y, rate**2 * y, atol=1e-12)     # ISO y = -body y
    np.testing.assert_allclose(s.z, -(rate**2) * z, atol=1e-12)
    np.testing.assert_allclose(s.x, 0.0, atol=1e-12)
    np.testing.assert_allclose(s.rx, 0.0, atol=1e-15)


@given(acc=st.floats(-5.0, 5.0))
def test_roll_acceleration_gives_tangential_term(acc):
    # alpha x r with alpha = (acc, 0, 0), r = (0, 0.3, 0.9): (0, -0.9 acc, 0.3 acc)
    s = seat_motion(T, *_const(T.size, roll=(0.0, 0.0, acc)), point=(0.0, 0.3, 0.9), g=G)
    np.testing.assert_allclose(s.y, 0.9 * acc, atol=1e-12)  # positive roll: top moves left
    np.testing.assert_allclose(s.z, 0.3 * acc, atol=1e-12)  # and the right seat goes up
    np.testing.assert_allclose(s.rx, -acc, atol=1e-15)


@given(acc=st.floats(-5.0, 5.0))
def test_pitch_acceleration_lifts_the_front(acc):
    # alpha = (0, acc, 0), r = (x, 0, z): alpha x r = (acc z, 0, -acc x)
    s = seat_motion(T, *_const(T.size, pitch=(0.0, 0.0, acc)), point=(-0.5, 0.0, 0.9), g=G)
    np.testing.assert_allclose(s.z, 0.5 * acc, atol=1e-12)  # seat in front of O rises
    np.testing.assert_allclose(s.x, -0.9 * acc, atol=1e-12)  # ISO x = -body x
    np.testing.assert_allclose(s.ry, -acc, atol=1e-15)


@given(acc=st.floats(-5.0, 5.0))
def test_heave_only(acc):
    s = seat_motion(T, *_const(T.size, heave=(0.0, 0.0, acc)), point=(0.0, 0.3, 0.9), g=G)
    np.testing.assert_allclose(s.z, acc, atol=1e-12)
    np.testing.assert_allclose(s.x, 0.0, atol=1e-12)


def _rot(phi, theta):
    c, s = math.cos(phi), math.sin(phi)
    rx = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    c, s = math.cos(theta), math.sin(theta)
    ry = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return ry @ rx


@given(amps=st.tuples(st.floats(0.0, 0.05), st.floats(0.0, 0.2), st.floats(0.0, 0.1)),
       freqs=st.tuples(st.floats(0.3, 4.0), st.floats(0.3, 4.0), st.floats(0.3, 4.0)),
       phases=st.tuples(st.floats(0, 6.3), st.floats(0, 6.3), st.floats(0, 6.3)),
       point=st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(0, 1.5)))
def test_against_finite_differences_of_the_seat_position(amps, freqs, phases, point):
    amps, om, ph, r = map(np.array, (amps, freqs, phases, point))
    om = 2 * np.pi * om

    def q(t):
        return amps * np.sin(om * t + ph)

    t = np.linspace(0.0, 3.0, 7)
    qs = np.array([q(ti) for ti in t])
    qd = np.array([amps * om * np.cos(om * ti + ph) for ti in t])
    qdd = -(om**2) * qs
    s = seat_motion(t, qs, qd, qdd, point=r, g=G)
    h = 1e-4
    for i, ti in enumerate(t):
        def p(tt):
            z, phi, theta = q(tt)
            return np.array([0.0, 0.0, z]) + _rot(phi, theta) @ r
        a_earth = (p(ti + h) - 2 * p(ti) + p(ti - h)) / h**2
        _, phi, theta = qs[i]
        f = _rot(phi, theta).T @ (a_earth + [0, 0, G]) - [0, 0, G]
        np.testing.assert_allclose([s.x[i], s.y[i], s.z[i]], [-f[0], -f[1], f[2]],
                                   atol=2e-5)
        # angular acceleration: finite difference of the body rates of R^T R'
        def omega(tt):
            _, a, b = q(tt)
            rd = (_rot(*q(tt + h)[1:]) - _rot(*q(tt - h)[1:])) / (2 * h)
            wx = _rot(a, b).T @ rd
            return np.array([wx[2, 1], wx[0, 2], wx[1, 0]])
        alpha = (omega(ti + h) - omega(ti - h)) / (2 * h)
        np.testing.assert_allclose([s.rx[i], s.ry[i], s.rz[i]],
                                   [-alpha[0], -alpha[1], alpha[2]], atol=2e-4)


@given(roll=st.floats(-0.2, 0.2), pitch=st.floats(-0.1, 0.1),
       base=st.tuples(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3)),
       freq=st.floats(0.3, 4.0), point=st.tuples(st.floats(-1, 1), st.floats(-1, 1),
                                                 st.floats(0, 1.5)))
def test_the_mounts_translation_reaches_the_seat_as_its_second_difference(
        roll, pitch, base, freq, point):
    """The lower frame swaying and surging, x_h(t) = b sin(w t), the cab rolling and pitching:
    the seat's reading is R^T (p'' + g e_z) - g e_z of p = x_h + z e_z + R r, its second
    difference (a pure lateral base acceleration on a level cab reads as the base's)."""
    om = 2 * np.pi * freq
    b, r = np.array(base), np.array(point)
    amps = np.array([0.0, roll, pitch])

    def q(t):
        return amps * np.sin(om * t + 0.4)

    def x_h(t):
        return np.array([b[0] * np.sin(om * t), b[1] * np.sin(om * t + 1.0), 0.0])

    t = np.linspace(0.0, 2.0, 5)
    qs = np.array([q(ti) for ti in t])
    qd = np.array([amps * om * np.cos(om * ti + 0.4) for ti in t])
    a_h = np.array([-(om**2) * x_h(ti)[:2] for ti in t])
    s = seat_motion(t, qs, qd, -(om**2) * qs, point=r, g=G, base=a_h)
    h = 1e-4
    for i, ti in enumerate(t):
        def p(tt):
            z, phi, theta = q(tt)
            return x_h(tt) + np.array([0.0, 0.0, z]) + _rot(phi, theta) @ r
        a_earth = (p(ti + h) - 2 * p(ti) + p(ti - h)) / h**2
        f = _rot(*qs[i][1:]).T @ (a_earth + [0, 0, G]) - [0, 0, G]
        np.testing.assert_allclose([s.x[i], s.y[i], s.z[i]], [-f[0], -f[1], f[2]],
                                   rtol=1e-6, atol=5e-5)
    level = seat_motion(T, *_const(T.size), point=(0.2, 0.3, 0.9), g=G,
                        base=np.tile([0.0, 1.5], (T.size, 1)))
    np.testing.assert_allclose(level.y, -1.5, atol=1e-15)  # ISO y is to the left
    np.testing.assert_allclose([level.x, level.z], 0.0, atol=1e-15)


def test_seat_point_from_parameters():
    p = default("cabin")
    np.testing.assert_allclose(seat_point(p), [p.cabin.seat_x, p.cabin.seat_y,
                                               p.cabin.seat_z])
    with pytest.raises(InputError, match="cabin"):
        seat_point(default("frame"))


def test_bad_inputs_are_refused():
    q, qd, qdd = _const(T.size)
    with pytest.raises(InputError):
        seat_motion(T, q[:, :2], qd, qdd, point=(0, 0, 0))
    with pytest.raises(InputError):
        seat_motion(T[::-1], q, qd, qdd, point=(0, 0, 0))
    bad = qdd.copy()
    bad[3, 0] = np.nan
    with pytest.raises(InputError):
        seat_motion(T, q, qd, bad, point=(0, 0, 0))
