"""Design of the outer loops on python-control (thesis 4.2.2, 4.2.3, 4.3, Tables 4.1-4.3).

Procedure (the thesis prints the requirements, not the gains; its tables were lost):

1. Plant per axis: the design plant of eqs. 4.14-4.15, k / s^2 with k = I_2 (roll, pitch)
   or 1/m (heave) (:func:`activecab.mechanics.linear.axis_plant`, kind ``"design"``: with
   the cabin, gravity's tipping torque is cancelled by feedback linearisation, 3.9).
2. Controller: the sPID of :mod:`activecab.control.discrete` (filtered derivative on the
   measurement, set-point weight ``pid_setpoint_weight`` on P), gains by pole placement of
   the continuous loop k/s^2 * C(s), whose characteristic polynomial
   T_f s^4 + s^3 + k(K_p T_f + K_d) s^2 + k(K_p + K_i T_f) s + k K_i is matched to
   (s + a w)(s^2 + 2 zeta w s + w^2)(s + N w) (``pid_integral_ratio`` a, ``pid_damping``
   zeta, ``pid_filter_ratio`` N).
3. Discretisation: plant by zero-order hold, controller by backward Euler, T_s =
   ``outer_ts`` (0.02 s).
4. The pole radius w is solved (Brent) so that the *discrete* closed loop from reference
   to output has the -3 dB bandwidth ``outer_bandwidth`` (15 rad/s). Overshoot (< 5 %)
   is then checked, not tuned.
5. Heave only, with ``heave_design_plant = "cascade"`` (beyond the thesis): w is lowered
   until the loop on the plant it really acts on, the heave pattern under the IMC force
   loop with the 50 Hz hold (:func:`activecab.control.heave_loop.lifted_plant`), has a
   peak sensitivity of at most ``heave_sensitivity_max_db``
   (:func:`activecab.control.heave_loop.robust_pole_radius`). The thesis' design on
   1/(m s^2) has 29 deg phase margin there and loses most of it to the force loop's
   lag (23-31 deg at 3-4 Hz): |S| peaks at 10.7 dB near 3.3 Hz and the heave above
   3 Hz is amplified. The loops L, S, T, T_ry of the :class:`AxisDesign` stay those of
   the design plant; :func:`activecab.control.heave_loop.heave_loop` gives the cascade's.

The indices (:func:`indices`) are computed by python-control on the discrete loop: step
indices of the reference-to-output loop (``step_info``, 2 % settling, 10-90 % rise), its
bandwidth, and the gain and phase margins of the loop L = G C_y; the sensitivity S = 1 /
(1 + L) and complementary sensitivity T = L / (1 + L) (2.5, fig. 4.4), and the frequency
up to which |S| < 1 (the thesis: about 1.5 Hz).

Also here: the corner of the reference low-pass (4.2.2-4.2.3, :func:`reference_lowpass_hz`)
and the stroke-feedback / angular-difference gains (:func:`stroke_feedback_gains`,
:func:`angle_feedback_gains`).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import control
import numpy as np
from scipy.optimize import brentq

from activecab.control.discrete import (Pid, backward_euler, pid_coefficients, pid_poly,
                                        pid_tf)
from activecab.errors import InputError
from activecab.mechanics.linear import AXES, axis_plant
from activecab.params.schema import ParameterSet
from activecab.control.heave_plant import _sensor, lifted_plant, ss_response

__all__ = [
    "AxisDesign",
    "pid_gains",
    "design_axis",
    "design_all",
    "indices",
    "frequency_grid",
    "sensitivity_response",
    "attenuation_up_to",
    "reference_lowpass_hz",
    "stroke_feedback_gains",
    "angle_feedback_gains",
    "axis_inertia",
    "bandwidth",
    "centring_feedback",
    "centring_feedback_tf",
    "robustness",
    "transmissibility",
]


@dataclass(frozen=True)
class AxisDesign:
    """A designed outer loop for one axis.

    Attributes
    ----------
    axis : str
    plant : control.TransferFunction
        Continuous design plant k / s^2.
    plant_d : control.TransferFunction
        Its zero-order-hold discretisation.
    pid : ndarray
        PID coefficients (:class:`activecab.control.discrete.Pid`).
    omega : float
        Pole radius of the placement (rad/s).
    C_y, C_r : control.TransferFunction
        Discrete feedback and reference parts of the sPID.
    L, S, T, T_ry : control.TransferFunction
        Loop G C_y, sensitivity, complementary sensitivity, reference-to-output loop.
    """

    axis: str
    plant: control.TransferFunction
    plant_d: control.TransferFunction
    pid: np.ndarray
    omega: float
    C_y: control.TransferFunction
    C_r: control.TransferFunction
    L: control.TransferFunction
    S: control.TransferFunction
    T: control.TransferFunction
    T_ry: control.TransferFunction


def pid_gains(k: float, omega: float, zeta: float, ratio: float,
              integral_ratio: float = 1.0) -> tuple[float, ...]:
    """(K_p, K_i, K_d, T_f) placing the poles of k/s^2 * PID at the pattern of step 2.

    Parameters
    ----------
    k : float
        Gain of the design plant k / s^2: 1/m (1/kg) for heave, I_2 (1/(kg m^2)) for roll
        and pitch.
    omega : float
        Pole radius w (rad/s).
    zeta : float
        Damping ratio of the complex pole pair (``pid_damping``).
    ratio : float
        N of the derivative-filter pole at -N w (``pid_filter_ratio``).
    integral_ratio : float
        a of the real pole at -a w (``pid_integral_ratio``).
    """
    a = np.polymul(np.polymul([1.0, integral_ratio * omega],
                              [1.0, 2 * zeta * omega, omega**2]), [1.0, ratio * omega])
    a3, a2, a1, a0 = a[1:]
    tf = 1.0 / a3
    ki = a0 * tf / k
    kp = a1 * tf / k - ki * tf
    kd = a2 * tf / k - kp * tf
    return kp, ki, kd, tf


def _poly(sys, which):
    return np.trim_zeros(np.asarray((sys.num if which == "num" else sys.den)[0][0], float),
                         "f")


def _loops(plant, plant_d, coef):
    """C_y, C_r, L, S, T, T_ry by exact polynomial products (no pole-zero round-off).

    With G_d = N_g / D_g, C_y = N_y / D_c and C_r = N_r / D_c (one denominator), the
    closed-loop characteristic polynomial is D_g D_c + N_g N_y.
    """
    ts = plant_d.dt
    C_y = pid_tf(coef, "feedback")
    C_r = pid_tf(coef, "reference")
    ng, dg = _poly(plant_d, "num"), _poly(plant_d, "den")
    ny, dc = _poly(C_y, "num"), _poly(C_y, "den")
    nr = _poly(C_r, "num") * (dc[0] / _poly(C_r, "den")[0])
    ol_n, ol_d = np.polymul(ng, ny), np.polymul(dg, dc)
    char = np.polyadd(ol_d, ol_n)
    L = control.tf(ol_n, ol_d, ts)
    S = control.tf(ol_d, char, ts)
    T = control.tf(ol_n, char, ts)
    T_ry = control.tf(np.polymul(ng, nr), char, ts)
    return C_y, C_r, L, S, T, T_ry


def _plant_gain(plant) -> float:
    num = np.asarray(plant.num[0][0], float)
    den = np.asarray(plant.den[0][0], float)
    if den.size != 3 or abs(den[1]) > 0 or abs(den[2]) > 0:
        raise ValueError("the design plant must be k / s^2")
    return float(num[-1] / den[0])


def _stability_margins(sys, returnall: bool = False):
    """``control.stability_margins``, without its notice that it falls back from the
    polynomial to the frequency-response method (it then uses the latter itself; the
    softer heave loops of the cascade design trigger it)."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="stability_margins: Falling back")
        return control.stability_margins(sys, returnall=returnall)


