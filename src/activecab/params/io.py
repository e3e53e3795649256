"""Reading, overriding, describing and writing parameter sets.

A user file is TOML with the sections of :class:`~activecab.params.schema.ParameterSet`;
any value it gives overrides the default of its ``base`` configuration::

    base = "cabin"          # or "frame"; default "cabin"
    name = "my forwarder"   # default: the file's stem

    [cabin]
    mass = 1900.0

    [hydraulics]
    P_s = 210e5

Every refusal is an :class:`~activecab.errors.InputError` naming the file, the dotted key,
the value and what is allowed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from activecab.errors import InputError
from activecab.files import read_toml
from activecab.params.defaults import CONFIGURATIONS, default
from activecab.params.schema import Cabin, ParameterSet

__all__ = ["load", "from_mapping", "describe", "dumps_toml", "Row", "provenance", "field_unit"]

_SECTIONS = tuple(k for k, f in ParameterSet.model_fields.items()
                  if k not in ("name", "base"))


@dataclass(frozen=True)
class Row:
    """One line of a parameter table."""

    key: str
    value: Any
    unit: str
    tag: str
    source: str
    plausible: tuple[float, float, str] | None = None


def load(path: str | Path) -> ParameterSet:
    """Load a parameter set from a TOML file, overriding the defaults of its ``base``.

    Parameters
    ----------
    path : str or Path
        The TOML file.

    Returns
    -------
    ParameterSet
        With :func:`provenance` recording the file and each key it overrode.

    Raises
    ------
    InputError
        If the file is missing or not TOML, or a key is unknown, of the wrong type or
        physically impossible.
    """
    path = Path(path)
    data = read_toml(path, "parameter file")
    data.setdefault("name", path.stem)
    return from_mapping(data, origin=str(path))


def from_mapping(data: dict[str, Any], origin: str = "<mapping>") -> ParameterSet:
    """Build a parameter set from a nested mapping of overrides (the parsed TOML).

    Parameters
    ----------
    data : dict
        Optional ``base`` and ``name``, then sections of overrides.
    origin : str
        Where the overrides came from, used in error messages and provenance.
    """
    data = dict(data)
    base = data.pop("base", "cabin")
    if base not in CONFIGURATIONS:
        raise InputError(f"{origin}: base", base, f"one of {', '.join(CONFIGURATIONS)}")
    merged = default(base).model_dump()
    merged["name"] = data.pop("name", base)
    merged["base"] = base
    overridden: list[str] = []
    for section, values in data.items():
        if section not in _SECTIONS:
            raise InputError(f"{origin}: {section}", None, "unknown key; allowed: base, "
                             f"name, {', '.join(_SECTIONS)}")
        if not isinstance(values, dict):
            raise InputError(f"{origin}: {section}", values, f"must be a table [{section}]")
        current = merged[section]
        if current is None:  # e.g. a [cabin] table on the frame base mounts a cabin
            current = Cabin().model_dump()
        current.update(values)
        merged[section] = current
        overridden.extend(f"{section}.{key}" for key in values)
    try:
        params = ParameterSet.model_validate(merged)
    except ValidationError as err:
        raise _input_error(err, origin) from None
    params._overrides.update({key: origin for key in overridden})
    return params


def provenance(params: ParameterSet) -> dict[str, str]:
    """Map each overridden dotted key to the file it came from (empty for defaults)."""
    return dict(params._overrides)


def _input_error(err: ValidationError, origin: str) -> InputError:
    """Turn pydantic's first error into one line naming key, value and what is allowed."""
    first = err.errors()[0]
    cause = (first.get("ctx") or {}).get("error")
    if isinstance(cause, InputError):
        return InputError(f"{origin}: {cause.where}", cause.value, cause.allowed)
    loc = [str(p) for p in first["loc"]]
    key = ".".join(loc)
    value = first.get("input")
    kind = first["type"]
    if kind == "extra_forbidden":
        model: type[BaseModel] = ParameterSet
        for part in loc[:-1]:
            ann = model.model_fields[part].annotation
            model = next(a for a in getattr(ann, "__args__", (ann,)) if a is not type(None))
        allowed = ", ".join(model.model_fields)
        return InputError(f"{origin}: {key}", None, f"unknown key; allowed: {allowed}")
    unit = _unit(loc)
    shape = ""
    if isinstance(value, (dict, list)):  # never dump a parsed table into the line
        shape = f"; not a {'table' if isinstance(value, dict) else 'array'}"
        value = None
    ctx = first.get("ctx") or {}
    bounds = {"greater_than": "> {gt}", "greater_than_equal": ">= {ge}",
              "less_than": "< {lt}", "less_than_equal": "<= {le}"}
    if kind in bounds:
        allowed = "a number " + bounds[kind].format(**{k: _fmt(v) for k, v in ctx.items()})
    elif kind in ("float_type", "float_parsing", "finite_number"):
        allowed = "a finite number"
    elif kind in ("int_type", "int_parsing", "int_from_float"):
        allowed = "a whole number"
    elif kind in ("string_type",):
        allowed = "a string"
    else:
        allowed = first["msg"]
    if unit and unit != "1":
        allowed += f" ({unit})"
    return InputError(f"{origin}: {key}", value, allowed + shape)


