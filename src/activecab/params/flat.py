"""The one place that turns a parameter set into the flat arrays compiled kernels take.

Kernels index these arrays with the :class:`enum.IntEnum` members below (numba treats them
as compile-time integer constants), so a kernel reads ``p[Mech.MASS]`` rather than a magic
number, and adding a parameter means adding it here once.
"""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np

from activecab.params.derived import real_valve_cd
from activecab.params.schema import ParameterSet

__all__ = ["Mech", "mechanics_array", "Cyl", "cylinder_array", "Fwd", "forwarder_array",
           "Hyd", "hydraulics_array"]


class Mech(IntEnum):
    """Indices of the suspended body's parameters (thesis chapter 3)."""

    MASS = 0            # m, frame plus cabin (kg)
    I_XX = 1            # roll inertia about O (kg m^2)
    I_XY = 2            # product of inertia (kg m^2)
    I_YY = 3            # pitch inertia about O (kg m^2)
    STATIC_MOMENT = 4   # m_cab h_cab (kg m): centrifugal force 3.32, tipping torque 3.35
    G = 5               # gravity (m/s^2)
    K_ROLL = 6          # k_1 (N m/rad), eq. 3.25
    D_ROLL = 7          # d_1 (N m s/rad), eq. 3.28
    K_PITCH = 8         # k_2 (N m/rad), eq. 3.26
    D_PITCH = 9         # d_2 (N m s/rad)
    COEFF_ROD = 10      # coeff_rod (N m), eqs. 3.33-3.34
    X1 = 11             # body x of the joints of cylinders 1..4 (m): X1 + i
    Y1 = 15             # body y of the joints of cylinders 1..4 (m): Y1 + i
    SIZE = 19


def mechanics_array(params: ParameterSet) -> np.ndarray:
    """Flat float64 array of the mechanical parameters, indexed by :class:`Mech`."""
    p = np.zeros(Mech.SIZE)
    inertia = params.inertia
    p[Mech.MASS] = params.mass
    p[Mech.I_XX] = inertia[0, 0]
    p[Mech.I_XY] = inertia[0, 1]
    p[Mech.I_YY] = inertia[1, 1]
    p[Mech.STATIC_MOMENT] = params.static_moment
    p[Mech.G] = params.environment.g
    b = params.bushings
    p[Mech.K_ROLL], p[Mech.D_ROLL] = b.k_roll, b.d_roll
    p[Mech.K_PITCH], p[Mech.D_PITCH] = b.k_pitch, b.d_pitch
    p[Mech.COEFF_ROD] = params.cabin.coeff_rod if params.cabin else 0.0
    x, y = params.geometry.joints()
    p[Mech.X1:Mech.X1 + 4] = x
    p[Mech.Y1:Mech.Y1 + 4] = y
    return p


class Cyl(IntEnum):
    """Indices of one cylinder's parameters (thesis chapter 5)."""

    A_A = 0             # piston area (m^2)
    A_B = 1             # annulus area (m^2)
    BETA = 2            # bulk modulus (Pa)
    STROKE = 3          # stroke (m); the cylinder position runs from 0 to STROKE
    DEAD_A = 4          # dead length at the piston side (m)
    DEAD_B = 5          # dead length at the rod side (m)
    FRICTION = 6        # viscous friction (N s/m)
    P_FLOOR = 7         # absolute pressure floor (Pa)
    VOLUME_CASE = 8     # chamber volumes: 1 variable with x (eq. 5.7), 2 constant (5.8)
    SIZE = 9


def cylinder_array(params: ParameterSet) -> np.ndarray:
    """Flat float64 array of the cylinder parameters, indexed by :class:`Cyl`."""
    h = params.hydraulics
    p = np.zeros(Cyl.SIZE)
    p[Cyl.A_A], p[Cyl.A_B], p[Cyl.BETA] = h.A_A, h.A_B, h.beta
    p[Cyl.STROKE] = params.geometry.stroke
    p[Cyl.DEAD_A], p[Cyl.DEAD_B] = h.dead_length_A, h.dead_length_B
    p[Cyl.FRICTION], p[Cyl.P_FLOOR] = h.viscous_friction, h.p_floor
    p[Cyl.VOLUME_CASE] = h.volume_case
    return p


class Hyd(IntEnum):
    """Indices of one valve's and its supply's parameters (thesis 5.2, 5.5.1)."""

    K_V = 0             # valve gain x_vmax / U_max (m/V), 5.2.2
    U_MAX = 1           # command saturation (V)
    X_VMAX = 2          # spool travel limit K_V U_MAX (m)
    OMEGA_V = 3         # spool natural frequency (rad/s), eq. 5.6
    ZETA_V = 4          # spool damping ratio, eq. 5.6
    TAU_V = 5           # first-order spool time constant (s), eq. 5.6
    ORDER = 6           # spool model order: 1 or 2
    R_VA = 7            # flow coefficient of port A (m^2/(s sqrt(Pa))), 5.3.4
    R_VB = 8            # flow coefficient of port B
    P_S = 9             # supply pressure (Pa)
    P_T = 10            # tank pressure (Pa)
    C_L = 11            # laminar cross-port leakage (m^3/(s Pa))
    P_TR = 12           # transition pressure of the regularised square root (Pa)
    LAW = 13            # flow law: 0 the orifice law of 5.2-5.4, 1 the valve of 5.5.1
    CD_REAL = 14        # discharge coefficient of the 5.5.1 valve (calibrated)
    AREA_MAX = 15       # maximum landing area of the 5.5.1 valve (m^2)
    AREA_LEAK = 16      # leakage area of a closed landing (m^2)
    RHO = 17            # oil density (kg/m^3)
    NU = 18             # kinematic viscosity (m^2/s)
    RE_CR = 19          # critical Reynolds number of the 5.5.1 orifice law
    SIZE = 20


