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


def test_horizontal_at_settles_like_the_lower_frame_and_interpolates():
    """horizontal_at: at rest at the start of settling, rates ramping linearly to the
    first rates, positions the integral of the rates meeting the first sample at t = 0,
    the acceleration the ramp's slope; from t = 0 the samples interpolated, the last held; and
    the same ramp on the heave, roll and pitch as lower_frame_at's."""
    from activecab.excitation.motion import horizontal_at, lower_frame_at

    m = _motion()
    hp, hv, ha = m.horizontal_position, m.horizontal_velocity, m.horizontal_acceleration
    t_settle = 2.0
    t = np.linspace(-t_settle, 0.0, 20001)
    out = [horizontal_at(ti, t_settle, hp, hv, ha, m.dt, 0) for ti in t]
    pos, vel, acc = (np.array([o[k] for o in out]) for k in range(3))
    assert np.all(vel[t <= -1.0] == 0.0) and np.all(acc[t < -1.0] == 0.0)
    assert np.allclose(pos[-1], hp[0], rtol=0, atol=1e-15)
    assert np.allclose(vel[-1], hv[0], rtol=0, atol=1e-15)
    integral = np.concatenate([np.zeros((1, 3)), np.cumsum(
        0.5 * (vel[1:] + vel[:-1]) * np.diff(t)[:, None], axis=0)])
    assert np.allclose(pos - pos[0], integral, atol=1e-9)
    assert np.allclose(acc[(t > -1.0) & (t < 0.0)], hv[0] / 1.0)
    assert np.array_equal(acc[-1], ha[0])           # at t = 0 the first sample
    # the three axes of lower_frame_at on the same ramp: its position at -t_settle
    w_grid = np.ascontiguousarray(m.disturbance())
    w = np.empty(w_grid.shape[1])
    lower_frame_at(-0.3, t_settle, w_grid, m.acceleration[:, 0].copy(), m.dt, 0, w)
    p3, v3, _ = horizontal_at(-0.3, t_settle, m.position, m.velocity, m.acceleration,
                              m.dt, 0)
    assert np.allclose(p3, w[0:6:2], atol=1e-15) and np.allclose(v3, w[1:6:2], atol=1e-15)
    # between samples, in a segment that starts at sample 10: the same interpolation as
    # lower_frame_at's on the three other axes (Hermite positions and rates)
    seg = m.segment(10, 20)
    p, v, a = horizontal_at(0.1234, t_settle, seg.horizontal_position,
                            seg.horizontal_velocity, seg.horizontal_acceleration, m.dt, 10)
    grid = np.zeros((seg.t.size, w_grid.shape[1]))
    grid[:, 0:6:2], grid[:, 1:6:2] = seg.horizontal_position, seg.horizontal_velocity
    lower_frame_at(0.1234, t_settle, grid, seg.horizontal_acceleration[:, 0].copy(),
                   m.dt, 10, w)
    assert np.allclose(p, w[0:6:2], rtol=0, atol=1e-14)
    assert np.allclose(v, w[1:6:2], rtol=0, atol=1e-12)
    assert np.allclose(a, ha[12] + 0.34 * (ha[13] - ha[12]))
    p, v, a = horizontal_at(0.12, t_settle, hp, hv, ha, m.dt, 0)   # on a sample
    assert np.allclose(p, hp[12], atol=1e-15) and np.allclose(v, hv[12], atol=1e-13)
    p, v, a = horizontal_at(5.0, t_settle, hp, hv, ha, m.dt, 0)
    assert np.array_equal(p, hp[-1]) and np.array_equal(v, hv[-1])
