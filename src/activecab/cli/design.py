"""``activecab design``: the outer-loop design of thesis chapter 4 (Tables 4.1-4.3)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

from activecab.cli._common import add_json_option, add_overwrite_option, add_params_options, dumps, params_from

if TYPE_CHECKING:
    from activecab.studies.design import DesignStudy

# the thesis' requirements (4.2.1-4.2.3, 4.3), printed next to the computed tables
REQUIREMENTS = {
    "bandwidth_rad_s": "about 15",
    "overshoot_pct": "< 5",
    "attenuation_up_to_hz": "about 1.5",
    "amplitude_ratio": "~1 at 0.5 Hz, clearly < 1 near 2 Hz, ~1 at 3 Hz and up",
}
KEYS = ("rise_time_s", "overshoot_pct", "settling_time_s", "bandwidth_rad_s",
        "gain_margin_db", "gain_margin_upper_db", "gain_margin_lower_db", "phase_margin_deg",
        "attenuation_up_to_hz")
# the printed table: both gain margins labelled, not python-control's nearest-to-0-dB one
TABLE_KEYS = tuple(k for k in KEYS if k != "gain_margin_db")


def register(sub) -> None:
    parser = sub.add_parser("design", help="design the roll, pitch and heave loops "
                            "(chapter 4): index tables, sensitivity, sine responses")
    add_params_options(parser)
    add_json_option(parser, "design.json's content")
    parser.add_argument("--out", metavar="DIR", default=None,
                        help="write Bode, sensitivity and response figures (PNG) and "
                             "design.json here (default: none written)")
    add_overwrite_option(parser)
    parser.add_argument("--no-feedback-linearisation", action="store_true",
                        help="switch off the compensation of 3.6 and 3.9 (default: on)")
    parser.set_defaults(run=_run)


def study_json(study: DesignStudy) -> dict:
    """The JSON document of a study (units in the keys)."""
    out: dict = {"provenance": study.provenance, "params": study.params_name,
                 "base": study.base, "requirements": REQUIREMENTS,
                 "reference_lowpass_hz": study.reference_lowpass_hz,
                 "feedback_linearisation": study.feedback_linearisation}
    for axis, a in study.axes.items():
        entry = {k: a.indices[k] for k in KEYS}
        entry["amplitude_ratio"] = a.amplitude_ratio
        entry["amplitude_ratio_linear"] = {f"{r.freq_hz:g}": r.amplitude_ratio_linear
                                           for r in a.responses}
        entry["stroke_used_m"] = a.stroke_used_m
        entry["force_peak_n"] = {f"{r.freq_hz:g}": r.force_peak_n for r in a.responses}
        entry["phase_deg"] = {f"{r.freq_hz:g}": r.phase_deg for r in a.responses}
        entry["design"] = {k: v for k, v in a.indices.items() if k not in KEYS}
        entry["robustness"] = a.robustness
        entry["centring"] = a.centring
        if a.cascade:
            entry["cascade"] = a.cascade
        out[axis] = entry
    return out


def _fmt(v: float) -> str:
    return f"{v:.4g}" if math.isfinite(v) else str(v)


def print_tables(study: DesignStudy) -> None:
    print(f"outer-loop design, parameter set {study.params_name!r} (base {study.base}); "
          f"{study.provenance['controller']}")
    print(f"model: {study.provenance['model']}")
    print(f"excitation: {study.provenance['excitation']}")
    print(f"reference low-pass corner: {study.reference_lowpass_hz:.3g} Hz\n")
    labels = {"rise_time_s": "rise time (s)", "overshoot_pct": "overshoot (%)",
              "settling_time_s": "settling time 2 % (s)", "bandwidth_rad_s":
              "bandwidth (rad/s)", "gain_margin_upper_db": "gain margin, upper (dB)",
              "gain_margin_lower_db": "gain margin, lower (dB)",
              "phase_margin_deg": "phase margin (deg)", "attenuation_up_to_hz":
              "|S| < 1 up to (Hz)"}
    axes = list(study.axes)
    print(f"{'index (Tables 4.1-4.3)':<26}" + "".join(f"{a:>12}" for a in axes)
          + "   thesis")
    for k in TABLE_KEYS:
        print(f"{labels[k]:<26}" + "".join(f"{_fmt(study.axes[a].indices[k]):>12}"
                                           for a in axes)
              + f"   {REQUIREMENTS.get(k, '')}")
    print("  gain margin: upper, the gain increase to instability; lower, the gain reduction "
          "to instability of a conditionally stable loop (-inf: none)")
    print(f"\n{'closed loop (3-DOF)':<26}{'f (Hz)':>8}{'ratio':>9}{'linear':>9}"
          f"{'phase':>9}{'stroke (mm)':>13}{'force (kN)':>12}")
    for a in axes:
        for r in study.axes[a].responses:
            print(f"{a:<26}{r.freq_hz:>8g}{r.amplitude_ratio:>9.3f}"
                  f"{r.amplitude_ratio_linear:>9.3f}{r.phase_deg:>9.1f}"
                  f"{1000 * r.stroke_used_m:>13.1f}{r.force_peak_n / 1000:>12.2f}")
    print(f"  thesis: {REQUIREMENTS['amplitude_ratio']}")
    print(f"\n{'robustness (open-loop plant)':<30}{'max |pole|':>11}{'GM up (dB)':>12}"
          f"{'GM low (dB)':>12}{'PM (deg)':>10}")
    for a in axes:
        rb = study.axes[a].robustness["open_loop"]
        print(f"{a:<30}{rb['max_pole_abs']:>11.4f}{_fmt(rb['gain_margin_db']):>12}"
              f"{_fmt(rb['gain_reduction_margin_db']):>12}{rb['phase_margin_deg']:>10.1f}")
    heave = study.axes.get("heave")
    if heave is not None and heave.cascade:
        m = heave.cascade["margins"]
        print(f"\nheave on the cascade (IMC force loop, 50 Hz hold; design plant "
              f"{heave.cascade['design_plant']!r}): PM {m['phase_margin_deg']:.1f} deg, "
              f"GM upper {_fmt(m['gain_margin_db'])} dB, peak |S| {m['peak_sensitivity_db']:.1f} "
              f"dB at {m['peak_sensitivity_hz']:.2f} Hz")
        print("  linear |z_u/z_l|: " + ", ".join(
            f"{f} Hz {v:.2f}" for f, v in heave.cascade["transmissibility"].items()))


def write_figures(study: DesignStudy, out: Path) -> list[Path]:
    """Bode, sensitivity and response figures (PNG), written atomically."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    title = f"{study.params_name} ({study.base}); {study.provenance['controller']}"
    paths = []
    # every axis its own colour, line style and marker: roll and pitch share their design
    # and lie on one another, the dashes and hollow markers keep both visible
    style = {"heave": dict(color="C0", ls="-", marker="o", mfc="C0"),
             "roll": dict(color="C1", ls="--", marker="s", mfc="none", ms=9),
             "pitch": dict(color="C2", ls=":", marker="^", mfc="C2")}
    line = lambda axis: {k: v for k, v in style.get(axis, {}).items()  # noqa: E731
                         if k in ("color", "ls")}
    coincide = _coincident(study)
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    for axis, a in study.axes.items():
        f = a.w / (2 * np.pi)
        ax1.semilogx(f, 20 * np.log10(np.abs(a.L_resp)), label=axis, lw=1.4, **line(axis))
        ax2.semilogx(f, np.degrees(np.unwrap(np.angle(a.L_resp))), label=axis, lw=1.4,
                     **line(axis))
    ax1.set_ylabel("|L| (dB)")
    ax2.set_ylabel("phase L (deg)")
    ax2.set_xlabel("frequency (Hz)")
    ax1.legend(title=coincide, title_fontsize=7, fontsize=8)
    ax1.set_title(f"loop G C_y (discrete)\n{title}", fontsize=8)
    paths.append(_save(fig, out / "bode.png"))
    fig, ax = plt.subplots(figsize=(7, 4))
    for axis, a in study.axes.items():
        f = a.w / (2 * np.pi)
        c = style.get(axis, {}).get("color")
        ax.semilogx(f, 20 * np.log10(a.S_mag), color=c, ls=line(axis).get("ls", "-"),
                    lw=1.6, label=f"S {axis}")
        ax.semilogx(f, 20 * np.log10(a.T_mag), color=c, ls=line(axis).get("ls", "-"),
                    lw=0.8, alpha=0.6, label=f"T {axis} (thin)")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("magnitude (dB)")
    ax.legend(fontsize=7, ncol=3, title=coincide, title_fontsize=7)
    ax.set_title(f"sensitivity S (thick) and complementary sensitivity T (thin) "
                 f"(fig. 4.4)\n{title}", fontsize=8)
    paths.append(_save(fig, out / "sensitivity.png"))
    fig, ax = plt.subplots(figsize=(7, 4))
    for axis, a in study.axes.items():
        ax.semilogx(a.f_curve, np.abs(a.transmissibility), lw=1.4, label=f"{axis} (linear)",
                    **line(axis))
        ax.plot([r.freq_hz for r in a.responses], [r.amplitude_ratio for r in a.responses],
                ls="none", label=f"{axis} (3-DOF simulation)",
                **{k: v for k, v in style.get(axis, {}).items() if k != "ls"})
    ax.axhline(1.0, color="k", lw=0.5)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("upper / lower amplitude")
    ax.legend(fontsize=7, title=coincide, title_fontsize=7)
    ax.set_title("transmissibility from the lower frame (cf. fig. 4.2), ideal force "
                 "actuators: lines the linear loop, markers the 3-DOF simulation\n(no oil "
                 "column: the cascade's cylinders pass more above 5 Hz, see the heave line "
                 f"on the cascade and compare-controllers)\n{title}", fontsize=8)
    paths.append(_save(fig, out / "transmissibility.png"))
    for axis, a in study.axes.items():
        fig, axs = plt.subplots(len(a.responses), 1, figsize=(7, 2.2 * len(a.responses)))
        unit, scale = ("mm", 1000.0) if axis == "heave" else ("deg", 180 / np.pi)
        for axr, r in zip(np.atleast_1d(axs), a.responses):
            axr.plot(r.t, scale * r.lower, label="lower frame")
            axr.plot(r.t, scale * r.upper, label="upper frame")
            axr.set_ylabel(f"{axis} ({unit})")
            axr.set_title(f"{r.freq_hz:g} Hz: ratio {r.amplitude_ratio:.2f}", fontsize=8)
        np.atleast_1d(axs)[0].legend(fontsize=7)
        np.atleast_1d(axs)[-1].set_xlabel("time (s)")
        fig.suptitle(f"{axis} response, 3-DOF model, ideal force actuators\n{title}",
                     fontsize=8)
        paths.append(_save(fig, out / f"response_{axis}.png"))
    return paths


