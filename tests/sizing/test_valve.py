"""The valve requirement (8.2), the orifice scaling, the frequency corners, catalogues."""

import math

import control
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from activecab.errors import InputError
from activecab.params import default
from activecab.sizing.catalogue import ValveEntry, load_catalogue
from activecab.sizing.valve import (check_valve, landing_drops, model_valve,
                                    second_order_corners, valve_requirement)

LPM = 60000.0


@given(force=st.floats(-1e4, 2e4), p_s=st.floats(100e5, 300e5))
def test_landing_drops_satisfy_flow_and_force_balance(force, p_s):
    h = default().hydraulics
    A_A, A_B, p_t = h.A_A, h.A_B, h.P_t
    alpha = A_B / A_A
    d_ext, d_ret = landing_drops(force, p_s, p_t, A_A, A_B)
    # extension: Q_A = K sqrt(dPA), Q_B = K sqrt(dBT) = alpha Q_A, p_A A_A - p_B A_B = F
    p_a = p_s - d_ext
    p_b = p_t + alpha**2 * d_ext
    assert p_a * A_A - p_b * A_B == pytest.approx(force, abs=1e-6 * p_s * A_A)
    # retraction: Q_B = K sqrt(dPB), Q_A = K sqrt(dAT) = Q_B / alpha
    p_b = p_s - d_ret
    p_a = p_t + d_ret / alpha**2
    assert p_a * A_A - p_b * A_B == pytest.approx(force, abs=1e-6 * p_s * A_A)


def test_second_order_corners_match_python_control():
    for fn, zeta in ((70.0, 1.0), (100.0, 0.7), (50.0, 0.4)):
        wn = 2 * math.pi * fn
        G = control.tf([wn**2], [1, 2 * zeta * wn, wn**2])
        f3, f90 = second_order_corners(fn, zeta)
        half_power_db = 20 * math.log10(math.sqrt(0.5))   # -3.01 dB
        assert f3 == pytest.approx(control.bandwidth(G, dbdrop=half_power_db)
                                   / (2 * math.pi), rel=1e-4)
        mag, phase, _ = control.frequency_response(G, [2 * math.pi * f90])
        assert np.degrees(phase[0]) == pytest.approx(-90.0, abs=1e-6)
    # critically damped 70 Hz valve of 5.2.2: -3 dB at 0.6436 x 70 = 45 Hz
    assert second_order_corners(70.0, 1.0)[0] == pytest.approx(45.05, abs=0.01)


def test_requirement_thesis_inputs():
    p = default()
    req = valve_requirement(p)
    assert req.frequency_hz == pytest.approx(75.0)          # 5 x 15 Hz
    ext, ret = req.demands
    assert ext.flow_m3_s * LPM == pytest.approx(150.0)
    assert ret.flow_m3_s * LPM == pytest.approx(150.0 * p.hydraulics.alpha)
    # static share of 2000 kg plus the 7500 N amplitude of 5.5.3
    assert ext.force_n == pytest.approx(p.mass * 9.81 / 4 + 7500)
    assert ext.drop_pa == pytest.approx(28.2e5, rel=1e-2)
    # a stronger supply leaves more drop
    assert valve_requirement(p, supply_pressure=240e5).demands[0].drop_pa > ext.drop_pa


def _valve(**kw):
    base = dict(name="test", rated_flow_l_min=300.0, rated_drop_bar_per_landing=35.0,
                f_3db_hz=100.0, f_90deg_hz=120.0, max_pressure_bar=350.0)
    base.update(kw)
    return ValveEntry(**base)


def test_valve_meeting_requirement_passes_with_margins():
    req = valve_requirement(default())
    v = check_valve(_valve(), req)
    assert v.passes and v.failures == ()
    by = {c.name: c for c in v.checks}
    assert by["f_3db"].margin == pytest.approx(100 / 75 - 1)
    # orifice law: 0.8 x 300 l/min x sqrt(28.2 / 35)
    drop = req.demands[0].drop_pa
    assert by["flow_extension"].available == pytest.approx(
        0.8 * 300 * math.sqrt(drop / 35e5))


