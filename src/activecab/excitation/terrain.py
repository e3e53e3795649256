"""Synthetic terrain: two parallel wheel tracks with random roughness and discrete obstacles.

Roughness (ISO 8608:2016, the simplified fit of its annex): each track is a stationary
Gaussian process in the distance s with the one-sided displacement PSD

    Gd(n) = Gd(n0) (n / n0)^-w,      n0 = 0.1 cycles/m,  n_min <= n <= n_max,

zero outside the band. Gd(n0) is the geometric mean of an ISO class ("A" 16e-6 m^3 to "H"
262144e-6 m^3, a factor 4 per class), the forest-track value ``Terrain.forest_gd_n0`` or an
explicit ``Terrain.gd_n0``; w is the waviness (2 in the standard's simplified form).

Coherence between the left and right tracks (a documented choice; the thesis is silent):
the right track is built from the left one's Fourier coefficients and an independent set,

    Z_R(n) = gamma(n) Z_L(n) + sqrt(1 - gamma(n)^2) Z_2(n),   gamma(n) = exp(-rho n B),

so both tracks have the same PSD Gd(n), their cross-spectrum is real (no phase shift: an
isotropic surface has none) and their magnitude-squared coherence is gamma(n)^2. B is the
track width, rho ``Terrain.coherence_decay`` (rho = 0: identical tracks, no roll input).
Long waves (hills) are common to both tracks, short ones independent: with the defaults
(B = 2.3 m, rho = 1) gamma^2 = 0.63 at 0.1 cycles/m and 0.01 at 1 cycle/m.

Synthesis is spectral (harmonic superposition): Fourier coefficients with independent
standard-normal real and imaginary parts scaled to Gd(n) dn, which gives a Gaussian process
whose expected periodogram is Gd exactly. The record is made at least 2 / n_min long, so the
longest waves of the band are present, and cut to the length asked. Its coefficients are
those of an inverse FFT of ``n_fft`` points at the step ``ds`` (the same random numbers,
drawn in the same order, as one would draw for it), but the track is not made at ``ds``
whole: the drive samples it at half a time step (0.5 mm at 1 m/s: 57.6 million samples a
track in 8 hours). :class:`Roughness` evaluates the same trigonometric polynomial

    h(s) = (1 / n_fft) sum_k X_k exp(2 pi i k s / (n_fft ds)) + c.c.,   n_min <= k / (n_fft ds) <= n_max,

in three stages, segment by segment:

1. an inverse FFT of ``n_c`` points (:data:`OVERSAMPLE` = 4: its Nyquist frequency is four
   times n_max; 2.3 million points, 37 MB for both tracks in 8 hours) gives h exactly on a
   coarse grid;
2. a fixed polyphase FIR (a Gaussian-windowed sinc, 2 x :data:`FIR_HALF` = 48 taps,
   window sigma :data:`FIR_TAU` = 3.1 samples) upsamples it by :data:`UPSAMPLE` = 8;
   the band fills 1/64 of that grid's rate;
3. a :data:`LAGRANGE_POINTS` = 10-point Lagrange polynomial interpolates that grid at the
   samples asked for.

The periodic record wraps at its ends, as the polynomial does. Against the inverse FFT at
``ds`` (the synthesis before segments, measured on the default forest track, 70 m at 0.5
mm, and on 80 m of random coefficients) the largest difference is 5e-14 of the track's
r.m.s. (the inverse FFT's own rounding is 1e-15); if ``n_c`` would not be coarser than
``n_fft`` the coarse grid is the fine one and stages 2 and 3 return its samples exactly.
Every sample depends on its index alone, so any segmentation gives the same tracks bit for
bit.

Obstacles: stones and stumps on each track, independently, as a Poisson process of the
given density per metre; heights and base lengths uniform between their limits. A stone is
a raised-cosine bump h (1 - cos(2 pi u)) / 2 over its length (u = 0..1), a stump a plateau
of height h with raised-cosine flanks of a quarter of its length each. Where obstacles
overlap the ground takes the higher one. They stand on the rough ground (added).

The first ``flat_start`` metres ramp the ground (roughness and obstacles) up from flat with
a half-cosine, so a machine can start at rest on level ground.

Every random number comes from ``numpy.random.default_rng(seed)``: the same seed gives the
same profiles bit for bit. :class:`Tracks` (from :func:`tracks`) hands out the ground of
both tracks for any range of samples (:meth:`Tracks.ground`), each obstacle evaluated on
the samples it covers; :func:`track_profiles` is all of it at once.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit

from activecab.errors import InputError
from activecab.params.schema import Terrain

__all__ = [
    "N0",
    "ISO8608_GD_N0",
    "OVERSAMPLE",
    "UPSAMPLE",
    "FIR_HALF",
    "FIR_TAU",
    "LAGRANGE_POINTS",
    "TrackProfiles",
    "Roughness",
    "Tracks",
    "tracks",
    "gd_n0_of",
    "displacement_psd",
    "coherence",
    "random_roughness",
    "obstacle_layer",
    "track_profiles",
]

N0 = 0.1
"""ISO 8608 reference spatial frequency n0 (cycles/m)."""

ISO8608_GD_N0 = {c: 16.0e-6 * 4.0**k for k, c in enumerate("ABCDEFGH")}
"""ISO 8608 Gd(n0) (m^3) at n0 = 0.1 cycles/m, the geometric mean of each class A-H."""

OVERSAMPLE = 4
"""Nyquist frequency of the coarse synthesis grid over n_max."""
UPSAMPLE = 8
"""Upsampling factor of the polyphase FIR (stage 2 of the synthesis)."""
FIR_HALF = 24
"""Half the FIR's taps."""
FIR_TAU = 3.1
"""Standard deviation of the FIR's Gaussian window (coarse samples)."""
LAGRANGE_POINTS = 10
"""Points of the Lagrange interpolation at the samples (stage 3)."""
_DRAW_CHUNK = 1 << 20  # random numbers drawn at a time


