"""Modal force control of four cylinders on a rigid frame (beyond the thesis).

The thesis designs one IMC force loop (5.6) on a cylinder carrying a quarter of the
suspended mass and runs it on each cylinder. In the integrated plant each cylinder's load
depends on the pattern the four forces form:

- heave, (1, 1, 1, 1): each cylinder carries m / 4, the design case;
- roll, (-1, 1, -1, 1) and pitch, (1, 1, -1, -1): each carries the effective corner mass
  4 I / (sum |y_i|)^2 and 4 I / (sum |x_i|)^2, about 1320 kg and 380 kg with the cabin
  against the 500 kg of the design, so the per-cylinder loop is too fast on roll: with
  lambda = 6.8 ms (15 Hz) the four loops go unstable in the roll pattern within a second
  (the printed lambda = 12 ms happens to survive);
- warp, (1, -1, -1, 1), the null space of A_eq (eqs. 4.6-4.8): it moves nothing, each
  cylinder pushes the others through the rigid frame. The process model of the IMC has a
  zero at s = 0 (force follows the mass's acceleration), so Gc = Gp^-1 Gf integrates
  twice; against the warp, whose plant is an integrator (the oil compressed at constant
  volume), the loop has three integrators and diverges.

So the force errors are split into these four modes (:data:`MODES`). Heave, roll and
pitch each get the IMC of 5.6 designed on their own effective mass
(:func:`modal_designs`, same filter and lambda); the warp gets a PI loop on the oil
column's force-rate gain K_F = dF/dt per volt (:func:`force_rate_gain`,
:func:`warp_gains`). The valve commands are the modes' patterns summed. With a central
CG the four patterns are exactly the modes of the frame; with an offset CG they are not
quite, which the loops tolerate.
"""

from __future__ import annotations

import dataclasses
import math
from enum import IntEnum

import numpy as np

from numba import njit

from activecab.control.force import Imc, ImcDesign, design_imc, imc_step
from activecab.hydraulics.linear import linearize, operating_point
from activecab.hydraulics.single import actuator_rhs, static_pressures
from activecab.mechanics.frame import static_forces
from activecab.params.flat import cylinder_array, hydraulics_array
from activecab.params.memo import by_params
from activecab.params.schema import ParameterSet

__all__ = ["MODES", "MODE_NAMES", "modal_masses", "modal_designs", "force_rate_gain",
           "warp_gains", "Warp", "force_loop_step"]

MODE_NAMES = ("heave", "roll", "pitch", "warp")
MODES = np.array([[1.0, 1.0, 1.0, 1.0],
                  [-1.0, 1.0, -1.0, 1.0],
                  [1.0, 1.0, -1.0, -1.0],
                  [1.0, -1.0, -1.0, 1.0]])


def modal_masses(params: ParameterSet) -> dict[str, float]:
    """Mass each cylinder carries in the heave, roll and pitch patterns (kg)."""
    x, y = params.geometry.joints()
    inertia = params.inertia
    return {"heave": params.mass / 4.0,
            "roll": 4.0 * inertia[0, 0] / float(np.sum(np.abs(y))) ** 2,
            "pitch": 4.0 * inertia[1, 1] / float(np.sum(np.abs(x))) ** 2}


@by_params(maxsize=32, copy=list)
def modal_designs(params: ParameterSet, lam: float | None = None) -> list[ImcDesign]:
    """IMC designs (5.6) for the heave, roll and pitch patterns, on their effective masses.

    The operating point is the static load of a quarter of the weight at mid-stroke; only
    the carried mass differs between the modes. Computed once per distinct parameter set
    and ``lam`` within a process (:func:`activecab.params.memo.by_params`; the designs
    are shared, treat them as read-only).

    Parameters
    ----------
    lam : float, optional
        Filter time constant (s); default :func:`activecab.control.force.default_lambda`.
    """
    base = operating_point(params)
    designs = []
    for mode, mass in modal_masses(params).items():
        point = dataclasses.replace(base, mass=mass)
        designs.append(design_imc(params, lam=lam, plant=linearize(params, point)))
    return designs


