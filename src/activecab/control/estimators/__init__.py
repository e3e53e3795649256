"""The registry of state estimators: name -> module defining ``ESTIMATOR``.

A new estimator is a module of this package defining an
:class:`~activecab.control.interface.Estimator` named ``ESTIMATOR`` and one line in
:data:`ESTIMATORS`; estimators of other packages join with :func:`register_estimator`.
"""

from __future__ import annotations

from activecab.control.interface import Estimator
from activecab.registry import Registry

__all__ = ["ESTIMATORS", "get_estimator", "register_estimator", "estimator_names"]

ESTIMATORS = Registry("estimator", {
    "complementary": "activecab.control.estimators.complementary:ESTIMATOR",
    "kalman": "activecab.control.estimators.kalman:ESTIMATOR",
    "kalman_tv": "activecab.control.estimators.kalman_tv:ESTIMATOR",
}, option="estimator")


def register_estimator(estimator: Estimator) -> Estimator:
    """Add an estimator to the registry (under its name); returns it.

    Parameters
    ----------
    estimator : Estimator
    """
    return ESTIMATORS.register(estimator.name, estimator)


def estimator_names() -> tuple[str, ...]:
    """The registered names."""
    return ESTIMATORS.names()


def get_estimator(name: str, option: str = "estimator") -> Estimator:
    """The estimator registered as ``name``.

    Parameters
    ----------
    name : str
    option : str
        How the caller's user named the choice (for the error message).
    """
    return ESTIMATORS.get(name, option)
