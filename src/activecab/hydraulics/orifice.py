"""Flow through the 4/3-way proportional valve and the cross-port leakage (thesis 5.2-5.4,
5.5.1).

The valve is zero-lapped (5.2): for a spool displacement x_v > 0 the landings P->A and
B->T open, for x_v < 0 the landings P->B and A->T. Writing every landing with its own
opening makes both spool directions one formula and the flow law symmetric:

    q_PA = R_va max(x_v, 0)  s(P_s - P_A)     q_AT = R_va max(-x_v, 0) s(P_A - P_t)
    q_PB = R_vb max(-x_v, 0) s(P_s - P_B)     q_BT = R_vb max(x_v, 0)  s(P_B - P_t)
    Q_A = q_PA - q_AT  (into chamber A),      Q_B = q_PB - q_BT  (into chamber B)

which is eqs. 5.2-5.3 for x_v >= 0 and x_v < 0 (R_v = C_D K_v sqrt(2/rho), eq. 5.3).

``s`` is the regularised signed square root of :func:`sqrt_reg`: the turbulent law
sign(dp) sqrt(|dp|) far from zero, laminar (linear) below the transition pressure
``p_transition``. The bare square root of 5.2 has an infinite slope at dp = 0, which makes
any ODE solver stall when a chamber reaches the supply or tank pressure, and it is
undefined for dp < 0 (which happens: an overrunning load pushes P_A above P_s). The form
dp / (dp^2 + p_tr^2)^(1/4) is the SimHydraulics orifice law [Simscape, "Orifice with
Variable Area Round Holes"]; it is smooth, odd and monotone.

Leakage (assumption 5 of 5.2): the thesis prints three different leakage terms: Q_C =
C_L sqrt(P_s - P_B) in 5.3, C_L sqrt(P_A - P_B) in 5.4 (undefined when P_B > P_A) and
C_L P_L in 5.31. We use laminar cross-port leakage from A to B, linear in the pressure
difference, Q_C = C_L (P_A - P_B): a leakage gap is laminar, and it is defined for both
signs.

The near-to-reality valve of 5.5.1 (``law = 1`` in :class:`~activecab.params.flat.Hyd`)
has landing areas proportional to the opening, A = A_max |x_v| / x_vmax + A_leak (the full
command opens the 0.020 m of 5.5.1), and the SimHydraulics orifice law with a
Reynolds-number transition, its discharge coefficient calibrated by :func:`real_valve_cd`.
"""

from __future__ import annotations

import math

from numba import njit

from activecab.params.flat import Hyd
from activecab.params.schema import ParameterSet

__all__ = ["sqrt_reg", "real_flow", "valve_flows", "leakage", "real_valve_cd",
           "rated_flow"]


@njit(cache=True)
def sqrt_reg(dp, p_tr):
    """Regularised signed square root dp / (dp^2 + p_tr^2)^(1/4) (units sqrt(Pa)).

    Equal to sign(dp) sqrt(|dp|) to within 1 % for |dp| > 5 p_tr; linear with slope
    1/sqrt(p_tr) at dp = 0.
    """
    return dp / math.sqrt(math.sqrt(dp * dp + p_tr * p_tr))


@njit(cache=True)
def real_flow(opening, dp, h):
    """Flow of one landing of the 5.5.1 valve (m^3/s) at spool displacement ``opening``.

    A = A_max opening / x_vmax + A_leak; q = C_d A sqrt(2/rho) dp / (dp^2 + p_cr^2)^(1/4)
    with the transition pressure p_cr = rho/2 (Re_cr nu / (C_d D_H))^2 and the hydraulic
    diameter D_H = sqrt(4 A / pi) (SimHydraulics).
    """
    a = h[Hyd.AREA_MAX] * opening / h[Hyd.X_VMAX] + h[Hyd.AREA_LEAK]
    cd = h[Hyd.CD_REAL]
    d_h = math.sqrt(4.0 * a / math.pi)
    p_cr = 0.5 * h[Hyd.RHO] * (h[Hyd.RE_CR] * h[Hyd.NU] / (cd * d_h)) ** 2
    return cd * a * math.sqrt(2.0 / h[Hyd.RHO]) * sqrt_reg(dp, p_cr)


@njit(cache=True)
def valve_flows(xv, pa, pb, h):
    """Port flows of the valve at spool displacement ``xv`` (eqs. 5.2-5.3, both directions).

    Parameters
    ----------
    xv : float
        Spool displacement (m), positive extends the cylinder (P->A, B->T).
    pa, pb : float
        Chamber pressures (Pa, absolute).
    h : ndarray
        Valve parameters (:class:`~activecab.params.flat.Hyd`).

    Returns
    -------
    q_a, q_b : float
        Flows into chambers A and B (m^3/s).
    q_pa, q_pb : float
        Flows drawn from the supply through the landings P->A and P->B (m^3/s): the pump's
        demand in extension and in retraction (5.5.3).
    """
    ps, pt = h[Hyd.P_S], h[Hyd.P_T]
    xp = xv if xv > 0.0 else 0.0
    xn = -xv if xv < 0.0 else 0.0
    if h[Hyd.LAW] == 0.0:
        p_tr = h[Hyd.P_TR]
        q_pa = h[Hyd.R_VA] * xp * sqrt_reg(ps - pa, p_tr)
        q_at = h[Hyd.R_VA] * xn * sqrt_reg(pa - pt, p_tr)
        q_pb = h[Hyd.R_VB] * xn * sqrt_reg(ps - pb, p_tr)
        q_bt = h[Hyd.R_VB] * xp * sqrt_reg(pb - pt, p_tr)
    else:
        q_pa = real_flow(xp, ps - pa, h)
        q_at = real_flow(xn, pa - pt, h)
        q_pb = real_flow(xn, ps - pb, h)
        q_bt = real_flow(xp, pb - pt, h)
    return q_pa - q_at, q_pb - q_bt, q_pa, q_pb


@njit(cache=True)
def leakage(pa, pb, h):
    """Laminar cross-port leakage from A to B, Q_C = C_L (P_A - P_B) (m^3/s)."""
    return h[Hyd.C_L] * (pa - pb)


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
