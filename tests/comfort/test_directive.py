"""Directive 2002/44/EC daily exposure."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from activecab.comfort import directive as d
from activecab.errors import InputError


def test_action_and_limit_values_of_the_directive():
    # Art. 3(2); thesis Table 2.1 prints the limit as 1.1 m/s^2
    assert (d.ACTION_A8, d.LIMIT_A8, d.ACTION_VDV, d.LIMIT_VDV) == (0.5, 1.15, 9.1, 21.0)


@given(aw=st.floats(0.01, 3.0), hours=st.floats(0.1, 12.0))
def test_a8_scales_with_root_of_exposure_time(aw, hours):
    value, axis = d.a8({"x": 0.0, "y": 0.0, "z": aw}, hours * 3600.0)
    assert axis == "z"
    assert value == pytest.approx(aw * math.sqrt(hours / 8.0))
    four, _ = d.a8({"x": 0.0, "y": 0.0, "z": aw}, 4 * hours * 3600.0)
    assert four == pytest.approx(2.0 * value)


def test_a8_takes_the_highest_of_1p4_x_1p4_y_and_z():
    # 1.4 * 0.75 = 1.05 > 1.0
    assert d.a8({"x": 0.75, "y": 0.2, "z": 1.0}, 8 * 3600.0) == (pytest.approx(1.05), "x")
    assert d.a8({"x": 0.7, "y": 0.2, "z": 1.0}, 8 * 3600.0) == (pytest.approx(1.0), "z")


@given(v=st.floats(0.1, 20.0), measured=st.floats(10.0, 3600.0))
def test_daily_vdv_adds_up_in_the_fourth_power(v, measured):
    day = 8 * 3600.0
    value, axis = d.daily_vdv({"x": 0.0, "y": v, "z": 0.0}, measured, day)
    assert axis == "y"
    # n repetitions of the measured period: VDV^4 adds n times
    assert value**4 == pytest.approx((1.4 * v) ** 4 * day / measured, rel=1e-9)


def test_verdicts_at_the_thresholds():
    assert d.verdict(0.5, 0.5, 1.15) == "below action value"
    assert d.verdict(0.51, 0.5, 1.15) == "above action value"
    assert d.verdict(1.16, 0.5, 1.15) == "above limit value"
    e = d.exposure({"x": 0.1, "y": 0.1, "z": 0.6}, {"x": 1, "y": 1, "z": 5}, 60.0,
                   8 * 3600.0)
    assert e.a8_verdict == "above action value" and e.vdv_verdict == "above limit value"


def test_bad_durations_are_input_errors():
    with pytest.raises(InputError):
        d.a8({"x": 0, "y": 0, "z": 1}, 0.0)
    with pytest.raises(InputError):
        d.daily_vdv({"x": 0, "y": 0, "z": 1}, -1.0, 3600.0)


def test_worse_of_the_verdicts():
    from activecab.comfort.directive import VERDICTS, worse
    assert worse("below action value", "above action value") == "above action value"
    assert worse("above limit value", "below action value") == "above limit value"
    assert worse(VERDICTS[0]) == VERDICTS[0]
    with pytest.raises(InputError):
        worse("fine")
    with pytest.raises(InputError):
        worse()


def test_per_axis_values_are_what_a8_and_the_daily_vdv_take_the_largest_of():
    aw, vdv = {"x": 0.3, "y": 0.5, "z": 0.6}, {"x": 2.0, "y": 3.0, "z": 4.5}
    each = d.per_axis(aw, vdv, 60.0, 4 * 3600.0)
    assert max(v[0] for v in each.values()) == pytest.approx(d.a8(aw, 4 * 3600.0)[0])
    assert max(v[1] for v in each.values()) == pytest.approx(
        d.daily_vdv(vdv, 60.0, 4 * 3600.0)[0])
    assert each["y"][0] == pytest.approx(1.4 * 0.5 * math.sqrt(0.5))
