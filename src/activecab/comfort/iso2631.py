"""Frequency weightings and vibration metrics of ISO 2631-1:1997.

Weightings (ISO 2631-1 Annex A; parameters as ISO 8041 Table 3 restates them)
------------------------------------------------------------------------------
Each weighting is the product of four second-order sections in the Laplace variable s,
with omega_i = 2 pi f_i:

- band-limiting high-pass   H_h = s^2 / (s^2 + omega_1 s / Q_1 + omega_1^2),   Q_1 = 1/sqrt 2
- band-limiting low-pass    H_l = omega_2^2 / (s^2 + omega_2 s / Q_2 + omega_2^2), Q_2 = 1/sqrt 2
- a-v transition            H_t = (1 + s/omega_3) / (1 + s/(Q_4 omega_4) + s^2/omega_4^2)
- upward step               H_s = (s^2 + omega_5 s/Q_5 + omega_5^2) / (s^2 + omega_6 s/Q_6
                                  + omega_6^2)

and W = K H_h H_l H_t H_s. An infinite f_3 drops the numerator's s term, an infinite f_4
drops the transition, infinite f_5 = f_6 drop the step (ISO 2631-1 Table A.1/A.2):

======  =====  =====  =====  =====  ====  =====  ====  =====  ====
name    f_1    f_2    f_3    f_4    Q_4   f_5    Q_5   f_6    Q_6
======  =====  =====  =====  =====  ====  =====  ====  =====  ====
Wk      0.4    100    12.5   12.5   0.63  2.37   0.91  3.35   0.91
Wd      0.4    100    2.0    2.0    0.63  -      -     -      -
Wc      0.4    100    8.0    8.0    0.63  -      -     -      -
We      0.4    100    1.0    1.0    0.63  -      -     -      -
Wf      0.08   0.63   -      0.25   0.86  0.0625 0.80  0.10   0.80
======  =====  =====  =====  =====  ====  =====  ====  =====  ====

(Hz; Wk vertical, Wd horizontal, Wc seat-back x, We rotational, Wf motion sickness.)

Analog and digital forms
------------------------
:func:`analog_sections` gives the sections as polynomial pairs, :func:`weighting_tf` their
product as a python-control ``TransferFunction``, :func:`analog_response` the exact
complex response. :func:`weighting_sos` turns each section into one digital biquad, in a
scipy ``sos`` array, by one of two methods:

``"matched"`` (default)
    matched z-transform of the poles and the finite zeros (z = exp(s T): exact pole and
    zero positions; the high-pass's zeros at s = 0 land exactly on z = 1, so a constant
    gives zero); the zeros a section has at s = infinity (two for the low-pass, one for
    the a-v transition) are replaced by a numerator whose squared magnitude is fitted to
    the analog section's: pinned to the exact DC gain, the rest by linear least squares in
    relative error on a logarithmic grid from f_1/10 to min(2 f_2, 0.95 f_s/2), after
    M. Vicanek, "Matched Second Order Digital Filters" (2016). Unlike the bilinear
    transform it is not pinned to the Nyquist frequency, so the 100 Hz band-limiting
    low-pass is still right at f_s = 200 Hz, where its corner *is* the Nyquist
    frequency. Largest deviation from the analog weighting in 0.5-80 Hz (Wk, Wd, Wc, We;
    tested): 3.8 % at f_s = 200-250 Hz (at 60-80 Hz, where the weighting is < 0.2),
    1.3 % at 400 Hz, 0.7 % at 500 Hz, 0.05 % from 1000 Hz up; Wf below 0.1 % in
    0.02-4 Hz at every rate. All inside the ISO 8041-1 tolerances (+12 %/-11 % in
    0.63-63 Hz).
``"bilinear"``
    the bilinear transform with each section pre-warped at its own natural frequency
    (exact there); needs every natural frequency below f_s/2, so f_s > 200 Hz for the
    100 Hz low-pass, and is less accurate near the Nyquist frequency (tested: 5.7 % in
    0.5-80 Hz at 500 Hz, 1.4 % at 1000 Hz, 0.4 % at 2000 Hz).

The filter runs causally (the standard's weighting has phase, which VDV, MTVV and crest
factor feel) from the steady state of the first sample (:func:`weight`), so a constant
input gives zero output at once rather than a high-pass transient.

Metrics (ISO 2631-1 clause 6)
-----------------------------
:func:`rms` (eq. 1), :func:`running_rms` (eq. 2 linear, eq. 3 exponential; tau = 1 s) and
:func:`mtvv` (eq. 4), :func:`crest_factor` (6.2.1), :func:`vdv` (eq. 5, fourth power),
:func:`vibration_total_value` (eq. 9). Multiplying factors k: :data:`K_HEALTH` (7.2.2:
seat x, y 1.4, z 1.0) and :data:`K_COMFORT` (8.2.2.1, seated, seat surface: x, y, z 1.0;
rotations rx 0.63, ry 0.4, rz 0.2 m/rad).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import control
import numpy as np
from scipy import signal

from activecab.errors import InputError

__all__ = [
    "Weighting",
    "WEIGHTINGS",
    "K_HEALTH",
    "K_COMFORT",
    "DIGITAL_METHODS",
    "analog_sections",
    "analog_response",
    "weighting_tf",
    "weighting_sos",
    "digital_response",
    "weight",
    "rms",
    "running_rms",
    "mtvv",
    "crest_factor",
    "vdv",
    "vibration_total_value",
]

INF = math.inf
DIGITAL_METHODS = ("matched", "bilinear")


@dataclass(frozen=True)
class Weighting:
    """Parameters of one frequency weighting (ISO 2631-1 Table A.2), frequencies in Hz."""

    name: str
    f1: float
    f2: float
    f3: float = INF
    f4: float = INF
    q4: float = 1.0
    f5: float = INF
    q5: float = 1.0
    f6: float = INF
    q6: float = 1.0
    gain: float = 1.0
    q1: float = 1.0 / math.sqrt(2.0)
    q2: float = 1.0 / math.sqrt(2.0)
    use: str = ""


WEIGHTINGS: dict[str, Weighting] = {
    "Wk": Weighting("Wk", 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91,
                    use="z on the seat surface (health, comfort)"),
    "Wd": Weighting("Wd", 0.4, 100.0, 2.0, 2.0, 0.63,
                    use="x, y on the seat surface (health, comfort)"),
    "Wc": Weighting("Wc", 0.4, 100.0, 8.0, 8.0, 0.63, use="x on the seat-back"),
    "We": Weighting("We", 0.4, 100.0, 1.0, 1.0, 0.63, use="rotations rx, ry, rz (comfort)"),
    "Wf": Weighting("Wf", 0.08, 0.63, INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80,
                    use="z, motion sickness"),
}

# ISO 2631-1 7.2.2 (health, seated: x and y on the seat pan 1.4, z 1.0) and 8.2.2.1
# (comfort, seated, seat surface; rotational factors in m/rad multiply rad/s^2).
K_HEALTH: dict[str, float] = {"x": 1.4, "y": 1.4, "z": 1.0}
K_COMFORT: dict[str, float] = {"x": 1.0, "y": 1.0, "z": 1.0,
                               "rx": 0.63, "ry": 0.4, "rz": 0.2}


def _spec(name: str) -> Weighting:
    try:
        return WEIGHTINGS[name]
    except KeyError:
        raise InputError("weighting", name, f"one of {', '.join(WEIGHTINGS)}") from None


def analog_sections(name: str) -> list[tuple[np.ndarray, np.ndarray]]:
    """The weighting's second-order sections as (numerator, denominator) in s.

    Coefficients in descending powers of s, denominators monic; the overall gain K is
    folded into the first section. Sections that an infinite frequency removes are left
    out.

    Parameters
    ----------
    name : {"Wk", "Wd", "Wc", "We", "Wf"}

    Returns
    -------
    list of (ndarray, ndarray)
    """
    w = _spec(name)
    tp = 2.0 * math.pi
    w1, w2 = tp * w.f1, tp * w.f2
    secs = [
        (np.array([w.gain, 0.0, 0.0]), np.array([1.0, w1 / w.q1, w1**2])),
        (np.array([w2**2]), np.array([1.0, w2 / w.q2, w2**2])),
    ]
    if math.isfinite(w.f4):
        w4 = tp * w.f4
        # (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2), multiplied through by w4^2
        num = (np.array([w4**2 / (tp * w.f3), w4**2]) if math.isfinite(w.f3)
               else np.array([w4**2]))
        secs.append((num, np.array([1.0, w4 / w.q4, w4**2])))
    if math.isfinite(w.f5) and math.isfinite(w.f6):
        w5, w6 = tp * w.f5, tp * w.f6
        secs.append((np.array([1.0, w5 / w.q5, w5**2]), np.array([1.0, w6 / w.q6, w6**2])))
    return secs


def analog_response(name: str, f) -> np.ndarray:
    """Complex response W(j 2 pi f) of the analog weighting at frequencies ``f`` (Hz).

    Parameters
    ----------
    name : {"Wk", "Wd", "Wc", "We", "Wf"}
    f : array_like
        Frequencies (Hz).
    """
    s = 2j * math.pi * np.asarray(f, dtype=float)
    h = np.ones_like(s)
    for b, a in analog_sections(name):
        h = h * np.polyval(b, s) / np.polyval(a, s)
    return h


def weighting_tf(name: str) -> control.TransferFunction:
    """The analog weighting as a python-control transfer function (product of sections)."""
    tf = control.tf([1.0], [1.0])
    for b, a in analog_sections(name):
        tf = tf * control.tf(b, a)
    return tf


def _natural_frequency(a: np.ndarray) -> float:
    """Natural frequency (rad/s) of a monic second-order denominator."""
    return math.sqrt(a[-1])


def _bilinear_section(b, a, fs, f_fit=None):
    wn = _natural_frequency(a)
    if wn >= math.pi * fs:
        raise InputError("fs", fs, f"the bilinear method needs every section's natural "
                         f"frequency ({wn / (2 * math.pi):g} Hz) below fs/2; use "
                         f"method='matched'")
    # pre-warp: s = c (z - 1)/(z + 1) with c = wn / tan(wn T / 2) is exact at wn
    c = wn / math.tan(wn / (2.0 * fs))
    bz, az = signal.bilinear(b, a, fs=c / 2.0)
    bz = np.concatenate([np.zeros(3 - bz.size), bz]) if bz.size < 3 else bz
    return bz / az[0], az / az[0]


def _matched_section(b, a, fs, f_fit):
    t = 1.0 / fs
    az = np.real(np.poly(np.exp(np.roots(a) * t)))
    # finite zeros map like the poles (z = exp(s T); zeros at s = 0 land exactly on z = 1,
    # so a constant gives zero output); the zeros at s = infinity are replaced by a fitted
    # numerator of the remaining order
    zeros = np.roots(b) if b.size > 1 else np.array([])
    m = 2 - zeros.size
    zz = np.atleast_1d(np.real(np.poly(np.exp(zeros * t))))
    f = np.geomspace(f_fit[0], min(f_fit[1], 0.95 * fs / 2.0), 400)
    w = 2 * math.pi * f / fs
    s = 2j * math.pi * f
    target = np.abs(np.polyval(b, s) / np.polyval(a, s))**2
    zinv = np.exp(-1j * w)
    need = target * np.abs(np.polyval(az[::-1], zinv) / np.polyval(zz[::-1], zinv))**2
    if m == 0:
        q = np.array([math.exp(np.mean(0.5 * np.log(need)))])
    else:
        # |q0 + q1 z^-1 (+ q2 z^-2)|^2 = C0 phi0 + C1 phi1 (+ C2 4 phi0 phi1) with
        # phi1 = sin^2(w/2), phi0 = 1 - phi1, C0 = (sum q)^2, C1 = (alternating sum)^2,
        # C2 = -4 q0 q2 (Vicanek 2016); C0 is pinned to the exact DC gain, the rest fitted
        # in relative error
        phi1 = np.sin(w / 2.0)**2
        phi0 = 1.0 - phi1
        dc = (abs(np.polyval(b, 0.0) / np.polyval(a, 0.0)) * abs(np.sum(az))) ** 2
        c0 = dc / np.sum(zz) ** 2
        basis = [phi1] if m == 1 else [phi1, 4.0 * phi0 * phi1]
        mat = np.stack(basis, axis=1) / need[:, None]
        rhs = 1.0 - c0 * phi0 / need
        rest, *_ = np.linalg.lstsq(mat, rhs, rcond=None)
        r0, r1 = math.sqrt(c0), math.sqrt(max(rest[0], 0.0))
        if m == 1:
            q = np.array([(r0 + r1) / 2.0, (r0 - r1) / 2.0])
        else:
            wsum = (r0 + r1) / 2.0
            root = math.sqrt(max(wsum**2 + rest[1], 0.0))
            q0 = (wsum + root) / 2.0
            q = np.array([q0, (r0 - r1) / 2.0, -rest[1] / (4.0 * q0)])
    bz = np.convolve(zz, q)
    return np.concatenate([bz, np.zeros(3 - bz.size)]), az


def weighting_sos(name: str, fs: float, method: str = "matched") -> np.ndarray:
    """Digital weighting as second-order sections for ``scipy.signal.sosfilt``.

    Parameters
    ----------
    name : {"Wk", "Wd", "Wc", "We", "Wf"}
    fs : float
        Sample rate (Hz); tested from 200 Hz to 2000 Hz.
    method : {"matched", "bilinear"}
        See the module docstring.

    Returns
    -------
    ndarray, shape (n_sections, 6)

    Notes
    -----
    Designed once per ``(name, fs, method)`` in a process (``functools.lru_cache``); each
    call returns a copy.
    """
    try:
        fs = float(fs)
    except (TypeError, ValueError):
        raise InputError("fs", fs, "a sample rate > 0 (Hz)") from None
    if not (math.isfinite(fs) and fs > 0):
        raise InputError("fs", fs, "a sample rate > 0 (Hz)")
    if method not in DIGITAL_METHODS:
        raise InputError("method", method, f"one of {', '.join(DIGITAL_METHODS)}")
    return _weighting_sos(name, fs, method).copy()


@functools.lru_cache(maxsize=64)
def _weighting_sos(name: str, fs: float, method: str) -> np.ndarray:
    design = _matched_section if method == "matched" else _bilinear_section
    spec = _spec(name)
    f_fit = (spec.f1 / 10.0, 2.0 * spec.f2)
    rows = []
    for b, a in analog_sections(name):
        bz, az = design(np.asarray(b, float), np.asarray(a, float), fs, f_fit)
        rows.append(np.concatenate([bz, az]))
    return np.array(rows)


def digital_response(sos: np.ndarray, f, fs: float) -> np.ndarray:
    """Complex response of a digital ``sos`` filter at frequencies ``f`` (Hz).

    Parameters
    ----------
    sos : ndarray
        Second-order sections (scipy layout).
    f : array_like
        Frequencies (Hz).
    fs : float
        Sample rate (Hz).
    """
    _, h = signal.sosfreqz(sos, worN=np.asarray(f, dtype=float), fs=fs)
    return h


def weight(x, fs: float, name: str, method: str = "matched", axis: int = -1) -> np.ndarray:
    """Frequency-weight a sampled signal (causal, from the first sample's steady state).

    Parameters
    ----------
    x : array_like
        Signal sampled at ``fs`` (e.g. m/s^2 or rad/s^2).
    fs : float
        Sample rate (Hz).
    name : {"Wk", "Wd", "Wc", "We", "Wf"}
    method : {"matched", "bilinear"}
    axis : int
        Time axis.

    Returns
    -------
    ndarray
        The weighted signal, same shape and unit as ``x``.
    """
    x = np.asarray(x, dtype=float)
    if x.shape[axis] < 2:
        raise InputError("signal", x.shape, "at least two samples")
    sos = weighting_sos(name, fs, method)
    xm = np.moveaxis(x, axis, -1)
    zi = signal.sosfilt_zi(sos)  # steady state for a unit constant input
    zi = zi.reshape((sos.shape[0],) + (1,) * (xm.ndim - 1) + (2,)) * xm[..., :1][None]
    y, _ = signal.sosfilt(sos, xm, axis=-1, zi=zi)
    return np.moveaxis(y, -1, axis)


def rms(a) -> float:
    """Root mean square (ISO 2631-1 eq. 1) of a sampled signal."""
    a = np.asarray(a, dtype=float)
    return float(np.sqrt(np.mean(a * a)))


def running_rms(a, fs: float, tau: float = 1.0, kind: str = "linear") -> np.ndarray:
    """Running r.m.s. (ISO 2631-1 eq. 2 ``linear`` or eq. 3 ``exponential``), tau in s.

    ``linear`` integrates over the last tau seconds (over what exists of them in the first
    tau seconds, divided by tau all the same, i.e. the signal taken as zero before its
    start); ``exponential`` is the first-order average with time constant tau.

    Parameters
    ----------
    a : array_like
        Weighted acceleration (m/s^2 or rad/s^2), uniformly sampled.
    fs : float
        Sample rate (Hz).
    tau : float
        Integration time (s).
    kind : {"linear", "exponential"}
    """
    a = np.asarray(a, dtype=float)
    if not tau > 0:
        raise InputError("tau", tau, "an integration time > 0 (s)")
    a2 = a * a
    dt = 1.0 / fs
    if kind == "linear":
        n = max(1, int(round(tau * fs)))
        c = np.concatenate([[0.0], np.cumsum(a2)])
        idx = np.arange(1, a.size + 1)
        s = c[idx] - c[np.maximum(idx - n, 0)]
        return np.sqrt(np.maximum(s, 0.0) * dt / (n * dt))
    if kind == "exponential":
        decay = math.exp(-dt / tau)
        y = signal.lfilter([dt / tau], [1.0, -decay], a2)
        return np.sqrt(y)
    raise InputError("kind", kind, "one of linear, exponential")


def mtvv(a, fs: float, tau: float = 1.0, kind: str = "linear") -> float:
    """Maximum transient vibration value: the maximum of :func:`running_rms` (eq. 4).

    Parameters
    ----------
    a : array_like
        Weighted acceleration (m/s^2 or rad/s^2), uniformly sampled.
    fs : float
        Sample rate (Hz).
    tau : float
        Integration time (s); 1 s in ISO 2631-1.
    kind : {"linear", "exponential"}
        Running average of eq. 2 or eq. 3.
    """
    return float(np.max(running_rms(a, fs, tau, kind)))


def crest_factor(a) -> float:
    """Peak |a| over r.m.s. (ISO 2631-1 6.2.1); 0 for an all-zero signal."""
    a = np.asarray(a, dtype=float)
    r = rms(a)
    return float(np.max(np.abs(a)) / r) if r > 0 else 0.0


def vdv(a, fs: float) -> float:
    """Vibration dose value (ISO 2631-1 eq. 5): (integral of a^4 dt)^(1/4), m/s^1.75.

    Parameters
    ----------
    a : array_like
        Weighted acceleration (m/s^2 or rad/s^2), uniformly sampled.
    fs : float
        Sample rate (Hz).
    """
    a = np.asarray(a, dtype=float)
    return float((np.sum(a**4) / fs) ** 0.25)


def vibration_total_value(values: dict[str, float], k: dict[str, float]) -> float:
    """Vibration total value sqrt(sum (k_i a_wi)^2) over the axes in ``values`` (eq. 9).

    ``k`` must have a factor for every axis in ``values`` (e.g. :data:`K_COMFORT`).

    Parameters
    ----------
    values : dict of str to float
        Weighted r.m.s. per axis.
    k : dict of str to float
        Multiplying factor per axis.
    """
    missing = set(values) - set(k)
    if missing:
        raise InputError("k", sorted(missing), "a multiplying factor for every axis")
    return float(math.sqrt(sum((k[ax] * v) ** 2 for ax, v in values.items())))
