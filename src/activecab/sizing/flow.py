"""Flow and power demand of the four cylinders, and their deficit against the pump.

The input is a :class:`FlowSeries`: sampled time and, per cylinder, the flow the cylinder
draws from the supply (m^3/s), signed by direction: **positive while extending** (supply
into the piston chamber A, q = A_A v), **negative while retracting** (supply into the rod
chamber B, q = A_B v with v < 0). With a four-way valve both directions draw from the
supply, so the supply flow is ``sum_i |q_i|`` (leakage and regeneration neglected).

A series can be built from arrays, from cylinder velocities
(:meth:`FlowSeries.from_velocities`), from the thesis' demand (:func:`thesis_demand`), or
read from a directory (:func:`read_flow_dir`) in this documented format:

``DIR/flows.csv``
    Comma-separated, one header line, then one row per sample, time increasing::

        time_s,q1_m3_s,q2_m3_s,q3_m3_s,q4_m3_s[,f1_n,f2_n,f3_n,f4_n]

    ``qi_m3_s`` is cylinder i's supply flow in m^3/s with the sign convention above
    (cylinders 1 FL, 2 FR, 3 RL, 4 RR); the optional ``fi_n`` is the force cylinder i
    exerts on the upper frame, N, positive pushing (extending). Columns may come in any
    order; other columns are ignored.
``DIR/flows.parquet`` (read first when present)
    The same columns as a Parquet table (``activecab simulate`` writes it as the run
    goes: :class:`FlowParquetFile`); exact float64, compressed.
``DIR/summary.json`` (optional)
    A JSON object; its keys ``label``, ``params``, ``excitation``, ``model`` are kept as
    provenance.

Integrals treat each sampled flow as piecewise linear and are exact for that
interpolation, including the instants where a cylinder's flow changes sign; the deficit
against the pump interpolates the sampled supply flow linearly, exact at the instants
where it crosses the pump's.
"""

from __future__ import annotations

import io
import json
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numba import njit

from activecab.errors import InputError
from activecab.files import MAX_CSV_BYTES, csv_rows, read_text
from activecab.params.schema import ParameterSet

__all__ = ["FlowSeries", "FlowStats", "PowerStats", "DeficitEvent", "PumpDeficit",
           "supply_flow", "cylinder_velocity", "flow_stats", "power_stats",
           "pump_deficit", "thesis_demand", "read_flow_dir", "write_flow_dir",
           "FlowParquetFile", "FLOW_COLUMNS", "FORCE_COLUMNS"]

FLOW_COLUMNS = ("q1_m3_s", "q2_m3_s", "q3_m3_s", "q4_m3_s")
FORCE_COLUMNS = ("f1_n", "f2_n", "f3_n", "f4_n")


@dataclass(frozen=True)
class FlowSeries:
    """Sampled supply flows of the four cylinders.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Time (s), strictly increasing (need not be uniform), N >= 2.
    q : ndarray, shape (N, 4)
        Supply flow per cylinder (m^3/s): + extending (into A), - retracting (into B).
    force : ndarray, shape (N, 4), optional
        Cylinder force on the upper frame (N), + pushing; gives the delivered power.
    label : str
        Provenance in words.
    meta : dict
        Machine-readable provenance (file, params, excitation, model, ...).
    """

    t: np.ndarray
    q: np.ndarray
    force: np.ndarray | None = None
    label: str = "flows"
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        t = np.ascontiguousarray(self.t, dtype=float)
        q = np.ascontiguousarray(self.q, dtype=float)
        where = self.meta.get("file", self.label)
        if t.ndim != 1 or t.size < 2:
            raise InputError(f"{where}: time", t.shape, "at least two samples")
        if q.shape != (t.size, 4):
            raise InputError(f"{where}: flows", q.shape, f"shape ({t.size}, 4): one "
                             "column per cylinder")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(q))):
            raise InputError(f"{where}: flows", None, "finite numbers only (no NaN/inf)")
        bad = np.flatnonzero(np.diff(t) <= 0)
        if bad.size:
            raise InputError(f"{where}: time_s", float(t[bad[0] + 1]), "strictly "
                             f"increasing (sample {bad[0] + 1} is not after "
                             f"{t[bad[0]]:g} s)")
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "q", q)
        if self.force is not None:
            f = np.ascontiguousarray(self.force, dtype=float)
            if f.shape != q.shape or not np.all(np.isfinite(f)):
                raise InputError(f"{where}: forces", f.shape, f"finite, shape {q.shape}")
            object.__setattr__(self, "force", f)

    @property
    def duration(self) -> float:
        """Length of the record (s)."""
        return float(self.t[-1] - self.t[0])

    @classmethod
    def from_velocities(cls, t, v, A_A: float, A_B: float, force=None,
                        label: str = "flows from cylinder velocities",
                        meta: dict | None = None) -> FlowSeries:
        """Supply flows from cylinder velocities ``v`` (N, 4), m/s, + extending.

        q = A_A v while extending, A_B v while retracting (the chamber the supply fills).
        """
        v = np.asarray(v, dtype=float)
        q = np.where(v > 0.0, A_A * v, A_B * v)
        return cls(np.asarray(t, float), q, force, label, dict(meta or {}))


