"""The design study and the ``activecab design`` command end to end."""

import json

import pytest

from activecab.cli import main
from activecab.params import default
from activecab.studies.design import run_design

KEYS = ("rise_time_s", "overshoot_pct", "settling_time_s", "bandwidth_rad_s",
        "gain_margin_db", "phase_margin_deg", "attenuation_up_to_hz", "amplitude_ratio")


def test_frame_study_has_tables_and_ratios():
    """The thesis' procedure (heave designed on the ideal actuator) meets its 15 rad/s on
    every axis; the default designs heave on the cascade, for a bounded peak sensitivity."""
    frame = default("frame")
    thesis = frame.model_copy(update={"control": frame.control.model_copy(
        update={"heave_design_plant": "ideal"})})
    study = run_design(thesis, duration=8.0, settle=4.0,
                       frequencies={"roll": (2.0,), "pitch": (2.0,), "heave": (2.0,)})
    assert set(study.axes) == {"heave", "roll", "pitch"}
    for a in study.axes.values():
        assert a.indices["bandwidth_rad_s"] == pytest.approx(15.0, rel=1e-6)
        assert 0.0 < a.amplitude_ratio["2"] < 1.0
        assert 0.0 < a.stroke_used_m["2"] < 0.1
    assert study.provenance["params"] == "frame"


def test_design_command_json_and_figures(tmp_path, capsys):
    assert main(["design", "--config", "cabin", "--json", "--out", str(tmp_path)]) == 0
    doc = json.loads(capsys.readouterr().out)
    for axis in ("roll", "pitch", "heave"):
        assert all(k in doc[axis] for k in KEYS)
        assert set(doc[axis]["amplitude_ratio"]) == ({"0.5", "2", "4"} if axis == "heave"
                                                     else {"0.5", "2", "3"})
    assert doc["provenance"]["params"] == "cabin"
    for name in ("bode.png", "sensitivity.png", "response_roll.png", "design.json"):
        assert (tmp_path / name).stat().st_size > 0
    assert not list(tmp_path.glob(".*tmp*"))


def test_design_command_refuses_bad_params_file(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[control]\npid_damping = -1.0\n")
    assert main(["design", "--params", str(bad)]) == 2
    assert "pid_damping" in capsys.readouterr().err


def test_design_command_reports_the_heave_loop_on_the_cascade(tmp_path, capsys):
    """The heave design on the integrated cascade: margins and transmissibility
    (control.heave_loop), next to the design-plant indices; the thesis' procedure
    amplifies above 3 Hz, the default holds its sensitivity bound."""
    assert main(["design", "--config", "cabin", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    cas = doc["heave"]["cascade"]
    assert cas["design_plant"] == "cascade"
    assert cas["margins"]["stable"]
    assert cas["margins"]["peak_sensitivity_db"] <= 2.92 + 0.05
    assert cas["transmissibility"]["4"] < 0.6
    assert "cascade" not in doc["roll"]
    thesis = tmp_path / "thesis.toml"
    thesis.write_text('base = "cabin"\n[control]\nheave_design_plant = "ideal"\n')
    assert main(["design", "--params", str(thesis), "--json"]) == 0
    cas = json.loads(capsys.readouterr().out)["heave"]["cascade"]
    assert cas["design_plant"] == "ideal"
    assert cas["margins"]["peak_sensitivity_db"] > 9.0     # 10.7 dB near 3.3 Hz
    assert cas["transmissibility"]["4"] > 1.15


def test_design_prints_both_gain_margins_labelled(capsys):
    assert main(["design", "--config", "cabin"]) == 0
    out = capsys.readouterr().out
    rows = {line[:26].strip(): line[26:].split() for line in out.splitlines()}
    upper = [float(v) for v in rows["gain margin, upper (dB)"][:3]]
    lower = [float(v) for v in rows["gain margin, lower (dB)"][:3]]
    assert all(u > 6.0 for u in upper) and all(v < -6.0 for v in lower)
    assert "gain margin (dB)" not in out and "GM up (dB)" in out and "GM low (dB)" in out
