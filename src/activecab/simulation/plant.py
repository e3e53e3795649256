"""The integrated plant: the 3-DOF frame on four hydraulic actuators (thesis chapter 6).

The state (:class:`Plant`) is the frame's eight states of eq. 3.15 followed, per cylinder,
by the chamber pressures P_A, P_B. The spools are linear between their limits and are
moved exactly between samples (:func:`activecab.hydraulics.valve.valve_advance`), so
their displacements enter here as inputs. The
cylinder positions and rates are not states: they follow from the frame's pose relative to
the lower frame (:func:`~activecab.mechanics.frame.cylinder_displacements`), so the
kinematic loop closes exactly. The physics is composed, never rewritten:

- frame: :func:`activecab.mechanics.frame.frame_derivatives`;
- each actuator: :func:`activecab.hydraulics.single.chamber_rhs_flows` (orifice 5.2-5.4,
  pressure build-up 5.7) and the force of eq. 5.5
  (:func:`activecab.hydraulics.cylinder.piston_force`);
- end stops: at 0 and at the full stroke a stiff, damped stop (``hydraulics.stop_*``)
  holds the frame; the thesis' velocity reset of fig. 5.6 has no meaning when the piston
  is tied to a 2 t body, so the stop is a contact force;
- baselines (:class:`Mode`): ``LOCKED``, every valve closed (sealed chambers,
  :func:`activecab.hydraulics.locked.valve_closed_force`), and ``PASSIVE``, a spring and
  damper at each cylinder (:func:`activecab.mechanics.passive.passive_forces`); their
  hydraulic states stay constant.
"""

from __future__ import annotations

import math
from enum import IntEnum

from numba import njit

from activecab.hydraulics.cylinder import piston_force
from activecab.hydraulics.locked import valve_closed_force
from activecab.hydraulics.single import chamber_rhs_flows
from activecab.mechanics.frame import (State, cylinder_displacements_of,
                                       cylinder_velocities_of, frame_derivatives_of,
                                       frame_trig)
from activecab.mechanics.passive import passive_forces
from activecab.params.flat import Cyl, Mech
from activecab.sensors.channels import Meas

__all__ = ["Plant", "Mode", "Aux", "plant_derivatives", "truth_3dof", "cylinder_index"]


class Mode(IntEnum):
    """Which suspension the plant has."""

    ACTIVE = 0    # valves driven by the force loops
    LOCKED = 1    # valves closed (3.10.1)
    PASSIVE = 2   # spring-damper elements


class Plant(IntEnum):
    """Layout of the plant state: the frame, then two chamber pressures per cylinder."""

    FRAME = 0
    CYL = State.SIZE      # cylinder i starts at CYL + 2 i
    PA = 0                # offsets within a cylinder block
    PB = 1
    SIZE = State.SIZE + 8


class Aux(IntEnum):
    """Rows of the (7, 4) auxiliary outputs of :func:`plant_derivatives`, one column a cylinder."""

    X = 0         # cylinder position from fully retracted (m)
    XDOT = 1      # extension rate (m/s)
    FORCE = 2     # total force on the frame (N): hydraulic, friction and end stop
    Q_A = 3       # flow into A (m^3/s)
    Q_B = 4       # flow into B (m^3/s)
    Q_PA = 5      # supply flow through P->A (m^3/s)
    Q_PB = 6      # supply flow through P->B (m^3/s)
    SIZE = 7


def cylinder_index(i: int, field: int) -> int:
    """Index of ``field`` (a :class:`Plant` offset) of cylinder ``i`` (0-3) in the state.

    Parameters
    ----------
    i : int
        Cylinder, 0 (front-left) to 3 (rear-right).
    field : int
        ``Plant.PA`` or ``Plant.PB``.
    """
    return Plant.CYL + 2 * i + field


@njit(cache=True)
def _stop_force(x, xdot, c, k_stop, d_stop):
    if x < 0.0:
        f = -k_stop * x - d_stop * xdot
        return max(f, 0.0)
    over = x - c[Cyl.STROKE]
    if over > 0.0:
        f = -k_stop * over - d_stop * xdot
        return min(f, 0.0)
    return 0.0


