"""The design and excitation caches of a sweep's worker change no result, bit for bit."""

import math

import pyarrow.parquet as pq

from activecab.control.modal import modal_designs
from activecab.control.outer import _controller_array, controller_array
from activecab.params import default
from activecab.sweep import run
from activecab.sweep.run import run_point, tasks, write_table
from activecab.sweep.spec import parse_spec

OUTPUTS = ["active.comfort.a8", "active.comfort.aw_z", "active.stroke.max_abs_mm",
           "active.flow.peak_total_lpm", "locked.comfort.aw_z"]
SPEC = parse_spec({"sweep": {"controllers": ["locked", "active"], "outputs": OUTPUTS,
                             "settle_s": 0.5},
                   "fixed": {"scenario.duration": 2.0, "scenario.speed": 1.0},
                   "parameters": {"cabin.mass": [1500.0, 1900.0], "scenario.seed": [0, 1]}},
                  "cache.toml")


def _clear():
    modal_designs.cache_clear()
    _controller_array.cache_clear()
    run._cached_motion.cache_clear()


def _table(path):
    rows = pq.read_table(path).to_pylist()
    return [{k: v for k, v in r.items() if k not in ("wall_time_s", "loop_wall_s")}
            for r in rows]


def test_a_sweep_with_the_caches_gives_the_table_without_them(tmp_path, monkeypatch):
    todo = tasks(SPEC)
    _clear()
    monkeypatch.setenv("ACTIVECAB_DESIGN_CACHE", "1")
    cached = [run_point(t) for t in todo]
    assert modal_designs.cache_info().hits >= 2       # the second seed of each mass
    assert _controller_array.cache_info().hits == 2
    assert run._cached_motion.cache_info().hits == 2  # the second mass of each seed
    monkeypatch.setenv("ACTIVECAB_DESIGN_CACHE", "0")
    info = modal_designs.cache_info()
    plain = [run_point(t) for t in todo]
    assert modal_designs.cache_info() == info         # not used
    assert all(r["error"] is None for r in cached + plain)
    a = _table(write_table(cached, SPEC, tmp_path / "cached.parquet"))
    b = _table(write_table(plain, SPEC, tmp_path / "plain.parquet"))
    assert a == b  # floats compared exactly
    assert all(math.isfinite(r["active.comfort.a8"]) for r in a)


def test_a_cached_design_is_returned_as_a_copy():
    p = default("cabin")
    first = controller_array(p)
    first[:] = 0.0
    assert controller_array(p).any()
    designs = modal_designs(p)
    designs.clear()
    assert len(modal_designs(p)) == 3
