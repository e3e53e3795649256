"""Discrete controllers and filters of the outer loop, by backward Euler (thesis 4.2.2).

Backward Euler replaces s by (1 - z^-1) / T_s (T_s = 0.02 s in the thesis). Every element
here comes twice, from one set of coefficients:

- a small state-update function over flat float arrays, compiled with numba, for the
  simulation loop (allocation-free: the caller owns the coefficient and state arrays);
- a python-control ``TransferFunction`` with ``dt = T_s`` for analysis (margins, step
  indices, sensitivity), built by :func:`backward_euler` from the continuous form.

Filters are chains of first-order sections H(s) = (b1 s + b0) / (tau s + 1): a low-pass is
(0, 1), a high-pass (tau, 0), a leaky integrator (0, tau). One section steps as

    y_k = (tau y_{k-1} + b1 (u_k - u_{k-1}) + b0 T_s u_k) / (tau + T_s).

The PID (:func:`pid_step`) is the two-degree-of-freedom form (an "sPID")

    u = K_p (b r - y) + K_i / s (r - y) + K_d s / (T_f s + 1) (c r - y),

with set-point weights b, c (b = c = 1 is the textbook PID, c = 0 puts the derivative on
the measurement so a reference step gives no kick).
"""

from __future__ import annotations

import math
from enum import IntEnum

import control
import numpy as np
from numba import njit

from activecab.errors import InputError

__all__ = [
    "Pid",
    "PidState",
    "Sec",
    "backward_euler",
    "backward_euler_poly",
    "pid_poly",
    "pid_coefficients",
    "pid_reset",
    "pid_step",
    "pid_tf",
    "pid_continuous",
    "section",
    "lowpass",
    "highpass",
    "bandpass",
    "heave_reference_filter",
    "chain_step",
    "chain_reset",
    "chain_tf",
    "chain_continuous",
    "new_state",
]


class Pid(IntEnum):
    """Indices of a PID coefficient array."""

    KP = 0
    KI = 1
    KD = 2
    TF = 3      # derivative filter time constant (s)
    B = 4       # set-point weight of the P part
    C = 5       # set-point weight of the D part
    TS = 6      # sample time (s)
    SIZE = 7


class PidState(IntEnum):
    """Indices of a PID state array."""

    I = 0       # noqa: E741 - integral part
    D = 1       # filtered derivative part
    ED = 2      # previous derivative error c r - y
    SIZE = 3


class Sec(IntEnum):
    """Indices of one first-order section in a chain's coefficient array (row-major)."""

    TAU = 0
    B1 = 1
    B0 = 2
    TS = 3
    SIZE = 4


def backward_euler_poly(num, den, ts: float) -> tuple[np.ndarray, np.ndarray]:
    """Polynomials in z (highest power first, den monic) of N(s)/D(s) at s = (z - 1)/(T_s z).

    Parameters
    ----------
    num, den : array_like
        Coefficients of N(s) and D(s), highest power of s first.
    ts : float
        Sample time T_s (s).
    """
    num = np.atleast_1d(np.asarray(num, float))
    den = np.atleast_1d(np.asarray(den, float))
    n = max(num.size, den.size) - 1

    def sub(poly):
        # a s^k -> a (z - 1)^k (T_s z)^(n - k), after multiplying through by (T_s z)^n: the
        # binomial coefficients of (z - 1)^k, shifted up by z^(n - k)
        out = np.zeros(n + 1)
        deg = poly.size - 1
        for i, a in enumerate(poly):
            k = deg - i  # power of s
            binom = np.array([math.comb(k, j) * (-1.0) ** j for j in range(k + 1)])
            out[:k + 1] += a * ts ** (n - k) * binom
        return out

    zn, zd = sub(num), sub(den)
    scale = zd[np.flatnonzero(zd)[0]]
    return zn / scale, zd / scale


def backward_euler(num, den, ts: float) -> control.TransferFunction:
    """Discretise N(s)/D(s) by s = (z - 1) / (T_s z); polynomials highest power first.

    Parameters
    ----------
    num, den : array_like
        Coefficients of N(s) and D(s), highest power of s first.
    ts : float
        Sample time T_s (s), also the ``dt`` of the result.
    """
    zn, zd = backward_euler_poly(num, den, ts)
    return control.tf(zn, zd, ts)


