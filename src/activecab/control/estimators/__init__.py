"""The registry of state estimators: name -> module defining ``ESTIMATOR``.

A new estimator is a module of this package defining an
:class:`~activecab.control.interface.Estimator` named ``ESTIMATOR`` and one line in
:data:`ESTIMATORS`; estimators of other packages join with :func:`register_estimator`.
"""

from __future__ import annotations

import importlib

from activecab.control.interface import Estimator
from activecab.errors import InputError

__all__ = ["ESTIMATORS", "get_estimator", "register_estimator", "estimator_names"]

ESTIMATORS: dict[str, str | Estimator] = {
    "complementary": "activecab.control.estimators.complementary",
}


def register_estimator(estimator: Estimator) -> Estimator:
    """Add an estimator to the registry (under its name); returns it.

    Parameters
    ----------
    estimator : Estimator
    """
    ESTIMATORS[estimator.name] = estimator
    return estimator


def estimator_names() -> tuple[str, ...]:
    """The registered names."""
    return tuple(ESTIMATORS)


def get_estimator(name: str, option: str = "estimator") -> Estimator:
    """The estimator registered as ``name``.

    Parameters
    ----------
    name : str
    option : str
        How the caller's user named the choice (for the error message).
    """
    entry = ESTIMATORS.get(name)
    if entry is None:
        raise InputError(option, name, f"one of {', '.join(ESTIMATORS)}")
    if isinstance(entry, str):
        entry = ESTIMATORS[name] = importlib.import_module(entry).ESTIMATOR
    return entry
