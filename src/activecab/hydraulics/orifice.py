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

The near-to-reality valve of 5.5.1 is in :mod:`~activecab.hydraulics.real_valve`;
:func:`activecab.hydraulics.valve.valve_flows` chooses between the two laws.
"""

from __future__ import annotations

import math

from numba import njit

from activecab.params.flat import Hyd

__all__ = ["sqrt_reg", "orifice_flows", "leakage"]


@njit(cache=True)
def sqrt_reg(dp, p_tr):
    """Regularised signed square root dp / (dp^2 + p_tr^2)^(1/4) (units sqrt(Pa)).

    Equal to sign(dp) sqrt(|dp|) to within 1 % for |dp| > 5 p_tr; linear with slope
    1/sqrt(p_tr) at dp = 0.

    Parameters
    ----------
    dp : float
        Pressure difference (Pa).
    p_tr : float
        Transition pressure (Pa).
    """
    return dp / math.sqrt(math.sqrt(dp * dp + p_tr * p_tr))


@njit(cache=True)
def orifice_flows(xv, pa, pb, h):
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
    p_tr = h[Hyd.P_TR]
    # only the two landings the spool opens carry flow (zero-lapped spool)
    if xv > 0.0:
        q_pa = h[Hyd.R_VA] * xp * sqrt_reg(ps - pa, p_tr)
        q_bt = h[Hyd.R_VB] * xp * sqrt_reg(pb - pt, p_tr)
        return q_pa, -q_bt, q_pa, 0.0
    if xv < 0.0:
        q_at = h[Hyd.R_VA] * xn * sqrt_reg(pa - pt, p_tr)
        q_pb = h[Hyd.R_VB] * xn * sqrt_reg(ps - pb, p_tr)
        return -q_at, q_pb, 0.0, q_pb
    return 0.0, 0.0, 0.0, 0.0


@njit(cache=True)
def leakage(pa, pb, h):
    """Laminar cross-port leakage from A to B, Q_C = C_L (P_A - P_B) (m^3/s).

    Parameters
    ----------
    pa, pb : float
        Chamber pressures (Pa, absolute).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    """
    return h[Hyd.C_L] * (pa - pb)
