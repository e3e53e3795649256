"""Benchmark: start-up of the command line, and a first run against a warm one.

Prints the CPU time (user + system of the child process, ``resource.getrusage
(RUSAGE_CHILDREN)``; the best of three) of ``activecab --help``, ``activecab simulate
--help`` and a refusal by argparse (``simulate --duration x``); then the wall and CPU time
of a 10 s ``activecab simulate`` (locked, passive, active, with the report), with numba's
cache in an empty folder (``NUMBA_CACHE_DIR``):

- cold: nothing compiled, the run compiles every kernel it calls;
- after the install step: ``python -m activecab.warm`` (what ``make install`` runs after
  ``pip install``) into a second empty folder, then the first run;
- warm: the same run again.
"""

import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CLI = [sys.executable, "-c", "import sys; from activecab.cli import main; sys.exit(main())"]


def _child_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run(argv: list[str], env: dict | None = None, check: bool = True) -> tuple[float, float]:
    """Wall and CPU time (s) of a child process."""
    c0, w0 = _child_cpu(), time.perf_counter()
    proc = subprocess.run(argv, env=env, capture_output=True, text=True)
    wall, cpu = time.perf_counter() - w0, _child_cpu() - c0
    if check and proc.returncode != 0:
        raise RuntimeError(f"{argv} failed ({proc.returncode}): {proc.stderr[-2000:]}")
    return wall, cpu


def main() -> None:
    for label, args, ok in (("activecab --help", ["--help"], True),
                            ("activecab simulate --help", ["simulate", "--help"], True),
                            ("refusal: simulate --duration x", ["simulate", "--duration", "x"],
                             False)):
        cpu = min(run(CLI + args, check=ok)[1] for _ in range(3))
        print(f"{label}: {cpu:.3f} s CPU")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        sim = CLI + ["simulate", "--duration", "10", "--overwrite", "--out", str(tmp / "out")]
        cold = {**os.environ, "NUMBA_CACHE_DIR": str(tmp / "cache_cold")}
        wall, cpu = run(sim, cold)
        print(f"simulate 10 s, cold (empty numba cache): {wall:.1f} s wall, {cpu:.1f} s CPU")
        fresh = {**os.environ, "NUMBA_CACHE_DIR": str(tmp / "cache_installed")}
        wall, cpu = run([sys.executable, "-m", "activecab.warm"], fresh)
        print(f"install step (python -m activecab.warm, empty cache): {wall:.1f} s wall, "
              f"{cpu:.1f} s CPU")
        first = run(sim, fresh)
        print(f"simulate 10 s, first run after the install step: {first[0]:.1f} s wall, "
              f"{first[1]:.1f} s CPU")
        warm = run(sim, fresh)
        print(f"simulate 10 s, warm (second run): {warm[0]:.1f} s wall, {warm[1]:.1f} s CPU")
        print(f"first / warm: {first[0] / warm[0]:.2f} (wall), {first[1] / warm[1]:.2f} (CPU)")


if __name__ == "__main__":
    main()
