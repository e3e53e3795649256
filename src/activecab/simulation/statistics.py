"""The chapter 6 numbers of a run other than comfort, accumulated chunk by chunk.

:class:`RunStatistics` gives the ``stroke``, ``flow``, ``power``, ``force`` and ``motion``
parts of :func:`activecab.simulation.summary.summarize` from a log that arrives in chunks
(:mod:`activecab.simulation.stream`): sums, extremes and counts added up; standard
deviations merged chunk by chunk from each chunk's mean and sum of squared deviations
(Chan, Golub and LeVeque's pairwise update), so no cancellation creeps in over a long
record. The results equal the whole-record ones to rounding (tested to 1e-9).
"""

from __future__ import annotations

import numpy as np

from activecab.params.schema import ParameterSet
from activecab.simulation.results import TimeSeries
from activecab.simulation.summary import LPM, lower_motion, run_warnings, upper_motion

__all__ = ["RunStatistics", "Moments"]


class Moments:
    """Count, mean and sum of squared deviations of columns, merged chunk by chunk."""

    def __init__(self, width: int):
        self.n = 0
        self.mean = np.zeros(width)
        self.m2 = np.zeros(width)

    def add(self, x: np.ndarray) -> None:
        """Add rows ``x`` (n, width).

        Parameters
        ----------
        x : ndarray
        """
        m = x.shape[0]
        if m == 0:
            return
        mean = x.mean(axis=0)
        m2 = ((x - mean) ** 2).sum(axis=0)
        n = self.n + m
        delta = mean - self.mean
        self.mean = self.mean + delta * (m / n)
        self.m2 = self.m2 + m2 + delta ** 2 * (self.n * m / n)
        self.n = n

    @property
    def std(self) -> np.ndarray:
        """Population standard deviation (ddof 0, as ``numpy.std``)."""
        return np.sqrt(self.m2 / self.n)


class RunStatistics:
    """Strokes, flows, power, force tracking and motion of one run, chunk by chunk.

    Parameters
    ----------
    params : ParameterSet
    controller : str
        ``active``, ``passive`` or ``locked`` (force tracking only for ``active``).
    """

    def __init__(self, params: ParameterSet, controller: str):
        self.params, self.controller = params, controller
        self.mid = 0.5 * params.geometry.stroke
        self.n = 0
        self.stroke_max = np.zeros(4)
        self.stroke_sq = np.zeros(4)
        self.q_sum = np.zeros(4)
        self.q_max = np.full(4, -np.inf)
        self.total_sum = 0.0
        self.total_max = -np.inf
        self.above_pump = 0
        self.err_sq = np.zeros(4)
        self.force_peak = np.zeros(4)
        self.saturated = 0
        self.upper = Moments(3)
        self.lower = Moments(3)

    def feed(self, ts: TimeSeries) -> None:
        """Add the next chunk of the run's log.

        Parameters
        ----------
        ts : TimeSeries
            The chunk (:func:`~activecab.simulation.logged.log_series`).
        """
        if ts.t.size == 0:
            return
        h = self.params.hydraulics
        dx = ts["x_cyl"] - self.mid
        self.stroke_max = np.maximum(self.stroke_max, np.abs(dx).max(axis=0))
        self.stroke_sq += (dx ** 2).sum(axis=0)
        q = ts["q_supply"]
        total = q.sum(axis=1)
        self.q_sum += q.sum(axis=0)
        self.q_max = np.maximum(self.q_max, q.max(axis=0))
        self.total_sum += float(total.sum())
        self.total_max = max(self.total_max, float(total.max()))
        self.above_pump += int(np.count_nonzero(total > h.pump_flow_min))
        if self.controller == "active":
            err = ts["force"] - ts["force_ref"]
            self.err_sq += (err ** 2).sum(axis=0)
            self.force_peak = np.maximum(self.force_peak, np.abs(ts["force"]).max(axis=0))
            self.saturated += int(np.count_nonzero(np.abs(ts["u_valve"]) >= 0.999 * h.U_max))
        self.upper.add(upper_motion(ts)[0])
        self.lower.add(lower_motion(ts)[0])
        self.n += ts.t.size

    def summary(self) -> dict:
        """``stroke``, ``flow``, ``power``, (``force``), ``warnings`` and ``motion``, as
        :func:`~activecab.simulation.summary.summarize` nests them."""
        p, n = self.params, self.n
        out: dict = {}
        out["stroke"] = {"max_abs_mm": (self.stroke_max * 1e3).tolist(),
                         "rms_mm": (np.sqrt(self.stroke_sq / n) * 1e3).tolist(),
                         "limit_mm": self.mid * 1e3,
                         "within_limit": bool(self.stroke_max.max() < self.mid)}
        mean_total = self.total_sum / n
        out["flow"] = {"mean_total_lpm": float(mean_total * LPM),
                       "peak_total_lpm": float(self.total_max * LPM),
                       "mean_lpm": (self.q_sum / n * LPM).tolist(),
                       "peak_lpm": (self.q_max * LPM).tolist(),
                       "pump_lpm": [p.hydraulics.pump_flow_min * LPM,
                                    p.hydraulics.pump_flow_max * LPM],
                       "above_pump_fraction": float(self.above_pump / n)}
        p_s = p.hydraulics.P_s
        out["power"] = {"mean_supply_kw": float(p_s * mean_total / 1e3),
                        "peak_supply_kw": float(p_s * self.total_max / 1e3)}
        if self.controller == "active":
            out["force"] = {"rms_tracking_error_n": np.sqrt(self.err_sq / n).tolist(),
                            "peak_n": self.force_peak.tolist(),
                            "valve_saturated_fraction": float(self.saturated / (4 * n))}
        out["warnings"] = run_warnings(out, self.controller)
        up, low = self.upper.std, self.lower.std
        out["motion"] = {"rms_upper": {"heave_mm": float(up[0] * 1e3),
                                       "roll_deg": float(np.degrees(up[1])),
                                       "pitch_deg": float(np.degrees(up[2]))},
                         "rms_lower": {"heave_mm": float(low[0] * 1e3),
                                       "roll_deg": float(np.degrees(low[1])),
                                       "pitch_deg": float(np.degrees(low[2]))}}
        return out
