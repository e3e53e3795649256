"""Transmissibility by sine tests: one lower-frame sine per axis and frequency.

The transmissibility of a drive's records (:func:`activecab.comfort.spectra.
transmissibility`) is only as good as the drive's content: the forest track has little
roll and pitch above 5 Hz, and what it has is coherent with its heave, so an H1 estimate
there credits each axis with what the others drive. A sine test has neither problem: the
lower frame moves in one axis only, ``amplitude sin(2 pi f t)``
(:func:`activecab.excitation.signals.sine`), the run settles for ``settle_periods`` and
the fundamental of the upper frame's same axis over the next ``periods`` is fitted by
least squares (sine, cosine and a constant); the ratio of the two fundamentals is the
complex transmissibility of the nonlinear cascade at that amplitude, sensors, estimator,
law, force loops and valves included.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from activecab.errors import InputError
from activecab.params.schema import ParameterSet

__all__ = ["AMPLITUDES", "SERIES", "fundamental", "sine_transmissibility"]

#: default amplitudes: small enough to stay linear, large against the sensors' noise
AMPLITUDES = {"heave": 0.005, "roll": math.radians(0.5), "pitch": math.radians(0.5)}
#: the lower and upper frame's series of each axis (simulation.results)
SERIES = {"heave": ("z_l", "z_e"), "roll": ("phi_l", "phi"), "pitch": ("theta_l", "theta")}


def fundamental(t: np.ndarray, x: np.ndarray, f_hz: float) -> complex:
    """The complex amplitude c of x ~ Im(c e^{j w t}) + const, by least squares.

    Parameters
    ----------
    t, x : ndarray
    f_hz : float
    """
    w = 2 * math.pi * f_hz
    basis = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    c = np.linalg.lstsq(basis, x, rcond=None)[0]
    return complex(c[0], c[1])


def sine_transmissibility(params: ParameterSet, axis: str, freqs: Sequence[float],
                          hardware: str = "active", law=None, settings=None, seed: int = 0,
                          amplitude: float | None = None, periods: int = 6,
                          settle_periods: int = 4, min_settle_s: float = 1.0
                          ) -> np.ndarray:
    """Upper over lower frame motion (complex) of ``axis`` at each frequency, by sine tests.

    Parameters
    ----------
    params : ParameterSet
    axis : {"heave", "roll", "pitch"}
    freqs : sequence of float
        Hz.
    hardware : {"active", "passive", "locked"}
    law : str or Law, optional
        The active law (default the registry's default).
    settings : Settings, optional
    seed : int
        Sensor-noise seed.
    amplitude : float, optional
        m or rad; default :data:`AMPLITUDES`.
    periods, settle_periods : int
        Periods fitted, and periods (at least ``min_settle_s``) let settle before.
    min_settle_s : float

    Returns
    -------
    ndarray of complex
    """
    from activecab.control.laws import DEFAULT_LAW
    from activecab.excitation.signals import sine
    from activecab.simulation.cascade import Cascade

    law = DEFAULT_LAW if law is None else law

    if axis not in SERIES:
        raise InputError("axis", axis, f"one of {', '.join(SERIES)}")
    amp = AMPLITUDES[axis] if amplitude is None else float(amplitude)
    lower, upper = SERIES[axis]
    out = np.empty(len(freqs), complex)
    for i, f in enumerate(freqs):
        settle = max(min_settle_s, settle_periods / f)
        motion = sine(axis, amp, f, settle + periods / f)
        run = Cascade(params, motion, hardware, seed, settings, law=law).run()
        ts = run.result()
        keep = ts.t >= settle
        out[i] = (fundamental(ts.t[keep], ts[upper][keep], f)
                  / fundamental(ts.t[keep], ts[lower][keep], f))
    return out