def hydraulics_array(params: ParameterSet, law: int = 0) -> np.ndarray:
    """Flat float64 array of the valve and supply parameters, indexed by :class:`Hyd`.

    Parameters
    ----------
    params : ParameterSet
    law : {0, 1}
        0: the orifice law of eqs. 5.2-5.4 with the flow coefficients R_va, R_vb;
        1: the near-to-reality valve of 5.5.1 (landing area proportional to the opening),
        its discharge coefficient calibrated by
        :func:`activecab.hydraulics.orifice.real_valve_cd`.
    """
    h = params.hydraulics
    p = np.zeros(Hyd.SIZE)
    p[Hyd.K_V], p[Hyd.U_MAX], p[Hyd.X_VMAX] = h.K_v, h.U_max, h.x_v_max
    p[Hyd.OMEGA_V] = 2.0 * math.pi * h.valve_freq_hz
    p[Hyd.ZETA_V], p[Hyd.TAU_V], p[Hyd.ORDER] = h.valve_zeta, h.valve_tau, h.valve_order
    p[Hyd.R_VA], p[Hyd.R_VB] = h.R_va, h.R_vb
    p[Hyd.P_S], p[Hyd.P_T], p[Hyd.C_L], p[Hyd.P_TR] = h.P_s, h.P_t, h.C_L, h.p_transition
    p[Hyd.LAW] = law
    p[Hyd.CD_REAL] = real_valve_cd(params)
    p[Hyd.AREA_MAX], p[Hyd.AREA_LEAK] = h.real_valve_area_max, h.real_valve_area_leak
    p[Hyd.RHO], p[Hyd.NU], p[Hyd.RE_CR] = h.rho, h.real_valve_nu, h.real_valve_re_cr
    return p


class Fwd(IntEnum):
    """Indices of the forwarder chassis model's parameters (synthetic excitation).

    Wheels 0-7: bogies front-left, front-right, rear-left, rear-right (bogie = wheel // 2),
    each bogie's front wheel first (even index), its rear wheel second.
    """

    MASS = 0            # machine mass, bogies included (kg)
    I_XX = 1            # roll inertia about the ground-level axis, I_xx + m h^2 (kg m^2)
    I_YY = 2            # pitch inertia about the ground-level axis, I_yy + m h^2 (kg m^2)
    J_BOGIE = 3         # bogie beam inertia about its pivot (kg m^2)
    K_TYRE = 4          # radial tyre stiffness (N/m)
    C_TYRE = 5          # radial tyre damping (N s/m)
    HALF = 6            # bogie half length, pivot to axle (m)
    G = 7               # gravity (m/s^2)
    PIVOT_X = 8         # x of each wheel's bogie pivot from the CG (m): PIVOT_X + wheel
    WHEEL_Y = 16        # y of each wheel (m): WHEEL_Y + wheel
    DEFLECT0 = 24       # static tyre deflection of each wheel (m): DEFLECT0 + wheel
    TIP = 32            # gravity's tipping stiffness m g h about the ground axes (N m/rad)
    SIZE = 33


def forwarder_array(params: ParameterSet) -> np.ndarray:
    """Flat float64 array of the forwarder model's parameters, indexed by :class:`Fwd`.

    Roll and pitch turn about axes in the ground plane under the CG (the tyres do not
    slip sideways or fore-aft), so the inertias gain m h^2 (parallel axes) and gravity a
    tipping stiffness m g h; with ``cg_height = 0`` they turn about the CG. The static
    tyre deflections follow from the statics of the rigid chassis on two
    balanced bogie axles: the front bogies carry m g x_r / (x_r - x_f), the rear ones
    m g (-x_f) / (x_r - x_f), shared equally by the left and right bogie and its two wheels.
    """
    f = params.forwarder
    g = params.environment.g
    p = np.zeros(Fwd.SIZE)
    h = f.cg_height
    p[Fwd.MASS] = f.mass
    p[Fwd.I_XX] = f.I_xx + f.mass * h**2
    p[Fwd.I_YY] = f.I_yy + f.mass * h**2
    p[Fwd.TIP] = f.mass * g * h
    p[Fwd.J_BOGIE], p[Fwd.K_TYRE], p[Fwd.C_TYRE] = f.bogie_inertia, f.tyre_stiffness, \
        f.tyre_damping
    p[Fwd.HALF], p[Fwd.G] = f.bogie_half_length, g
    span = f.rear_bogie_x - f.front_bogie_x
    load = (f.mass * g * f.rear_bogie_x / span / 4.0,
            f.mass * g * -f.front_bogie_x / span / 4.0)
    for w in range(8):
        bogie = w // 2
        rear = bogie >= 2
        p[Fwd.PIVOT_X + w] = f.rear_bogie_x if rear else f.front_bogie_x
        p[Fwd.WHEEL_Y + w] = (0.5 if bogie % 2 else -0.5) * f.track_width
        p[Fwd.DEFLECT0 + w] = load[rear] / f.tyre_stiffness
    return p