@dataclass(frozen=True)
class TrackProfiles:
    """Ground height of the left and right wheel tracks, sampled in distance.

    Attributes
    ----------
    s : ndarray, shape (N,)
        Distance along the track (m), from 0 in steps of ``ds``.
    left, right : ndarray, shape (N,)
        Ground height (m) of the left and right tracks: roughness plus obstacles.
    roughness : ndarray, shape (2, N)
        The random roughness alone (left, right), before obstacles.
    obstacles : ndarray, structured
        One row per obstacle: ``track`` (0 left, 1 right), ``kind`` (0 stone, 1 stump),
        ``s`` start (m), ``height`` (m), ``length`` (m).
    track_width : float
        Distance between the tracks (m) the coherence was made for.
    label : str
        ``"synthetic terrain forest seed 7"`` and the like.
    meta : dict
        Kind, seed, class, Gd(n0), waviness, coherence decay, obstacle counts.
    """

    s: np.ndarray
    left: np.ndarray
    right: np.ndarray
    roughness: np.ndarray
    obstacles: np.ndarray
    track_width: float
    label: str
    meta: dict = field(default_factory=dict)

    @property
    def ds(self) -> float:
        """Distance step (m)."""
        return float(self.s[1] - self.s[0])

    @property
    def length(self) -> float:
        """Length of the tracks (m)."""
        return float(self.s[-1])

    @property
    def n_samples(self) -> int:
        """Samples of each track."""
        return int(self.s.size)

    def ground(self, i0: int, i1: int) -> np.ndarray:
        """Ground height (2, i1 - i0) of the left and right tracks at samples i0 <= i < i1.

        Parameters
        ----------
        i0, i1 : int
            Sample range, within the tracks.
        """
        return np.vstack([self.left[i0:i1], self.right[i0:i1]])


_OBSTACLE_DTYPE = np.dtype([("track", "i1"), ("kind", "i1"), ("s", "f8"),
                            ("height", "f8"), ("length", "f8")])


def gd_n0_of(terrain: Terrain) -> float:
    """Gd(n0) (m^3) of a terrain: the explicit ``gd_n0`` if > 0, else its class's value."""
    if terrain.gd_n0 > 0:
        return terrain.gd_n0
    if terrain.roughness_class == "forest":
        return terrain.forest_gd_n0
    return ISO8608_GD_N0[terrain.roughness_class]