def design_axis(params: ParameterSet, axis: str, plant=None) -> AxisDesign:
    """Design the sPID of one axis by steps 1-4 of the module docstring.

    Parameters
    ----------
    params : ParameterSet
        Plant parameters and the design targets of ``params.control``.
    axis : {"heave", "roll", "pitch"}
    plant : control.TransferFunction, optional
        A continuous k / s^2 to design on instead of the axis' design plant.

    Returns
    -------
    AxisDesign
    """
    ctl = params.control
    ts = ctl.outer_ts
    G = axis_plant(params, axis, "design") if plant is None else plant
    k = _plant_gain(G)
    Gd = control.c2d(G, ts, "zoh")

    ng, dg = _poly(Gd, "num"), _poly(Gd, "den")

    def gains(omega):
        kp, ki, kd, tf = pid_gains(k, omega, ctl.pid_damping, ctl.pid_filter_ratio,
                                   ctl.pid_integral_ratio)
        return pid_coefficients(kp, ki, kd, tf, ts, b=ctl.pid_setpoint_weight, c=0.0)

    def t_ry(omega):  # numerator and denominator of T_ry, by polynomials only (fast)
        coef = gains(omega)
        ny, dc = pid_poly(coef, "feedback")
        nr, _ = pid_poly(coef, "reference")
        return np.convolve(ng, nr), np.polyadd(np.convolve(dg, dc), np.convolve(ng, ny))

    def gap(omega):
        return _bandwidth_poly(*t_ry(omega), ts) - ctl.outer_bandwidth

    def stable(omega):
        return bool(np.all(np.abs(np.roots(t_ry(omega)[1])) < 1))

    lo, hi = 0.2 * ctl.outer_bandwidth, 0.5 * ctl.outer_bandwidth
    while gap(hi) < 0:  # widen until the bandwidth is passed, the loop still stable
        lo, hi = hi, hi * 1.15
        if not stable(hi):
            raise InputError("control.outer_bandwidth", ctl.outer_bandwidth,
                             f"a bandwidth (rad/s) a stable {axis} design reaches with "
                             f"T_s = {ts} s and this pole pattern (control.pid_*)")
    omega = brentq(gap, lo, hi, xtol=1e-10)
    if not stable(omega):
        raise InputError("control.outer_bandwidth", ctl.outer_bandwidth,
                         f"a bandwidth (rad/s) whose {axis} design is stable with this pole "
                         "pattern (control.pid_*)")
    if axis == "heave" and plant is None and ctl.heave_design_plant == "cascade":
        omega = robust_pole_radius(params, gains, omega)
    coef = gains(omega)
    C_y, C_r, L, S, T, T_ry = _loops(G, Gd, coef)
    return AxisDesign(axis, G, Gd, coef, float(omega), C_y, C_r, L, S, T, T_ry)


