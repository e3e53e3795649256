"""Tuning the outer-loop design on Dask: Optuna trials of the active cascade.

:func:`tune` searches the outer-loop design parameters of
:class:`~activecab.params.schema.Control` (:data:`SPACE`: the PID pole pattern and
set-point weight, the reference low-pass, the heave reference band-pass, the outer-loop
bandwidth, bounded below by the ground-following frequency, :func:`space_for`) for the
smallest weighted seat acceleration of the active run on one
scenario, with the constraints of chapters 6 and 8 as penalties:

    J = m (1 + w (max(0, s / s_max - 1) + max(0, q / q_max - 1)))

``m`` the metric (``a8`` the daily exposure A(8) of 2002/44/EC, the largest of the
three axes' weighted r.m.s. with their factors k, or ``aw_z`` the weighted vertical r.m.s.
alone), ``s`` the largest cylinder excursion from mid-stroke and
``s_max`` half the stroke, ``q`` the peak total supply flow and ``q_max`` what the pump
and accumulator deliver: ``hydraulics.pump_flow_min`` (the pump's guaranteed flow) plus
``sizing.thesis_accumulator_flow`` (the accumulator of 8.3). ``w`` = :data:`PENALTY`.

The optimiser is Optuna's seeded TPE sampler in ask/tell form. Each round asks as many
trials as the cluster has worker threads, runs them as Dask tasks
(:func:`activecab.sweep.run.run_point`, the sweep's own task), and tells their values in
order, so a seed and a worker count give the same search. The first trial is the
parameter set's own design, so the result can only improve on it. A design the procedure
refuses or a run that fails is a failed trial.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable

from activecab.errors import InputError
from activecab.params.io import dumps_toml, from_mapping
from activecab.params.schema import ParameterSet
from activecab.simulation.scenario import Scenario
from activecab.sweep.run import Task, run_point

__all__ = ["SPACE", "space_for", "law_space", "check_tune", "PENALTY", "METRICS", "TuneResult",
           "objective", "limits", "tune", "tuned_params"]

#: Searched ``control`` keys: (low, high, log scale). The outer bandwidth's lower bound
#: is set per parameter set by :func:`space_for` (None here).
SPACE: dict[str, tuple[float | None, float, bool]] = {
    "outer_bandwidth": (None, 40.0, True),
    "pid_damping": (0.3, 2.0, False),
    "pid_integral_ratio": (0.05, 2.0, True),
    "pid_setpoint_weight": (0.05, 1.0, False),
    "reference_lag_max_deg": (5.0, 80.0, False),
    "heave_hp_hz": (0.05, 2.0, True),
    "heave_lp_hz": (1.0, 30.0, True),
}
PENALTY = 10.0
METRICS = ("a8", "aw_z")


def space_for(params: ParameterSet) -> dict[str, tuple[float, float, bool]]:
    """:data:`SPACE` with the outer bandwidth bounded below by 2 pi ``follow_ground_freq``.

    The outer loops must keep following the lower frame below
    ``sizing.follow_ground_freq`` (0.5 Hz, 4.2.1 and 6.2); a softer loop trades levelling
    for comfort, which the comfort objective alone would always take.

    Parameters
    ----------
    params : ParameterSet
    """
    low = 2.0 * math.pi * params.sizing.follow_ground_freq
    return {k: ((low if lo is None else lo), hi, log) for k, (lo, hi, log) in SPACE.items()}


def limits(params: ParameterSet) -> tuple[float, float]:
    """The constraints: half the stroke (mm) and pump plus accumulator flow (l/min).

    Parameters
    ----------
    params : ParameterSet
    """
    lpm = 60000.0
    return (0.5 * params.geometry.stroke * 1e3,
            (params.hydraulics.pump_flow_min + params.sizing.thesis_accumulator_flow) * lpm)


def objective(metric: float, stroke_mm: float, flow_lpm: float, stroke_max_mm: float,
              flow_max_lpm: float) -> float:
    """The penalised objective J of the module docstring.

    Parameters
    ----------
    metric : float
        The comfort metric (m/s^2).
    stroke_mm, flow_lpm : float
        Largest excursion from mid-stroke (mm), peak total supply flow (l/min).
    stroke_max_mm, flow_max_lpm : float
        Their limits (:func:`limits`).
    """
    excess = max(0.0, stroke_mm / stroke_max_mm - 1.0) + max(0.0, flow_lpm / flow_max_lpm - 1.0)
    return metric * (1.0 + PENALTY * excess)


@dataclass
class TuneResult:
    """The outcome of :func:`tune`.

    Attributes
    ----------
    metric : str
    start, best : dict
        ``control`` values of the starting design and the best trial.
    start_outputs, best_outputs : dict
        Their ``metric``, ``stroke_mm``, ``flow_lpm``, ``objective``, ``feasible``.
    limits : dict
        ``stroke_max_mm``, ``flow_max_lpm``.
    trials : list of dict
        Every trial: ``number``, ``values``, outputs or ``error``.
    wall_time_s : float
    params : ParameterSet
        The tuned parameter set (:func:`tuned_params`).
    """

    metric: str
    start: dict
    best: dict
    start_outputs: dict
    best_outputs: dict
    limits: dict
    trials: list = field(default_factory=list)
    wall_time_s: float = 0.0
    params: ParameterSet | None = None

    @property
    def improvement(self) -> float:
        """Relative reduction of the objective, best against start (0.2 = 20 % lower)."""
        return 1.0 - self.best_outputs["objective"] / self.start_outputs["objective"]

    def toml(self) -> str:
        """The tuned parameter set as a TOML file the other commands take (``--params``)."""
        return dumps_toml(self.params)


def _base_mapping(params: ParameterSet) -> dict:
    data = params.model_dump()
    return {k: v for k, v in data.items() if v is not None}


def tuned_params(params: ParameterSet, values: dict, name: str | None = None) -> ParameterSet:
    """``params`` with the ``control`` values replaced.

    Parameters
    ----------
    params : ParameterSet
    values : dict
        ``control`` key to value.
    name : str, optional
        Name of the new set (default: ``<name>-tuned``).
    """
    data = _base_mapping(params)
    data["control"] = {**data["control"], **values}
    data["name"] = name or f"{params.name}-tuned"
    return from_mapping(data, origin="activecab tune")


def law_space(params: ParameterSet, law: str = "thesis") -> dict:
    """The search space of a law: :func:`space_for` restricted to its ``design_keys``.

    Parameters
    ----------
    params : ParameterSet
    law : str
        A registered law (:mod:`activecab.control.laws`).
    """
    from activecab.control.laws import get_law

    keys = {k.partition(".")[2] for k in get_law(law).design_keys if k.startswith("control.")}
    space = {k: v for k, v in space_for(params).items() if k in keys}
    if not space:
        raise InputError("--law", law, "a law with design parameters tune searches (its "
                         f"design_keys among control.{', control.'.join(SPACE)})")
    return space


def check_tune(params: ParameterSet, budget: int = 64, metric: str = "a8",
               space: dict | None = None, law: str = "thesis") -> dict:
    """Everything :func:`tune` checks before its first trial; returns the search space.

    Run before a cluster is started: the metric, the budget, and the starting design
    within the search space.

    Parameters
    ----------
    params : ParameterSet
    budget : int
        Number of trials (>= 2).
    metric : {"a8", "aw_z"}
    space : dict, optional
        Keys of ``control`` to (low, high, log); default :func:`law_space`.
    law : str
        The law whose design is tuned.
    """
    if metric not in METRICS:
        raise InputError("--metric", metric, f"one of {', '.join(METRICS)}")
    if isinstance(budget, bool) or not isinstance(budget, int) or budget < 2:
        raise InputError("--budget", budget, "a whole number of trials >= 2")
    space = law_space(params, law) if space is None else space
    for k, (lo, hi, _) in space.items():
        v = float(getattr(params.control, k))
        if not lo <= v <= hi:
            raise InputError(f"control.{k}", v, f"within the tuning range [{lo:g}, {hi:g}]")
    return space


def tune(params: ParameterSet, scenario: Scenario, client, budget: int = 64,
         metric: str = "a8", seed: int = 0, settle_s: float | None = None,
         space: dict | None = None,
         progress: Callable[[int, int, dict], None] | None = None,
         law: str = "thesis") -> TuneResult:
    """Tune the outer-loop design with Optuna trials run on a Dask client.

    Parameters
    ----------
    params : ParameterSet
        The starting design (its ``control`` values are trial 0).
    scenario : Scenario
        The excitation every trial runs on.
    client : distributed.Client
    budget : int
        Number of trials (>= 2).
    metric : {"a8", "aw_z"}
        ``a8`` (default) weighs all three axes as the directive does; ``aw_z`` alone
        lets the search trade lateral for vertical comfort.
    seed : int
        Seed of the TPE sampler.
    settle_s : float, optional
        Settling time of each run (s); default that of
        :class:`~activecab.simulation.cascade.Settings`, so ``activecab simulate
        --params`` the tuned file reproduces the best trial.
    space : dict, optional
        Keys of ``control`` to (low, high, log); default :func:`space_for`.
    progress : callable, optional
        ``progress(done, budget, trial)`` after each trial.
    law : str
        The registered law whose design keys are searched (:func:`law_space`).
    """
    import optuna

    space = check_tune(params, budget, metric, space, law)
    if settle_s is None:
        from activecab.simulation.cascade import Settings
        settle_s = Settings().settle_s
    start = {k: float(getattr(params.control, k)) for k in space}
    s_max, q_max = limits(params)
    base = _base_mapping(params)
    keys = (f"active.comfort.{metric}", "active.stroke.max_abs_mm",
            "active.flow.peak_total_lpm")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(direction="minimize", sampler=optuna.samplers.TPESampler(
        seed=seed, n_startup_trials=min(10, max(2, budget // 4)), multivariate=True))
    study.enqueue_trial(start)
    batch = max(1, sum(client.nthreads().values()))
    t0 = time.perf_counter()
    trials: list[dict] = []
    while len(trials) < budget:
        asked = [study.ask() for _ in range(min(batch, budget - len(trials)))]
        values = [{k: t.suggest_float(k, lo, hi, log=log) for k, (lo, hi, log) in space.items()}
                  for t in asked]
        tasks = [Task(t.number, {f"control.{k}": v for k, v in vals.items()}, {}, base,
                      scenario.model_dump(), ("active",), keys, settle_s,
                      "activecab tune", law) for t, vals in zip(asked, values)]
        rows = client.gather(client.map(run_point, tasks, pure=False))
        for trial, vals, row in zip(asked, values, rows):
            rec = {"number": trial.number, "values": vals, "error": row["error"],
                   "wall_time_s": row["wall_time_s"]}
            out = row["outputs"]
            if row["error"] is None and all(out[k] is not None and math.isfinite(out[k])
                                            for k in keys):
                m, s, q = (out[k] for k in keys)
                j = objective(m, s, q, s_max, q_max)
                rec.update(metric=m, stroke_mm=s, flow_lpm=q, objective=j,
                           feasible=bool(s <= s_max and q <= q_max))
                study.tell(trial, j)
            else:
                rec["error"] = rec["error"] or "non-finite output"
                study.tell(trial, state=optuna.trial.TrialState.FAIL)
            trials.append(rec)
            if progress is not None:
                progress(len(trials), budget, rec)
    first = trials[0]
    if first["error"] is not None:
        raise InputError("--params", params.name, f"a design the cascade can run "
                         f"(the starting design failed: {first['error']})")
    done = [t for t in trials if t["error"] is None]
    feasible = [t for t in done if t["feasible"]] or done
    best = min(feasible, key=lambda t: (t["objective"], t["number"]))

    def outputs(t):
        return {k: t[k] for k in ("metric", "stroke_mm", "flow_lpm", "objective", "feasible")}

    return TuneResult(metric=metric, start=start, best=dict(best["values"]),
                      start_outputs=outputs(first), best_outputs=outputs(best),
                      limits={"stroke_max_mm": s_max, "flow_max_lpm": q_max}, trials=trials,
                      wall_time_s=time.perf_counter() - t0,
                      params=tuned_params(params, best["values"]))