def displacement_psd(n: np.ndarray, gd_n0: float, waviness: float = 2.0,
                     n_min: float = 0.0, n_max: float = np.inf) -> np.ndarray:
    """One-sided ISO 8608 displacement PSD Gd(n) (m^3) at spatial frequencies n (cycles/m).

    Zero outside ``n_min <= n <= n_max`` and at n = 0.

    Parameters
    ----------
    n : ndarray
        Spatial frequencies (cycles/m).
    gd_n0 : float
        Gd(n0) at n0 = 0.1 cycles/m (m^3).
    waviness : float
        Exponent w.
    n_min, n_max : float
        Band of the spectrum (cycles/m).
    """
    n = np.asarray(n, dtype=float)
    out = np.zeros_like(n)
    band = (n > 0) & (n >= n_min) & (n <= n_max)
    out[band] = gd_n0 * (n[band] / N0) ** (-waviness)
    return out


def coherence(n: np.ndarray, track_width: float, decay: float) -> np.ndarray:
    """Left-right amplitude coherence gamma(n) = exp(-decay n B) (magnitude squared: gamma^2).

    Parameters
    ----------
    n : ndarray
        Spatial frequencies (cycles/m).
    track_width : float
        B (m).
    decay : float
        rho of the model.
    """
    return np.exp(-decay * np.abs(np.asarray(n, dtype=float)) * track_width)


def _fir_table() -> np.ndarray:
    """Stage 2's polyphase FIR: (UPSAMPLE, 2 FIR_HALF) Gaussian-windowed sinc weights.

    Row r interpolates at r / UPSAMPLE past a coarse sample, taps -FIR_HALF + 1 ..
    FIR_HALF.
    """
    m = np.arange(-FIR_HALF + 1, FIR_HALF + 1)
    x = m[None, :] - np.arange(UPSAMPLE)[:, None] / UPSAMPLE
    return np.ascontiguousarray(np.sinc(x) * np.exp(-0.5 * (x / FIR_TAU) ** 2))


