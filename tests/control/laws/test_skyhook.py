"""The skyhook and hybrid skyhook-groundhook laws.

1. Their gains are the documented targets (skyhook damping ratio 0.7 at the 1 Hz
   centring frequency).
2. The compiled step equals a NumPy reference (the formulas of the module docstring and
   the least-norm allocation by ``numpy.linalg.pinv``) sample for sample on random
   estimates.
3. The heave transmissibility on the nonlinear 3-DOF model with ideal force actuators
   (the law sampled at 50 Hz, the true state as the estimate) against the analytic one of
   the linear one-mass plant: (d s + k) / (m s^2 + (c + d) s + k) in continuous time and
   exactly, with the 50 Hz zero-order hold, with python-control.
4. Each law on the default drive (cabin, forest, 60 s) with each estimator: bounded,
   strokes within +/-100 mm.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from activecab import excitation
from activecab.control.estimate import Est
from activecab.control.laws import get_law
from activecab.control.laws import skyhook as S
from activecab.excitation.signals import sine
from activecab.mechanics.frame import (Dist, State, cylinder_displacements,
                                       frame_derivatives, input_matrix, rk4_frame_step)
from activecab.mechanics.kinematics import stroke_rates
from activecab.params import default
from activecab.params.flat import mechanics_array
from activecab.simulation.cascade import Cascade, Settings


@pytest.fixture(scope="module")
def params():
    return default("cabin")


def test_the_gains_are_the_targets(params):
    g = S.gains(params)
    w = 2 * math.pi * 1.0
    assert g["heave"]["c_sky"] == pytest.approx(2 * 0.7 * w * 2000.0)   # 17.6 kN s/m
    assert g["heave"]["k_centring"] == pytest.approx(2000.0 * w**2)
    assert g["heave"]["d_centring"] == pytest.approx(2 * 0.1 * w * 2000.0)
    roll = g["roll"]
    inertia = float(params.inertia[0, 0])
    assert roll["k_centring"] + params.bushings.k_roll == pytest.approx(inertia * w**2)
    assert roll["tipping_stiffness"] == pytest.approx(9.81 * 875.0)   # 8.58 kN m/rad
    assert inertia * w**2 > 5 * roll["tipping_stiffness"]
    h = S.gains(params, alpha=0.8)["pitch"]
    assert h["c_sky"] + h["c_ground"] == pytest.approx(g["pitch"]["c_sky"])
    assert h["c_ground"] == pytest.approx(0.2 * g["pitch"]["c_sky"])
    # without feedback linearisation the centring spring takes the tipping stiffness on
    nofl = S.gains(params, feedback_linearisation=False)["roll"]
    assert nofl["k_centring"] == pytest.approx(roll["k_centring"] + roll["tipping_stiffness"])


def _reference(params, gains, est, fl=True):
    """The law in NumPy: per-axis terms, feedback linearisation, least-norm allocation."""
    x, y = params.geometry.joints()
    sd = est[Est.SD1:Est.SD1 + 4]
    theta_dot = (sd[0] + sd[1] - sd[2] - sd[3]) / (2 * (x[2] - x[0]))
    phi_dot = (sd[1] - sd[0] + sd[3] - sd[2]) / (2 * (y[1] - y[0]))
    z_dot = np.mean(sd) - np.mean(y) * phi_dot + np.mean(x) * theta_dot
    v = {"heave": est[Est.V_ABS], "roll": est[Est.R], "pitch": est[Est.P]}
    q = {"heave": est[Est.Z_REL], "roll": est[Est.PHI_D], "pitch": est[Est.THETA_D]}
    qd = {"heave": z_dot, "roll": phi_dot, "pitch": theta_dot}
    u = {a: -gains[a]["c_sky"] * v[a] + gains[a]["c_ground"] * (v[a] - qd[a])
         - gains[a]["k_centring"] * q[a] - gains[a]["d_centring"] * qd[a] for a in v}
    m, g, s = params.mass, params.environment.g, params.static_moment
    phi, theta, phi_d, theta_d = est[Est.PHI], est[Est.THETA], est[Est.PHI_D], est[Est.THETA_D]
    if fl:
        c = np.cos(phi_d) * np.cos(theta_d)
        uz = (u["heave"] + m * g * np.cos(phi) * np.cos(theta)
              - s * (est[Est.R]**2 + est[Est.P]**2)) / c
        uphi = u["roll"] - g * s * np.cos(theta) * np.sin(phi)
        utheta = u["pitch"] - g * s * np.sin(theta)
        a_eq = input_matrix(params, phi_d, theta_d)
    else:
        uz, uphi, utheta = u["heave"] + m * g, u["roll"], u["pitch"]
        a_eq = input_matrix(params)
    return np.linalg.pinv(a_eq) @ np.array([uz, uphi, utheta])


@pytest.mark.parametrize("name, fl", [("skyhook", True), ("hybrid", True), ("skyhook", False)])
def test_the_compiled_step_is_the_numpy_reference(params, name, fl, estimate_scale):
    law = get_law(name)
    built = law.build(params, Settings(feedback_linearisation=fl))
    gains = built.info["gains"]
    pm = mechanics_array(params)
    rng = np.random.default_rng(3)
    scale = estimate_scale
    forces = np.zeros(4)
    meas = np.zeros(1)
    for _ in range(200):
        est = rng.standard_normal(Est.SIZE) * scale
        law.reset(built.coef, built.state, meas, est, pm)
        law.step(built.coef, built.state, meas, est, pm, forces)
        ref = _reference(params, gains, est, fl)
        assert np.allclose(forces, ref, rtol=1e-9, atol=1e-6 * np.abs(ref).max())


def _sine_amplitude(t, x, f):
    basis = np.column_stack([np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t),
                             np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(basis, x, rcond=None)
    return math.hypot(coef[0], coef[1])


def _ideal_actuator_transmissibility(params, law, f, amplitude=0.01):
    """z_u / z_l of a heave sine: the 3-DOF model, ideal forces, law at the outer rate."""
    ts = params.control.outer_ts
    substeps = 10
    h = ts / substeps
    duration = max(8.0, 10.0 / f)
    motion = sine("heave", amplitude, f, duration, dt=h / 2)
    w = np.ascontiguousarray(motion.disturbance())
    pm = mechanics_array(params)
    built = law.build(params, Settings())
    n = (w.shape[0] - 1) // (2 * substeps)
    x = np.zeros(State.SIZE)
    F = np.zeros(4)
    z = np.zeros(4)
    dx = np.zeros(State.SIZE)
    work = np.zeros((5, State.SIZE))
    est = np.zeros(Est.SIZE)
    meas = np.zeros(1)
    t = np.zeros(n)
    z_u = np.zeros(n)
    for k in range(n):
        j = 2 * substeps * k
        wk = w[j]
        cylinder_displacements(x, wk, pm, z)
        frame_derivatives(x, F, wk, pm, dx)
        est[Est.V_ABS] = math.cos(x[State.PHI]) * math.cos(x[State.THETA]) * x[State.V_BZ]
        est[Est.PHI], est[Est.THETA] = x[State.PHI], x[State.THETA]
        est[Est.R], est[Est.P] = x[State.R], x[State.P]
        est[Est.Z_REL] = x[State.Z_E] - wk[Dist.Z_L]
        est[Est.PHI_D], est[Est.THETA_D] = x[State.PHI_D], x[State.THETA_D]
        est[Est.S1:Est.S1 + 4] = z
        stroke_rates(x[State.PHI_D], x[State.THETA_D], dx[State.Z_E] - wk[Dist.Z_L_DOT],
                     dx[State.PHI_D], dx[State.THETA_D], pm[11:15], pm[15:19],
                     est[Est.SD1:Est.SD1 + 4])
        if k == 0:
            law.reset(built.coef, built.state, meas, est, pm)
        law.step(built.coef, built.state, meas, est, pm, F)
        t[k], z_u[k] = k * ts, x[State.Z_E]
        for i in range(substeps):
            jj = j + 2 * i
            rk4_frame_step(x, F, w[jj], w[jj + 1], w[jj + 2], pm, h, work, x)
    late = t > duration - max(4.0, 4.0 / f)
    return _sine_amplitude(t[late], z_u[late], f) / amplitude, built.info["gains"]["heave"]


def _analytic(params, gains, f):
    """Continuous and sampled (50 Hz zero-order hold) |z_u / z_l| of the linear plant."""
    import control

    m, ts = params.mass, params.control.outer_ts
    c_s, c_g = gains["c_sky"], gains["c_ground"]
    k, d = gains["k_centring"], gains["d_centring"]
    s = 2j * np.pi * f
    continuous = abs(((c_g + d) * s + k) / (m * s**2 + (c_s + d) * s + k))
    # m z'' = F, F_k = -K [z_u, v_u]_k + (k z_l + (c_g + d) z_l')_k, the latter a sampled
    # sine: z_l' = s z_l at the samples
    plant = control.c2d(control.ss([[0, 1], [0, 0]], [[0], [1 / m]], [[1, 0]], [[0]]), ts)
    gain = np.array([[k, c_s + d]])
    loop = control.ss(plant.A - plant.B @ gain, plant.B, plant.C, plant.D, ts)
    sampled = abs(complex(loop(np.exp(s * ts)).squeeze()) * (k + (c_g + d) * s))
    return continuous, sampled


@pytest.mark.parametrize("name", ["skyhook", "hybrid"])
def test_the_heave_transmissibility_is_the_analytic_one(params, name):
    law = get_law(name)
    lines = []
    for f in (0.3, 0.7, 1.0, 1.5, 3.0, 6.0):
        measured, gains = _ideal_actuator_transmissibility(params, law, f)
        continuous, sampled = _analytic(params, gains, f)
        lines.append(f"{name} {f:4.1f} Hz: simulated {measured:.4f}, sampled linear "
                     f"{sampled:.4f}, continuous {continuous:.4f}")
        assert measured == pytest.approx(sampled, rel=0.005), lines[-1]
        assert measured == pytest.approx(continuous, rel=0.15), lines[-1]
        # the law's own prediction (zero-order hold as a factor) is the exact sampled one
        alpha = 1.0 if name == "skyhook" else params.control.hybrid_alpha
        assert abs(S.transmissibility(params, "heave", f, alpha)) == pytest.approx(
            sampled, rel=0.02), lines[-1]
    print("\n" + "\n".join(lines))
    if name == "skyhook":  # the skyhook shape: no resonance peak, isolation above sqrt(2) f_c
        assert max(_analytic(params, gains, f)[0] for f in np.linspace(0.1, 3, 60)) < 1.1


@pytest.mark.parametrize("name", ["skyhook", "hybrid"])
@pytest.mark.parametrize("estimator", ["complementary", "kalman"])
def test_each_law_runs_the_default_drive(params, name, estimator):
    motion = excitation.build(params, duration=60.0, seed=0)
    run = Cascade(params, motion, "active", law=name,
                  settings=Settings(estimator=estimator))
    ts = run.run().result()
    strokes = ts["x_cyl"] - 0.5 * params.geometry.stroke
    assert ts.attrs["law"] == name
    assert np.all(np.isfinite(strokes))
    assert np.max(np.abs(strokes)) < 0.1
    assert np.max(np.abs(ts["phi"])) < 0.2 and np.max(np.abs(ts["theta"])) < 0.2
