"""What the report of a run draws, gathered as the log comes: a bounded digest of it.

:class:`RunDigest` keeps, whatever the duration,

- ``window``: the first :data:`WINDOW_S` seconds of every series (a
  :class:`~activecab.simulation.results.TimeSeries`), where the report's time plots look
  (accelerations, low-frequency components, force tracking);
- ``envelopes``: the cylinder strokes and supply flows reduced to the minimum and maximum
  of each of :data:`BINS` equal bins of the record, at their own times (what
  :func:`activecab.report.figures.envelope` draws);
- Welch spectra of the upper and lower frame's heave, roll and pitch accelerations
  (PSDs) and of their positions with the cross-spectra (the H1 transmissibility), by
  :class:`~activecab.comfort.welch.WelchAccumulator`; the lower frame's angular
  accelerations are differentiated from its rates across the chunk borders
  (``numpy.gradient``'s central differences, one row late).

:func:`digest_of` makes one from a whole in-memory run.
"""

from __future__ import annotations

import numpy as np

from activecab.comfort.spectra import Transmissibility
from activecab.comfort.welch import WelchAccumulator
from activecab.simulation.results import Series, TimeSeries
from activecab.simulation.summary import LPM, upper_motion

__all__ = ["RunDigest", "digest_of", "WINDOW_S", "BINS", "AXES"]

WINDOW_S = 45.0
BINS = 2000
AXES = ("heave", "roll", "pitch")


class _Envelope:
    """Min and max of each of ``bins`` equal bins of an ``n``-row record, columns apart."""

    def __init__(self, n: int, width: int, bins: int = BINS):
        self.edges = np.linspace(0, max(n, 1), min(bins, max(n, 1)) + 1).astype(np.int64)
        nb = self.edges.size - 1
        self.lo = np.full((nb, width), np.inf)
        self.hi = np.full((nb, width), -np.inf)
        self.t_lo = np.zeros((nb, width))
        self.t_hi = np.zeros((nb, width))
        self.i_lo = np.full((nb, width), -1, dtype=np.int64)
        self.i_hi = np.full((nb, width), -1, dtype=np.int64)

    def feed(self, i0: int, t: np.ndarray, y: np.ndarray) -> None:
        idx = i0 + np.arange(t.size)
        b = np.clip(np.searchsorted(self.edges, idx, side="right") - 1, 0, self.lo.shape[0] - 1)
        for k in np.unique(b):
            sel = np.flatnonzero(b == k)
            yk = y[sel]
            jl, jh = np.argmin(yk, axis=0), np.argmax(yk, axis=0)
            cols = np.arange(y.shape[1])
            vl, vh = yk[jl, cols], yk[jh, cols]
            better = vl < self.lo[k]
            self.lo[k, better], self.t_lo[k, better] = vl[better], t[sel[jl]][better]
            self.i_lo[k, better] = idx[sel[jl]][better]
            better = vh > self.hi[k]
            self.hi[k, better], self.t_hi[k, better] = vh[better], t[sel[jh]][better]
            self.i_hi[k, better] = idx[sel[jh]][better]

    def column(self, j: int) -> tuple[np.ndarray, np.ndarray]:
        """Times and values kept for column ``j``, in time order."""
        i = np.concatenate([self.i_lo[:, j], self.i_hi[:, j]])
        t = np.concatenate([self.t_lo[:, j], self.t_hi[:, j]])
        y = np.concatenate([self.lo[:, j], self.hi[:, j]])
        keep = i >= 0
        i, t, y = i[keep], t[keep], y[keep]
        _, first = np.unique(i, return_index=True)
        return t[first], y[first]


