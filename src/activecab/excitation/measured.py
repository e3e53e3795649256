"""Measured lower-frame motion from a CSV file, in the thesis' form (chapter 6).

The thesis drove its model with Skogforsk's measurements on a forwarder: heave acceleration
and roll and pitch angular velocity of the lower frame, sampled in time, "integrated to
angular displacement" (6.2). :func:`load_csv` reads such a file, checks it, resamples it
and integrates it to the :class:`~activecab.excitation.motion.LowerFrameMotion` a
simulation needs.

File format
-----------
Comma-separated text, one header line (lines starting with ``#`` before it are comments),
then one row of numbers per sample. Columns (SI units):

- ``time_s`` (s), strictly increasing;
- heave: ``heave_acc_m_s2`` (m/s^2, preferred) or ``heave_m`` (m);
- roll: ``roll_rate_rad_s`` (rad/s, preferred) or ``roll_rad`` (rad);
- pitch: ``pitch_rate_rad_s`` (rad/s, preferred) or ``pitch_rad`` (rad);
- optional, the horizontal motion of the mount
  (:data:`~activecab.excitation.motion.HORIZONTAL_AXES`): ``longitudinal_acc_m_s2``
  (m/s^2), ``lateral_acc_m_s2`` (m/s^2) and ``yaw_rate_rad_s`` (rad/s). An absent one
  leaves its axis at rest (zeros).

Signs are those of the repository (:mod:`~activecab.excitation.motion`): x backward, y to
the right, z up; positive roll lifts the right side, positive pitch the front, positive
yaw turns the front to the left (a sensor with x forward and y left, z up, gives the
longitudinal and lateral accelerations and the roll and pitch rates negated). The
horizontal accelerations are the mount's translational accelerations in the earth frame:
an accelerometer fixed to the tilting frame reads a_x - g theta and a_y + g phi (gravity
through the pitch and roll), which the import does not remove. Other columns are ignored.
A file with other names is read with ``columns``, a mapping from these names to the
file's, e.g. ``columns={"time_s": "t", "roll_rate_rad_s": "gyro_x"}`` (an optional column
named there must be in the file). Rates are taken as the rates of the roll, pitch and yaw
angles (for the few degrees of a lower frame, body rates and Euler-angle rates agree to
second order).

Checks (each refusal is one :class:`~activecab.errors.InputError` line naming the file,
the column and line, the value and what is allowed):

- a text file with a comma-separated header holding the required columns, every row with
  as many fields as the header, every field a number;
- no NaN, empty or infinite value;
- time strictly increasing; sampling rate (the median interval's inverse) between
  :data:`MIN_RATE_HZ` and :data:`MAX_RATE_HZ`; no gap: no interval longer than
  :data:`GAP_FACTOR` median intervals (missing samples are not invented);
- magnitudes (:data:`LIMITS`): |heave acceleration| <= 50 m/s^2 (5 g, gravity included
  or not), |longitudinal or lateral acceleration| <= 50 m/s^2, |roll, pitch or yaw rate|
  <= 5 rad/s (286 deg/s), |roll or pitch angle| <= 0.8 rad (46 deg: past a forwarder's
  tipping angle), |heave - its median| <= 2 m; anything larger is a unit mistake or a
  sensor fault;
- long enough: at least :data:`MIN_SAMPLES` samples and ``max(10 s, 2 / highpass_hz)``.

Intervals that vary by more than :data:`UNIFORM_TOL` (relative) of the median, but make no
gap, are taken as jitter: the file is first put on a uniform grid at its mean rate by
linear interpolation (``meta["uniformised"]``). Within the tolerance the samples are taken
as uniform at the mean rate.

Integration and drift removal
-----------------------------
Integrating measured acceleration and rates drifts: the unknown initial velocity and a
sensor bias integrate to a ramp (angle) or a parabola (heave), sensor noise to a random
walk. As the thesis integrates them (6.2; the method is not printed), we remove the mean,
integrate exactly on the cubic spline through the samples, subtract the least-squares
polynomial the unknown initial values and the bias leave (linear after one integration, quadratic after two; the
same polynomial's derivatives from the velocity and acceleration, so the three stay
consistent), and apply to every output the zero-phase high-pass

    H(f) = 1 / (1 + (f_c / f)^4)

(the squared magnitude of a second-order Butterworth high-pass, i.e. one forward and one
backward pass, so without phase shift) on its even (mirror) extension, whose ends join
without a jump. H is 1/2 at the corner f_c = ``highpass_hz`` (default 0.1 Hz), within 1e-4
of 1 above 10 f_c, and falls as (f / f_c)^4 below it: the mean (gravity, bias), the drift
and any motion slower than about f_c (a slope's static tilt, a hill's heave) are removed
from integrated quantities. The longitudinal and lateral accelerations are integrated as
the heave acceleration, the yaw rate as the roll and pitch rates (the mean of a
horizontal acceleration, e.g. gravity through a slope's tilt, goes with the drift).
Columns given as positions (``heave_m``, ``roll_rad``,
``pitch_rad``) are not high-passed (only the heave's mean is removed); their derivatives,
and the angular acceleration from a rate, are taken spectrally. f_c = 0.1 Hz lies a factor
5 below the thesis' 0.5 Hz "follow the ground" band and under ISO 2631's weighting bands,
so nothing the comfort evaluation sees is lost. Near the ends of the record (within about
1 / f_c) the integrated outputs are least certain.

Resampling to ``rate_hz``: a zero-phase eighth-order Butterworth magnitude low-pass at
0.45 of the lower of the two rates (anti-aliasing) in the same spectral step, then cubic
interpolation onto the new grid.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline

from activecab.errors import InputError
from activecab.files import MAX_CSV_BYTES, csv_rows, read_text
from activecab.excitation.motion import AXES, HORIZONTAL_AXES, LowerFrameMotion

__all__ = ["load_csv", "integrate_spectral", "DEFAULT_HEADER", "LIMITS", "MIN_RATE_HZ",
           "MAX_RATE_HZ", "GAP_FACTOR", "UNIFORM_TOL", "MIN_SAMPLES", "MIN_DURATION_S"]

DEFAULT_HEADER = ("time_s", "heave_acc_m_s2", "roll_rate_rad_s", "pitch_rate_rad_s")
"""The thesis' form: heave acceleration, roll and pitch angular velocity."""

