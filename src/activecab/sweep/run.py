"""Running a sweep on Dask: one task per point, results kept as they arrive.

:func:`run_sweep` submits every point of a :class:`~activecab.sweep.spec.SweepSpec` not yet
in ``DIR/points.jsonl`` to a Dask cluster (:func:`cluster_client`: a
``distributed.LocalCluster`` of single-threaded worker processes, one per core, or an
existing scheduler), appends one JSON line per finished point to ``DIR/points.jsonl``
(flushed at once, so an interrupted sweep loses nothing), and at the end writes the table
``DIR/results.parquet`` (a row per point, in the points' order). A point is keyed by a
stable hash (:func:`point_key`) of everything that decides its result, so ``resume``
skips exactly the points already done.

A point whose inputs are impossible or whose controller cannot be designed
(:class:`~activecab.errors.InputError`) or whose run diverges (:class:`FloatingPointError`)
is recorded with its error; the others go on. Any other exception is a bug: it stops the
sweep (:class:`PointCrashed`), the points already done stay in ``points.jsonl``.
:func:`precheck` checks, before a cluster starts, what would fail every point: the base
files, the output names (on a short run of the first valid point) and each point's inputs.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import os
import time
import uuid
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterator

from activecab.errors import InputError
from activecab.files import read_toml
from activecab.outputs import atomic_path
from activecab.sweep.spec import SweepSpec, output_value, points

__all__ = ["Task", "SweepResult", "tasks", "point_key", "run_point", "run_sweep",
           "cluster_client", "check_out", "warm_up", "read_points", "write_table",
           "RECORDED_ERRORS", "precheck", "PointCrashed", "failure_reasons"]

#: Errors that fail one point, not the sweep: impossible inputs and design targets no
#: design meets (InputError, naming the field), and a diverging run (FloatingPointError).
RECORDED_ERRORS = (InputError, FloatingPointError)


class PointCrashed(RuntimeError):
    """A point raised an error that is no input error: a bug, which stops the sweep."""


@dataclass(frozen=True)
class Task:
    """Everything a worker needs to run one point (plain data, pickles cheaply).

    Attributes
    ----------
    index : int
        Position in the sweep.
    inputs : dict
        The swept values by dotted name.
    fixed : dict
        The shared overrides by dotted name.
    base : dict
        The base parameter file's content (empty for the defaults).
    scenario : dict
        The scenario's fields.
    controllers : tuple of str
    outputs : tuple of str
    settle_s : float
    origin : str
        The sweep file, for error messages.
    """

    index: int
    inputs: dict
    fixed: dict
    base: dict
    scenario: dict
    controllers: tuple
    outputs: tuple
    settle_s: float
    origin: str = "<sweep>"
    law: str = "thesis"

    @property
    def key(self) -> str:
        """The point's stable hash (:func:`point_key`)."""
        return point_key(self)


