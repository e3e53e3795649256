"""Comfort results as table rows: value, unit, and the comparison with the directive.

The simulate command and the HTML report print these rows; every number in them is a
field of :class:`~activecab.comfort.evaluate.ComfortResult`, formatted here only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from activecab.comfort import directive, methods
from activecab.comfort.evaluate import ComfortResult

__all__ = ["ComfortRow", "COMFORT_REACTIONS", "comfort_reaction", "comfort_rows",
           "comparison_rows"]

# ISO 2631-1 Annex C.2.3: approximate reactions to the vibration total value (m/s^2); the
# printed ranges overlap.
COMFORT_REACTIONS: tuple[tuple[float, float, str], ...] = (
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, float("inf"), "extremely uncomfortable"),
)


@dataclass(frozen=True)
class ComfortRow:
    """One table row: quantity, value, unit, what it is compared with, and the verdict."""

    quantity: str
    value: float
    unit: str
    reference: str = ""
    verdict: str = ""


def comfort_reaction(vtv: float) -> str:
    """The ISO 2631-1 Annex C reaction(s) whose range holds ``vtv`` (m/s^2), e.g.
    ``"a little uncomfortable / fairly uncomfortable"`` where two ranges overlap."""
    names = [name for lo, hi, name in COMFORT_REACTIONS if lo <= vtv < hi]
    return " / ".join(names)


def comfort_rows(r: ComfortResult) -> list[ComfortRow]:
    """The comfort table of one run."""
    hours = r.exposure_s / 3600.0
    v = r.assessment
    action_limit = f"action {directive.ACTION_A8:g}, limit {directive.LIMIT_A8:g}"
    rows = [
        ComfortRow("a_w x (Wd)", r.aw_x, "m/s^2", f"1.4 a_wx = {1.4 * r.aw_x:.3g}"),
        ComfortRow("a_w y (Wd)", r.aw_y, "m/s^2", f"1.4 a_wy = {1.4 * r.aw_y:.3g}"),
        ComfortRow("a_w z (Wk)", r.aw_z, "m/s^2"),
        ComfortRow("a_w roll (We)", r.aw_roll, "rad/s^2", "k = 0.63 m/rad"),
        ComfortRow("a_w pitch (We)", r.aw_pitch, "rad/s^2", "k = 0.4 m/rad"),
        ComfortRow("vibration total value (comfort)", r.vtv, "m/s^2", "ISO 2631-1 C.2.3",
                   comfort_reaction(r.vtv)),
        ComfortRow("VDV z over the record", r.vdv_z, "m/s^1.75"),
        ComfortRow("MTVV z", r.mtvv["z"], "m/s^2",
                   f"MTVV/a_w <= {methods.MTVV_RATIO_LIMIT:g} for the r.m.s. method "
                   "(ISO 2631-1 6.3.3)", _ratio_verdict("MTVV/a_w", r.mtvv["z"], r.aw_z,
                                                        methods.MTVV_RATIO_LIMIT)),
        ComfortRow("crest factor z", r.crest["z"], "1",
                   f"<= {methods.CREST_LIMIT:g} for the r.m.s. method (ISO 2631-1 6.2.1)",
                   _bound(r.crest["z"], methods.CREST_LIMIT)),
        ComfortRow("r.m.s. method (ISO 2631-1 6.3, axes x, y, z)", math.nan, "",
                   methods.CRITERIA + "; otherwise read the daily VDV",
                   "suffices" if v.basic_method_ok else
                   f"not enough ({', '.join(v.additional)}): read the daily VDV"),
        ComfortRow(f"A(8), {hours:g} h a day", v.a8, "m/s^2", action_limit,
                   f"axis {v.a8_axis}, {v.a8_verdict}"),
        ComfortRow(f"daily VDV, {hours:g} h a day", v.vdv_day, "m/s^1.75",
                   f"action {directive.ACTION_VDV:g}, limit {directive.LIMIT_VDV:g}",
                   f"axis {v.vdv_axis}, {v.vdv_verdict}"),
        ComfortRow("directive 2002/44/EC (the worse of A(8) and daily VDV)", math.nan, "",
                   "either measure is allowed; the worse verdict applies", v.verdict),
    ]
    for key, value in r.band_rms.items():
        if key.startswith("z_"):
            lo, hi = key[2:-2].split("_")
            rows.append(ComfortRow(f"z r.m.s. {lo.replace('p', '.')}-"
                                   f"{hi.replace('p', '.')} Hz (unweighted)", value,
                                   "m/s^2"))
    return rows


def _bound(value: float, limit: float) -> str:
    """``"<= 9"`` or ``"> 9"``: a value against an ISO 2631-1 bound."""
    return f"{'<=' if value <= limit else '>'} {limit:g}"


def _ratio_verdict(name: str, value: float, aw: float, limit: float) -> str:
    """``"MTVV/a_w 2.33 > 1.5"``: a ratio to a_w against its bound ("" when a_w is 0)."""
    if not aw > 0:
        return ""
    return f"{name} {value / aw:.2f} {_bound(value / aw, limit)}"


def comparison_rows(results: dict[str, ComfortResult]
                    ) -> tuple[list[str], list[list[str]]]:
    """Side-by-side table of several runs (e.g. locked, passive, active).

    Returns the header (``quantity``, ``unit``, one column per run, ``reference``) and the
    rows as formatted strings, verdicts in brackets after the value (the combined
    directive row holds the verdict alone).

    Parameters
    ----------
    results : dict of str to ComfortResult

    Returns
    -------
    header : list of str
    rows : list of list of str
    """
    names = list(results)
    per_run = [comfort_rows(results[n]) for n in names]
    header = ["quantity", "unit", *names, "reference"]
    rows = []
    for i, first in enumerate(per_run[0]):
        cells = []
        for run in per_run:
            row = run[i]
            if math.isnan(row.value):  # a verdict without a number of its own
                cells.append(row.verdict)
            else:
                cells.append(f"{row.value:.4g}" + (f" ({row.verdict})" if row.verdict
                                                   else ""))
        reference = first.reference if "1.4 a_w" not in first.reference else ""
        rows.append([first.quantity, first.unit, *cells, reference])
    return header, rows