def _coincident(study) -> str | None:
    """A legend title when two axes' loops are the same (their curves coincide)."""
    import numpy as np

    names = list(study.axes)
    same = [(a, b) for i, a in enumerate(names) for b in names[i + 1:]
            if np.allclose(np.abs(study.axes[a].L_resp), np.abs(study.axes[b].L_resp))]
    return ("; ".join(f"{a} and {b} coincide (the same design)" for a, b in same)
            or None)


def _save(fig, path: Path) -> Path:
    import matplotlib.pyplot as plt

    from activecab.outputs import atomic_path

    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110)
    plt.close(fig)
    return path


def _run(args) -> int:
    from activecab.outputs import OutputFolder, write_text
    from activecab.studies.design import run_design

    params = params_from(args)
    folder = None if args.out is None else OutputFolder(args.out, args.overwrite)
    study = run_design(params, feedback_linearisation=not args.no_feedback_linearisation)
    doc = study_json(study)
    if folder is not None:
        with folder as out:
            doc["figures"] = [str(folder.path(p)) for p in write_figures(study, out)]
            write_text(out / "design.json", dumps(doc) + "\n")
    if args.json:
        print(dumps(doc))
    else:
        print_tables(study)
        if folder is not None:
            print(f"\nwrote {', '.join(doc['figures'])} and {Path(args.out) / 'design.json'}")
    return 0