def point_key(task: Task) -> str:
    """A stable hash of what decides a point's result (not its index or the file name).

    Parameters
    ----------
    task : Task
    """
    from activecab import __version__
    body = {"inputs": task.inputs, "fixed": task.fixed, "base": task.base,
            "scenario": task.scenario, "controllers": list(task.controllers),
            "outputs": list(task.outputs), "settle_s": task.settle_s,
            "version": __version__}
    if task.law != "thesis":  # points of the default law keep their earlier keys
        body["law"] = task.law
    text = json.dumps(body, sort_keys=True, separators=(",", ":"), default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def tasks(spec: SweepSpec) -> list[Task]:
    """The sweep's points as tasks, duplicates (same key) removed, in order.

    Parameters
    ----------
    spec : SweepSpec
    """
    from activecab.simulation.scenario import load_scenario

    base_dir = Path(spec.base_dir)
    base: dict = {}
    if spec.sweep.params is not None:
        path = base_dir / spec.sweep.params
        base = read_toml(path, f"parameter file (sweep.params of {spec.source})")
        base.setdefault("name", path.stem)
        from activecab.params.io import from_mapping
        from_mapping(base, origin=str(path))  # a bad base file fails the sweep, not each point
    name = spec.sweep.scenario
    try:
        if name is not None and (base_dir / name).exists():
            scenario = load_scenario(str(base_dir / name))
        else:
            scenario = load_scenario(name)
    except InputError as err:
        if err.where != "--scenario":
            raise
        raise InputError(f"{spec.source}: sweep.scenario", name, err.allowed) from None
    out, seen = [], set()
    for i, inputs in enumerate(points(spec)):
        task = Task(i, inputs, dict(spec.fixed), base, scenario.model_dump(),
                    tuple(spec.sweep.controllers), tuple(spec.sweep.outputs),
                    spec.sweep.settle_s, spec.source, spec.sweep.law)
        if task.key not in seen:
            seen.add(task.key)
            out.append(task)
    return out


def _nest(flat: dict, into: dict) -> dict:
    for name, value in flat.items():
        section, _, key = name.partition(".")
        if section != "scenario":
            into.setdefault(section, {})[key] = value
    return into


def run_point(task: Task) -> dict:
    """Run one point and return its row (inputs, outputs, wall time, error).

    Runs on a Dask worker; recorded errors (:data:`RECORDED_ERRORS`) become the row's
    ``error`` with the outputs ``None``.

    Parameters
    ----------
    task : Task
    """
    import numpy as np

    from activecab.control.laws import DEFAULT_LAW
    from activecab.simulation.cascade import Cascade, Settings
    from activecab.simulation.summary import summarize
    from activecab.studies.checks import named

    t0 = time.perf_counter()
    row = {"key": task.key, "index": task.index, "inputs": task.inputs,
           "outputs": {k: None for k in task.outputs}, "error": None,
           "simulated_s": 0.0, "loop_wall_s": 0.0}
    try:
        params, scenario = point_inputs(task, check=False)
        settings = Settings(settle_s=task.settle_s)
        motion = point_motion(params, scenario)
        summaries = {}
        from activecab.control.python_laws import names_python_law

        python_law = names_python_law(task.law)   # a fresh controller per point
        for ctrl in task.controllers:
            if python_law and ctrl == "active":
                from activecab.control.python_laws import resolve_law
                from activecab.simulation.cascade import run_with_controller

                controller = resolve_law(task.law, params, f"{task.origin}: sweep.law")[1]
                cascade = Cascade(params, motion, ctrl, scenario.seed, settings)
                ts = run_with_controller(cascade, controller)
            else:
                cascade = Cascade(params, motion, ctrl, scenario.seed, settings,
                                  law=task.law if not python_law else DEFAULT_LAW).run()
                ts = cascade.result()
            for name in ("z_e", "phi", "theta", "x_cyl"):
                if not np.all(np.isfinite(ts[name])):
                    raise FloatingPointError(f"the {ctrl} run diverged (non-finite {name})")
            summaries[ctrl] = summarize(ts, params, ctrl)
            summaries[ctrl]["wall_time_s"] = cascade.wall_time_s
            row["loop_wall_s"] += cascade.wall_time_s
            row["simulated_s"] += motion.duration + settings.settle_s
        row["outputs"] = {k: output_value(summaries, k) for k in task.outputs}
    except InputError as err:  # e.g. a design target the point's values cannot reach
        row["error"] = f"InputError: {named(err, f'{task.origin}: point {task.index}')}"
    except FloatingPointError as err:
        row["error"] = f"diverged: {err}"
    row["wall_time_s"] = time.perf_counter() - t0
    return row


class _MotionKey:
    """What decides a point's excitation: the machine, terrain and environment sections,
    the parameter set's name (the motion's label) and the scenario; carries the inputs."""

    __slots__ = ("text", "params", "scenario")

    def __init__(self, params, scenario):
        self.params, self.scenario = params, scenario
        self.text = json.dumps({"name": params.name,
                                "forwarder": params.forwarder.model_dump(mode="json"),
                                "terrain": params.terrain.model_dump(mode="json"),
                                "environment": params.environment.model_dump(mode="json"),
                                "scenario": scenario.model_dump(mode="json")},
                               sort_keys=True)

    def __hash__(self) -> int:
        return hash(self.text)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _MotionKey) and self.text == other.text


#: Scenarios longer than this (s) are not kept: the memory a cached motion holds.
MOTION_CACHE_MAX_S = 120.0


@functools.lru_cache(maxsize=32)
def _cached_motion(key: _MotionKey):
    from activecab.studies.main_job import build_excitation

    return build_excitation(key.params, key.scenario).whole()  # shared: made once, read-only


