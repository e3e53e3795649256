"""When the basic r.m.s. evaluation does not suffice (ISO 2631-1 6.2.1 and 6.3).

The weighted r.m.s. a_w (and with it A(8)) is the basic evaluation; ISO 2631-1 6.2.1
deems it normally sufficient for a crest factor up to 9, and 6.3.3 calls for the
additional methods, the running r.m.s. (MTVV) and the fourth-power vibration dose value
(VDV), when

- a crest factor exceeds 9,
- MTVV / a_w exceeds 1.5, or
- VDV / (a_w T^(1/4)) exceeds 1.75 (T the measured duration),

on a translational seat axis (x, y, z). The r.m.s. may then underestimate the shocks, and
the daily VDV, Directive 2002/44/EC's other measure, is the one to read.
:func:`additional_methods` says which criteria one run exceeds; the directive's verdict
(:func:`activecab.comfort.directive.judge`) carries its answer.
"""

from __future__ import annotations

from typing import Mapping

__all__ = ["CREST_LIMIT", "MTVV_RATIO_LIMIT", "VDV_RATIO_LIMIT", "CRITERIA",
           "additional_methods"]

CREST_LIMIT = 9.0          # ISO 2631-1 6.2.1
MTVV_RATIO_LIMIT = 1.5     # ISO 2631-1 6.3.3, eq. (9)
VDV_RATIO_LIMIT = 1.75     # ISO 2631-1 6.3.3, eq. (10)

#: the criteria in words, with their bounds (for a table's reference cell or a note)
CRITERIA = (f"crest factor <= {CREST_LIMIT:g}, MTVV/a_w <= {MTVV_RATIO_LIMIT:g}, "
            f"VDV/(a_w T^1/4) <= {VDV_RATIO_LIMIT:g}")

_AXES = ("x", "y", "z")


def additional_methods(comfort: Mapping, duration_s: float | None = None) -> list[str]:
    """What in one run calls for the additional methods of ISO 2631-1 6.3, in words.

    On the translational seat axes (x, y, z) with a non-zero a_w: a crest factor above 9,
    MTVV/a_w above 1.5, VDV/(a_w T^(1/4)) above 1.75.

    Parameters
    ----------
    comfort : mapping
        A run's comfort numbers by summary name (``aw_x``, ``crest_x``, ``mtvv_x``,
        ``vdv_x``, ... and optionally ``duration_s``), e.g. a variant's ``comfort``
        section of ``summary.json``.
    duration_s : float, optional
        The measured duration T (s); default ``comfort["duration_s"]``; without either
        the VDV ratio is not checked.

    Returns
    -------
    list of str
        The largest value of each criterion exceeded, with its axis, e.g.
        ``["MTVV/a_w 1.6 (z)"]``; empty when the basic r.m.s. method suffices.
    """
    if duration_s is None:
        duration_s = comfort.get("duration_s")
    ratios: dict[str, dict[str, float]] = {"crest factor": {}, "MTVV/a_w": {},
                                           "VDV/(a_w T^1/4)": {}}
    for axis in _AXES:
        aw = comfort.get(f"aw_{axis}") or 0.0
        if aw <= 0:
            continue
        if comfort.get(f"crest_{axis}") is not None:
            ratios["crest factor"][axis] = comfort[f"crest_{axis}"]
        if comfort.get(f"mtvv_{axis}") is not None:
            ratios["MTVV/a_w"][axis] = comfort[f"mtvv_{axis}"] / aw
        if comfort.get(f"vdv_{axis}") is not None and duration_s:
            ratios["VDV/(a_w T^1/4)"][axis] = comfort[f"vdv_{axis}"] / (aw * duration_s ** 0.25)
    found = []
    for (name, values), limit in zip(ratios.items(),
                                     (CREST_LIMIT, MTVV_RATIO_LIMIT, VDV_RATIO_LIMIT)):
        if values:
            axis = max(values, key=values.get)
            if values[axis] > limit:
                found.append(f"{name} {values[axis]:.3g} ({axis})")
    return found
