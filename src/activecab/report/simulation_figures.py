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
from activecab.report.styles import LIMIT, LOW_COHERENCE, REFERENCE, cylinder_style, series_style
from activecab.simulation.results import TimeSeries
from activecab.simulation.summary import lower_accelerations, lower_motion, upper_motion

__all__ = ["motion_figure", "lowpass_figure", "psd_figure", "transmissibility_figure",
           "stroke_figure", "flow_figure", "force_figure", "valve_figure", "pressure_figure",
           "MIN_COHERENCE", "SPECTRUM_DECADES"]

#: accelerations in SI, as the tables: m/s^2 for heave, rad/s^2 for roll and pitch
AXES = (("heave", "m/s^2"), ("roll", "rad/s^2"), ("pitch", "rad/s^2"))
#: below this coherence a transmissibility estimate is drawn grey (unreliable)
MIN_COHERENCE = 0.5
#: decades a spectrum's axis spans below its largest value
SPECTRUM_DECADES = 4.0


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
    for j, (name, unit) in enumerate(AXES):
        ax = axes[j]
        plot_line(ax, first.t[sel], low[sel, j], label="lower frame",
                  **series_style("lower frame"))
        for k, (ctrl, ts) in enumerate(runs.items()):
            acc = up[ctrl][2]
            plot_line(ax, ts.t[sel], acc[sel, j], label=ctrl, **series_style(ctrl, k))
        ax.set_ylabel(f"{name} acc. ({unit})")
    axes[0].legend(fontsize=8, ncol=4)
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
                  label="lower frame", **series_style("lower frame"))
        for k, (ctrl, ts) in enumerate(runs.items()):
            up = upper[ctrl][0][:, j]
            plot_line(ax, ts.t[sel], np.degrees(signal.sosfiltfilt(sos, up))[sel],
                      label=ctrl, **series_style(ctrl, k))
        ax.set_ylabel(f"{name} < {corner_hz:g} Hz (deg)")
    axes[0].legend(fontsize=8, ncol=4)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(f"Low-frequency components (below {corner_hz:g} Hz) of roll and pitch "
                 "(cf. fig. 6.3)")
    fig.tight_layout(rect=(0, 0.03, 1, 0.97))
    _stamp(fig, runs)
    return fig


def _decades(ax, values, decades: float = SPECTRUM_DECADES) -> None:
    """A log axis from the largest of ``values`` down ``decades`` decades."""
    finite = np.concatenate([np.ravel(v)[np.isfinite(np.ravel(v)) & (np.ravel(v) > 0)]
                             for v in values] or [np.array([1.0])])
    if finite.size:
        top = float(finite.max()) * 2.0
        ax.set_ylim(top / 10 ** decades, top)


def psd_figure(digests: dict, f_max: float = 10.0):
    """PSDs of the heave, roll and pitch accelerations, upper frames and lower frame.

    Each panel has its own unit ((m/s^2)^2/Hz for heave, (rad/s^2)^2/Hz for roll and
    pitch) and spans :data:`SPECTRUM_DECADES` decades below its largest value.

    Parameters
    ----------
    digests : dict of str to RunDigest
        The runs' digests (:mod:`activecab.simulation.digest`: Welch spectra of the whole
        record), by controller name, on the same excitation.
    f_max : float
        Highest frequency drawn (Hz).
    """
    first = next(iter(digests.values()))
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.9))
    for j, (name, unit) in enumerate(AXES):
        ax = axes[j]
        keep = first.f <= f_max
        drawn = [first.psd_lower[keep, j]]
        ax.semilogy(first.f[keep], first.psd_lower[keep, j], label="lower frame",
                    **series_style("lower frame"))
        for k, (ctrl, d) in enumerate(digests.items()):
            kd = d.f <= f_max
            ax.semilogy(d.f[kd], d.psd_upper[kd, j], label=ctrl, **series_style(ctrl, k))
            drawn.append(d.psd_upper[kd, j])
        for edge in (1.0, 3.0, 5.0):
            ax.axvline(edge, color="0.85", lw=0.8)
        _decades(ax, drawn)
        ax.set_xlim(0, f_max)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel(f"{name} acc. PSD (({unit})^2/Hz)", fontsize=8)
    axes[0].legend(fontsize=8)
    fig.suptitle("Acceleration spectra, upper frame against the lower frame (bands 0-1, "
                 "1-3, 3-5 Hz marked)")
    fig.tight_layout(rect=(0, 0.05, 1, 0.95))
    _stamp(fig, {c: d.window for c, d in digests.items()})
    return fig


