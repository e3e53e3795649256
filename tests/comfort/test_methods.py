"""ISO 2631-1 6.3: when the basic r.m.s. method does not suffice, and the directive's
verdict that carries it (directive.assess)."""

import pytest

from activecab.comfort import directive
from activecab.comfort.methods import additional_methods

CALM = {"aw_x": 1.0, "crest_x": 3.0, "mtvv_x": 1.2, "vdv_x": 1.0,
        "aw_y": 0.0, "crest_y": 20.0, "mtvv_y": 5.0}


def test_additional_methods_only_when_called_for():
    assert additional_methods(CALM, 16.0) == []  # y has a_w = 0: not judged
    shocks = dict(CALM, crest_x=9.5, vdv_x=4.0, aw_z=1.0, mtvv_z=1.6, mtvv_x=1.7)
    assert additional_methods(shocks, 16.0) == ["crest factor 9.5 (x)", "MTVV/a_w 1.7 (x)",
                                               "VDV/(a_w T^1/4) 2 (x)"]
    assert additional_methods(shocks, None) == ["crest factor 9.5 (x)", "MTVV/a_w 1.7 (x)"]
    # the duration from the numbers themselves (summary.json's comfort.duration_s)
    assert additional_methods(dict(shocks, duration_s=16.0))[-1] == "VDV/(a_w T^1/4) 2 (x)"


def _run(a8, vdv_day, **extra):
    return {"a8": a8, "a8_axis": "z", "vdv_day": vdv_day, "vdv_axis": "y", **CALM, **extra}


def test_assess_gives_both_verdicts_and_the_worse():
    v = directive.assess(_run(0.42, 9.9))
    assert (v.a8_verdict, v.vdv_verdict) == ("below action value", "above action value")
    assert v.verdict == "above action value"
    v = directive.assess(_run(1.2, 9.0))
    assert (v.a8_verdict, v.vdv_verdict, v.verdict) == (
        "above limit value", "below action value", "above limit value")
    assert directive.assess(_run(0.3, 5.0)).verdict == "below action value"


def test_the_note_says_which_measure_applies():
    calm = directive.assess(_run(0.42, 9.9), 16.0)
    assert calm.basic_method_ok and "suffices" in calm.note and "above action" in calm.note
    shocks = directive.assess(_run(0.42, 9.9, mtvv_x=1.7), 16.0)
    assert not shocks.basic_method_ok and shocks.additional == ("MTVV/a_w 1.7 (x)",)
    assert "daily VDV is the measure to read" in shocks.note
    assert "MTVV/a_w 1.7 (x)" in shocks.note and "above action" in shocks.note
    assert shocks.summary()["additional_methods"] == ["MTVV/a_w 1.7 (x)"]
    assert shocks.summary()["verdict"] == "above action value"


@pytest.mark.parametrize("a8, expected", [(0.5, "below action value"),
                                          (0.51, "above action value"),
                                          (1.16, "above limit value")])
def test_assess_uses_the_directive_values(a8, expected):
    assert directive.assess(_run(a8, 1.0)).a8_verdict == expected