@njit(cache=True)
def plant_derivatives(y, xv, w, mode, pm, pc, ph, pb, dy, aux):
    """Right-hand side of the integrated plant, written into ``dy``; ``aux`` per cylinder.

    Parameters
    ----------
    y : ndarray, shape (16,)
        Plant state (:class:`Plant`).
    xv : ndarray, shape (4,)
        Spool displacements (m).
    w : ndarray, shape (8,)
        Lower-frame disturbance (:class:`~activecab.mechanics.frame.Dist`).
    mode : int
        :class:`Mode`.
    pm, pc, ph : ndarray
        Mechanical, cylinder and valve parameters (:mod:`activecab.params.flat`).
    pb : ndarray
        Baseline and end-stop parameters: [k_stop, d_stop, k_passive, c_passive,
        preload_1..4, P_A0_1..4, P_B0_1..4] (see :func:`activecab.simulation.kernel`).
    dy : ndarray, shape (16,)
        Receives the derivative.
    aux : ndarray, shape (7, 4)
        Receives the per-cylinder outputs (:class:`Aux`), one column per cylinder.
    """
    z = aux[Aux.X]
    zd = aux[Aux.XDOT]
    # the frame's functions read and write the first State.SIZE entries only: they get the
    # whole arrays (a slice would cost a reference count in the hot loop); the angles'
    # cosines and sines once for all three
    trig = frame_trig(y)
    cylinder_displacements_of(y, w, pm, z, trig)
    cylinder_velocities_of(y, w, pm, zd, trig)
    mid = 0.5 * pc[Cyl.STROKE]
    F = aux[Aux.FORCE]
    if mode == 2:
        passive_forces(z, zd, pb[2], pb[3], pb[4:8], F)
    for i in range(4):
        x = mid + z[i]
        xdot = zd[i]
        o = Plant.CYL + 2 * i
        if mode == 0:
            pa, pbb = y[o], y[o + 1]
            F[i] = piston_force(pa, pbb, xdot, pc)
            (dy[o], dy[o + 1], aux[Aux.Q_A, i], aux[Aux.Q_B, i], aux[Aux.Q_PA, i],
             aux[Aux.Q_PB, i]) = chamber_rhs_flows(x, xdot, pa, pbb, xv[i], pc, ph)
        else:
            if mode == 1:
                F[i] = valve_closed_force(x, xdot, mid, pb[8 + i], pb[12 + i], pc)
            dy[o] = dy[o + 1] = 0.0
            aux[Aux.Q_A, i] = aux[Aux.Q_B, i] = aux[Aux.Q_PA, i] = aux[Aux.Q_PB, i] = 0.0
        F[i] += _stop_force(x, xdot, pc, pb[0], pb[1])
        z[i] = x  # the row now holds the position from fully retracted
    frame_derivatives_of(y, F, w, pm, dy, trig)
    return dy


@njit(cache=True, inline="always")
def truth_3dof(y, z, a_l, v_bz_dot, pc, pm, truth):
    """The 3-DOF plant's true value of every measured channel (:data:`Meas`).

    Parameters
    ----------
    y : ndarray, shape (16,)
        Plant state.
    z : ndarray, shape (4,)
        Cylinder displacements from mid-stroke now (m).
    a_l : float
        Lower-frame heave acceleration (m/s^2).
    v_bz_dot : float
        The frame's body heave acceleration now (m/s^2): what the upper frame's
        accelerometer adds to gravity along its z axis (the 3-DOF model's O moves along
        body z only, so there is no transport term).
    pc, pm : ndarray
        Cylinder and mechanical parameters.
    truth : ndarray, shape (Meas.SIZE,)
        Receives the true values.
    """
    g = pm[Mech.G]
    mid = 0.5 * pc[Cyl.STROKE]
    for i in range(4):
        truth[Meas.POS_1 + i] = mid + z[i]
    truth[Meas.GYRO_R] = y[State.R]
    truth[Meas.GYRO_P] = y[State.P]
    truth[Meas.INCL_PHI] = y[State.PHI]
    truth[Meas.INCL_THETA] = y[State.THETA]
    truth[Meas.ACC_LOWER] = a_l + g
    truth[Meas.ACC_UPPER] = v_bz_dot + g * math.cos(y[State.PHI]) * math.cos(y[State.THETA])
    for i in range(8):
        truth[Meas.P_A1 + i] = y[Plant.CYL + i]
