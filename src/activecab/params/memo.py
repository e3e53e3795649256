"""Results of a function of a parameter set, computed once per distinct set in a process.

A sweep runs many points on the same design-relevant values (the terrain seed or the
speed swept, say): the controller design (:func:`activecab.control.modal.modal_designs`,
:func:`activecab.control.outer.controller_array`) would be repeated for each. The
decorator :func:`by_params` keeps its function's results in a ``functools.lru_cache``
keyed by the parameter set's JSON (``params.model_dump_json()``, every field exactly) and
the other arguments; the function itself is called with the first parameter set of that
key, so a cached result is the one an uncached call returns.

``ACTIVECAB_DESIGN_CACHE=0`` in the environment (read at each call) switches every such
cache off: the functions are then called every time (a test compares the two).
"""

from __future__ import annotations

import functools
import os
from typing import Any, Callable

__all__ = ["by_params", "cache_enabled"]


def cache_enabled() -> bool:
    """Whether the parameter-set caches are on (``ACTIVECAB_DESIGN_CACHE`` not ``0``)."""
    return os.environ.get("ACTIVECAB_DESIGN_CACHE", "1").strip().lower() not in (
        "0", "false", "no", "off")


class _Key:
    """A cache key: the set's JSON and the other arguments; carries the set itself."""

    __slots__ = ("json", "rest", "params", "_hash")

    def __init__(self, params, rest: tuple):
        self.json = params.model_dump_json()
        self.rest = rest
        self.params = params
        self._hash = hash((self.json, rest))

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, _Key) and self.json == other.json
                and self.rest == other.rest)


def by_params(maxsize: int = 32, copy: Callable[[Any], Any] | None = None
              ) -> Callable[[Callable], Callable]:
    """Decorate ``f(params, *args)`` to compute once per distinct ``(params, args)``.

    Parameters
    ----------
    maxsize : int
        Entries kept (least recently used dropped first).
    copy : callable, optional
        Applied to a result before it is returned (e.g. ``numpy.ndarray.copy``), so that
        a caller changing it in place does not change the cached one.

    Returns
    -------
    callable
        The decorator. The decorated function has ``cache_clear`` and ``cache_info``
        (those of its ``lru_cache``) and ``uncached`` (the function itself).

    Notes
    -----
    The other arguments (positional and keyword) must be hashable; they are part of the
    key as given (``f(p)`` and ``f(p, None)`` are two entries of the same result).
    """
    def decorate(f: Callable) -> Callable:
        @functools.lru_cache(maxsize=maxsize)
        def cached(key: _Key):
            args, kwargs = key.rest
            return f(key.params, *args, **dict(kwargs))

        @functools.wraps(f)
        def wrapper(params, *args, **kwargs):
            result = (cached(_Key(params, (args, tuple(sorted(kwargs.items())))))
                      if cache_enabled() else f(params, *args, **kwargs))
            return result if copy is None else copy(result)

        wrapper.cache_clear = cached.cache_clear
        wrapper.cache_info = cached.cache_info
        wrapper.uncached = f
        return wrapper

    return decorate