def _bandwidth_poly(num, den, ts) -> float:
    """:func:`bandwidth` of num(z)/den(z) without building a python-control object."""
    w = frequency_grid(ts)
    z = np.exp(1j * w * ts)
    mag = np.abs(np.polyval(num, z) / np.polyval(den, z))
    level = abs(np.polyval(num, 1.0) / np.polyval(den, 1.0)) * 10 ** (-3 / 20)
    below = np.flatnonzero(mag < level)
    if below.size == 0:
        return float("inf")
    i = below[0]
    if i == 0:
        return float(w[0])

    def f(x):
        zz = np.exp(1j * x * ts)
        return abs(np.polyval(num, zz) / np.polyval(den, zz)) - level

    return float(brentq(f, w[i - 1], w[i], xtol=1e-12))


def design_all(params: ParameterSet) -> dict[str, AxisDesign]:
    """:func:`design_axis` for heave, roll and pitch."""
    return {axis: design_axis(params, axis) for axis in AXES}


def frequency_grid(ts: float, n: int = 2000, w_min: float = 0.01) -> np.ndarray:
    """Log-spaced frequencies (rad/s) from ``w_min`` up to just below Nyquist.

    Parameters
    ----------
    ts : float
        Sample time (s); the grid ends at 0.999 pi / ts (rad/s).
    n : int
        Number of frequencies.
    w_min : float
        Lowest frequency (rad/s).
    """
    return np.logspace(math.log10(w_min), math.log10(0.999 * math.pi / ts), n)


