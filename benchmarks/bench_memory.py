"""Benchmark: peak memory against duration of ``activecab simulate --hardware active``.

Each duration (default 600, 3600 and 28,800 s; ``ACTIVECAB_BENCH_DURATIONS`` as a
comma-separated list overrides) runs in a child process of its own, the command as a user
types it with ``--no-report`` into a temporary folder; the child's peak resident set size
comes from ``os.wait4`` (what ``/usr/bin/time -v`` reports as "Maximum resident set
size"). Printed per duration: peak RSS, wall time, the output files' sizes; then the
ratio of the longest run's peak to the shortest's (target <= 1.3, and < 1 GB).

The children run under an address-space limit (``ACTIVECAB_BENCH_MEM_CAP_GB``, default
8 GB), so a run that would take the machine's memory fails on its own instead; a run that
hits it is reported as such.
"""

from __future__ import annotations

import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

DURATIONS = tuple(float(d) for d in os.environ.get(
    "ACTIVECAB_BENCH_DURATIONS", "600,3600,28800").split(","))
CAP_GB = float(os.environ.get("ACTIVECAB_BENCH_MEM_CAP_GB", "8"))


def _limit():
    cap = int(CAP_GB * 2**30)
    resource.setrlimit(resource.RLIMIT_AS, (cap, cap))


def run(duration: float) -> dict:
    """One child run; its peak RSS (MB), wall time (s), exit status and file sizes (MB)."""
    out = Path(tempfile.mkdtemp(prefix="bench-memory-")) / "run"
    argv = [sys.executable, "-m", "activecab.cli", "simulate", "--hardware", "active",
            "--duration", f"{duration:g}", "--no-report", "--out", str(out)]
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            preexec_fn=_limit)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    err = proc.stderr.read().decode(errors="replace").strip().splitlines()
    proc.stderr.close()
    sizes = ({p.name: p.stat().st_size / 1e6 for p in sorted(out.iterdir())}
             if out.is_dir() else {})
    shutil.rmtree(out.parent, ignore_errors=True)
    return {"duration": duration, "peak_mb": usage.ru_maxrss / 1024.0, "wall_s": wall,
            "status": os.waitstatus_to_exitcode(status), "sizes": sizes,
            "error": err[-1] if err and os.waitstatus_to_exitcode(status) else ""}


def main() -> None:
    rows = []
    for d in DURATIONS:
        r = run(d)
        rows.append(r)
        files = ", ".join(f"{n} {s:,.1f} MB" for n, s in r["sizes"].items())
        state = "ok" if r["status"] == 0 else f"FAILED (exit {r['status']}: {r['error']})"
        print(f"{d:>8,.0f} s: peak RSS {r['peak_mb']:,.0f} MB, wall {r['wall_s']:,.1f} s, "
              f"{state}; {files}", flush=True)
    ok = [r for r in rows if r["status"] == 0]
    if len(ok) >= 2:
        ratio = ok[-1]["peak_mb"] / ok[0]["peak_mb"]
        print(f"peak RSS {ok[-1]['duration']:,.0f} s / {ok[0]['duration']:,.0f} s: "
              f"{ratio:.2f} (target <= 1.3, and < 1,000 MB: "
              f"{'met' if ratio <= 1.3 and ok[-1]['peak_mb'] < 1000 else 'not met'})")
    if len(ok) < len(rows):
        print(f"{len(rows) - len(ok)} run(s) failed under the {CAP_GB:g} GB address-space "
              "cap (ACTIVECAB_BENCH_MEM_CAP_GB)")


if __name__ == "__main__":
    main()
