"""Simple excitations engineers use: sines, chirp sweeps, steps and bumps, one axis each.

Every signal is given in closed form with its exact first and second derivatives, and is
twice continuously differentiable where it starts and stops (chirps fade in and out,
steps and bumps use C2 shapes), so the acceleration has no jumps. An axis is one of
:data:`~activecab.excitation.motion.AXES` (heave, roll, pitch) or of
:data:`~activecab.excitation.motion.HORIZONTAL_AXES` (the mount's longitudinal and
lateral displacement, yaw), the others at rest. Units: m for heave, longitudinal and
lateral, rad for roll, pitch and yaw. :func:`superpose` adds signals of different axes
(or the same) on one time grid.
"""

from __future__ import annotations

import numpy as np

from activecab.errors import InputError
from activecab.excitation.motion import AXES, HORIZONTAL_AXES, LowerFrameMotion

__all__ = ["sine", "chirp", "step", "bump", "superpose"]


def _check(axis: str, duration: float, dt: float) -> np.ndarray:
    if axis not in AXES + HORIZONTAL_AXES:
        raise InputError("axis", axis, f"one of {', '.join(AXES + HORIZONTAL_AXES)}")
    if not duration > 0:
        raise InputError("duration", duration, "a duration > 0 s")
    if not 0 < dt < duration:
        raise InputError("dt", dt, f"a sample time > 0 s and < duration = {duration:g} s")
    return np.arange(0.0, duration + 0.5 * dt, dt)


def _motion(axis: str, t: np.ndarray, p: np.ndarray, v: np.ndarray, a: np.ndarray,
            label: str, meta: dict) -> LowerFrameMotion:
    arrays = [np.zeros((t.size, 3)) for _ in range(3)]
    horizontal = axis in HORIZONTAL_AXES
    j = (HORIZONTAL_AXES if horizontal else AXES).index(axis)
    for out, x in zip(arrays, (p, v, a)):
        out[:, j] = x
    meta = {"kind": "synthetic", "axis": axis, "duration_s": float(t[-1]), "seed": None,
            **meta}
    if horizontal:
        still = [np.zeros((t.size, 3)) for _ in range(3)]
        return LowerFrameMotion(t, *still, label=label, meta=meta,
                                horizontal_position=arrays[0],
                                horizontal_velocity=arrays[1],
                                horizontal_acceleration=arrays[2])
    return LowerFrameMotion(t, *arrays, label=label, meta=meta)


def _unit(axis: str) -> str:
    return "m" if axis in ("heave", "longitudinal", "lateral") else "rad"


def sine(axis: str, amplitude: float, freq_hz: float, duration: float,
         dt: float = 0.001) -> LowerFrameMotion:
    """A lower-frame sine ``amplitude * sin(2 pi f t)`` in one axis, others at rest.

    Parameters
    ----------
    axis : {"heave", "roll", "pitch", "longitudinal", "lateral", "yaw"}
    amplitude : float
        m for heave, longitudinal and lateral, rad for roll, pitch and yaw.
    freq_hz : float
        Frequency (Hz), > 0.
    duration : float
        Length (s), > 0.
    dt : float
        Sample time (s).
    """
    if not freq_hz > 0:
        raise InputError("freq_hz", freq_hz, "a frequency > 0 Hz")
    t = _check(axis, duration, dt)
    w = 2 * np.pi * freq_hz
    return _motion(axis, t, amplitude * np.sin(w * t), amplitude * w * np.cos(w * t),
                   -amplitude * w**2 * np.sin(w * t),
                   f"synthetic sine {axis} {amplitude:g} {_unit(axis)} {freq_hz:g} Hz",
                   {"generator": "sine", "amplitude": amplitude, "freq_hz": freq_hz})


