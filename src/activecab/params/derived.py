"""Parameters derived from others by a computation, never stored (one source of truth).

:func:`real_valve_cd`: the discharge coefficient that calibrates the near-to-reality
valve of 5.5.1 (:mod:`activecab.hydraulics.real_valve`) to its data-sheet point
(:func:`rated_flow`). It lives here, below the hydraulics, because the flat arrays of
:mod:`activecab.params.flat` carry it.
"""

from __future__ import annotations

import math

from activecab.params.schema import ParameterSet

__all__ = ["rated_flow", "real_valve_cd"]


def rated_flow(params: ParameterSet) -> float:
    """The valve's rated flow at full opening and ``real_valve_dp_rated`` per landing (m^3/s).

    It is the data-sheet point from which 5.3.4 computes R_va = Q / (x_vmax sqrt(dP/2)):
    Q = R_va x_vmax sqrt(dp_rated).
    """
    h = params.hydraulics
    return h.R_va * h.x_v_max * math.sqrt(h.real_valve_dp_rated)


def real_valve_cd(params: ParameterSet) -> float:
    """Discharge coefficient calibrating the 5.5.1 valve to the rated flow.

    Solves C_d so that one fully open landing (area A_max + A_leak) passes
    :func:`rated_flow` at the rated drop (35 bar per landing, 5.5.1) under the law of
    :func:`real_flow`, by fixed-point iteration on the transition pressure (which depends
    on C_d; it converges in a few steps since p_cr << dp_rated at full opening).
    """
    h = params.hydraulics
    q, dp = rated_flow(params), h.real_valve_dp_rated
    a = h.real_valve_area_max + h.real_valve_area_leak
    d_h = math.sqrt(4.0 * a / math.pi)
    cd = q / (a * math.sqrt(2.0 * dp / h.rho))
    for _ in range(60):
        p_cr = 0.5 * h.rho * (h.real_valve_re_cr * h.real_valve_nu / (cd * d_h)) ** 2
        s = dp / (dp * dp + p_cr * p_cr) ** 0.25
        cd = q / (a * math.sqrt(2.0 / h.rho) * s)
    return cd
