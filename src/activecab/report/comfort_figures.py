"""Figures of the ride comfort at the seat: the directive per axis, the weighted spectrum.

:func:`exposure_figure` draws each seat axis's daily A(8) and VDV (1.4 a_wx, 1.4 a_wy,
a_wz and the same of the VDV, scaled to the daily exposure:
:func:`activecab.comfort.directive.per_axis`) per run, against the directive's action
and limit values; :func:`third_octave_figure` the seat's frequency-weighted accelerations
(Wd on x and y, Wk on z) in one-third-octave bands
(:func:`activecab.comfort.spectra.third_octave_bands`), where the r.m.s. comes from.
"""

from __future__ import annotations

import numpy as np

from activecab.comfort import directive, spectra
from activecab.comfort.evaluate import ComfortResult
from activecab.report.figures import plt, stamp
from activecab.report.styles import LIMIT, REFERENCE, series_style

__all__ = ["exposure_figure", "third_octave_figure"]

_AXES = ("x", "y", "z")


def exposure_figure(results: dict[str, ComfortResult], provenance: tuple[str, str, str]):
    """Each seat axis's daily A(8) and VDV per run, against the action and limit values.

    Parameters
    ----------
    results : dict of str to ComfortResult
        The runs' comfort, by name.
    provenance : (str, str, str)
        Parameter set, excitation and model, for the footer
        (:func:`activecab.report.figures.stamp`).
    """
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.9))
    names = list(results)
    width = 0.8 / max(len(names), 1)
    x = np.arange(len(_AXES))
    for k, name in enumerate(names):
        r = results[name]
        each = directive.per_axis({"x": r.aw_x, "y": r.aw_y, "z": r.aw_z},
                                  {"x": r.vdv_x, "y": r.vdv_y, "z": r.vdv_z},
                                  r.duration_s, r.exposure_s)
        style = series_style(name, k)
        for panel, j in ((axes[0], 0), (axes[1], 1)):
            panel.bar(x + (k - (len(names) - 1) / 2) * width, [each[a][j] for a in _AXES],
                      width * 0.9, color=style["color"], edgecolor="black", lw=0.5,
                      hatch=("", "//", "..", "xx", "\\\\")[k % 5], label=name)
    hours = next(iter(results.values())).exposure_s / 3600.0 if results else 8.0
    for ax, action, limit, unit, what, q in (
            (axes[0], directive.ACTION_A8, directive.LIMIT_A8, "m/s^2", "A(8)", "a_w"),
            (axes[1], directive.ACTION_VDV, directive.LIMIT_VDV, "m/s^1.75", "daily VDV",
             "VDV_")):
        ax.axhline(action, label=f"action value {action:g} {unit}", **REFERENCE)
        ax.axhline(limit, label=f"limit value {limit:g} {unit}", **LIMIT)
        sub = "" if q == "VDV_" else ","
        ax.set_xticks(x, [f"x (1.4 {q}{sub}x)", f"y (1.4 {q}{sub}y)", f"z ({q}{sub}z)"])
        ax.set_ylabel(f"{what} per axis, {hours:g} h a day ({unit})")
        ax.set_title(what, fontsize=9)
    axes[0].legend(fontsize=8)
    axes[1].legend(fontsize=8)
    fig.suptitle("The directive per seat axis: the largest bar of a run is its A(8) "
                 "(left) or its daily VDV (right)")
    fig.tight_layout(rect=(0, 0.05, 1, 0.95))
    stamp(fig, *provenance)
    return fig


def third_octave_figure(weighted: dict[str, dict[str, np.ndarray]], fs: float,
                        provenance: tuple[str, str, str], segment_s: float = 10.0,
                        f_lo: float = 0.5, f_hi: float = 80.0):
    """The seat's frequency-weighted accelerations in one-third-octave bands, per axis.

    Parameters
    ----------
    weighted : dict of str to dict of str to ndarray
        Per run, the weighted seat accelerations ``{"x": ..., "y": ..., "z": ...}``
        (m/s^2; Wd, Wd, Wk), uniformly sampled at ``fs``.
    fs : float
        Sample rate (Hz).
    provenance : (str, str, str)
        Parameter set, excitation and model, for the footer.
    segment_s : float
        Welch segment (s): the lowest bands hold a few bins only.
    f_lo, f_hi : float
        Lowest and highest mid-band frequency (Hz), capped below the Nyquist frequency.
    """
    centres, bands = spectra.third_octave_bands(f_lo, min(f_hi, fs / 2 / 10 ** 0.05))
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.9), sharey=True)
    top = 0.0
    for k, (name, series) in enumerate(weighted.items()):
        style = series_style(name, k)
        for j, axis in enumerate(_AXES):
            x = np.asarray(series[axis])
            rms = np.array(spectra.band_rms(x, fs, bands, min(segment_s, x.size / fs)))
            top = max(top, float(rms.max()))
            axes[j].step(centres, rms, where="mid", label=name, **style)
            axes[j].plot(centres, rms, ls="none", marker="o", ms=2.5, color=style["color"])
    for j, (axis, weighting) in enumerate(zip(_AXES, ("Wd", "Wd", "Wk"))):
        ax = axes[j]
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(f"{axis} ({weighting})", fontsize=9)
        ax.set_xlabel("one-third-octave mid-band frequency (Hz)")
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel("weighted r.m.s. per band (m/s^2)")
    if top > 0:
        axes[0].set_ylim(top / 1e4, top * 2)
    axes[0].legend(fontsize=8)
    fig.suptitle("Seat accelerations, frequency-weighted (ISO 2631-1), in one-third-octave "
                 "bands: the bands add up in power to a_w")
    fig.tight_layout(rect=(0, 0.05, 1, 0.95))
    stamp(fig, *provenance)
    return fig