def point_motion(params, scenario):
    """A point's excitation, generated once per distinct machine, terrain and scenario in
    a worker (``functools.lru_cache`` of 32 motions of scenarios up to
    :data:`MOTION_CACHE_MAX_S`; off with ``ACTIVECAB_DESIGN_CACHE=0``).

    The motion is shared between the points that have it: treat it as read-only.

    Parameters
    ----------
    params : ParameterSet
    scenario : Scenario
    """
    from activecab.params.memo import cache_enabled
    from activecab.studies.main_job import build_excitation

    if not cache_enabled() or not scenario.duration <= MOTION_CACHE_MAX_S:
        return build_excitation(params, scenario)
    return _cached_motion(_MotionKey(params, scenario))


def point_inputs(task: Task, check: bool = True):
    """The parameter set and scenario of a point; with ``check``, checked as
    ``params check`` does (:func:`activecab.studies.checks.check_params`).

    Raises
    ------
    InputError
        Naming the sweep file, the point and the field.
    """
    from pydantic import ValidationError

    from activecab.params.io import from_mapping
    from activecab.simulation.scenario import Scenario
    from activecab.studies.checks import check_params

    origin = f"{task.origin}: point {task.index}"
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in task.base.items()}
    _nest(task.fixed, data)
    _nest(task.inputs, data)
    params = from_mapping(data, origin=origin)
    scen = dict(task.scenario)
    for name, value in {**task.fixed, **task.inputs}.items():
        section, _, key = name.partition(".")
        if section == "scenario":
            scen[key] = value
    try:
        scenario = Scenario.model_validate(scen)
    except ValidationError as err:  # the user's value
        first = err.errors()[0]
        key = ".".join(str(x) for x in first["loc"])
        raise InputError(f"{origin}: scenario.{key}", first.get("input"),
                         first["msg"]) from None
    if check:
        check_params(params, origin, task.controllers)
    return params, scenario


def precheck(spec: SweepSpec) -> list[Task]:
    """Everything that can be checked before a cluster starts; returns the tasks.

    The base parameter file and scenario are read (:func:`tasks`); every point's inputs
    are checked (:func:`point_inputs`) and the sweep is refused when none is valid (a
    fixed value impossible for every point, say); the output names are looked up in the
    summaries of a short run (0.1 s) of the first valid point.

    Parameters
    ----------
    spec : SweepSpec

    Raises
    ------
    InputError
        The first point's refusal when every point is refused, or an output name the
        summary lacks.
    """
    import numpy as np

    from activecab.excitation.motion import LowerFrameMotion
    from activecab.simulation.cascade import Cascade, Settings
    from activecab.simulation.summary import summarize

    all_tasks = tasks(spec)
    valid, first_error = None, None
    for task in all_tasks:
        try:
            valid = point_inputs(task)
            break
        except InputError as err:
            first_error = first_error or err
    if valid is None:
        raise InputError(first_error.where, first_error.value, f"{first_error.allowed} "
                         f"(every one of the {len(all_tasks)} points is refused)")
    params = valid[0]
    n = 2600  # summarize needs a record of at least 2 s
    t = np.arange(n) * 0.001
    zero = np.zeros((n, 3))
    still = LowerFrameMotion(t, zero, zero.copy(), zero.copy(), label="still (check)")
    summaries = {}
    for ctrl in spec.sweep.controllers:
        cascade = Cascade(params, still, ctrl, 0, Settings(settle_s=0.0)).run()
        summaries[ctrl] = summarize(cascade.result(), params, ctrl)
        summaries[ctrl]["wall_time_s"] = cascade.wall_time_s
    for key in spec.sweep.outputs:
        try:
            output_value(summaries, key)
        except InputError as err:
            raise InputError(f"{spec.source}: sweep.outputs", key,
                             f"an output every point has ({err.allowed})") from None
    return all_tasks


def failure_reasons(rows: list[dict]) -> dict[str, int]:
    """How many failed points each reason has (the error without its point's prefix)."""
    import re

    reasons: dict[str, int] = {}
    for r in rows:
        if r.get("error"):
            why = re.sub(r"point \d+: ", "", str(r["error"]))
            reasons[why] = reasons.get(why, 0) + 1
    return dict(sorted(reasons.items(), key=lambda kv: -kv[1]))


