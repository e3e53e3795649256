"""The closed loop on the MuJoCo plant: the same controllers and hydraulics (issue 6)."""

import math

import numpy as np
import pytest

from activecab.excitation.signals import sine
from activecab.hydraulics.locked import sealed_pressures
from activecab.hydraulics.valve import valve_step_matrices
from activecab.params import default, from_mapping
from activecab.params.flat import cylinder_array, hydraulics_array
from activecab.simulation.cascade import Cascade, Settings
from activecab.simulation.plants.detailed import chambers_step

PARAMS = default("cabin")
MOTION = sine("roll", math.radians(2), 2.0, 3.0)
SETTINGS = Settings(settle_s=1.0)


def roll_ratio(ts):
    late = ts.t > 1.5
    return np.ptp(ts["phi"][late]) / np.ptp(ts["phi_l"][late])


def test_locked_detailed_plant_follows_the_lower_frame():
    ts = Cascade(PARAMS, MOTION, "locked", settings=SETTINGS, plant="detailed").run().result()
    assert roll_ratio(ts) == pytest.approx(1.0, abs=0.03)
    assert ts.attrs["plant"] == "detailed"


def test_active_on_both_plants_agrees():
    simple = Cascade(PARAMS, MOTION, "active", settings=SETTINGS).run().result()
    detailed = Cascade(PARAMS, MOTION, "active", settings=SETTINGS, plant="detailed").run().result()
    assert roll_ratio(simple) < 0.6  # the active suspension attenuates 2 Hz roll
    assert roll_ratio(detailed) == pytest.approx(roll_ratio(simple), rel=0.15)
    assert np.all(np.isfinite(detailed["force"]))


def test_chambers_step_with_the_valve_closed_is_the_sealed_column():
    """Spool centred, no leakage: the pressures follow P = P0 - beta ln(V/V0)."""
    p = from_mapping({"hydraulics": {"C_L": 0.0}})
    pc, ph = cylinder_array(p), hydraulics_array(p)
    dt, v = 5e-4, 0.05
    step = valve_step_matrices(ph, dt)
    pressures = np.array([100e5, 120e5] * 4)
    spool = np.zeros(8)
    x = np.full(4, 0.1)
    q = np.zeros(4)
    for _ in range(200):
        chambers_step(pressures, x, np.full(4, v), spool, np.zeros(4), step, dt, pc, ph, q)
        x += v * dt
    pa, pb = sealed_pressures(x[0], 0.1, 100e5, 120e5, pc)
    assert pressures[0] == pytest.approx(pa, rel=1e-3)
    assert pressures[1] == pytest.approx(pb, rel=1e-3)
    assert np.all(q == 0.0)