def force_rate_gain(params: ParameterSet) -> float:
    """dF/dt per volt of valve command of a cylinder held still at mid-stroke (N/(s V)).

    Evaluated at the static load by a central difference of the actuator model
    (:func:`activecab.hydraulics.single.actuator_rhs`) in the command, 5 % of U_max either
    side of the holding command: the mean of the extending and the retracting landings.
    """
    c, h = cylinder_array(params), hydraulics_array(params)
    hy = params.hydraulics
    f0 = float(np.mean(static_forces(params)))
    pa, pb = static_pressures(params, f0 / hy.A_A)
    x = 0.5 * params.geometry.stroke
    u_q = operating_point(params).u
    du = 0.05 * hy.U_max

    def rate(u):
        dpa, dpb, _, _ = actuator_rhs(x, 0.0, pa, pb, hy.K_v * u, 0.0, u, c, h)
        return hy.A_A * dpa - hy.A_B * dpb

    return (rate(u_q + du) - rate(u_q - du)) / (2 * du)


def warp_gains(params: ParameterSet) -> tuple[float, float]:
    """Proportional (V/N) and integral (V/(N s)) gains of the warp force loop.

    The proportional gain puts the crossover at ``control.warp_bandwidth_hz`` on the
    integrator K_F / s; the integral corner is ``control.warp_integral_hz``.
    """
    kp = 2 * math.pi * params.control.warp_bandwidth_hz / force_rate_gain(params)
    return kp, kp * 2 * math.pi * params.control.warp_integral_hz


class Warp(IntEnum):
    """Entries of the warp loop's array: gains, set by :func:`warp_gains`, and integral."""

    KP = 0      # proportional gain (V/N)
    KI = 1      # integral gain (V/(N s))
    I = 2       # integral of the warp force error (N s)
    SIZE = 3


_MODES = MODES  # a module-level array: numba freezes it into the compiled code


@njit(cache=True, inline="always")
def force_loop_step(imc, imc_s, warp, ts, f_ref, f_meas, cmd):
    """One force-loop sample of the four cylinders: valve commands from force errors.

    Per mode j (:data:`MODES`) the error and the force along its pattern, each a quarter
    of the pattern's sum; IMC (:func:`activecab.control.force.imc_step`) for heave, roll
    and pitch, the PI loop of :func:`warp_gains` for the warp; the commands are the
    patterns weighted by the modes' outputs, clipped to +/- U_max.

    Parameters
    ----------
    imc, imc_s : ndarray, shape (3, L) and (3, n)
        Packed IMC designs (:func:`modal_designs`) and states.
    warp : ndarray, shape (3,)
        The warp loop (:class:`Warp`); its integral is advanced.
    ts : float
        Force-loop sample time (s).
    f_ref, f_meas : ndarray, shape (4,)
        Force references and measured forces (N).
    cmd : ndarray, shape (4,)
        Receives the valve commands (V).
    """
    for i in range(4):
        cmd[i] = 0.0
    for j in range(4):
        e_j = 0.0
        y_j = 0.0
        for i in range(4):
            e_j += _MODES[j, i] * (f_ref[i] - f_meas[i])
            y_j += _MODES[j, i] * f_meas[i]
        e_j *= 0.25
        y_j *= 0.25
        if j < 3:
            u_j = imc_step(imc[j], imc_s[j], y_j + e_j, y_j)
        else:
            warp[Warp.I] += e_j * ts
            u_j = warp[Warp.KP] * e_j + warp[Warp.KI] * warp[Warp.I]
        for i in range(4):
            cmd[i] += _MODES[j, i] * u_j
    u_max = imc[0, Imc.U_MAX]
    for i in range(4):
        cmd[i] = min(max(cmd[i], -u_max), u_max)