def check_out(out: str | Path, resume: bool) -> list[dict]:
    """The rows already in ``out/points.jsonl``; refused unless ``resume``.

    Parameters
    ----------
    out : str or Path
        The sweep's folder.
    resume : bool
    """
    rows = read_points(Path(out) / "points.jsonl")
    if rows and not resume:
        raise InputError("--out", str(out), f"holds a sweep already ({len(rows)} points in "
                         "points.jsonl): pass --resume to continue it, or another folder")
    return rows


def warm_up(client) -> None:
    """Import the package and load the compiled kernels on every worker (a 0.1 s run).

    Parameters
    ----------
    client : distributed.Client
    """
    def _warm():
        from activecab.params import default
        from activecab.simulation.cascade import Settings, simulate
        from activecab.simulation.scenario import Scenario
        from activecab.studies.main_job import build_excitation
        p = default("cabin")
        simulate(p, build_excitation(p, Scenario(duration=0.1, speed=1.0)), "active",
                 settings=Settings(settle_s=0.0))
        return True

    client.run(_warm)


def read_points(path: str | Path) -> list[dict]:
    """The rows of a ``points.jsonl`` (an incomplete last line, from an interruption,
    is ignored).

    Parameters
    ----------
    path : str or Path
    """
    path = Path(path)
    if not path.exists():
        return []
    rows = []
    with path.open(encoding="utf-8", errors="replace") as fh:
        for line in fh:
            try:
                row = json.loads(line)
            except (json.JSONDecodeError, RecursionError):
                continue
            if _well_formed(row):
                rows.append(row)
    return rows


def _well_formed(row) -> bool:
    """A row as :func:`run_point` writes it; anything else is rerun."""
    number = (int, float)
    return (isinstance(row, dict) and isinstance(row.get("key"), str)
            and isinstance(row.get("inputs"), dict) and isinstance(row.get("outputs"), dict)
            and (row.get("error") is None or isinstance(row.get("error"), str))
            and "error" in row
            and all(isinstance(row.get(k), number) and not isinstance(row.get(k), bool)
                    for k in ("wall_time_s", "simulated_s"))
            and all(v is None or (isinstance(v, number) and not isinstance(v, bool))
                    for v in row["outputs"].values()))


def _ends_mid_line(path: Path) -> bool:
    size = path.stat().st_size
    if size == 0:
        return False
    with path.open("rb") as fh:
        fh.seek(size - 1)
        return fh.read(1) != b"\n"


