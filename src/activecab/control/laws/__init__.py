"""The registry of outer-loop control laws: name -> module defining ``LAW``.

A new law is a module of this package defining a :class:`~activecab.control.interface.Law`
named ``LAW`` (its design, its state, a compiled ``reset`` and a compiled ``step`` with
the signature :data:`~activecab.control.interface.LAW_STEP`) and one line in :data:`LAWS`;
laws of other packages (or a notebook) join with :func:`register_law`. The simulation
kernel calls any of them compiled. Python laws (``update(t, measurements) -> forces``)
are not registered: :func:`activecab.simulation.cascade.run_with_controller` runs them.
"""

from __future__ import annotations

from activecab.control.interface import Law
from activecab.registry import Registry

__all__ = ["LAWS", "DEFAULT_LAW", "get_law", "register_law", "law_names"]

LAWS = Registry("law", {
    "thesis": "activecab.control.laws.thesis:LAW",
    "skyhook": "activecab.control.laws.skyhook:LAW",
    "hybrid": "activecab.control.laws.hybrid:LAW",
    "lqg": "activecab.control.laws.lqg:LAW",
}, option="--law")

DEFAULT_LAW = "thesis"


def register_law(law: Law) -> Law:
    """Add a law to the registry (under ``law.name``); returns it.

    Parameters
    ----------
    law : Law
    """
    if not isinstance(law, Law):
        raise TypeError(f"register_law takes a Law, not {type(law).__name__}")
    return LAWS.register(law.name, law)


def law_names() -> tuple[str, ...]:
    """The registered names, in registry order."""
    return LAWS.names()


def get_law(name: str, option: str = "--law") -> Law:
    """The law registered as ``name``.

    Parameters
    ----------
    name : str
    option : str
        How the caller's user named the choice (for the error message).
    """
    return LAWS.get(name, option)