# ---------------------------------------------------------------------------------------
# PID
# ---------------------------------------------------------------------------------------
def pid_coefficients(kp: float, ki: float, kd: float, tf: float, ts: float,
                     b: float = 1.0, c: float = 1.0) -> np.ndarray:
    """Coefficient array (:class:`Pid`) of a backward-Euler PID with filtered derivative.

    Parameters
    ----------
    kp : float
        Proportional gain K_p (controller output per unit of error, e.g. N/m).
    ki : float
        Integral gain K_i (output per unit of error and second).
    kd : float
        Derivative gain K_d (output seconds per unit of error).
    tf : float
        Time constant T_f of the derivative filter (s), >= 0 (0: plain backward difference).
    ts : float
        Sample time T_s (s), > 0.
    b : float
        Set-point weight of the P part (1: the textbook PID).
    c : float
        Set-point weight of the D part (0: derivative on the measurement, no kick).
    """
    if not ts > 0:
        raise InputError("ts", ts, "a sample time > 0 s")
    if not tf >= 0:
        raise InputError("tf", tf, "a derivative filter time constant >= 0 s")
    out = np.empty(Pid.SIZE)
    out[Pid.KP], out[Pid.KI], out[Pid.KD], out[Pid.TF] = kp, ki, kd, tf
    out[Pid.B], out[Pid.C], out[Pid.TS] = b, c, ts
    return out


@njit(cache=True)
def pid_reset(c, s, r, y):
    """Reset a PID state to rest at reference ``r`` and measurement ``y`` (no kick).

    Parameters
    ----------
    c : ndarray, shape (7,)
        PID coefficients (:class:`Pid`, from :func:`pid_coefficients`).
    s : ndarray, shape (3,)
        PID state (:class:`PidState`), overwritten: the integral and derivative parts
        zeroed, the previous derivative error set to c[Pid.C] r - y.
    r : float
        Reference.
    y : float
        Measurement.
    """
    s[PidState.I] = 0.0
    s[PidState.D] = 0.0
    s[PidState.ED] = c[Pid.C] * r - y


@njit(cache=True)
def pid_step(c, s, r, y):
    """One backward-Euler PID update; returns the control output.

    I_k = I_{k-1} + K_i T_s e_k;  D_k = (T_f D_{k-1} + K_d (ed_k - ed_{k-1})) / (T_f + T_s).

    Parameters
    ----------
    c : ndarray, shape (7,)
        PID coefficients (:class:`Pid`, from :func:`pid_coefficients`).
    s : ndarray, shape (3,)
        PID state (:class:`PidState`), updated in place.
    r : float
        Reference at this sample.
    y : float
        Measurement at this sample.
    """
    ts = c[Pid.TS]
    e = r - y
    s[PidState.I] += c[Pid.KI] * ts * e
    ed = c[Pid.C] * r - y
    s[PidState.D] = (c[Pid.TF] * s[PidState.D] + c[Pid.KD] * (ed - s[PidState.ED])) / (
        c[Pid.TF] + ts)
    s[PidState.ED] = ed
    return c[Pid.KP] * (c[Pid.B] * r - y) + s[PidState.I] + s[PidState.D]


def _pid_poly(c: np.ndarray, part: str) -> tuple[np.ndarray, np.ndarray]:
    if part not in ("feedback", "reference"):
        raise InputError("part", part, "'feedback' or 'reference'")
    kp, ki, kd, tf = c[Pid.KP], c[Pid.KI], c[Pid.KD], c[Pid.TF]
    wp, wd = (1.0, 1.0) if part == "feedback" else (c[Pid.B], c[Pid.C])
    # (wp kp s (tf s + 1) + ki (tf s + 1) + wd kd s^2) / (s (tf s + 1))
    num = np.polyadd(np.polyadd(wp * kp * np.array([tf, 1.0, 0.0]), ki * np.array([tf, 1.0])),
                     wd * kd * np.array([1.0, 0.0, 0.0]))
    return num, np.array([tf, 1.0, 0.0])


