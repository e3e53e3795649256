"""Every comfort number of a run from its seat accelerations arriving in chunks.

:class:`ComfortAccumulator` gives what :func:`activecab.comfort.evaluate.evaluate_seat`
gives on the whole record, holding only a few seconds of it:

- the weightings run as the same second-order sections (``scipy.signal.sosfilt``) with
  their state ``zi`` carried from chunk to chunk, started from the first sample's steady
  state as :func:`~activecab.comfort.iso2631.weight` starts them: the weighted signal is
  the same sample for sample;
- r.m.s. from the running sum of squares, VDV from the sum of fourth powers, the crest
  factor from the running peak;
- MTVV: the 1 s linear running r.m.s. (ISO 2631-1 eq. 2) over a window that reaches back
  across the chunk border (the last second of squares is carried);
- band r.m.s. of the unweighted accelerations from Welch averaging
  (:class:`~activecab.comfort.welch.WelchAccumulator`);
- A(8) and the daily VDV from the whole record (:mod:`activecab.comfort.directive`): for
  a simulated shift as long as the daily exposure the daily VDV is the record's own.

Chunk borders anywhere give the whole-record numbers to rounding (tested to 1e-9).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import signal

import activecab.comfort.directive as directive
import activecab.comfort.iso2631 as iso2631
import activecab.comfort.spectra as spectra
from activecab.comfort.evaluate import AXIS_WEIGHTING, ComfortResult
from activecab.comfort.seat import SEAT_AXES
from activecab.comfort.welch import WelchAccumulator
from activecab.errors import InputError

__all__ = ["ComfortAccumulator", "BAND_AXES"]

_ROT_K = {"roll": "rx", "pitch": "ry", "yaw": "rz"}
BAND_AXES = ("x", "y", "z", "roll", "pitch")
"""The axes whose unweighted band r.m.s. the summary holds."""
_COLUMN = {axis: SEAT_AXES.index(attr) for axis, (attr, _) in AXIS_WEIGHTING.items()}


class ComfortAccumulator:
    """Chunked ISO 2631-1 / 2002/44/EC metrics of the seat accelerations.

    Parameters
    ----------
    fs : float
        Sample rate (Hz).
    point : tuple of float
        The seat point (m, body axes), for the result's provenance.
    exposure_s : float
        Daily exposure time for A(8) and the daily VDV (s).
    method : {"matched", "bilinear"}
        Digital weighting design.
    segment_s : float
        Welch segment of the band r.m.s. (s).
    bands : sequence of (float, float)
        Bands (Hz).
    tau : float
        Integration time of the running r.m.s. behind MTVV (s).
    """

    def __init__(self, fs: float, point, exposure_s: float, method: str = "matched",
                 segment_s: float = 10.0, bands=spectra.BANDS, tau: float = 1.0):
        self.fs, self.point = float(fs), tuple(float(v) for v in point)
        self.exposure_s, self.method, self.bands = exposure_s, method, tuple(bands)
        self.axes = tuple(AXIS_WEIGHTING)
        self._sos = {a: iso2631.weighting_sos(w, self.fs, method)
                     for a, (_, w) in AXIS_WEIGHTING.items()}
        self._zi: dict | None = None
        self.n = 0
        self._sq = dict.fromkeys(self.axes, 0.0)
        self._p4 = dict.fromkeys(self.axes, 0.0)
        self._peak = dict.fromkeys(self.axes, 0.0)
        self._mtvv = dict.fromkeys(self.axes, 0.0)
        self._window = max(1, int(round(tau * self.fs)))
        self._tail = {a: np.zeros(0) for a in self.axes}
        nper = max(8, int(round(segment_s * self.fs)))
        self._welch = WelchAccumulator(self.fs, nper, len(BAND_AXES))

    def weighted(self, acc: np.ndarray) -> np.ndarray:
        """Weight the next chunk (N, 6; columns ``SEAT_AXES``) and add it to the metrics.

        Parameters
        ----------
        acc : ndarray, shape (N, 6)
            The seat accelerations of :func:`~activecab.comfort.seat.seat_accelerations`.

        Returns
        -------
        ndarray, shape (N, 6)
            The frequency-weighted accelerations (Wd, Wd, Wk, We, We, We), same columns.
        """
        acc = np.asarray(acc, dtype=float)
        out = np.empty_like(acc)
        if acc.shape[0] == 0:
            return out
        if self._zi is None:  # the steady state of the first sample, as iso2631.weight
            self._zi = {a: signal.sosfilt_zi(self._sos[a]) * acc[0, _COLUMN[a]]
                        for a in self.axes}
        for a in self.axes:
            j = _COLUMN[a]
            w, self._zi[a] = signal.sosfilt(self._sos[a], np.ascontiguousarray(acc[:, j]),
                                            zi=self._zi[a])
            out[:, j] = w
            a2 = w * w
            self._sq[a] += float(np.sum(a2))
            self._p4[a] += float(np.sum(w ** 4))
            self._peak[a] = max(self._peak[a], float(np.max(np.abs(w))))
            ext = np.concatenate([self._tail[a], a2])
            c = np.concatenate([[0.0], np.cumsum(ext)])
            idx = np.arange(self._tail[a].size + 1, ext.size + 1)
            s = c[idx] - c[np.maximum(idx - self._window, 0)]
            dt = 1.0 / self.fs
            run = np.sqrt(np.maximum(s, 0.0) * dt / (self._window * dt))
            self._mtvv[a] = max(self._mtvv[a], float(np.max(run)))
            self._tail[a] = ext[-self._window:].copy()
        self._welch.feed(acc[:, [_COLUMN[a] for a in BAND_AXES]])
        self.n += acc.shape[0]
        return out

    @property
    def duration_s(self) -> float:
        """The record so far, N / fs (s)."""
        return self.n / self.fs

    def result(self) -> ComfortResult:
        """The metrics of the record fed so far (at least 2 s of it)."""
        if self.n < 2 * self.fs:
            raise InputError("seat motion", f"{self.n / self.fs:g} s", "a record of at least "
                             "2 s (the running r.m.s. integrates over 1 s)")
        aw = {a: math.sqrt(self._sq[a] / self.n) for a in self.axes}
        vd = {a: (self._p4[a] / self.fs) ** 0.25 for a in self.axes}
        crest = {a: self._peak[a] / aw[a] if aw[a] > 0 else 0.0 for a in self.axes}
        comfort_axes = {"x": aw["x"], "y": aw["y"], "z": aw["z"],
                        **{_ROT_K[a]: aw[a] for a in _ROT_K}}
        vtv = iso2631.vibration_total_value(comfort_axes, iso2631.K_COMFORT)
        vtv_h = iso2631.vibration_total_value({a: aw[a] for a in "xyz"}, iso2631.K_HEALTH)
        duration = self.duration_s
        exp = directive.exposure({a: aw[a] for a in "xyz"}, {a: vd[a] for a in "xyz"},
                                 duration, self.exposure_s)
        f, p, _ = self._welch.result()
        bands_out: dict[str, float] = {}
        for j, axis in enumerate(BAND_AXES):
            for band, value in zip(self.bands, spectra.band_rms_of_psd(f, p[:, j],
                                                                       self.bands)):
                bands_out[spectra.band_key(axis, band)] = value
        return ComfortResult(
            duration_s=duration, fs=self.fs, seat_point=self.point, method=self.method,
            aw_x=aw["x"], aw_y=aw["y"], aw_z=aw["z"], aw_roll=aw["roll"],
            aw_pitch=aw["pitch"], aw_yaw=aw["yaw"], vtv=vtv, vtv_health=vtv_h,
            vdv_x=vd["x"], vdv_y=vd["y"], vdv_z=vd["z"], crest=crest,
            mtvv=dict(self._mtvv), exposure_s=exp.exposure_s, a8=exp.a8,
            a8_axis=exp.a8_axis, a8_verdict=exp.a8_verdict, vdv_day=exp.vdv_day,
            vdv_axis=exp.vdv_axis, vdv_verdict=exp.vdv_verdict, band_rms=bands_out)
