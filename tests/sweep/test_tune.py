"""``tune``: improves the objective over the starting design within the constraints."""

import json

import pytest

from activecab.cli import main
from activecab.errors import InputError
from activecab.params import default, load
from activecab.simulation.scenario import Scenario
from activecab.sweep.run import Task, run_point
from activecab.sweep.tune import limits, objective, tune

SCENARIO = Scenario(name="short", duration=8.0, speed=1.0, seed=0)


def test_objective_penalises_only_violations():
    assert objective(0.5, 50.0, 100.0, 100.0, 620.0) == 0.5
    assert objective(0.5, 110.0, 100.0, 100.0, 620.0) == pytest.approx(0.5 * (1 + 10 * 0.1))
    assert objective(0.5, 50.0, 682.0, 100.0, 620.0) == pytest.approx(0.5 * (1 + 10 * 0.1))
    s, q = limits(default("cabin"))
    assert s == pytest.approx(100.0) and q == pytest.approx(620.0)


def test_tune_improves_within_constraints(client, tmp_path):
    p = default("cabin")
    result = tune(p, SCENARIO, client, budget=12, seed=0, settle_s=0.5)
    assert len(result.trials) == 12
    assert result.trials[0]["values"] == result.start  # the starting design is trial 0
    assert result.best_outputs["objective"] < result.start_outputs["objective"]
    assert result.best_outputs["feasible"]
    assert result.best_outputs["stroke_mm"] <= result.limits["stroke_max_mm"]
    assert result.best_outputs["flow_lpm"] <= result.limits["flow_max_lpm"]
    # the saved file is a parameter set the commands take, and reproduces the best trial
    path = tmp_path / "tuned.toml"
    path.write_text(result.toml())
    tuned = load(path)
    for key, value in result.best.items():
        assert getattr(tuned.control, key) == pytest.approx(value, rel=1e-12)
    row = run_point(Task(0, {}, {}, {k: v for k, v in tuned.model_dump().items()
                                     if v is not None}, SCENARIO.model_dump(), ("active",),
                         ("active.comfort.a8",), 0.5, False))
    assert row["outputs"]["active.comfort.a8"] == pytest.approx(
        result.best_outputs["metric"], rel=1e-9)


def test_tune_refusals(client):
    with pytest.raises(InputError, match="--budget"):
        tune(default("cabin"), SCENARIO, client, budget=1)
    with pytest.raises(InputError, match="--metric"):
        tune(default("cabin"), SCENARIO, client, budget=4, metric="vdv")
    with pytest.raises(InputError, match="control.heave_lp_hz"):
        tune(default("cabin"), SCENARIO, client, budget=4,
             space={"heave_lp_hz": (10.0, 20.0, False)})


