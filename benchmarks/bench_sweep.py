"""Benchmark: a sweep of 200 short active simulations on a local Dask cluster.

200 points (10 cabin masses x 20 terrain seeds), each 5 s of forest drive after 0.5 s of
settling, with the sweep's own task (:func:`activecab.sweep.run.run_point`: excitation,
active cascade, summary). Prints simulated seconds per wall second of the whole sweep on
2 worker processes (cluster start-up excluded, workers warmed up), and the speed-up over
running the same tasks one after another in this process.
"""

import tempfile
import time

from activecab.sweep.run import cluster_client, run_point, run_sweep, tasks, warm_up
from activecab.sweep.spec import parse_spec

SPEC = {
    "sweep": {"name": "benchmark", "controllers": ["active"], "settle_s": 0.5,
              "outputs": ["active.comfort.aw_z", "active.stroke.max_abs_mm",
                          "active.flow.peak_total_lpm"]},
    "fixed": {"scenario.duration": 5.0, "scenario.speed": 1.0},
    "parameters": {"cabin.mass": {"start": 1200.0, "stop": 2100.0, "num": 10},
                   "scenario.seed": list(range(20))},
}


def main(workers: int = 2) -> None:
    spec = parse_spec(SPEC, "bench_sweep")
    todo = tasks(spec)
    run_point(todo[0])  # compile / load the kernels' cache here
    t0 = time.perf_counter()
    serial = [run_point(t) for t in todo]
    t_serial = time.perf_counter() - t0
    simulated = sum(r["simulated_s"] for r in serial)
    with cluster_client(workers=workers) as client:
        warm_up(client)
        with tempfile.TemporaryDirectory() as out:
            result = run_sweep(spec, out, client)
    assert result.failed == 0 and len(result.rows) == len(todo)
    print(f"{len(todo)} simulations of 5 s (+0.5 s settling), active cascade, "
          f"{simulated:.0f} simulated s")
    loop = sum(r["loop_wall_s"] for r in serial)
    print(f"per point {t_serial / len(todo) * 1e3:.0f} ms, of which {loop / len(todo) * 1e3:.0f} "
          "ms in the compiled loop (the rest: excitation, controller design, summary)")
    print(f"one after another: {t_serial:.1f} s wall, {simulated / t_serial:,.0f} simulated s "
          f"per wall s")
    print(f"Dask, {workers} workers: {result.wall_time_s:.1f} s wall, "
          f"{result.simulated_s / result.wall_time_s:,.0f} simulated s per wall s, speed-up "
          f"{t_serial / result.wall_time_s:.2f}x")


if __name__ == "__main__":
    main()
