"""The Kalman estimator: its gain, its consistency on its design model, and on the drive.

1. The steady-state gain of python-control's ``dlqe`` against SciPy's
   ``solve_discrete_are``.
2. On the design model itself (simulated with NumPy noise of the design's covariances),
   the compiled filter's error covariance is the one it predicts (a-posteriori P).
3. On the default drive (cabin, forest, 60 s, seed 0, the thesis' law) the r.m.s. error
   of every entry of the estimate beside the complementary filter's; printed
   (``pytest -s``). Measured: the absolute heave velocity 46.9 % of its r.m.s. (the
   complementary filter 53.1 %), 5.8 % above 0.5 Hz (22.6 %), the stroke velocities
   3.9 % (25.1 %), roll 1.3 % (2.6 %), pitch 1.0 % (1.1 %); the rest (rates, strokes,
   forces: the same readings) equal within the trajectories' difference.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import solve_discrete_are
from scipy.signal import butter, sosfiltfilt

from activecab import excitation
from activecab.control.estimators import get_estimator
from activecab.control.estimators import kalman as K
from activecab.params import default
from activecab.simulation.cascade import Cascade, Settings


def _rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


@pytest.mark.parametrize("enabled", [True, False])
def test_the_gain_is_the_riccati_equations(enabled):
    params = default("cabin")
    if not enabled:
        params = params.model_copy(update={"sensors": params.sensors.model_copy(
            update={"enabled": False})})
    d = K.design(params)
    P = solve_discrete_are(d.A.T, d.C.T, d.G @ d.Q @ d.G.T, d.R)
    assert np.allclose(d.P, P, rtol=1e-6, atol=1e-14 * np.abs(P).max())
    S = d.C @ P @ d.C.T + d.R
    assert np.allclose(d.L, d.A @ P @ d.C.T @ np.linalg.inv(S), rtol=1e-6, atol=1e-12)
    assert np.allclose(d.K, P @ d.C.T @ np.linalg.inv(S), rtol=1e-6, atol=1e-12)
    assert np.all(np.abs(np.linalg.eigvals(d.A - d.L @ d.C)) < 1.0)  # a stable filter
    c, _ = K.build(params, Settings())
    assert np.array_equal(c[K.Coef.K:K.Coef.K + K.NX * K.NY], d.K.ravel())


def test_the_error_on_the_design_model_is_the_predicted_covariance():
    """Design model with zero-order-hold inputs (``input="previous"``): exact by design."""
    params = default("cabin")
    tuning = K.KalmanTuning(input="previous")
    d = K.design(params, tuning)
    c, _ = K.build(params, Settings(), tuning)
    rng = np.random.default_rng(7)
    n, skip = 40000, 500
    t = np.arange(n) * d.ts
    u_true = np.column_stack([np.sin(2 * np.pi * 1.3 * t), 0.5 * np.sin(2 * np.pi * 0.7 * t),
                              0.1 * np.cos(2 * np.pi * 0.9 * t), 0.05 * np.sin(t)])
    w = rng.multivariate_normal(np.zeros(d.Q.shape[0]), d.Q, size=n)
    v = rng.multivariate_normal(np.zeros(d.R.shape[0]), d.R, size=n)
    n_in = K.NU
    x = np.zeros(K.NX)
    x_hat = np.zeros(K.NX)
    xp = np.zeros(K.NX)
    err = np.zeros((n, K.NX))
    for k in range(1, n):
        # truth: the known inputs and the lower frame's angular accelerations; the filter
        # gets the inputs with their noise (the first four noise columns)
        x = d.A @ x + d.B @ u_true[k - 1] + d.G[:, n_in:] @ w[k - 1, n_in:]
        u_meas = u_true[k - 1] - w[k - 1, :n_in]
        y = d.C @ x + v[k]
        K.filter_update(c, x_hat, u_meas, y, xp)
        err[k] = x_hat - x
    emp = np.cov(err[skip:].T)
    ratio = np.diag(emp) / np.diag(d.P_post)
    assert np.all((ratio > 1 / 1.5) & (ratio < 1.5)), ratio
    # the whole matrix too: the normalised error's covariance near the identity
    L = np.linalg.cholesky(d.P_post)
    white = np.linalg.solve(L, err[skip:].T)
    assert np.abs(np.cov(white) - np.eye(K.NX)).max() < 0.2


def errors(params, ts) -> dict:
    """R.m.s. error and error over the signal's r.m.s. (about its mean) of each estimate."""
    k = np.round(ts.t / params.control.outer_ts, 6)
    at = (k == np.round(k)) & (ts.t > 5.0)
    hy = params.hydraulics
    v_true = np.cos(ts["phi"]) * np.cos(ts["theta"]) * ts["v_bz"]
    truth = {
        "v_abs": v_true, "phi": ts["phi"], "theta": ts["theta"], "r": ts["r"], "p": ts["p"],
        "z_rel": ts["z_e"] - ts["z_l"], "phi_d": ts["phi_delta"],
        "theta_d": ts["theta_delta"], "a_lower": ts["z_l_ddot"],
        "s": ts["x_cyl"] - 0.5 * params.geometry.stroke,
        "sd": np.gradient(ts["x_cyl"], ts.t, axis=0),
        "f": hy.A_A * ts["p_a"] - hy.A_B * ts["p_b"]}
    out = {}
    for name, true in truth.items():
        e, tr = ts[f"est_{name}"][at] - true[at], true[at]
        out[name] = (_rms(e), _rms(e) / _rms(tr - np.mean(tr, axis=0)))
    hp = butter(2, 0.5, "highpass", fs=1.0 / (ts.t[1] - ts.t[0]), output="sos")
    a, b = (sosfiltfilt(hp, x)[at] for x in (ts["est_v_abs"], v_true))
    out["v_abs > 0.5 Hz"] = (_rms(a - b), _rms(a - b) / _rms(b))
    return out


@pytest.fixture(scope="module")
def both_on_the_default_drive():
    params = default("cabin")
    motion = excitation.build(params, duration=60.0, seed=0)
    out = {}
    for name in ("complementary", "kalman"):
        run = Cascade(params, motion, "active",
                      settings=Settings(log_estimate=True, estimator=name))
        ts = run.run().result()
        assert ts.attrs.get("estimator", name) == name
        out[name] = errors(params, ts)
    return out


def test_the_kalman_filter_beats_the_complementary_one(both_on_the_default_drive):
    e = both_on_the_default_drive
    lines = [f"{'estimate':16s} {'complementary':>24s} {'kalman':>24s}"]
    for name in e["kalman"]:
        (ca, cr), (ka, kr) = e["complementary"][name], e["kalman"][name]
        lines.append(f"{name:16s} {ca:14.4g} ({100 * cr:5.1f} %) {ka:14.4g} ({100 * kr:5.1f} %)")
    print("\n" + "\n".join(lines))
    for name in ("v_abs", "v_abs > 0.5 Hz", "sd"):
        assert e["kalman"][name][0] < e["complementary"][name][0], name
    assert e["kalman"]["sd"][1] < 0.08 and e["kalman"]["v_abs > 0.5 Hz"][1] < 0.1
    for name in ("phi", "theta", "z_rel", "phi_d", "theta_d"):  # no worse elsewhere
        assert e["kalman"][name][0] < 1.1 * e["complementary"][name][0], name


def test_it_is_selected_by_name():
    assert get_estimator("kalman") is K.ESTIMATOR
