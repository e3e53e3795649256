"""``activecab compare-models``: the detailed multibody model against the 3-DOF model
(thesis 3.10), on the ``frame`` configuration as the thesis compares them, and 3.10.3
repeated with the base moving laterally and longitudinally on the ``cabin``
configuration (the frame alone has no moment about its joints to show)."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from activecab.cli._common import add_json_option, add_overwrite_option, add_params_options, dumps
from activecab.errors import InputError


def register(sub) -> None:
    parser = sub.add_parser("compare-models", help="compare the MuJoCo multibody model "
                            "with the 3-DOF model (3.10): sine cases, valve closed, "
                            "neglected motions, lateral and longitudinal base sines")
    add_params_options(parser, config=False)
    add_json_option(parser, "the comparison as JSON")
    parser.add_argument("--out", metavar="DIR", default=None,
                        help="write figures (and the rendered suspension) to DIR (default: none "
                             "written)")
    add_overwrite_option(parser)
    parser.add_argument("--duration", type=float, default=16.0,
                        help="simulated seconds per sine case (default 16, >= 8)")
    parser.add_argument("--no-render", action="store_true",
                        help="with --out: skip the MuJoCo still and animation (default: render "
                             "them)")
    parser.set_defaults(run=_run)


def _run(args) -> int:
    if not args.duration >= 8.0:
        raise InputError("--duration", args.duration, "a number of seconds >= 8 (the fit "
                         "needs the last 4 s after a 3 s fade-in)")
    from activecab.outputs import OutputFolder
    from activecab.params import resolve

    params = resolve("frame", args.params)
    cabin = _cabin(args.params)
    from activecab.studies.compare_models import compare_models, summary

    folder = None if args.out is None else OutputFolder(args.out, args.overwrite)

    t0 = time.perf_counter()

    def progress(done: int, total: int, label: str) -> None:  # a line per case on stderr
        print(f"  compare-models: {done}/{total} {label} ({time.perf_counter() - t0:.0f} s)",
              file=sys.stderr, flush=True)

    result = compare_models(params, duration=args.duration, progress=progress,
                            base_params=cabin)
    out = summary(result)
    if folder is not None:
        from activecab.outputs import write_text
        from activecab.report.model_figures import comparison_figures

        with folder as d:
            files = [str(p) for p in comparison_figures(result, d)]
            out["render"] = _render(params, d, args.no_render, files)
            out["files"] = [str(folder.path(p)) for p in files] + [
                str(folder.final / "compare_models.json")]
            write_text(d / "compare_models.json", dumps(out))
    if args.json:
        print(dumps(out))
        return 0
    _print(out)
    return 0


def _cabin(params_file):
    """The ``cabin`` configuration with the file's overrides, for the base cases: the
    file is a ``frame`` set (or sets no base), its overrides go on the cabin's base."""
    from activecab.params import default, from_mapping

    if params_file is None:
        return default("cabin")
    from activecab.files import read_toml

    data = read_toml(params_file, "parameter file")
    data["base"] = "cabin"
    data.setdefault("name", Path(params_file).stem)
    data["name"] = f"{data['name']} on the cabin"
    return from_mapping(data, origin=params_file)


def _render(params, d: Path, skip: bool, files: list) -> dict:
    if skip:
        return {"done": False, "reason": "--no-render"}
    from activecab.mechanics.multibody.render import gl_status, write_animation, write_png

    ok, why = gl_status()
    if not ok:
        return {"done": False, "reason": why}
    files.append(str(write_png(params, d / "suspension.png")))
    files.append(str(write_animation(params, d / "suspension.gif")))
    return {"done": True, "backend": why}


