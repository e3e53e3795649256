"""Catalogues of valves and sensors described by their data-sheet numbers (TOML).

A catalogue file holds ``[[valve]]`` and/or ``[[sensor]]`` tables (see the shipped
``data/valves.toml`` and ``data/sensors.toml`` for every key and its unit). The shipped
entries are **example numbers, not data-sheet values**: replace them with the numbers of
the data sheet of the part you consider. A user file replaces the sections it defines; a
section it leaves out comes from the shipped examples.

Every entry is validated strictly (numbers must be numbers, unknown keys are refused) and
any problem is one :class:`~activecab.errors.InputError` line naming the file, the entry
and the key.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from activecab.errors import InputError
from activecab.files import parse_toml, read_text

__all__ = ["ValveEntry", "SensorEntry", "Catalogue", "load_catalogue", "SENSOR_UNITS",
           "DEFAULT_FILES"]

DEFAULT_FILES = ("valves.toml", "sensors.toml")

#: the unit of ``resolution``, ``accuracy`` and ``range_max`` for each sensor kind
SENSOR_UNITS = {"rate": "deg/s", "acceleration": "m/s^2", "angle": "deg",
                "pressure": "bar"}


class _Entry(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True,
                              allow_inf_nan=False)


class ValveEntry(_Entry):
    """A proportional or servo valve by its data-sheet numbers (units in the key names)."""

    name: str = Field(min_length=1)
    rated_flow_l_min: float = Field(gt=0, description="rated flow at the rated drop")
    rated_drop_bar_per_landing: float = Field(gt=0, description="rated pressure drop "
                                              "per landing (metering edge)")
    f_3db_hz: float = Field(gt=0, description="frequency at -3 dB amplitude")
    f_90deg_hz: float = Field(gt=0, description="frequency at 90 deg phase lag")
    max_flow_l_min: float | None = Field(None, gt=0, description="data-sheet flow limit")
    max_pressure_bar: float | None = Field(None, gt=0, description="maximum operating "
                                           "pressure")
    note: str = ""


class SensorEntry(_Entry):
    """A sensor by its data-sheet numbers; units of kind in :data:`SENSOR_UNITS`."""

    name: str = Field(min_length=1)
    kind: Literal["rate", "acceleration", "angle", "pressure"]
    bandwidth_hz: float | None = Field(None, gt=0, description="-3 dB bandwidth; leave "
                                       "out if the data sheet gives none")
    resolution: float | None = Field(None, gt=0)
    accuracy: float | None = Field(None, gt=0)
    range_max: float | None = Field(None, gt=0, description="+/- range (0..max for "
                                    "pressure)")
    output_rate_hz: float | None = Field(None, gt=0, description="digital output data "
                                         "rate")
    note: str = ""



class _File(_Entry):
    valve: list[ValveEntry] | None = None
    sensor: list[SensorEntry] | None = None


@dataclass(frozen=True)
class Catalogue:
    """Valves and sensors, each list with the file it came from."""

    valves: tuple[ValveEntry, ...]
    sensors: tuple[SensorEntry, ...]
    valves_source: str
    sensors_source: str


def _read(text: str, origin: str) -> _File:
    data = parse_toml(text, origin, "catalogue")
    try:
        parsed = _File.model_validate(data)
    except ValidationError as err:
        first = err.errors()[0]
        loc = first["loc"]
        where = ".".join(str(p) for p in loc)
        if len(loc) >= 2 and isinstance(loc[1], int):
            entries = data.get(loc[0]) or []
            name = entries[loc[1]].get("name") if loc[1] < len(entries) and isinstance(
                entries[loc[1]], dict) else None
            where = f"{loc[0]}[{loc[1]}]" + (f" ({name!r})" if name else "") + (
                "." + ".".join(str(p) for p in loc[2:]) if len(loc) > 2 else "")
        kind = first["type"]
        if kind == "extra_forbidden":
            section = ValveEntry if loc[0] == "valve" else SensorEntry
            allowed = ("unknown key; allowed: " + ", ".join(section.model_fields)
                       if len(loc) > 2 else "unknown section; allowed: valve, sensor")
            raise InputError(f"{origin}: {where}", None, allowed) from None
        msg = first["msg"].removeprefix("Value error, ")
        value = first.get("input") if kind != "missing" else None
        if isinstance(value, dict):
            value = None
        raise InputError(f"{origin}: {where}", value, msg) from None
    for section in ("valve", "sensor"):
        entries = getattr(parsed, section) or []
        names = [e.name for e in entries]
        dup = next((n for n in names if names.count(n) > 1), None)
        if dup is not None:
            raise InputError(f"{origin}: {section}", dup, "entry names must be unique")
        if getattr(parsed, section) is not None and not entries:
            raise InputError(f"{origin}: {section}", None, "at least one entry")
    return parsed


def _shipped(name: str) -> tuple[_File, str]:
    ref = resources.files("activecab.sizing").joinpath("data", name)
    return _read(ref.read_text(encoding="utf-8"), f"activecab/sizing/data/{name}"), \
        f"activecab/sizing/data/{name} (example numbers)"


def load_catalogue(path: str | Path | None = None) -> Catalogue:
    """The shipped example catalogue, with the sections a user file defines replaced.

    Raises
    ------
    InputError
        Unreadable file, invalid TOML, an unknown section or key, a value of the wrong
        type or out of range, duplicate names, or a file with neither section.
    """
    valves, v_src = _shipped(DEFAULT_FILES[0])
    sensors, s_src = _shipped(DEFAULT_FILES[1])
    v_list, s_list = valves.valve, sensors.sensor
    if path is not None:
        path = Path(path)
        user = _read(read_text(path, "catalogue"), str(path))
        if user.valve is None and user.sensor is None:
            raise InputError(str(path), None, "defines no [[valve]] or [[sensor]] entry")
        if user.valve is not None:
            v_list, v_src = user.valve, str(path)
        if user.sensor is not None:
            s_list, s_src = user.sensor, str(path)
    return Catalogue(tuple(v_list or ()), tuple(s_list or ()), v_src, s_src)
