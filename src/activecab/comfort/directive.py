"""Daily whole-body vibration exposure after Directive 2002/44/EC.

The directive (Article 3(2), Annex B) rates a worker's daily exposure by

- A(8), the daily exposure expressed as the continuous equivalent over 8 h: the highest of
  1.4 a_wx, 1.4 a_wy and a_wz, the ISO 2631-1 weighted r.m.s. accelerations (Wd, Wd, Wk)
  on the seat, scaled by sqrt(T / 8 h) for a daily exposure time T (an a_w measured over
  a representative period stands for the whole of T);
- or, at the member state's choice, the vibration dose value: the highest of 1.4 VDV_x,
  1.4 VDV_y and VDV_z over the day; a VDV measured over t_meas is scaled to the day by
  (T / t_meas)^(1/4) (ISO 2631-1 6.3.2 / B.3.2: the fourth-power dose adds up in time).

and compares it with the exposure action value, 0.5 m/s^2 (VDV 9.1 m/s^1.75), and the
exposure limit value, 1.15 m/s^2 (VDV 21 m/s^1.75).

:func:`assess` is the one place a run's verdict is formed: both verdicts, the combined
one (the worse of the two: the directive allows either measure) and, from
:mod:`activecab.comfort.methods`, whether ISO 2631-1 6.3 leaves the r.m.s. method (A(8))
sufficient or makes the daily VDV the measure to read.

Thesis slip: Table 2.1 prints the whole-body limit value as 1.1 m/s^2; Article 3(2)(a)
of the directive says 1.15 m/s^2, which is used here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from typing import Mapping, Sequence

from activecab.comfort.iso2631 import K_HEALTH
from activecab.comfort.methods import CRITERIA, additional_methods
from activecab.errors import InputError

__all__ = [
    "REFERENCE_DURATION_S",
    "ACTION_A8",
    "LIMIT_A8",
    "ACTION_VDV",
    "LIMIT_VDV",
    "Exposure",
    "a8",
    "daily_vdv",
    "per_axis",
    "verdict",
    "VERDICTS",
    "worse",
    "exposure",
    "Assessment",
    "assess",
    "short",
    "VALUES_NOTE",
    "table_note",
]

REFERENCE_DURATION_S = 8 * 3600.0  # the 8-hour reference period T_0 of A(8)
ACTION_A8 = 0.5      # m/s^2, Art. 3(2)(b)
LIMIT_A8 = 1.15      # m/s^2, Art. 3(2)(a) (thesis Table 2.1 prints 1.1)
ACTION_VDV = 9.1     # m/s^1.75, Art. 3(2)(b)
LIMIT_VDV = 21.0     # m/s^1.75, Art. 3(2)(a)

_AXES = ("x", "y", "z")

#: the action and limit values in one line (under a table of verdicts)
VALUES_NOTE = (f"directive 2002/44/EC: action value {ACTION_A8:g} m/s^2 A(8) or "
               f"{ACTION_VDV:g} m/s^1.75 daily VDV, limit value {LIMIT_A8:g} m/s^2 or "
               f"{LIMIT_VDV:g} m/s^1.75; the worse of the two verdicts applies")


def _check_time(name: str, value: float) -> float:
    try:
        t = float(value)
    except (TypeError, ValueError):
        raise InputError(name, value, "a duration > 0 (s)") from None
    if not (math.isfinite(t) and t > 0):
        raise InputError(name, value, "a duration > 0 (s)")
    return t


def _highest(values: dict[str, float]) -> tuple[float, str]:
    weighted = {ax: K_HEALTH[ax] * values[ax] for ax in _AXES}
    axis = max(weighted, key=weighted.get)
    return weighted[axis], axis


def a8(aw: dict[str, float], exposure_s: float) -> tuple[float, str]:
    """Daily exposure A(8) (m/s^2) and the axis that sets it.

    Parameters
    ----------
    aw : dict
        ``{"x": a_wx, "y": a_wy, "z": a_wz}``, weighted r.m.s. on the seat (m/s^2, k = 1).
    exposure_s : float
        Daily exposure time T (s).

    Returns
    -------
    (float, str)
        max(1.4 a_wx, 1.4 a_wy, a_wz) sqrt(T / 8 h), and ``"x"``, ``"y"`` or ``"z"``.
    """
    t = _check_time("exposure_s", exposure_s)
    value, axis = _highest(aw)
    return value * math.sqrt(t / REFERENCE_DURATION_S), axis


def daily_vdv(vdv: dict[str, float], measured_s: float, exposure_s: float
              ) -> tuple[float, str]:
    """Daily vibration dose value (m/s^1.75) and the axis that sets it.

    ``vdv`` holds VDV_x, VDV_y, VDV_z measured over ``measured_s``; the day's dose is
    max(1.4 VDV_x, 1.4 VDV_y, VDV_z) (exposure_s / measured_s)^(1/4).

    Parameters
    ----------
    vdv : dict of str to float
        VDV_x, VDV_y, VDV_z (m/s^1.75).
    measured_s : float
        Duration of the measurement (s).
    exposure_s : float
        Daily exposure time (s).
    """
    tm = _check_time("measured_s", measured_s)
    t = _check_time("exposure_s", exposure_s)
    value, axis = _highest(vdv)
    return value * (t / tm) ** 0.25, axis


def per_axis(aw: dict[str, float], vdv: dict[str, float], measured_s: float,
             exposure_s: float) -> dict[str, tuple[float, float]]:
    """Each seat axis's daily A(8) and VDV: what :func:`a8` and :func:`daily_vdv` take the
    largest of.

    Parameters
    ----------
    aw, vdv : dict of str to float
        a_wx, a_wy, a_wz (m/s^2) and VDV_x, VDV_y, VDV_z (m/s^1.75) of the measurement.
    measured_s, exposure_s : float
        The measurement's duration and the daily exposure time (s).

    Returns
    -------
    dict of str to (float, float)
        ``{"x": (1.4 a_wx sqrt(T / 8 h), 1.4 VDV_x (T / t)^(1/4)), "y": ..., "z": ...}``.
    """
    tm = _check_time("measured_s", measured_s)
    t = _check_time("exposure_s", exposure_s)
    return {ax: (K_HEALTH[ax] * aw[ax] * math.sqrt(t / REFERENCE_DURATION_S),
                 K_HEALTH[ax] * vdv[ax] * (t / tm) ** 0.25) for ax in _AXES}


def verdict(value: float, action: float, limit: float) -> str:
    """``"below action value"``, ``"above action value"`` or ``"above limit value"``.

    Parameters
    ----------
    value : float
        A(8) (m/s^2) or daily VDV (m/s^1.75).
    action, limit : float
        The directive's action and limit values in the same unit.
    """
    if value > limit:
        return "above limit value"
    if value > action:
        return "above action value"
    return "below action value"


VERDICTS = ("below action value", "above action value", "above limit value")  # mild first


def worse(*verdicts: str) -> str:
    """The worst of :func:`verdict`'s answers: the directive's verdict on A(8) and VDV.

    The directive lets the daily exposure be assessed by A(8) or by the daily VDV; a run
    reads as the worse of the two.

    Parameters
    ----------
    *verdicts : str
        Answers of :func:`verdict` (at least one).

    Returns
    -------
    str
        The one furthest along :data:`VERDICTS`.
    """
    if not verdicts:
        raise InputError("verdicts", "none", "at least one verdict")
    for v in verdicts:
        if v not in VERDICTS:
            raise InputError("verdict", v, f"one of {', '.join(VERDICTS)}")
    return max(verdicts, key=VERDICTS.index)


@dataclass(frozen=True)
class _Verdicts:
    """A(8) and the daily VDV, each with its governing axis and verdict."""

    a8: float                 # m/s^2
    a8_axis: str
    a8_verdict: str
    vdv_day: float            # m/s^1.75
    vdv_axis: str
    vdv_verdict: str

    @property
    def verdict(self) -> str:
        """The worse of :attr:`a8_verdict` and :attr:`vdv_verdict` (:func:`worse`)."""
        return worse(self.a8_verdict, self.vdv_verdict)


@dataclass(frozen=True)
class Exposure(_Verdicts):
    """A day's exposure against the directive."""

    exposure_s: float          # s


