"""Spectra of the ride: PSDs, band-limited r.m.s., transmissibility lower-to-upper frame.

- :func:`psd`: one-sided power spectral density by Welch's method (``scipy.signal.welch``,
  Hann window, 50 % overlap, segment mean removed), in unit^2/Hz.
- :func:`band_rms`: r.m.s. in frequency bands (default 0-1, 1-3, 3-5 Hz, the bands of
  issue 5) **from the Welch PSD**: the PSD integrated over the band, each bin taken as the
  interval f_k +/- df/2 and counted with the fraction of it inside the band, so bands that
  tile the axis add up (in power) to the signal's variance. Segments of
  ``segment_s`` = 10 s give df = 0.1 Hz; the lowest band loses what is below ~df (each
  segment's mean is removed). The default segment is ``Comfort.psd_segment``.
- :func:`third_octave_bands`: the one-third-octave bands of IEC 61260-1 (base 10), for a
  band spectrum by :func:`band_rms`.
- :func:`transmissibility`: the H1 estimator H = S_xy / S_xx (``scipy.signal.csd`` and
  ``welch``; unbiased by noise on the output) with the ordinary coherence
  |S_xy|^2 / (S_xx S_yy); :func:`frame_transmissibility` per axis (heave, roll, pitch)
  from the lower frame's to the upper frame's motion.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

from activecab.errors import InputError
from activecab.params.schema import Comfort

_SEGMENT = Comfort().psd_segment

__all__ = ["BANDS", "band_key", "psd", "band_rms", "band_rms_of_psd", "third_octave_bands",
           "Transmissibility", "transmissibility", "frame_transmissibility",
           "mimo_transmissibility"]

BANDS: tuple[tuple[float, float], ...] = ((0.0, 1.0), (1.0, 3.0), (3.0, 5.0))


def band_key(axis: str, band: tuple[float, float]) -> str:
    """Key of a band value, e.g. ``band_key("z", (1, 3)) == "z_1_3hz"``.

    Parameters
    ----------
    axis : str
    band : tuple of float
        Lower and upper edge (Hz).
    """
    lo, hi = (f"{v:g}".replace(".", "p") for v in band)
    return f"{axis}_{lo}_{hi}hz"


def _nperseg(n: int, fs: float, segment_s: float) -> int:
    if not segment_s > 0:
        raise InputError("segment_s", segment_s, "a segment length > 0 (s)")
    return int(min(n, max(8, round(segment_s * fs))))


def psd(x, fs: float, segment_s: float = _SEGMENT) -> tuple[np.ndarray, np.ndarray]:
    """Welch PSD of ``x`` (unit^2/Hz) and its frequencies (Hz).

    Parameters
    ----------
    x : array_like
        Uniformly sampled signal.
    fs : float
        Sample rate (Hz).
    segment_s : float
        Welch segment length (s).
    """
    x = np.asarray(x, dtype=float)
    if x.size < 8:
        raise InputError("signal", x.size, "at least 8 samples")
    return signal.welch(x, fs=fs, window="hann", nperseg=_nperseg(x.size, fs, segment_s),
                        detrend="constant", scaling="density")


def band_rms(x, fs: float, bands=BANDS, segment_s: float = _SEGMENT) -> list[float]:
    """R.m.s. of ``x`` in each frequency band (Hz), from its Welch PSD (see module doc).

    Parameters
    ----------
    x : array_like
        Uniformly sampled signal.
    fs : float
        Sample rate (Hz).
    segment_s : float
        Welch segment length (s).
    bands : sequence of (float, float)
        Band edges (Hz).
    """
    f, p = psd(x, fs, segment_s)
    return band_rms_of_psd(f, p, bands)


def band_rms_of_psd(f: np.ndarray, p: np.ndarray, bands=BANDS) -> list[float]:
    """R.m.s. in each band from a one-sided PSD ``p`` on the uniform frequencies ``f``.

    Each bin counts as the interval f_k +/- df/2 with the fraction of it inside the band
    (see the module doc); :func:`band_rms` and the chunked comfort evaluation
    (:mod:`activecab.comfort.accumulate`) both use it.

    Parameters
    ----------
    f : ndarray
        Frequencies (Hz), uniformly spaced from 0.
    p : ndarray
        PSD (unit^2/Hz) at ``f``.
    bands : sequence of (float, float)
        Band edges (Hz).
    """
    df = f[1] - f[0]
    lo_edge = np.maximum(f - df / 2.0, 0.0)
    hi_edge = f + df / 2.0
    out = []
    for lo, hi in bands:
        if not (0.0 <= lo < hi):
            raise InputError("band", (lo, hi), "0 <= low < high (Hz)")
        overlap = np.clip(np.minimum(hi_edge, hi) - np.maximum(lo_edge, lo), 0.0, None)
        out.append(math.sqrt(float(np.sum(p * overlap))))
    return out


def third_octave_bands(f_lo: float = 0.5, f_hi: float = 80.0
                       ) -> tuple[np.ndarray, list[tuple[float, float]]]:
    """The one-third-octave bands whose exact mid-band frequencies lie in [f_lo, f_hi].

    IEC 61260-1, base 10: mid-band frequencies 1000 x 10^(n/10) Hz (0.501, 0.631, 0.794,
    1, 1.26 ... Hz, nominally 0.5, 0.63, 0.8, 1, 1.25), edges at 10^(-/+1/20) of them;
    ISO 2631-1 evaluates whole-body vibration over 0.5-80 Hz.

    Parameters
    ----------
    f_lo, f_hi : float
        Lowest and highest mid-band frequency (Hz), 0 < f_lo <= f_hi.

    Returns
    -------
    centres : ndarray
        Exact mid-band frequencies (Hz).
    bands : list of (float, float)
        Their lower and upper edges (Hz), for :func:`band_rms` or :func:`band_rms_of_psd`.
    """
    if not (0 < f_lo <= f_hi and math.isfinite(f_hi)):
        raise InputError("f_lo, f_hi", (f_lo, f_hi), "0 < f_lo <= f_hi, finite (Hz)")
    n = np.arange(math.ceil(10 * math.log10(f_lo / 1000.0) - 1e-9),
                  math.floor(10 * math.log10(f_hi / 1000.0) + 1e-9) + 1)
    centres = 1000.0 * 10.0 ** (n / 10.0)
    return centres, [(float(c * 10 ** -0.05), float(c * 10 ** 0.05)) for c in centres]


@dataclass(frozen=True)
class Transmissibility:
    """H1 transmissibility estimate from input x to output y."""

    f: np.ndarray          # Hz
    h: np.ndarray          # complex, output unit per input unit
    coherence: np.ndarray  # 0..1

    @property
    def magnitude(self) -> np.ndarray:
        return np.abs(self.h)


def transmissibility(x, y, fs: float, segment_s: float = _SEGMENT) -> Transmissibility:
    """H1 estimate S_xy / S_xx and coherence from input ``x`` to output ``y``.

    Parameters
    ----------
    x, y : array_like
        Input and output, uniformly sampled.
    fs : float
        Sample rate (Hz).
    segment_s : float
        Welch segment length (s).
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.shape != y.shape or x.ndim != 1:
        raise InputError("signals", (x.shape, y.shape), "two 1-D signals of equal length")
    nper = _nperseg(x.size, fs, segment_s)
    kw = dict(fs=fs, window="hann", nperseg=nper, detrend="constant")
    f, sxx = signal.welch(x, **kw)
    _, syy = signal.welch(y, **kw)
    _, sxy = signal.csd(x, y, **kw)  # conj(X) Y
    with np.errstate(divide="ignore", invalid="ignore"):
        h = np.where(sxx > 0, sxy / sxx, 0.0)
        coh = np.where(sxx * syy > 0, np.abs(sxy)**2 / (sxx * syy), 0.0)
    return Transmissibility(f=f, h=h, coherence=np.clip(coh.real, 0.0, 1.0))


