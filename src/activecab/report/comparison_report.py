"""The controller comparison's files: ``comparison.json``, ``comparison.parquet`` and
``report.html`` (:func:`write_comparison`), from a
:class:`~activecab.studies.compare_controllers.Comparison`."""

from __future__ import annotations

import math
from pathlib import Path

from activecab.studies.compare_controllers import Comparison, variant_names

__all__ = ["write_comparison"]


def _fmt(x, digits: int = 3) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{x:.{digits}g}"


def _report(path: Path, cmp: Comparison) -> None:
    from activecab.comfort.directive import VALUES_NOTE
    from activecab.comfort.methods import CRITERIA
    from activecab.report.html import figure_html, table_html, write_report
    from activecab.report.simulation_figures import transmissibility_figure

    provenance = {
        "parameter set": f"{cmp.params.name} (base {cmp.params.base}"
                         f"{', file ' + cmp.params_source if cmp.params_source else ''})",
        "drives": "; ".join(f"{d['label']}, {d['duration']:.0f} s" for d in cmp.drives),
        "laws (active)": ", ".join(cmp.laws),
        "variants": ", ".join(variant_names(cmp.laws)),
        "model": cmp.model,
    }
    sections = []
    comfort_rows, hw_rows = {}, {}
    for row in cmp.rows:
        key = (row["speed_m_s"], row["seed"])
        comfort_rows.setdefault(key, []).append(
            [row["variant"], _fmt(row["a8_m_s2"]), row["a8_axis"], row["a8_verdict"],
             _fmt(row["vdv_day_m_s175"]), row["vdv_axis"], row["vdv_verdict"],
             row["verdict"], row["additional_methods"] or "suffices",
             _fmt(row["aw_x"]), _fmt(row["aw_y"]), _fmt(row["aw_z"]),
             _fmt(row["aw_roll"]), _fmt(row["aw_pitch"])])
        hw_rows.setdefault(key, []).append(
            [row["variant"], _fmt(row["max_stroke_mm"]), _fmt(row["mean_total_lpm"]),
             _fmt(row["peak_total_lpm"]), _fmt(row["mean_supply_kw"]),
             _fmt(row["peak_supply_kw"]), _fmt(row["valve_saturated_fraction"]),
             row["warnings"]])
    comfort_head = ["variant", "A(8) (m/s^2)", "axis", "A(8) verdict",
                    "daily VDV (m/s^1.75)", "axis", "VDV verdict", "combined verdict",
                    "r.m.s. method (ISO 2631-1 6.3)",
                    "a_w,x (m/s^2)", "a_w,y (m/s^2)", "a_w,z (m/s^2)",
                    "a_w,roll (rad/s^2)", "a_w,pitch (rad/s^2)"]
    hw_head = ["variant", "max |stroke| (mm)", "mean flow (l/min)", "peak flow (l/min)",
               "mean supply power (kW)", "peak supply power (kW)",
               "valve saturated (fraction)", "warnings"]
    for d in cmp.drives:
        key = (d["speed"], d["seed"])
        sections.append((f"Comfort: {d['label']}", table_html(
            comfort_head, comfort_rows[key], f"{VALUES_NOTE}. The r.m.s. method column: "
            f"'suffices' when {CRITERIA}; otherwise the criteria exceeded, and the r.m.s. "
            "A(8) may underestimate the shocks: the daily VDV is the measure to read.")))
        sections.append((f"Strokes, flows, power: {d['label']}",
                         table_html(hw_head, hw_rows[key])))
    tr = cmp.transmissibility
    if tr.get("variants"):
        lo, hi = tr["band_hz"]
        head = ["variant", "axis"] + [f"{f:g} Hz" for f in tr["f_hz"]] + [
            f"max {lo:g}-{hi:g} Hz (at)"]
        body = []
        for variant, axes in tr["variants"].items():
            for axis, r in axes.items():
                pred = r["predicted"] or [None] * len(r["simulated"])
                cells = [_fmt(a) + (f" ({_fmt(b)})" if b is not None else "")
                         for a, b in zip(r["simulated"], pred)]
                band = f"{_fmt(r['simulated_max_band'])} ({r['simulated_max_band_hz']:g} Hz)"
                if r["predicted_max_band"] is not None:
                    band += f"; predicted {_fmt(r['predicted_max_band'])}"
                body.append([variant, axis, *cells, band])
        sections.append(("Transmissibility by sine tests", table_html(
            head, body, f"|upper / lower| of heave, roll and pitch: simulated ({tr['method']}; "
            "the whole nonlinear cascade) and, in parentheses, the law's linear-model "
            "prediction (thesis: the sampled loop of control.design; skyhook and hybrid: "
            "ideal actuators, neither with the cylinders' oil columns, which pass the "
            "lower frame's motion above the force loops' bandwidth; lqg: the law on each "
            "axis's force-loop plant, oil column, valve and IMC included)")))
    if cmp.default_runs:
        from activecab.simulation.digest import digest_of

        fig = transmissibility_figure({c: digest_of(ts) for c, ts in cmp.default_runs.items()})
        sections.append((f"Transmissibility: {cmp.drives[0]['label']}", figure_html(
            fig, "Transmissibility lower -> upper frame, heave, roll and pitch (H1 "
                 f"estimate), each variant on the default drive ({cmp.drives[0]['label']})")))
    write_report(path, "activecab compare-controllers", provenance, sections)


def write_comparison(cmp: Comparison, out: str | Path, report: bool = True) -> list[Path]:
    """Write ``comparison.json``, ``comparison.parquet`` and ``report.html`` into ``out``.

    ``out`` is an existing folder (the command writes into an
    :class:`~activecab.outputs.OutputFolder`'s temporary one).

    Parameters
    ----------
    cmp : Comparison
    out : str or Path
    report : bool
        Write ``report.html``.

    Returns
    -------
    list of Path
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    from activecab.jsontext import dumps
    from activecab.outputs import atomic_path, write_text

    out = Path(out)
    paths = [write_text(out / "comparison.json", dumps(cmp.to_dict()) + "\n")]
    columns = list(cmp.rows[0]) if cmp.rows else []
    table = pa.table({c: [r[c] for r in cmp.rows] for c in columns})
    with atomic_path(out / "comparison.parquet") as tmp:
        pq.write_table(table, tmp)
    paths.append(out / "comparison.parquet")
    if report:
        _report(out / "report.html", cmp)
        paths.append(out / "report.html")
    return paths