def exposure(aw: dict[str, float], vdv: dict[str, float], measured_s: float,
             exposure_s: float) -> Exposure:
    """A(8) and daily VDV with their verdicts (see :func:`a8`, :func:`daily_vdv`).

    Parameters
    ----------
    aw : dict of str to float
        Weighted r.m.s. a_wx, a_wy, a_wz (m/s^2).
    vdv : dict of str to float
        VDV_x, VDV_y, VDV_z (m/s^1.75).
    measured_s : float
        Duration of the measurement (s).
    exposure_s : float
        Daily exposure time (s).
    """
    value, axis = a8(aw, exposure_s)
    dose, dose_axis = daily_vdv(vdv, measured_s, exposure_s)
    return Exposure(exposure_s=float(exposure_s), a8=value, a8_axis=axis,
                    a8_verdict=verdict(value, ACTION_A8, LIMIT_A8),
                    vdv_day=dose, vdv_axis=dose_axis,
                    vdv_verdict=verdict(dose, ACTION_VDV, LIMIT_VDV))


def short(verdict_text: str) -> str:
    """``"above action value"`` as ``"above action"`` (for narrow table cells).

    Parameters
    ----------
    verdict_text : str
        One of :data:`VERDICTS`.
    """
    return verdict_text.removesuffix(" value")


