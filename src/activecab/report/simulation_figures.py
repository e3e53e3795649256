"""Figures of a simulation (thesis chapter 6), each stamped with its provenance.

The figures draw a run's digest (:mod:`activecab.simulation.digest`): the first 45 s of
its series for the time plots, Welch spectra of the whole record, and the strokes and
flows as binned min/max envelopes of the whole record; a time series longer than
:data:`activecab.report.figures.MAX_POINTS` (4000) points is drawn as its min/max envelope
(:func:`activecab.report.figures.plot_line`). The report of an 8-hour run costs what that
of a minute does.
"""

from __future__ import annotations

import numpy as np
from scipy import signal

from activecab.report.figures import plot_line, plt, stamp
from activecab.simulation.results import TimeSeries
from activecab.simulation.summary import lower_accelerations, lower_motion, upper_motion

__all__ = ["motion_figure", "lowpass_figure", "psd_figure", "transmissibility_figure",
           "stroke_figure", "flow_figure", "force_figure"]

COLORS = {"locked": "0.55", "passive": "C2", "active": "C0", "active (MuJoCo)": "C3"}
AXES = (("heave", "m/s^2", 1.0), ("roll", "deg/s^2", np.degrees(1.0)),
        ("pitch", "deg/s^2", np.degrees(1.0)))


def _stamp(fig, runs: dict[str, TimeSeries]) -> None:
    first = next(iter(runs.values()))
    a = first.attrs
    stamp(fig, a.get("params", "?"), a.get("excitation", "?"),
          f"{a.get('model', '?')}; controllers: {', '.join(runs)}")


def _upper(runs: dict[str, TimeSeries]) -> dict:
    """:func:`upper_motion` of each run, computed once for a figure."""
    return {ctrl: upper_motion(ts) for ctrl, ts in runs.items()}


def _window(t, seconds=20.0):
    end = min(t[-1], max(seconds, 0.0) + min(10.0, 0.25 * t[-1]))
    return (t >= end - seconds) & (t <= end)


def motion_figure(runs: dict[str, TimeSeries]):
    """Heave, roll and pitch acceleration of the upper frame against the lower frame.

    Parameters
    ----------
    runs : dict of str to TimeSeries
        The runs by controller name, on the same excitation.
    """
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    first = next(iter(runs.values()))
    sel = _window(first.t)
    low = lower_accelerations(first)
    up = _upper(runs)
    for j, (name, unit, scale) in enumerate(AXES):
        ax = axes[j]
        plot_line(ax, first.t[sel], low[sel, j] * scale, color="0.8", lw=1.6,
                  label="lower frame")
        for ctrl, ts in runs.items():
            acc = up[ctrl][2]
            plot_line(ax, ts.t[sel], acc[sel, j] * scale, color=COLORS.get(ctrl), lw=0.8,
                      label=ctrl)
        ax.set_ylabel(f"{name} acc. ({unit})")
    axes[0].legend(fontsize=7, ncol=4)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("Upper-frame (cabin) accelerations against the lower frame (cf. fig. 6.1)")
    fig.tight_layout(rect=(0, 0.03, 1, 0.97))
    _stamp(fig, runs)
    return fig


def lowpass_figure(runs: dict[str, TimeSeries], corner_hz: float = 3.0):
    """Low-frequency components of roll and pitch (fig. 6.3): a zero-phase low-pass.

    Parameters
    ----------
    runs : dict of str to TimeSeries
    corner_hz : float
        Low-pass corner (Hz); the thesis uses 3 Hz.
    """
    first = next(iter(runs.values()))
    fs = 1.0 / (first.t[1] - first.t[0])
    sos = signal.butter(4, corner_hz, fs=fs, output="sos")
    sel = _window(first.t)
    low = lower_motion(first)[0]
    upper = _upper(runs)
    fig, axes = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    for j, name in ((1, "roll"), (2, "pitch")):
        ax = axes[j - 1]
        plot_line(ax, first.t[sel], np.degrees(signal.sosfiltfilt(sos, low[:, j]))[sel],
                  color="0.7", lw=1.8, label="lower frame")
        for ctrl, ts in runs.items():
            up = upper[ctrl][0][:, j]
            plot_line(ax, ts.t[sel], np.degrees(signal.sosfiltfilt(sos, up))[sel],
                      color=COLORS.get(ctrl), lw=0.9, label=ctrl)
        ax.set_ylabel(f"{name} < {corner_hz:g} Hz (deg)")
    axes[0].legend(fontsize=7, ncol=4)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(f"Low-frequency components (below {corner_hz:g} Hz) of roll and pitch "
                 "(cf. fig. 6.3)")
    fig.tight_layout(rect=(0, 0.03, 1, 0.97))
    _stamp(fig, runs)
    return fig