def _response(sys, w):
    """Frequency response at w (rad/s, scalar or array): z = exp(j w T_s) if discrete."""
    x = np.exp(1j * np.asarray(w, float) * sys.dt) if sys.dt else 1j * np.asarray(w, float)
    num = np.asarray(sys.num[0][0], float)
    den = np.asarray(sys.den[0][0], float)
    return np.polyval(num, x) / np.polyval(den, x)


def bandwidth(sys, dbdrop: float = -3.0) -> float:
    """First frequency (rad/s) where |sys| drops ``dbdrop`` dB below its DC gain.

    Works for discrete systems up to Nyquist (python-control 0.10's ``bandwidth`` needs a
    bracketing it does not always find for sampled loops); ``inf`` if it never drops.

    Parameters
    ----------
    sys : control.TransferFunction
        SISO system, discrete (searched up to Nyquist) or continuous (searched from 1e-3
        to 1e4 rad/s).
    dbdrop : float
        Level relative to the DC gain (dB), negative: -3 for the -3 dB bandwidth.
    """
    dc = abs(complex(_response(sys, 0.0)))
    level = dc * 10 ** (dbdrop / 20)
    w = frequency_grid(sys.dt) if sys.dt else np.logspace(-3, 4, 3000)

    def f(x):
        return abs(_response(sys, x)) - level

    vals = np.abs(_response(sys, w)) - level
    below = np.flatnonzero(vals < 0)
    if below.size == 0:
        return float("inf")
    i = below[0]
    if i == 0:
        return float(w[0])
    return float(brentq(f, w[i - 1], w[i], xtol=1e-12))


def sensitivity_response(design: AxisDesign, w=None):
    """(w, |S|, |T|) of a design on a grid (rad/s).

    Parameters
    ----------
    design : AxisDesign
        The designed loop (:func:`design_axis`).
    w : array_like, optional
        Frequencies (rad/s); default :func:`frequency_grid` of the design's sample time.
    """
    w = frequency_grid(design.plant_d.dt) if w is None else np.asarray(w, float)
    S = _response(design.S, w)
    T = _response(design.T, w)
    return w, np.abs(S), np.abs(T)


def attenuation_up_to(design: AxisDesign) -> float:
    """Highest frequency (Hz) up to which |S| < 1 holds from low frequency on."""
    ts = design.S.dt

    def f(x):
        return abs(_response(design.S, x)) - 1.0

    w = frequency_grid(ts)
    vals = np.abs(_response(design.S, w)) - 1.0
    above = np.flatnonzero(vals >= 0)
    if above.size == 0:
        return math.pi / ts / (2 * math.pi)
    i = above[0]
    if i == 0:
        return 0.0
    return brentq(f, w[i - 1], w[i], xtol=1e-10) / (2 * math.pi)


