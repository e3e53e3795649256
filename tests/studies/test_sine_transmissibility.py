"""Sine-test transmissibility against the analytic passive mount and the locked cab.

The passive variant is a spring k and a damper c at each cylinder: its heave
transmissibility is (c s + k) / (m/4 s^2 + c s + k) (the 3-DOF frame with a central CG
moves in pure heave under a heave sine); the locked cab follows the lower frame at 1 Hz.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from activecab.mechanics.passive import passive_elements
from activecab.params import default
from activecab.studies.sine_transmissibility import fundamental, sine_transmissibility


def test_the_fit_recovers_a_known_sine():
    t = np.linspace(0.0, 3.0, 3001)
    x = 0.7 * np.sin(2 * math.pi * 2.0 * t + 0.4) + 0.1
    c = fundamental(t, x, 2.0)
    assert abs(c) == pytest.approx(0.7, rel=1e-9)
    assert math.atan2(c.imag, c.real) == pytest.approx(0.4, abs=1e-9)


def test_passive_heave_is_the_analytic_mount():
    p = default("cabin")
    k, c, _ = passive_elements(p)
    m = p.mass / 4
    freqs = [0.8, 1.5, 3.0]
    got = sine_transmissibility(p, "heave", freqs, hardware="passive")
    for f, h in zip(freqs, got):
        s = 2j * math.pi * f
        exact = (c * s + k) / (m * s**2 + c * s + k)
        assert abs(h) == pytest.approx(abs(exact), rel=0.03), f


def test_the_locked_cab_follows_at_low_frequency():
    p = default("cabin")
    got = sine_transmissibility(p, "roll", [1.0], hardware="locked")
    assert abs(got[0]) == pytest.approx(1.0, abs=0.02)
