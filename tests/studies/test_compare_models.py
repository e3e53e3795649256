"""The comparison study's summary, figures and command line, on short runs."""

import json
import math

import pytest

from activecab.cli import main
from activecab.mechanics.multibody.compare import (base_sine_response, drive_check,
                                                   neglected_motions, sine_response,
                                                   valve_closed)
from activecab.mechanics.multibody.linkage import bushing_rates
from activecab.mechanics.multibody.model import Numerics
from activecab.params import default
from activecab.studies.compare_models import ModelComparison, summary


@pytest.fixture(scope="module")
def small():
    p = default("frame")
    case = sine_response(p, "roll", 3.0, duration=8.0)
    valve = [valve_closed(p, "roll", math.radians(5.0), 1.0, duration=0.4, settle=0.1,
                          drive=d) for d in ("feedforward", "overwrite")]
    drive = drive_check(p, duration=4.5, ramp=0.5, numerics=Numerics())
    conv = {"axis": "roll", "freq_hz": 3.0, "timestep_s": 5e-4, "amplitude_change_rel": 0.0}
    cabin = default("cabin")
    base = [base_sine_response(cabin, "lateral", 3.0, duration=4.0, ramp=0.5,
                               fit_periods_min_s=2.0)]
    return ModelComparison(p, Numerics(), 8.0, [case], valve, drive, conv,
                           neglected_motions(p, n_grid=3), bushing_rates(p), 1.0, base,
                           cabin)


def test_summary_has_the_keys_the_issue_asks_for(small):
    out = json.loads(json.dumps(summary(small), default=lambda o: o.tolist()))
    c = out["cases"][0]
    assert {"axis", "freq_hz", "amplitude_ratio", "phase_diff_deg"} <= set(c)
    assert c["axis"] == "roll" and c["freq_hz"] == 3.0
    assert c["amplitude_ratio"] == pytest.approx(1.0, abs=0.05)
    n = out["neglected"]
    assert {"max_longitudinal_mm", "max_lateral_mm", "max_cylinder_inclination_deg"} <= set(n)
    assert out["loop_closure"]["max_position_m"] < 1e-5
    assert out["provenance"]["params"] == "frame"
    assert out["drive_check"]["ratio_to_simplified"]["feedforward"] > 0
    b = out["base_excitation"]
    assert b["params"] == "cabin" and "gravity off" in b["conditions"]
    c = b["cases"][0]
    assert (c["excitation"], c["response"], c["freq_hz"]) == ("lateral", "roll", 3.0)
    assert c["acceleration_amplitude_m_s2"] == 0.5
    assert c["detailed_over_by_hand"] == pytest.approx(1.0, abs=0.02)
    assert {"amplitude_simplified_rad", "phase_simplified_deg", "amplitude_detailed_rad",
            "phase_detailed_deg", "amplitude_ratio", "phase_diff_deg"} <= set(c)
    assert c["amplitude_ratio"] == pytest.approx(1.0, abs=0.02)
    assert abs(c["phase_diff_deg"]) < 1.0


def test_the_table_prints_the_base_cases(small, capsys):
    from activecab.cli.compare_models import _print_base

    _print_base(json.loads(json.dumps(summary(small)["base_excitation"])))
    text = capsys.readouterr().out
    assert "lateral" in text and "roll" in text and "0.5 m/s^2" in text


def test_figures_are_written(small, tmp_path):
    from activecab.report.model_figures import comparison_figures

    paths = comparison_figures(small, tmp_path)
    assert {p.name for p in paths} == {"comparison_roll.png", "valve_closed.png",
                                       "comparison_base_lateral.png"}
    assert all(p.stat().st_size > 1000 for p in paths)


def test_cli_refuses_bad_input(tmp_path, capsys):
    assert main(["compare-models", "--duration", "2"]) == 2
    assert "--duration" in capsys.readouterr().err
    f = tmp_path / "c.toml"
    f.write_text('base = "cabin"\n', encoding="utf-8")
    assert main(["compare-models", "--params", str(f)]) == 2
    assert "frame" in capsys.readouterr().err


def test_the_base_cases_take_a_frame_files_overrides_onto_the_cabin(tmp_path):
    """The frame alone has no moment to show, so compare-models runs the base cases on
    the cabin configuration with the --params file's overrides."""
    from activecab.cli.compare_models import _cabin

    f = tmp_path / "light.toml"
    f.write_text('base = "frame"\n[frame]\nmass = 300.0\n', encoding="utf-8")
    p = _cabin(str(f))
    assert p.base == "cabin" and p.cabin is not None
    assert p.frame.mass == 300.0 and p.name == "light on the cabin"
    assert _cabin(None).name == "cabin"
