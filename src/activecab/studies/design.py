"""The control-design study of thesis chapter 4: tables 4.1-4.3, sensitivity, responses.

:func:`run_design` designs the three outer loops (:mod:`activecab.control.design`),
computes their index tables and robustness, and runs the closed loop on the nonlinear 3-DOF
model with ideal force actuators (:func:`activecab.control.outer.simulate`) for lower-frame
sines: 0.5, 2, 3 Hz in roll and pitch, 0.5, 2, 4 Hz in heave (figs. 4.5-4.13). It returns
data only; :mod:`activecab.cli.design` prints and draws it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import control
import numpy as np

from activecab import __version__
from activecab.control.design import (centring_feedback, design_all, indices,
                                      reference_lowpass_hz, robustness,
                                      sensitivity_response, transmissibility)
from activecab.control.heave_loop import heave_loop
from activecab.control.outer import controller_array, simulate
from activecab.excitation.signals import sine
from activecab.mechanics.frame import State
from activecab.params import provenance
from activecab.params.schema import ParameterSet

__all__ = ["FREQUENCIES_HZ", "AMPLITUDES", "SineResponse", "AxisStudy", "DesignStudy",
           "sine_amplitude", "run_design"]

FREQUENCIES_HZ = {"roll": (0.5, 2.0, 3.0), "pitch": (0.5, 2.0, 3.0), "heave": (0.5, 2.0, 4.0)}
# lower-frame sine amplitudes (m, rad): 2 deg roll, 1 deg pitch, 20 mm heave (our choice;
# the thesis' figures with its amplitudes are lost)
AMPLITUDES = {"roll": math.radians(2.0), "pitch": math.radians(1.0), "heave": 0.020}
_COLUMN = {"heave": State.Z_E, "roll": State.PHI, "pitch": State.THETA}


@dataclass(frozen=True)
class SineResponse:
    """Closed-loop response to one lower-frame sine (steady part fitted).

    ``amplitude_ratio_linear`` is the sampled-data linear prediction
    (:func:`activecab.control.design.transmissibility`) for comparison.
    """

    freq_hz: float
    amplitude_ratio: float
    amplitude_ratio_linear: float
    phase_deg: float
    stroke_used_m: float
    force_peak_n: float
    t: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    label: str


@dataclass(frozen=True)
class AxisStudy:
    """One axis: indices (Tables 4.1-4.3), loop curves, robustness, sine responses.

    ``cascade`` (heave only): the loop on the integrated cascade of
    :func:`activecab.control.heave_loop.heave_loop` (IMC force loop, 50 Hz hold,
    sensors, reference filter): ``margins`` and the linear ``transmissibility``
    |z_u / z_l| by frequency (Hz).
    """

    axis: str
    indices: dict
    robustness: dict
    centring: dict
    w: np.ndarray
    S_mag: np.ndarray
    T_mag: np.ndarray
    L_resp: np.ndarray
    f_curve: np.ndarray
    transmissibility: np.ndarray
    step_t: np.ndarray
    step_y: np.ndarray
    responses: list[SineResponse]
    cascade: dict = field(default_factory=dict)

    @property
    def amplitude_ratio(self) -> dict[str, float]:
        return {f"{r.freq_hz:g}": r.amplitude_ratio for r in self.responses}

    @property
    def stroke_used_m(self) -> dict[str, float]:
        return {f"{r.freq_hz:g}": r.stroke_used_m for r in self.responses}


@dataclass(frozen=True)
class DesignStudy:
    """The whole study, with its provenance."""

    params_name: str
    base: str
    axes: dict[str, AxisStudy]
    reference_lowpass_hz: float
    feedback_linearisation: bool
    provenance: dict = field(default_factory=dict)


def sine_amplitude(t: np.ndarray, y: np.ndarray, f: float) -> tuple[float, float]:
    """Least-squares amplitude and phase (deg) of the f-Hz component of y (with offset).

    Parameters
    ----------
    t : ndarray, shape (n,)
        Sample times (s).
    y : ndarray, shape (n,)
        Samples of the signal (any unit).
    f : float
        Frequency of the fitted sine (Hz).

    Returns
    -------
    amplitude, phase : float
        A (unit of ``y``) and phi (deg) of the fit y = A sin(2 pi f t + phi) + offset.
    """
    wt = 2 * np.pi * f * t
    M = np.column_stack([np.sin(wt), np.cos(wt), np.ones_like(t)])
    a, b, _ = np.linalg.lstsq(M, y, rcond=None)[0]
    return float(np.hypot(a, b)), float(np.degrees(np.arctan2(b, a)))


def run_design(params: ParameterSet, feedback_linearisation: bool = True,
               duration: float = 12.0, settle: float = 6.0, substeps: int = 10,
               frequencies=None, amplitudes=None) -> DesignStudy:
    """Design, tabulate and simulate the outer loops for one parameter set.

    Parameters
    ----------
    params : ParameterSet
        ``params.base`` selects the centring strategy (frame: stroke feedback; cabin:
        angular-difference feedback).
    feedback_linearisation : bool
    duration, settle : float
        Length of each sine run and the start of the fitted steady part (s).
    substeps : int
        RK4 steps of the plant per outer sample.
    frequencies, amplitudes : dict, optional
        Per axis; default :data:`FREQUENCIES_HZ` and :data:`AMPLITUDES`.
    """
    freqs = FREQUENCIES_HZ if frequencies is None else frequencies
    amps = AMPLITUDES if amplitudes is None else amplitudes
    designs = design_all(params)
    ctl = controller_array(params, feedback_linearisation, designs=designs)
    ts = params.control.outer_ts
    dt = ts / substeps / 2
    axes: dict[str, AxisStudy] = {}
    for axis, des in designs.items():
        ix = indices(des)
        w, s_mag, t_mag = sensitivity_response(des)
        L = np.asarray(des.L(np.exp(1j * w * ts)))
        n_step = int(round(2.0 / ts)) + 1
        resp = control.step_response(des.T_ry, T=np.arange(n_step) * ts)
        rob = {kind: robustness(params, des, kind) for kind in ("design", "with_bushings",
                                                                 "open_loop")}
        k, d, tf = centring_feedback(params, axis)
        centring = {"stiffness": k, "damping": d, "d_filter_s": tf,
                    "units": "N/m, N s/m (heave); N m/rad, N m s/rad (roll, pitch)",
                    "kind": "stroke feedback" if params.base == "frame"
                    else "angular-difference feedback"}
        runs = []
        for f in freqs[axis]:
            motion = sine(axis, amps[axis], f, duration, dt=dt)
            run = simulate(params, motion, ctl, substeps=substeps)
            sel = run.t >= settle
            col = _COLUMN[axis]
            lower_col = {"heave": 0, "roll": 2, "pitch": 4}[axis]
            a_u, ph_u = sine_amplitude(run.t[sel], run.x[sel, col], f)
            a_l, ph_l = sine_amplitude(run.t[sel], run.lower[sel, lower_col], f)
            lin = transmissibility(params, axis, f, designs, feedback_linearisation)
            runs.append(SineResponse(
                freq_hz=f, amplitude_ratio=a_u / a_l, amplitude_ratio_linear=abs(lin),
                phase_deg=float((ph_u - ph_l + 180.0) % 360.0 - 180.0),
                stroke_used_m=float(np.abs(run.strokes[sel]).max()),
                force_peak_n=float(np.abs(run.forces[sel]).max()),
                t=run.t, lower=run.lower[:, lower_col], upper=run.x[:, col],
                label=run.label))
        f_curve = np.logspace(-1, math.log10(0.45 / ts), 300)
        trans = transmissibility(params, axis, f_curve, designs, feedback_linearisation)
        cascade = {}
        if axis == "heave":
            loop = heave_loop(params, design=des)
            f_c = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0)
            cascade = {"margins": loop.margins(),
                       "transmissibility": {f"{f:g}": float(abs(h)) for f, h in
                                            zip(f_c, loop.transmissibility(f_c))},
                       "design_plant": params.control.heave_design_plant}
        axes[axis] = AxisStudy(axis, ix, rob, centring, w, s_mag, t_mag, L, f_curve, trans,
                               np.asarray(resp.time), np.asarray(resp.outputs).ravel(), runs,
                               cascade)
    prov = {"params": params.name, "base": params.base, "overrides": provenance(params),
            "excitation": "synthetic lower-frame sines, amplitudes "
                          + ", ".join(f"{a} {v:g} {'m' if a == 'heave' else 'rad'}"
                                      for a, v in amps.items()),
            "model": "design: k/s^2 (eqs. 4.14-4.15), ZOH, sPID by backward Euler; "
                     "responses: nonlinear 3-DOF frame model (3.15-3.36), ideal force "
                     "actuators, RK4",
            "controller": f"outer loops T_s = {ts:g} s, feedback linearisation "
                          f"{'on' if feedback_linearisation else 'off'}",
            "package": f"activecab {__version__}"}
    return DesignStudy(params.name, params.base, axes, reference_lowpass_hz(params),
                       feedback_linearisation, prov)
