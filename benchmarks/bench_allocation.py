"""Cost per call of each allocation method (the thesis' concern, 4.1.3).

Run: ``PYTHONPATH=src python benchmarks/bench_allocation.py [--n N]``. Prints microseconds
per call; the compiled kernel is also timed inside a compiled loop (the simulation's case),
which excludes the Python call overhead.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from numba import njit

from activecab.control import allocation as al
from activecab.params import default
from activecab.params.flat import mechanics_array


@njit(cache=True)
def _kernel_loop(v, ang, p, out):
    acc = 0.0
    for k in range(v.shape[0]):
        al.closed_form_kernel(v[k, 0], v[k, 1], v[k, 2], ang[k, 0], ang[k, 1], p, out)
        acc += out[0]
    return acc


def _per_call(fn, n) -> float:
    t0 = time.perf_counter()
    for k in range(n):
        fn(k)
    return (time.perf_counter() - t0) / n * 1e6


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=2000)
    n = ap.parse_args().n
    params = default("cabin")
    p = mechanics_array(params)
    rng = np.random.default_rng(0)
    v = rng.normal(size=(n, 3)) * [2e4, 5e3, 5e3]
    ang = rng.uniform(-0.2, 0.2, size=(n, 2))
    sat = v * 3.0  # many of these saturate the bounds
    out = np.empty(4)
    _kernel_loop(v[:2], ang[:2], p, out)  # compile
    al.closed_form_kernel(1.0, 0.0, 0.0, 0.0, 0.0, p, out)
    rows = [
        ("closed_form, compiled, in a compiled loop",
         (lambda: (time.perf_counter(), _kernel_loop(v, ang, p, out), time.perf_counter())),
         None),
        ("closed_form, compiled, called from Python",
         lambda k: al.closed_form_kernel(v[k, 0], v[k, 1], v[k, 2], ang[k, 0], ang[k, 1], p,
                                         out), n),
        ("closed_form, Python (allocate)",
         lambda k: al.allocate(v[k], ang[k, 0], ang[k, 1], params, "closed_form"), n),
        ("pinv (allocate)", lambda k: al.allocate(v[k], ang[k, 0], ang[k, 1], params, "pinv"),
         n),
        ("qp, quadprog (allocate)",
         lambda k: al.allocate(v[k], ang[k, 0], ang[k, 1], params, "qp"), n),
        ("constrained, demand within bounds",
         lambda k: al.allocate(v[k], ang[k, 0], ang[k, 1], params, "constrained"), n),
        ("constrained, x3 demand (often saturated)",
         lambda k: al.allocate(sat[k], ang[k, 0], ang[k, 1], params, "constrained"), n),
    ]
    print(f"allocation cost per call, {n} random demands and angles (cabin geometry)")
    for name, fn, count in rows:
        if count is None:
            t0, _, t1 = fn()
            us = (t1 - t0) / n * 1e6
        else:
            us = _per_call(fn, count)
        print(f"  {name:<45} {us:10.3f} us")


if __name__ == "__main__":
    main()