def indices(design: AxisDesign) -> dict[str, float]:
    """The index table of Tables 4.1-4.3 for one axis (python-control on the discrete loop).

    Keys (units in the names): ``rise_time_s``, ``overshoot_pct``, ``settling_time_s``,
    ``bandwidth_rad_s``, ``gain_margin_db``, ``phase_margin_deg``, plus
    ``crossover_rad_s``, ``phase_crossover_rad_s``, ``attenuation_up_to_hz``,
    ``peak_sensitivity_db`` and the gains.

    ``gain_margin_db`` is python-control's single margin, the one nearest 0 dB: for a
    conditionally stable loop (the PID on an integrating plant) the lower one, negative.
    ``gain_margin_upper_db`` (the gain increase to instability; ``inf`` if none) and
    ``gain_margin_lower_db`` (the gain reduction to instability; ``-inf`` if none) give
    both.

    Parameters
    ----------
    design : AxisDesign

    Returns
    -------
    dict of str to float
    """
    T_ry = design.T_ry
    info = control.step_info(T_ry, SettlingTimeThreshold=0.02, RiseTimeLimits=(0.1, 0.9))
    gm, pm, _, wpc, wgc, _ = _stability_margins(design.L)
    gms = np.atleast_1d(np.asarray(_stability_margins(design.L, returnall=True)[0], float))
    up, lo = gms[np.isfinite(gms) & (gms > 1)], gms[np.isfinite(gms) & (gms < 1)]
    w, s_mag, _ = sensitivity_response(design)
    c = design.pid
    return {
        "rise_time_s": float(info["RiseTime"]),
        "overshoot_pct": float(info["Overshoot"]),
        "settling_time_s": float(info["SettlingTime"]),
        "bandwidth_rad_s": bandwidth(T_ry),
        "gain_margin_db": float(20 * math.log10(gm)) if np.isfinite(gm) else float("inf"),
        "gain_margin_upper_db": float(20 * np.log10(up.min())) if up.size else float("inf"),
        "gain_margin_lower_db": float(20 * np.log10(lo.max())) if lo.size else float("-inf"),
        "phase_margin_deg": float(pm),
        "crossover_rad_s": float(wgc),
        "phase_crossover_rad_s": float(wpc),
        "attenuation_up_to_hz": float(attenuation_up_to(design)),
        "peak_sensitivity_db": float(20 * math.log10(s_mag.max())),
        "kp": float(c[Pid.KP]), "ki": float(c[Pid.KI]), "kd": float(c[Pid.KD]),
        "tf_s": float(c[Pid.TF]), "setpoint_weight": float(c[Pid.B]),
        "pole_radius_rad_s": design.omega,
    }


def reference_lowpass_hz(params: ParameterSet) -> float:
    """Corner (Hz) of the first-order reference low-pass (4.2.2-4.2.3).

    Tuned so that its phase lag at ``reference_follow_hz`` (1 Hz, the top of the 0.1-1 Hz
    band the thesis wants followed with small lag) equals ``reference_lag_max_deg``:
    f_c = f_follow / tan(lag).
    """
    c = params.control
    return c.reference_follow_hz / math.tan(math.radians(c.reference_lag_max_deg))


def axis_inertia(params: ParameterSet, axis: str) -> float:
    """Mass (kg) or inertia about O (kg m^2) of the suspended body for one axis."""
    if axis == "heave":
        return params.mass
    return float(params.inertia[0, 0] if axis == "roll" else params.inertia[1, 1])


def stroke_feedback_gains(params: ParameterSet) -> tuple[float, float, float]:
    """Per-cylinder digital spring and damper (K (N/m), D (N s/m), T_f (s)), fig. 4.3.

    One PD on each cylinder's stroke. Its net roll stiffness K sum(y_i^2) puts the frame's
    roll on the digital spring at ``stroke_fb_hz`` with damping ``stroke_fb_zeta``:
    K = I_xx w^2 / sum(y_i^2), D = 2 zeta w I_xx / sum(y_i^2); the same gains act on pitch
    (K sum(x_i^2)) and heave (4 K). The D part is low-passed at ``stroke_fb_d_filter_hz``.
    The thesis chose P and D "manually by experience"; this rule is our choice.
    """
    c = params.control
    x, y = params.geometry.joints()
    w = 2 * math.pi * c.stroke_fb_hz
    ixx = axis_inertia(params, "roll")
    sy = float(np.sum(y**2))
    return (ixx * w**2 / sy, 2 * c.stroke_fb_zeta * w * ixx / sy,
            1.0 / (2 * math.pi * c.stroke_fb_d_filter_hz))


