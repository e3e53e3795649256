"""The Python API (``activecab.simulate`` and its result objects) against the machinery it
wraps: the same summary as ``run_main_job``, the same files as ``activecab simulate``,
xarray and pandas views with units, law validation and Python laws."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import activecab
from activecab.errors import InputError
from activecab.mechanics.frame import static_forces
from activecab.params import default, from_mapping
from activecab.simulation.scenario import load_scenario
from activecab.studies.main_job import build_excitation, run_main_job

SRC = Path(__file__).resolve().parents[1] / "src"
DURATION, SEED = 3.0, 3
WALL = {"wall_time_s", "sim_seconds_per_wall_second"}


def _drop_wall(d):
    if isinstance(d, dict):
        return {k: _drop_wall(v) for k, v in d.items() if k not in WALL}
    return d


@pytest.fixture(scope="module")
def result():
    return activecab.simulate("cabin", duration=DURATION, seed=SEED)


def test_import_activecab_is_cheap():
    code = ("import sys, activecab, activecab.control, activecab.simulation\n"
            "activecab.load_params; activecab.SimulationResult\n"
            "heavy = [m for m in ('numba', 'matplotlib', 'control', 'xarray', 'pandas',\n"
            "         'activecab.simulation.kernel') if m in sys.modules]\n"
            "print(','.join(heavy))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env={"PYTHONPATH": str(SRC), "PATH": ""}, check=True)
    assert proc.stdout.strip() == ""


def test_package_faces_export_what_the_readme_uses():
    for name in ("simulate", "load_params", "law_names", "SimulationResult",
                 "VariantResult", "OuterController"):
        assert name in activecab.__all__ and getattr(activecab, name) is not None
    from activecab.control import OuterController, allocate, law_names  # noqa: F401
    from activecab.simulation import (Cascade, Settings, TimeSeries,  # noqa: F401
                                      run_with_controller)
    with pytest.raises(AttributeError):
        activecab.no_such_name  # noqa: B018


def test_summary_is_that_of_run_main_job(result):
    p = default("cabin")
    motion = build_excitation(p, load_scenario(None), duration=DURATION, seed=SEED)
    job = run_main_job(p, motion, ("locked", "passive", "active"), seed=SEED)
    assert _drop_wall(result.summary) == _drop_wall(json.loads(json.dumps(
        job.summary, default=float)))
    assert result.variants == ("locked", "passive", "active")
    assert result["active"].summary is result.summary["active"]
    assert result.law == "thesis"
    assert result.summary["law"] == {"name": "thesis", "kind": "registered"}
    assert list(result) == list(result.variants) and "passive" in result


def test_every_summary_number_has_a_unit(result):
    units = result["active"].units
    assert units["comfort.aw_z"] == "m/s^2" and units["comfort.aw_roll"] == "rad/s^2"
    assert units["comfort.vdv_z"] == "m/s^1.75" and units["comfort.crest_z"] == "1"
    assert units["stroke.max_abs_mm"] == "mm" and units["flow.mean_total_lpm"] == "l/min"
    assert units["power.mean_supply_kw"] == "kW" and units["force.peak_n"] == "N"
    assert units["band_rms.z_1_3hz"] == "m/s^2" and units["band_rms.roll_1_3hz"] == "rad/s^2"
    assert units["motion.rms_upper.roll_deg"] == "deg" and units["wall_time_s"] == "s"
    assert units["comfort.a8_verdict"] == "" and units["warnings"] == ""
    for key, unit in units.items():
        value = result["active"].value(key)
        if isinstance(value, (float, int)) and not isinstance(value, bool):
            assert unit, key
    assert result.units["excitation.duration"] == "s"
    assert result["active"].value("comfort.aw_z") == result.summary["active"]["comfort"]["aw_z"]
    with pytest.raises(InputError, match="dotted key"):
        result["active"].value("comfort.nope")
    with pytest.raises(InputError, match="one of locked, passive, active"):
        result["semi"]


def test_to_xarray_has_cylinders_units_and_provenance(result, tmp_path):
    ds = result["active"].to_xarray()
    ts = result["active"].timeseries
    assert dict(ds.sizes) == {"time": ts.t.size, "cylinder": 4}
    assert ds["cylinder"].values.tolist() == [1, 2, 3, 4]
    assert ds["corner"].values.tolist() == ["FL", "FR", "RL", "RR"]
    assert ds["x_cyl"].dims == ("time", "cylinder") and ds["phi"].dims == ("time",)
    assert ds["time"].attrs["units"] == "s"
    for name, var in ds.data_vars.items():
        assert var.attrs["units"] == ts.series[name].unit and var.attrs["long_name"], name
    assert ds["p_a"].attrs["units"] == "Pa"
    assert ds.attrs["controller"] == "active" and ds.attrs["variant"] == "active"
    assert f"seed {SEED}" in ds.attrs["excitation"]
    np.testing.assert_array_equal(ds["force"].sel(cylinder=3).values, ts["force"][:, 2])
    ds.to_netcdf(tmp_path / "a.nc", engine="scipy")  # the attributes are storable
    both = result.to_xarray()
    assert both["variant"].values.tolist() == ["locked", "passive", "active"]
    assert both["x_cyl"].dims == ("variant", "time", "cylinder")
    np.testing.assert_array_equal(both["phi"].sel(variant="passive").values,
                                  result["passive"].timeseries["phi"])


def test_to_pandas_has_a_column_per_series_and_cylinder(result):
    df = result["passive"].to_pandas()
    ts = result["passive"].timeseries
    assert df.index.name == "time" and len(df) == ts.t.size
    for name, s in ts.series.items():
        if s.values.ndim == 1:
            assert name in df.columns
        else:
            assert [f"{name}_{i}" for i in (1, 2, 3, 4)] == [
                c for c in df.columns if c.rpartition("_")[0] == name and
                c.rpartition("_")[2].isdigit()]
    assert df.attrs["units"]["x_cyl_2"] == "m" and df.attrs["units"]["phi"] == "rad"
    np.testing.assert_array_equal(df["x_cyl_4"].to_numpy(), ts["x_cyl"][:, 3])
    wide = result.to_pandas()
    assert wide[("active", "phi")].size == ts.t.size
    table = result.table()
    assert list(table.columns) == ["locked", "passive", "active", "unit"]
    assert table.loc["comfort.aw_z", "unit"] == "m/s^2"
    assert table.loc["stroke.max_abs_mm", "active"] == max(
        result.summary["active"]["stroke"]["max_abs_mm"])


def test_report_and_folder_are_those_of_the_command(result, tmp_path):
    from activecab.cli import main
    import inspect

    from activecab.cli import simulate as cli_simulate

    # one writer for both (the bytes were compared when it moved out of the command); the
    # command imports them when it runs, so that building the parser stays cheap
    source = inspect.getsource(cli_simulate._simulate)
    assert "run_variants" in source and '"out": out' in source  # the runs stream into out
    assert "from activecab.report.simulation_report import write_simulation_report" in source
    cli = tmp_path / "cli"
    assert main(["simulate", "--duration", str(DURATION), "--seed", str(SEED),
                 "--out", str(cli), "--no-report"]) == 0
    api = result.save(tmp_path / "api", report=False)
    assert {p.name for p in api.iterdir()} == {p.name for p in cli.iterdir()}
    import pyarrow.parquet as pq
    assert pq.read_table(api / "flows.parquet").equals(pq.read_table(cli / "flows.parquet"))
    a, c = (json.loads((d / "summary.json").read_text()) for d in (api, cli))
    assert _drop_wall(a) == _drop_wall(c)
    from activecab.simulation.results import read_netcdf
    np.testing.assert_array_equal(read_netcdf(api / "active.nc")["p_a"],
                                  read_netcdf(cli / "active.nc")["p_a"])
    path = result.report(api)  # a folder gets report.html inside
    assert path == api / "report.html"
    html = path.read_text()
    assert html.count("data:image/png;base64,") >= 7 and f"seed {SEED}" in html


def test_laws_are_validated():
    assert "thesis" in activecab.law_names()
    with pytest.raises(InputError, match="law = 'nope': one of .*thesis"):
        activecab.simulate(duration=1.0, law="nope")
    with pytest.raises(InputError, match="module:Class of an importable module"):
        activecab.resolve_law("activecab.no_such_module:Law")
    with pytest.raises(InputError, match="update"):
        activecab.resolve_law("fractions:Fraction")
    with pytest.raises(InputError, match="law"):
        activecab.resolve_law(42)
    with pytest.raises(InputError, match="include 'active'"):
        activecab.simulate(duration=1.0, law=_Recorder, variants=["passive"])
    with pytest.raises(InputError, match="variants = 'semi'"):
        activecab.simulate(duration=1.0, variants=["semi"])
    with pytest.raises(InputError, match="plant"):
        activecab.simulate(duration=1.0, plant="fancy")
    with pytest.raises(InputError, match="--duration"):
        activecab.simulate(duration=-1.0)


def test_law_names_come_from_the_registry():
    import dataclasses

    from activecab.control.laws import LAWS, get_law, register_law

    law = register_law(dataclasses.replace(get_law("thesis"), name="thesis_copy"))
    try:
        assert activecab.law_names() == ("thesis", "skyhook", "hybrid", "lqg", "thesis_copy")
        assert activecab.resolve_law("thesis_copy", default("frame")) == ("thesis_copy", None)
        with pytest.raises(InputError, match="one of thesis, skyhook, hybrid, lqg, thesis_copy"):
            activecab.resolve_law("nope")
    finally:
        LAWS.remove(law.name)


class _Recorder:
    """Holds the static forces and records what it is given."""

    def __init__(self, params):
        self.forces = static_forces(params)
        self.calls = []

    def update(self, t, measurements):
        self.calls.append((t, measurements))
        return self.forces


class _NoArgs:
    def update(self, t, measurements):
        return np.zeros(4)


def test_module_class_strings_instantiate_with_or_without_params(tmp_path, monkeypatch):
    (tmp_path / "my_laws.py").write_text(
        "class WithParams:\n"
        "    def __init__(self, params):\n"
        "        self.name = params.name\n"
        "    def update(self, t, measurements):\n"
        "        return [0.0] * 4\n"
        "class NoArgs:\n"
        "    def update(self, t, measurements):\n"
        "        return [0.0] * 4\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    name, law = activecab.resolve_law("my_laws:WithParams", default("frame"))
    assert name == "my_laws:WithParams" and law.name == "frame"
    _, law = activecab.resolve_law("my_laws:NoArgs")
    assert type(law).__name__ == "NoArgs"
    name, law = activecab.resolve_law(_NoArgs)
    assert name.endswith("_NoArgs") and isinstance(law, _NoArgs)


def test_a_python_law_receives_the_measurements_and_drives_active():
    # open-loop unstable in roll and pitch, but slowly (2.5 rad/s); the stroke guard, which
    # acts on a Python law's references too, off so that they are the law's alone
    p = from_mapping({"name": "cabin", "control": {"stroke_guard": False}})
    law = _Recorder(p)
    r = activecab.simulate(p, duration=2.0, seed=1, law=law, variants=("passive", "active"))
    n_outer = int(round(2.0 / p.control.outer_ts)) + 1
    assert len(law.calls) == n_outer
    t0, m = law.calls[0]
    assert t0 == pytest.approx(0.0, abs=1e-9)
    assert set(m) >= {"gyro", "inclinometer", "positions", "accelerometer", "estimate",
                      "accelerometer_upper", "pressures", "gyro_r", "acc_upper"}
    assert m["estimate"]["strokes"].shape == (4,) and "v_abs" in m["estimate"]
    assert m["positions"].shape == (4,) and m["gyro"].shape == (2,)
    assert r.variants == ("passive", "active")
    assert r.summary["law"] == {"name": f"{__name__}._Recorder", "kind": "python"}
    ts = r["active"].timeseries
    assert ts.attrs["law"] == r.law
    late = ts.t > 2 * p.control.outer_ts
    assert np.allclose(ts["force_ref"][late], static_forces(p))
    assert r.summary["sim_seconds_per_wall_second"] > 0
    assert "comfort" in r["active"].summary and "force" in r["active"].summary


def test_load_params_takes_names_files_mappings_and_sets(tmp_path):
    assert activecab.load_params("frame").base == "frame"
    assert activecab.load_params(None).name == "cabin"
    f = tmp_path / "mine.toml"
    f.write_text('base = "cabin"\n[cabin]\nmass = 1900.0\n')
    assert activecab.load_params(f).cabin.mass == 1900.0
    assert activecab.load_params(str(f)).name == "mine"
    assert activecab.load_params({"cabin": {"mass": 1800.0}}).cabin.mass == 1800.0
    p = default("cabin")
    assert activecab.load_params(p) is p
    with pytest.raises(InputError, match="cannot read"):
        activecab.load_params(tmp_path / "missing.toml")
    with pytest.raises(InputError):
        activecab.load_params(3.0)


def test_the_command_line_names_a_python_law_as_file_or_module(tmp_path, monkeypatch, capsys):
    from activecab.cli import main

    (tmp_path / "hold_law.py").write_text(
        "from activecab.mechanics.frame import static_forces\n"
        "class Hold:\n"
        "    def __init__(self, params):\n"
        "        self.f = static_forces(params)\n"
        "    def update(self, t, measurements):\n"
        "        return self.f\n")
    out = tmp_path / "out"
    law = f"{tmp_path / 'hold_law.py'}:Hold"
    assert main(["simulate", "--duration", "2", "--controller", "active", "--law", law,
                 "--out", str(out), "--no-report", "--json"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["law"] == {"name": law, "kind": "python"}
    assert list(s)[-4:] == ["active", "wall_time_s", "sim_seconds_per_wall_second", "units"]
    monkeypatch.chdir(tmp_path)  # a module beside you, as `python -m` finds it
    assert activecab.resolve_law("hold_law:Hold")[0] == "hold_law:Hold"
    capsys.readouterr()
    assert main(["simulate", "--duration", "2", "--law", "nope", "--out", str(out)]) == 2
    assert "law = 'nope': one of thesis" in capsys.readouterr().err


def test_scenarios_and_excitations_in_their_forms(tmp_path):
    from activecab import excitation

    r = activecab.simulate(scenario={"duration": 2.5, "speed": 0.5, "seed": 4},
                           variants="passive")
    e = r.summary["excitation"]
    assert (e["duration"], e["speed"], e["seed"], r.summary["sensor_seed"]) == (2.5, 0.5, 4, 4)
    f = tmp_path / "s.toml"
    f.write_text("[scenario]\nduration = 2.5\nseed = 2\n")
    assert activecab.simulate(scenario=f, variants=["passive"]).summary["excitation"][
        "seed"] == 2
    motion = excitation.build(default("cabin"), duration=2.5, seed=5)
    r = activecab.simulate(excitation=motion, seed=7, variants=["locked"])
    assert r.motion is motion and r.summary["sensor_seed"] == 7 and r.variants == ("locked",)
    with pytest.raises(InputError, match="not with a motion"):
        activecab.simulate(excitation=motion, duration=2.0)
    with pytest.raises(InputError, match="scenario"):
        activecab.simulate(scenario={"duration": -1.0})
