"""The default parameter sets: thesis values, metadata on every field, derived values."""

import math

import numpy as np
import pytest

from activecab.params import CONFIGURATIONS, default, describe
from activecab.params.schema import ParameterSet


@pytest.mark.parametrize("config", CONFIGURATIONS)
def test_every_value_has_unit_tag_and_source(config):
    rows = describe(default(config))
    assert rows
    for row in rows:
        assert row.unit, row.key
        assert row.tag in ("given", "derived", "estimate"), row.key
        assert row.source, row.key


def test_thesis_values():
    p = default("cabin")
    assert p.geometry.stroke == 0.2
    assert p.hydraulics.A_A == 0.0013 and p.hydraulics.A_B == 7.6576e-4
    assert p.hydraulics.alpha == pytest.approx(0.58905, abs=1e-5)            # 5.11
    assert p.hydraulics.x_v_max == pytest.approx(8.3333e-3)
    assert p.bushings.k_roll == pytest.approx(math.radians(1) ** -1 * 24 / 2, rel=1e-4)
    assert p.bushings.k_pitch == pytest.approx(24 / math.radians(1), rel=1e-4)  # 3.24
    assert p.hydraulics.P_s == 240e5
    assert p.mass == pytest.approx(2000.0)                                      # 8.3


def test_derived_geometry_reproduces_the_printed_estimates():
    g = default("frame").geometry
    assert g.long_rod_length * (1 - math.cos(math.radians(6))) == pytest.approx(6.2286e-3,
                                                                                rel=1e-3)
    assert g.short_rod_length * (1 - math.cos(math.radians(12))) == pytest.approx(14.6411e-3,
                                                                                  rel=1e-3)
    assert g.stroke / g.l_width == pytest.approx(math.sin(math.radians(12)), rel=1e-3)
    assert g.stroke / g.l_length == pytest.approx(math.sin(math.radians(6)), rel=2e-3)


def test_frame_roll_gain_is_the_thesis_I2():
    assert 1.0 / default("frame").inertia[0, 0] == pytest.approx(0.03782, rel=1e-12)


def test_cabin_inertia_about_O_uses_parallel_axes():
    p = default("cabin")
    c = p.cabin
    assert p.inertia[0, 0] == pytest.approx(p.frame.I_xx + c.I_xx + c.mass * c.h_cab**2)
    assert p.static_moment == pytest.approx(1750 * 0.5)
    assert np.allclose(p.inertia, p.inertia.T)


def test_frame_has_no_cabin():
    p = default("frame")
    assert p.cabin is None and p.static_moment == 0.0 and p.mass == p.frame.mass


def test_parameter_sets_are_immutable():
    p = default("cabin")
    with pytest.raises(Exception):
        p.cabin.mass = 3.0  # type: ignore[misc]
    assert isinstance(p, ParameterSet)
