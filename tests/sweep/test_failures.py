"""Sweep failures (issue 16): which errors are failed points, the exit status, resume."""

from __future__ import annotations

import json

import pytest

from activecab.cli import main
from activecab.sweep.run import read_points, run_point, run_sweep, tasks
from activecab.sweep.spec import parse_spec


def small(parameters):
    return parse_spec({"sweep": {"controllers": ["active"], "outputs": ["active.comfort.a8"],
                                 "settle_s": 0.2},
                       "fixed": {"scenario.duration": 2.0, "scenario.speed": 1.0},
                       "parameters": parameters}, "small.toml")


GOOD = {"key": "abc", "index": 0, "inputs": {}, "outputs": {"x": 1.0}, "error": None,
        "wall_time_s": 1.0, "simulated_s": 2.0}


def test_read_points_skips_every_malformed_line(tmp_path):
    bad = [{k: v for k, v in GOOD.items() if k != "error"},  # valid JSON without error
           {**GOOD, "outputs": [1.0]}, {**GOOD, "key": 3}, {**GOOD, "error": 5},
           {**GOOD, "wall_time_s": "slow"}, {**GOOD, "outputs": {"x": "big"}}, [GOOD], "row"]
    lines = [json.dumps(GOOD)] + [json.dumps(b) for b in bad] + ["{not json", "[" * 5000,
                                                                  '{"key": "trunc']
    path = tmp_path / "points.jsonl"
    path.write_bytes(("\n".join(lines) + "\n").encode() + b"\xff\xfe garbage\n")
    assert read_points(path) == [GOOD]


def test_an_internal_error_is_no_failed_point(monkeypatch):
    import activecab.simulation.summary as summary

    def broken(*a, **k):
        raise KeyError("a bug")

    monkeypatch.setattr(summary, "summarize", broken)
    task = tasks(small({"cabin.mass": [1800.0]}))[0]
    with pytest.raises(KeyError):
        run_point(task)


def test_an_input_error_of_a_point_is_a_failed_point():
    task = tasks(small({"cabin.mass": [-1.0]}))[0]
    row = run_point(task)
    assert row["error"].startswith("InputError: small.toml: point 0: cabin.mass")


def test_resume_reruns_a_malformed_line(client, tmp_path):
    spec = small({"cabin.mass": [1500.0, 1900.0]})
    first = run_sweep(spec, tmp_path, client)
    assert first.ran == 2
    log = tmp_path / "points.jsonl"
    rows = [json.loads(x) for x in log.read_text().splitlines() if x.strip()]
    del rows[0]["error"]  # valid JSON, not a row: a KeyError before issue 16
    log.write_text("\n".join(json.dumps(r) for r in rows) + "\n")
    again = run_sweep(spec, tmp_path, client, resume=True)
    assert again.ran == 1 and again.skipped == 1 and again.failed == 0
    assert len(again.rows) == 2 and again.table is not None


def test_cli_exit_status_and_summary_name_the_failures(client, tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text('[sweep]\ncontrollers = ["active"]\noutputs = ["active.comfort.a8"]\n'
                    'settle_s = 0.2\n[fixed]\n"scenario.duration" = 2.0\n[parameters]\n'
                    '"cabin.mass" = [-1.0, 1800.0]\n')
    out = tmp_path / "o"
    code = main(["sweep", str(spec), "--scheduler", client.scheduler.address, "--out",
                 str(out), "--json", "--no-report"])
    summary = json.loads(capsys.readouterr().out)
    assert code == 1
    assert summary["failed"] == 1 and summary["points"] == 2
    (why, n), = summary["failures"].items()
    assert n == 1 and "cabin.mass = -1.0" in why