def pid_continuous(c: np.ndarray, part: str = "feedback") -> control.TransferFunction:
    """The continuous PID: ``part="feedback"`` (from -y) or ``"reference"`` (from r).

    Parameters
    ----------
    c : ndarray, shape (7,)
        PID coefficients (:class:`Pid`, from :func:`pid_coefficients`).
    part : {"feedback", "reference"}
        ``"feedback"``: the controller from -y (P and D weights 1); ``"reference"``: from
        r (set-point weights b and c).
    """
    return control.tf(*_pid_poly(c, part))


def pid_poly(c: np.ndarray, part: str = "feedback") -> tuple[np.ndarray, np.ndarray]:
    """Numerator and (monic) denominator in z of :func:`pid_tf`.

    Parameters
    ----------
    c : ndarray, shape (7,)
        PID coefficients (:class:`Pid`, from :func:`pid_coefficients`).
    part : {"feedback", "reference"}
        ``"feedback"``: the controller from -y (P and D weights 1); ``"reference"``: from
        r (set-point weights b and c).
    """
    return backward_euler_poly(*_pid_poly(c, part), float(c[Pid.TS]))


def pid_tf(c: np.ndarray, part: str = "feedback") -> control.TransferFunction:
    """The discrete PID (``dt = T_s``) as :func:`pid_step` realises it (backward Euler).

    Parameters
    ----------
    c : ndarray, shape (7,)
        PID coefficients (:class:`Pid`, from :func:`pid_coefficients`).
    part : {"feedback", "reference"}
        ``"feedback"``: the controller from -y (P and D weights 1); ``"reference"``: from
        r (set-point weights b and c).
    """
    return control.tf(*pid_poly(c, part), float(c[Pid.TS]))


# ---------------------------------------------------------------------------------------
# first-order sections and filters built from them
# ---------------------------------------------------------------------------------------
def section(tau: float, b1: float, b0: float, ts: float) -> np.ndarray:
    """One section (b1 s + b0) / (tau s + 1) as a coefficient row (:class:`Sec`).

    Parameters
    ----------
    tau : float
        Time constant of the denominator (s), >= 0.
    b1 : float
        Numerator coefficient of s; the high-frequency gain is b1 / tau.
    b0 : float
        Numerator constant: the DC gain.
    ts : float
        Sample time T_s (s), > 0.
    """
    if not tau >= 0 or not ts > 0:
        raise InputError("tau, ts", (tau, ts), "tau >= 0 s and ts > 0 s")
    return np.array([tau, b1, b0, ts], float)


def _tau(f_hz: float, name: str) -> float:
    if not f_hz > 0:
        raise InputError(name, f_hz, "a corner frequency > 0 Hz")
    return 1.0 / (2.0 * math.pi * f_hz)


def lowpass(f_c: float, ts: float) -> np.ndarray:
    """First-order low-pass 1 / (tau s + 1), corner ``f_c`` (Hz): a one-section chain.

    Parameters
    ----------
    f_c : float
        Corner frequency (Hz), > 0: tau = 1 / (2 pi f_c).
    ts : float
        Sample time T_s (s).
    """
    return section(_tau(f_c, "f_c"), 0.0, 1.0, ts)


def highpass(f_c: float, ts: float) -> np.ndarray:
    """First-order high-pass tau s / (tau s + 1), corner ``f_c`` (Hz).

    Parameters
    ----------
    f_c : float
        Corner frequency (Hz), > 0: tau = 1 / (2 pi f_c).
    ts : float
        Sample time T_s (s).
    """
    t = _tau(f_c, "f_c")
    return section(t, t, 0.0, ts)


def bandpass(f_hp: float, f_lp: float, ts: float, order_hp: int = 1) -> np.ndarray:
    """Band-pass: ``order_hp`` first-order high-passes at ``f_hp`` then a low-pass at
    ``f_lp`` (Hz).

    Parameters
    ----------
    f_hp : float
        Corner of the high-passes (Hz), > 0.
    f_lp : float
        Corner of the low-pass (Hz), above ``f_hp``.
    ts : float
        Sample time T_s (s).
    order_hp : int
        Number of first-order high-pass sections.
    """
    if not f_lp > f_hp:
        raise InputError("f_lp", f_lp, f"a low-pass corner above f_hp = {f_hp:g} Hz")
    return np.concatenate([highpass(f_hp, ts)] * int(order_hp) + [lowpass(f_lp, ts)])


