"""The two named default configurations of the thesis: ``frame`` and ``cabin``.

The values themselves live with their units, tags and sources in
:mod:`activecab.params.schema`; this module only says which sections each configuration
has. ``frame`` is the upper frame alone (chapters 3-4 design it first), ``cabin`` is the
upper frame carrying the ~2 t cabin (3.9, 4.2.3, chapter 6).
"""

from __future__ import annotations

from activecab.errors import InputError
from activecab.names import CONFIGURATIONS
from activecab.params.schema import Cabin, ParameterSet

__all__ = ["CONFIGURATIONS", "default"]



def default(config: str = "cabin") -> ParameterSet:
    """Return the default parameter set of a named configuration.

    Parameters
    ----------
    config : {"frame", "cabin"}
        ``"frame"``: the upper frame without the cabin; ``"cabin"``: with the cabin.

    Returns
    -------
    ParameterSet

    Examples
    --------
    >>> from activecab.params import default
    >>> default("frame").mass
    250.0
    >>> round(default("cabin").mass)
    2000
    """
    if config == "frame":
        return ParameterSet(name="frame", base="frame", cabin=None)
    if config == "cabin":
        return ParameterSet(name="cabin", base="cabin", cabin=Cabin())
    raise InputError("config", config, f"one of {', '.join(CONFIGURATIONS)}")