def _fmt(v: Any) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def _unit(loc: list[str]) -> str:
    if len(loc) != 2 or loc[0] not in _SECTIONS:
        return ""
    ann = ParameterSet.model_fields[loc[0]].annotation
    model = next(a for a in getattr(ann, "__args__", (ann,)) if a is not type(None))
    field = model.model_fields.get(loc[1])
    return (field.json_schema_extra or {}).get("unit", "") if field else ""


def field_unit(dotted: str) -> str:
    """The unit of a parameter by its dotted name (``"hydraulics.P_s"`` is ``"Pa"``), ``""``
    for a name that is no parameter.

    Parameters
    ----------
    dotted : str
        ``section.key``.
    """
    return _unit(dotted.split("."))


def describe(params: ParameterSet) -> list[Row]:
    """Every parameter of a set as a :class:`Row` (value, unit, tag, source).

    Values the user overrode carry the tag ``"user"`` and their file as source. Derived
    properties of the suspended body follow, tagged ``derived``.
    """
    rows: list[Row] = []
    overrides = provenance(params)
    for section in _SECTIONS:
        model = getattr(params, section)
        if model is None:
            continue
        for key, field in type(model).model_fields.items():
            meta = field.json_schema_extra or {}
            dotted = f"{section}.{key}"
            tag, source = meta.get("tag", ""), meta.get("source", "")
            if dotted in overrides:
                tag, source = "user", overrides[dotted]
            bound = meta.get("plausible")
            rows.append(Row(dotted, getattr(model, key), meta.get("unit", ""), tag, source,
                            None if bound is None else tuple(bound)))
    inertia = params.inertia
    rows += [
        Row("suspended.mass", params.mass, "kg", "derived", "frame.mass + cabin.mass"),
        Row("suspended.static_moment", params.static_moment, "kg m", "derived",
            "cabin.mass * cabin.h_cab"),
        Row("suspended.I_xx", float(inertia[0, 0]), "kg m^2", "derived",
            "about O, parallel-axis theorem"),
        Row("suspended.I_yy", float(inertia[1, 1]), "kg m^2", "derived",
            "about O, parallel-axis theorem"),
    ]
    return rows


def dumps_toml(params: ParameterSet) -> str:
    """Write a parameter set as a TOML file that :func:`load` reads back to the same set."""
    lines = [f"base = {_toml_value(params.base)}", f"name = {_toml_value(params.name)}"]
    for section in _SECTIONS:
        model = getattr(params, section)
        if model is None:
            continue
        lines.append(f"\n[{section}]")
        for key in type(model).model_fields:
            value = getattr(model, key)
            if value is None:  # unset (TOML has no null): the default, derived
                lines.append(f"# {key}: unset (derived)")
                continue
            lines.append(f"{key} = {_toml_value(value)}")
    return "\n".join(lines) + "\n"


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    s = str(v).replace("\\", "\\\\").replace('"', '\\"')
    return f'"{s}"'
