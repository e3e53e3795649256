"""The six-axis lower-frame motion: optional horizontal arrays, checks, slices, six axes."""

import numpy as np
import pytest

from activecab.errors import InputError
from activecab.excitation.motion import HORIZONTAL_AXES, SIX_AXES, LowerFrameMotion


def _motion(n=50, horizontal=True):
    rng = np.random.default_rng(1)
    t = np.arange(n) * 0.01
    three = [rng.standard_normal((n, 3)) for _ in range(3)]
    extra = {}
    if horizontal:
        extra = {name: rng.standard_normal((n, 3)) for name in
                 ("horizontal_position", "horizontal_velocity", "horizontal_acceleration")}
    return LowerFrameMotion(t, *three, label="test", meta={"kind": "synthetic"}, **extra)


def test_absent_horizontal_motion_is_zeros_that_hold_no_memory():
    """A source without horizontal motion: (N, 3) zeros, read-only, no memory of N; its
    slices stay so, and writing into them is refused rather than silently shared."""
    m = _motion(100_000, horizontal=False)
    assert HORIZONTAL_AXES == ("longitudinal", "lateral", "yaw")
    for name in ("horizontal_position", "horizontal_velocity", "horizontal_acceleration"):
        a = getattr(m, name)
        assert a.shape == (100_000, 3) and not a.any()
        assert a.strides[0] == 0 and not a.flags.writeable
    assert not m.has_horizontal
    seg = m.segment(10, 20)
    assert seg.horizontal_position.shape == (10, 3) and not seg.has_horizontal
    picked = m.rows(m.t < 0.5)
    assert picked.horizontal_acceleration.shape == (50, 3) and not picked.has_horizontal
    with pytest.raises(ValueError):
        m.horizontal_position[0, 0] = 1.0


def test_segments_and_rows_carry_every_array():
    m = _motion()
    assert m.has_horizontal
    seg = m.segment(7, 31)
    mask = (m.t > 0.1) & (m.t < 0.3)
    picked = m.rows(mask)
    for name in ("position", "velocity", "acceleration", "horizontal_position",
                 "horizontal_velocity", "horizontal_acceleration"):
        np.testing.assert_array_equal(getattr(seg, name), getattr(m, name)[7:31])
        np.testing.assert_array_equal(getattr(picked, name), getattr(m, name)[mask])
    assert np.shares_memory(seg.horizontal_velocity, m.horizontal_velocity)  # views
    assert seg.label == m.label and seg.meta is m.meta


def test_six_axis_order():
    """Columns x, y, z, roll, pitch, yaw: the horizontal and the heave-roll-pitch arrays
    interleaved as :data:`SIX_AXES` says."""
    m = _motion()
    assert SIX_AXES == ("longitudinal", "lateral", "heave", "roll", "pitch", "yaw")
    for six, three, hor in zip(m.six_axis(), (m.position, m.velocity, m.acceleration),
                               (m.horizontal_position, m.horizontal_velocity,
                                m.horizontal_acceleration)):
        assert six.shape == (m.n_samples, 6)
        np.testing.assert_array_equal(six, np.column_stack(
            [hor[:, 0], hor[:, 1], three[:, 0], three[:, 1], three[:, 2], hor[:, 2]]))


def test_shapes_and_finite_values_are_checked():
    m = _motion(20)
    bad = m.horizontal_velocity.copy()
    bad[4, 1] = np.nan
    with pytest.raises(InputError) as err:
        LowerFrameMotion(m.t, m.position, m.velocity, m.acceleration, "x",
                         horizontal_velocity=bad)
    assert str(err.value) == "LowerFrameMotion.horizontal_velocity[4, 1] = nan: a finite number"
    with pytest.raises(InputError, match=r"horizontal_position = \(20, 2\): an array of "
                                         r"shape \(20, 3\)"):
        LowerFrameMotion(m.t, m.position, m.velocity, m.acceleration, "x",
                         horizontal_position=np.zeros((20, 2)))
    with pytest.raises(InputError, match=r"LowerFrameMotion.acceleration = \(19, 3\)"):
        LowerFrameMotion(m.t, m.position, m.velocity, m.acceleration[1:], "x")
    inf = m.position.copy()
    inf[0, 0] = np.inf
    with pytest.raises(InputError, match=r"position\[0, 0\] = inf"):
        LowerFrameMotion(m.t, inf, m.velocity, m.acceleration, "x")


def test_segments_skip_the_finite_check_but_not_the_shapes():
    """A segment of a checked motion is not checked again (a preview asks one per outer
    step); a motion built with check_finite=False still has its shapes checked."""
    m = _motion(20)
    bad = m.position.copy()
    bad[3, 0] = np.nan
    unchecked = LowerFrameMotion(m.t, bad, m.velocity, m.acceleration, "x",
                                 check_finite=False)
    assert np.isnan(unchecked.segment(0, 5).position[3, 0])
    with pytest.raises(InputError, match="shape"):
        LowerFrameMotion(m.t, bad[1:], m.velocity, m.acceleration, "x", check_finite=False)
