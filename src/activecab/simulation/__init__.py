"""The integrated simulation: time integration of the plant and the closed loop, sensors,
results (thesis chapters 3-6).

The names below are imported on first use (the compiled kernels load with
:mod:`~activecab.simulation.cascade`): :class:`Cascade` (step-wise or batch runs),
:class:`Settings`, the :class:`OuterController` protocol of a Python outer-loop law and
:func:`run_with_controller`, the result types :class:`TimeSeries` and
:func:`read_netcdf`, :func:`summarize`, and the notebook API's :class:`SimulationResult`
and :class:`VariantResult` (:func:`activecab.simulate` runs the variants;
:func:`activecab.simulation.cascade.simulate` runs one controller and returns its
:class:`TimeSeries`).
"""

from __future__ import annotations

from activecab.lazy import lazy_face

_LAZY = {
    "Cascade": "activecab.simulation.cascade",
    "CONTROLLERS": "activecab.simulation.cascade",
    "OuterController": "activecab.control.interface",
    "Settings": "activecab.simulation.cascade",
    "run_with_controller": "activecab.simulation.cascade",
    "TimeSeries": "activecab.simulation.results",
    "CORNERS": "activecab.simulation.results",
    "read_netcdf": "activecab.simulation.results",
    "summarize": "activecab.simulation.summary",
    "Scenario": "activecab.simulation.scenario",
    "load_scenario": "activecab.simulation.scenario",
    "SimulationResult": "activecab.api",
    "VariantResult": "activecab.api",
}

__all__ = list(_LAZY)


__getattr__, __dir__ = lazy_face(__name__, _LAZY, globals())