_CHOICES = {  # axis -> (name, derivative order) in order of preference
    "heave": (("heave_acc_m_s2", 2), ("heave_m", 0)),
    "roll": (("roll_rate_rad_s", 1), ("roll_rad", 0)),
    "pitch": (("pitch_rate_rad_s", 1), ("pitch_rad", 0)),
}
_OPTIONAL = {  # horizontal axis -> (name, derivative order); absent: at rest
    "longitudinal": ("longitudinal_acc_m_s2", 2),
    "lateral": ("lateral_acc_m_s2", 2),
    "yaw": ("yaw_rate_rad_s", 1),
}
_KNOWN = ("time_s",) + tuple(name for axis in AXES for name, _ in _CHOICES[axis]) \
    + tuple(_OPTIONAL[axis][0] for axis in HORIZONTAL_AXES)

LIMITS = {"heave_acc_m_s2": (50.0, "m/s^2"), "roll_rate_rad_s": (5.0, "rad/s"),
          "pitch_rate_rad_s": (5.0, "rad/s"), "roll_rad": (0.8, "rad"),
          "pitch_rad": (0.8, "rad"), "heave_m": (2.0, "m from its median"),
          "longitudinal_acc_m_s2": (50.0, "m/s^2"), "lateral_acc_m_s2": (50.0, "m/s^2"),
          "yaw_rate_rad_s": (5.0, "rad/s")}
"""Largest magnitude accepted per column, with its unit."""

