"""The near-to-reality valve of thesis 5.5.1 (SimHydraulics "maximum area and opening").

Each landing's area is proportional to its opening, A = A_max h / h_max + A_leak, with the
maximum opening h_max = 0.020 m and area A_max = 3.14e-4 m^2 of 5.5.1; the full command
(spool x_vmax) opens h_max, so A = A_max |x_v| / x_vmax + A_leak. The flow is the
SimHydraulics orifice law q = C_d A sqrt(2/rho) dp / (dp^2 + p_cr^2)^(1/4) with the
transition pressure p_cr = rho/2 (Re_cr nu / (C_d D_H))^2 and D_H = sqrt(4 A / pi) the
hydraulic diameter. 5.5.1 calibrates the valve so that one landing at 35 bar passes the
valve's rated flow; :func:`real_valve_cd` solves for the discharge coefficient that does
this, the rated flow being the data-sheet point from which 5.3.4 derives R_va
(:func:`rated_flow`). So calibrated, the two valves agree in the turbulent range; they
differ near zero drop (Reynolds-number transition) and through the closed landings'
leakage area (an estimate, ``real_valve_area_leak``), which near the spool's null feeds
both chambers from the supply and drains them to the tank: the chamber pressures differ
by some bar while the motion agrees, as 5.5.2 reports. The open-loop comparison of 5.5.2 is
:func:`activecab.studies.hydraulics.real_valve_comparison`.

The printed maximum area and opening give C_d = 0.0385: far below a sharp-edged orifice's
0.6-0.7, i.e. the thesis' tuned area is about 17 times the real flow area of the valve
at its rated flow; we keep the thesis' numbers and report the coefficient.
"""

from __future__ import annotations

import math

from numba import njit

from activecab.hydraulics.orifice import sqrt_reg
from activecab.params.derived import rated_flow, real_valve_cd
from activecab.params.flat import Hyd

__all__ = ["real_flow", "real_valve_flows", "real_valve_cd", "rated_flow"]


@njit(cache=True)
def real_flow(opening, dp, h):
    """Flow of one landing of the 5.5.1 valve (m^3/s) at spool displacement ``opening``.

    A = A_max opening / x_vmax + A_leak; q = C_d A sqrt(2/rho) dp / (dp^2 + p_cr^2)^(1/4)
    with the transition pressure p_cr = rho/2 (Re_cr nu / (C_d D_H))^2 and the hydraulic
    diameter D_H = sqrt(4 A / pi) (SimHydraulics).

    Parameters
    ----------
    opening : float
        Spool displacement opening the landing (m), >= 0.
    dp : float
        Pressure drop across the landing (Pa).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    """
    a = h[Hyd.AREA_MAX] * opening / h[Hyd.X_VMAX] + h[Hyd.AREA_LEAK]
    cd = h[Hyd.CD_REAL]
    d_h = math.sqrt(4.0 * a / math.pi)
    p_cr = 0.5 * h[Hyd.RHO] * (h[Hyd.RE_CR] * h[Hyd.NU] / (cd * d_h)) ** 2
    return cd * a * math.sqrt(2.0 / h[Hyd.RHO]) * sqrt_reg(dp, p_cr)


@njit(cache=True)
def real_valve_flows(xv, pa, pb, h):
    """Port flows (q_a, q_b, q_pa, q_pb) of the 5.5.1 valve, as
    :func:`~activecab.hydraulics.orifice.orifice_flows`.

    Parameters
    ----------
    xv : float
        Spool displacement (m).
    pa, pb : float
        Chamber pressures (Pa, absolute).
    h : ndarray
        Valve and supply parameters (:class:`~activecab.params.flat.Hyd`).
    """
    ps, pt = h[Hyd.P_S], h[Hyd.P_T]
    xp = xv if xv > 0.0 else 0.0
    xn = -xv if xv < 0.0 else 0.0
    q_pa = real_flow(xp, ps - pa, h)
    q_at = real_flow(xn, pa - pt, h)
    q_pb = real_flow(xn, ps - pb, h)
    q_bt = real_flow(xp, pb - pt, h)
    return q_pa - q_at, q_pb - q_bt, q_pa, q_pb