def _print(out: dict) -> None:
    p = out["provenance"]
    print(f"model comparison (thesis 3.10.3), parameter set {p['params']!r}, "
          f"MuJoCo step {out['timestep']['timestep_s']:g} s")
    print(f"{'axis':<6} {'f (Hz)':>6} {'A simplified':>13} {'A detailed':>11} "
          f"{'ratio':>6} {'phase (deg)':>11}")
    for c in out["cases"]:
        print(f"{c['axis']:<6} {c['freq_hz']:>6g} {c['amplitude_simplified']:>11.4g} "
              f"{c['amplitude_unit']:<1} {c['amplitude_detailed']:>9.4g} "
              f"{c['amplitude_ratio']:>6.3f} {c['phase_diff_deg']:>11.2f}")
    n = out["neglected"]
    print(f"\nneglected by the 3-DOF model over the stroke workspace: longitudinal "
          f"{n['max_longitudinal_mm']:.2f} mm, lateral {n['max_lateral_mm']:.2f} mm, yaw "
          f"{n['max_yaw_deg']:.3f} deg, cylinder inclination "
          f"{n['max_cylinder_inclination_deg']:.2f} deg")
    print("thesis 3.1-3.4 printed: " + ", ".join(f"{k} {v:g}" for k, v in
                                                  n["thesis_printed"].items()))
    for v in out["valve_closed"]:
        print(f"valve closed, {v['axis']} {v['freq_hz']:g} Hz, drive {v['drive']}: max "
              f"|upper - lower| = {v['max_follow_error']:.3g} {v['unit']} "
              f"({100 * v['max_follow_error_rel']:.3g} %)")
    dc = out["drive_check"]
    r = dc["ratio_to_simplified"]
    print(f"drive check, lower frame rolling {dc['lower_roll_amplitude_rad']:.3g} rad at "
          f"{dc['freq_hz']:g} Hz through the bushings: upper roll detailed / simplified = "
          f"{r['feedforward']:.3f} (prescribed acceleration), {r['overwrite']:.3f} "
          "(qpos/qvel overwritten)")
    b = out["bushings"]
    print(f"bushings: conical {b['k_lateral_N_m_per_rad']:.4g} N m/rad (lateral rods), "
          f"{b['k_longitudinal_N_m_per_rad']:.4g} N m/rad (longitudinal rod); heave rate "
          f"{b['lumped_stiffness_z_phi_theta'][0][0]:.4g} N/m the 3-DOF model lacks")
    lc = out["loop_closure"]
    ts = out["timestep"]
    print(f"loop closure: max {lc['max_position_m']:.3g} m, "
          f"{lc['max_orientation_rad']:.3g} rad; halving the step changes the "
          f"{ts['axis']} {ts['freq_hz']:g} Hz amplitude by "
          f"{100 * ts['amplitude_change_rel']:.3g} %")
    _print_base(out.get("base_excitation"))
    sp = out["speed_sim_s_per_wall_s"]
    print(f"speed: {sp['min']:.3g}-{sp['max']:.3g} simulated s per wall s")
    for f in out.get("files", []):
        print(f"wrote {f}")


def _print_base(b) -> None:
    if not b:
        return
    c0 = b["cases"][0] if b["cases"] else {}
    print(f"\nbase excitation (3.10.3 with the lower frame moving): parameter set "
          f"{b['params']!r}, {c0.get('acceleration_amplitude_m_s2', 0):g} m/s^2 sine, "
          f"cylinders without force, gravity off; angle amplitude (rad) and phase (deg) "
          "against the acceleration")
    print(f"{'base':<12} {'angle':<5} {'f (Hz)':>6} {'A 3-DOF':>10} {'ph 3-DOF':>8} "
          f"{'A MuJoCo':>10} {'ph MuJoCo':>9} {'A by hand':>10} {'ph hand':>8} "
          f"{'ratio':>6} {'dphase':>7}")

    def num(v, fmt):
        return "-" if v is None else format(v, fmt)

    for c in b["cases"]:
        print(f"{c['excitation']:<12} {c['response']:<5} {c['freq_hz']:>6g} "
              f"{num(c['amplitude_simplified_rad'], '10.4g'):>10} "
              f"{num(c['phase_simplified_deg'], '8.2f'):>8} "
              f"{c['amplitude_detailed_rad']:>10.4g} {c['phase_detailed_deg']:>9.2f} "
              f"{c['amplitude_by_hand_rad']:>10.4g} {c['phase_by_hand_deg']:>8.2f} "
              f"{num(c['amplitude_ratio'], '6.3f'):>6} {num(c['phase_diff_deg'], '7.2f'):>7}")
    print(f"3-DOF: {b['models']['simplified']}; by hand: {b['by_hand']}")
