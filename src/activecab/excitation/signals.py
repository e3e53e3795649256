"""Simple excitations engineers use: a sine of the lower frame in one axis."""

from __future__ import annotations

import numpy as np

from activecab.errors import InputError
from activecab.excitation.motion import AXES, LowerFrameMotion

__all__ = ["sine"]


def sine(axis: str, amplitude: float, freq_hz: float, duration: float,
         dt: float = 0.001) -> LowerFrameMotion:
    """A lower-frame sine ``amplitude * sin(2 pi f t)`` in one axis, others at rest.

    Parameters
    ----------
    axis : {"heave", "roll", "pitch"}
    amplitude : float
        m for heave, rad for roll and pitch.
    freq_hz : float
        Frequency (Hz), > 0.
    duration : float
        Length (s), > 0.
    dt : float
        Sample time (s).
    """
    if axis not in AXES:
        raise InputError("axis", axis, f"one of {', '.join(AXES)}")
    if not freq_hz > 0:
        raise InputError("freq_hz", freq_hz, "a frequency > 0 Hz")
    if not duration > 0:
        raise InputError("duration", duration, "a duration > 0 s")
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    w = 2 * np.pi * freq_hz
    pos, vel, acc = (np.zeros((t.size, 3)) for _ in range(3))
    j = AXES.index(axis)
    pos[:, j] = amplitude * np.sin(w * t)
    vel[:, j] = amplitude * w * np.cos(w * t)
    acc[:, j] = -amplitude * w**2 * np.sin(w * t)
    unit = "m" if axis == "heave" else "rad"
    return LowerFrameMotion(t, pos, vel, acc,
                            label=f"synthetic sine {axis} {amplitude:g} {unit} {freq_hz:g} Hz",
                            meta={"kind": "synthetic", "generator": "sine", "axis": axis,
                                  "amplitude": amplitude, "freq_hz": freq_hz,
                                  "duration_s": duration, "seed": None})