MIN_RATE_HZ = 20.0
"""Slowest sampling accepted (Hz): four samples per period at the 5 Hz top of the band."""
MAX_RATE_HZ = 100_000.0
"""Fastest sampling accepted (Hz)."""
GAP_FACTOR = 2.5
"""An interval longer than this many median intervals is a gap (refused)."""
UNIFORM_TOL = 0.01
"""Relative deviation of an interval from the median beyond which the file is resampled."""
MIN_SAMPLES = 64
"""Fewest samples accepted."""
MIN_DURATION_S = 10.0
"""Shortest record accepted (s); also at least two periods of the high-pass corner."""


def _read_table(path: Path, columns: dict[str, str] | None) -> tuple[dict, dict, list, list]:
    """Parse the file: {canonical: values}, {canonical: file column}, line numbers, ignored."""
    text = read_text(path, "CSV file", MAX_CSV_BYTES)
    reader = csv_rows(text, str(path))
    header, header_line = None, 0
    for line_num, row in reader:
        if not row or not "".join(row).strip() or row[0].lstrip().startswith("#"):
            continue
        header, header_line = [h.strip() for h in row], line_num
        break
    required = "time_s and one of heave_acc_m_s2/heave_m, roll_rate_rad_s/roll_rad, " \
               "pitch_rate_rad_s/pitch_rad (other names: map them with columns=)"
    if header is None:
        raise InputError(str(path), None, f"not a CSV file: empty; needs a header with "
                         f"{required}")
    if len(header) < 2:
        raise InputError(f"{path}: line {header_line}", header[0][:60],
                         f"not a CSV file: no comma-separated header; needs {required}")
    if len(set(header)) != len(header):
        dup = next(h for h in header if header.count(h) > 1)
        raise InputError(f"{path}: header", dup, "each column name once")
    mapping = {name: name for name in _KNOWN}
    for key, value in (columns or {}).items():
        if key not in _KNOWN:
            raise InputError("columns", key, f"a key among {', '.join(_KNOWN)}")
        mapping[key] = value
    chosen = {"time_s": mapping["time_s"]} if mapping["time_s"] in header else {}
    if not chosen:
        raise InputError(f"{path}: header", ",".join(header)[:200],
                         f"no time column {mapping['time_s']!r}; needs {required}")
    ignored = []
    for axis in AXES:
        present = [name for name, _ in _CHOICES[axis] if mapping[name] in header]
        if present:
            chosen[present[0]] = mapping[present[0]]
            ignored += [mapping[name] for name in present[1:]]
        else:
            names = " or ".join(repr(mapping[n]) for n, _ in _CHOICES[axis])
            raise InputError(f"{path}: header", ",".join(header)[:200],
                             f"no {axis} column ({names}); needs {required}")
    for axis in HORIZONTAL_AXES:
        name = _OPTIONAL[axis][0]
        if mapping[name] in header:
            chosen[name] = mapping[name]
        elif name in (columns or {}):
            raise InputError(f"{path}: header", ",".join(header)[:200],
                             f"no column {mapping[name]!r}, which columns= names as "
                             f"{name}; name a column of the file or leave {name} out")
    index = {name: header.index(col) for name, col in chosen.items()}
    data = {name: [] for name in chosen}
    lines = []
    for line_num, row in reader:
        if not row or (len(row) == 1 and not row[0].strip()):
            continue
        if len(row) != len(header):
            raise InputError(f"{path}: line {line_num}", ",".join(row)[:80],
                             f"{len(header)} comma-separated fields as in the header, "
                             f"found {len(row)}")
        for name, j in index.items():
            field = row[j].strip()
            try:
                value = float(field)
            except ValueError:
                raise InputError(f"{path}: column {chosen[name]!r} line {line_num}",
                                 field, "a number") from None
            if not np.isfinite(value):
                what = "NaN" if np.isnan(value) else "infinite"
                raise InputError(f"{path}: column {chosen[name]!r} line {line_num}",
                                 field, f"a finite number ({what} values are not allowed)")
            data[name].append(value)
        lines.append(line_num)
    return ({k: np.asarray(v) for k, v in data.items()}, chosen, lines, ignored)


