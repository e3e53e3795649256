"""The compiled loop: its grouped Jacobian, and the lower frame it is driven by."""

import numpy as np
import pytest

from activecab.mechanics.frame import Dist
from activecab.params import default
from activecab.params.flat import cylinder_array, hydraulics_array, mechanics_array
from activecab.simulation.kernel import _jacobian
from activecab.simulation.plant import Aux, Plant, plant_derivatives


def test_grouped_jacobian_equals_the_full_one():
    p = default("cabin")
    pm, pc, ph = mechanics_array(p), cylinder_array(p), hydraulics_array(p)
    pb = np.zeros(16)
    pb[0], pb[1] = p.hydraulics.stop_stiffness, p.hydraulics.stop_damping
    rng = np.random.default_rng(3)
    y = np.zeros(Plant.SIZE)
    y[:8] = rng.normal(scale=[0.01, 0.05, 0.02, 0.1, 0.02, 0.1, 0.02, 0.02])
    y[Plant.CYL:] = rng.uniform(20e5, 200e5, 8)
    xv = rng.uniform(-4e-3, 4e-3, 4)
    w = rng.normal(scale=0.01, size=Dist.SIZE)
    f0, aux = np.empty(Plant.SIZE), np.empty((Aux.SIZE, 4))
    plant_derivatives(y, xv, w, 0, pm, pc, ph, pb, f0, aux)
    forces = aux[Aux.FORCE].copy()
    jac = np.empty((Plant.SIZE, Plant.SIZE))
    jw = np.empty((Plant.SIZE, Dist.SIZE))
    _jacobian(y, xv, w, 0, pm, pc, ph, pb, f0, forces, np.empty(Plant.SIZE),
              np.empty(Plant.SIZE), np.empty((Aux.SIZE, 4)), np.empty(4), np.empty(8), jac,
              np.empty(Dist.SIZE), jw)
    full = np.empty_like(jac)
    ft = np.empty(Plant.SIZE)
    for j in range(Plant.SIZE):
        eps = 1e-7 * max(abs(y[j]), 1e-2 if j < 8 else 1e7)
        yt = y.copy()
        yt[j] += eps
        plant_derivatives(yt, xv, w, 0, pm, pc, ph, pb, ft, aux)
        full[:, j] = (ft - f0) / eps
    scale = np.abs(full).max(axis=1, keepdims=True) + 1e-12
    assert np.all(np.abs(jac - full) <= 1e-4 * scale + 1e-9)
    # the disturbance columns against central differences
    full_w = np.empty_like(jw)
    fp, fm = np.empty(Plant.SIZE), np.empty(Plant.SIZE)
    for j in range(Dist.SIZE):
        wp, wm = w.copy(), w.copy()
        wp[j] += 1e-6
        wm[j] -= 1e-6
        plant_derivatives(y, xv, wp, 0, pm, pc, ph, pb, fp, aux)
        plant_derivatives(y, xv, wm, 0, pm, pc, ph, pb, fm, aux)
        full_w[:, j] = (fp - fm) / 2e-6
    scale = np.abs(full_w).max(axis=1, keepdims=True) + 1e-12
    assert np.all(np.abs(jw - full_w) <= 1e-4 * scale + 1e-9)


def test_settling_ramps_the_lower_frame_into_its_first_motion():
    """At rest at the start of settling, then rates ramping linearly to the motion's first
    rates; positions are the integral of the rates and meet the first sample at t = 0; the
    horizontal accelerations ramp likewise."""
    from activecab.excitation.motion import lower_frame_at

    w_grid = np.array([[0.01, 0.15, 0.002, -0.03, -0.001, 0.02, 0.4, -0.7],
                       [0.01015, 0.16, 0.00197, -0.031, -0.00098, 0.021, 0.41, -0.69]])
    a_grid = np.array([0.5, 0.6])
    t_settle, dt = 2.0, 1e-3
    t = np.linspace(-t_settle, 0.0, 20001)
    w = np.empty((t.size, Dist.SIZE))
    a = np.empty(t.size)
    for i, ti in enumerate(t):
        a[i] = lower_frame_at(ti, t_settle, w_grid, a_grid, dt, 0, w[i])
    assert np.all(w[t <= -1.0][:, 1:Dist.A_X:2] == 0.0) and np.all(a[t < -1.0] == 0.0)
    assert np.all(w[t <= -1.0][:, Dist.A_X:] == 0.0)
    ramp = np.clip(1.0 + t / 1.0, 0.0, 1.0)[:, None]
    assert np.allclose(w[:, Dist.A_X:], ramp * w_grid[0, Dist.A_X:], rtol=0, atol=1e-15)
    assert np.allclose(w[-1], w_grid[0], rtol=0, atol=1e-15)
    for j in range(0, 6, 2):  # position = integral of rate
        integral = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:, j + 1] + w[:-1, j + 1])
                                                    * np.diff(t))])
        assert np.allclose(w[:, j] - w[0, j], integral, atol=1e-9)
    assert np.allclose(a[t > -1.0], 0.15 / 1.0)  # the heave rate's ramp
    after = np.empty(Dist.SIZE)
    lower_frame_at(1e-9, t_settle, w_grid, a_grid, dt, 0, after)
    assert np.allclose(after, w_grid[0], atol=1e-6)


def test_the_lower_frame_between_samples_is_the_hermite_cubic_of_its_samples():
    """From t = 0 on, each axis between two samples is the cubic through their positions
    and rates: exact for a cubic motion, the rate the position's own derivative. (The
    linear interpolation it replaced gave the position a kink at every sample, a base
    acceleration of impulses; it is off here by up to x'' dt^2 / 8.)"""
    from activecab.excitation.motion import lower_frame_at

    dt = 1e-3
    tg = np.arange(6) * dt
    coef = [(0.01, 0.2, -3.0, 400.0), (0.002, -0.05, 8.0, -900.0), (-0.001, 0.03, 5.0, 700.0)]
    w_grid = np.empty((tg.size, Dist.SIZE))
    for j, (a, b, c, d) in enumerate(coef):
        w_grid[:, 2 * j] = a + b * tg + c * tg**2 + d * tg**3
        w_grid[:, 2 * j + 1] = b + 2 * c * tg + 3 * d * tg**2
    w_grid[:, Dist.A_X], w_grid[:, Dist.A_Y] = 0.3 + 50 * tg, -0.2 - 80 * tg  # linear
    a_grid = np.zeros(tg.size)
    w = np.empty(Dist.SIZE)
    for t in np.linspace(0.0, tg[-1], 137)[1:-1]:
        lower_frame_at(t, 1.0, w_grid, a_grid, dt, 0, w)
        for j, (a, b, c, d) in enumerate(coef):
            assert w[2 * j] == pytest.approx(a + b * t + c * t**2 + d * t**3, abs=1e-15)
            assert w[2 * j + 1] == pytest.approx(b + 2 * c * t + 3 * d * t**2, abs=1e-12)
        assert w[Dist.A_X:] == pytest.approx([0.3 + 50 * t, -0.2 - 80 * t], abs=1e-12)
    with pytest.raises(ValueError, match="disturbance"):  # a grid of the old six columns
        lower_frame_at(0.002, 1.0, w_grid[:, :6].copy(), a_grid, dt, 0, w)