def heave_reference_filter(f_hp: float, f_lp: float, ts: float) -> np.ndarray:
    """From lower-frame heave acceleration to its band-passed displacement (4.3).

    The band-pass B(s) = (tau_h s / (tau_h s + 1))^2 / (tau_l s + 1) applied to the
    displacement a / s^2: B(s) / s^2 = tau_h^2 / ((tau_h s + 1)^2 (tau_l s + 1)), i.e. two
    leaky integrators (the first one's output is the band-passed velocity estimate of 4.3)
    and a low-pass; no pure integrator, so an accelerometer offset cannot drift.

    Parameters
    ----------
    f_hp : float
        High-pass corner of B(s) (Hz), > 0: tau_h = 1 / (2 pi f_hp), the time constant of
        the two leaky integrators (``params.control.heave_hp_hz`` in the outer loop).
    f_lp : float
        Low-pass corner (Hz), above ``f_hp`` (``params.control.heave_lp_hz``).
    ts : float
        Sample time T_s (s).
    """
    th = _tau(f_hp, "f_hp")
    if not f_lp > f_hp:
        raise InputError("f_lp", f_lp, f"a low-pass corner above f_hp = {f_hp:g} Hz")
    return np.concatenate([section(th, 0.0, th, ts), section(th, 0.0, th, ts),
                           lowpass(f_lp, ts)])


def new_state(coef: np.ndarray) -> np.ndarray:
    """A zero state array for a chain (2 per section) or a PID (:class:`PidState`)."""
    if coef.size == Pid.SIZE:
        return np.zeros(PidState.SIZE)
    return np.zeros(2 * (coef.size // Sec.SIZE))


@njit(cache=True)
def chain_reset(coef, state, u):
    """Set a chain to its steady state for a constant input ``u``.

    Parameters
    ----------
    coef : ndarray, shape (4 n,)
        The n first-order sections (:class:`Sec`) one after the other, e.g. from
        :func:`section`, :func:`lowpass` or :func:`bandpass`.
    state : ndarray, shape (2 n,)
        Per section its previous output and its previous input; overwritten.
    u : float
        The constant input.
    """
    n = coef.size // 4
    for i in range(n):
        j = 4 * i
        state[2 * i + 1] = u
        u = coef[j + 2] * u  # DC gain b0 of the section
        state[2 * i] = u


@njit(cache=True)
def chain_step(coef, state, u):
    """Advance a chain of first-order sections by one sample; returns its output.

    Parameters
    ----------
    coef : ndarray, shape (4 n,)
        The n first-order sections (:class:`Sec`) one after the other, e.g. from
        :func:`section`, :func:`lowpass` or :func:`bandpass`.
    state : ndarray, shape (2 n,)
        Per section its previous output and its previous input; updated in place.
    u : float
        Input at this sample.
    """
    n = coef.size // 4
    for i in range(n):
        j = 4 * i
        tau, b1, b0, ts = coef[j], coef[j + 1], coef[j + 2], coef[j + 3]
        y = (tau * state[2 * i] + b1 * (u - state[2 * i + 1]) + b0 * ts * u) / (tau + ts)
        state[2 * i] = y
        state[2 * i + 1] = u
        u = y
    return u


def chain_continuous(coef: np.ndarray) -> control.TransferFunction:
    """The continuous transfer function of a chain."""
    rows = np.asarray(coef, float).reshape(-1, Sec.SIZE)
    G = control.tf([1.0], [1.0])
    for tau, b1, b0, _ in rows:
        G = G * control.tf([b1, b0], [tau, 1.0])
    return G


def chain_tf(coef: np.ndarray) -> control.TransferFunction:
    """The discrete transfer function (``dt = T_s``) that :func:`chain_step` realises."""
    rows = np.asarray(coef, float).reshape(-1, Sec.SIZE)
    G = None
    for tau, b1, b0, ts in rows:
        H = backward_euler([b1, b0], [tau, 1.0], ts)
        G = H if G is None else G * H
    return G
