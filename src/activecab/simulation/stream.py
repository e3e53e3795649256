"""A run's log consumed as it comes: summary, comfort, stored series, report digest.

:class:`RunStream` is the ``sink`` of a :class:`~activecab.simulation.cascade.Cascade`:
each segment's log rows arrive as a :class:`~activecab.simulation.results.TimeSeries`
chunk and are

- added to the run's statistics (:class:`~activecab.simulation.statistics.RunStatistics`)
  and to its comfort metrics at the seat
  (:class:`~activecab.comfort.accumulate.ComfortAccumulator`, exact chunked weighting);
- extended by the seat accelerations, raw (``seat_acc_x`` ... ``seat_acc_rz``, ISO axes)
  and frequency-weighted (``seat_acc_x_w`` ..., Wd, Wd, Wk, We, We, We), and every
  ``store_every``-th row handed to the output files (``sinks``: objects with
  ``write(chunk)``, ``close()`` and ``abort()``);
- added to the report's digest (:class:`~activecab.simulation.digest.RunDigest`).

Nothing of the record is kept beyond a chunk, a second of squares, a Welch segment, the
digest's bounded window and the files' write buffers, so memory does not grow with the
duration. :meth:`RunStream.finish` gives the run's part of ``summary.json``, the same
numbers :func:`activecab.simulation.summary.summarize` gives on the whole record (to
rounding; tested to 1e-9).
"""

from __future__ import annotations

import numpy as np

from activecab.comfort.accumulate import ComfortAccumulator
from activecab.comfort.evaluate import AXIS_WEIGHTING, ComfortResult
from activecab.comfort.seat import SEAT_AXES, seat_accelerations, seat_point
from activecab.params.schema import ParameterSet
from activecab.simulation.digest import RunDigest
from activecab.simulation.results import Series, TimeSeries
from activecab.simulation.statistics import RunStatistics
from activecab.simulation.summary import _nested, base_horizontal, upper_motion

__all__ = ["RunStream", "SEAT_SERIES"]

_WEIGHTING = {attr: w for attr, w in AXIS_WEIGHTING.values()}
_NAMES = {"x": "forward (ISO x)", "y": "left (ISO y)", "z": "up (ISO z)",
          "rx": "roll (ISO rx)", "ry": "pitch (ISO ry)", "rz": "yaw (ISO rz)"}
SEAT_SERIES = tuple(f"seat_acc_{a}" for a in SEAT_AXES) + tuple(
    f"seat_acc_{a}_w" for a in SEAT_AXES)
"""The seat's accelerations stored with a run, raw then weighted."""


def _seat_unit(axis: str) -> str:
    return "rad/s^2" if axis.startswith("r") else "m/s^2"


class RunStream:
    """Everything made from one run's log, chunk by chunk (see the module doc).

    Parameters
    ----------
    params : ParameterSet
    controller : str
        ``active``, ``passive`` or ``locked``.
    n_rows : int
        Rows the run logs (:attr:`Cascade.n_rows`).
    store_every : int
        Every how many logged rows one is stored (1: all; the stored rate is the log's
        divided by it).
    sinks : sequence
        Output files (``write(chunk)``, ``close()``, ``abort()``).
    digest : bool
        Gather the report's digest.
    """

    def __init__(self, params: ParameterSet, controller: str, n_rows: int,
                 store_every: int = 1, sinks=(), digest: bool = True):
        self.params, self.controller = params, controller
        self.n_rows, self.store_every = int(n_rows), int(store_every)
        self.sinks = list(sinks)
        self.stats = RunStatistics(params, controller)
        self.point = seat_point(params)
        self.digest = RunDigest(n_rows, params.comfort.psd_segment) if digest else None
        self.comfort: ComfortAccumulator | None = None
        self.attrs: dict = {}
        self.n = 0
        self._pending: TimeSeries | None = None

    @property
    def n_stored(self) -> int:
        """Rows the output files receive."""
        return (self.n_rows + self.store_every - 1) // self.store_every

    def feed(self, chunk: TimeSeries) -> None:
        """Consume the next rows of the log.

        Parameters
        ----------
        chunk : TimeSeries
        """
        if self.comfort is None:  # the sample rate from the first two rows
            if self._pending is not None:
                from activecab.simulation.digest import _concat
                chunk = _concat([self._pending, chunk])
                self._pending = None
            if chunk.t.size < 2:
                self._pending = chunk
                return
            c = self.params.comfort
            self.comfort = ComfortAccumulator(1.0 / float(chunk.t[1] - chunk.t[0]),
                                              tuple(self.point), c.daily_exposure,
                                              segment_s=c.psd_segment)
        self.stats.feed(chunk)
        pos, vel, acc = upper_motion(chunk)
        seat = seat_accelerations(pos, vel, acc, self.point, self.params.environment.g,
                                  base_horizontal(chunk))
        weighted = self.comfort.weighted(seat)
        if self.digest is not None:
            self.digest.feed(chunk)
        if self.sinks:
            self._store(chunk, seat, weighted)
        self.n += chunk.t.size

    def _store(self, chunk: TimeSeries, seat: np.ndarray, weighted: np.ndarray) -> None:
        m = self.store_every
        first = (-self.n) % m
        keep = slice(first, None, m)
        out = TimeSeries(chunk.t[keep], attrs=self.attrs)
        for name, s in chunk.series.items():
            out.series[name] = Series(s.values[keep], s.unit, s.description)
        for j, axis in enumerate(SEAT_AXES):
            out.series[f"seat_acc_{axis}"] = Series(
                seat[keep, j], _seat_unit(axis),
                f"seat acceleration {_NAMES[axis]}, unweighted (ISO 2631-1 seat axes)")
        for j, axis in enumerate(SEAT_AXES):
            out.series[f"seat_acc_{axis}_w"] = Series(
                weighted[keep, j], _seat_unit(axis),
                f"seat acceleration {_NAMES[axis]}, frequency-weighted "
                f"{_WEIGHTING[axis]} (ISO 2631-1)")
        for sink in self.sinks:
            sink.write(out)

    def finish(self) -> tuple[dict, ComfortResult]:
        """Close the files; the run's summary (as ``summarize``) and its comfort."""
        if self._pending is not None or self.comfort is None:
            raise ValueError("a run needs at least two logged rows")
        comfort = self.comfort.result()
        out = _nested(comfort.summary())
        out.update(self.stats.summary())
        for sink in self.sinks:
            sink.close()
        if self.digest is not None:
            self.digest.attrs = dict(self.attrs)
            self.digest.finish()
        return out, comfort

    def abort(self) -> None:
        """Discard the files (the run failed)."""
        for sink in self.sinks:
            sink.abort()
