"""The linearised hydraulic model of 5.4.2-5.4.3 (eqs. 5.32-5.38), as python-control
objects.

The simplified model of :mod:`~activecab.hydraulics.simplified` linearised by a first-order
Taylor expansion (5.32) about an operating point (x_q, U_q, P_Lq): Delta Q_A =
K_U Delta U + K_P Delta P_L (5.34) and, with the leakage, Delta Q_C = K_C Delta P_L. The
state is (v, P_L) and (5.37-5.38)

    [v' ]   [ -d/m        A_A/m        ] [v  ]   [ 0     ]
    [P_L'] = [ C1 C4   C1 (C2 + C3)    ] [P_L] + [ C1 C5 ] U

    C1 = beta / (V_A1 Gamma),  C2 = (Gamma + alpha^2) K_P,  C3 = -(Gamma + alpha) K_C,
    C4 = -(Gamma + alpha^2) A_A,  C5 = (Gamma + alpha^2) K_U

with the output force F = A_A P_L. Slips in the print:

- 5.37 writes the left-hand side as (P_L', v') but its rows and its input vector
  (0, C1 C5) belong to the state order (v, P_L).
- 5.36 prints K_PP = K_L U_q / (2 sqrt(P_s - alpha P_t - P_Lq)) and K_PN = K_L U_q /
  sqrt(P_Lq + alpha P_s - P_t): differentiating 5.27-5.28, K_PP carries a minus sign
  (5.38 then writes C2 = -(Gamma + alpha^2) K_PP, so the net sign is right) and K_PN lacks
  the factor 1/2. Both vanish at the thesis' U_q = 0.
- 5.38 takes C3 = -(Gamma + alpha) C_L from the leakage C_L P_L of 5.31; with the laminar
  leakage C_L (P_A - P_B) the slope is K_C = C_L (sigma^2 + alpha^2)/(alpha^3 + sigma^2).
- The operating point is printed garbled ("U_a = 0V & P_La -(alpha P_s)"); P_L = -alpha P_s
  would make the U < 0 square root's argument -P_t < 0. We linearise where the cylinder
  holds its load at rest: P_Lq = f_e / A_A (the quarter weight), x_q mid-stroke, and U_q
  the small command whose flow just replaces the leakage (with C_L = 0 it is the
  thesis' U_q = 0), so that the point is an equilibrium of the simplified model.

d is the viscous friction of eq. 5.5 (``hydraulics.viscous_friction``): with d = 0 the
plant U -> F has a zero at s = 0 (a free mass cannot hold a constant force).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np

from activecab.hydraulics.simplified import (Simp, flow_gain, load_flow, simplified_leakage,
                                             simplified_rhs)
from activecab.hydraulics.cylinder import working_volumes
from activecab.hydraulics.single import load_array
from activecab.params.flat import cylinder_array, hydraulics_array
from activecab.params.schema import ParameterSet

__all__ = ["OperatingPoint", "LinearHydraulics", "operating_point", "linearize",
           "finite_difference_jacobian", "quarter_load"]


@dataclass(frozen=True)
class OperatingPoint:
    """The operating point of the linearisation (SI)."""

    x: float            # piston position (m)
    u: float            # valve command (V)
    p_l: float          # load pressure (Pa)
    mass: float         # carried mass (kg)
    f_ext: float        # external force opposing extension (N)


@dataclass(frozen=True)
class LinearHydraulics:
    """The linearised model: matrices, coefficients and python-control objects.

    ``ss`` and ``tf`` map the command deviation (V) to the force deviation A_A Delta P_L
    (N); ``ss_full`` has the outputs (v, P_L).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    coefficients: dict
    point: OperatingPoint
    beta: float

    @property
    def ss(self) -> control.StateSpace:
        return control.ss(self.A, self.B, self.C, np.zeros((1, 1)), inputs=["U"],
                          outputs=["F"], states=["v", "P_L"])

    @property
    def ss_full(self) -> control.StateSpace:
        return control.ss(self.A, self.B, np.eye(2), np.zeros((2, 1)), inputs=["U"],
                          outputs=["v", "P_L"], states=["v", "P_L"])

    @property
    def tf(self) -> control.TransferFunction:
        return control.tf(control.ss(self.A, self.B, self.C, np.zeros((1, 1))))

    @property
    def hydraulic_frequency_hz(self) -> float:
        """Natural frequency of the oil column with the load (Hz)."""
        return float(np.sqrt(np.linalg.det(self.A))) / (2.0 * math.pi)


def quarter_load(params: ParameterSet) -> tuple[float, float]:
    """Mass (kg) and weight (N) each cylinder carries: a quarter of the suspended mass (5.3.5)."""
    m = params.mass / 4.0
    return m, m * params.environment.g


