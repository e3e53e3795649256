"""The LQG law and its design model.

1. The weighting filters of the design model are ISO 2631-1's (without the 100 Hz band
   limit): their response equals :func:`activecab.comfort.iso2631.analog_response`
   divided by the band-limiting low-pass.
2. The gains are those of an independent Riccati solution (SciPy's DARE).
3. The closed loop on the sampled model is stable with the margins the design reports
   (the loop gain scaled by the reported gain margin's bounds stays stable inside them).
4. The compiled step equals the NumPy reference sample for sample (model states carried).
5. The linear transmissibility prediction equals a time-domain run of the continuous
   plant with the sampled law (exact hold, fine steps) for a lower-frame sine.
6. On the default drive the law runs bounded, strokes within the limit, and with both
   estimators its seat A(8) is below the thesis law's.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm, solve_discrete_are

from activecab import excitation
from activecab.comfort.iso2631 import analog_response, analog_sections
from activecab.control.axis_model import axis_model, weighting_ss
from activecab.control.estimate import Est
from activecab.control.laws import get_law
from activecab.control.laws import lqg as L
from activecab.params import default
from activecab.params.flat import mechanics_array
from activecab.simulation.cascade import Cascade, Settings
from activecab.simulation.summary import summarize


@pytest.fixture(scope="module")
def params():
    return default("cabin")


@pytest.fixture(scope="module")
def lq(params):
    return L.design(params)


@pytest.mark.parametrize("name", ["Wk", "Wd"])
def test_the_weighting_filters_are_the_standards(name):
    A, B, C, D = weighting_ss(name)
    f = np.array([0.1, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5])
    s = 2j * np.pi * f
    h = np.array([(C @ np.linalg.solve(si * np.eye(A.shape[0]) - A, B) + D)[0, 0] for si in s])
    b, a = analog_sections(name)[1]
    band = np.polyval(b, s) / np.polyval(a, s)
    assert np.allclose(h * band, analog_response(name, f), rtol=1e-9)


def test_the_gains_solve_the_riccati_equation(lq):
    for axis, g in lq.axes.items():
        P = solve_discrete_are(g.A, g.B, g.Q, g.R)
        K = np.linalg.solve(g.R + g.B.T @ P @ g.B, g.B.T @ P @ g.A).ravel()
        assert np.allclose(g.K, K, rtol=1e-6, atol=1e-9 * np.abs(K).max()), axis


def test_the_closed_loop_is_stable_with_its_margins(lq):
    for axis, g in lq.axes.items():
        m = g.margins
        assert m["max_pole_abs"] < 1.0, axis
        assert m["phase_margin_deg"] > 20.0, (axis, m)
        # the actuators' gain scaled inside the reported gain margin: stable; beyond it
        # (by 10 %): unstable, so the margin is the loop's
        up = 10 ** (m["gain_margin_db"] / 20)
        assert np.abs(L.closed_loop_poles(g, 0.97 * up)).max() < 1.0, (axis, m)
        assert np.abs(L.closed_loop_poles(g, 1.1 * up)).max() > 1.0, (axis, m)
        assert np.abs(L.closed_loop_poles(g, 0.5)).max() < 1.0, axis
        # on the nominal model the law's model states track the plant's: the closed loop
        # is the LQ one, A - B K, plus the law's model error dynamics (A_ii)
        nominal = np.sort_complex(np.linalg.eigvals(g.A - g.B @ g.K[None, :]))
        poles = L.closed_loop_poles(g)
        for p in nominal:
            assert np.min(np.abs(poles - p)) < 1e-6 * max(1.0, abs(p)), (axis, p)


def test_the_compiled_step_is_the_numpy_reference(params, lq, estimate_scale):
    law = get_law("lqg")
    built = law.build(params, Settings())
    pm = mechanics_array(params)
    rng = np.random.default_rng(5)
    scale = estimate_scale
    meas = np.zeros(1)
    forces = np.zeros(4)
    ms = np.zeros((3, 4))
    x = {a: np.zeros(g.model.n) for a, g in lq.axes.items()}
    est = np.zeros(Est.SIZE)
    law.reset(built.coef, built.state, meas, est, pm)
    for _ in range(300):
        est = rng.standard_normal(Est.SIZE) * scale
        law.step(built.coef, built.state, meas, est, pm, forces)
        L.measured_states(est, pm, ms)
        u = L.reference_step(lq, x, ms)
        for i, axis in enumerate(lq.axes):
            n = lq.axes[axis].model.n
            got = built.state[i * L.NMAX:i * L.NMAX + n]
            assert np.allclose(got, x[axis], rtol=1e-12, atol=1e-12 * (1 + np.abs(x[axis]).max()))
        # the forces are the allocation of U: the reference's U recovered from them
        from activecab.mechanics.frame import input_matrix
        a_eq = input_matrix(params, est[Est.PHI_D], est[Est.THETA_D])
        wrench = a_eq @ forces
        m, g, s = params.mass, params.environment.g, params.static_moment
        c = math.cos(est[Est.PHI_D]) * math.cos(est[Est.THETA_D])
        uz = wrench[0] * c - m * g * math.cos(est[Est.PHI]) * math.cos(est[Est.THETA]) + s * (
            est[Est.R]**2 + est[Est.P]**2)
        uphi = wrench[1] + g * s * math.cos(est[Est.THETA]) * math.sin(est[Est.PHI])
        utheta = wrench[2] + g * s * math.sin(est[Est.THETA])
        assert np.allclose([uz, uphi, utheta], u, rtol=1e-8, atol=1e-6 * np.abs(u).max())


def _time_domain(params, g, f, periods=12, settle=8, sub=40):
    """|T| of the continuous plant with the sampled law in time for q_l = sin(w t)."""
    m = g.model
    n, n_m, n_f = m.n, m.n_measured, m.n_force
    rot = m.axis != "heave"
    plant = [0, 1] + list(range(n_m, n_m + n_f))
    Ap = m.A[np.ix_(plant, plant)]
    Bp = m.B[plant, :]
    Ed = m.A[np.ix_(plant, [n_m - 1])]
    npl = len(plant)
    h = m.ts / sub
    big = np.zeros((npl + 2, npl + 2))
    big[:npl, :npl] = Ap * h
    big[:npl, npl:npl + 1] = Bp * h
    big[:npl, npl + 1:] = Ed * h
    e = expm(big)
    Phi, Gu, Gd = e[:npl, :npl], e[:npl, npl], e[:npl, npl + 1]
    w = 2 * math.pi * f
    steps = int(math.ceil((periods + settle) / f / m.ts))
    p = np.zeros(npl)
    x = np.zeros(n)
    t_out, q_out = [], []
    for k in range(steps):
        t = k * m.ts
        ql, vl = math.sin(w * t), w * math.cos(w * t)
        xm = [p[0], p[1]] + ([ql] if rot else []) + [vl]
        x[:n_m] = xm
        u = -float(g.K @ x)
        nxt = g.A @ x + g.B[:, 0] * u
        x[n_m:] = nxt[n_m:]
        if t >= settle / f:
            t_out.append(t)
            q_out.append(p[0] + ql)
        for j in range(sub):   # v_l at the step's midpoint: second order in h
            p = Phi @ p + Gu * u + Gd * w * math.cos(w * (t + (j + 0.5) * h))
    t_out, q_out = np.array(t_out), np.array(q_out)
    basis = np.column_stack([np.sin(w * t_out), np.cos(w * t_out), np.ones_like(t_out)])
    c = np.linalg.lstsq(basis, q_out, rcond=None)[0]
    return math.hypot(c[0], c[1])


@pytest.mark.parametrize("axis", ["heave", "roll", "pitch"])
def test_the_transmissibility_prediction_is_the_sampled_loop(params, lq, axis):
    for f in (0.5, 2.0, 5.0):
        predicted = abs(L.transmissibility(params, axis, f, lq, plant="model"))
        simulated = _time_domain(params, lq.axes[axis], f)
        # the prediction neglects the images of the 50 Hz hold: small below 5 Hz
        assert predicted == pytest.approx(simulated, rel=0.03, abs=2e-3), (axis, f)


def test_the_design_model_is_the_documented_one(params):
    m = axis_model(params, "roll")
    assert m.states[:4] == ("q_r", "v_u", "q_l", "v_l")
    # static: a constant actuated torque T holds q_r = T / k_b (lower frame at rest)
    A, B = m.A, m.B
    iu = m.n_measured + m.n_force - 1
    keep = [0, 1] + list(range(m.n_measured, m.n_measured + m.n_force))
    Ap, Bp = A[np.ix_(keep, keep)], B[keep, 0]
    x_ss = np.linalg.solve(Ap, -Bp * 1000.0)
    assert x_ss[0] == pytest.approx(1000.0 / params.bushings.k_roll)
    assert iu == keep[-1]


@pytest.mark.parametrize("estimator", ["complementary", "kalman"])
def test_the_law_beats_the_thesis_law_on_the_default_drive(params, estimator):
    motion = excitation.build(params, duration=60.0, seed=0)
    a8 = {}
    for law in ("lqg", "thesis"):
        run = Cascade(params, motion, "active", seed=0,
                      settings=Settings(estimator=estimator), law=law)
        s = summarize(run.run().result(), params, "active")
        assert math.isfinite(s["comfort"]["a8"])
        a8[law] = s["comfort"]["a8"]
        if law == "lqg":
            assert s["stroke"]["within_limit"]
    assert a8["lqg"] < 0.9 * a8["thesis"], a8


def test_the_cascade_prediction_is_the_sine_tests_below_5_hz(params, lq):
    """On the force loop's plant (oil column, valve, IMC) the prediction follows the
    nonlinear cascade's sine tests (sensors and estimator included) to 20 % up to 5 Hz,
    where the design model's does not (it has no oil column)."""
    from activecab.studies.sine_transmissibility import sine_transmissibility

    freqs = [1.0, 2.0, 5.0]
    simulated = {}
    for axis in ("heave", "roll", "pitch"):
        predicted = np.abs(L.transmissibility(params, axis, np.array(freqs), lq))
        simulated[axis] = np.abs(sine_transmissibility(params, axis, freqs, law="lqg"))
        assert np.allclose(predicted, simulated[axis], rtol=0.2), (axis, predicted,
                                                                   simulated[axis])
    model = abs(L.transmissibility(params, "heave", 5.0, lq, plant="model"))
    assert model < 0.2 * simulated["heave"][-1]
