"""Benchmark: the compiled 3-DOF right-hand side and a valve-closed run.

Prints the cost of one right-hand-side evaluation and the simulated seconds per wall
second of the valve-closed plant (RK4, 1e-4 s steps, 60 s of lower-frame roll).
"""

import math
import time

import numpy as np

from activecab.excitation.signals import sine
from activecab.mechanics.frame import frame_derivatives, static_forces
from activecab.params import default
from activecab.params.flat import mechanics_array
from activecab.studies.valve_closed import valve_closed_response


def main() -> None:
    p = default("cabin")
    pm = mechanics_array(p)
    x, f, w, dx = np.full(8, 0.01), static_forces(p), np.zeros(6), np.empty(8)
    frame_derivatives(x, f, w, pm, dx)  # compile
    n = 200_000
    t0 = time.perf_counter()
    for _ in range(n):
        frame_derivatives(x, f, w, pm, dx)
    per_call = (time.perf_counter() - t0) / n
    print(f"frame_derivatives from Python: {per_call * 1e6:.2f} us per call "
          "(includes the Python-to-numba call overhead)")

    motion = sine("roll", math.radians(3), 2.0, 60.0)
    valve_closed_response(p, sine("roll", math.radians(3), 2.0, 1.0))  # compile
    t0 = time.perf_counter()
    valve_closed_response(p, motion)
    wall = time.perf_counter() - t0
    steps = 60.0 / 1e-4
    print(f"valve-closed plant, 60 s simulated in {wall:.3f} s wall: "
          f"{60.0 / wall:,.0f} simulated s per wall s ({wall / steps * 1e9:.0f} ns per RK4 step)")


if __name__ == "__main__":
    main()