class RunDigest:
    """The report's view of one run, bounded in size (see the module doc).

    Parameters
    ----------
    n_rows : int
        Rows the run will log (for the envelope bins).
    segment_s : float
        Welch segment (s).
    attrs : dict, optional
        The run's provenance (set before :meth:`finish` at the latest).
    """

    def __init__(self, n_rows: int, segment_s: float = 10.0, attrs: dict | None = None):
        self.n_rows, self.segment_s = int(n_rows), float(segment_s)
        self.attrs = dict(attrs or {})
        self._window: list[TimeSeries] = []
        self._strokes = _Envelope(self.n_rows, 4)
        self._flows = _Envelope(self.n_rows, 5)
        self._flow_sum, self.n = 0.0, 0
        self._welch: WelchAccumulator | None = None
        self._pending: TimeSeries | None = None
        self._prev = None  # the last two rows' t and lower rates (the late differences)
        self.fs = None

    def feed(self, ts: TimeSeries) -> None:
        """Add the next chunk of the run's log (full rate).

        Parameters
        ----------
        ts : TimeSeries
        """
        if ts.t.size == 0:
            return
        if self.fs is None:
            if self._pending is not None:
                ts = _concat([self._pending, ts])
                self._pending = None
            if ts.t.size < 2:
                self._pending = ts
                return
            self.fs = 1.0 / float(ts.t[1] - ts.t[0])
            nper = int(max(8, round(self.segment_s * self.fs)))
            # columns: upper acc (3), lower acc (3), lower pos (3), upper pos (3)
            self._welch = WelchAccumulator(self.fs, nper, 12,
                                           pairs=[(6 + j, 9 + j) for j in range(3)])
        keep = ts.t <= WINDOW_S + 1e-9
        if keep.any():
            self._window.append(_rows(ts, keep))
        self._strokes.feed(self.n, ts.t, ts["x_cyl"])
        q = ts["q_supply"] * LPM
        total = q.sum(axis=1)
        self._flows.feed(self.n, ts.t, np.column_stack([q, total]))
        self._flow_sum += float(total.sum())
        self.n += ts.t.size
        self._spectra(ts)

    def _spectra(self, ts: TimeSeries, last: bool = False) -> None:
        pos, _, acc = upper_motion(ts)
        low_pos = np.column_stack([ts["z_l"], ts["phi_l"], ts["theta_l"]])
        rates = np.column_stack([ts["phi_l_dot"], ts["theta_l_dot"]])
        block = np.column_stack([acc, ts["z_l_ddot"], np.zeros((ts.t.size, 2)), low_pos, pos])
        if self._prev is None:  # the record's first row: numpy's one-sided difference
            t_ext, r_ext, b_ext = ts.t, rates, block
        else:
            t_ext = np.concatenate([self._prev[0], ts.t])
            r_ext = np.concatenate([self._prev[1], rates])
            b_ext = np.concatenate([self._prev[2], block])
        if t_ext.size >= 2:
            g = np.gradient(r_ext, t_ext, axis=0)
            start = 0 if self._prev is None else 1
            out = b_ext[start:-1].copy()
            out[:, 4:6] = g[start:-1]
            self._welch.feed(out)
            self._prev = (t_ext[-2:], r_ext[-2:], b_ext[-2:])
        else:
            self._prev = (t_ext, r_ext, b_ext)

    def finish(self) -> RunDigest:
        """Close the record: the last row's difference, the window joined; returns self."""
        if self._pending is not None:
            raise ValueError("a run of one logged row has no digest")
        if self._prev is not None:
            t, r, b = self._prev
            last = b[-1:].copy()
            last[:, 4:6] = (r[-1] - r[-2]) / (t[-1] - t[-2])
            self._welch.feed(last)
            self._prev = None
        self.window = _concat(self._window)
        self.window.attrs = dict(self.attrs)
        f, p, c = self._welch.result()
        self.f, self.psd_upper, self.psd_lower = f, p[:, 0:3], p[:, 3:6]
        sxx, syy = p[:, 6:9], p[:, 9:12]
        self.transmissibility = {}
        with np.errstate(divide="ignore", invalid="ignore"):
            for j, axis in enumerate(AXES):
                h = np.where(sxx[:, j] > 0, c[:, j] / sxx[:, j], 0.0)
                coh = np.where(sxx[:, j] * syy[:, j] > 0,
                               np.abs(c[:, j]) ** 2 / (sxx[:, j] * syy[:, j]), 0.0)
                self.transmissibility[axis] = Transmissibility(f=f, h=h, coherence=np.clip(
                    coh.real, 0.0, 1.0))
        self.strokes = [self._strokes.column(j) for j in range(4)]
        self.flows = [self._flows.column(j) for j in range(5)]
        self.mean_total_lpm = self._flow_sum / self.n
        return self


def _rows(ts: TimeSeries, keep: np.ndarray) -> TimeSeries:
    out = TimeSeries(ts.t[keep].copy(), attrs=ts.attrs)
    for name, s in ts.series.items():
        out.series[name] = Series(s.values[keep].copy(), s.unit, s.description)
    return out


def _concat(parts: list[TimeSeries]) -> TimeSeries:
    first = parts[0]
    out = TimeSeries(np.concatenate([p.t for p in parts]), attrs=dict(first.attrs))
    for name, s in first.series.items():
        out.series[name] = Series(np.concatenate([p.series[name].values for p in parts]),
                                  s.unit, s.description)
    return out


def digest_of(ts: TimeSeries, segment_s: float = 10.0) -> RunDigest:
    """The digest of a whole in-memory run.

    Parameters
    ----------
    ts : TimeSeries
    segment_s : float
        Welch segment (s).
    """
    d = RunDigest(ts.t.size, segment_s, ts.attrs)
    d.feed(ts)
    return d.finish()
