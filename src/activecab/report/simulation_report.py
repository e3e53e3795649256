"""The main job's outputs beside ``summary.json``: ``report.html`` and ``flows.csv``.

One writer for ``activecab simulate`` (:mod:`activecab.cli.simulate`) and for
:meth:`activecab.SimulationResult.report`, so that the command line and Python write the
same files.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from activecab.comfort.report import comparison_rows
from activecab.params.schema import ParameterSet
from activecab.report import simulation_figures as sf
from activecab.report.html import figure_html, list_html, table_html, write_report

__all__ = ["write_simulation_report", "write_flows"]


def write_flows(out: str | Path, ts, summary: dict) -> Path:
    """Write the active run's supply flows for ``activecab sizing --from DIR``.

    Parameters
    ----------
    out : str or Path
        The folder (``flows.csv`` is written into it).
    ts : TimeSeries
        The ``active`` run.
    summary : dict
        The main job's summary (its ``excitation`` goes into the file's metadata).
    """
    from activecab.sizing.flow import FlowSeries, write_flow_dir
    signed = ts["q_a"]  # + into A (extension), - into B
    q = np.where(signed >= 0, ts["q_supply"], -ts["q_supply"])
    write_flow_dir(out, FlowSeries(ts.t, q, force=ts["force"], label="activecab simulate",
                                   meta={"excitation": summary["excitation"]}))
    return Path(out) / "flows.csv"


def write_simulation_report(path: str | Path, job, params: ParameterSet,
                            detailed=None) -> Path:
    """Write the self-contained ``report.html`` of a main job.

    Comfort table against the directive, strokes, flows and power, accelerations, the
    low-frequency components (fig. 6.3), PSDs, transmissibility, and for the active run
    strokes (6.4), flows (6.6) and force tracking (6.5); with ``detailed`` the two plants
    compared.

    Parameters
    ----------
    path : str or Path
        The HTML file.
    job : MainJob
        :func:`activecab.studies.main_job.run_main_job`'s result (``runs``, ``summary``,
        ``comfort``).
    params : ParameterSet
    detailed : MainJob, optional
        The same variants on the detailed (MuJoCo) plant.
    """
    names = job.variants
    digests = {c: job.digest(c) for c in names}
    runs = {c: d.window for c, d in digests.items()}  # the first 45 s of each run
    s = job.summary
    header, rows = comparison_rows(job.comfort)
    warned = [w for c in runs for w in s[c].get("warnings", [])]
    sections = [("Warnings", list_html(warned))] if warned else []
    notes = [f"{c}: {job.comfort[c].assessment.note}." for c in names]
    sections += [("Ride comfort at the seat (ISO 2631-1, 2002/44/EC)",
                 table_html(header, rows, "Seat accelerations as an accelerometer fixed to "
                            "the cabin measures them: translation from heave, roll and pitch "
                            "about O, and the gravity component of the tilt.")
                 + list_html(notes)),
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
                              *[f"{s[c]['power']['mean_supply_kw']:.2f}" for c in runs]],
                             ["peak supply power (kW)",
                              *[f"{s[c]['power']['peak_supply_kw']:.2f}" for c in runs]]],
                            "Thesis (its measured track): 35 mm of +/-100 mm, mean flow "
                            "188.88 l/min; pump 220-280 l/min.")),
                ("Motion", figure_html(sf.motion_figure(runs), "Accelerations, 20 s window")),
                ("Low-frequency components", figure_html(sf.lowpass_figure(runs),
                                                         "Below 3 Hz (fig. 6.3)")),
                ("Spectra", figure_html(sf.psd_figure(digests), "Welch PSDs")),
                ("Transmissibility", figure_html(sf.transmissibility_figure(digests),
                                                 "Lower to upper frame, per axis"))]
    if "active" in runs:
        a = digests["active"]
        sections += [("Strokes (active)", figure_html(
                          sf.stroke_figure(a, 0.5 * params.geometry.stroke), "fig. 6.4")),
                     ("Flows (active)", figure_html(
                          sf.flow_figure(a, tuple(s["active"]["flow"]["pump_lpm"])), "fig. 6.6")),
                     ("Force tracking (active)", figure_html(sf.force_figure(a.window),
                                                             "fig. 6.5"))]
    if detailed is not None:
        both = {**{f"{c} (3-DOF)": d for c, d in digests.items()},
                **{f"{c} (MuJoCo)": detailed.digest(c) for c in detailed.variants}}
        res = {**{f"{c} (3-DOF)": r for c, r in job.comfort.items()},
               **{f"{c} (MuJoCo)": r for c, r in detailed.comfort.items()}}
        h2, r2 = comparison_rows(res)
        sections += [("The two plants on the same excitation",
                      table_html(h2, r2, "3-DOF model against the MuJoCo linkage, same "
                                 "controllers and hydraulics")
                      + figure_html(sf.transmissibility_figure(
                          {"active": digests["active"], "active (MuJoCo)":
                           detailed.digest("active")} if "active" in runs else both),
                          "Transmissibility on both plants"))]
    exc = s["excitation"]
    info = {"parameter set": f"{params.name} (base {params.base})",
            "excitation": f"{exc['label']} (kind {exc['kind']}, seed {exc['seed']})",
            "model": s["model"], "variants": ", ".join(runs),
            "control law (active)": (f"{s['law']['name']} ({s['law']['kind']})"
                                     if isinstance(s.get("law"), dict) else "thesis"),
            "sensor noise seed": s["sensor_seed"]}
    if "law" in s:  # an outer-loop law other than the thesis' (Python API)
        info["outer-loop law"] = s["law"]["name"]
    write_report(path, "activecab: closed-loop simulation", info, sections)
    return Path(path)
