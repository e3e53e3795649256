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

The level (:func:`test_amplitude`): :data:`AMPLITUDES` at low frequency, and above the
frequency where it reaches :data:`ACCELERATIONS` a constant acceleration amplitude, as a
shaker test of a seat or cab is run (ISO 10326-1 drives its tests with a prescribed
acceleration, not displacement). A constant 0.5 deg of pitch at 10 Hz asks the lower
frame for 34 rad/s^2, some 3,000 times what the forest drive has in that one-third
octave (0.01 rad/s^2): the valves saturate and the run measures their limit cycle, not
a transmissibility. With 1 rad/s^2 and 1 m/s^2 the test stays 10-100 times above the
drive's content at every frequency and within what the hardware answers linearly.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from activecab.errors import InputError
from activecab.params.schema import ParameterSet

__all__ = ["AMPLITUDES", "ACCELERATIONS", "SERIES", "test_amplitude", "fundamental",
           "sine_transmissibility"]

#: default amplitudes at low frequency (m, rad): large against the sensors' noise
AMPLITUDES = {"heave": 0.005, "roll": math.radians(0.5), "pitch": math.radians(0.5)}
#: acceleration amplitudes (m/s^2, rad/s^2) the default level does not exceed
ACCELERATIONS = {"heave": 1.0, "roll": 1.0, "pitch": 1.0}
#: the lower and upper frame's series of each axis (simulation.results)
SERIES = {"heave": ("z_l", "z_e"), "roll": ("phi_l", "phi"), "pitch": ("theta_l", "theta")}


def test_amplitude(axis: str, f_hz: float) -> float:
    """The default sine amplitude (m or rad) of ``axis`` at ``f_hz``: min(A, a / (2 pi f)^2).

    A from :data:`AMPLITUDES`, a from :data:`ACCELERATIONS` (module docstring).

    Parameters
    ----------
    axis : {"heave", "roll", "pitch"}
    f_hz : float
    """
    return min(AMPLITUDES[axis], ACCELERATIONS[axis] / (2.0 * math.pi * f_hz) ** 2)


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
    law : str, Law or class, optional
        The active law (default the registry's default): a registered one, or a Python
        controller as ``"module:Class"`` or a class (:func:`activecab.control.
        python_laws.resolve_law`), a fresh one for each frequency, run by
        :func:`activecab.simulation.cascade.run_with_controller`.
    settings : Settings, optional
    seed : int
        Sensor-noise seed.
    amplitude : float, optional
        m or rad at every frequency; default :func:`test_amplitude`.
    periods, settle_periods : int
        Periods fitted, and periods (at least ``min_settle_s``) let settle before.
    min_settle_s : float

    Returns
    -------
    ndarray of complex
    """
    from activecab.control.laws import DEFAULT_LAW
    from activecab.excitation.signals import sine
    from activecab.simulation.cascade import Cascade, run_with_controller

    law = DEFAULT_LAW if law is None else law
    from activecab.control.python_laws import names_python_law

    python_law = names_python_law(law)

    if axis not in SERIES:
        raise InputError("axis", axis, f"one of {', '.join(SERIES)}")
    lower, upper = SERIES[axis]
    out = np.empty(len(freqs), complex)
    for i, f in enumerate(freqs):
        amp = test_amplitude(axis, f) if amplitude is None else float(amplitude)
        settle = max(min_settle_s, settle_periods / f)
        motion = sine(axis, amp, f, settle + periods / f)
        if python_law:
            from activecab.control.python_laws import resolve_law

            controller = resolve_law(law, params)[1]
            ts = run_with_controller(Cascade(params, motion, hardware, seed, settings),
                                     controller)
        else:
            ts = Cascade(params, motion, hardware, seed, settings, law=law).run().result()
        keep = ts.t >= settle
        out[i] = (fundamental(ts.t[keep], ts[upper][keep], f)
                  / fundamental(ts.t[keep], ts[lower][keep], f))
    return out