def supply_flow(q: np.ndarray) -> np.ndarray:
    """Total supply flow ``sum_i |q_i|`` (m^3/s) of flows ``q`` (N, 4)."""
    return np.abs(q).sum(axis=1)


def cylinder_velocity(q: np.ndarray, A_A: float, A_B: float) -> np.ndarray:
    """Cylinder velocities (m/s, + extending) from signed supply flows ``q``.

    Parameters
    ----------
    q : ndarray
        Signed supply flows (m^3/s, + into A).
    A_A, A_B : float
        Piston and annulus areas (m^2).
    """
    return np.where(q > 0.0, q / A_A, q / A_B)


def _weights(t: np.ndarray) -> np.ndarray:
    """Trapezoid weights: ``sum(w * x)`` is the integral of the linear interpolant."""
    dt = np.diff(t)
    w = np.zeros_like(t)
    w[:-1] += 0.5 * dt
    w[1:] += 0.5 * dt
    return w


@njit(cache=True)
def _positive_integral(t, d):
    """Exact integral of max(d, 0) over the linear interpolant of samples ``d``."""
    total = 0.0
    for k in range(t.size - 1):
        a, b, h = d[k], d[k + 1], t[k + 1] - t[k]
        if a >= 0.0 and b >= 0.0:
            total += 0.5 * (a + b) * h
        elif a > 0.0:
            total += 0.5 * a * h * a / (a - b)
        elif b > 0.0:
            total += 0.5 * b * h * b / (b - a)
    return total


@njit(cache=True)
def _positive_time(t, d):
    """Time during which the linear interpolant of ``d`` is > 0."""
    total = 0.0
    for k in range(t.size - 1):
        a, b, h = d[k], d[k + 1], t[k + 1] - t[k]
        if a > 0.0 and b > 0.0:
            total += h
        elif a > 0.0 and b <= 0.0:
            total += h * a / (a - b)
        elif b > 0.0 and a <= 0.0:
            total += h * b / (b - a)
    return total


def _mean_positive(t: np.ndarray, x: np.ndarray) -> float:
    """Mean of ``x`` over the time it is positive, exact for linear interpolation."""
    tp = _positive_time(t, x)
    return float(_positive_integral(t, x) / tp) if tp > 0.0 else 0.0


@dataclass(frozen=True)
class FlowStats:
    """Flow statistics of a :class:`FlowSeries` (m^3/s; arrays are per cylinder 1-4).

    ``mean_*_while`` averages over the time the cylinder moves that way; ``mean_abs``
    over the whole record. Totals: ``supply`` is ``sum |q_i|``, ``extension`` and
    ``retraction`` the sums of the extending and of the retracting cylinders' flows.
    """

    duration_s: float
    peak_extension: np.ndarray
    peak_retraction: np.ndarray
    mean_extension_while: np.ndarray
    mean_retraction_while: np.ndarray
    mean_abs: np.ndarray
    supply_mean: float
    supply_peak: float
    extension_total_mean: float
    extension_total_peak: float
    retraction_total_mean: float
    retraction_total_peak: float


