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

Synthesis is spectral (harmonic superposition through one inverse FFT): Fourier coefficients
with independent standard-normal real and imaginary parts scaled to Gd(n) dn, which gives a
Gaussian process whose expected periodogram is Gd exactly. The record is made at least
2 / n_min long, so the longest waves of the band are present, and cut to the length asked.

Obstacles: stones and stumps on each track, independently, as a Poisson process of the
given density per metre; heights and base lengths uniform between their limits. A stone is
a raised-cosine bump h (1 - cos(2 pi u)) / 2 over its length (u = 0..1), a stump a plateau
of height h with raised-cosine flanks of a quarter of its length each. Where obstacles
overlap the ground takes the higher one. They stand on the rough ground (added).

The first ``flat_start`` metres ramp the ground (roughness and obstacles) up from flat with
a half-cosine, so a machine can start at rest on level ground.

Every random number comes from ``numpy.random.default_rng(seed)``: the same seed gives the
same profiles bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from activecab.errors import InputError
from activecab.params.schema import Terrain

__all__ = [
    "N0",
    "ISO8608_GD_N0",
    "TrackProfiles",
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


def random_roughness(length: float, ds: float, gd_n0: float, waviness: float,
                     n_min: float, n_max: float, track_width: float, coherence_decay: float,
                     rng: np.random.Generator) -> np.ndarray:
    """Two coherent Gaussian roughness tracks (2, N) of the ISO 8608 PSD, N = length/ds + 1.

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
    n_out = int(round(length / ds)) + 1
    n_fft = max(n_out, int(np.ceil(2.0 / (n_min * ds))))
    n_fft += n_fft % 2
    n = np.fft.rfftfreq(n_fft, ds)
    dn = n[1]
    amp = np.sqrt(displacement_psd(n, gd_n0, waviness, n_min, n_max) * dn / 4.0) * n_fft
    amp[-1] = 0.0  # no energy at the Nyquist bin (it has no imaginary part)
    z1 = rng.standard_normal((2, n.size))
    z2 = rng.standard_normal((2, n.size))
    x1 = amp * (z1[0] + 1j * z1[1])
    x2 = amp * (z2[0] + 1j * z2[1])
    gam = coherence(n, track_width, coherence_decay)
    xr = gam * x1 + np.sqrt(1.0 - gam**2) * x2
    left = np.fft.irfft(x1, n_fft)[:n_out]
    right = np.fft.irfft(xr, n_fft)[:n_out]
    return np.vstack([left, right])


def _bump(u: np.ndarray, kind: int) -> np.ndarray:
    """Unit obstacle shape on u in [0, 1]: raised cosine (stone) or plateau (stump)."""
    if kind == 0:
        return 0.5 * (1.0 - np.cos(2.0 * np.pi * u))
    flank = 0.25
    rise = 0.5 * (1.0 - np.cos(np.pi * np.clip(u / flank, 0.0, 1.0)))
    fall = 0.5 * (1.0 - np.cos(np.pi * np.clip((1.0 - u) / flank, 0.0, 1.0)))
    return np.minimum(rise, fall)


def obstacle_layer(s: np.ndarray, obstacles: np.ndarray, track: int) -> np.ndarray:
    """Height (m) of the obstacles of one track on the grid ``s``; overlaps take the max.

    Parameters
    ----------
    s : ndarray
        Distance grid (m).
    obstacles : ndarray
        Obstacle table of :func:`track_profiles`.
    track : int
        0 left, 1 right.
    """
    ds = s[1] - s[0]
    layer = np.zeros_like(s)
    for ob in obstacles[obstacles["track"] == track]:
        i0 = int(np.floor(ob["s"] / ds))
        i1 = min(int(np.ceil((ob["s"] + ob["length"]) / ds)) + 1, s.size)
        if i0 >= s.size:
            continue
        u = np.clip((s[i0:i1] - ob["s"]) / ob["length"], 0.0, 1.0)
        layer[i0:i1] = np.maximum(layer[i0:i1], ob["height"] * _bump(u, int(ob["kind"])))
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


def track_profiles(terrain: Terrain, track_width: float, length: float, ds: float,
                   seed: int, flat_start: float = 8.0) -> TrackProfiles:
    """Make the two wheel tracks of a synthetic terrain.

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
    rough = random_roughness(length, ds, gd, terrain.waviness, terrain.n_min, n_max,
                             track_width, terrain.coherence_decay, rng)
    s = np.arange(rough.shape[1]) * ds
    ramp = np.ones_like(s)
    if flat_start > 0:
        on = s < flat_start
        ramp[on] = 0.5 * (1.0 - np.cos(np.pi * s[on] / flat_start))
    rough *= ramp
    obstacles = _draw_obstacles(terrain, flat_start, float(s[-1]), rng)
    left = rough[0] + obstacle_layer(s, obstacles, 0)
    right = rough[1] + obstacle_layer(s, obstacles, 1)
    if terrain.gd_n0 > 0:
        name = f"Gd(n0) {terrain.gd_n0:g} m^3"
    elif terrain.roughness_class == "forest":
        name = "forest"
    else:
        name = f"class {terrain.roughness_class}"
    return TrackProfiles(
        s=s, left=left, right=right, roughness=rough, obstacles=obstacles,
        track_width=float(track_width), label=f"synthetic terrain {name} seed {seed}",
        meta={"kind": "synthetic", "generator": "terrain", "seed": int(seed),
              "terrain_class": terrain.roughness_class, "terrain_name": name,
              "gd_n0_m3": gd,
              "waviness": terrain.waviness, "n_min_cycles_m": terrain.n_min,
              "n_max_cycles_m": n_max, "coherence_decay": terrain.coherence_decay,
              "track_width_m": float(track_width), "length_m": float(s[-1]),
              "ds_m": ds, "flat_start_m": flat_start,
              "stones": int(np.sum(obstacles["kind"] == 0)) if obstacles.size else 0,
              "stumps": int(np.sum(obstacles["kind"] == 1)) if obstacles.size else 0})
