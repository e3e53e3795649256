"""Hybrid skyhook-groundhook control (Ahmadian, Song and Southward 2004; thesis 9.2).

The skyhook law of :mod:`activecab.control.laws.skyhook` with the damper force split
between the sky and the ground, per axis

    U = -G (alpha v_abs - (1 - alpha) v_lower) - k_c q_rel - d_c q_rel',

G = 2 ``skyhook_zeta`` w_c I, alpha = ``control.hybrid_alpha``; v_lower = v_abs - q_rel'
is the lower frame's absolute velocity (heave) or rate (roll, pitch), from the estimate's
absolute velocity less the relative rate of the strokes (no second integration of the
lower frame's accelerometer, so no drift of its own). Groundhook damps the unsprung mass
in a vehicle; here the lower frame's motion is imposed by the chassis, so the groundhook
term is a way to let the cabin follow the lower frame more (smaller strokes) at the cost
of isolation: alpha = 1 is skyhook, alpha = 0.5 a relative damper G / 2. On the linear
heave plant with ideal force actuators the transmissibility is ((1 - alpha) G s + d_c s +
k_c) / (m s^2 + (alpha G + d_c) s + k_c). Same step, reset and allocation as skyhook.
"""

from __future__ import annotations

from activecab.control.interface import BuiltLaw, Law
from activecab.control.laws.skyhook import DESIGN_SPACE, design, reset, step, transmissibility
from activecab.params.schema import ParameterSet

__all__ = ["LAW", "build"]


def build(params: ParameterSet, options) -> BuiltLaw:
    """The hybrid law's coefficients (alpha = ``control.hybrid_alpha``), empty state.

    Parameters
    ----------
    params : ParameterSet
    options : Settings
        ``feedback_linearisation`` is read.
    """
    return design(params, options, params.control.hybrid_alpha)


def _transmissibility(params: ParameterSet, axis: str, f_hz):
    """Skyhook's linear prediction with alpha = ``control.hybrid_alpha``."""
    return transmissibility(params, axis, f_hz, params.control.hybrid_alpha)


LAW = Law(
    name="hybrid",
    description="hybrid skyhook-groundhook damping (weight control.hybrid_alpha) with a "
                "centring spring-damper, feedback linearisation, closed-form allocation "
                "(Ahmadian 2004; 9.2)",
    build=build, reset=reset, step=step,
    design_keys=("control.skyhook_centring_hz", "control.skyhook_zeta",
                 "control.skyhook_centring_zeta", "control.hybrid_alpha"),
    transmissibility=_transmissibility,
    design_space={**DESIGN_SPACE, "hybrid_alpha": (0.3, 1.0, False)})