def flow_stats(series: FlowSeries) -> FlowStats:
    """Per-cylinder and total flows: peak and mean, extension and retraction."""
    t, q = series.t, series.q
    T = series.duration
    qp, qn = np.maximum(q, 0.0), np.maximum(-q, 0.0)
    ext = np.array([_positive_integral(t, q[:, i]) for i in range(4)]) / T
    ret = np.array([_positive_integral(t, -q[:, i]) for i in range(4)]) / T
    return FlowStats(
        duration_s=T,
        peak_extension=qp.max(axis=0),
        peak_retraction=qn.max(axis=0),
        mean_extension_while=np.array([_mean_positive(t, q[:, i]) for i in range(4)]),
        mean_retraction_while=np.array([_mean_positive(t, -q[:, i]) for i in range(4)]),
        mean_abs=ext + ret,
        supply_mean=float((ext + ret).sum()),
        supply_peak=float(supply_flow(q).max()),
        extension_total_mean=float(ext.sum()),
        extension_total_peak=float(qp.sum(axis=1).max()),
        retraction_total_mean=float(ret.sum()),
        retraction_total_peak=float(qn.sum(axis=1).max()),
    )


@dataclass(frozen=True)
class PowerStats:
    """Hydraulic power (W).

    ``supply`` is the supply pressure times the supply flow, the power a constant-
    pressure source delivers; ``delivered`` is ``sum_i F_i v_i``, the power the cylinders
    put into the upper frame (``None`` without forces); the difference is throttled in
    the valves (and, where negative, returned by the frame).
    """

    supply_pressure_pa: float
    supply_mean: float
    supply_peak: float
    delivered_mean: float | None
    delivered_peak: float | None
    efficiency: float | None


def power_stats(series: FlowSeries, supply_pressure: float, A_A: float,
                A_B: float) -> PowerStats:
    """Supply and delivered hydraulic power of ``series`` at ``supply_pressure`` (Pa).

    Parameters
    ----------
    series : FlowSeries
    supply_pressure : float
        Pa.
    A_A, A_B : float
        Piston and annulus areas (m^2).
    """
    T = series.duration
    w = _weights(series.t)
    p_sup = supply_pressure * supply_flow(series.q)
    s_mean = supply_pressure * flow_stats(series).supply_mean
    if series.force is None:
        return PowerStats(supply_pressure, s_mean, float(p_sup.max()), None, None, None)
    v = cylinder_velocity(series.q, A_A, A_B)
    p_del = (series.force * v).sum(axis=1)
    d_mean = float(np.sum(w * p_del) / T)
    return PowerStats(supply_pressure, s_mean, float(p_sup.max()), d_mean,
                      float(p_del.max()), d_mean / s_mean if s_mean > 0 else None)


@dataclass(frozen=True)
class DeficitEvent:
    """One interval in which the supply flow exceeds the pump's."""

    start_s: float
    duration_s: float
    volume_m3: float
    peak_deficit_m3_s: float


@dataclass(frozen=True)
class PumpDeficit:
    """The supply flow against a pump delivering ``pump_flow`` (m^3/s).

    ``events`` are the intervals with supply > pump, each with the volume above the pump
    (what an accumulator must deliver in it). ``storage_m3`` is the accumulator volume
    that covers the whole record when the pump's surplus recharges the accumulator
    between events (Lindley's recursion on the net volume, the sequent-peak rule); it is
    at least the worst event's volume, larger when events follow each other faster than
    the pump refills.
    """

    pump_flow_m3_s: float
    peak_deficit_m3_s: float
    time_fraction: float
    events: tuple[DeficitEvent, ...]
    storage_m3: float

    @property
    def worst_event(self) -> DeficitEvent | None:
        """The event of largest volume, or ``None`` if the pump always suffices."""
        return max(self.events, key=lambda e: e.volume_m3) if self.events else None


