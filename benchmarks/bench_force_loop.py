"""Benchmark: 60 s of four cylinders under the 500 Hz IMC force loop.

Each cylinder carries a quarter of the suspended mass and tracks its weight plus a 1 kN
sine (1, 1.5, 2 and 2.5 Hz, ramped in over two periods) from rest at mid-stroke; the
plant is integrated by ROS2 at 1e-4 s (:mod:`activecab.hydraulics.single`). Prints
simulated seconds per second of wall time (after a warm-up run that compiles the
kernels), with the Jacobian refreshed once per sample and at every step.

    PYTHONPATH=src python benchmarks/bench_force_loop.py [--seconds 60] [--dt 1e-4]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from activecab.control.force import design_imc, new_controller_state, run_force_loops
from activecab.hydraulics.linear import quarter_load
from activecab.hydraulics.single import Log, One, load_array, new_work
from activecab.params import default
from activecab.params.flat import cylinder_array, hydraulics_array
from activecab.hydraulics.single import rest_state
from activecab.studies.hydraulics import sine_reference


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--dt", type=float, default=1e-4)
    args = ap.parse_args()
    params = default("cabin")
    design = design_imc(params)
    c, h = cylinder_array(params), hydraulics_array(params)
    m, f_e = quarter_load(params)
    freqs = np.array([1.0, 1.5, 2.0, 2.5])
    amp = params.control.tracking_amplitude
    ts = design.ts
    n_sub = max(1, round(ts / args.dt))

    def run(seconds, jac_every):
        n = int(round(seconds / ts))
        t = np.arange(n) * ts
        ref = np.column_stack([sine_reference(f_e, amp, f, t, 2.0) for f in freqs])
        y = np.vstack([rest_state(params, m) for _ in freqs])
        loads = np.tile(load_array(m, f_e), (4, 1))
        cs = new_controller_state(design, 4)
        log = np.zeros((n, 4, Log.SIZE))
        work = np.stack([new_work() for _ in range(4)])
        t0 = time.perf_counter()
        run_force_loops(y, design.packed, cs, ref, n_sub, ts / n_sub, c, h, loads, work, log,
                        jac_every)
        return time.perf_counter() - t0, log

    for jac_every, label in ((n_sub, "Jacobian once per sample (default)"),
                             (1, "Jacobian every step")):
        run(0.1, jac_every)  # compile
        wall, log = run(args.seconds, jac_every)
        assert loads_ok(log)
        print(f"four cylinders, {args.seconds:g} s simulated, force loop 500 Hz, ROS2 dt "
              f"{ts / n_sub:g} s, {label}: wall {wall:.2f} s, "
              f"{args.seconds / wall:.1f} simulated s per wall s")


def loads_ok(log) -> bool:
    """The run stayed physical (finite, within the stroke)."""
    return bool(np.all(np.isfinite(log)) and np.all(log[:, :, Log.X] >= 0.0))


if __name__ == "__main__":
    main()
