"""Shared by the laws' tests: the typical size of each entry of the state estimate."""

from __future__ import annotations

import numpy as np
import pytest

from activecab.control.estimate import Est


@pytest.fixture(scope="session")
def estimate_scale():
    """R.m.s. of random estimates (m, rad, m/s, rad/s) for comparing laws with references."""
    scale = np.zeros(Est.SIZE)
    scale[[Est.Z_ABS, Est.Z_REL]] = 0.03
    scale[Est.V_ABS] = 0.2
    scale[[Est.PHI, Est.THETA, Est.PHI_D, Est.THETA_D]] = 0.05
    scale[[Est.R, Est.P]] = 0.3
    scale[Est.SD1:Est.SD1 + 4] = 0.15
    scale[Est.S1:Est.S1 + 4] = 0.03
    return scale