def angle_feedback_gains(params: ParameterSet, axis: str) -> tuple[float, float, float]:
    """Angular-difference feedback (K (N m/rad), D (N m s/rad), T_f (s)), fig. 4.8.

    The cabin's counterpart of the stroke feedback, routed through the allocation: the
    suspended body (with the cabin's inertia) on a torsional digital spring at
    ``stroke_fb_hz`` with damping ``stroke_fb_zeta``: K = I w^2, D = 2 zeta w I.
    """
    c = params.control
    w = 2 * math.pi * c.stroke_fb_hz
    inertia = axis_inertia(params, axis)
    return (inertia * w**2, 2 * c.stroke_fb_zeta * w * inertia,
            1.0 / (2 * math.pi * c.stroke_fb_d_filter_hz))


def centring_feedback(params: ParameterSet, axis: str, mode: str | None = None):
    """(K, D, T_f) of the centring feedback per axis in net units (N/m or N m/rad).

    ``mode="frame"``: the four stroke PDs summed (4 K heave, K sum(y^2) roll, K sum(x^2)
    pitch); ``"cabin"``: the angular-difference PD (none on heave, whose loop controls the
    relative heave itself).

    Parameters
    ----------
    params : ParameterSet
        Geometry, inertia and the centring targets of ``params.control``.
    axis : {"heave", "roll", "pitch"}
    mode : {"frame", "cabin"}, optional
        Centring strategy; default ``params.base``.
    """
    mode = params.base if mode is None else mode
    if mode == "frame":
        k, d, tf = stroke_feedback_gains(params)
        x, y = params.geometry.joints()
        arm = {"heave": 4.0, "roll": float(np.sum(y**2)), "pitch": float(np.sum(x**2))}[axis]
        return k * arm, d * arm, tf
    if axis == "heave":
        return 0.0, 0.0, angle_feedback_gains(params, "roll")[2]
    return angle_feedback_gains(params, axis)


def centring_feedback_tf(params: ParameterSet, axis: str,
                         mode: str | None = None) -> control.TransferFunction:
    """The :func:`centring_feedback` PD at the outer rate: K + D s / (T_f s + 1), backward
    Euler (as :func:`activecab.control.outer.controller_step` realises it).

    Parameters
    ----------
    params : ParameterSet
    axis : {"heave", "roll", "pitch"}
    mode : {"frame", "cabin"}, optional
        Centring strategy; default ``params.base``.
    """
    k, d, tf = centring_feedback(params, axis, mode)
    return backward_euler(np.polyadd(k * np.array([tf, 1.0]), [d, 0.0]), [tf, 1.0],
                          params.control.outer_ts)


