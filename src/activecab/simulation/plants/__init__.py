"""The plants a run can drive, behind one interface, and their registry.

A plant is a class built as ``Plant(run)`` from the driver
(:class:`activecab.simulation.cascade.Cascade`, which owns the parameters, the motion, the
sensors, the estimator, the law and the log) with

``name``, ``model``
    Registry name and a one-line description of the model (for the provenance);
``advance(run, k_end, sensing)``
    integrate from the driver's sample ``run.k`` to ``k_end`` (``sensing``: the banks
    with the segment's noise, assembled by the driver), calling
    :func:`activecab.simulation.kernel.controller_tick` at every force-loop sample of an
    active run (the measurement and the logging are the plant's: it alone knows its true
    state), and return the number of log rows;
``finite()``
    whether its state is finite (the driver's divergence check);
``finish(log)``
    last touches to the log rows before they become a time series.

The 3-DOF model (:mod:`.simplified`) integrates in the compiled kernel; the MuJoCo linkage
(:mod:`.detailed`) steps in Python around compiled pieces. A new plant is a module with
such a class plus one line in :data:`PLANTS`.
"""

from __future__ import annotations

from activecab.registry import Registry

__all__ = ["PLANTS", "plant_class", "plant_names"]

PLANTS = Registry("plant", {
    "simplified": "activecab.simulation.plants.simplified:SimplifiedPlant",
    "detailed": "activecab.simulation.plants.detailed:DetailedPlant",
}, option="--plant")


def plant_names() -> tuple[str, ...]:
    """The registered plant names."""
    return PLANTS.names()


def plant_class(name: str, option: str = "--plant"):
    """The plant class registered as ``name``.

    Parameters
    ----------
    name : str
    option : str
        How the user named the choice (for the error message).
    """
    return PLANTS.get(name, option)
