"""The main job (thesis chapter 6): the variants on one excitation, and their results.

:func:`run_main_job` builds the excitation of a scenario (synthetic and seeded, or a
measured file), runs the requested controllers on it (``locked``, ``passive``,
``active``) and returns their time series and ``summary.json`` content; it prints and
writes nothing (:mod:`activecab.cli.simulate` does).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

from activecab import excitation
from activecab.errors import InputError
from activecab.excitation.motion import LowerFrameMotion
from activecab.params.schema import ParameterSet
from activecab.control.laws import DEFAULT_LAW
from activecab.simulation.cascade import CONTROLLERS, Cascade, Settings, run_with_controller
from activecab.simulation.plants import plant_class, plant_names
from activecab.simulation.results import TimeSeries
from activecab.simulation.scenario import Scenario
from activecab.simulation.summary import comfort_of, summarize
from activecab.simulation.units import summary_units

__all__ = ["MainJob", "PLANTS", "MIN_DURATION_S", "build_excitation", "run_main_job"]

MIN_DURATION_S = 0.1
"""Shortest run (s): five outer-loop samples of the thesis' 50 Hz."""


@dataclass
class MainJob:
    """Runs of several controllers on one excitation.

    Attributes
    ----------
    motion : LowerFrameMotion
    runs : dict of str to TimeSeries
    summary : dict
        The content of ``summary.json``.
    comfort : dict of str to ComfortResult
        The seat comfort of each run.
    """

    motion: LowerFrameMotion
    runs: dict[str, TimeSeries]
    summary: dict
    comfort: dict


def build_excitation(params: ParameterSet, scenario: Scenario, csv: str | None = None,
                     duration: float | None = None, speed: float | None = None,
                     seed: int | None = None, columns: dict[str, str] | None = None
                     ) -> LowerFrameMotion:
    """The lower frame's motion of a scenario, with command-line overrides.

    Parameters
    ----------
    params : ParameterSet
    scenario : Scenario
    csv : str, optional
        A measured file; overrides the scenario's excitation.
    duration, speed : float, optional
        Override the scenario's (s, m/s).
    seed : int, optional
        Overrides the scenario's terrain seed.
    columns : dict, optional
        Column names of a measured file (:func:`activecab.excitation.measured.load_csv`).
    """
    if duration is not None and not MIN_DURATION_S <= duration <= 7200:
        raise InputError("--duration", duration, f"seconds, >= {MIN_DURATION_S:g} (a few "
                         "outer-loop samples) and <= 7200")
    if csv is not None:  # a measured file given directly: all of it unless told otherwise
        return _measured(params, csv, duration, columns, "--duration")
    if scenario.excitation is not None:
        return _measured(params, scenario.excitation, scenario.duration if duration is None
                         else duration, columns, "--duration" if duration is not None else
                         f"scenario {scenario.name!r}: scenario.duration")
    duration = scenario.duration if duration is None else duration
    speed = scenario.speed if speed is None else speed
    if speed is not None and not 0 < speed <= 10:
        raise InputError("--speed", speed, "m/s, > 0 and <= 10")
    return excitation.build(params, duration=duration, speed=speed,
                            seed=scenario.seed if seed is None else seed)


def _measured(params, csv, duration, columns, option):
    """A measured excitation; a duration longer than the file is refused as ``option``."""
    try:
        return excitation.build(params, csv=csv, duration=duration, columns=columns)
    except InputError as err:
        if err.where == "duration":
            raise InputError(option, err.value, f"{err.allowed} of {csv}") from None
        if err.where == "columns":
            raise InputError("--columns", err.value, err.allowed) from None
        raise


PLANTS = plant_names()


def run_main_job(params: ParameterSet, motion: LowerFrameMotion, controllers=CONTROLLERS,
                 seed: int = 0, settings: Settings | None = None,
                 progress: Callable[[str, float, float], None] | None = None,
                 params_source: str | None = None, plant: str = "simplified",
                 law=DEFAULT_LAW, law_name: str | None = None) -> MainJob:
    """Run each controller on the motion and summarise.

    Parameters
    ----------
    params : ParameterSet
    motion : LowerFrameMotion
    controllers : sequence of str
        Any of ``locked``, ``passive``, ``active``.
    seed : int
        Sensor-noise seed.
    settings : Settings, optional
    progress : callable, optional
        ``progress(controller, t, t_end)``.
    params_source : str, optional
        File the parameters came from, for the provenance.
    plant : {"simplified", "detailed"}
        The 3-DOF model or the MuJoCo linkage (:mod:`activecab.simulation.plants`).
    law : str or object
        The law of the ``active`` variant: a registry name (:mod:`activecab.control.laws`)
        or an object with ``update(t, measurements) -> forces`` (a Python law,
        :class:`~activecab.simulation.cascade.OuterController`, run one outer sample at a
        time; :func:`activecab.api.resolve_law` makes one from ``module:Class``).
    law_name : str, optional
        The law's name in the summary (default: the registry name, or the Python law's
        class).
    """
    if plant not in PLANTS:
        raise InputError("--plant", plant, f"one of {', '.join(PLANTS)}")
    model = plant_class(plant).model
    runs, per, comfort = {}, {}, {}
    wall0 = time.perf_counter()
    sim_wall = 0.0
    python_law = None if isinstance(law, str) else law
    if law_name is None:
        law_name = law if python_law is None else (
            f"{type(law).__module__}.{type(law).__qualname__}")
    for ctrl in controllers:
        if python_law is not None and ctrl == "active":
            cascade = Cascade(params, motion, ctrl, seed, settings, plant=plant)
            run_with_controller(cascade, python_law)
        else:
            cascade = Cascade(params, motion, ctrl, seed, settings, plant=plant,
                              law=law if python_law is None else DEFAULT_LAW)
            cascade.run(progress=None if progress is None else
                        (lambda t, t_end, c=ctrl: progress(c, t, t_end)))
        sim_wall += cascade.wall_time_s
        runs[ctrl] = cascade.result()
        if python_law is not None and ctrl == "active":
            runs[ctrl].attrs["law"] = law_name
        comfort[ctrl] = comfort_of(runs[ctrl], params)
        per[ctrl] = summarize(runs[ctrl], params, ctrl, comfort[ctrl])
        per[ctrl]["wall_time_s"] = cascade.wall_time_s
    meta = dict(motion.meta)
    simulated = len(controllers) * (motion.t[-1] + (settings or Settings()).settle_s)
    summary = {
        "excitation": {"kind": meta.get("kind"), "seed": meta.get("seed"),
                       "speed": meta.get("speed_m_s"), "duration": float(motion.t[-1]),
                       "label": motion.label, "file": meta.get("file")},
        "params": {"name": params.name, "base": params.base, "file": params_source},
        "model": model,
        "plant": plant,
        "law": {"name": law_name, "kind": "registered" if python_law is None else "python"},
        "sensor_seed": seed,
        **per,
        "wall_time_s": time.perf_counter() - wall0,
        "sim_seconds_per_wall_second": simulated / sim_wall if sim_wall > 0 else None,
    }
    summary["units"] = summary_units(summary)  # every leaf's unit, by dotted key
    return MainJob(motion=motion, runs=runs, summary=summary, comfort=comfort)