def operating_point(params: ParameterSet, mass: float | None = None,
                    x: float | None = None) -> OperatingPoint:
    """The equilibrium of the simplified model holding ``mass`` at rest at ``x``.

    Defaults: the quarter mass, mid-stroke. U_q solves (Gamma + alpha^2) Q_A(U_q, P_Lq) =
    (Gamma + alpha) Q_C(P_Lq) so that P_L' = 0 at v = 0.

    Parameters
    ----------
    params : ParameterSet
    mass : float, optional
        Carried mass (kg).
    x : float, optional
        Piston position (m).
    """
    m = quarter_load(params)[0] if mass is None else mass
    f_ext = m * params.environment.g
    x = 0.5 * params.geometry.stroke if x is None else x
    c, h = cylinder_array(params), hydraulics_array(params)
    hy = params.hydraulics
    p_l = f_ext / hy.A_A
    v_a, v_b = working_volumes(x, c)
    gam, alpha = v_b / v_a, hy.alpha
    u = (gam + alpha) * simplified_leakage(p_l, 1.0, c, h) / (gam + alpha**2) \
        / load_flow(1.0, p_l, c, h)
    if u < 0:  # leakage from B to A: the holding command is on the retract side
        u = (gam + alpha) * simplified_leakage(p_l, -1.0, c, h) / (gam + alpha**2) \
            / -load_flow(-1.0, p_l, c, h)
    return OperatingPoint(x=x, u=float(u), p_l=float(p_l), mass=float(m), f_ext=float(f_ext))


def linearize(params: ParameterSet, point: OperatingPoint | None = None,
              beta: float | None = None) -> LinearHydraulics:
    """The linearised model 5.37-5.38 at ``point`` (default :func:`operating_point`).

    Parameters
    ----------
    params : ParameterSet
    point : OperatingPoint, optional
    beta : float, optional
        Bulk modulus (Pa) overriding ``hydraulics.beta`` (fig. 5.9 compares 1e9 and 1e12).
    """
    op = operating_point(params) if point is None else point
    hy = params.hydraulics
    beta = hy.beta if beta is None else beta
    c, h = cylinder_array(params), hydraulics_array(params)
    alpha, sigma = hy.alpha, hy.R_vb / hy.R_va
    k_l = flow_gain(c, h)
    if op.u >= 0:
        arg = hy.P_s - alpha * hy.P_t - op.p_l
        k_u, k_p = k_l * math.sqrt(arg), -k_l * op.u / (2.0 * math.sqrt(arg))
    else:
        arg = op.p_l + alpha * hy.P_s - hy.P_t
        k_u, k_p = k_l * math.sqrt(arg), k_l * op.u / (2.0 * math.sqrt(arg))
    k_c = hy.C_L * (sigma**2 + alpha**2) / (alpha**3 + sigma**2)
    v_a, v_b = working_volumes(op.x, c)
    gam = v_b / v_a
    c1 = beta / (v_a * gam)
    c2 = (gam + alpha**2) * k_p
    c3 = -(gam + alpha) * k_c
    c4 = -(gam + alpha**2) * hy.A_A
    c5 = (gam + alpha**2) * k_u
    d = hy.viscous_friction
    a = np.array([[-d / op.mass, hy.A_A / op.mass], [c1 * c4, c1 * (c2 + c3)]])
    b = np.array([[0.0], [c1 * c5]])
    cm = np.array([[0.0, hy.A_A]])
    coeffs = {"K_L": k_l, "K_U": k_u, "K_P": k_p, "K_C": k_c, "Gamma": gam, "C1": c1,
              "C2": c2, "C3": c3, "C4": c4, "C5": c5, "d": d}
    return LinearHydraulics(A=a, B=b, C=cm, coefficients=coeffs, point=op, beta=beta)


def finite_difference_jacobian(params: ParameterSet, point: OperatingPoint | None = None,
                               rel: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """Central-difference Jacobian of :func:`simplified_rhs` in (v, P_L) and U at ``point``.

    Returns (A, B) in the state order of :func:`linearize` for comparison with 5.37.

    Parameters
    ----------
    params : ParameterSet
    point : OperatingPoint, optional
    rel : float
        Relative increment of the load pressure.
    """
    op = operating_point(params) if point is None else point
    c, h = cylinder_array(params), hydraulics_array(params)
    load = load_array(op.mass, op.f_ext)
    y0 = np.zeros(Simp.SIZE)
    y0[Simp.X], y0[Simp.P_L] = op.x, op.p_l
    idx = (Simp.V, Simp.P_L)
    steps = (1e-6, rel * op.p_l)

    def f(y, u):
        out = np.zeros(Simp.SIZE)
        simplified_rhs(y, u, c, h, load, out)
        return out[[Simp.V, Simp.P_L]]

    a = np.zeros((2, 2))
    for j, (i, e) in enumerate(zip(idx, steps)):
        yp, ym = y0.copy(), y0.copy()
        yp[i] += e
        ym[i] -= e
        a[:, j] = (f(yp, op.u) - f(ym, op.u)) / (2 * e)
    du = 1e-3 * max(abs(op.u), 1e-3)
    b = ((f(y0, op.u + du) - f(y0, op.u - du)) / (2 * du)).reshape(2, 1)
    return a, b