def robustness(params: ParameterSet, design: AxisDesign, kind: str = "open_loop",
               mode: str | None = None) -> dict[str, float]:
    """Stability of the discrete loop on another plant, with the centring feedback.

    The plant is :func:`activecab.mechanics.linear.axis_plant` of ``kind`` (``"open_loop"``:
    bushings and, with the cabin, gravity's destabilising tipping stiffness, i.e. the loop
    with feedback linearisation switched off), the controller the sPID's feedback part
    plus the centring PD of :func:`centring_feedback`, both by backward Euler.

    Parameters
    ----------
    params : ParameterSet
        Plant parameters; ``params.control.outer_ts`` is the sample time.
    design : AxisDesign
        The designed loop (:func:`design_axis`): its axis and its feedback part C_y.
    kind : {"design", "with_bushings", "open_loop"}
        Plant of :func:`activecab.mechanics.linear.axis_plant` to test the loop on.
    mode : {"frame", "cabin"}, optional
        Centring strategy of :func:`centring_feedback`; default ``params.base``.

    Returns
    -------
    dict
        ``max_pole_abs`` (< 1: stable), ``gain_margin_db``, ``gain_reduction_margin_db``
        (the lower margin of a conditionally stable loop, or ``-inf``),
        ``phase_margin_deg``, ``open_loop_unstable_poles``.
    """
    ts = params.control.outer_ts
    G = axis_plant(params, design.axis, kind)
    Gd = control.c2d(G, ts, "zoh")
    K = centring_feedback_tf(params, design.axis, mode)
    ng, dg = _poly(Gd, "num"), _poly(Gd, "den")
    ny, dc = _poly(design.C_y, "num"), _poly(design.C_y, "den")
    nk, dk = _poly(K, "num"), _poly(K, "den")
    n_tot = np.polyadd(np.polymul(ny, dk), np.polymul(nk, dc))
    d_tot = np.polymul(dc, dk)
    ol_n, ol_d = np.polymul(ng, n_tot), np.polymul(dg, d_tot)
    char = np.polyadd(ol_d, ol_n)
    gms, pms, _, _, _, _ = _stability_margins(control.tf(ol_n, ol_d, ts), returnall=True)
    gms = np.asarray(gms, float)
    up = gms[gms > 1]
    lo = gms[gms < 1]
    pms = np.asarray(pms, float)
    return {
        "max_pole_abs": float(np.abs(np.roots(char)).max()),
        "gain_margin_db": float(20 * np.log10(up.min())) if up.size else float("inf"),
        "gain_reduction_margin_db": float(20 * np.log10(lo.max())) if lo.size
        else float("-inf"),
        "phase_margin_deg": float(np.abs(pms).min()) if pms.size else float("inf"),
        "open_loop_unstable_poles": int(np.sum(np.real(G.poles()) > 1e-9)),
    }


def transmissibility(params: ParameterSet, axis: str, f_hz, designs=None,
                     feedback_linearisation: bool = True, mode: str | None = None):
    """Linear prediction of upper / lower frame motion (complex) at ``f_hz`` (Hz).

    The sampled-data loop of :mod:`activecab.control.outer`, linearised at rest, evaluated
    for the fundamental of a lower-frame sine: the discrete controllers at z = exp(j w
    T_s), the zero-order hold as (1 - exp(-j w T_s)) / (j w T_s), the plant continuous
    (aliases at 1/T_s - f and up are neglected: the plant 1/s^2 suppresses them). Roll
    (pitch alike), with G_c = C_r LP + K_c and bushings k + d s:

        phi / phi_l = (Z G_c + k + d s) / (I s^2 + Z (C_y + K_c) + k + d s - k_tip)

    with k_tip = g m_cab h_cab + coeff_rod only without feedback linearisation. Heave,
    with the band-passed displacement estimate H(z) (j w)^2 z_l fed into the measurement:

        z_u / z_l = Z (C_y (1 - H (j w)^2) + K_c) / (m s^2 + Z (C_y + K_c)).

    Parameters
    ----------
    params : ParameterSet
    axis : {"heave", "roll", "pitch"}
    f_hz : float or array_like
        Frequencies (Hz).
    designs : dict, optional
        :func:`design_all` of ``params`` (computed if omitted).
    feedback_linearisation : bool
    mode : {"frame", "cabin"}, optional
        Centring strategy; default ``params.base``.

    Returns
    -------
    complex or ndarray of complex
        Upper-frame over lower-frame motion (heave m/m, angles rad/rad).
    """
    from activecab.control.discrete import chain_tf, heave_reference_filter, lowpass

    ctl = params.control
    ts = ctl.outer_ts
    des = (design_all(params) if designs is None else designs)[axis]
    w = 2 * np.pi * np.atleast_1d(np.asarray(f_hz, float))
    s = 1j * w
    z = np.exp(s * ts)
    zoh = (1 - 1 / z) / (s * ts)
    K = centring_feedback_tf(params, axis, mode)

    def ev(sys):
        return _response(sys, w)

    cy, kc = ev(des.C_y), ev(K)
    inertia = axis_inertia(params, axis)
    if axis == "heave":
        H = ev(chain_tf(heave_reference_filter(ctl.heave_hp_hz, ctl.heave_lp_hz, ts)))
        out = zoh * (cy * (1 - H * s**2) + kc) / (inertia * s**2 + zoh * (cy + kc))
    else:
        kb, db = params.bushings.of_axis(axis)
        k_tip = 0.0 if feedback_linearisation else params.environment.g * (
            params.static_moment) + (params.cabin.coeff_rod if params.cabin else 0.0)
        lp = ev(chain_tf(lowpass(reference_lowpass_hz(params), ts)))
        cr = ev(des.C_r)
        out = (zoh * (cr * lp + kc) + kb + db * s) / (
            inertia * s**2 + zoh * (cy + kc) + kb + db * s - k_tip)
    return out if np.ndim(f_hz) else complex(out[0])


