"""The passive baseline: its heave mode has the stated natural frequency and damping."""

import math

import numpy as np
import pytest

from activecab.errors import InputError
from activecab.mechanics.frame import (Dist, State, cylinder_displacements, cylinder_velocities,
                                       frame_rhs)
from activecab.mechanics.passive import passive_elements, passive_forces
from activecab.params import default, from_mapping
from activecab.params.flat import mechanics_array


@pytest.mark.parametrize("config", ["frame", "cabin"])
def test_heave_mode_has_the_stated_frequency_and_damping(config):
    p = default(config)
    pm = mechanics_array(p)
    k, c, f0 = passive_elements(p)
    w = np.zeros(Dist.SIZE)
    z, zd, F = np.empty(4), np.empty(4), np.empty(4)

    def rhs(x):
        cylinder_displacements(x, w, pm, z)
        cylinder_velocities(x, w, pm, zd)
        return frame_rhs(x, passive_forces(z, zd, k, c, f0, F), w, pm)

    # Jacobian of the heave pair at rest
    eps = 1e-7
    jac = np.empty((2, 2))
    for j, s in enumerate((State.Z_E, State.V_BZ)):
        dx = np.zeros(8)
        dx[s] = eps
        jac[:, j] = (rhs(dx) - rhs(-dx))[[State.Z_E, State.V_BZ]] / (2 * eps)
    eig = np.linalg.eigvals(jac)
    wn = 2 * math.pi * p.passive.natural_freq_hz
    assert np.abs(eig) == pytest.approx([wn, wn], rel=1e-6)
    assert -eig[0].real / wn == pytest.approx(p.passive.damping_ratio, rel=1e-6)


def test_too_soft_for_the_cabin_is_refused():
    with pytest.raises(InputError, match="tipping stiffness"):
        passive_elements(from_mapping({"passive": {"natural_freq_hz": 0.3}}))