def frame_transmissibility(lower, upper, fs: float, segment_s: float = _SEGMENT,
                           axes=("heave", "roll", "pitch")) -> dict[str, Transmissibility]:
    """Per-axis transmissibility from the lower to the upper frame.

    ``lower`` and ``upper`` are (N, 3) arrays of the same quantity (e.g. heave acceleration,
    roll and pitch angular acceleration, or positions), columns in the order of ``axes``.

    Parameters
    ----------
    lower, upper : ndarray, shape (N, 3)
        The same quantity of the lower and upper frame.
    fs : float
        Sample rate (Hz).
    segment_s : float
        Welch segment length (s).
    axes : sequence of str
        Column names.
    """
    lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    if lower.shape != upper.shape or lower.ndim != 2 or lower.shape[1] != len(axes):
        raise InputError("lower, upper", (lower.shape, upper.shape),
                         f"two (N, {len(axes)}) arrays, columns {', '.join(axes)}")
    return {ax: transmissibility(lower[:, i], upper[:, i], fs, segment_s)
            for i, ax in enumerate(axes)}


def mimo_transmissibility(lower, upper, fs: float, segment_s: float = _SEGMENT,
                          axes=("heave", "roll", "pitch")) -> dict[str, Transmissibility]:
    """Per-axis transmissibility with the three lower-frame motions as joint inputs.

    The multi-input H1 estimator (Bendat and Piersol, Random Data, ch. 7): per frequency
    H = S_yx S_xx^-1 with S_xx the 3 x 3 cross-spectral matrix of the lower frame's heave,
    roll and pitch and S_yx the cross spectra of one upper-frame axis with them; the
    direct term of each axis (upper heave over lower heave, ...) is returned, with the
    multiple coherence S_yx S_xx^-1 S_xy / S_yy of its output. Unlike the single-input
    :func:`transmissibility`, it does not credit an axis with what the other inputs drive
    (the terrain makes the lower frame's roll coherent with its heave at the wheels'
    passing frequencies).

    Parameters
    ----------
    lower, upper : ndarray, shape (N, 3)
        The same quantity of the lower and upper frame, columns in the order of ``axes``.
    fs : float
        Sample rate (Hz).
    segment_s : float
        Welch segment length (s).
    axes : sequence of str

    Returns
    -------
    dict of str to Transmissibility
        ``coherence`` is the multiple coherence of each output.
    """
    lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    k = len(axes)
    if lower.shape != upper.shape or lower.ndim != 2 or lower.shape[1] != k:
        raise InputError("lower, upper", (lower.shape, upper.shape),
                         f"two (N, {k}) arrays, columns {', '.join(axes)}")
    nper = _nperseg(lower.shape[0], fs, segment_s)
    kw = dict(fs=fs, window="hann", nperseg=nper, detrend="constant")
    f, _ = signal.welch(lower[:, 0], **kw)
    sxx = np.empty((f.size, k, k), complex)
    for i in range(k):
        for j in range(k):
            sxx[:, i, j] = signal.csd(lower[:, i], lower[:, j], **kw)[1]  # conj(X_i) X_j
    out = {}
    for a, name in enumerate(axes):
        syy = signal.welch(upper[:, a], **kw)[1]
        sxy = np.stack([signal.csd(lower[:, i], upper[:, a], **kw)[1] for i in range(k)],
                       axis=1)                                          # conj(X_i) Y
        h = np.zeros((f.size, k), complex)
        coh = np.zeros(f.size)
        for m in range(f.size):
            try:
                h[m] = np.linalg.solve(sxx[m], sxy[m])   # S_jy = sum_i S_ji h_i
            except np.linalg.LinAlgError:
                continue
            if syy[m] > 0:
                coh[m] = float(np.real(np.vdot(sxy[m], h[m]))) / syy[m]
        out[name] = Transmissibility(f=f, h=h[:, a], coherence=np.clip(coh, 0.0, 1.0))
    return out