def _smootherstep(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """C2 ramp 0 -> 1 on tau in [0, 1]: 6 tau^5 - 15 tau^4 + 10 tau^3, and d/dtau, d2/dtau2."""
    x = np.clip(tau, 0.0, 1.0)
    inside = (tau > 0) & (tau < 1)
    s = x**3 * (10 - 15 * x + 6 * x**2)
    ds = np.where(inside, 30 * x**2 * (1 - x) ** 2, 0.0)
    dds = np.where(inside, 60 * x * (1 - x) * (1 - 2 * x), 0.0)
    return s, ds, dds


def chirp(axis: str, amplitude: float, f0_hz: float, f1_hz: float, duration: float,
          dt: float = 0.001, method: str = "logarithmic",
          fade: float | None = None) -> LowerFrameMotion:
    """A swept sine ``amplitude * w(t) * sin(phi(t))`` from f0 to f1 over ``duration``.

    The instantaneous frequency phi'/(2 pi) runs linearly (``method="linear"``) or
    exponentially (``"logarithmic"``, equal time per octave) from ``f0_hz`` to ``f1_hz``.
    The envelope w(t) rises and falls with a C2 ramp (:func:`_smootherstep`) over ``fade``
    seconds at each end (default: one period of the lower end frequency, at most a quarter
    of the duration), so the motion starts and ends at rest. The derivatives are exact:
    v = A (w' sin phi + w phi' cos phi),
    a = A (w'' sin phi + 2 w' phi' cos phi + w (phi'' cos phi - phi'^2 sin phi)).

    Parameters
    ----------
    axis : {"heave", "roll", "pitch", "longitudinal", "lateral", "yaw"}
    amplitude : float
        m for heave, longitudinal and lateral, rad for roll, pitch and yaw.
    f0_hz, f1_hz : float
        Start and end frequency (Hz).
    duration : float
        Length (s).
    dt : float
        Sample time (s).
    method : {"logarithmic", "linear"}
    fade : float, optional
        Length of the fade in and out (s).
    """
    for name, f in (("f0_hz", f0_hz), ("f1_hz", f1_hz)):
        if not f > 0:
            raise InputError(name, f, "a frequency > 0 Hz")
    if method not in ("linear", "logarithmic"):
        raise InputError("method", method, "one of linear, logarithmic")
    t = _check(axis, duration, dt)
    fade = min(1.0 / min(f0_hz, f1_hz), 0.25 * duration) if fade is None else fade
    if not 0 <= fade <= 0.5 * duration:
        raise InputError("fade", fade, f"a time >= 0 and <= duration / 2 = "
                         f"{0.5 * duration:g} s")
    T = float(duration)
    if method == "linear" or f0_hz == f1_hz:
        k = (f1_hz - f0_hz) / T
        phi = 2 * np.pi * (f0_hz * t + 0.5 * k * t**2)
        dphi = 2 * np.pi * (f0_hz + k * t)
        ddphi = np.full_like(t, 2 * np.pi * k)
    else:
        r = np.log(f1_hz / f0_hz) / T
        freq = f0_hz * np.exp(r * t)
        phi = 2 * np.pi * (freq - f0_hz) / r
        dphi = 2 * np.pi * freq
        ddphi = 2 * np.pi * r * freq
    if fade > 0:
        s_in, ds_in, dds_in = _smootherstep(t / fade)
        s_out, ds_out, dds_out = _smootherstep((T - t) / fade)
        w = s_in * s_out
        dw = ds_in / fade * s_out - s_in * ds_out / fade
        ddw = dds_in / fade**2 * s_out - 2 * ds_in * ds_out / fade**2 \
            + s_in * dds_out / fade**2
    else:
        w, dw, ddw = np.ones_like(t), np.zeros_like(t), np.zeros_like(t)
    sn, cs = np.sin(phi), np.cos(phi)
    p = amplitude * w * sn
    v = amplitude * (dw * sn + w * dphi * cs)
    a = amplitude * (ddw * sn + 2 * dw * dphi * cs + w * (ddphi * cs - dphi**2 * sn))
    return _motion(axis, t, p, v, a,
                   f"synthetic chirp {axis} {amplitude:g} {_unit(axis)} "
                   f"{f0_hz:g}-{f1_hz:g} Hz {method}",
                   {"generator": "chirp", "amplitude": amplitude, "f0_hz": f0_hz,
                    "f1_hz": f1_hz, "method": method, "fade_s": fade})


def step(axis: str, height: float, duration: float, t_start: float = 1.0,
         rise_time: float = 0.2, dt: float = 0.001) -> LowerFrameMotion:
    """A smooth step of ``height`` starting at ``t_start`` and complete ``rise_time`` later.

    The ramp is the C2 polynomial 6 tau^5 - 15 tau^4 + 10 tau^3, tau = (t - t_start) /
    rise_time: velocity and acceleration are zero at both ends (peak velocity 1.875 h /
    rise_time, peak acceleration 5.77 h / rise_time^2).

    Parameters
    ----------
    axis : {"heave", "roll", "pitch", "longitudinal", "lateral", "yaw"}
    height : float
        m for heave, longitudinal and lateral, rad for roll, pitch and yaw.
    duration : float
        Length of the record (s).
    t_start : float
        Start of the ramp (s).
    rise_time : float
        Length of the ramp (s).
    dt : float
        Sample time (s).
    """
    t = _check(axis, duration, dt)
    if not rise_time > 0:
        raise InputError("rise_time", rise_time, "a time > 0 s")
    if not 0 <= t_start <= duration:
        raise InputError("t_start", t_start, f"a time in [0, {duration:g}] s")
    s, ds, dds = _smootherstep((t - t_start) / rise_time)
    return _motion(axis, t, height * s, height * ds / rise_time, height * dds / rise_time**2,
                   f"synthetic step {axis} {height:g} {_unit(axis)} at {t_start:g} s",
                   {"generator": "step", "height": height, "t_start_s": t_start,
                    "rise_time_s": rise_time})


def bump(axis: str, height: float, duration: float, t_start: float = 1.0,
         length: float = 0.5, dt: float = 0.001) -> LowerFrameMotion:
    """A smooth bump of ``height`` from ``t_start`` lasting ``length`` seconds.

    Shape h sin^4(pi tau), tau = (t - t_start) / length in [0, 1]: zero with its first
    three derivatives at both ends (C3), peak h at the middle. Its width at half height
    is 0.36 ``length``.

    Parameters
    ----------
    axis : {"heave", "roll", "pitch", "longitudinal", "lateral", "yaw"}
    height : float
        m for heave, longitudinal and lateral, rad for roll, pitch and yaw.
    duration : float
        Length of the record (s).
    t_start : float
        Start of the bump (s).
    length : float
        Length of the bump (s).
    dt : float
        Sample time (s).
    """
    t = _check(axis, duration, dt)
    if not length > 0:
        raise InputError("length", length, "a time > 0 s")
    if not 0 <= t_start <= duration:
        raise InputError("t_start", t_start, f"a time in [0, {duration:g}] s")
    tau = (t - t_start) / length
    inside = (tau > 0) & (tau < 1)
    x = np.pi * np.clip(tau, 0.0, 1.0)
    sn, cs = np.sin(x), np.cos(x)
    k = np.pi / length
    p = np.where(inside, height * sn**4, 0.0)
    v = np.where(inside, height * 4 * sn**3 * cs * k, 0.0)
    a = np.where(inside, height * (12 * sn**2 * cs**2 - 4 * sn**4) * k**2, 0.0)
    return _motion(axis, t, p, v, a,
                   f"synthetic bump {axis} {height:g} {_unit(axis)} at {t_start:g} s",
                   {"generator": "bump", "height": height, "t_start_s": t_start,
                    "length_s": length})


def superpose(*motions: LowerFrameMotion) -> LowerFrameMotion:
    """The sum of signals sampled on the same time grid (e.g. a roll chirp and a heave bump)."""
    if not motions:
        raise InputError("motions", None, "at least one LowerFrameMotion")
    t = motions[0].t
    for m in motions[1:]:
        if m.t.shape != t.shape or not np.allclose(m.t, t, rtol=0, atol=1e-12):
            raise InputError("motions", m.label, f"the same time grid as {motions[0].label!r}")
    if len(motions) == 1:
        return motions[0]

    def total(name):
        parts = [getattr(m, name) for m in motions]
        if name.startswith("horizontal") and not any(m.has_horizontal for m in motions):
            return None
        return sum(parts[1:], np.array(parts[0]))

    return LowerFrameMotion(t, total("position"), total("velocity"), total("acceleration"),
                            label=" + ".join(m.label for m in motions),
                            meta={"kind": "synthetic", "generator": "superpose",
                                  "parts": [m.meta for m in motions], "seed": None,
                                  "duration_s": float(t[-1])},
                            horizontal_position=total("horizontal_position"),
                            horizontal_velocity=total("horizontal_velocity"),
                            horizontal_acceleration=total("horizontal_acceleration"))