def psd_figure(digests: dict):
    """PSDs of the heave, roll and pitch accelerations, upper frames and lower frame.

    Parameters
    ----------
    digests : dict of str to RunDigest
        The runs' digests (:mod:`activecab.simulation.digest`: Welch spectra of the whole
        record), by controller name, on the same excitation.
    """
    first = next(iter(digests.values()))
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.8))
    for j, (name, unit, _) in enumerate(AXES):
        ax = axes[j]
        ax.semilogy(first.f, first.psd_lower[:, j], color="0.7", lw=1.6, label="lower frame")
        for ctrl, d in digests.items():
            ax.semilogy(d.f, d.psd_upper[:, j], color=COLORS.get(ctrl), lw=0.9, label=ctrl)
        for edge in (1.0, 3.0, 5.0):
            ax.axvline(edge, color="0.85", lw=0.8)
        ax.set_xlim(0, 10)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("frequency (Hz)")
    axes[0].set_ylabel("acceleration PSD (unit^2/Hz; m/s^2, rad/s^2)")
    axes[0].legend(fontsize=7)
    fig.suptitle("Acceleration spectra (bands 0-1, 1-3, 3-5 Hz marked)")
    fig.tight_layout(rect=(0, 0.04, 1, 0.95))
    _stamp(fig, {c: d.window for c, d in digests.items()})
    return fig


def transmissibility_figure(digests: dict):
    """Transmissibility from the lower to the upper frame per axis (H1 estimate).

    Parameters
    ----------
    digests : dict of str to RunDigest
        The runs' digests (their ``transmissibility``).
    """
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.8), sharey=True)
    for ctrl, d in digests.items():
        tr = d.transmissibility
        for j, name in enumerate(("heave", "roll", "pitch")):
            ax = axes[j]
            keep = (tr[name].f > 0.1) & (tr[name].f <= 10)
            ax.semilogy(tr[name].f[keep], tr[name].magnitude[keep], color=COLORS.get(ctrl),
                        lw=0.9, label=ctrl)
            ax.set_title(name, fontsize=9)
            ax.set_xlabel("frequency (Hz)")
    for ax in axes:
        ax.axhline(1.0, color="0.6", lw=0.8)
        ax.axvspan(1.0, 3.0, color="C1", alpha=0.08)
    axes[0].set_ylabel("|upper / lower|")
    axes[0].legend(fontsize=7)
    fig.suptitle("Transmissibility lower -> upper frame (1-3 Hz shaded)")
    fig.tight_layout(rect=(0, 0.04, 1, 0.95))
    _stamp(fig, {c: d.window for c, d in digests.items()})
    return fig


def stroke_figure(digest, limit_m: float):
    """Stroke used per cylinder against the limit (fig. 6.4).

    Parameters
    ----------
    digest : RunDigest
        The run's digest (its binned min/max envelopes of the strokes).
    limit_m : float
        Half the stroke (m).
    """
    ts = digest.window
    fig, ax = plt.subplots(figsize=(9, 3.6))
    for i, (t, x) in enumerate(digest.strokes):
        plot_line(ax, t, (x - limit_m) * 1e3, lw=0.7, label=f"cyl {i + 1}")
    for s in (-1, 1):
        ax.axhline(s * limit_m * 1e3, color="C3", lw=1.0)
    ax.set_ylabel("stroke from mid (mm)")
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=7, ncol=4)
    ax.set_title(f"Stroke used ({ts.attrs.get('controller', '')}), limits +/-{limit_m * 1e3:g} mm",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    _stamp(fig, {ts.attrs.get("controller", "run"): ts})
    return fig


def flow_figure(digest, pump_lpm: tuple[float, float]):
    """Supply flow per cylinder and in total against the pump (fig. 6.6).

    Parameters
    ----------
    digest : RunDigest
        The run's digest (binned min/max envelopes of the flows, l/min, and their mean).
    pump_lpm : (float, float)
        The pump's flow range (l/min).
    """
    ts = digest.window
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    for i, (t, q) in enumerate(digest.flows[:4]):
        plot_line(axes[0], t, q, lw=0.6, label=f"cyl {i + 1}")
    axes[0].set_ylabel("supply flow (l/min)")
    axes[0].legend(fontsize=7, ncol=4)
    t, total = digest.flows[4]
    mean = digest.mean_total_lpm
    plot_line(axes[1], t, total, color="k", lw=0.6, label="total")
    axes[1].axhspan(*pump_lpm, color="C3", alpha=0.15, label="pump")
    axes[1].axhline(mean, color="C0", lw=1.0, label=f"mean {mean:.1f} l/min")
    axes[1].set_ylabel("total (l/min)")
    axes[1].set_xlabel("time (s)")
    axes[1].legend(fontsize=7)
    fig.suptitle("Flow from the supply (cf. fig. 6.6)")
    fig.tight_layout(rect=(0, 0.04, 1, 0.97))
    _stamp(fig, {"active": ts})
    return fig


def force_figure(ts: TimeSeries, cylinder: int = 0):
    """Force tracking of one cylinder (fig. 6.5).

    Parameters
    ----------
    ts : TimeSeries
    cylinder : int
        0-3.
    """
    fig, ax = plt.subplots(figsize=(9, 3.6))
    sel = _window(ts.t, 10.0)
    plot_line(ax, ts.t[sel], ts["force_ref"][sel, cylinder] / 1e3, color="0.6", lw=1.6,
              label="reference")
    plot_line(ax, ts.t[sel], ts["force"][sel, cylinder] / 1e3, color="C0", lw=0.8,
              label="force")
    ax.set_ylabel(f"cylinder {cylinder + 1} force (kN)")
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=7)
    ax.set_title("Force tracking (cf. fig. 6.5)", fontsize=10)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    _stamp(fig, {"active": ts})
    return fig
