"""``activecab simulate``: the main job (thesis chapter 6) with its report."""

from __future__ import annotations

import html
import sys
import time
from pathlib import Path

from activecab.cli._common import (add_overwrite_option, add_params_options, dumps,
                                   finite_float, nonneg_int, params_from)
from activecab.comfort.report import comparison_rows
from activecab.errors import InputError
from activecab.report import simulation_figures as sf
from activecab.report.html import figure_html, table_html, write_report
from activecab.report.files import OutputFolder, write_text
from activecab.simulation.cascade import CONTROLLERS, Settings
from activecab.simulation.scenario import SCENARIOS, load_scenario
from activecab.studies.main_job import build_excitation, run_main_job


def register(sub) -> None:
    parser = sub.add_parser("simulate", help="closed-loop simulation on terrain excitation, "
                            "ride comfort and the report (chapter 6)")
    parser.add_argument("--scenario", default=None, metavar="NAME|FILE",
                        help=f"built-in ({', '.join(SCENARIOS)}; default forest) or a TOML "
                             "file")
    add_params_options(parser, config=False)
    parser.add_argument("--excitation", metavar="FILE.csv", default=None,
                        help="measured lower-frame motion instead of the synthetic track")
    parser.add_argument("--columns", default=None, metavar="NAME=COLUMN,...",
                        help="map the measured file's column names, e.g. "
                             "time_s=t,heave_acc_m_s2=az,roll_rate_rad_s=gx,pitch_rate_rad_s=gy")
    parser.add_argument("--duration", type=finite_float, default=None, metavar="S")
    parser.add_argument("--speed", type=finite_float, default=None, metavar="M_PER_S")
    parser.add_argument("--seed", type=nonneg_int, default=None,
                        help="seed of the synthetic terrain and of the sensor noise")
    parser.add_argument("--controller", choices=(*CONTROLLERS, "all"), default="all")
    parser.add_argument("--plant", choices=("simplified", "detailed", "both"),
                        default="simplified",
                        help="the 3-DOF model, the MuJoCo linkage (slower), or both on the "
                             "same excitation (the detailed runs under 'detailed' in "
                             "summary.json and in the report)")
    parser.add_argument("--out", metavar="DIR", default="out/simulate")
    add_overwrite_option(parser)
    parser.add_argument("--no-report", action="store_true", help="skip report.html")
    parser.add_argument("--json", action="store_true", help="print summary.json")
    parser.set_defaults(run=_run)


class _Progress:
    """A one-line progress display on stderr (a line per run when not a terminal)."""

    def __init__(self):
        self.tty = sys.stderr.isatty()
        self.last = {}

    def __call__(self, ctrl: str, t: float, t_end: float) -> None:
        frac = max(0.0, min(1.0, t / t_end)) if t_end > 0 else 1.0
        if self.tty:
            bar = "#" * int(30 * frac)
            print(f"\r  {ctrl:<8} [{bar:<30}] {100 * frac:5.1f}% ({max(t, 0):.0f}/{t_end:.0f} s)",
                  end="", file=sys.stderr, flush=True)
            if frac >= 1.0:
                print(file=sys.stderr)
        elif frac >= 1.0 or time.monotonic() - self.last.get(ctrl, 0.0) > 5.0:
            self.last[ctrl] = time.monotonic()
            print(f"  {ctrl}: {100 * frac:.0f}% ({max(t, 0):.0f}/{t_end:.0f} s simulated)",
                  file=sys.stderr, flush=True)


def _run(args) -> int:
    params = params_from(args)
    scenario = load_scenario(args.scenario)
    _refuse_ineffective(args, scenario)
    folder = OutputFolder(args.out, args.overwrite)  # refused here, before computing
    columns = _columns(args.columns)
    params_from(args, check=True)  # every check of params check, before computing
    with folder as out:
        code = _simulate(args, params, scenario, columns, out)
    if not args.json:
        print(f"wrote {folder.final / 'summary.json'}, "
              f"{', '.join(p.name for p in sorted(folder.final.glob('*.nc')))}"
              + ("" if args.no_report else f" and {folder.final / 'report.html'}"))
    return code


