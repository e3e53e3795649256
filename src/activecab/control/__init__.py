"""Controllers of the cascade (thesis chapters 4-5): allocation (4.1), discrete filters and
PID (backward Euler, 4.2.2), the outer loops for roll, pitch and heave (4.2-4.3) and their
design on python-control, and the IMC force loop (5.6) in :mod:`activecab.control.force`.

The names below are imported on first use: :func:`allocate` (four cylinder forces from a
net force and two torques), the :class:`OuterController` protocol a Python outer-loop law
follows (``update(t, measurements) -> forces``, run by
:func:`activecab.simulate` with ``law=`` or by
:func:`activecab.simulation.cascade.run_with_controller`) and :func:`law_names`, the
registered laws.
"""

from __future__ import annotations

from activecab.lazy import lazy_face

_LAZY = {
    "allocate": "activecab.control.allocation",
    "OuterController": "activecab.control.interface",
    "law_names": "activecab.control.laws",
}

__all__ = list(_LAZY)


__getattr__, __dir__ = lazy_face(__name__, _LAZY, globals())
