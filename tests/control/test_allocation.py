"""Control allocation (thesis 4.1): A_eq F = v, agreement of the methods with a QP
reference, and the constrained allocation's bounds and priorities."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from activecab.control import allocation as al
from activecab.errors import InputError
from activecab.params import default, from_mapping
from activecab.params.flat import mechanics_array

CABIN = default("cabin")
# an off-centre CG: l_w1 != l_w2, l_l1 != l_l2
SKEW = from_mapping({"base": "cabin", "geometry": {"l_w1": 0.40, "l_w2": 0.56,
                                                   "l_l1": 1.10, "l_l2": 0.81}})

demand = st.tuples(st.floats(-4e4, 4e4), st.floats(-8e3, 8e3), st.floats(-8e3, 8e3))
angle = st.floats(-0.25, 0.25)


def test_a_eq_matches_eq_4_3():
    g = SKEW.geometry
    phi, theta = 0.1, -0.05
    c = np.cos(phi) * np.cos(theta)
    expected = np.array([[1, 1, 1, 1],
                         [-g.l_w1 * c, g.l_w2 * c, -g.l_w1 * c, g.l_w2 * c],
                         [g.l_l1 * c, g.l_l1 * c, -g.l_l2 * c, -g.l_l2 * c]])
    np.testing.assert_allclose(al.a_eq(SKEW, phi, theta), expected, rtol=0, atol=1e-15)
    # D = (1, -1, -1, 1) spans the null space for any geometry (4.6-4.8)
    np.testing.assert_allclose(al.a_eq(SKEW, phi, theta) @ al.NULL_DIRECTION, 0, atol=1e-15)


@given(demand, angle, angle, st.sampled_from([CABIN, SKEW]))
def test_methods_agree_with_qp_reference(v, phi, theta, params):
    v = np.array(v)
    ref = al.allocate(v, phi, theta, params, method="qp")
    p = mechanics_array(params)
    out = np.empty(4)
    al.closed_form_kernel(v[0], v[1], v[2], phi, theta, p, out)
    A = al.a_eq(params, phi, theta)
    scale = 1.0 + np.abs(v).max()
    for F in (al.allocate(v, phi, theta, params, "closed_form"),
              al.allocate(v, phi, theta, params, "pinv"),
              al.allocate(v, phi, theta, params, "constrained"), out):
        np.testing.assert_allclose(A @ F, v, atol=1e-9 * scale)
        np.testing.assert_allclose(F, ref, atol=1e-7 * scale)
    # least norm: orthogonal to the null direction
    assert abs(out @ al.NULL_DIRECTION) <= 1e-9 * scale


def test_closed_form_coefficients_fix_the_print():
    """As printed (a32 in c1, c7) the coefficients are singular; derived, they match pinv."""
    a = al.a_eq(CABIN)
    a21, a22, a31, a32 = a[1, 0], a[1, 1], a[2, 0], a[2, 1]
    assert a31 == a32
    printed_c1 = -a21 * a32 + a22 * a32 - a31 * a22 + a31 * a21
    assert printed_c1 == 0.0  # the print's c1 (and c7's denominator -a32 + a31) vanish
    c = al.closed_form_coefficients(SKEW, 0.1, 0.05)
    M = np.linalg.pinv(al.a_eq(SKEW, 0.1, 0.05))
    k = 1 / (4 * c[0])
    np.testing.assert_allclose(M[:, 0], [-c[1] * k, c[2] * k, c[3] * k, c[4] * k], rtol=1e-12)
    np.testing.assert_allclose(M[:, 1], [c[5], -c[5], c[5], -c[5]], rtol=1e-12)  # 4.10
    np.testing.assert_allclose(M[:, 2], [c[6], c[6], -c[6], -c[6]], rtol=1e-12)


def test_weighted_pinv_minimises_its_objective():
    W = np.diag([1.0, 2.0, 4.0, 8.0])
    v = np.array([8000.0, 1500.0, -700.0])
    F = al.pinv(v, 0.05, 0.02, SKEW, W)
    ref = al.qp(v, 0.05, 0.02, SKEW, W=W)
    np.testing.assert_allclose(F, ref, rtol=1e-8)
    # the printed form W B^T (B W B^T)^-1 v minimises F^T W^-1 F instead
    A = al.a_eq(SKEW, 0.05, 0.02)
    printed = W @ A.T @ np.linalg.solve(A @ W @ A.T, v)
    assert printed @ W @ printed > F @ W @ F


def test_force_bounds_from_pressures_and_areas():
    h = CABIN.hydraulics
    lo, hi = al.force_bounds(CABIN)
    assert hi[0] == pytest.approx(h.P_s * h.A_A - h.P_t * h.A_B)
    assert lo[0] == pytest.approx(h.P_t * h.A_A - h.P_s * h.A_B)
    lo2, hi2 = al.force_bounds(CABIN, margin=0.1)
    assert hi2[0] == pytest.approx(hi[0] - 0.1 * (hi[0] - lo[0]))
    assert lo2[0] == pytest.approx(lo[0] + 0.1 * (hi[0] - lo[0]))


@given(demand, angle, angle)
def test_constrained_respects_bounds_and_keeps_feasible_optimum(v, phi, theta):
    v = np.array(v) * 3.0  # some of these saturate
    lo, hi = np.full(4, -12000.0), np.full(4, 15000.0)
    r = al.allocate_constrained(v, phi, theta, CABIN, f_min=lo, f_max=hi)
    assert np.all(r.forces >= lo - 1e-6) and np.all(r.forces <= hi + 1e-6)
    free = al.pinv(v, phi, theta, CABIN)
    if np.all(free >= lo) and np.all(free <= hi):
        np.testing.assert_allclose(r.forces, free, atol=1e-9 * (1 + np.abs(v).max()))
        assert r.feasible and not r.active_lower.any() and not r.active_upper.any()
    else:
        assert r.active_lower.any() or r.active_upper.any()


@pytest.mark.parametrize("mode", ["lexicographic", "weighted"])
def test_saturation_degrades_in_priority_order(mode):
    v = np.array([1.1e5, 3.0e4, 1.0e4])  # beyond what the bounds allow
    lo, hi = al.force_bounds(CABIN)
    A = al.a_eq(CABIN)
    errors = {}
    for priority in (("roll", "pitch", "heave"), ("heave", "roll", "pitch")):
        r = al.allocate_constrained(v, params=CABIN, priority=priority, mode=mode)
        assert not r.feasible
        assert np.all(r.forces <= hi + 1e-6) and np.all(r.forces >= lo - 1e-6)
        np.testing.assert_allclose(r.achieved, A @ r.forces, rtol=1e-12)
        errors[priority[0]] = np.abs(r.error)
        assert r.active_upper.any()
    tol = 1e-3 if mode == "lexicographic" else 50.0
    # whichever axis comes first is met; the last one carries the shortfall
    assert errors["roll"][1] <= tol and errors["roll"][0] > 1e3
    assert errors["heave"][0] <= tol and errors["heave"][1] > 1e3
    # an unreachable first axis gets the most any bounded force gives (sum of F_max)
    r = al.allocate_constrained([1.5e5, 0.0, 0.0], params=CABIN, mode=mode,
                                priority=("heave", "roll", "pitch"))
    assert r.achieved[0] == pytest.approx(float(np.sum(hi)), rel=1e-6)
    assert r.active_upper.all()


def test_rate_bounds_are_reported():
    prev = np.full(4, 2500.0)
    v = np.array([40000.0, 0.0, 0.0])
    r = al.allocate_constrained(v, params=CABIN, f_prev=prev, dt=0.02, rate_max=1e5)
    np.testing.assert_allclose(r.forces, prev + 2000.0)
    assert r.rate_limited.all() and r.active_upper.all() and not r.feasible


def test_allocate_refuses_bad_input():
    with pytest.raises(InputError):
        al.allocate([1.0, 2.0], method="pinv")
    with pytest.raises(InputError):
        al.allocate([1.0, 2.0, 3.0], method="nope")
    with pytest.raises(InputError):
        al.allocate([1.0, 2.0, 3.0], method="closed_form", f_max=1e4)
    with pytest.raises(InputError):
        al.allocate_constrained([1.0, 2.0, 3.0], priority=("roll", "roll", "heave"))