def _filtered(x: np.ndarray, gain: np.ndarray) -> np.ndarray:
    """Zero-phase filter ``gain`` (on the rfft grid of 2 N) applied to the even extension."""
    ext = np.concatenate([x, x[::-1]])
    return np.fft.irfft(np.fft.rfft(ext) * gain, ext.size)[:x.size]


def _derivatives(x: np.ndarray, dt: float, gain: np.ndarray) -> np.ndarray:
    """x filtered by ``gain`` and its first two time derivatives, (3, N), spectrally.

    Before the even extension a quadratic r(t) with the end slopes of x is taken out, so
    the extension is continuously differentiable and the spectral derivatives show no
    Gibbs ripple at the ends; r, r', r'' are added back unfiltered, so ``gain`` must pass
    the low frequencies (a low-pass, or ones), not a high-pass.
    """
    n = x.size
    t = np.arange(n) * dt
    span = t[-1]
    s0 = (-3 * x[0] + 4 * x[1] - x[2]) / (2 * dt)
    s1 = (3 * x[-1] - 4 * x[-2] + x[-3]) / (2 * dt)
    r = s0 * t + (s1 - s0) * t**2 / (2 * span)
    dr = s0 + (s1 - s0) * t / span
    ddr = (s1 - s0) / span
    ext = np.concatenate([x - r, (x - r)[::-1]])
    spec = np.fft.rfft(ext) * gain
    jw = 2j * np.pi * np.fft.rfftfreq(ext.size, dt)
    out = np.empty((3, n))
    out[0] = np.fft.irfft(spec, ext.size)[:n] + r
    out[1] = np.fft.irfft(spec * jw, ext.size)[:n] + dr
    out[2] = np.fft.irfft(spec * jw**2, ext.size)[:n] + ddr
    return out


def integrate_spectral(x: np.ndarray, fs: float, order_in: int, highpass_hz: float | None,
                       lowpass_hz: float | None = None) -> np.ndarray:
    """Position, velocity and acceleration (3, N) of a uniformly sampled signal.

    Parameters
    ----------
    x : ndarray (N,)
        The signal, of derivative order ``order_in``: 2 acceleration, 1 rate, 0 position.
    fs : float
        Sampling rate (Hz).
    order_in : {0, 1, 2}
    highpass_hz : float or None
        Drift-removal corner f_c of H(f) = 1 / (1 + (f_c / f)^4) (zero phase), applied to
        the integrated outputs; ``None`` for a position signal (no high-pass).
    lowpass_hz : float, optional
        Anti-aliasing corner of the zero-phase low-pass 1 / (1 + (f / f_l)^16).

    Notes
    -----
    Integration is exact on the cubic spline through the samples (not-a-knot ends; error
    O((2 pi f dt)^4): 3e-4 of the amplitude at a tenth of the sampling rate, where the
    trapezoidal rule is 3 % low), from zero, after removing the mean; then the
    least-squares polynomial the unknown initial values and a sensor bias leave (linear
    for one integration, quadratic for two) is subtracted from every output consistently,
    and H is applied to each output on its even extension. Derivatives of a position (or
    the angular acceleration from a rate) are spectral (:func:`_derivatives`).
    """
    n = x.size
    dt = 1.0 / fs
    f = np.fft.rfftfreq(2 * n, dt)
    low = np.ones_like(f) if lowpass_hz is None else 1.0 / (1.0 + (f / lowpass_hz) ** 16)
    high = np.ones_like(f)
    if highpass_hz is not None:
        high[0] = 0.0
        high[1:] = 1.0 / (1.0 + (highpass_hz / f[1:]) ** 4)
    gain = low * high
    if order_in == 0:
        return _derivatives(x, dt, low)
    t = np.arange(n) * dt
    x0 = x - np.mean(x)
    spline = CubicSpline(t, x0)
    first = spline.antiderivative(1)(t)
    if order_in == 1:
        c = np.polyfit(t, first, 1)
        pos = first - np.polyval(c, t)
        rate = _filtered(x0 - c[0], gain)
        out = _derivatives(rate, dt, np.ones_like(f))
        return np.vstack([_filtered(pos, gain), out[0], out[1]])
    if order_in != 2:
        raise ValueError(f"order_in must be 0, 1 or 2, not {order_in!r}")
    second = spline.antiderivative(2)(t)
    c = np.polyfit(t, second, 2)
    pos = second - np.polyval(c, t)
    vel = first - np.polyval(np.polyder(c), t)
    acc = x0 - 2.0 * c[0]
    return np.vstack([_filtered(pos, gain), _filtered(vel, gain), _filtered(acc, gain)])