def _lagrange_denominators() -> np.ndarray:
    """1 / prod_{k != i} (x_i - x_k) of stage 3's nodes x_i = i - (P / 2 - 1)."""
    x = np.arange(LAGRANGE_POINTS) - (LAGRANGE_POINTS // 2 - 1.0)
    return np.array([1.0 / np.prod([x[i] - x[k] for k in range(x.size) if k != i])
                     for i in range(x.size)])


@njit(cache=True)
def _resample(coarse, n_c, fir, den, j0, j1, ratio, out):
    """Stages 2 and 3 of the synthesis (module doc) at samples j0 <= j < j1 into ``out``.

    ``coarse`` (2, n_c + 2 FIR_HALF) holds the coarse grid with its first 2 FIR_HALF
    samples repeated after it (the record is periodic); sample j lies at j ``ratio`` on the
    upsampled grid (``ratio`` = n_c UPSAMPLE / n_fft).
    """
    up, taps = fir.shape[0], fir.shape[1]
    half = taps // 2
    npt = den.shape[0]
    lo = npt // 2 - 1                         # nodes q - lo .. q - lo + npt - 1
    q0 = int(np.floor(j0 * ratio)) - lo
    q1 = int(np.floor((j1 - 1) * ratio)) + npt - lo
    g = np.empty((2, q1 - q0))
    n_up = n_c * up
    for q in range(q0, q1):                   # stage 2: the upsampled grid
        qq = q % n_up
        p = qq // up
        r = qq - p * up
        if r == 0:
            g[0, q - q0] = coarse[0, p]
            g[1, q - q0] = coarse[1, p]
            continue
        b = (p - half + 1) % n_c
        a0 = 0.0
        a1 = 0.0
        for i in range(taps):
            a0 += fir[r, i] * coarse[0, b + i]
            a1 += fir[r, i] * coarse[1, b + i]
        g[0, q - q0] = a0
        g[1, q - q0] = a1
    left = np.empty(npt)
    w = np.empty(npt)
    for j in range(j0, j1):                   # stage 3: Lagrange at the samples
        u = j * ratio
        q = int(np.floor(u))
        f = u - q
        if f == 0.0:
            out[0, j - j0] = g[0, q - q0]
            out[1, j - j0] = g[1, q - q0]
            continue
        acc = 1.0                             # prod_{k < i} (f - x_k), then times the rest
        for i in range(npt):
            left[i] = acc
            acc *= f - (i - lo)
        acc = 1.0
        for i in range(npt - 1, -1, -1):
            w[i] = left[i] * acc * den[i]
            acc *= f - (i - lo)
        b = q - lo - q0
        a0 = 0.0
        a1 = 0.0
        for i in range(npt):
            a0 += w[i] * g[0, b + i]
            a1 += w[i] * g[1, b + i]
        out[0, j - j0] = a0
        out[1, j - j0] = a1
    return out


class Roughness:
    """Two coherent Gaussian roughness tracks of the ISO 8608 PSD, sample by sample.

    The spectral synthesis of the module doc, made once on a coarse grid and evaluated at
    any samples (:meth:`at`); what it holds does not grow with the samples asked for
    (2 x ``n_c`` floats: 37 MB for an 8-hour drive at 1 m/s).

    Parameters
    ----------
    length, ds : float
        Track length and distance step (m): samples 0 .. N - 1, N = length / ds + 1.
    gd_n0, waviness, n_min, n_max :
        The spectrum (see :func:`displacement_psd`); the band is clipped at the Nyquist
        frequency 1 / (2 ds).
    track_width, coherence_decay : float
        B (m) and rho of :func:`coherence`.
    rng : numpy.random.Generator
        The only source of randomness: ``4 (n_fft / 2 + 1)`` standard normals are drawn
        (real and imaginary parts of the left track's coefficients, then of the
        independent set), in this order.

    Attributes
    ----------
    n_samples : int
        N.
    n_fft : int
        Points of the record the coefficients belong to (at least N and 2 / (n_min ds)).
    n_c : int
        Points of the coarse grid (``n_fft`` itself when that is not finer).
    """

    def __init__(self, length: float, ds: float, gd_n0: float, waviness: float,
                 n_min: float, n_max: float, track_width: float, coherence_decay: float,
                 rng: np.random.Generator):
        from scipy.fft import next_fast_len

        self.ds = float(ds)
        self.n_samples = int(round(length / ds)) + 1
        n_fft = max(self.n_samples, int(np.ceil(2.0 / (n_min * ds))))
        n_fft += n_fft % 2
        self.n_fft = n_fft
        n_bins = n_fft // 2 + 1
        val = 1.0 / (n_fft * ds)                   # numpy.fft.rfftfreq's bin width
        k_lo = max(1, int(np.floor(n_min / val)) - 1)
        k_hi = min(n_bins - 1, int(np.ceil(n_max / val)) + 1)
        n = np.arange(k_lo, k_hi + 1) * val
        amp = np.sqrt(displacement_psd(n, gd_n0, waviness, n_min, n_max) * val / 4.0) * n_fft
        if k_hi == n_bins - 1:
            amp[-1] = 0.0  # no energy at the Nyquist bin (it has no imaginary part)
        z = _band_normals(rng, n_bins, k_lo, k_hi)
        x1 = amp * (z[0] + 1j * z[1])
        x2 = amp * (z[2] + 1j * z[3])
        gam = coherence(n, track_width, coherence_decay)
        xr = gam * x1 + np.sqrt(1.0 - gam**2) * x2
        band = np.flatnonzero(amp > 0)
        top = int(k_lo + band[-1]) if band.size else 1
        n_c = next_fast_len(2 * OVERSAMPLE * top, real=True)
        n_c += n_c % 2
        self.n_c = n_c = min(n_c, n_fft)
        self._coarse = np.empty((2, n_c + 2 * FIR_HALF))
        for row, x in enumerate((x1, xr)):
            spec = np.zeros(n_c // 2 + 1, dtype=complex)
            spec[k_lo:k_hi + 1] = x
            h = np.fft.irfft(spec, n_c)
            if n_c != n_fft:
                h *= n_c / n_fft
            self._coarse[row, :n_c] = h
            self._coarse[row, n_c:] = h[np.arange(2 * FIR_HALF) % n_c]  # periodic
        self._ratio = n_c * UPSAMPLE / n_fft
        self._fir = _fir_table()
        self._den = _lagrange_denominators()

    def at(self, i0: int, i1: int) -> np.ndarray:
        """The roughness (2, i1 - i0) of the left and right tracks at samples i0 <= i < i1 (m).

        Parameters
        ----------
        i0, i1 : int
            Sample range, 0 <= i0 <= i1 <= ``n_samples``.
        """
        out = np.empty((2, max(0, i1 - i0)))
        if i1 > i0:
            _resample(self._coarse, self.n_c, self._fir, self._den, int(i0), int(i1),
                      self._ratio, out)
        return out


def _band_normals(rng: np.random.Generator, n_bins: int, k_lo: int, k_hi: int) -> np.ndarray:
    """Bins k_lo..k_hi of the four rows of ``rng.standard_normal((4, n_bins))``, drawn in
    chunks (the same numbers as in one call, without holding them all)."""
    out = np.empty((4, k_hi - k_lo + 1))
    pos = 0
    total = 4 * n_bins
    while pos < total:
        chunk = rng.standard_normal(min(_DRAW_CHUNK, total - pos))
        for row in range(4):
            a = max(pos, row * n_bins + k_lo)
            b = min(pos + chunk.size, row * n_bins + k_hi + 1)
            if a < b:
                out[row, a - row * n_bins - k_lo:b - row * n_bins - k_lo] = chunk[a - pos:b - pos]
        pos += chunk.size
    return out


def random_roughness(length: float, ds: float, gd_n0: float, waviness: float,
                     n_min: float, n_max: float, track_width: float, coherence_decay: float,
                     rng: np.random.Generator) -> np.ndarray:
    """Two coherent Gaussian roughness tracks (2, N) of the ISO 8608 PSD, N = length/ds + 1.

    All samples of :class:`Roughness` at once.

    Parameters
    ----------
    length, ds : float
        Track length and distance step (m).
    gd_n0, waviness, n_min, n_max :
        The spectrum (see :func:`displacement_psd`); the band is clipped at the Nyquist
        frequency 1 / (2 ds).
    track_width, coherence_decay : float
        B (m) and rho of :func:`coherence`.
    rng : numpy.random.Generator
        The only source of randomness.
    """
    r = Roughness(length, ds, gd_n0, waviness, n_min, n_max, track_width, coherence_decay,
                  rng)
    return r.at(0, r.n_samples)


def _bump(u: np.ndarray, kind: int) -> np.ndarray:
    """Unit obstacle shape on u in [0, 1]: raised cosine (stone) or plateau (stump)."""
    if kind == 0:
        return 0.5 * (1.0 - np.cos(2.0 * np.pi * u))
    flank = 0.25
    rise = 0.5 * (1.0 - np.cos(np.pi * np.clip(u / flank, 0.0, 1.0)))
    fall = 0.5 * (1.0 - np.cos(np.pi * np.clip((1.0 - u) / flank, 0.0, 1.0)))
    return np.minimum(rise, fall)


def obstacle_layer(s: np.ndarray, obstacles: np.ndarray, track: int,
                   ds: float | None = None, first: int = 0,
                   n_total: int | None = None) -> np.ndarray:
    """Height (m) of the obstacles of one track on the grid ``s``; overlaps take the max.

    Parameters
    ----------
    s : ndarray
        Distance grid (m): samples ``first .. first + s.size - 1`` of a grid of step ``ds``
        from 0.
    obstacles : ndarray
        Obstacle table of :func:`track_profiles`.
    track : int
        0 left, 1 right.
    ds : float, optional
        The grid's step (default ``s[1] - s[0]``).
    first : int
        Index of ``s[0]`` on the grid.
    n_total : int, optional
        Samples of the whole grid (default ``first + s.size``): an obstacle covers the
        samples from floor(s_i / ds) to ceil((s_i + length_i) / ds), within it.
    """
    ds = s[1] - s[0] if ds is None else ds
    n_total = first + s.size if n_total is None else n_total
    layer = np.zeros_like(s)
    end = first + s.size
    sel = obstacles[obstacles["track"] == track]
    if sel.size:  # those that can reach into the samples (sorted by their start)
        longest = float(sel["length"].max())
        lo = np.searchsorted(sel["s"], (first - 1) * ds - longest, side="left")
        hi = np.searchsorted(sel["s"], (end + 1) * ds, side="right")
        sel = sel[lo:hi]
    for ob in sel:
        i0 = int(np.floor(ob["s"] / ds))
        i1 = min(int(np.ceil((ob["s"] + ob["length"]) / ds)) + 1, n_total)
        a, b = max(i0, first), min(i1, end)
        if a >= b:
            continue
        u = np.clip((s[a - first:b - first] - ob["s"]) / ob["length"], 0.0, 1.0)
        layer[a - first:b - first] = np.maximum(layer[a - first:b - first],
                                                ob["height"] * _bump(u, int(ob["kind"])))
    return layer


def _draw_obstacles(terrain: Terrain, start: float, length: float,
                    rng: np.random.Generator) -> np.ndarray:
    rows = []
    for track in (0, 1):
        for kind, name in ((0, "stone"), (1, "stump")):
            density = getattr(terrain, f"{name}_density")
            count = rng.poisson(density * max(length - start, 0.0))
            pos = rng.uniform(start, length, count)
            h = rng.uniform(getattr(terrain, f"{name}_height_min"),
                            getattr(terrain, f"{name}_height_max"), count)
            ln = rng.uniform(getattr(terrain, f"{name}_length_min"),
                             getattr(terrain, f"{name}_length_max"), count)
            rows += [(track, kind, p, hh, ll) for p, hh, ll in zip(pos, h, ln)]
    out = np.array(rows, dtype=_OBSTACLE_DTYPE)
    return np.sort(out, order=["s", "track"]) if out.size else out


class Tracks:
    """The two wheel tracks of a synthetic terrain, made for any range of samples.

    Made by :func:`tracks`. :meth:`ground` gives the ground of both tracks (roughness,
    flat-start ramp, obstacles) at samples i0 <= i < i1 of the grid s_i = i ds, each
    sample the same whatever range it is asked in; :meth:`profiles` is all of them
    (:class:`TrackProfiles`).

    Attributes
    ----------
    ds : float
        Distance step (m).
    n_samples : int
        Samples of each track.
    roughness : Roughness
    obstacles : ndarray, structured
        As :attr:`TrackProfiles.obstacles`.
    flat_start : float
        Length (m) of the ramp from level ground.
    track_width : float
    label : str
    meta : dict
        As :attr:`TrackProfiles.meta`.
    """

    def __init__(self, roughness: Roughness, obstacles: np.ndarray, flat_start: float,
                 track_width: float, label: str, meta: dict):
        self.roughness, self.obstacles = roughness, obstacles
        self.ds, self.n_samples = roughness.ds, roughness.n_samples
        self.flat_start = float(flat_start)
        self.track_width, self.label, self.meta = float(track_width), label, meta

    @property
    def length(self) -> float:
        """Length of the tracks (m): the last sample's distance."""
        return float((self.n_samples - 1) * self.ds)

    def segment(self, i0: int, i1: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Distance (m), roughness (2, i1 - i0) and ground (2, i1 - i0) at i0 <= i < i1.

        Parameters
        ----------
        i0, i1 : int
            Sample range, within the tracks.
        """
        s = np.arange(i0, i1) * self.ds
        rough = self.roughness.at(i0, i1)
        if self.flat_start > 0:
            on = s < self.flat_start
            if np.any(on):
                ramp = np.ones_like(s)
                ramp[on] = 0.5 * (1.0 - np.cos(np.pi * s[on] / self.flat_start))
                rough *= ramp
        ground = np.vstack([rough[t] + obstacle_layer(s, self.obstacles, t, self.ds, i0,
                                                      self.n_samples) for t in (0, 1)])
        return s, rough, ground

    def ground(self, i0: int, i1: int) -> np.ndarray:
        """Ground height (2, i1 - i0) of the left and right tracks at samples i0 <= i < i1.

        Parameters
        ----------
        i0, i1 : int
            Sample range, within the tracks.
        """
        return self.segment(i0, i1)[2]

    def profiles(self) -> TrackProfiles:
        """All samples of both tracks."""
        s, rough, ground = self.segment(0, self.n_samples)
        return TrackProfiles(s=s, left=ground[0], right=ground[1], roughness=rough,
                             obstacles=self.obstacles, track_width=self.track_width,
                             label=self.label, meta=self.meta)


def tracks(terrain: Terrain, track_width: float, length: float, ds: float, seed: int,
           flat_start: float = 8.0) -> Tracks:
    """The two wheel tracks of a synthetic terrain, to be sampled in segments.

    Parameters
    ----------
    terrain : Terrain
        Spectrum, coherence and obstacle parameters (``params.terrain``).
    track_width : float
        Distance between the tracks (m), ``params.forwarder.track_width``.
    length : float
        Length (m), > ``flat_start``.
    ds : float
        Distance step (m), > 0; at most 1 / (2 n_max) to resolve the whole band.
    seed : int
        Seed of ``numpy.random.default_rng``.
    flat_start : float
        Length (m) of the half-cosine ramp from level ground; no obstacle starts on it.

    Returns
    -------
    Tracks

    Examples
    --------
    >>> from activecab.params.schema import Terrain
    >>> t = tracks(Terrain(roughness_class="C"), 2.3, 50.0, 0.01, seed=1)
    >>> t.n_samples, t.ground(100, 110).shape
    (5001, (2, 10))
    """
    if not (isinstance(seed, (int, np.integer)) and not isinstance(seed, bool) and seed >= 0):
        raise InputError("seed", seed, "a whole number >= 0")
    if not ds > 0:
        raise InputError("ds", ds, "a distance step > 0 m")
    if not flat_start >= 0:
        raise InputError("flat_start", flat_start, "a length >= 0 m")
    if not length > flat_start + ds:
        raise InputError("length", length, f"a length > flat_start = {flat_start:g} m")
    if not track_width > 0:
        raise InputError("track_width", track_width, "a width > 0 m")
    rng = np.random.default_rng(seed)
    gd = gd_n0_of(terrain)
    n_max = min(terrain.n_max, 0.5 / ds)
    rough = Roughness(length, ds, gd, terrain.waviness, terrain.n_min, n_max, track_width,
                      terrain.coherence_decay, rng)
    end = float((rough.n_samples - 1) * ds)
    obstacles = _draw_obstacles(terrain, flat_start, end, rng)
    if terrain.gd_n0 > 0:
        name = f"Gd(n0) {terrain.gd_n0:g} m^3"
    elif terrain.roughness_class == "forest":
        name = "forest"
    else:
        name = f"class {terrain.roughness_class}"
    meta = {"kind": "synthetic", "generator": "terrain", "seed": int(seed),
            "terrain_class": terrain.roughness_class, "terrain_name": name,
            "gd_n0_m3": gd,
            "waviness": terrain.waviness, "n_min_cycles_m": terrain.n_min,
            "n_max_cycles_m": n_max, "coherence_decay": terrain.coherence_decay,
            "track_width_m": float(track_width), "length_m": end,
            "ds_m": ds, "flat_start_m": flat_start,
            "stones": int(np.sum(obstacles["kind"] == 0)) if obstacles.size else 0,
            "stumps": int(np.sum(obstacles["kind"] == 1)) if obstacles.size else 0}
    return Tracks(rough, obstacles, flat_start, track_width,
                  f"synthetic terrain {name} seed {seed}", meta)


def track_profiles(terrain: Terrain, track_width: float, length: float, ds: float,
                   seed: int, flat_start: float = 8.0) -> TrackProfiles:
    """Make the two wheel tracks of a synthetic terrain, every sample at once.

    :meth:`Tracks.profiles` of :func:`tracks`.

    Parameters
    ----------
    terrain : Terrain
        Spectrum, coherence and obstacle parameters (``params.terrain``).
    track_width : float
        Distance between the tracks (m), ``params.forwarder.track_width``.
    length : float
        Length (m), > ``flat_start``.
    ds : float
        Distance step (m), > 0; at most 1 / (2 n_max) to resolve the whole band.
    seed : int
        Seed of ``numpy.random.default_rng``.
    flat_start : float
        Length (m) of the half-cosine ramp from level ground; no obstacle starts on it.

    Returns
    -------
    TrackProfiles

    Examples
    --------
    >>> from activecab.params.schema import Terrain
    >>> p = track_profiles(Terrain(roughness_class="C"), 2.3, 50.0, 0.01, seed=1)
    >>> p.label
    'synthetic terrain class C seed 1'
    """
    return tracks(terrain, track_width, length, ds, seed, flat_start).profiles()
