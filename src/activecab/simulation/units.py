"""The unit of every leaf of ``summary.json`` (its top-level ``units`` block).

Light at import (no numpy): :mod:`activecab.api` and :mod:`activecab.studies.main_job`
both use :func:`summary_units`.
"""

from __future__ import annotations

from typing import Mapping

__all__ = ["summary_units"]

_ROT = ("roll", "pitch", "yaw")
_SUFFIX_UNITS = (("_mm_s", "mm/s"), ("_mm", "mm"), ("_lpm", "l/min"), ("_kw", "kW"),
                 ("_n", "N"), ("_deg", "deg"), ("_fraction", "1"), ("_s", "s"), ("_ms", "ms"),
                 ("_hz", "Hz"))
_TOP_UNITS = {"excitation.speed": "m/s", "excitation.duration": "s", "sensor_seed": "1",
              "excitation.seed": "1", "sim_seconds_per_wall_second": "1"}


def _leaf_unit(key: str, value) -> str:
    """The unit of one summary leaf (dotted key); ``""`` for text and flags."""
    if isinstance(value, bool) or isinstance(value, str) or value is None:
        return ""
    if isinstance(value, list) and (not value or isinstance(value[0], str)):
        return ""
    if key in _TOP_UNITS:
        return _TOP_UNITS[key]
    section, _, name = key.rpartition(".")
    section = section.rpartition(".")[2]
    if section == "comfort":
        kind, _, axis = name.partition("_")
        if kind in ("crest",):
            return "1"
        if kind in ("aw", "mtvv"):
            return "rad/s^2" if axis in _ROT else "m/s^2"
        if kind in ("vtv", "a8"):
            return "m/s^2"
        if kind == "vdv":
            return "m/s^1.75"
    if section == "band_rms":
        return "rad/s^2" if name.partition("_")[0] in _ROT else "m/s^2"
    for suffix, unit in _SUFFIX_UNITS:
        if name.endswith(suffix):
            return unit
    return "1"


def summary_units(summary: Mapping, prefix: str = "") -> dict[str, str]:
    """The unit of every leaf of a (nested) summary, by dotted key.

    ``comfort.aw_z`` is ``m/s^2``, ``comfort.vdv_z`` ``m/s^1.75``, ``stroke.max_abs_mm``
    ``mm``, ``flow.mean_total_lpm`` ``l/min``, ``power.mean_supply_kw`` ``kW``, fractions
    and crest factors ``1``; text, flags and warnings ``""``. Lists (one value per
    cylinder) have the unit of their elements.

    Parameters
    ----------
    summary : mapping
        A variant's summary or the whole ``summary.json`` content.
    prefix : str
        Dotted prefix of the keys (used in the recursion).

    Returns
    -------
    dict of str to str
        The top-level ``units`` block of ``summary.json`` is not one of the leaves.
    """
    out = {}
    for key, value in summary.items():
        if not prefix and key == "units":
            continue  # summary.json's own units block
        dotted = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(summary_units(value, f"{dotted}."))
        else:
            out[dotted] = _leaf_unit(dotted, value)
    return out
