"""Simple excitations: exact, consistent derivatives and smooth starts."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from activecab.errors import InputError
from activecab.excitation.signals import bump, chirp, sine, step, superpose


def _consistent(m, j, rtol=2e-3):
    """Velocity and acceleration equal the numerical derivatives of position/velocity."""
    for lo, hi in ((m.position, m.velocity), (m.velocity, m.acceleration)):
        num = np.gradient(lo[:, j], m.dt)[1:-1]
        scale = max(np.max(np.abs(hi[:, j])), 1e-300)
        assert np.max(np.abs(num - hi[1:-1, j])) < rtol * scale


@given(f0=st.floats(0.2, 2.0), ratio=st.floats(1.5, 10.0),
       method=st.sampled_from(["linear", "logarithmic"]))
def test_chirp_derivatives_and_rest_at_ends(f0, ratio, method):
    m = chirp("roll", 0.02, f0, f0 * ratio, duration=20.0, dt=0.0005, method=method)
    _consistent(m, 1)
    for arr in (m.position, m.velocity, m.acceleration):
        assert abs(arr[0, 1]) < 1e-12 and abs(arr[-1, 1]) < 1e-9
        assert np.all(arr[:, [0, 2]] == 0)
    assert np.max(np.abs(m.position[:, 1])) <= 0.02 + 1e-12


def test_chirp_instantaneous_frequency():
    m = chirp("pitch", 0.01, 0.5, 8.0, duration=40.0, dt=0.001, method="logarithmic")
    # zero crossings in the middle second give the instantaneous frequency there
    t = m.t
    mid = (t > 19.5) & (t < 20.5)
    x = m.position[mid, 2]
    n_cross = np.sum(np.diff(np.sign(x)) != 0)
    expected = 0.5 * (8.0 / 0.5) ** 0.5  # 2 Hz at half time
    assert n_cross / 2 == pytest.approx(expected, abs=0.5)


def test_step_and_bump_shapes():
    s = step("heave", 0.05, duration=3.0, t_start=1.0, rise_time=0.4)
    assert s.position[-1, 0] == pytest.approx(0.05)
    assert s.position[s.t < 1.0, 0].max() == 0.0
    assert np.max(s.velocity[:, 0]) == pytest.approx(1.875 * 0.05 / 0.4, rel=1e-4)
    _consistent(s, 0, rtol=1e-2)  # the jerk jumps where the C2 ramp starts and ends
    b = bump("roll", 0.03, duration=3.0, t_start=1.0, length=0.6)
    assert np.max(b.position[:, 1]) == pytest.approx(0.03, rel=1e-6)
    assert b.position[-1, 1] == 0.0
    _consistent(b, 1)
    assert s.label == "synthetic step heave 0.05 m at 1 s"
    assert b.meta["kind"] == "synthetic"


def test_superpose_and_errors():
    a = sine("heave", 0.01, 2.0, 5.0)
    b = bump("pitch", 0.02, 5.0)
    m = superpose(a, b)
    np.testing.assert_array_equal(m.position[:, 0], a.position[:, 0])
    np.testing.assert_array_equal(m.position[:, 2], b.position[:, 2])
    with pytest.raises(InputError, match="the same time grid"):
        superpose(a, sine("roll", 0.01, 1.0, 4.0))
    with pytest.raises(InputError, match="axis = 'surge'"):
        chirp("surge", 0.01, 1.0, 2.0, 5.0)
    with pytest.raises(InputError, match="f1_hz"):
        chirp("roll", 0.01, 1.0, 0.0, 5.0)


def test_horizontal_axes_signals_and_superpose():
    """A lateral sine lands in the horizontal arrays only, with its exact derivatives; a
    signal of the heave, roll, pitch axes has none (zeros); superpose adds both kinds."""
    lat = sine("lateral", 0.05, 1.5, 4.0)
    w = 2 * np.pi * 1.5
    np.testing.assert_array_equal(lat.horizontal_position[:, 1], 0.05 * np.sin(w * lat.t))
    np.testing.assert_array_equal(lat.horizontal_acceleration[:, 1],
                                  -0.05 * w**2 * np.sin(w * lat.t))
    assert np.all(lat.position == 0) and np.all(lat.horizontal_position[:, [0, 2]] == 0)
    assert lat.has_horizontal and lat.label == "synthetic sine lateral 0.05 m 1.5 Hz"
    yaw = bump("yaw", 0.01, 4.0)
    assert yaw.label == "synthetic bump yaw 0.01 rad at 1 s"
    heave = sine("heave", 0.01, 2.0, 4.0)
    assert not heave.has_horizontal and np.all(heave.horizontal_velocity == 0)
    m = superpose(heave, lat, yaw)
    np.testing.assert_array_equal(m.position[:, 0], heave.position[:, 0])
    np.testing.assert_array_equal(m.horizontal_position[:, 1], lat.horizontal_position[:, 1])
    np.testing.assert_array_equal(m.horizontal_velocity[:, 2], yaw.horizontal_velocity[:, 2])
    p6, v6, a6 = m.six_axis()
    np.testing.assert_array_equal(p6[:, 1], lat.horizontal_position[:, 1])
    np.testing.assert_array_equal(p6[:, 2], heave.position[:, 0])
    np.testing.assert_array_equal(v6[:, 5], yaw.horizontal_velocity[:, 2])
    assert not superpose(heave, sine("roll", 0.01, 1.0, 4.0)).has_horizontal
