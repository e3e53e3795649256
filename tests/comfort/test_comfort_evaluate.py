"""The comfort summary of a run, from the upper frame's motion to the directive verdict."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from activecab.comfort import ComfortResult, evaluate, iso2631
from activecab.comfort.report import comfort_reaction, comfort_rows, comparison_rows
from activecab.errors import InputError
from activecab.params import default

PARAMS = default("cabin")
FS = 500.0
T = np.arange(0.0, 60.0, 1.0 / FS)
REQUIRED = ("comfort.aw_x", "comfort.aw_y", "comfort.aw_z", "comfort.aw_roll",
            "comfort.aw_pitch", "comfort.vtv", "comfort.vdv_z", "comfort.a8",
            "band_rms.z_1_3hz")


def _sine(axis, amp, f, t=T):
    """Motion arrays with one axis (0 heave, 1 roll, 2 pitch) a sine of ``amp``."""
    om = 2 * np.pi * f
    q, qd, qdd = (np.zeros((t.size, 3)) for _ in range(3))
    q[:, axis] = amp * np.sin(om * t)
    qd[:, axis] = amp * om * np.cos(om * t)
    qdd[:, axis] = -amp * om**2 * np.sin(om * t)
    return q, qd, qdd


def test_level_rest_is_all_zero_and_below_the_action_value():
    z = np.zeros((T.size, 3))
    r = evaluate(T, z, z, z, PARAMS)
    assert isinstance(r, ComfortResult)
    for key in REQUIRED:
        assert r.summary()[key] == 0.0
    assert r.a8_verdict == "below action value"


@given(f=st.sampled_from([1.0, 2.0, 4.0, 6.3, 8.0]), acc=st.floats(0.1, 3.0))
@settings(max_examples=12)
def test_heave_sine_gives_wk_over_sqrt2_and_a8(f, acc):
    om = 2 * np.pi * f
    r = evaluate(T, *_sine(0, acc / om**2, f), PARAMS)
    expect = acc / math.sqrt(2) * abs(iso2631.analog_response("Wk", f))
    assert r.aw_z == pytest.approx(expect, rel=0.02)
    assert r.aw_x == pytest.approx(0.0, abs=1e-12) and r.aw_roll == 0.0
    assert r.a8 == pytest.approx(r.aw_z * math.sqrt(PARAMS.comfort.daily_exposure / 28800))
    assert r.vtv == pytest.approx(r.aw_z)
    band = {1.0: "z_1_3hz", 2.0: "z_1_3hz", 4.0: "z_3_5hz"}.get(f)
    if band:
        # f = 1 Hz sits on the 0-1/1-3 edge: half the power on each side
        share = 0.5 if f == 1.0 else 1.0
        assert r.band_rms[band] == pytest.approx(acc * math.sqrt(share / 2), rel=0.02)


def test_roll_sine_carries_gravity_and_tangential_terms_into_y():
    amp, f = 0.02, 1.0
    om = 2 * np.pi * f
    r = evaluate(T, *_sine(1, amp, f), PARAMS)
    g, zs = PARAMS.environment.g, PARAMS.cabin.seat_z
    # linearised: y_iso = -(g + om^2 z_s) phi; the angular acceleration amp om^2
    assert r.aw_y == pytest.approx(amp * (g + om**2 * zs) / math.sqrt(2)
                                   * abs(iso2631.analog_response("Wd", f)), rel=0.02)
    assert r.aw_roll == pytest.approx(amp * om**2 / math.sqrt(2)
                                      * abs(iso2631.analog_response("We", f)), rel=0.02)
    k = iso2631.K_COMFORT
    assert r.vtv == pytest.approx(math.sqrt(r.aw_x**2 + r.aw_y**2 + r.aw_z**2
                                            + (k["rx"] * r.aw_roll) ** 2
                                            + (k["ry"] * r.aw_pitch) ** 2
                                            + (k["rz"] * r.aw_yaw) ** 2))
    # the seat 0.3 m right of the centre line heaves with the roll
    assert r.aw_z > 0.0
    assert r.a8_axis == "y"


def test_summary_has_the_keys_of_summary_json_and_is_deterministic():
    rng = np.random.default_rng(5)
    q = np.cumsum(np.cumsum(rng.normal(size=(T.size, 3)), axis=0), axis=0) * 1e-9
    qd = np.gradient(q, 1 / FS, axis=0)
    qdd = np.gradient(qd, 1 / FS, axis=0)
    a = evaluate(T, q, qd, qdd, PARAMS).summary()
    b = evaluate(T, q, qd, qdd, PARAMS).summary()
    assert a == b
    for key in REQUIRED:
        assert key in a and math.isfinite(a[key])


def test_exposure_time_overrides_the_parameter():
    q, qd, qdd = _sine(0, 0.01, 4.0)
    full = evaluate(T, q, qd, qdd, PARAMS)
    two_hours = evaluate(T, q, qd, qdd, PARAMS, exposure_s=7200.0)
    assert two_hours.a8 == pytest.approx(full.a8 / 2.0)
    assert two_hours.vdv_day == pytest.approx(full.vdv_day / 2.0**0.5)


def test_input_errors():
    z = np.zeros((T.size, 3))
    with pytest.raises(InputError, match="cabin"):
        evaluate(T, z, z, z, default("frame"))
    with pytest.raises(InputError, match="point"):
        evaluate(T, z, z, z)
    short = T[:500]
    with pytest.raises(InputError, match="2 s"):
        evaluate(short, z[:500], z[:500], z[:500], PARAMS)


def test_report_rows_and_comparison_table():
    q, qd, qdd = _sine(0, 0.02, 2.0)
    r = evaluate(T, q, qd, qdd, PARAMS)
    rows = comfort_rows(r)
    names = [row.quantity for row in rows]
    assert any(n.startswith("A(8)") for n in names)
    a8_row = next(row for row in rows if row.quantity.startswith("A(8)"))
    assert a8_row.value == r.a8 and a8_row.unit == "m/s^2"
    assert "1.15" in a8_row.reference
    assert a8_row.verdict == f"axis {r.a8_axis}, {r.a8_verdict}"
    header, table = comparison_rows({"locked": r, "active": r})
    assert header == ["quantity", "unit", "locked", "active", "reference"]
    assert len(table) == len(rows)
    assert comfort_reaction(0.2) == "not uncomfortable"
    assert comfort_reaction(0.55) == "a little uncomfortable / fairly uncomfortable"


def test_report_rows_give_the_combined_verdict_and_each_runs_mtvv_ratio():
    q, qd, qdd = _sine(0, 0.02, 2.0)
    r = evaluate(T, q, qd, qdd, PARAMS)
    rows = comfort_rows(r)
    combined = next(row for row in rows if row.quantity.startswith("directive 2002/44/EC"))
    assert combined.verdict == r.verdict == directive_worse(r.a8_verdict, r.vdv_verdict)
    mtvv = next(row for row in rows if row.quantity == "MTVV z")
    assert mtvv.verdict.startswith(f"MTVV/a_w {r.mtvv['z'] / r.aw_z:.2f}")
    _, table = comparison_rows({"locked": r, "active": r})
    line = next(t for t in table if t[0].startswith("directive 2002/44/EC"))
    assert line[2:4] == [r.verdict, r.verdict] and "nan" not in " ".join(line)
    assert "MTVV/a_w" in next(t for t in table if t[0] == "MTVV z")[2]


def directive_worse(*verdicts):
    from activecab.comfort.directive import worse
    return worse(*verdicts)


def test_comparison_cells_are_each_runs_own_and_agree_on_the_method():
    """Each run's axis and verdicts in its own cell (the row label names none), and the
    crest-factor and MTVV cells never read "ok" while the r.m.s. method is called off."""
    from dataclasses import replace
    q, qd, qdd = _sine(0, 0.02, 2.0)
    r = evaluate(T, q, qd, qdd, PARAMS)
    calm = replace(r, a8_axis="y", mtvv=dict(r.mtvv, x=1.0 * r.aw_x, y=1.0 * r.aw_y,
                                                     z=1.2 * r.aw_z),
                   crest=dict(r.crest, x=3.0, y=3.0, z=3.0), vdv_z=1.0 * r.aw_z,
                   vdv_x=0.0, vdv_y=0.0)
    shocks = replace(calm, a8_axis="z", mtvv=dict(calm.mtvv, z=2.0 * r.aw_z))
    assert calm.basic_method_ok and not shocks.basic_method_ok
    _, table = comparison_rows({"calm": calm, "shocks": shocks})
    row = {t[0]: t for t in table}
    a8 = next(t for t in table if t[0].startswith("A(8)"))
    assert "axis" not in a8[0] and "axis y" in a8[2] and "axis z" in a8[3]
    method = next(t for t in table if t[0].startswith("r.m.s. method"))
    assert method[2] == "suffices"
    assert method[3].startswith("not enough (MTVV/a_w 2 (z))") and "daily VDV" in method[3]
    assert "ok" not in " ".join(row["crest factor z"] + row["MTVV z"])
    assert row["MTVV z"][3].endswith("MTVV/a_w 2.00 > 1.5)")
    assert row["MTVV z"][2].endswith("MTVV/a_w 1.20 <= 1.5)")
    # the reference is the bound alone, no run's ratio
    assert row["MTVV z"][-1] == "MTVV/a_w <= 1.5 for the r.m.s. method (ISO 2631-1 6.3.3)"
