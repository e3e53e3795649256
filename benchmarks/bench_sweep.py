"""Benchmark: sweep throughput against the compiled loop, with and without the caches.

A sweep of 40 points x 10 s of forest drive (+0.5 s settling), active cascade, on 2 local
Dask workers (cluster start-up excluded, workers warmed up), run twice: with the worker's
design and excitation caches off (``ACTIVECAB_DESIGN_CACHE=0``, as before the caches) and
on. Two sweeps:

- ``seeds``: 2 cabin masses x 20 terrain seeds (2 distinct designs, 20 excitations);
- ``designs``: 40 cabin masses (Latin hypercube; every point its own design).

Each sweep's simulated seconds per wall second is set against one ``activecab simulate
--hardware active --duration 10`` run's compiled-loop speed (``summary.json``'s
``sim_seconds_per_wall_second``), measured in the same session; the ratio is printed.
Each figure is the best of ``REPEAT`` (2) runs: the two cores are shared.
"""

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from activecab.sweep.run import cluster_client, run_sweep, warm_up
from activecab.sweep.spec import parse_spec

REPEAT = 2
OUTPUTS = ["active.comfort.aw_z", "active.stroke.max_abs_mm", "active.flow.peak_total_lpm"]
SWEEPS = {
    "seeds": {"cabin.mass": [1500.0, 1900.0], "scenario.seed": list(range(20))},
    "designs": {"cabin.mass": {"distribution": "uniform", "low": 1400.0, "high": 2400.0}},
}


def spec(name: str):
    sweep = {"name": name, "controllers": ["active"], "settle_s": 0.5, "outputs": OUTPUTS}
    if name == "designs":
        sweep.update(sampling="latin_hypercube", samples=40, seed=1)
    return parse_spec({"sweep": sweep, "fixed": {"scenario.duration": 10.0,
                                                 "scenario.speed": 1.0},
                       "parameters": SWEEPS[name]}, f"bench_sweep {name}")


def sweep_speed(name: str, cache: bool, workers: int) -> tuple[float, float]:
    """Simulated s per wall s of a sweep and its wall time (s)."""
    os.environ["ACTIVECAB_DESIGN_CACHE"] = "1" if cache else "0"  # the workers inherit it
    s = spec(name)
    with cluster_client(workers=workers) as client:
        warm_up(client)
        with tempfile.TemporaryDirectory() as out:
            result = run_sweep(s, out, client)
    assert result.failed == 0 and len(result.rows) == 40, result.failed
    return result.simulated_s / result.wall_time_s, result.wall_time_s


def loop_speed() -> float:
    """One ``simulate --hardware active --duration 10`` run's compiled-loop speed."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "sim"
        subprocess.run([sys.executable, "-c", "from activecab.cli import main; main()",
                        "simulate", "--hardware", "active", "--duration", "10",
                        "--no-report", "--out", str(out)], check=True,
                       capture_output=True)
        return json.loads((out / "summary.json").read_text())["sim_seconds_per_wall_second"]


def main(workers: int = 2) -> None:
    loop = max(loop_speed() for _ in range(REPEAT + 1))
    print(f"one simulate --hardware active run (10 s): compiled loop {loop:,.0f} simulated "
          "s per wall s")
    for name in SWEEPS:
        for cache in (False, True):
            speed, wall = max(sweep_speed(name, cache, workers) for _ in range(REPEAT))
            print(f"sweep {name!r} (40 points x 10 s, {workers} workers), caches "
                  f"{'on ' if cache else 'off'}: {wall:.1f} s wall, {speed:,.1f} simulated s "
                  f"per wall s, ratio to the loop {speed / loop:.3f}")


if __name__ == "__main__":
    main()