def test_valve_failing_gives_reasons():
    req = valve_requirement(default())
    slow = check_valve(_valve(f_3db_hz=40.0), req)
    assert not slow.passes
    assert len(slow.failures) == 1 and "-3 dB frequency: 40 Hz" in slow.failures[0]
    small = check_valve(_valve(rated_flow_l_min=100.0), req)
    assert not small.passes and any("extension flow" in r for r in small.failures)
    capped = check_valve(_valve(max_flow_l_min=120.0), req)
    # capped at 120 l/min by the data sheet, 80 % of it usable
    assert any(r.startswith("extension flow") and ": 96 l/min vs 150" in r
               for r in capped.failures)
    weak = check_valve(_valve(max_pressure_bar=200.0), req)
    assert weak.failures == ("pressure rating: 200 bar vs 240 bar needed (17 % below)",)


def test_no_drop_left_fails_every_valve():
    p = default()
    req = valve_requirement(p, supply_pressure=80e5)    # below the 95 bar load pressure
    v = check_valve(_valve(rated_flow_l_min=1e4), req)
    assert not v.passes and any("no pressure drop left" in r for r in v.failures)


def test_model_valve_and_shipped_catalogue():
    p = default()
    m = model_valve(p)
    # 151 l/min at 190 bar of the schema's note, scaled to 35 bar
    assert m.rated_flow_l_min == pytest.approx(151.4 * math.sqrt(35 / 190), rel=2e-3)
    cat = load_catalogue()
    assert len(cat.valves) >= 4 and "example" in cat.valves_source
    req = valve_requirement(p, supply_pressure=p.hydraulics.P_s)
    assert any(check_valve(v, req).passes for v in cat.valves)
    assert not all(check_valve(v, req).passes for v in cat.valves)


@pytest.mark.parametrize("text, expect", [
    ('[[valve]]\nname = "a"\nrated_flow_l_min = "200"\nrated_drop_bar_per_landing = 35\n'
     'f_3db_hz = 70\nf_90deg_hz = 90\n', "valve[0] ('a').rated_flow_l_min = '200'"),
    ('[[valve]]\nname = "a"\nrated_flow_l_min = 200\nrated_drop_bar_per_landing = 35\n'
     'f_3db_hz = 70\nf_90deg_hz = 90\ncolour = 1\n', "unknown key"),
    ('[[valve]]\nname = "a"\nrated_flow_l_min = 200\nf_3db_hz = 70\nf_90deg_hz = 90\n',
     "rated_drop_bar_per_landing: Field required"),
    ('[[valve]]\nname = "a"\nrated_flow_l_min = -1\nrated_drop_bar_per_landing = 35\n'
     'f_3db_hz = 70\nf_90deg_hz = 90\n', "greater than 0"),
    ('[[sensor]]\nname = "s"\nkind = "temperature"\n', "kind"),
    ('[pump]\nflow = 1\n', "unknown section"),
    ('valve = [\n', "not valid TOML"),
    ('title = "nothing"\n', "unknown section"),
])
def test_bad_catalogue_refused_with_one_line(tmp_path, text, expect):
    f = tmp_path / "cat.toml"
    f.write_text(text)
    with pytest.raises(InputError) as err:
        load_catalogue(f)
    msg = str(err.value)
    assert expect in msg and "\n" not in msg and str(f) in msg


def test_user_catalogue_replaces_its_sections(tmp_path):
    f = tmp_path / "mine.toml"
    f.write_text('[[valve]]\nname = "mine"\nrated_flow_l_min = 250\n'
                 'rated_drop_bar_per_landing = 35\nf_3db_hz = 90\nf_90deg_hz = 100\n')
    cat = load_catalogue(f)
    assert [v.name for v in cat.valves] == ["mine"] and cat.valves_source == str(f)
    assert len(cat.sensors) >= 4 and "example" in cat.sensors_source
    dup = tmp_path / "dup.toml"
    dup.write_text(f.read_text() * 2)
    with pytest.raises(InputError, match="unique"):
        load_catalogue(dup)
    with pytest.raises(InputError, match="cannot read"):
        load_catalogue(tmp_path / "none.toml")
