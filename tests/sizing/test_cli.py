"""``activecab sizing`` and ``activecab sizing accumulator`` end to end."""

import json

import numpy as np
import pytest

from activecab.cli import main
from activecab.sizing.flow import FlowSeries, flow_stats


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_accumulator_json_keys(capsys):
    code, out, _ = run(capsys, "sizing", "accumulator", "--delta-volume-l", "1.3333",
                       "--p-min-bar", "130", "--p-max-bar", "240", "--json")
    assert code == 0
    data = json.loads(out)
    for key in ("precharge_bar", "polytropic_exponent", "volume_l",
                "volume_with_margin_l", "real_gas", "limits"):
        assert key in data
    assert data["precharge_bar"] == pytest.approx(117.0)
    assert data["volume_with_margin_l"] == pytest.approx(1.2 * data["volume_l"])
    assert set(data["real_gas"]) == {"adiabatic", "slow_charge"}
    assert data["real_gas"]["adiabatic"]["volume_l"] > data["volume_l"]


def test_accumulator_options_and_errors(capsys):
    code, out, _ = run(capsys, "sizing", "accumulator", "--delta-volume-l", "1",
                       "--precharge-ratio", "0.8", "--margin", "0", "--exponent", "1.0",
                       "--json")
    data = json.loads(out)
    assert data["volume_l"] == data["volume_with_margin_l"]
    assert data["polytropic_exponent"] == 1.0 and data["precharge_ratio"] == 0.8
    code, out, err = run(capsys, "sizing", "accumulator", "--delta-volume-l", "-2")
    assert code == 2 and err.count("\n") == 1 and "--delta-volume-l" in err
    code, out, err = run(capsys, "sizing", "accumulator", "--delta-volume-l", "1",
                         "--precharge-ratio", "1.5")
    assert code == 2 and err.count("\n") == 1 and "precharge ratio" in err


def test_sizing_thesis_inputs_json(capsys, tmp_path):
    code, out, _ = run(capsys, "sizing", "--json", "--out", str(tmp_path))
    assert code == 0
    data = json.loads(out)
    assert data["inputs"] == "thesis"
    for key in ("provenance", "flows", "power", "pump", "accumulator",
                "thesis_accumulator_steps", "valve", "sensors"):
        assert key in data
    assert data["flows"]["total"]["supply_peak_l_min"] == pytest.approx(600.0)
    assert data["pump"]["min"]["peak_deficit_l_min"] == pytest.approx(380.0)
    assert data["accumulator"]["delta_volume_l"] == pytest.approx(1.3333, rel=1e-4)
    assert json.loads((tmp_path / "sizing.json").read_text()) == data
    assert "thesis 8.3 accumulator steps" in (tmp_path / "sizing.txt").read_text()


def test_sizing_from_directory_matches_its_flows(capsys, tmp_path, sine_series,
                                                 write_dir):
    s = sine_series(amp=1.5e-3, periods=4, n=801)
    write_dir(tmp_path, s, {"label": "sine test", "params": "cabin"})
    code, out, _ = run(capsys, "sizing", "--from", str(tmp_path), "--json")
    assert code == 0
    data = json.loads(out)
    assert data["inputs"] == "flows" and data["provenance"]["flows"] == "sine test"
    own = flow_stats(FlowSeries(s.t, s.q))
    per = data["flows"]["per_cylinder"]
    np.testing.assert_allclose(per["peak_extension_l_min"], s.q.max(axis=0) * 60000)
    np.testing.assert_allclose(per["peak_retraction_l_min"], -s.q.min(axis=0) * 60000)
    assert data["flows"]["total"]["supply_mean_l_min"] == pytest.approx(
        own.supply_mean * 60000)
    # the valve demand is the record's own peak
    ext = data["valve"]["requirement"]["demands"][0]
    assert ext["flow_l_min"] == pytest.approx(s.q.max() * 60000)


def test_sizing_bad_inputs_one_line(capsys, tmp_path):
    (tmp_path / "flows.csv").write_text("time_s,q1_m3_s\n0,1\n")
    code, _, err = run(capsys, "sizing", "--from", str(tmp_path))
    assert code == 2 and err.count("\n") == 1 and "q2_m3_s" in err
    cat = tmp_path / "cat.toml"
    cat.write_text('[[valve]]\nname = "v"\nrated_flow_l_min = "lots"\n')
    code, _, err = run(capsys, "sizing", "--catalogue", str(cat))
    assert code == 2 and err.count("\n") == 1 and "rated_flow_l_min" in err


def test_sizing_pump_sufficient_needs_no_accumulator(capsys, tmp_path, sine_series,
                                                     write_dir):
    write_dir(tmp_path, sine_series(amp=2e-4, n=201))     # 4 x 12 l/min at most
    code, out, _ = run(capsys, "sizing", "--from", str(tmp_path), "--json")
    data = json.loads(out)
    assert data["pump"]["min"]["suffices"] and data["pump"]["min"]["events"] == 0
    assert data["accumulator"]["result"] is None
    code, out, _ = run(capsys, "sizing", "--from", str(tmp_path))
    assert "none needed" in out
    # the user's own sizing, without the thesis' walk-through unless asked for
    assert "thesis 8.3 accumulator steps" not in out
    code, out, _ = run(capsys, "sizing", "--from", str(tmp_path), "--thesis-steps")
    assert code == 0 and "thesis 8.3 accumulator steps" in out


def test_options_before_and_after_the_subcommand(capsys, tmp_path):
    f = tmp_path / "p.toml"
    f.write_text("[sizing]\nprecharge_ratio = 0.8\ndesign_margin = 0.5\n")
    for argv in (["sizing", "--params", str(f), "--json", "accumulator",
                  "--delta-volume-l", "1"],
                 ["sizing", "accumulator", "--params", str(f), "--delta-volume-l", "1",
                  "--json"]):
        code, out, _ = run(capsys, *argv)
        data = json.loads(out)
        assert code == 0 and data["precharge_ratio"] == 0.8 and data["margin"] == 0.5
        assert data["provenance"]["params"] == "p"
