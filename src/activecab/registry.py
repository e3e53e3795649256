"""Registries of interchangeable blocks: laws, estimators, plants.

A :class:`Registry` maps names to entries given as ``"module:attribute"`` strings,
imported on first use (so that listing the names costs no import), or as the objects
themselves (what :meth:`Registry.register` adds from outside the package).
"""

from __future__ import annotations

import importlib
from typing import Any

from activecab.errors import InputError

__all__ = ["Registry"]


class Registry:
    """Named entries, imported on first use.

    Parameters
    ----------
    kind : str
        What the entries are (for messages), e.g. ``"law"``.
    entries : dict
        Name -> ``"module:attribute"`` or the entry itself.
    option : str
        How a user names the choice, e.g. ``"--law"`` (the default of :meth:`get`).
    """

    def __init__(self, kind: str, entries: dict[str, Any], option: str):
        self.kind, self.option = kind, option
        self.entries: dict[str, Any] = dict(entries)

    def names(self) -> tuple[str, ...]:
        """The registered names, in registration order."""
        return tuple(self.entries)

    def __contains__(self, name: object) -> bool:
        return name in self.entries

    def register(self, name: str, entry: Any) -> Any:
        """Add (or replace) ``name``; returns the entry.

        Parameters
        ----------
        name : str
        entry : object
        """
        self.entries[name] = entry
        return entry

    def remove(self, name: str) -> None:
        """Forget ``name`` (tests and notebooks that registered one).

        Parameters
        ----------
        name : str
        """
        self.entries.pop(name, None)

    def get(self, name: str, option: str | None = None) -> Any:
        """The entry registered as ``name``.

        Parameters
        ----------
        name : str
        option : str, optional
            How the caller's user named the choice (for the error message).
        """
        entry = self.entries.get(name) if isinstance(name, str) else None
        if entry is None:
            raise InputError(option or self.option, name,
                             f"a {self.kind}: one of {', '.join(self.entries)}")
        if isinstance(entry, str):
            module, _, attr = entry.partition(":")
            entry = self.entries[name] = getattr(importlib.import_module(module), attr)
        return entry
