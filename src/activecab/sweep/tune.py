"""Tuning a law's design on Dask: Optuna trials of the active cascade.

:func:`tune` searches a law's design parameters (:func:`law_space`: the law's own
``design_space``; for the thesis' law :data:`SPACE`, the PID pole pattern and set-point
weight, the reference low-pass, the heave reference band-pass, the outer-loop bandwidth,
bounded below by the ground-following frequency, :func:`space_for`) for the smallest
seat metric of the active run on one scenario and one or more seeds, with the
constraints of chapters 6 and 8 as penalties:

    J = m (1 + w (max(0, s / s_max - 1) + max(0, q / q_max - 1)
                  + max(0, M_s / M_max - 1) + max(0, T / T_max - 1)))

``m`` the metric (``a8`` the daily exposure A(8) of 2002/44/EC, the largest of the
three axes' weighted r.m.s. with their factors k; ``aw_z`` the weighted vertical r.m.s.
alone; ``dose`` both measures of the directive over their action values, the larger:
max(A(8) / 0.5, VDV / 9.1)), ``s`` the largest cylinder excursion from mid-stroke and
``s_max`` half the stroke, ``q`` the peak total supply flow and ``q_max`` what the pump
and accumulator deliver: ``hydraulics.pump_flow_min`` (the pump's guaranteed flow) plus
``sizing.thesis_accumulator_flow`` (the accumulator of 8.3). ``w`` = :data:`PENALTY`.
M_s is the largest peak sensitivity of the three modes' force loops
(:func:`activecab.control.heave_loop.force_loop_margins`; M_max from
:data:`FORCE_LOOP_PEAK_DB`), which bounds how fast a trial may make them: a faster force
loop isolates better above 5 Hz, up to where the 70 Hz valve leaves it no margin. T is,
when asked (``transmissibility_max`` = T_max), the largest transmissibility of the
nonlinear cascade in sine tests (:func:`activecab.studies.sine_transmissibility.
sine_transmissibility`) over :data:`TRANSMISSIBILITY_BANDS`, the controllers issue's
target bands (heave up to 10 Hz, roll and pitch 3-10 Hz), run once per trial on the first
seed's sensor noise.
With several seeds a trial's J is the mean of each seed's; seeds the search does not see
(``check_seeds``) are run at the end for the start and the best.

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
from typing import Callable, Sequence

import numpy as np

from activecab.errors import InputError
from activecab.params.io import dumps_toml, from_mapping
from activecab.params.schema import ParameterSet
from activecab.simulation.scenario import Scenario
from activecab.sweep.run import Task, run_point

__all__ = ["SPACE", "space_for", "law_space", "check_tune", "PENALTY", "METRICS", "TuneResult",
           "objective", "limits", "tune", "tuned_params", "metric_keys", "metric_value",
           "check_seed_sets", "design_check", "FORCE_LOOP_PEAK_DB", "TRANSMISSIBILITY_BANDS"]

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
#: Bound on each force loop's peak sensitivity max |1 / (1 + L)| (dB): M_s <= 2.5, a
#: Nyquist curve at least 0.4 from -1 (gain margin about 5.5 dB, phase margin 35 deg or
#: more for these loops)
FORCE_LOOP_PEAK_DB = 8.0
#: Sine-test frequencies (Hz) of the transmissibility constraint, per axis
TRANSMISSIBILITY_BANDS = {"heave": tuple(float(f) for f in range(1, 11)),
                          "roll": tuple(float(f) for f in range(3, 11)),
                          "pitch": tuple(float(f) for f in range(3, 11))}
METRICS = ("a8", "aw_z", "dose")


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


def metric_keys(metric: str) -> tuple[str, ...]:
    """The summary outputs a metric is computed from (``active.comfort.*``).

    Parameters
    ----------
    metric : {"a8", "aw_z", "dose"}
    """
    if metric == "dose":
        return ("active.comfort.a8", "active.comfort.vdv_day")
    return (f"active.comfort.{metric}",)


def metric_value(metric: str, values) -> float:
    """The metric from its outputs (:func:`metric_keys`).

    ``dose`` is the directive's two measures each over its action value, the larger:
    max(A(8) / 0.5 m/s^2, VDV / 9.1 m/s^1.75), below 1 when both verdicts are below the
    action value (:mod:`activecab.comfort.directive`).

    Parameters
    ----------
    metric : {"a8", "aw_z", "dose"}
    values : sequence of float
    """
    if metric == "dose":
        from activecab.comfort.directive import ACTION_A8, ACTION_VDV

        return max(values[0] / ACTION_A8, values[1] / ACTION_VDV)
    return float(values[0])


def check_seed_sets(seeds, check_seeds) -> None:
    """Refuse empty or repeated seeds, and check seeds the search sees too.

    Parameters
    ----------
    seeds, check_seeds : sequence of int
    """
    if not seeds:
        raise InputError("--seeds", "", "at least one seed")
    for option, values in (("--seeds", seeds), ("--check-seeds", check_seeds)):
        if any(v < 0 for v in values) or len(set(values)) != len(values):
            raise InputError(option, ",".join(map(str, values)),
                             "whole numbers >= 0, each once")
    shared = sorted(set(seeds) & set(check_seeds))
    if shared:
        raise InputError("--check-seeds", ",".join(map(str, check_seeds)),
                         f"seeds the search does not run on ({shared[0]} is in --seeds)")


def objective(metric: float, stroke_mm: float, flow_lpm: float, stroke_max_mm: float,
              flow_max_lpm: float, design_excess: float = 0.0) -> float:
    """The penalised objective J of the module docstring.

    Parameters
    ----------
    metric : float
        The comfort metric (m/s^2).
    stroke_mm, flow_lpm : float
        Largest excursion from mid-stroke (mm), peak total supply flow (l/min).
    stroke_max_mm, flow_max_lpm : float
        Their limits (:func:`limits`).
    design_excess : float
        The design's own excess over its bounds (:func:`design_check`'s ``excess``).
    """
    excess = max(0.0, stroke_mm / stroke_max_mm - 1.0) + max(0.0, flow_lpm / flow_max_lpm - 1.0)
    return metric * (1.0 + PENALTY * (excess + design_excess))


def design_check(base: dict, values: dict, law: str = "thesis",
                 transmissibility_max: float | None = None, seed: int = 0) -> dict:
    """A trial's design against its bounds: force-loop robustness, transmissibility.

    A Dask task of :func:`tune` (plain data in and out).

    Parameters
    ----------
    base : dict
        The starting parameter set's mapping.
    values : dict
        The trial's ``control`` values.
    law : str
        The registered law the sine tests run.
    transmissibility_max : float, optional
        T_max; None: no sine tests.
    seed : int
        Sensor-noise seed of the sine tests.

    Returns
    -------
    dict
        ``force_loop_peak_db`` (the largest of the modes), ``transmissibility`` (axis to
        the largest over its band, or None), ``excess`` (the penalty's design terms),
        ``error`` (None, or why the design could not be checked).
    """
    from activecab.control.heave_loop import force_loop_margins

    try:
        params = from_mapping({**base, "control": {**base.get("control", {}), **values}},
                              origin="activecab tune")
        peak = max(m["peak_sensitivity_db"] for m in force_loop_margins(params).values())
        excess = max(0.0, 10.0 ** ((peak - FORCE_LOOP_PEAK_DB) / 20.0) - 1.0)
        trans = None
        if transmissibility_max is not None:
            from activecab.studies.sine_transmissibility import sine_transmissibility

            trans = {axis: float(np.max(np.abs(sine_transmissibility(
                params, axis, freqs, law=law, seed=seed))))
                for axis, freqs in TRANSMISSIBILITY_BANDS.items()}
            excess += max(0.0, max(trans.values()) / transmissibility_max - 1.0)
    except (InputError, ValueError, FloatingPointError, np.linalg.LinAlgError) as err:
        return {"force_loop_peak_db": None, "transmissibility": None, "excess": None,
                "error": str(err)}
    return {"force_loop_peak_db": float(peak), "transmissibility": trans,
            "excess": float(excess), "error": None}


@dataclass
class TuneResult:
    """The outcome of :func:`tune`.

    Attributes
    ----------
    metric : str
    start, best : dict
        ``control`` values of the starting design and the best trial.
    start_outputs, best_outputs : dict
        Their ``metric`` (mean over the seeds), ``stroke_mm``, ``flow_lpm`` (the largest),
        ``objective`` (the mean of J), ``feasible``, ``force_loop_peak_db``,
        ``transmissibility`` (:func:`design_check`) and ``per_seed``.
    limits : dict
        ``stroke_max_mm``, ``flow_max_lpm``, ``force_loop_peak_db`` and
        ``transmissibility`` (None when not asked).
    trials : list of dict
        Every trial: ``number``, ``values``, outputs or ``error``.
    wall_time_s : float
    params : ParameterSet
        The tuned parameter set (:func:`tuned_params`).
    seeds, check_seeds : list of int
        The seeds the search ran on, and those it did not see.
    check : dict
        ``start`` and ``best`` on the check seeds (the outputs above, or ``error``).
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
    seeds: list = field(default_factory=list)
    check_seeds: list = field(default_factory=list)
    check: dict = field(default_factory=dict)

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
    """The search space of a law: its own ``design_space``, or (the thesis' law, which has
    none) :func:`space_for` restricted to its ``design_keys``.

    Parameters
    ----------
    params : ParameterSet
    law : str
        A registered law (:mod:`activecab.control.laws`).
    """
    from activecab.control.laws import get_law

    chosen = get_law(law)
    keys = {k.partition(".")[2] for k in chosen.design_keys if k.startswith("control.")}
    own = {k: v for k, v in chosen.design_space.items() if k in keys}
    space = own or {k: v for k, v in space_for(params).items() if k in keys}
    if not space:
        raise InputError("--law", law, "a law with design parameters tune searches (its "
                         f"design_keys among control.{', control.'.join(SPACE)})")
    return space


def check_tune(params: ParameterSet, budget: int = 64, metric: str = "a8",
               space: dict | None = None, law: str = "thesis",
               transmissibility_max: float | None = None) -> dict:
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
    transmissibility_max : float, optional
        The transmissibility bound (finite, > 0).
    """
    if transmissibility_max is not None and not (
            isinstance(transmissibility_max, (int, float))
            and math.isfinite(transmissibility_max) and transmissibility_max > 0):
        raise InputError("--transmissibility", transmissibility_max,
                         "a finite transmissibility bound > 0 (1: no amplification)")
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
         law: str = "thesis", seeds: Sequence[int] | None = None,
         check_seeds: Sequence[int] | None = None,
         transmissibility_max: float | None = None) -> TuneResult:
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
    seeds : sequence of int, optional
        The terrain and sensor seeds every trial runs on (default the scenario's): its
        objective is the mean over them, its stroke and flow the largest.
    check_seeds : sequence of int, optional
        Seeds the search does not see: the start and the best are run on them at the end
        (:attr:`TuneResult.check`).
    transmissibility_max : float, optional
        T_max of the sine-test transmissibility constraint (module docstring); default
        none (the force loops' robustness bound always applies).
    """
    import optuna

    space = check_tune(params, budget, metric, space, law, transmissibility_max)
    seeds = [int(scenario.seed)] if seeds is None else [int(x) for x in seeds]
    check_seeds = [] if check_seeds is None else [int(x) for x in check_seeds]
    check_seed_sets(seeds, check_seeds)
    if settle_s is None:
        from activecab.simulation.cascade import Settings
        settle_s = Settings().settle_s
    start = {k: float(getattr(params.control, k)) for k in space}
    s_max, q_max = limits(params)
    base = _base_mapping(params)
    keys = (*metric_keys(metric), "active.stroke.max_abs_mm", "active.flow.peak_total_lpm")
    n_m = len(keys) - 2
    keys += tuple(k for k in ("active.comfort.a8", "active.comfort.vdv_day") if k not in keys)
    scen = scenario.model_dump()

    def tasks_for(number, vals, seed_list):
        return [Task(number, {f"control.{k}": v for k, v in vals.items()}, {}, base,
                     {**scen, "seed": sd}, ("active",), keys, settle_s, "activecab tune", law)
                for sd in seed_list]

    def checks_for(values_list):
        return [client.submit(design_check, base, {k: v for k, v in vals.items()}, law,
                              transmissibility_max, seeds[0], pure=False)
                for vals in values_list]

    def evaluate(rows, check):
        """Objective over the seeds' rows: the mean of J per seed (None if one failed)."""
        if check["error"] is not None:
            return None, check["error"]
        per_seed = []
        for row in rows:
            out = row["outputs"]
            if row["error"] is not None or not all(
                    out[k] is not None and math.isfinite(out[k]) for k in keys):
                return None, row["error"] or "non-finite output"
            m = metric_value(metric, [out[k] for k in keys[:n_m]])
            s, q = out[keys[n_m]], out[keys[n_m + 1]]
            per_seed.append({"metric": m, "stroke_mm": s, "flow_lpm": q,
                             "a8": out.get("active.comfort.a8"),
                             "vdv_day": out.get("active.comfort.vdv_day")})
        m = float(np.mean([p["metric"] for p in per_seed]))
        s = max(p["stroke_mm"] for p in per_seed)
        q = max(p["flow_lpm"] for p in per_seed)
        j = float(np.mean([objective(p["metric"], p["stroke_mm"], p["flow_lpm"], s_max, q_max,
                                     check["excess"]) for p in per_seed]))
        return {"metric": m, "stroke_mm": s, "flow_lpm": q, "objective": j,
                "feasible": bool(s <= s_max and q <= q_max and check["excess"] == 0.0),
                "force_loop_peak_db": check["force_loop_peak_db"],
                "transmissibility": check["transmissibility"],
                "design_excess": check["excess"], "per_seed": per_seed}, None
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
        tasks = [task for t, vals in zip(asked, values) for task in tasks_for(t.number, vals,
                                                                               seeds)]
        futures = client.map(run_point, tasks, pure=False)
        checks = client.gather(checks_for(values))
        rows = client.gather(futures)
        for i, (trial, vals) in enumerate(zip(asked, values)):
            mine = rows[i * len(seeds):(i + 1) * len(seeds)]
            rec = {"number": trial.number, "values": vals, "error": None,
                   "wall_time_s": float(sum(r["wall_time_s"] for r in mine))}
            result, error = evaluate(mine, checks[i])
            if error is None:
                rec.update(result)
                study.tell(trial, result["objective"])
            else:
                rec["error"] = error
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
        return {k: t[k] for k in ("metric", "stroke_mm", "flow_lpm", "objective", "feasible",
                                  "force_loop_peak_db", "transmissibility", "per_seed")}

    check = {}
    if check_seeds:  # the start and the best on seeds the search did not see
        tasks = tasks_for(-1, start, check_seeds) + tasks_for(-2, best["values"], check_seeds)
        rows = client.gather(client.map(run_point, tasks, pure=False))
        n = len(check_seeds)
        for name, mine, t in (("start", rows[:n], first), ("best", rows[n:], best)):
            design = {"error": None, "excess": t["design_excess"],
                      "force_loop_peak_db": t["force_loop_peak_db"],
                      "transmissibility": t["transmissibility"]}
            result, error = evaluate(mine, design)
            check[name] = result if error is None else {"error": error}
    return TuneResult(metric=metric, start=start, best=dict(best["values"]),
                      start_outputs=outputs(first), best_outputs=outputs(best),
                      limits={"stroke_max_mm": s_max, "flow_max_lpm": q_max,
                              "force_loop_peak_db": FORCE_LOOP_PEAK_DB,
                              "transmissibility": transmissibility_max}, trials=trials,
                      wall_time_s=time.perf_counter() - t0,
                      params=tuned_params(params, best["values"]), seeds=seeds,
                      check_seeds=check_seeds, check=check)