@njit(cache=True)
def _deficit_events(t, d):
    """Intervals where the linear interpolant of ``d`` is > 0, and the storage needed.

    Returns (start, end, volume, peak) arrays of the events and the maximum of Lindley's
    recursion D <- max(0, D + integral of d), evaluated exactly per linear segment (split
    at zero crossings, positive part first where d falls through zero).
    """
    n = t.size
    start = np.empty(n)
    end = np.empty(n)
    vol = np.empty(n)
    peak = np.empty(n)
    m = 0
    inside = d[0] > 0.0
    if inside:
        start[0], vol[0], peak[0] = t[0], 0.0, d[0]
    store = 0.0
    store_max = 0.0
    for k in range(n - 1):
        a, b, h = d[k], d[k + 1], t[k + 1] - t[k]
        if (a > 0.0) == (b > 0.0) or a == b:
            area = 0.5 * (a + b) * h
            store = max(0.0, store + area)
            store_max = max(store_max, store)
            if inside:
                vol[m] += area
                peak[m] = max(peak[m], b)
            continue
        tc = t[k] + h * a / (a - b)
        pos = 0.5 * a * (tc - t[k]) if a > 0.0 else 0.5 * b * (t[k + 1] - tc)
        neg = (0.5 * b * (t[k + 1] - tc) if a > 0.0 else 0.5 * a * (tc - t[k]))
        if a > 0.0:      # falls through zero: the event ends at tc
            store = max(0.0, store + pos)
            store_max = max(store_max, store)
            store = max(0.0, store + neg)
            vol[m] += pos
            end[m] = tc
            m += 1
            inside = False
        else:            # rises through zero: an event starts at tc
            store = max(0.0, store + neg)
            store = max(0.0, store + pos)
            store_max = max(store_max, store)
            start[m], vol[m], peak[m] = tc, pos, b
            inside = True
    if inside:
        end[m] = t[n - 1]
        m += 1
    return start[:m], end[:m], vol[:m], peak[:m], store_max


def pump_deficit(series: FlowSeries, pump_flow: float) -> PumpDeficit:
    """The supply flow's deficit against a pump of constant flow ``pump_flow`` (m^3/s).

    Parameters
    ----------
    series : FlowSeries
    pump_flow : float
        Constant pump flow (m^3/s).
    """
    if not pump_flow > 0:
        raise InputError("pump flow", pump_flow, "a flow > 0 (m^3/s)")
    d = supply_flow(series.q) - pump_flow
    start, end, vol, peak, store = _deficit_events(series.t, d)
    events = tuple(DeficitEvent(float(s), float(e - s), float(v), float(p))
                   for s, e, v, p in zip(start, end, vol, peak))
    return PumpDeficit(pump_flow, float(max(d.max(), 0.0)),
                       float(_positive_time(series.t, d) / series.duration), events,
                       float(store))


def thesis_demand(params: ParameterSet, profile: str = "rectangular",
                  samples: int = 201) -> FlowSeries:
    """The thesis' flow demand (5.5.3, 8.3) as a :class:`FlowSeries`.

    Parameters
    ----------
    samples : int
        Number of time samples of the event.
    profile : {"rectangular", "kinematic"}
        ``"rectangular"``: each cylinder extends at the peak flow of 5.5.3
        (``sizing.thesis_peak_flow_cylinder``, 150 l/min) for the whole event
        (``sizing.thesis_event_duration``, 0.2 s), the reading behind 8.3's
        ``V = Q t``. ``"kinematic"``: the motion 8.3 states, each cylinder accelerated
        uniformly from rest over the stroke in the event time, v = 2 s t / T^2, whose
        peak flow A_A 2 s / T (156 l/min) matches 5.5.3's but whose volume is half.
    """
    z, h = params.sizing, params.hydraulics
    T = z.thesis_event_duration
    if profile == "rectangular":
        # steps resolved by a ramp of 1e-6 of the event at either end
        eps = 1e-6 * T
        t = np.array([0.0, eps, T - eps, T])
        q1 = np.array([0.0, 1.0, 1.0, 0.0]) * z.thesis_peak_flow_cylinder
        label = (f"thesis demand (5.5.3, 8.3): 4 cylinders at "
                 f"{z.thesis_peak_flow_cylinder * 60000:g} l/min for {T:g} s")
    elif profile == "kinematic":
        t = np.linspace(0.0, T, samples)
        q1 = h.A_A * 2.0 * params.geometry.stroke * t / T**2
        label = (f"thesis motion (8.3): 4 cylinders accelerated uniformly over the "
                 f"{params.geometry.stroke:g} m stroke in {T:g} s")
    else:
        raise InputError("profile", profile, "one of rectangular, kinematic")
    return FlowSeries(t, np.repeat(q1[:, None], 4, axis=1), None, label,
                      {"kind": "thesis", "profile": profile, "params": params.name})