def load_csv(path: str | Path, rate_hz: float | None = None,
             columns: dict[str, str] | None = None,
             highpass_hz: float = 0.1) -> LowerFrameMotion:
    """Read, check, resample and integrate a CSV of the lower frame's measured motion.

    Parameters
    ----------
    path : str or Path
        The CSV file (format in the module docstring).
    rate_hz : float, optional
        Output sampling rate (Hz); default: the file's (median) rate.
    columns : dict, optional
        Map from the standard column names (``time_s``, ``heave_acc_m_s2``, ``heave_m``,
        ``roll_rate_rad_s``, ``roll_rad``, ``pitch_rate_rad_s``, ``pitch_rad``,
        ``longitudinal_acc_m_s2``, ``lateral_acc_m_s2``, ``yaw_rate_rad_s``) to the
        file's names.
    highpass_hz : float
        Drift-removal corner f_c (Hz) for integrated quantities, > 0.

    Returns
    -------
    LowerFrameMotion
        Labelled ``"measured <file name>"``; the horizontal motion from the optional
        columns (zeros without them); ``meta`` has kind ``"measured"``, the file, the
        columns used (per axis), the file's and the output rate, the corner, and whether
        the file was uniformised.

    Raises
    ------
    InputError
        One line naming the file, column and line, value and what is allowed.
    """
    path = Path(path)
    if not (isinstance(highpass_hz, (int, float)) and 0 < highpass_hz <= 1.0):
        raise InputError("highpass_hz", highpass_hz, "a corner frequency > 0 and <= 1 Hz")
    if rate_hz is not None and not (isinstance(rate_hz, (int, float))
                                    and MIN_RATE_HZ <= rate_hz <= MAX_RATE_HZ):
        raise InputError("rate_hz", rate_hz, f"a rate between {MIN_RATE_HZ:g} and "
                         f"{MAX_RATE_HZ:g} Hz")
    data, chosen, lines, ignored = _read_table(path, columns)
    t = data["time_s"]
    tcol = chosen["time_s"]
    min_duration = max(MIN_DURATION_S, 2.0 / highpass_hz)
    if t.size < MIN_SAMPLES:
        raise InputError(f"{path}", f"{t.size} samples", f"too short: at least "
                         f"{MIN_SAMPLES} samples and {min_duration:g} s")
    dts = np.diff(t)
    bad = np.flatnonzero(dts <= 0)
    if bad.size:
        i = bad[0] + 1
        raise InputError(f"{path}: column {tcol!r} line {lines[i]}", float(t[i]),
                         f"time must increase strictly (previous line: {float(t[i - 1])!r})")
    dt = float(np.median(dts))
    fs_file = 1.0 / dt
    if not MIN_RATE_HZ <= fs_file <= MAX_RATE_HZ:
        raise InputError(f"{path}: column {tcol!r}", f"{fs_file:.6g} Hz", f"a sampling "
                         f"rate between {MIN_RATE_HZ:g} and {MAX_RATE_HZ:g} Hz (median "
                         f"interval {dt:.6g} s)")
    gaps = np.flatnonzero(dts > GAP_FACTOR * dt)
    if gaps.size:
        i = gaps[0] + 1
        raise InputError(f"{path}: column {tcol!r} line {lines[i]}", float(t[i]),
                         f"a gap of {dts[i - 1]:.6g} s after {float(t[i - 1])!r} s; intervals "
                         f"must not exceed {GAP_FACTOR:g} x the median {dt:.6g} s "
                         f"(missing samples are not invented)")
    duration = float(t[-1] - t[0])
    if duration < min_duration:
        raise InputError(f"{path}: column {tcol!r}", f"{duration:.6g} s", f"too short: at "
                         f"least {min_duration:g} s (10 s and two periods of the "
                         f"{highpass_hz:g} Hz drift-removal corner)")
    for name, values in data.items():
        if name not in LIMITS:
            continue
        limit, unit = LIMITS[name]
        dev = values - np.median(values) if name == "heave_m" else values
        i = int(np.argmax(np.abs(dev)))
        if abs(dev[i]) > limit:
            raise InputError(f"{path}: column {chosen[name]!r} line {lines[i]}",
                             float(values[i]), f"|value| <= {limit:g} {unit}; larger is a "
                             f"unit mistake or a sensor fault")
    uniformised = bool(np.any(np.abs(dts - dt) > UNIFORM_TOL * dt))
    dt = duration / (t.size - 1)  # the mean interval: the uniform grid spans the file
    fs_file = 1.0 / dt
    grid = t[0] + np.arange(t.size) * dt
    rate_out = fs_file if rate_hz is None else float(rate_hz)
    new_rate = abs(rate_out - fs_file) > 1e-6 * fs_file
    resample = uniformised or new_rate
    lowpass = 0.45 * min(rate_out, fs_file) if new_rate else None
    out_t = (np.arange(int(np.floor(duration * rate_out + 1e-6)) + 1) / rate_out
             if resample else grid - t[0])
    def motion_of(name: str, order: int, axis: str) -> np.ndarray:
        """Position, velocity, acceleration (3, N_out) of column ``name``."""
        x = data[name]
        if uniformised:
            x = np.interp(grid, t, x)
        if order == 0 and axis == "heave":
            x = x - np.mean(x)
        hp = highpass_hz if order > 0 else None
        pva = integrate_spectral(x, fs_file, order, hp, lowpass)
        if resample:
            base = grid - t[0]
            pva = np.vstack([CubicSpline(base, row)(out_t) for row in pva])
        return pva

    pos, vel, acc = (np.empty((out_t.size, 3)) for _ in range(3))
    used = {}
    for j, axis in enumerate(AXES):
        name, order = next((n, o) for n, o in _CHOICES[axis] if n in data)
        used[axis] = chosen[name]
        pos[:, j], vel[:, j], acc[:, j] = motion_of(name, order, axis)
    horizontal = None
    if any(_OPTIONAL[axis][0] in data for axis in HORIZONTAL_AXES):
        horizontal = [np.zeros((out_t.size, 3)) for _ in range(3)]
        for j, axis in enumerate(HORIZONTAL_AXES):
            name, order = _OPTIONAL[axis]
            if name in data:
                used[axis] = chosen[name]
                for out, row in zip(horizontal, motion_of(name, order, axis)):
                    out[:, j] = row
    meta = {"kind": "measured", "file": str(path), "seed": None, "speed_m_s": None,
            "duration_s": float(out_t[-1]), "columns": used, "ignored": ignored,
            "file_rate_hz": fs_file, "rate_hz": rate_out, "highpass_hz": highpass_hz,
            "uniformised": uniformised, "t0_file_s": float(t[0])}
    hpos, hvel, hacc = horizontal or (None, None, None)
    return LowerFrameMotion(out_t, pos, vel, acc, label=f"measured {path.name}", meta=meta,
                            horizontal_position=hpos, horizontal_velocity=hvel,
                            horizontal_acceleration=hacc)