def test_tune_cli(client, tmp_path, capsys):
    out = tmp_path / "tune"
    assert main(["tune", "--duration", "5", "--budget", "4", "--scheduler",
                 client.scheduler.address, "--out", str(out), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["best_outputs"]["objective"] <= report["start_outputs"]["objective"]
    assert len(report["trials"]) == 4
    assert load(out / "tuned.toml").name == "cabin-tuned"


def test_tune_is_reproducible_from_its_seed(client):
    short = Scenario(name="short", duration=3.0, speed=1.0, seed=1)
    a = tune(default("cabin"), short, client, budget=6, seed=3, settle_s=0.5)
    b = tune(default("cabin"), short, client, budget=6, seed=3, settle_s=0.5)
    assert [t["values"] for t in a.trials] == [t["values"] for t in b.trials]
    assert a.best == b.best and a.best_outputs == b.best_outputs


def test_tune_searches_the_laws_design_keys():
    """The search space is the law's: a law without design parameters is refused."""
    import dataclasses

    from activecab.control.laws import LAWS, get_law, register_law
    from activecab.errors import InputError
    from activecab.params import default
    from activecab.sweep.tune import SPACE, law_space

    p = default("cabin")
    assert set(law_space(p, "thesis")) == set(SPACE)
    register_law(dataclasses.replace(get_law("thesis"), name="no_design", design_keys=()))
    try:
        with pytest.raises(InputError, match="--law = 'no_design'"):
            law_space(p, "no_design")
    finally:
        LAWS.remove("no_design")


def test_tune_says_plainly_when_no_trial_beat_the_start():
    from activecab.cli.tune import improvement_line
    line = improvement_line(0.0, 4, 2.0)
    assert line.startswith("no trial beat the starting design (4 trials") and "%" not in line
    assert improvement_line(-0.01, 1, 2.0).startswith("no trial beat")
    assert improvement_line(0.123, 8, 2.0).startswith("improvement 12.3 %")
    assert improvement_line(0.1, 8, 2.0, feasible=False).endswith("met every constraint)")


def test_each_law_has_its_own_search_space():
    from activecab.control.laws import get_law, law_names
    from activecab.sweep.tune import law_space

    p = default("cabin")
    for name in law_names():
        space = law_space(p, name)
        keys = {k.partition(".")[2] for k in get_law(name).design_keys}
        assert set(space) <= keys and space, name
        for key, (lo, hi, log) in space.items():
            assert lo < hi and (lo > 0 or not log), (name, key)
            # the law's default design lies inside its range
            assert lo <= getattr(p.control, key) <= hi, (name, key)
    assert "inner_bandwidth_hz" in law_space(p, "lqg")
    assert "hybrid_alpha" in law_space(p, "hybrid")


def test_the_dose_metric_is_both_verdicts_over_their_action_values():
    from activecab.sweep.tune import metric_keys, metric_value

    assert metric_keys("dose") == ("active.comfort.a8", "active.comfort.vdv_day")
    assert metric_value("dose", [0.25, 9.1]) == pytest.approx(1.0)   # VDV governs
    assert metric_value("dose", [0.6, 4.55]) == pytest.approx(1.2)   # A(8) governs
    assert metric_value("a8", [0.3]) == 0.3


@pytest.mark.parametrize("seeds, check, match", [
    ([], [], "--seeds"), ([0, 0], [], "--seeds"), ([0, 1], [1], "--check-seeds"),
    ([0], [2, 2], "--check-seeds")])
def test_seed_sets_are_checked(seeds, check, match):
    from activecab.sweep.tune import check_seed_sets

    with pytest.raises(InputError, match=match):
        check_seed_sets(seeds, check)


def test_tune_on_several_seeds_checks_unseen_ones(client):
    """The objective is the mean over the seeds; the check seeds are run for start and best."""
    short = Scenario(name="short", duration=4.0, speed=1.0, seed=0)
    result = tune(default("cabin"), short, client, budget=3, seed=0, settle_s=0.5,
                  law="skyhook", metric="dose", seeds=[0, 1], check_seeds=[2])
    first = result.trials[0]
    assert [p["metric"] for p in first["per_seed"]] and len(first["per_seed"]) == 2
    assert first["metric"] == pytest.approx(sum(p["metric"] for p in first["per_seed"]) / 2)
    for p in first["per_seed"]:
        assert p["metric"] == pytest.approx(max(p["a8"] / 0.5, p["vdv_day"] / 9.1))
    assert set(result.check) == {"start", "best"}
    assert len(result.check["best"]["per_seed"]) == 1
    # the check runs are those of the same design on seed 2: a direct run agrees
    task = Task(0, {f"control.{k}": v for k, v in result.best.items()}, {}, {},
                {**short.model_dump(), "seed": 2}, ("active",), ("active.comfort.a8",),
                0.5, "test", "skyhook")
    row = run_point(task)
    assert row["outputs"]["active.comfort.a8"] == pytest.approx(
        result.check["best"]["per_seed"][0]["a8"], rel=1e-12)


def test_a_sweep_point_runs_a_python_controller():
    """``[sweep] law = "activecab.control.mpc:MpcPerfectPreview"``: the point runs the MPC
    with the preview of its own drive; an unimportable one is refused by the spec."""
    short = Scenario(name="short", duration=2.0, speed=1.0, seed=0)
    law = "activecab.control.mpc:MpcPerfectPreview"
    task = Task(0, {}, {}, {}, short.model_dump(), ("passive", "active"),
                ("active.comfort.a8", "passive.comfort.a8"), 0.5, "test", law)
    row = run_point(task)
    assert row["error"] is None
    assert 0 < row["outputs"]["active.comfort.a8"] < row["outputs"]["passive.comfort.a8"]


def test_a_sweep_file_naming_a_missing_controller_is_refused(tmp_path):
    from activecab.sweep.spec import load_spec

    f = tmp_path / "s.toml"
    f.write_text('[sweep]\noutputs = ["active.comfort.a8"]\nlaw = "no_such_module:Law"\n'
                 '[parameters]\n"cabin.mass" = [1800.0, 2000.0]\n')
    with pytest.raises(InputError, match="sweep.law"):
        load_spec(f)


def test_design_check_bounds_the_force_loops_and_the_transmissibility(monkeypatch):
    """The force loops' peak sensitivity is within the bound for the defaults and beyond
    it for 50 Hz force loops (a penalty); with a bound on the transmissibility the sine
    tests run on the trial's design, and a bound below what they measure is a penalty of
    exactly max T / T_max - 1."""
    import activecab.sweep.tune as T

    base = {"name": "cabin"}
    ok = T.design_check(base, {}, "lqg")
    assert ok["error"] is None and ok["transmissibility"] is None
    assert ok["force_loop_peak_db"] < T.FORCE_LOOP_PEAK_DB and ok["excess"] == 0.0
    fast = T.design_check(base, {"inner_bandwidth_hz": 50.0}, "lqg")
    assert fast["force_loop_peak_db"] > T.FORCE_LOOP_PEAK_DB and fast["excess"] > 0.0
    monkeypatch.setattr(T, "TRANSMISSIBILITY_BANDS", {"roll": (6.0,), "pitch": (6.0,)})
    checked = T.design_check(base, {}, "lqg", transmissibility_max=0.01)
    top = max(checked["transmissibility"].values())
    assert set(checked["transmissibility"]) == {"roll", "pitch"} and top > 0.01
    assert checked["excess"] == pytest.approx(top / 0.01 - 1.0)
    assert objective(0.5, 50.0, 100.0, 100.0, 620.0, checked["excess"]) == pytest.approx(
        0.5 * (1 + 10 * checked["excess"]))
    bad = T.design_check(base, {"inner_bandwidth_hz": -1.0}, "lqg")
    assert bad["error"] is not None and bad["excess"] is None