@dataclass(frozen=True)
class Assessment(_Verdicts):
    """The directive's verdict on one run as the directive gives it.

    A(8) and the daily VDV, each with its axis and verdict; the combined verdict
    (:attr:`verdict`, the worse of the two); and what ISO 2631-1 6.3 says of the basic
    r.m.s. method on this run (:attr:`additional`, empty when it suffices), from which
    :attr:`note` says which measure applies.
    """

    additional: tuple[str, ...] = ()

    @property
    def basic_method_ok(self) -> bool:
        """True when ISO 2631-1 6.3 leaves the r.m.s. method (A(8)) sufficient."""
        return not self.additional

    @property
    def note(self) -> str:
        """One sentence: which measure applies on this run, and the combined verdict."""
        if self.additional:
            return (f"ISO 2631-1 6.3: {', '.join(self.additional)} exceed the basic "
                    f"method's bounds ({CRITERIA}), so the r.m.s. A(8) may underestimate "
                    f"the shocks and the daily VDV is the measure to read "
                    f"({short(self.vdv_verdict)}); the directive's verdict, the worse of "
                    f"the two, is {short(self.verdict)}")
        return (f"ISO 2631-1 6.3: the basic r.m.s. method suffices ({CRITERIA}); A(8) "
                f"and the daily VDV both apply, the worse of the two, "
                f"{short(self.verdict)}, is the directive's verdict")

    def summary(self) -> dict:
        """The summary keys: ``a8``, ``a8_axis``, ``a8_verdict``, ``vdv_day``,
        ``vdv_axis``, ``vdv_verdict``, ``verdict`` and ``additional_methods``."""
        return {"a8": self.a8, "a8_axis": self.a8_axis, "a8_verdict": self.a8_verdict,
                "vdv_day": self.vdv_day, "vdv_axis": self.vdv_axis,
                "vdv_verdict": self.vdv_verdict, "verdict": self.verdict,
                "additional_methods": list(self.additional)}


def assess(comfort: Mapping, duration_s: float | None = None) -> Assessment:
    """The directive's verdict on one run from its comfort numbers.

    The one place a verdict is formed: the verdicts of A(8) and of the daily VDV against
    the action and limit values (:func:`verdict`), their combination (:func:`worse`) and
    the ISO 2631-1 6.3 criteria (:func:`activecab.comfort.methods.additional_methods`).

    Parameters
    ----------
    comfort : mapping
        A run's comfort numbers by summary name: ``a8``, ``a8_axis``, ``vdv_day``,
        ``vdv_axis`` and, for the 6.3 criteria, ``aw_*``, ``crest_*``, ``mtvv_*``,
        ``vdv_*`` (a variant's ``comfort`` section of ``summary.json``, or
        :meth:`activecab.comfort.evaluate.ComfortResult.summary` without its prefix).
    duration_s : float, optional
        The measured duration (s), for the VDV ratio; default ``comfort["duration_s"]``.

    Returns
    -------
    Assessment
    """
    a8_value, dose = float(comfort["a8"]), float(comfort["vdv_day"])
    return Assessment(a8=a8_value, a8_axis=str(comfort.get("a8_axis", "")),
                      a8_verdict=verdict(a8_value, ACTION_A8, LIMIT_A8),
                      vdv_day=dose, vdv_axis=str(comfort.get("vdv_axis", "")),
                      vdv_verdict=verdict(dose, ACTION_VDV, LIMIT_VDV),
                      additional=tuple(additional_methods(comfort, duration_s)))


def table_note(calls: Mapping[str, Sequence[str]]) -> str:
    """The ISO 2631-1 6.3 line under a table of several runs' verdicts.

    Parameters
    ----------
    calls : mapping of str to sequence of str
        Each run's name and its :attr:`Assessment.additional` (runs whose basic method
        suffices may be left out or map to an empty sequence).

    Returns
    -------
    str
        Which runs call for the additional methods and why, and that the daily VDV is
        then the measure to read; or that the r.m.s. method suffices on every run.
    """
    found = {name: list(why) for name, why in calls.items() if why}
    if not found:
        return (f"ISO 2631-1 6.3: the basic r.m.s. method suffices on every run ({CRITERIA}); "
                "A(8) and the daily VDV both apply, the worse of the two is the verdict")
    return (f"ISO 2631-1 6.3 calls for the additional methods (the basic r.m.s. method "
            f"holds for {CRITERIA}): "
            + "; ".join(f"{name} {', '.join(why)}" for name, why in found.items())
            + "; the r.m.s. A(8) may underestimate the shocks, so the daily VDV is the "
              "measure to read; the directive's verdict is the worse of the two")
