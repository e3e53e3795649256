"""``activecab valve-closed``: the upper frame follows the lower frame with the valves closed.

Until the integrated closed-loop simulation exists this is what ``make demo`` runs: the
nonlinear 3-DOF model on four sealed cylinders, driven by lower-frame sines (thesis
3.10.1, fig. 3.5).
"""

from __future__ import annotations

import math
from pathlib import Path

from activecab.cli._common import add_json_option, add_overwrite_option, add_params_options, dumps, params_from
from activecab.errors import InputError
from activecab.names import AXES


def register(sub) -> None:
    parser = sub.add_parser("valve-closed", help="lower-frame sines with every valve closed "
                            "(3.10.1): the upper frame must follow")
    add_params_options(parser)
    parser.add_argument("--axis", choices=AXES, default="roll",
                        help="the lower frame's sine in this axis (default roll)")
    parser.add_argument("--amplitude", type=float, default=None,
                        help="sine amplitude: deg for roll/pitch, mm for heave "
                             "(default 3 deg, 20 mm)")
    parser.add_argument("--freqs", type=float, nargs="+", default=[0.5, 1.0, 2.0, 3.0],
                        metavar="HZ", help="excitation frequencies in Hz (default 0.5 1 2 3)")
    parser.add_argument("--duration", type=float, default=4.0, metavar="S",
                        help="simulated seconds per frequency (default 4)")
    parser.add_argument("--out", metavar="DIR", default=None,
                        help="write valve_closed.png and valve_closed.json here (default: none "
                             "written)")
    add_overwrite_option(parser)
    add_json_option(parser, "the runs' gains as JSON")
    parser.set_defaults(run=_run)


def _run(args) -> int:
    from activecab.excitation.signals import sine
    from activecab.outputs import OutputFolder, out_folder, write_text
    from activecab.report.figures import save, valve_closed_figure
    from activecab.studies.valve_closed import MODEL, valve_closed_response

    params = params_from(args)
    if args.amplitude is None:
        amplitude = 0.020 if args.axis == "heave" else math.radians(3.0)
    elif not (math.isfinite(args.amplitude) and args.amplitude > 0):
        raise InputError("--amplitude", args.amplitude, "a number > 0")
    else:
        amplitude = args.amplitude * 1e-3 if args.axis == "heave" else math.radians(args.amplitude)
    if not (math.isfinite(args.duration) and 0 < args.duration <= 600):
        raise InputError("--duration", args.duration, "seconds, > 0 and <= 600")
    for f in args.freqs:
        if not (math.isfinite(f) and 0 < f <= 50):
            raise InputError("--freqs", f, "frequencies in Hz, > 0 and <= 50")
    if args.out is not None:
        out_folder(args.out, args.overwrite)  # refused before computing
    results = [valve_closed_response(params, sine(args.axis, amplitude, f, args.duration))
               for f in args.freqs]
    summary = {
        "params": params.name, "base": params.base, "model": MODEL, "axis": args.axis,
        "excitation": {"kind": "synthetic", "generator": "sine", "amplitude": amplitude,
                       "unit": "m" if args.axis == "heave" else "rad",
                       "duration_s": args.duration, "seed": None},
        "oil_column_stiffness_n_per_m": results[0].oil_column_stiffness_n_per_m,
        "cases": [{"freq_hz": f, "gain": r.gain[args.axis],
                   "phase_deg": r.phase_deg[args.axis],
                   "max_abs_error": r.max_abs_error[args.axis],
                   "relative_error": r.relative_error[args.axis],
                   "max_abs_stroke_mm": float(abs(r.strokes).max() * 1e3)}
                  for f, r in zip(args.freqs, results)],
    }
    if args.out is not None:
        with OutputFolder(args.out, args.overwrite) as out:
            save(valve_closed_figure(results, args.axis), out / "valve_closed.png")
            write_text(out / "valve_closed.json", dumps(summary) + "\n")
    if args.json:
        print(dumps(summary))
        return 0
    print(f"valve closed, parameter set {params.name!r}, lower-frame {args.axis} sine; "
          f"model: {MODEL}")
    print(f"{'freq (Hz)':>9}  {'gain':>8}  {'phase (deg)':>11}  {'rel. error':>10}  "
          f"{'max stroke (mm)':>15}")
    for c in summary["cases"]:
        print(f"{c['freq_hz']:>9g}  {c['gain']:>8.5f}  {c['phase_deg']:>11.4f}  "
              f"{c['relative_error']:>10.2e}  {c['max_abs_stroke_mm']:>15.3f}")
    if args.out is not None:
        print(f"wrote {Path(args.out) / 'valve_closed.png'} and "
              f"{Path(args.out) / 'valve_closed.json'}")
    return 0
