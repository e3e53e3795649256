"""The lower frame's horizontal acceleration reaching the plant and the seat (issue 17).

A lateral sine of the mount, 1 m/s^2 at 1 Hz, on the locked cab: the rods carry the cab
with it, and the cab rolls to the left (phi > 0 lifts the right side) in phase with an
acceleration to the right, by the moment m_cab h_cab a_y, tens of micro-radians on its
stiff oil columns; so the seat's lateral acceleration is the base's plus that roll's
tilt g phi and lever phi'' z_seat (0.2 %). Off (the default) the plant and the seat see none of it.
"""

from __future__ import annotations

import numpy as np
import pytest

from activecab.excitation.signals import sine
from activecab.mechanics.multibody.compare import sine_fit
from activecab.params import default
from activecab.comfort.seat import seat_motion, seat_point
from activecab.simulation.cascade import Cascade, Settings
from activecab.simulation.summary import base_horizontal, upper_motion

F_HZ, A = 1.0, 1.0  # m/s^2


@pytest.fixture(scope="module")
def runs():
    p = default("cabin")
    w = 2 * np.pi * F_HZ
    motion = sine("lateral", A / w**2, F_HZ, 8.0)
    out = {}
    for on in (False, True):
        c = Cascade(p, motion, "locked", seed=0, settings=Settings(horizontal_base=on))
        out[on] = c.run().result()
    return out


def _seat_y(ts):
    """The seat's ISO lateral acceleration, as the run's comfort computes it."""
    p = default("cabin")
    return seat_motion(ts.t, *upper_motion(ts), seat_point(p), p.environment.g,
                       base_horizontal(ts)).y


def _amp_phase(ts, series):
    keep = ts.t >= 3.0
    y = _seat_y(ts) if series == "seat_y" else ts[series]
    fit = sine_fit(ts.t[keep], y[keep], F_HZ)
    return fit.amplitude, fit.phase


def test_the_seat_reads_the_mounts_lateral_acceleration(runs):
    ts = runs[True]
    base_amp, base_ph = _amp_phase(ts, "y_l_ddot")
    assert base_amp == pytest.approx(A, rel=1e-3)
    phi_amp, phi_ph = _amp_phase(ts, "phi")
    assert 1e-6 < phi_amp < 1e-4                            # the stiff columns hold it
    assert abs(np.angle(np.exp(1j * (phi_ph - base_ph)))) < 0.05   # to the left, in phase
    # the seat: the base's, plus the roll's tilt g phi and lever -phi'' z_seat, in phase
    z_seat = default("cabin").cabin.seat_z
    lever = (default("cabin").environment.g + z_seat * (2 * np.pi * F_HZ) ** 2) * phi_amp
    seat_amp, seat_ph = _amp_phase(ts, "seat_y")
    assert seat_amp == pytest.approx(A + lever, rel=3e-4)   # ISO y is to the left:
    assert abs(np.angle(np.exp(1j * (seat_ph - base_ph - np.pi)))) < 0.01   # opposite sign


def test_off_the_plant_and_the_seat_see_none_of_it(runs):
    ts = runs[False]
    assert np.abs(ts["y_l_ddot"]).max() == 0.0
    assert np.abs(_seat_y(ts)).max() < 1e-6
    assert np.abs(ts["phi"]).max() < 1e-9