def _parse_rows(path, rows, header, cols, index):
    """Parse the CSV rows one by one, refusing the first bad value with its line."""
    data = np.empty((len(rows) - 1, len(cols)))
    n = 0
    for line, row in enumerate(rows[1:], start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) < len(header):
            raise InputError(f"{path}: line {line}", ",".join(row), f"{len(header)} "
                             "comma-separated values, one per header column")
        for j, (name, i) in enumerate(zip(cols, index)):
            try:
                value = float(row[i])
            except ValueError:
                raise InputError(f"{path}: line {line}, {name}", row[i].strip(),
                                 "a number") from None
            if not math.isfinite(value):
                raise InputError(f"{path}: line {line}, {name}", row[i].strip(),
                                 "a finite number")
            data[n, j] = value
        n += 1
    return data[:n], n


def read_flow_dir(directory: str | Path) -> FlowSeries:
    """Read ``DIR/flows.csv`` (and the optional ``DIR/summary.json``); see the module doc.

    Raises
    ------
    InputError
        Missing directory or file, missing column, a non-number (with its line), too few
        rows, time not strictly increasing, or a summary that is not a JSON object.
    """
    directory = Path(directory)
    if not directory.is_dir():
        raise InputError(str(directory), None, "not a directory; expected one holding "
                         "flows.parquet or flows.csv (columns time_s,"
                         + ",".join(FLOW_COLUMNS) + ")")
    if (directory / "flows.parquet").is_file():
        data, has_force, path = _read_parquet(directory / "flows.parquet")
        n = data.shape[0]
        return _series_of(directory, path, data, n, has_force)
    path = directory / "flows.csv"
    if not path.exists():
        raise InputError(str(path), None, "cannot read (no such file); expected columns time_s,"
                         + ",".join(FLOW_COLUMNS))
    text = read_text(path, "flows file", MAX_CSV_BYTES)
    rows = [row for _, row in csv_rows(text, str(path))]
    if not rows:
        raise InputError(str(path), None, "empty; expected a header line time_s,"
                         + ",".join(FLOW_COLUMNS))
    header = [h.strip() for h in rows[0]]
    missing = [c for c in ("time_s",) + FLOW_COLUMNS if c not in header]
    if missing:
        raise InputError(f"{path}: header", ",".join(header), "must name the columns "
                         f"time_s,{','.join(FLOW_COLUMNS)} (missing {', '.join(missing)})")
    has_force = all(c in header for c in FORCE_COLUMNS)
    cols = ("time_s",) + FLOW_COLUMNS + (FORCE_COLUMNS if has_force else ())
    index = [header.index(c) for c in cols]
    try:  # fast path; on any problem the line-by-line pass below names the line
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")   # an empty body is reported below
            data = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1,
                              usecols=index, ndmin=2)
        n = data.shape[0] if np.all(np.isfinite(data)) else -1
    except ValueError:
        n = -1
    if n < 0:
        data, n = _parse_rows(path, rows, header, cols, index)
    return _series_of(directory, path, data, n, has_force)


def _read_parquet(path: Path):
    """The columns of ``flows.parquet`` as one array; whether it has the forces."""
    import pyarrow.parquet as pq

    try:
        table = pq.read_table(path)
    except Exception as err:  # noqa: BLE001 - pyarrow raises many kinds
        raise InputError(str(path), None, f"not a readable Parquet file ({err})") from None
    names = table.column_names
    missing = [c for c in ("time_s",) + FLOW_COLUMNS if c not in names]
    if missing:
        raise InputError(str(path), ",".join(names), "must have the columns "
                         f"time_s,{','.join(FLOW_COLUMNS)} (missing {', '.join(missing)})")
    has_force = all(c in names for c in FORCE_COLUMNS)
    cols = ("time_s",) + FLOW_COLUMNS + (FORCE_COLUMNS if has_force else ())
    data = np.column_stack([table.column(c).to_numpy().astype(float) for c in cols])
    if not np.all(np.isfinite(data)):
        raise InputError(str(path), None, "finite numbers in every column")
    return data, has_force, path


def _series_of(directory: Path, path: Path, data: np.ndarray, n: int,
               has_force: bool) -> FlowSeries:
    if n < 2:
        raise InputError(str(path), None, f"{n} data row(s); at least 2 needed")
    meta: dict = {"file": str(path)}
    label = f"flows from {path}"
    summary = directory / "summary.json"
    if summary.exists():
        try:
            info = json.loads(read_text(summary, "summary file"))
        except (json.JSONDecodeError, RecursionError) as err:
            raise InputError(str(summary), None, f"not valid JSON ({err})") from None
        if not isinstance(info, dict):
            raise InputError(str(summary), type(info).__name__, "a JSON object")
        for key in ("label", "params", "excitation", "model"):
            if key in info:
                meta[key] = info[key]
        label = str(info.get("label", label))
    return FlowSeries(data[:, 0], data[:, 1:5], data[:, 5:9] if has_force else None,
                      label, meta)


