"""Outputs as a unit (issue 16): a run's folder appears whole or not at all."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from activecab.cli import main
from activecab.errors import InputError
from activecab.outputs import OutputFolder, out_folder, write_text


def _names(root: Path) -> set[str]:
    return {str(p.relative_to(root)) for p in root.rglob("*")}


def test_folder_appears_only_when_complete(tmp_path):
    final = tmp_path / "a" / "b" / "run"
    with OutputFolder(final) as tmp:
        write_text(tmp / "summary.json", "{}\n")
        assert not final.exists() and not (tmp_path / "a").exists()
    assert _names(final) == {"summary.json"}
    assert _names(tmp_path) == {"a", "a/b", "a/b/run", "a/b/run/summary.json"}


def test_a_refusal_or_interrupt_leaves_the_earlier_run_untouched(tmp_path):
    final = tmp_path / "run"
    final.mkdir()
    (final / "old.nc").write_text("old")
    for exc in (InputError("x", 1, "y"), KeyboardInterrupt()):
        with pytest.raises(type(exc)):
            with OutputFolder(final, overwrite=True) as tmp:
                write_text(tmp / "summary.json", "new")
                raise exc
        assert _names(tmp_path) == {"run", "run/old.nc"}  # no temporary left either


def test_overwrite_replaces_the_folder_as_a_whole(tmp_path):
    final = tmp_path / "run"
    final.mkdir()
    (final / "stale.nc").write_text("old")
    with pytest.raises(InputError, match="--overwrite"):
        OutputFolder(final)
    with OutputFolder(final, overwrite=True) as tmp:
        write_text(tmp / "summary.json", "new")
    assert _names(tmp_path) == {"run", "run/summary.json"}


@pytest.mark.parametrize("bad", ["", " "])
def test_empty_out_is_refused(bad):
    with pytest.raises(InputError, match="--out"):
        out_folder(bad)


def test_simulate_refuses_an_occupied_folder_and_replaces_it_with_overwrite(tmp_path, capsys):
    out = tmp_path / "sim"
    out.mkdir()
    (out / "earlier.nc").write_text("an earlier run")
    argv = ["simulate", "--duration", "2", "--controller", "active", "--no-report",
            "--out", str(out)]
    assert main(argv) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert _names(out) == {"earlier.nc"}
    assert main(argv + ["--overwrite"]) == 0
    assert _names(out) == {"summary.json", "active.nc", "flows.parquet"}
    assert json.loads((out / "summary.json").read_text())["excitation"]["duration"] == 2.0
    assert [p.name for p in tmp_path.iterdir()] == ["sim"]


def test_simulate_interrupted_while_writing_leaves_the_previous_run(tmp_path, monkeypatch,
                                                                    capsys):
    import activecab.simulation.stream as stream

    out = tmp_path / "sim"
    out.mkdir()
    (out / "summary.json").write_text("previous")
    (out / "active.nc").write_text("previous")

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(stream.RunStream, "finish", interrupted)
    assert main(["simulate", "--duration", "2", "--controller", "active", "--no-report",
                 "--overwrite", "--out", str(out)]) == 130
    assert _names(tmp_path) == {"sim", "sim/summary.json", "sim/active.nc"}
    assert (out / "summary.json").read_text() == "previous"


def test_tune_checks_the_budget_before_starting_a_cluster(tmp_path, monkeypatch, capsys):
    import activecab.sweep.run as run

    def no_cluster(*a, **k):
        raise AssertionError("a cluster was started")

    monkeypatch.setattr(run, "cluster_client", no_cluster)
    assert main(["tune", "--budget", "1", "--out", str(tmp_path / "t")]) == 2
    assert "--budget" in capsys.readouterr().err and not (tmp_path / "t").exists()


@pytest.mark.parametrize("change", [("active.comfort.a8", "active.comfort.nonsense"),
                                    ('"scenario.duration" = 2.0',
                                     '"scenario.duration" = 2.0\n"cabin.h_cab" = -1.0')])
def test_a_sweep_every_point_of_which_must_fail_starts_no_cluster(tmp_path, monkeypatch,
                                                                  capsys, change):
    import activecab.sweep.run as run

    def no_cluster(*a, **k):
        raise AssertionError("a cluster was started")

    monkeypatch.setattr(run, "cluster_client", no_cluster)
    spec = tmp_path / "s.toml"
    spec.write_text(('[sweep]\ncontrollers = ["active"]\noutputs = ["active.comfort.a8"]\n'
                     '[fixed]\n"scenario.duration" = 2.0\n[parameters]\n'
                     '"cabin.mass" = [1500.0, 1900.0]\n').replace(*change))
    assert main(["sweep", str(spec), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(spec) in err
    assert not (tmp_path / "o").exists()
