"""Sweeps on a local Dask cluster: rows, failures, resume, determinism, the CLI."""

import json

import pyarrow.parquet as pq
import pytest

from activecab.cli import main
from activecab.errors import InputError
from activecab.sweep.run import read_points, run_point, run_sweep, tasks
from activecab.sweep.spec import parse_spec

OUTPUTS = ["active.comfort.a8", "active.stroke.max_abs_mm", "active.flow.peak_total_lpm",
           "locked.comfort.aw_z"]


def small(parameters, **sweep):
    return parse_spec({"sweep": {"controllers": ["locked", "active"], "outputs": OUTPUTS,
                                 "settle_s": 0.5, **sweep},
                       "fixed": {"scenario.duration": 2.0, "scenario.speed": 1.0},
                       "parameters": parameters}, "small.toml")


GRID = {"cabin.mass": [1500.0, 1900.0], "scenario.seed": [0, 1]}


def table(path):
    t = pq.read_table(path).to_pylist()
    return [{k: v for k, v in r.items() if k not in ("wall_time_s", "loop_wall_s")} for r in t]


def test_small_sweep_rows(client, tmp_path):
    spec = small(GRID)
    result = run_sweep(spec, tmp_path, client)
    assert result.ran == 4 and result.failed == 0 and result.skipped == 0
    rows = pq.read_table(result.table).to_pylist()
    assert [r["index"] for r in rows] == [0, 1, 2, 3]
    assert [(r["cabin.mass"], r["scenario.seed"]) for r in rows] == [
        (1500.0, 0), (1500.0, 1), (1900.0, 0), (1900.0, 1)]
    for r in rows:
        assert r["error"] is None and r["wall_time_s"] > 0
        assert r["simulated_s"] == pytest.approx(2 * 2.5)
        assert 0 < r["active.comfort.a8"] < 5 and 0 < r["locked.comfort.aw_z"] < 5
        assert 0 < r["active.stroke.max_abs_mm"] < 100
        assert r["active.flow.peak_total_lpm"] > 0
    # a row computed on the cluster is the row computed here
    local = run_point(tasks(spec)[3])
    assert local["outputs"]["active.comfort.a8"] == rows[3]["active.comfort.a8"]
    # different terrain seeds give different rides; the same seed the same locked ride
    # for a different mass only through the dynamics
    assert rows[0]["active.comfort.a8"] != rows[1]["active.comfort.a8"]
    assert len(read_points(tmp_path / "points.jsonl")) == 4


def test_failing_point_is_recorded_and_the_rest_complete(client, tmp_path):
    spec = small({"cabin.mass": [-1.0, 1800.0], "hydraulics.P_s": [150e5, 210e5]})
    result = run_sweep(spec, tmp_path, client)
    assert result.failed == 2 and len(result.rows) == 4
    rows = pq.read_table(result.table).to_pylist()
    for r in rows:
        if r["cabin.mass"] < 0:
            assert r["error"].startswith("InputError") and "cabin.mass" in r["error"]
            assert r["active.comfort.a8"] is None
        else:
            assert r["error"] is None and r["active.comfort.a8"] > 0


def test_interrupted_sweep_resumes_without_duplicates(client, tmp_path):
    spec = small({"cabin.mass": [1500.0, 1700.0, 1900.0], "scenario.seed": [0, 1]})
    first = run_sweep(spec, tmp_path, client, stop_after=2)
    assert first.ran == 2 and first.table is None  # interrupted: no table yet
    log = tmp_path / "points.jsonl"
    with log.open("a") as fh:  # a line cut short by the interruption
        fh.write('{"key": "abc", "inputs": {"cabin.m')
    with pytest.raises(InputError, match="--resume"):
        run_sweep(spec, tmp_path, client)
    second = run_sweep(spec, tmp_path, client, resume=True)
    assert second.skipped == 2 and second.ran == 4
    keys = [r["key"] for r in read_points(log)]
    assert len(keys) == len(set(keys)) == 6
    rows = pq.read_table(second.table).to_pylist()
    assert [r["index"] for r in rows] == list(range(6))
    third = run_sweep(spec, tmp_path, client, resume=True)
    assert third.ran == 0 and third.skipped == 6


def test_same_sweep_same_seeds_same_table(client, tmp_path):
    params = {"cabin.mass": {"distribution": "uniform", "low": 1400.0, "high": 2000.0},
              "scenario.seed": [0, 1, 2]}
    a = run_sweep(small(params, sampling="latin_hypercube", samples=4, seed=7),
                  tmp_path / "a", client)
    b = run_sweep(small(params, sampling="latin_hypercube", samples=4, seed=7),
                  tmp_path / "b", client)
    assert table(a.table) == table(b.table)
    c = run_sweep(small(params, sampling="latin_hypercube", samples=4, seed=8),
                  tmp_path / "c", client)
    assert table(c.table) != table(a.table)


def test_cli_on_a_running_scheduler(client, tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text('[sweep]\nname = "cli"\ncontrollers = ["active"]\n'
                    'outputs = ["active.comfort.aw_z", "active.stroke.max_abs_mm", '
                    '"active.flow.peak_total_lpm"]\n[fixed]\n"scenario.duration" = 2.0\n'
                    '[parameters]\n"control.heave_lp_hz" = [4.0, 8.0, 12.0]\n')
    out = tmp_path / "out"
    address = client.scheduler.address
    assert main(["sweep", str(spec), "--scheduler", address, "--out", str(out),
                 "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["points"] == 3 and summary["failed"] == 0
    assert (out / "results.parquet").exists()
    html = (out / "report.html").read_text()
    assert "Pareto front" in html and "Outputs against inputs" in html
    assert main(["sweep", str(spec), "--scheduler", address, "--out", str(out)]) == 2
    assert "--resume" in capsys.readouterr().err
    assert main(["sweep", str(tmp_path / "nope.toml"), "--out", str(out)]) == 2


def test_base_parameter_file_and_scenario_relative_to_the_sweep_file(tmp_path):
    (tmp_path / "heavy.toml").write_text("[cabin]\nmass = 2400.0\n")
    (tmp_path / "short.toml").write_text("[scenario]\nduration = 2.0\nspeed = 0.8\n")
    data = {"sweep": {"outputs": ["active.comfort.a8"], "params": "heavy.toml",
                      "scenario": "short.toml"},
            "parameters": {"hydraulics.P_s": [150e5, 210e5]}}
    todo = tasks(parse_spec(data, "s.toml", tmp_path))
    assert todo[0].base["cabin"]["mass"] == 2400.0 and todo[0].base["name"] == "heavy"
    assert todo[0].scenario["duration"] == 2.0 and todo[0].scenario["speed"] == 0.8
    assert todo[0].key != todo[1].key
    (tmp_path / "heavy.toml").write_text("[cabin]\nmass = -5.0\n")
    with pytest.raises(InputError, match="cabin.mass"):
        tasks(parse_spec(data, "s.toml", tmp_path))


def test_report_of_a_sweep_whose_points_all_fail(client, tmp_path):
    from activecab.sweep.report import write_sweep_report

    spec = small({"cabin.mass": [-1.0, -2.0]})
    result = run_sweep(spec, tmp_path, client)
    assert result.failed == 2
    html = write_sweep_report(tmp_path / "report.html", spec, result.rows).read_text()
    assert "Failed points" in html and "Pareto front" not in html
