"""The sweep file: strict validation, sampling, output keys (no cluster)."""

import numpy as np
import pytest

from activecab.errors import InputError
from activecab.sweep.report import pareto_mask, pareto_columns
from activecab.sweep.spec import load_spec, output_value, parse_spec, points


def spec(**over):
    data = {"sweep": {"outputs": ["active.comfort.a8"]},
            "parameters": {"cabin.mass": [1500.0, 1900.0]}}
    for key, value in over.items():
        table, _, name = key.partition("__")
        if name:
            data.setdefault(table, {})[name.replace("__", ".")] = value
        else:
            data[table] = value
    return data


def test_grid_is_the_cartesian_product_last_fastest():
    s = parse_spec(spec(parameters={"cabin.mass": [1500.0, 1900.0],
                                    "hydraulics.P_s": {"start": 150e5, "stop": 210e5,
                                                       "num": 3}}))
    pts = points(s)
    assert len(pts) == 6
    assert [p["hydraulics.P_s"] for p in pts[:3]] == [150e5, 180e5, 210e5]
    assert [p["cabin.mass"] for p in pts] == [1500.0] * 3 + [1900.0] * 3


def test_latin_hypercube_hits_each_stratum_once_and_is_seeded():
    n = 16
    s = parse_spec(spec(sweep={"outputs": ["active.comfort.a8"],
                               "sampling": "latin_hypercube", "samples": n, "seed": 4},
                        parameters={"cabin.mass": {"distribution": "uniform", "low": 1000.0,
                                                   "high": 2600.0},
                                    "hydraulics.P_s": {"distribution": "loguniform",
                                                       "low": 1e7, "high": 2e7},
                                    "scenario.seed": [0, 1, 2, 3]}))
    pts = points(s)
    mass = np.array([p["cabin.mass"] for p in pts])
    strata = np.floor((mass - 1000.0) / 1600.0 * n).astype(int)
    assert sorted(strata) == list(range(n))  # the Latin-hypercube property
    ps = np.array([p["hydraulics.P_s"] for p in pts])
    strata = np.floor(np.log(ps / 1e7) / np.log(2.0) * n).astype(int)
    assert sorted(strata) == list(range(n))
    assert sorted(p["scenario.seed"] for p in pts) == sorted([0, 1, 2, 3] * 4)
    assert points(s) == pts


def test_random_normal_is_clipped_and_reproducible():
    data = spec(sweep={"outputs": ["active.comfort.a8"], "sampling": "random",
                       "samples": 200, "seed": 1},
                parameters={"cabin.mass": {"distribution": "normal", "mean": 1800.0,
                                           "std": 300.0, "low": 1500.0, "high": 2100.0}})
    pts = [p["cabin.mass"] for p in points(parse_spec(data))]
    assert min(pts) >= 1500.0 and max(pts) <= 2100.0
    assert 1700 < np.mean(pts) < 1900
    assert pts == [p["cabin.mass"] for p in points(parse_spec(data))]


@pytest.mark.parametrize("data,where", [
    (spec(sweep={"outputs": ["active.comfort.a8"], "workers": 3}), "sweep.workers"),
    (spec(extra={"a": 1}), "extra"),
    (spec(parameters={"cabin.weight": [1.0]}), "parameters.cabin.weight"),
    (spec(parameters={"chassis.mass": [1.0]}), "parameters.chassis.mass"),
    (spec(parameters={"scenario.name": ["x"]}), "parameters.scenario.name"),
    (spec(parameters={"cabin.mass": {"start": 1.0, "stop": 2.0, "num": 0}}),
     "parameters.cabin.mass"),
    (spec(parameters={"cabin.mass": {"start": 1.0, "stop": 2.0, "step": 1}}),
     "parameters.cabin.mass"),
    (spec(parameters={"cabin.mass": []}), "parameters.cabin.mass"),
    (spec(parameters={"cabin.mass": {"distribution": "uniform", "low": 1.0, "high": 2.0}}),
     "parameters.cabin.mass"),  # a distribution on a grid
    (spec(sweep={"outputs": ["active.comfort.a8"], "sampling": "random"}), "sweep.samples"),
    (spec(sweep={"outputs": ["active.comfort.a8"], "sampling": "sobol"}), "sweep.sampling"),
    (spec(sweep={"outputs": ["locked.comfort.a8"]}), "sweep.outputs"),
    (spec(sweep={"outputs": ["active.comfrt.a8"]}), "sweep.outputs"),
    (spec(sweep={"outputs": ["semi.comfort.a8"]}), "sweep.outputs"),
    (spec(sweep={"outputs": ["active.comfort.a8"], "controllers": ["semi"]}),
     "sweep.controllers"),
    (spec(fixed={"cabin.mass": 1800.0}), "fixed.cabin.mass"),
])
def test_refusals_name_the_key(data, where):
    with pytest.raises(InputError) as info:
        parse_spec(data, "s.toml")
    msg = str(info.value)
    assert "\n" not in msg and msg.startswith("s.toml: ") and where in msg


def test_distribution_bounds_refused():
    for dist in ({"distribution": "loguniform", "low": 0.0, "high": 1.0},
                 {"distribution": "normal", "mean": 1.0},
                 {"distribution": "uniform", "low": 2.0, "high": 1.0}):
        data = spec(sweep={"outputs": ["active.comfort.a8"], "sampling": "random",
                           "samples": 3}, parameters={"cabin.mass": dist})
        with pytest.raises(InputError, match="parameters.cabin.mass"):
            parse_spec(data, "s.toml")


def test_load_spec_file_errors(tmp_path):
    with pytest.raises(InputError, match="cannot read"):
        load_spec(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[sweep\n")
    with pytest.raises(InputError, match="not valid TOML"):
        load_spec(bad)
    good = tmp_path / "good.toml"
    good.write_text('[sweep]\noutputs = ["active.comfort.a8"]\n[parameters]\n'
                    '"scenario.seed" = [0, 1]\n')
    assert len(points(load_spec(good))) == 2


def test_output_value_index_and_worst_cylinder():
    summary = {"active": {"stroke": {"max_abs_mm": [1.0, 4.0, 2.0, 3.0]},
                          "comfort": {"a8": 0.5}}}
    assert output_value(summary, "active.stroke.max_abs_mm") == 4.0
    assert output_value(summary, "active.stroke.max_abs_mm[2]") == 2.0
    assert output_value(summary, "active.comfort.a8") == 0.5
    with pytest.raises(InputError, match="aw_q"):
        output_value(summary, "active.comfort.aw_q")
    with pytest.raises(InputError, match="index"):
        output_value(summary, "active.stroke.max_abs_mm[7]")


def test_pareto_mask_against_brute_force():
    rng = np.random.default_rng(3)
    v = rng.random((60, 3))
    mask = pareto_mask(v)
    for i in range(len(v)):
        dominated = any(np.all(v[j] <= v[i]) and np.any(v[j] < v[i])
                        for j in range(len(v)) if j != i)
        assert mask[i] == (not dominated)
    assert pareto_columns(["active.comfort.aw_z", "active.stroke.max_abs_mm",
                           "active.flow.peak_total_lpm"]) is not None
    assert pareto_columns(["active.comfort.aw_z"]) is None