def _refuse_ineffective(args, scenario) -> None:
    """Options that would have no effect in this combination are refused, saying why."""
    measured = args.excitation is not None or scenario.excitation is not None
    source = "--excitation" if args.excitation is not None else "the scenario's excitation"
    if measured and args.speed is not None:
        raise InputError("--speed", args.speed, f"not with {source}: the measured file "
                         "sets the motion, a speed has no effect")
    if not measured and args.columns is not None:
        raise InputError("--columns", args.columns, "only with --excitation FILE.csv (or "
                         "a scenario with an excitation file): it maps a measured file's "
                         "columns, there is none")


def _simulate(args, params, scenario, columns, out: Path) -> int:
    seed = scenario.seed if args.seed is None else args.seed
    motion = build_excitation(params, scenario, csv=args.excitation, duration=args.duration,
                              speed=args.speed, seed=args.seed, columns=columns)
    controllers = CONTROLLERS if args.controller == "all" else (args.controller,)
    order = [c for c in ("locked", "passive", "active") if c in controllers]
    print(f"simulating {', '.join(order)} on {motion.label} ({motion.t[-1]:.0f} s), "
          f"parameter set {params.name!r}", file=sys.stderr)
    settings = Settings()
    first = "detailed" if args.plant == "detailed" else "simplified"
    job = run_main_job(params, motion, order, seed=seed, settings=settings,
                       progress=_Progress(), params_source=args.params, plant=first)
    detailed = None
    if args.plant == "both":
        print("and on the detailed (MuJoCo) plant", file=sys.stderr)
        detailed = run_main_job(params, motion, order, seed=seed, settings=settings,
                                progress=_Progress(), params_source=args.params,
                                plant="detailed")
        job.summary["detailed"] = {c: detailed.summary[c] for c in order}
        job.summary["detailed"]["model"] = detailed.summary["model"]
        for ctrl, ts in detailed.runs.items():
            ts.write_netcdf(out / f"{ctrl}_detailed.nc")
    write_text(out / "summary.json", dumps(job.summary) + "\n")
    for ctrl, ts in job.runs.items():
        ts.write_netcdf(out / f"{ctrl}.nc")
    if "active" in job.runs:
        _write_flows(out, job.runs["active"], job.summary)
    if not args.no_report:
        _report(out / "report.html", job, params, detailed)
    for ctrl in order:
        for text in job.summary[ctrl].get("warnings", []):
            print(f"warning: {text}", file=sys.stderr)
    if args.json:
        print(dumps(job.summary))
    else:
        _print_table(job)
    return 0


def _columns(text: str | None) -> dict[str, str] | None:
    """``NAME=COLUMN,...`` as a mapping (for :func:`activecab.excitation.measured.load_csv`)."""
    if text is None:
        return None
    out = {}
    for item in text.split(","):
        name, sep, column = item.partition("=")
        if not sep or not name.strip() or not column.strip():
            raise InputError("--columns", text, "NAME=COLUMN pairs separated by commas, "
                             "e.g. time_s=t,heave_acc_m_s2=az")
        out[name.strip()] = column.strip()
    from activecab.excitation.measured import _KNOWN
    for key in out:
        if key not in _KNOWN:
            raise InputError("--columns", text, f"NAME=COLUMN pairs with NAME among "
                             f"{', '.join(_KNOWN)}; {key!r} is none of them")
    return out


def _write_flows(out: Path, ts, summary) -> None:
    """The active run's supply flows for ``activecab sizing --from DIR``."""
    from activecab.sizing.flow import FlowSeries, write_flow_dir
    signed = ts["q_a"]  # + into A (extension), - into B
    import numpy as np
    q = np.where(signed >= 0, ts["q_supply"], -ts["q_supply"])
    write_flow_dir(out, FlowSeries(ts.t, q, force=ts["force"], label="activecab simulate",
                                   meta={"excitation": summary["excitation"]}))


