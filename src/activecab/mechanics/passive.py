"""The passive baseline: a linear spring and damper at each cylinder position.

Each of the four elements carries its share of the static load as a preload (a levelled
suspension, so the rest position is mid-stroke) and adds F = -k z - c z' for the
displacement z from mid-stroke. k and c follow from the heave natural frequency f_n and
damping ratio zeta of the suspended mass m on four elements (Passive section of the
parameter set):

    k = m (2 pi f_n)^2 / 4,    c = 2 zeta (2 pi f_n) m / 4.

Roll and pitch then have the stiffness 4 k l_w^2 and 4 k l_l^2 (central CG) less the
cabin's tipping stiffness; :func:`passive_elements` refuses a set where that is not
positive.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from activecab.errors import InputError
from activecab.mechanics.frame import static_forces
from activecab.params.schema import ParameterSet

__all__ = ["passive_elements", "passive_forces"]


def passive_elements(params: ParameterSet) -> tuple[float, float, np.ndarray]:
    """Stiffness k (N/m), damping c (N s/m) per element and the four preloads (N).

    Parameters
    ----------
    params : ParameterSet
    """
    wn = 2 * math.pi * params.passive.natural_freq_hz
    k = params.mass * wn**2 / 4
    c = 2 * params.passive.damping_ratio * wn * params.mass / 4
    x, y = params.geometry.joints()
    k_tip = params.environment.g * params.static_moment
    roll_stiffness = k * float(np.sum(y**2))
    pitch_stiffness = k * float(np.sum(x**2))
    if min(roll_stiffness, pitch_stiffness) <= k_tip:
        raise InputError("passive.natural_freq_hz", params.passive.natural_freq_hz,
                         f"too soft: roll/pitch stiffness {min(roll_stiffness, pitch_stiffness):.4g}"
                         f" N m/rad must exceed the cabin's tipping stiffness {k_tip:.4g} N m/rad")
    return k, c, static_forces(params)


@njit(cache=True)
def passive_forces(z, z_dot, k, c, preload, out):
    """Forces (N) of the four passive elements.

    Parameters
    ----------
    z, z_dot : ndarray, shape (4,)
        Displacements from mid-stroke (m) and their rates (m/s).
    k, c : float
        Stiffness (N/m) and damping (N s/m) of each element.
    preload : ndarray, shape (4,)
        Static forces at mid-stroke (N).
    out : ndarray, shape (4,)
        Receives the forces.
    """
    for i in range(4):
        out[i] = preload[i] - k * z[i] - c * z_dot[i]
    return out
