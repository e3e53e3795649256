"""Benchmark: the compiled loop's speed does not depend on which registered law it calls.

Runs 300 s of the forest drive with the thesis' law and with a law registered from this
file (a stroke spring-damper around the static load, the laws' interface at its
smallest), alternating, and prints simulated seconds per wall second of the compiled
loop for each and their ratio. The kernel is compiled once for every law (numba's
first-class function type): the law is one indirect call per outer sample.
"""

import numpy as np
from numba import njit

from activecab import excitation
from activecab.control.estimate import Est
from activecab.control.interface import LAW_STEP, BuiltLaw, Law
from activecab.control.laws import register_law
from activecab.mechanics.frame import static_forces
from activecab.params import default
from activecab.simulation.cascade import Cascade


def _build(params, options):
    coef = np.zeros(6)
    coef[0], coef[1] = 3.0e4, 3.0e3
    coef[2:6] = static_forces(params)
    return BuiltLaw(coef, np.zeros(1))


@njit(cache=True)
def _reset(coef, state, meas, est, pm):
    state[0] = 0.0


@njit(LAW_STEP, cache=True)
def _step(coef, state, meas, est, pm, forces):
    for i in range(4):
        forces[i] = coef[2 + i] - coef[0] * est[Est.S1 + i] - coef[1] * est[Est.SD1 + i]


def main(duration: float = 300.0) -> None:
    register_law(Law("bench_spring", "stroke spring-damper (benchmark)", _build, _reset, _step))
    p = default("cabin")
    motion = excitation.build(p, duration=duration, speed=0.6, seed=0)
    for law in ("thesis", "bench_spring"):  # compile or load the caches
        Cascade(p, excitation.build(p, duration=2.0), "active", law=law).run()
    speed = {"thesis": [], "bench_spring": []}
    for _ in range(2):
        for law in speed:
            run = Cascade(p, motion, "active", law=law).run()
            speed[law].append((duration + run.settings.settle_s) / run.wall_time_s)
    for law, s in speed.items():
        print(f"law {law}: {max(s):,.0f} simulated s per wall s in the compiled loop "
              f"(best of {len(s)})")
    print(f"ratio bench_spring / thesis: {max(speed['bench_spring']) / max(speed['thesis']):.2f}")


if __name__ == "__main__":
    main()
