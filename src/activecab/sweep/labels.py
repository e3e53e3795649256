"""How a sweep's inputs and outputs are named on its report: label, display unit, scale.

A swept parameter is stored in SI (``hydraulics.P_s`` in Pa); the report shows it in the
unit an engineer reads (bar), from the parameter's own unit (:func:`display`); an output
keeps the unit of ``summary.json`` (mm, l/min, m/s^2: :mod:`activecab.simulation.units`).
Seeds and text inputs are categories, not a continuous axis (:func:`is_categorical`);
:func:`design_key` groups the points that differ in a seed only, the same design on
different terrain.
"""

from __future__ import annotations

from typing import NamedTuple

from activecab.params.io import field_unit
from activecab.simulation.units import summary_units

__all__ = ["Label", "DISPLAY", "display", "input_label", "output_label", "is_categorical",
           "is_seed", "design_key"]

#: SI unit -> (display unit, factor from SI)
DISPLAY: dict[str, tuple[str, float]] = {
    "Pa": ("bar", 1e-5), "m": ("mm", 1e3), "m^3/s": ("l/min", 6e4), "W": ("kW", 1e-3),
    "rad": ("deg", 57.29577951308232), "m^3": ("l", 1e3),
}
_SCENARIO_UNITS = {"scenario.speed": "m/s", "scenario.duration": "s", "scenario.seed": "1"}


class Label(NamedTuple):
    """An axis label, the display unit and the factor from the stored value to it."""

    text: str
    unit: str
    factor: float = 1.0


def display(unit: str) -> tuple[str, float]:
    """The display unit of an SI ``unit`` and the factor to it (``"Pa"``: bar, 1e-5).

    Parameters
    ----------
    unit : str
    """
    return DISPLAY.get(unit, (unit, 1.0))


def _text(name: str, unit: str) -> str:
    return f"{name} ({unit})" if unit and unit != "1" else name


def input_label(name: str) -> Label:
    """The label of a swept input, in its display unit.

    Parameters
    ----------
    name : str
        ``section.key`` of the parameter set, or ``scenario.speed`` / ``seed`` /
        ``duration``.
    """
    si = _SCENARIO_UNITS.get(name) or field_unit(name)
    unit, factor = display(si)
    return Label(_text(name, unit), unit, factor)


def output_label(key: str) -> Label:
    """The label of a kept output (``active.comfort.a8``: ``m/s^2``), its unit that of
    ``summary.json``.

    Parameters
    ----------
    key : str
        ``<variant>.<section>.<name>`` with an optional ``[i]``.
    """
    dotted = key.split("[")[0]
    unit = summary_units(_nest(dotted, 0.0)).get(dotted, "")
    return Label(_text(key, unit), unit, 1.0)


def _nest(dotted: str, value) -> dict:
    out: dict = value
    for part in reversed(dotted.split(".")):
        out = {part: out}
    return out


def is_seed(name: str) -> bool:
    """True for a seed (``scenario.seed``, ``sensors.seed``...): a category, and what
    tells the same design on different terrain apart.

    Parameters
    ----------
    name : str
    """
    return name.rpartition(".")[2] == "seed" or name.endswith("_seed")


def is_categorical(name: str, values) -> bool:
    """True when a swept input is drawn as categories: a seed, or any non-numeric value.

    Parameters
    ----------
    name : str
    values : iterable
        The input's values over the points.
    """
    return is_seed(name) or any(isinstance(v, (bool, str)) or not isinstance(v, (int, float))
                                for v in values)


def design_key(inputs: dict) -> tuple:
    """The point's design: its inputs without the seeds (sorted by name).

    Parameters
    ----------
    inputs : dict
        A point's swept inputs by name.
    """
    return tuple((k, repr(v)) for k, v in sorted(inputs.items()) if not is_seed(k))