def write_flow_dir(directory: str | Path, series: FlowSeries,
                   summary: dict | None = None) -> Path:
    """Write ``series`` as ``DIR/flows.csv`` (and ``summary`` as ``DIR/summary.json``).

    The format :func:`read_flow_dir` reads, written atomically; for a simulation to hand
    its flows to ``activecab sizing --from DIR``. Values are written with the shortest
    digits that read back exactly (Arrow's CSV writer, vectorised), so a round trip is
    exact.

    Parameters
    ----------
    directory : str or Path
    series : FlowSeries
    summary : dict, optional
        Provenance to write beside the flows.
    """
    from activecab.outputs import write_text

    directory = Path(directory)
    cols = ["time_s", *FLOW_COLUMNS]
    data = np.column_stack([series.t, series.q])
    if series.force is not None:
        cols += FORCE_COLUMNS
        data = np.column_stack([data, series.force])
    import pyarrow as pa
    import pyarrow.csv as pacsv

    from activecab.outputs import atomic_path

    table = pa.table({c: data[:, j] for j, c in enumerate(cols)})
    with atomic_path(directory / "flows.csv") as tmp:  # vectorised, shortest exact digits
        pacsv.write_csv(table, tmp, pacsv.WriteOptions(quoting_style="none"))
    if summary is not None:
        write_text(directory / "summary.json", json.dumps(summary, indent=2) + "\n")
    return directory


class FlowParquetFile:
    """``flows.parquet`` written as a run goes (row groups of :data:`ROW_GROUP` rows).

    Written to a temporary name and renamed onto ``path`` by :meth:`close`; the
    provenance ``meta`` (JSON) goes into the file's metadata as ``activecab``.

    Parameters
    ----------
    path : str or Path
    meta : dict
        Provenance (label, excitation).
    with_force : bool
        Write the columns ``f1_n`` ... ``f4_n`` too.
    """

    ROW_GROUP = 250_000

    def __init__(self, path, meta: dict, with_force: bool = True):
        from contextlib import ExitStack

        import pyarrow as pa
        import pyarrow.parquet as pq

        from activecab.outputs import atomic_path

        self.cols = ["time_s", *FLOW_COLUMNS] + (list(FORCE_COLUMNS) if with_force else [])
        self._stack = ExitStack()
        tmp = self._stack.enter_context(atomic_path(path))
        schema = pa.schema([(c, pa.float64()) for c in self.cols],
                           metadata={"activecab": json.dumps(meta, default=str)})
        self._pa = pa
        self._writer = pq.ParquetWriter(tmp, schema, compression="zstd")
        self._buf: list[np.ndarray] = []
        self._rows = 0

    def write_arrays(self, t: np.ndarray, q: np.ndarray, force: np.ndarray | None = None) -> None:
        """Append rows: time (s), signed supply flows (m^3/s, four), forces (N, four).

        Parameters
        ----------
        t : ndarray, shape (n,)
        q : ndarray, shape (n, 4)
        force : ndarray, shape (n, 4), optional
        """
        parts = [t[:, None], q] + ([force] if len(self.cols) > 5 else [])
        self._buf.append(np.column_stack(parts))
        self._rows += t.size
        if self._rows >= self.ROW_GROUP:
            self._flush()

    def _flush(self) -> None:
        if not self._buf:
            return
        data = np.concatenate(self._buf)
        self._writer.write_table(self._pa.table({c: data[:, j]
                                                 for j, c in enumerate(self.cols)}))
        self._buf, self._rows = [], 0

    def close(self) -> None:
        """Write the rest and rename the file into place."""
        try:
            self._flush()
            self._writer.close()
        except BaseException as err:
            self._stack.__exit__(type(err), err, err.__traceback__)
            raise
        self._stack.close()

    def abort(self) -> None:
        """Remove the unfinished file."""
        try:
            self._writer.close()
        except Exception:  # noqa: BLE001 - already failing
            pass
        err = RuntimeError("aborted")
        self._stack.__exit__(RuntimeError, err, None)