def transmissibility_figure(digests: dict, predicted: dict | None = None,
                            min_coherence: float = MIN_COHERENCE, f_max: float = 10.0):
    """Transmissibility from the lower to the upper frame per axis, with its coherence.

    The H1 estimate of the digest (Welch cross-spectrum over the input's auto-spectrum,
    :func:`activecab.comfort.spectra.transmissibility`): drawn in each run's style where
    the coherence is at least ``min_coherence``, thin grey below it (the estimate is
    unreliable there: little input, or output driven by something else); the coherence in
    the lower row; the linear model's prediction, where given, as black lines.

    Parameters
    ----------
    digests : dict of str to RunDigest
        The runs' digests (their ``transmissibility``).
    predicted : dict, optional
        ``{label: {axis: (f_hz, magnitude)}}``, e.g. the active law's linear prediction.
    min_coherence : float
        Coherence below which the estimate is greyed.
    f_max : float
        Highest frequency drawn (Hz).
    """
    fig, axes = plt.subplots(2, 3, figsize=(11, 5.6), sharex=True,
                             gridspec_kw={"height_ratios": (3, 1.3)})
    highest = 2.0
    for k, (ctrl, d) in enumerate(digests.items()):
        tr = d.transmissibility
        style = series_style(ctrl, k)
        for j, (name, _) in enumerate(AXES):
            keep = (tr[name].f > 0.1) & (tr[name].f <= f_max)
            f, mag, coh = tr[name].f[keep], tr[name].magnitude[keep], tr[name].coherence[keep]
            axes[0, j].semilogy(f, mag, **LOW_COHERENCE)
            good = np.where(coh >= min_coherence, mag, np.nan)
            axes[0, j].semilogy(f, good, label=ctrl, **style)
            if np.isfinite(good).any():
                highest = max(highest, float(np.nanmax(good)))
            axes[1, j].plot(f, coh, label=ctrl, **style)
    for label, by_axis in (predicted or {}).items():
        for j, (name, _) in enumerate(AXES):
            if name in by_axis:
                f, mag = by_axis[name]
                axes[0, j].semilogy(f, mag, color="black", lw=1.4, ls="-", alpha=0.8,
                                    label=label)
    for j, (name, _) in enumerate(AXES):
        top, bottom = axes[0, j], axes[1, j]
        top.axhline(1.0, **REFERENCE)
        top.axvspan(1.0, 3.0, color="0.5", alpha=0.08)
        top.set_title(name, fontsize=9)
        top.set_ylim(1e-2, 1.5 * highest)
        bottom.axhline(min_coherence, **REFERENCE)
        bottom.set_ylim(0, 1.05)
        bottom.set_xlabel("frequency (Hz)")
        bottom.set_xlim(0, f_max)
    axes[0, 0].set_ylabel("|upper / lower| (1)")
    axes[1, 0].set_ylabel("coherence (1)")
    axes[0, 0].plot([], [], label=f"coherence < {min_coherence:g}", **LOW_COHERENCE)
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Transmissibility lower -> upper frame (H1 estimate; 1-3 Hz shaded)")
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
        plot_line(ax, t, (x - limit_m) * 1e3, label=f"cyl {i + 1}", **cylinder_style(i))
    for s in (-1, 1):
        ax.axhline(s * limit_m * 1e3, label="end stop" if s > 0 else None, **LIMIT)
    ax.set_ylabel("stroke from mid (mm)")
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=8, ncol=5)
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
        plot_line(axes[0], t, q, label=f"cyl {i + 1}", **cylinder_style(i))
    axes[0].set_ylabel("supply flow (l/min)")
    axes[0].legend(fontsize=8, ncol=4)
    t, total = digest.flows[4]
    mean = digest.mean_total_lpm
    plot_line(axes[1], t, total, color="black", lw=0.6, label="total")
    axes[1].axhspan(*pump_lpm, color="0.5", alpha=0.2, label="pump range")
    axes[1].axhline(mean, label=f"mean {mean:.1f} l/min", **REFERENCE)
    axes[1].set_ylabel("total supply flow (l/min)")
    axes[1].set_xlabel("time (s)")
    axes[1].legend(fontsize=8)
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
    plot_line(ax, ts.t[sel], ts["force_ref"][sel, cylinder] / 1e3, color="0.45", lw=1.8,
              ls=(0, (4, 2)), label="reference")
    plot_line(ax, ts.t[sel], ts["force"][sel, cylinder] / 1e3, color="#0072B2", lw=0.9,
              label="force")
    ax.set_ylabel(f"cylinder {cylinder + 1} force (kN)")
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=8)
    ax.set_title("Force tracking (cf. fig. 6.5)", fontsize=10)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    _stamp(fig, {"active": ts})
    return fig