def _json_safe(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


@contextmanager
def cluster_client(scheduler: str | None = None, workers: int | None = None) -> Iterator:
    """A Dask client: to the scheduler at ``scheduler``, or to a new local cluster.

    The local cluster has ``workers`` single-threaded worker processes (default: one per
    core), its dashboard on a free port (``client.dashboard_link``), and is closed on exit.

    Parameters
    ----------
    scheduler : str, optional
        Address of a running scheduler, e.g. ``tcp://10.0.0.5:8786``.
    workers : int, optional
        Worker processes of the local cluster.
    """
    from distributed import Client, LocalCluster

    if scheduler is not None:
        if workers is not None:
            raise InputError("--workers", workers, "not with --scheduler (the scheduler's "
                             "workers run the points)")
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as err:
            raise InputError("--scheduler", scheduler, f"the address of a running Dask "
                             f"scheduler ({err})") from None
        try:
            yield client
        finally:
            client.close()
        return
    n = workers if workers is not None else (os.cpu_count() or 1)
    if n < 1:
        raise InputError("--workers", n, "a whole number >= 1")
    cluster = LocalCluster(processes=True, n_workers=n, threads_per_worker=1,
                           dashboard_address=":0", silence_logs=40)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


@dataclass
class SweepResult:
    """The outcome of :func:`run_sweep`.

    Attributes
    ----------
    rows : list of dict
        One per point of the sweep, in its order (earlier runs included on resume).
    ran : int
        Points run now.
    skipped : int
        Points found done in ``points.jsonl``.
    failed : int
        Rows with an error.
    wall_time_s : float
        Of this call.
    simulated_s : float
        Simulated seconds of the points run now.
    table : Path or None
        The Parquet file.
    """

    rows: list[dict]
    ran: int
    skipped: int
    failed: int
    wall_time_s: float
    simulated_s: float
    table: Path | None = None


def run_sweep(spec: SweepSpec, out: str | Path, client=None, resume: bool = False,
              progress: Callable[[int, int, dict], None] | None = None,
              stop_after: int | None = None) -> SweepResult:
    """Run a sweep's points on a Dask client, appending each result to ``points.jsonl``.

    Parameters
    ----------
    spec : SweepSpec
    out : str or Path
        Output folder (``points.jsonl``, ``results.parquet``).
    client : distributed.Client, optional
        Default: a local cluster (:func:`cluster_client`) for this call.
    resume : bool
        Continue a sweep in ``out``; without it a folder already holding points is refused.
    progress : callable, optional
        ``progress(done, total, row)`` after each point.
    stop_after : int, optional
        Stop (cancelling the rest) after this many points, as an interruption would.
    """
    if client is None:
        with cluster_client() as c:
            return run_sweep(spec, out, c, resume, progress, stop_after)
    from distributed import as_completed

    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise InputError("--out", str(out), f"a writable folder ({err.strerror})") from None
    log = out / "points.jsonl"
    done = {r["key"]: r for r in check_out(out, resume)}
    all_tasks = tasks(spec)
    todo = [t for t in all_tasks if t.key not in done]
    t0 = time.perf_counter()
    ran = 0
    simulated = 0.0
    if todo:
        run_id = uuid.uuid4().hex[:8]  # a cancelled run's keys may linger on the scheduler
        futures = client.map(run_point, todo, key=[f"point-{t.index}-{t.key}-{run_id}"
                                                   for t in todo], pure=False)
        with log.open("a", encoding="utf-8") as fh:
            if _ends_mid_line(log):  # an interruption cut the last line: start a new one
                fh.write("\n")
            stream = as_completed(futures)
            for fut in stream:
                try:
                    row = fut.result()
                except Exception as err:
                    for f in futures:
                        f.cancel()
                    task = todo[futures.index(fut)]
                    raise PointCrashed(f"point {task.index} stopped the sweep with "
                                       f"{type(err).__name__}: {err} (not an input error: "
                                       "a bug; the points done are kept, --resume "
                                       "continues)") from err
                row["outputs"] = {k: _json_safe(v) for k, v in row["outputs"].items()}
                fh.write(json.dumps(row, sort_keys=True) + "\n")
                fh.flush()
                done[row["key"]] = row
                ran += 1
                simulated += row["simulated_s"]
                if progress is not None:
                    progress(len(all_tasks) - len(todo) + ran, len(all_tasks), row)
                if stop_after is not None and ran >= stop_after:
                    for f in futures:
                        f.cancel()
                    break
            os.fsync(fh.fileno())
    rows = [done[t.key] | {"index": t.index} for t in all_tasks if t.key in done]
    result = SweepResult(rows=rows, ran=ran, skipped=len(all_tasks) - len(todo),
                         failed=sum(r["error"] is not None for r in rows),
                         wall_time_s=time.perf_counter() - t0, simulated_s=simulated)
    if len(rows) == len(all_tasks):
        result.table = write_table(rows, spec, out / "results.parquet")
    return result


def write_table(rows: list[dict], spec: SweepSpec, path: str | Path) -> Path:
    """Write the rows as a Parquet table: ``index``, ``key``, the inputs by dotted name,
    the outputs by key, ``wall_time_s`` (the whole point), ``simulated_s``,
    ``loop_wall_s`` (the compiled loops alone), ``error``.

    Parameters
    ----------
    rows : list of dict
    spec : SweepSpec
        Names the columns and is stored in the table's metadata.
    path : str or Path
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    cols: dict[str, list] = {"index": [r["index"] for r in rows],
                             "key": [r["key"] for r in rows]}
    for name in spec.parameters:
        cols[name] = [r["inputs"].get(name) for r in rows]
    for key in spec.sweep.outputs:
        cols[key] = [r["outputs"].get(key) for r in rows]
    cols["wall_time_s"] = [r["wall_time_s"] for r in rows]
    cols["simulated_s"] = [r["simulated_s"] for r in rows]
    cols["loop_wall_s"] = [r.get("loop_wall_s") for r in rows]
    cols["error"] = [r["error"] for r in rows]
    table = pa.table(cols)
    meta = {b"activecab.sweep": json.dumps({"source": spec.source,
                                            "spec": spec.model_dump(exclude={"source",
                                                                             "base_dir"})
                                            }, default=str).encode()}
    table = table.replace_schema_metadata(meta)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp)
    return Path(path)
