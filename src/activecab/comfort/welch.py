"""Welch spectra accumulated over a record that arrives in chunks.

:class:`WelchAccumulator` gives what ``scipy.signal.welch`` and ``scipy.signal.csd`` give
on the whole record (Hann window, segments of ``nperseg`` samples overlapping by half,
each segment's mean removed, one-sided density, segments averaged by their mean), while
holding only the samples of the segment in progress: each segment is transformed as soon
as it is complete and its periodogram added to a running sum. The segment grid is that of
scipy (segments start at 0, nperseg/2, ...; samples after the last whole segment are not
used), so the result equals scipy's to rounding. A record shorter than ``nperseg`` is one
segment of its own length, as :func:`activecab.comfort.spectra.psd` makes it.
"""

from __future__ import annotations

import numpy as np
from scipy import signal

from activecab.errors import InputError

__all__ = ["WelchAccumulator"]


class WelchAccumulator:
    """Running Welch auto- and cross-spectra of ``channels`` signals.

    Parameters
    ----------
    fs : float
        Sample rate (Hz).
    nperseg : int
        Segment length (samples), at least 8.
    channels : int
        Number of signals fed side by side (columns of :meth:`feed`'s array).
    pairs : sequence of (int, int), optional
        Column pairs (x, y) whose cross-spectrum conj(X) Y is accumulated too.
    """

    def __init__(self, fs: float, nperseg: int, channels: int, pairs=()):
        if nperseg < 8:
            raise InputError("nperseg", nperseg, "a segment of at least 8 samples")
        self.fs, self.nperseg, self.channels = float(fs), int(nperseg), int(channels)
        self.pairs = tuple((int(a), int(b)) for a, b in pairs)
        self.step = self.nperseg - self.nperseg // 2
        self._buf = np.empty((0, self.channels))
        self._auto = np.zeros((self.nperseg // 2 + 1, self.channels))
        self._cross = np.zeros((self.nperseg // 2 + 1, len(self.pairs)), dtype=complex)
        self.segments = 0
        self.samples = 0

    def feed(self, x: np.ndarray) -> None:
        """Add the next samples, shape (n, channels).

        Parameters
        ----------
        x : ndarray
        """
        x = np.asarray(x, dtype=float).reshape(-1, self.channels)
        self.samples += x.shape[0]
        buf = np.concatenate([self._buf, x]) if self._buf.size else x
        n_seg = 0 if buf.shape[0] < self.nperseg else (
            (buf.shape[0] - self.nperseg) // self.step + 1)
        for first in range(0, n_seg, 64):  # at most 64 segments transformed at once
            self._transform(buf[first * self.step:], min(64, n_seg - first), self.nperseg)
        self._buf = buf[n_seg * self.step:].copy()

    def _transform(self, buf, n_seg, nper):
        win = signal.get_window("hann", nper)
        idx = np.arange(n_seg)[:, None] * self.step + np.arange(nper)[None, :]
        seg = buf[idx]                                   # (n_seg, nper, channels)
        seg = seg - seg.mean(axis=1, keepdims=True)
        spec = np.fft.rfft(seg * win[None, :, None], axis=1)
        self._auto += np.sum(np.abs(spec) ** 2, axis=0)
        for j, (a, b) in enumerate(self.pairs):
            self._cross[:, j] += np.sum(np.conj(spec[:, :, a]) * spec[:, :, b], axis=0)
        self.segments += n_seg

    def _scaled(self, total, nper, segments):
        win = signal.get_window("hann", nper)
        out = total / (self.fs * np.sum(win ** 2) * segments)
        if nper % 2:
            out[1:] *= 2.0
        else:
            out[1:-1] *= 2.0
        return out

    def result(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Frequencies (Hz), auto-spectra (n_f, channels) and cross-spectra (n_f, pairs).

        Densities in unit^2/Hz, as ``scipy.signal.welch`` / ``csd`` with
        ``scaling="density"``.
        """
        if self.segments:
            nper, auto, cross, k = self.nperseg, self._auto, self._cross, self.segments
        else:  # shorter than one segment: the whole record is the segment
            if self.samples < 8:
                raise InputError("signal", self.samples, "at least 8 samples")
            nper = self.samples
            acc = WelchAccumulator(self.fs, nper, self.channels, self.pairs)
            acc.feed(self._buf)
            auto, cross, k = acc._auto, acc._cross, acc.segments
        f = np.fft.rfftfreq(nper, 1.0 / self.fs)
        return f, self._scaled(auto, nper, k), self._scaled(cross, nper, k)
