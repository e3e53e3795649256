"""Parameter sets: validated models with units, tags and sources; TOML loading.

>>> from activecab.params import default
>>> p = default("frame")
>>> round(1 / p.inertia[0, 0], 5)    # I_2 of eq. 4.14
0.03782
"""

from activecab.params.defaults import CONFIGURATIONS, default
from activecab.params.io import Row, describe, dumps_toml, from_mapping, load, provenance
from activecab.params.schema import ParameterSet

__all__ = ["CONFIGURATIONS", "ParameterSet", "Row", "default", "describe", "dumps_toml",
           "from_mapping", "load", "provenance", "resolve"]


def resolve(config: str | None = None, params_file: str | None = None) -> ParameterSet:
    """The parameter set a command asks for: a file (overriding its base) or a default.

    Parameters
    ----------
    config : {"frame", "cabin"}, optional
        The named configuration; with a file, it must agree with the file's ``base``
        unless the file sets none.
    params_file : str, optional
        A TOML file of overrides.
    """
    if params_file is None:
        return default(config or "cabin")
    from pathlib import Path

    from activecab.errors import InputError
    from activecab.files import read_toml

    if config is not None:
        data = read_toml(params_file, "parameter file")
        data.setdefault("base", config)
        data.setdefault("name", Path(params_file).stem)
        if data["base"] != config:
            raise InputError(f"{params_file}: base", data["base"],
                             f"must match --config {config}")
        return from_mapping(data, origin=params_file)
    return load(params_file)