def valve_figure(ts: TimeSeries, u_max: float, seconds: float = 20.0):
    """The valve commands of the four cylinders against their limits +/-U_max.

    Parameters
    ----------
    ts : TimeSeries
        The run (its first :data:`~activecab.simulation.digest.WINDOW_S` seconds will
        do); ``u_valve`` in V.
    u_max : float
        The command's limit (V), ``hydraulics.U_max``.
    seconds : float
        Length of the window drawn (s).
    """
    u = ts["u_valve"]
    sel = _window(ts.t, seconds)
    fig, ax = plt.subplots(figsize=(9, 3.6))
    for i in range(u.shape[1]):
        at = np.mean(np.abs(u[:, i]) >= u_max * (1 - 1e-6))
        plot_line(ax, ts.t[sel], u[sel, i], label=f"cyl {i + 1} (saturated {100 * at:.1f} %)",
                  **cylinder_style(i))
    for s in (-1, 1):
        ax.axhline(s * u_max, label=f"+/-U_max = {u_max:g} V" if s > 0 else None, **LIMIT)
    ax.set_ylim(-1.35 * u_max, 1.35 * u_max)
    ax.set_ylabel("valve command (V)")
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=8, ncol=3)
    ax.set_title(f"Valve commands ({ts.attrs.get('controller', '')}); saturated: the share of "
                 "the window at the limit", fontsize=10)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    _stamp(fig, {ts.attrs.get("controller", "run"): ts})
    return fig


def pressure_figure(ts: TimeSeries, supply_pa: float, tank_pa: float,
                    seconds: float = 20.0):
    """The chamber pressures of each cylinder against the supply and the tank.

    Parameters
    ----------
    ts : TimeSeries
        The run; ``p_a``, ``p_b`` in Pa (one column per cylinder).
    supply_pa, tank_pa : float
        Supply and tank pressures (Pa), ``hydraulics.P_s`` and ``hydraulics.P_t``.
    seconds : float
        Length of the window drawn (s).
    """
    sel = _window(ts.t, seconds)
    n = ts["p_a"].shape[1]
    fig, axes = plt.subplots(n, 1, figsize=(9, 1.7 * n + 1.0), sharex=True, squeeze=False)
    for i in range(n):
        ax = axes[i, 0]
        style = cylinder_style(i)
        plot_line(ax, ts.t[sel], ts["p_a"][sel, i] / 1e5, color=style["color"], lw=0.9,
                  label="chamber A")
        plot_line(ax, ts.t[sel], ts["p_b"][sel, i] / 1e5, color=style["color"], lw=0.9,
                  ls=(0, (3, 1.5)), alpha=0.7, label="chamber B")
        ax.axhline(supply_pa / 1e5, label=f"supply {supply_pa / 1e5:g} bar", **LIMIT)
        ax.axhline(tank_pa / 1e5, label=f"tank {tank_pa / 1e5:g} bar", **REFERENCE)
        ax.set_ylabel(f"cyl {i + 1} (bar)")
        ax.set_ylim(min(0.0, tank_pa / 1e5) - 5, supply_pa / 1e5 * 1.08)
    axes[0, 0].legend(fontsize=8, ncol=4, loc="upper right")
    axes[-1, 0].set_xlabel("time (s)")
    fig.suptitle(f"Chamber pressures ({ts.attrs.get('controller', '')}) between the tank and "
                 "the supply")
    fig.tight_layout(rect=(0, 0.04, 1, 0.97))
    _stamp(fig, {ts.attrs.get("controller", "run"): ts})
    return fig
