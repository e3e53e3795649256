"""The compiled dense linear algebra (:mod:`activecab.numerics.linalg`) against NumPy/LAPACK."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings, strategies as st

from activecab.numerics.linalg import invert, lu_factor, lu_solve, matvec
from activecab.numerics.ros2 import GAMMA, iteration_matrix, ros2_first, ros2_second


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31), n=st.integers(1, 30))
def test_the_inverse_is_lapacks(seed, n):
    """Random matrices whose leading entries are small, so that pivoting is needed."""
    rng = np.random.default_rng(seed)
    a = rng.standard_normal((n, n)) + 0.1 * np.eye(n)
    a[np.arange(n), np.arange(n)] *= 1e-3
    w = a.copy()
    invert(w, np.zeros(n), n)
    ref = np.linalg.inv(a)
    cond = np.linalg.cond(a)
    assert np.max(np.abs(w - ref)) <= 1e-13 * cond * np.max(np.abs(ref))
    out = np.empty(n)
    x = rng.standard_normal(n)
    matvec(w, x, out, n)
    np.testing.assert_allclose(out, np.linalg.solve(a, x), rtol=0,
                               atol=1e-12 * cond * np.abs(ref).max() * np.abs(x).max())
    lu, piv, b = a.copy(), np.zeros(n), x.copy()
    lu_factor(lu, piv, n)
    lu_solve(lu, piv, b, n)
    np.testing.assert_allclose(b, out, rtol=0, atol=1e-12 * cond * np.abs(out).max())


def test_a_ros2_step_on_a_stiff_linear_system_is_the_closed_form_one():
    """y' = A y, A stiff (eigenvalues -1 to -1e6): one step is the rational function
    y1 = y + h (3 k1 + k2) / 2 with W k1 = A y, W k2 = A (y + h k1) - 2 k1, W = I - g h A."""
    rng = np.random.default_rng(7)
    n = 24
    q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    a = q @ np.diag(-np.logspace(0, 6, n)) @ q.T
    y0 = rng.standard_normal(n)
    h = 1e-3
    mat, piv = np.empty((n, n)), np.zeros(n)
    iteration_matrix(a, h, mat, piv, n)
    y, k1, k2, yt, d = y0.copy(), np.empty(n), np.empty(n), np.empty(n), np.zeros(n)
    ros2_first(mat, piv, a @ y, d, h, y, k1, yt, n)
    ros2_second(mat, piv, a @ yt, k1, d, h, y, k2, n)
    w = np.eye(n) - GAMMA * h * a
    r1 = np.linalg.solve(w, a @ y0)
    r2 = np.linalg.solve(w, a @ (y0 + h * r1) - 2 * r1)
    np.testing.assert_allclose(y, y0 + h * (1.5 * r1 + 0.5 * r2), rtol=1e-9, atol=1e-12)
