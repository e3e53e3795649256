"""Figures (matplotlib), each stamped with where its numbers came from."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import matplotlib

matplotlib.use("Agg")  # figures are files; never needs a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from activecab import __version__  # noqa: E402
from activecab.outputs import atomic_path  # noqa: E402

__all__ = ["stamp", "save", "valve_closed_figure", "envelope", "plot_line", "MAX_POINTS",
           "FOOTER_PT"]

#: font size of the provenance footer (points)
FOOTER_PT = 8.5

#: Points a plotted line keeps at most: a longer series is drawn as its min/max envelope
#: (:func:`envelope`); ``None`` draws every point.
MAX_POINTS: int | None = 4000


def envelope(t: np.ndarray, y: np.ndarray, max_points: int | None = None
             ) -> tuple[np.ndarray, np.ndarray]:
    """A long series reduced to at most ``max_points`` points that look the same drawn.

    The samples are cut into ``max_points // 2`` consecutive bins; each bin keeps its
    minimum and its maximum, in their order in time, at their own times. Every extreme
    of the series survives (a line drawn through them covers what the full line covers
    at a figure's resolution); a series no longer than ``max_points`` is returned as is.

    Parameters
    ----------
    t, y : ndarray
        Times and values (one-dimensional, the same length).
    max_points : int, optional
        Default :data:`MAX_POINTS`; ``None`` (with ``MAX_POINTS`` ``None``) keeps all.

    Returns
    -------
    (ndarray, ndarray)
        The times and values kept.
    """
    t, y = np.asarray(t), np.asarray(y)
    limit = MAX_POINTS if max_points is None else max_points
    if limit is None or y.size <= limit or limit < 4:
        return t, y
    bins = limit // 2
    edges = np.linspace(0, y.size, bins + 1).astype(np.int64)
    starts = edges[:-1]
    finite = np.where(np.isfinite(y), y, np.nan)
    # index of each bin's min and max (reduceat on the values, then the first match)
    lo = np.fmin.reduceat(finite, starts)
    hi = np.fmax.reduceat(finite, starts)
    which = np.repeat(np.arange(bins), np.diff(edges))
    pos = np.arange(y.size)
    big = y.size + 1
    i_lo = np.full(bins, big)
    i_hi = np.full(bins, big)
    np.minimum.at(i_lo, which[finite == lo[which]], pos[finite == lo[which]])
    np.minimum.at(i_hi, which[finite == hi[which]], pos[finite == hi[which]])
    keep = np.concatenate([i_lo, i_hi])
    keep = np.unique(keep[keep < big])
    return t[keep], y[keep]


def plot_line(ax, t: np.ndarray, y: np.ndarray, *args, **kwargs):
    """``ax.plot(t, y, ...)`` of a series reduced by :func:`envelope` when it is long.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    t, y : ndarray
        One-dimensional times and values.
    *args, **kwargs
        Passed to ``ax.plot``.

    Returns
    -------
    list of matplotlib.lines.Line2D
    """
    tt, yy = envelope(t, y)
    return ax.plot(tt, yy, *args, **kwargs)


def stamp(fig, params: str, excitation: str, model: str) -> None:
    """Write the provenance (parameter set, excitation, model, version) under a figure.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    params, excitation, model : str
        Names of the parameter set, the excitation (with its seed if synthetic) and the
        model.
    """
    fig.text(0.01, 0.005, f"params: {params} | excitation: {excitation} | model: {model} | "
             f"activecab {__version__}", fontsize=FOOTER_PT, color="0.25", ha="left",
             va="bottom",
             wrap=True)


def save(fig, path: str | Path, dpi: int = 130) -> Path:
    """Save a figure atomically and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : str or Path
        Destination; the format follows its suffix.
    dpi : int
        Resolution.
    """
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi)
    plt.close(fig)
    return Path(path)


def valve_closed_figure(results: Sequence, axis: str):
    """Upper versus lower frame, and the strokes, for valve-closed runs (cf. fig. 3.5).

    Parameters
    ----------
    results : sequence of :class:`~activecab.studies.valve_closed.ValveClosedResult`
        One per excitation frequency, all in the same axis.
    axis : {"heave", "roll", "pitch"}
    """
    from activecab.excitation.motion import AXES
    from activecab.report.styles import cylinder_style, series_style

    j = AXES.index(axis)
    scale, unit = (1e3, "mm") if axis == "heave" else (np.degrees(1.0), "deg")
    fig, axes = plt.subplots(2, len(results), figsize=(3.2 * len(results), 5.2),
                             squeeze=False, sharex="col")
    for col, res in enumerate(results):
        top, bottom = axes[0, col], axes[1, col]
        top.plot(res.t, res.lower[:, j] * scale, label="lower frame",
                 **series_style("lower frame"))
        top.plot(res.t, res.upper[:, j] * scale, lw=1.0, color="#0072B2", label="upper frame")
        top.set_title(f"{res.excitation.split(' ')[-2]} Hz: gain {res.gain[axis]:.4f}",
                      fontsize=9)
        top.set_ylabel(f"{axis} ({unit})")
        for i in range(4):
            bottom.plot(res.t, res.strokes[:, i] * 1e3, label=f"cyl {i + 1}",
                        **cylinder_style(i))
        bottom.set_xlabel("time (s)")
        bottom.set_ylabel("stroke from mid (mm)")
        if col == 0:
            top.legend(fontsize=7)
            bottom.legend(fontsize=7, ncol=2)
    fig.suptitle(f"Valve closed: the upper frame follows the lower frame ({axis})",
                 fontsize=11)
    fig.tight_layout(rect=(0, 0.03, 1, 0.97))
    first = results[0]
    stamp(fig, first.params, f"{first.excitation.rsplit(' ', 2)[0]} at "
          f"{', '.join(r.excitation.split(' ')[-2] for r in results)} Hz", first.model)
    return fig