def _print_table(job) -> None:
    s = job.summary
    names = list(job.runs)
    print(f"\n{'':<26}" + "".join(f"{n:>12}" for n in names))
    rows = [("a_w,z seat (m/s^2)", lambda d: d["comfort"]["aw_z"]),
            ("a_w,x seat (m/s^2)", lambda d: d["comfort"]["aw_x"]),
            ("a_w,y seat (m/s^2)", lambda d: d["comfort"]["aw_y"]),
            ("A(8) (m/s^2)", lambda d: d["comfort"]["a8"]),
            ("VDV_z (m/s^1.75)", lambda d: d["comfort"]["vdv_z"]),
            ("z band 1-3 Hz (m/s^2)", lambda d: d["band_rms"]["z_1_3hz"]),
            ("max stroke (mm)", lambda d: max(d["stroke"]["max_abs_mm"])),
            ("mean flow (l/min)", lambda d: d["flow"]["mean_total_lpm"]),
            ("peak flow (l/min)", lambda d: d["flow"]["peak_total_lpm"])]
    for label, get in rows:
        print(f"{label:<26}" + "".join(f"{get(s[n]):>12.4g}" for n in names))
    speed = s["sim_seconds_per_wall_second"]
    print(f"\nsimulated {speed:,.0f} s per wall-clock second "
          f"(total {s['wall_time_s']:.1f} s); directive: action 0.5, limit 1.15 m/s^2")


def _report(path: Path, job, params, detailed=None) -> None:
    runs = job.runs
    s = job.summary
    header, rows = comparison_rows(job.comfort)
    warned = [w for c in runs for w in s[c].get("warnings", [])]
    sections = [("Warnings", "<ul>" + "".join(f"<li>{html.escape(w)}</li>" for w in warned)
                 + "</ul>")] if warned else []
    sections += [("Ride comfort at the seat (ISO 2631-1, 2002/44/EC)",
                 table_html(header, rows, "Seat accelerations as an accelerometer fixed to "
                            "the cabin measures them: translation from heave, roll and pitch "
                            "about O, and the gravity component of the tilt.")),
                ("Stroke, flow, power",
                 table_html(["quantity", *runs],
                            [["max |stroke| per cylinder (mm)",
                              *[", ".join(f"{v:.1f}" for v in s[c]["stroke"]["max_abs_mm"])
                                for c in runs]],
                             ["mean total supply flow (l/min)",
                              *[f"{s[c]['flow']['mean_total_lpm']:.1f}" for c in runs]],
                             ["peak total supply flow (l/min)",
                              *[f"{s[c]['flow']['peak_total_lpm']:.1f}" for c in runs]],
                             ["mean supply power (kW)",
                              *[f"{s[c]['power']['mean_supply_kw']:.2f}" for c in runs]]],
                            "Thesis (its measured track): 35 mm of +/-100 mm, mean flow "
                            "188.88 l/min; pump 220-280 l/min.")),
                ("Motion", figure_html(sf.motion_figure(runs), "Accelerations, 20 s window")),
                ("Low-frequency components", figure_html(sf.lowpass_figure(runs),
                                                         "Below 3 Hz (fig. 6.3)")),
                ("Spectra", figure_html(sf.psd_figure(runs), "Welch PSDs")),
                ("Transmissibility", figure_html(sf.transmissibility_figure(runs),
                                                 "Lower to upper frame, per axis"))]
    if "active" in runs:
        a = runs["active"]
        sections += [("Strokes (active)", figure_html(
                          sf.stroke_figure(a, 0.5 * params.geometry.stroke), "fig. 6.4")),
                     ("Flows (active)", figure_html(
                          sf.flow_figure(a, tuple(s["active"]["flow"]["pump_lpm"])), "fig. 6.6")),
                     ("Force tracking (active)", figure_html(sf.force_figure(a), "fig. 6.5"))]
    if detailed is not None:
        both = {**{f"{c} (3-DOF)": ts for c, ts in runs.items()},
                **{f"{c} (MuJoCo)": ts for c, ts in detailed.runs.items()}}
        res = {**{f"{c} (3-DOF)": r for c, r in job.comfort.items()},
               **{f"{c} (MuJoCo)": r for c, r in detailed.comfort.items()}}
        h2, r2 = comparison_rows(res)
        sections += [("The two plants on the same excitation",
                      table_html(h2, r2, "3-DOF model against the MuJoCo linkage, same "
                                 "controllers and hydraulics")
                      + figure_html(sf.transmissibility_figure(
                          {"active": runs["active"], "active (MuJoCo)":
                           detailed.runs["active"]} if "active" in runs else both),
                          "Transmissibility on both plants"))]
    exc = s["excitation"]
    write_report(path, "activecab: closed-loop simulation",
                 {"parameter set": f"{params.name} (base {params.base})",
                  "excitation": f"{exc['label']} (kind {exc['kind']}, seed {exc['seed']})",
                  "model": s["model"], "controllers": ", ".join(runs),
                  "sensor noise seed": s["sensor_seed"]},
                 sections)
