"""``activecab sweep``: a design-space sweep on Dask, its table and its report."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from activecab.cli._common import add_overwrite_option, dumps, significant
from activecab.errors import InputError


def register(sub) -> None:
    parser = sub.add_parser("sweep", help="run a sweep file's points on Dask (local cluster "
                            "or --scheduler), results.parquet and report.html")
    parser.add_argument("file", metavar="FILE", help="the sweep file (TOML)")
    parser.add_argument("--scheduler", metavar="ADDRESS", default=None,
                        help="a running Dask scheduler, e.g. tcp://10.0.0.5:8786 (default: "
                             "a local cluster of one worker process per core)")
    parser.add_argument("--workers", type=int, default=None, metavar="N",
                        help="worker processes of the local cluster (default: one per core)")
    parser.add_argument("--out", metavar="DIR", default="out/sweep",
                        help="output folder (default out/sweep)")
    parser.add_argument("--resume", action="store_true",
                        help="continue the sweep in DIR, skipping the points already done "
                             "(default: start afresh)")
    add_overwrite_option(parser)
    parser.add_argument("--no-report", action="store_true",
                        help="skip report.html (default: write it)")
    parser.add_argument("--json", action="store_true",
                        help="print the run's summary as JSON (default: two lines of text)")
    parser.set_defaults(run=_run)


class _Progress:
    def __init__(self):
        self.tty = sys.stderr.isatty()
        self.last = 0.0

    def __call__(self, done: int, total: int, row: dict) -> None:
        if row["error"] is not None:
            print(f"\n  point {row['index']} failed: {row['error']}" if self.tty else
                  f"  point {row['index']} failed: {row['error']}", file=sys.stderr)
        if self.tty:
            frac = done / total
            print(f"\r  [{'#' * int(30 * frac):<30}] {done}/{total} points", end="",
                  file=sys.stderr, flush=True)
            if done == total:
                print(file=sys.stderr)
        elif done == total or time.monotonic() - self.last > 5.0:
            self.last = time.monotonic()
            print(f"  {done}/{total} points", file=sys.stderr, flush=True)


def _run(args) -> int:
    from activecab.sweep.report import write_sweep_report
    from activecab.outputs import OutputFolder, out_folder
    from activecab.sweep.run import (check_out, cluster_client, failure_reasons, precheck,
                                     run_sweep)
    from activecab.sweep.spec import load_spec

    spec = load_spec(args.file)
    if args.resume and args.overwrite:
        raise InputError("--overwrite", None, "not with --resume: it would discard the "
                         "points --resume continues")
    out = Path(args.out)
    folder = None
    if args.overwrite:  # a new sweep replacing the folder as a whole when it is complete
        folder = OutputFolder(out, overwrite=True)
    else:
        if not args.out.strip():
            out_folder(args.out)  # refuses the empty name
        if not check_out(out, args.resume) and not args.resume:
            out_folder(out)  # a folder holding other files is refused, not mixed into
    if args.workers is not None and args.workers < 1:
        raise InputError("--workers", args.workers, "a whole number >= 1")
    precheck(spec)  # inputs, base files and output names, before the cluster starts
    with cluster_client(args.scheduler, args.workers) as client:
        where = args.scheduler or f"a local cluster of {len(client.nthreads())} workers"
        print(f"sweep {spec.sweep.name!r}: running on {where} (dashboard "
              f"{client.dashboard_link})", file=sys.stderr)
        if folder is not None:
            with folder as tmp:
                result = run_sweep(spec, tmp, client, progress=_Progress())
                if result.table is not None:
                    result.table = folder.path(result.table)
                if not args.no_report:
                    write_sweep_report(tmp / "report.html", spec, result.rows)
        else:
            result = run_sweep(spec, out, client, resume=args.resume, progress=_Progress())
    report = out / "report.html" if folder is not None and not args.no_report else None
    if folder is None and not args.no_report:
        report = write_sweep_report(out / "report.html", spec, result.rows)
    reasons = failure_reasons(result.rows)
    summary = {"points": len(result.rows), "ran": result.ran, "skipped": result.skipped,
               "failed": result.failed, "failures": reasons,
               "wall_time_s": result.wall_time_s,
               "simulated_s": result.simulated_s,
               "sim_seconds_per_wall_second": (result.simulated_s / result.wall_time_s
                                               if result.wall_time_s > 0 else None),
               "table": str(result.table) if result.table else None,
               "points_file": str(out / "points.jsonl"),
               "report": str(report) if report else None}
    if args.json:
        print(dumps(summary))
    else:
        print(f"{summary['points']} points ({result.ran} run now, {result.skipped} done "
              f"before, {result.failed} failed) in {result.wall_time_s:.1f} s; "
              + (f"{significant(summary['sim_seconds_per_wall_second'])} simulated s per "
                 "wall s (whole points: excitation, design, loop, summary)"
                 if result.ran else "nothing left to run"))
        print(f"wrote {summary['points_file']}, {summary['table']}"
              + (f" and {report}" if report else ""))
        for why, n in list(reasons.items())[:5]:
            print(f"  {n} point{'s' if n > 1 else ''} failed: {why}", file=sys.stderr)
    return 1 if result.failed else 0
