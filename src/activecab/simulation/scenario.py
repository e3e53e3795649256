"""Scenarios: what the lower frame does during a run.

A scenario names the excitation of :func:`activecab.excitation.build`: synthetic (the
forwarder on a forest track, seeded) or a measured CSV, with its duration and speed. The
built-in ``forest`` is the default scenario of ``make demo``: the ``cabin`` configuration's
loaded forwarder on a synthetic forest track at terrain speed. A scenario file is TOML::

    [scenario]
    duration = 120.0        # s
    speed = 0.8             # m/s (synthetic only)
    seed = 3                # synthetic terrain
    excitation = "track.csv"  # optional: a measured file instead (path relative to the file)
    law = "thesis"          # optional: the active variant's law (activecab.control.laws)

``--law`` on the command line takes precedence over the scenario's ``law``.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from activecab.errors import InputError
from activecab.files import read_toml

__all__ = ["Scenario", "SCENARIOS", "load_scenario"]


class Scenario(BaseModel):
    """A run's excitation: synthetic (seeded) or a measured CSV."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)

    name: str = "forest"
    duration: float = Field(60.0, ge=0.1, le=28800)
    speed: float | None = Field(None, gt=0, le=10)
    seed: int = Field(0, ge=0)
    excitation: str | None = None
    law: str | None = None


SCENARIOS = {"forest": Scenario(name="forest", duration=60.0, speed=1.0, seed=0)}


def load_scenario(name_or_file: str | None) -> Scenario:
    """The built-in scenario of that name, or a scenario TOML file.

    Parameters
    ----------
    name_or_file : str, optional
        ``"forest"`` (default) or a path to a TOML file with a ``[scenario]`` table.
    """
    if name_or_file is None:
        return SCENARIOS["forest"]
    if name_or_file in SCENARIOS:
        return SCENARIOS[name_or_file]
    path = Path(name_or_file)
    if not path.exists():
        raise InputError("--scenario", name_or_file, "a built-in scenario "
                         f"({', '.join(SCENARIOS)}) or an existing TOML file")
    data = read_toml(path, "scenario file")
    table = data.get("scenario")
    if not isinstance(table, dict) or set(data) - {"scenario"}:
        raise InputError(str(path), None, "must hold exactly one [scenario] table")
    table = dict(table)
    table.setdefault("name", path.stem)
    if isinstance(table.get("excitation"), str):
        table["excitation"] = str((path.parent / table["excitation"]).resolve())
    try:
        return Scenario.model_validate(table)
    except ValidationError as err:
        first = err.errors()[0]
        key = ".".join(str(x) for x in first["loc"])
        raise InputError(f"{path}: scenario.{key}", first.get("input"), first["msg"]) from None
