"""Package faces whose names are imported on first use.

``import activecab`` (and ``activecab.control``, ``activecab.simulation``) must stay
cheap: no compiled kernels, matplotlib or python-control until a name that needs them is
used. :func:`lazy_face` makes the module-level ``__getattr__`` and ``__dir__`` (PEP 562)
of such a package.
"""

from __future__ import annotations

import importlib
from typing import Callable

__all__ = ["lazy_face"]


def lazy_face(package: str, names: dict[str, str],
              namespace: dict) -> tuple[Callable, Callable]:
    """``__getattr__`` and ``__dir__`` for a package exporting ``names`` lazily.

    Parameters
    ----------
    package : str
        The package's ``__name__`` (for the error message).
    names : dict
        Public name -> module defining it.
    namespace : dict
        The package's ``globals()``: a name, once imported, is kept there.

    Returns
    -------
    tuple of callable
    """

    def __getattr__(name: str):
        target = names.get(name)
        if target is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = namespace[name] = getattr(importlib.import_module(target), name)
        return value

    def __dir__():
        return sorted(set(namespace) | set(names))

    return __getattr__, __dir__
