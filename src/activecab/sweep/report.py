"""The sweep's report: each output against each swept input, and the Pareto front.

:func:`pareto_mask` marks the points no other point beats in every objective (all
minimised); :func:`write_sweep_report` draws, from the rows of
:func:`activecab.sweep.run.run_sweep`, a scatter of each output against each numeric
swept input, and the comfort metric (the first output among ``comfort.a8``,
``comfort.aw_z``, ``comfort.aw_v``) against the stroke used and the peak flow, with the
front of the three objectives highlighted; then the HTML report
(:func:`activecab.report.html.write_report`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from activecab.report.figures import plt, stamp
from activecab.report.html import figure_html, table_html, write_report
from activecab.simulation.cascade import MODEL
from activecab.sweep.spec import SweepSpec

__all__ = ["pareto_mask", "pareto_columns", "write_sweep_report"]


def pareto_mask(values: np.ndarray) -> np.ndarray:
    """True for the rows of ``values`` (n points x k objectives, minimised) on the front.

    A point is dominated if another is no worse in every objective and better in one.
    """
    v = np.asarray(values, dtype=float)
    keep = np.ones(len(v), dtype=bool)
    for i in range(len(v)):
        others = np.delete(v, i, axis=0)
        dominated = np.all(others <= v[i], axis=1) & np.any(others < v[i], axis=1)
        keep[i] = not dominated.any()
    return keep


def pareto_columns(outputs: list[str]) -> tuple[str, str, str] | None:
    """The (comfort, stroke, flow) output keys of a sweep, or None if one is missing.

    Parameters
    ----------
    outputs : list of str
    """
    def first(suffixes):
        for s in suffixes:
            for key in outputs:
                if key.split("[")[0].endswith(s):
                    return key
        return None

    cols = (first(("comfort.a8", "comfort.aw_z", "comfort.aw_v")),
            first(("stroke.max_abs_mm",)), first(("flow.peak_total_lpm",)))
    return cols if all(cols) else None


def _label(spec: SweepSpec) -> tuple[str, str]:
    s = spec.sweep
    return (s.params or "defaults (cabin)",
            f"scenario {s.scenario or 'forest'}, sweep {Path(spec.source).name}")


def write_sweep_report(path: str | Path, spec: SweepSpec, rows: list[dict]) -> Path:
    """Write the sweep's HTML report.

    Parameters
    ----------
    path : str or Path
    spec : SweepSpec
    rows : list of dict
        The points' rows (:class:`activecab.sweep.run.SweepResult` ``rows``).
    """
    params_label, exc_label = _label(spec)
    ok = [r for r in rows if r["error"] is None]
    inputs = [n for n in spec.parameters
              if all(isinstance(r["inputs"][n], (int, float)) and
                     not isinstance(r["inputs"][n], bool) for r in rows)]
    outputs = list(spec.sweep.outputs)

    def col(name, group):
        return np.array([np.nan if r[group].get(name) is None else float(r[group][name])
                         for r in ok])

    sections = []
    if ok and inputs:
        fig, axes = plt.subplots(len(outputs), len(inputs), squeeze=False,
                                 figsize=(3.2 * len(inputs) + 1, 2.4 * len(outputs) + 0.8))
        for i, out in enumerate(outputs):
            for j, inp in enumerate(inputs):
                ax = axes[i, j]
                ax.plot(col(inp, "inputs"), col(out, "outputs"), "o", ms=3.5, alpha=0.7)
                if i == len(outputs) - 1:
                    ax.set_xlabel(inp, fontsize=8)
                if j == 0:
                    ax.set_ylabel(out, fontsize=7)
                ax.tick_params(labelsize=7)
                ax.grid(alpha=0.3)
        fig.tight_layout(rect=(0, 0.04, 1, 1))
        stamp(fig, params_label, exc_label, MODEL)
        sections.append(("Outputs against inputs", figure_html(
            fig, "Each kept output against each swept input (successful points)")))
    cols = pareto_columns(outputs)
    front_rows = []
    if ok and cols:
        v = np.column_stack([col(c, "outputs") for c in cols])
        finite = np.all(np.isfinite(v), axis=1)
        mask = np.zeros(len(v), dtype=bool)
        mask[finite] = pareto_mask(v[finite])
        fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
        for ax, k in zip(axes, (1, 2)):
            ax.plot(v[~mask, k], v[~mask, 0], "o", color="0.6", ms=4, label="dominated")
            # the front of three objectives, projected: points, not a curve
            ax.plot(v[mask, k], v[mask, 0], "o", color="C3", ms=5,
                    label="Pareto front (comfort, stroke, flow)")
            ax.set_xlabel(cols[k])
            ax.set_ylabel(cols[0])
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=8)
        fig.tight_layout(rect=(0, 0.05, 1, 1))
        stamp(fig, params_label, exc_label, MODEL)
        sections.append(("Pareto front", figure_html(
            fig, "Comfort against stroke used and peak supply flow; red: the points no "
                 "other point beats in all three")))
        idx = np.flatnonzero(mask)
        front = sorted(idx, key=lambda i: v[i, 0])
        front_rows = [[ok[i]["index"], *[_fmt(ok[i]["inputs"][n]) for n in spec.parameters],
                       *[f"{v[i, k]:.4g}" for k in range(3)]] for i in front]
        sections.append(("Pareto points", table_html(
            ["point", *spec.parameters, *cols], front_rows, "Sorted by comfort")))
    failed = [r for r in rows if r["error"] is not None]
    if failed:
        sections.append(("Failed points", table_html(
            ["point", *spec.parameters, "error"],
            [[r["index"], *[_fmt(r["inputs"][n]) for n in spec.parameters], r["error"]]
             for r in failed])))
    return write_report(path, f"activecab sweep: {spec.sweep.name}",
                        {"sweep file": spec.source, "parameter set": params_label,
                         "excitation": exc_label, "model": MODEL,
                         "sampling": f"{spec.sweep.sampling} (seed {spec.sweep.seed})",
                         "controllers": ", ".join(spec.sweep.controllers),
                         "points": f"{len(rows)} ({len(failed)} failed)"}, sections)


def _fmt(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)