def robust_pole_radius(params: ParameterSet, gains, omega_max: float) -> float:
    """Largest pole radius w <= ``omega_max`` whose sPID meets the peak-sensitivity bound
    ``control.heave_sensitivity_max_db`` on the cascade's actual heave loop.

    The loop is the sPID's feedback part C_y (backward Euler) plus the centring feedback
    K_c on :func:`lifted_plant` with the position sensor: the plant the heave loop really
    acts on, force loop and 50 Hz hold included, instead of the ideal 1/(m s^2) of eq.
    4.15. M_s = max |1/(1 + L)| grows with w near the thesis' design (the force loop's phase lag near the
    crossover): w is stepped down from ``omega_max`` by 15 % until the bound holds and
    then refined by Brent's method; the closed loop's stability is checked at the result.

    Parameters
    ----------
    params : ParameterSet
        ``control.heave_sensitivity_max_db`` is the bound (dB).
    gains : callable
        ``gains(w)`` -> PID coefficient array (:class:`activecab.control.discrete.Pid`)
        of the pole placement at radius w.
    omega_max : float
        Upper limit (rad/s): the thesis' design, which meets the bandwidth requirement.
    """
    from activecab.control.discrete import pid_poly
    from scipy.optimize import brentq

    ctl = params.control
    ts = ctl.outer_ts
    bound = 10 ** (ctl.heave_sensitivity_max_db / 20.0)
    P = lifted_plant(params)
    sens = params.sensors
    s_pos = _sensor(sens.position_bandwidth_hz if sens.enabled else math.inf, ts, "pos")
    w = np.logspace(-2, math.log10(0.999 * math.pi / ts), 3000)
    zz = np.exp(1j * w * ts)
    pr = ss_response(P, zz) * np.squeeze(s_pos(zz))
    K_c = centring_feedback_tf(params, "heave")
    kc = np.atleast_1d(np.squeeze(K_c(zz)))

    def ms(omega):
        ny, dc = pid_poly(gains(omega), "feedback")
        L = pr * (np.polyval(ny, zz) / np.polyval(dc, zz) + kc)
        return float(np.max(np.abs(1.0 / (1.0 + L))))

    omega = hi = omega_max
    if ms(hi) > bound:
        lo = hi
        while ms(lo) > bound:  # step down to the first radius that meets the bound
            hi, lo = lo, 0.85 * lo
            if lo < 0.02 * omega_max:
                raise InputError("control.heave_sensitivity_max_db",
                                 ctl.heave_sensitivity_max_db,
                                 f"a peak-sensitivity bound (dB) some heave pole radius "
                                 f"above {lo:.3g} rad/s meets on the cascade")
        omega = float(brentq(lambda x: ms(x) - bound, lo, hi, xtol=1e-6))
    ny, dc = pid_poly(gains(omega), "feedback")
    L = control.series(P, control.ss(s_pos),
                       control.ss(control.parallel(control.tf(ny, dc, ts), K_c)))
    if not np.all(np.abs(control.feedback(L, 1).poles()) < 1.0):
        raise InputError("control.heave_sensitivity_max_db", ctl.heave_sensitivity_max_db,
                         f"a bound whose heave design is stable on the cascade (at "
                         f"{omega:.3g} rad/s it is not)")
    return omega
