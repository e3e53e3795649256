"""Where the cylinders' forces can be from their present pressures (control.force_reach),
and the MPC keeping its moves there."""

import math

import numpy as np
import pytest

from activecab.control import force_reach as fr
from activecab.control import mpc
from activecab.hydraulics.single import static_pressures
from activecab.mechanics.frame import static_forces
from activecab.params import default, from_mapping


def _rest(p):
    hy = p.hydraulics
    pa, pb = np.array([static_pressures(p, f / hy.A_A) for f in static_forces(p)]).T
    return pa, pb, np.full(4, 0.5 * p.geometry.stroke)


def test_force_rates_of_the_open_valve_by_hand():
    """Spool fully open, piston still: F' = beta (A_A Q_A / V_A + A_B Q_B / V_B) with the
    turbulent orifice flows Q = R x_v,max sqrt(dp) (eqs. 5.2-5.4, 5.7-5.10), up and down."""
    p = default("cabin")
    hy = p.hydraulics
    pa, pb, x = _rest(p)
    up, down = fr.force_rates(p, pa, pb, x, np.zeros(4))
    v_a = hy.A_A * (hy.dead_length_A + x[0])
    v_b = hy.A_B * (p.geometry.stroke - x[0] + hy.dead_length_B)
    xv = hy.x_v_max
    q_up = (hy.R_va * xv * math.sqrt(hy.P_s - pa[0]), hy.R_vb * xv * math.sqrt(pb[0] - hy.P_t))
    q_dn = (hy.R_va * xv * math.sqrt(pa[0] - hy.P_t), hy.R_vb * xv * math.sqrt(hy.P_s - pb[0]))
    by_hand = [hy.beta * (hy.A_A * qa / v_a + hy.A_B * qb / v_b) for qa, qb in (q_up, q_dn)]
    assert up == pytest.approx(np.full(4, by_hand[0]), rel=1e-3)
    assert down == pytest.approx(np.full(4, by_hand[1]), rel=1e-3)


def test_a_moving_piston_slows_the_force_it_runs_from():
    """Extending draws oil from A, so the force rises more slowly and falls faster."""
    p = default("cabin")
    pa, pb, x = _rest(p)
    up0, down0 = fr.force_rates(p, pa, pb, x, np.zeros(4))
    up1, down1 = fr.force_rates(p, pa, pb, x, np.full(4, 0.3))
    assert np.all(up1 < up0) and np.all(down1 > down0)


def test_reach_widens_and_stays_within_the_static_limits():
    lo_s, hi_s = fr.static_limits(default("cabin"))
    force = np.array([0.0, 5e3, hi_s - 100.0, hi_s + 500.0])
    lo, hi = fr.reach(force, np.full(4, 2e5), np.full(4, 1e5), 0.02, 5, lo_s, hi_s)
    assert np.all(lo <= hi) and np.all(lo >= lo_s) and np.all(hi <= hi_s)
    assert np.all(np.diff(hi, axis=0) >= 0) and np.all(np.diff(lo, axis=0) <= 0)
    assert hi[0, 0] == pytest.approx(4e3) and lo[0, 0] == pytest.approx(-2e3)
    # beyond the limit: it can only come back
    assert hi[0, 3] == hi_s and lo[0, 3] == pytest.approx(hi_s + 500.0 - 2e3)


def test_the_mpc_moves_within_the_reach_of_small_valves():
    """Valves of 1e-4 of the flow (1e-3 of the orifice, a tenth of the stroke): the force can move some 70 N per sample; a
    state that asks for more gets the reachable force, and the force-rate rows hold the
    rest of the plan to the same pace."""
    p = from_mapping({"name": "cabin", "hydraulics": {"R_va": 6.9488e-8, "R_vb": 6.9488e-8, "U_max": 1.0}})
    des = mpc.design(p, horizon=10)
    bm = des.model
    pa, pb, x = _rest(p)
    up, down = fr.force_rates(p, pa, pb, x, np.zeros(4))
    assert 1e3 < up.min() < 1e4
    hy = p.hydraulics
    force = pa * hy.A_A - pb * hy.A_B
    x0 = np.zeros(bm["A"].shape[0])
    x0[bm["q_r"][0]] = 0.05                           # 50 mm of heave stroke to take back
    free = mpc.solve(des, x0)
    M = mpc.allocation_matrix(p)
    ts = bm["ts"]
    assert np.abs(M @ free.u0).max() > 1.5 * up.max() * ts   # the static bound allows more
    sol = mpc.solve(des, x0, bounds=des.bounds(force, up, down))
    assert sol.ok and not sol.fallback
    f = M @ sol.plan.T + static_forces(p)[:, None]             # (4, N) planned forces
    tol = 1e-6 * up.max() * ts
    assert np.all(f[:, 0] <= force + up * ts + tol) and np.all(f[:, 0] >= force - down * ts - tol)
    steps = np.diff(f, axis=1)
    assert np.all(steps <= up[:, None] * ts + tol) and np.all(steps >= -down[:, None] * ts - tol)


def test_the_compiled_bounds_are_reach_less_the_static_forces():
    p = default("cabin")
    des = mpc.design(p, horizon=6)
    rng = np.random.default_rng(1)
    force = static_forces(p) + rng.normal(0, 3e3, 4)
    up, down = rng.uniform(1e5, 3e5, 4), rng.uniform(1e5, 3e5, 4)
    lo, hi = des.bounds(force, up, down)
    f_lo, f_hi = fr.reach(force, up, down, des.model["ts"], 6, *fr.static_limits(p))
    rows = 4 * 6
    assert lo[4 * rows:5 * rows] == pytest.approx((f_lo - static_forces(p)).ravel(), rel=1e-12)
    assert hi[4 * rows:5 * rows] == pytest.approx((f_hi - static_forces(p)).ravel(), rel=1e-12)
    ts = des.model["ts"]
    assert hi[5 * rows:] == pytest.approx(np.tile(up * ts, 5), rel=1e-12)
    assert lo[5 * rows:] == pytest.approx(np.tile(-down * ts, 5), rel=1e-12)
    assert np.array_equal(lo[:4 * rows], des.row_lo[:4 * rows])
