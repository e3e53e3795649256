"""Controllers compared on the same drives: locked, passive and each outer-loop law.

:func:`compare_controllers` builds one excitation per drive (speed x terrain seed), runs
the ``locked`` and ``passive`` variants and the ``active`` one with each named law on it
(:func:`~activecab.studies.main_job.run_main_job`:
the per-run summaries are exactly those of ``summary.json``), and returns a
:class:`Comparison` with one flat row per (variant, speed, seed). It prints and writes
nothing: :mod:`activecab.cli.compare_controllers` does, and
:func:`activecab.report.comparison_report.write_comparison` writes the files.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from activecab.errors import InputError
from activecab.params.schema import ParameterSet
from activecab.simulation.scenario import Scenario, load_scenario
from activecab.studies.main_job import MIN_DURATION_S, build_excitation

__all__ = ["Comparison", "VERDICTS", "worse_verdict", "check_options", "variant_names",
           "compare_controllers", "comparison_row"]

VERDICTS = ("below action value", "above action value", "above limit value")
"""The directive's verdicts, from the best to the worst."""

_MAX_SPEED = 10.0


def worse_verdict(a: str, b: str) -> str:
    """The worse of two verdicts of :data:`VERDICTS`.

    Parameters
    ----------
    a, b : str
    """
    return a if VERDICTS.index(a) >= VERDICTS.index(b) else b


def check_options(params: ParameterSet, laws: Sequence[str] | None,
                  speeds: Sequence[float], seeds: Sequence[int],
                  duration: float | None, options: dict[str, str] | None = None
                  ) -> tuple[str, ...]:
    """Refuse unknown laws, bad speeds, seeds and durations before anything runs.

    Parameters
    ----------
    params : ParameterSet
    laws : sequence of str or None
        Registered law names (``None``: every registered law).
    speeds : sequence of float
        m/s, each > 0 and <= 10.
    seeds : sequence of int
        Each a whole number >= 0.
    duration : float or None
        s, >= 0.1 and <= 7200.
    options : dict, optional
        How the user named each of ``laws``, ``speeds``, ``seeds``, ``duration`` and the
        values as typed (keys ``"laws"`` ...), for the messages; default the Python names.

    Returns
    -------
    tuple of str
        The laws to run.

    Raises
    ------
    InputError
    """
    from activecab.control.laws import law_names

    opt = {"laws": "laws", "speeds": "speeds", "seeds": "seeds", "duration": "duration",
           **(options or {})}
    typed = {k: opt.get(f"{k}_text") for k in ("laws", "speeds", "seeds")}
    names = law_names()
    laws = names if laws is None else tuple(laws)
    if not laws:
        raise InputError(opt["laws"], typed["laws"] or "", f"one or more of "
                         f"{', '.join(names)}, separated by commas")
    for law in laws:
        if not isinstance(law, str) or law not in names:
            raise InputError(opt["laws"], typed["laws"] or law, f"registered laws among "
                             f"{', '.join(names)}, separated by commas; {law!r} is none")
    if len(set(laws)) != len(laws):
        raise InputError(opt["laws"], typed["laws"] or list(laws), "each law once")
    if not speeds:
        raise InputError(opt["speeds"], typed["speeds"] or "", "one or more speeds")
    for v in speeds:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
                or not 0 < v <= _MAX_SPEED:
            raise InputError(opt["speeds"], typed["speeds"] or v, f"m/s, each > 0 and <= "
                             f"{_MAX_SPEED:g}, separated by commas")
    if len(set(speeds)) != len(speeds):
        raise InputError(opt["speeds"], typed["speeds"] or list(speeds), "each speed once")
    if not seeds:
        raise InputError(opt["seeds"], typed["seeds"] or "", "one or more seeds")
    for s in seeds:
        if isinstance(s, bool) or not isinstance(s, int) or s < 0:
            raise InputError(opt["seeds"], typed["seeds"] or s, "whole numbers >= 0, "
                             "separated by commas")
    if len(set(seeds)) != len(seeds):
        raise InputError(opt["seeds"], typed["seeds"] or list(seeds), "each seed once")
    if duration is not None and not MIN_DURATION_S <= duration <= 7200:
        raise InputError(opt["duration"], duration, f"seconds, >= {MIN_DURATION_S:g} and "
                         "<= 7200")
    return laws


@dataclass
class Comparison:
    """The variants on each drive, their summaries and one flat row per run.

    Attributes
    ----------
    params : ParameterSet
    params_source : str or None
        The parameter file, for the provenance.
    laws : tuple of str
    drives : list of dict
        ``speed``, ``seed``, ``duration``, ``label`` of each excitation, in run order (the
        first is the default drive).
    runs : list of dict
        ``variant``, ``hardware``, ``law``, ``speed``, ``seed`` and ``summary`` (the
        variant's part of ``summary.json``, as :func:`~activecab.simulation.summary.summarize`
        gives it) of each run.
    rows : list of dict
        :func:`comparison_row` of each run.
    default_runs : dict of str to TimeSeries
        The time series of the default drive's variants (for the transmissibility).
    model : str
    wall_time_s : float
    transmissibility : dict
        :func:`transmissibility_table` of the default drive.
    """

    params: ParameterSet
    params_source: str | None
    laws: tuple[str, ...]
    drives: list[dict]
    runs: list[dict]
    rows: list[dict]
    default_runs: dict = field(default_factory=dict)
    model: str = ""
    wall_time_s: float = 0.0
    transmissibility: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """The content of ``comparison.json``: provenance, drives, rows and summaries."""
        return {"params": {"name": self.params.name, "base": self.params.base,
                           "file": self.params_source},
                "model": self.model, "laws": list(self.laws), "drives": self.drives,
                "variants": variant_names(self.laws), "rows": self.rows,
                "runs": self.runs, "transmissibility": self.transmissibility,
                "wall_time_s": self.wall_time_s}

    def to_pandas(self):
        """The rows as a ``pandas.DataFrame`` (one per variant, speed and seed)."""
        import pandas as pd

        return pd.DataFrame(self.rows)


def variant_names(laws: Sequence[str]) -> list[str]:
    """``locked``, ``passive`` and ``active:<law>`` for each law, in run order."""
    return ["locked", "passive", *(f"active:{law}" for law in laws)]


def comparison_row(summary: dict, variant: str, law: str | None, speed: float,
                   seed: int) -> dict:
    """One flat row of the comparison from a variant's summary.

    Parameters
    ----------
    summary : dict
        The variant's part of ``summary.json``.
    variant : str
        ``locked``, ``passive`` or ``active:<law>``.
    law : str or None
        The outer-loop law (``None`` for locked and passive).
    speed : float
        m/s.
    seed : int
        Terrain and sensor seed.

    Returns
    -------
    dict
        A(8) and daily VDV with axis and verdict, the combined verdict (the worse of the
        two), a_w per axis, max stroke, mean and peak total flow and supply power, the
        valve saturation fraction (``None`` without valves in the loop), the warnings
        count.
    """
    c = summary["comfort"]
    sat = summary.get("force", {}).get("valve_saturated_fraction")
    return {"variant": variant, "hardware": variant.partition(":")[0], "law": law,
            "speed_m_s": float(speed), "seed": int(seed),
            "a8_m_s2": c["a8"], "a8_axis": c["a8_axis"], "a8_verdict": c["a8_verdict"],
            "vdv_day_m_s175": c["vdv_day"], "vdv_axis": c["vdv_axis"],
            "vdv_verdict": c["vdv_verdict"],
            "verdict": worse_verdict(c["a8_verdict"], c["vdv_verdict"]),
            **{f"aw_{ax}": c[f"aw_{ax}"] for ax in ("x", "y", "z", "roll", "pitch")},
            "max_stroke_mm": max(summary["stroke"]["max_abs_mm"]),
            "mean_total_lpm": summary["flow"]["mean_total_lpm"],
            "peak_total_lpm": summary["flow"]["peak_total_lpm"],
            "mean_supply_kw": summary["power"]["mean_supply_kw"],
            "peak_supply_kw": summary["power"]["peak_supply_kw"],
            "valve_saturated_fraction": sat,
            "warnings": len(summary.get("warnings", []))}


#: frequencies (Hz) of the transmissibility table; the band its maxima are taken over
TRANSMISSIBILITY_HZ = (1.0, 2.0, 3.0, 5.0, 8.0, 10.0)
TRANSMISSIBILITY_BAND_HZ = (3.0, 10.0)
#: bins whose ordinary coherence is below this are not counted in the band's maximum: the
#: output there is mostly not the lower frame's doing (the other axes, the sensors)
COHERENCE_MIN = 0.5
_AXIS_SERIES = {"heave": ("z_l", "z_e"), "roll": ("phi_l", "phi"), "pitch": ("theta_l", "theta")}


def transmissibility_table(params: ParameterSet, runs: dict, segment_s: float = 10.0) -> dict:
    """Simulated and predicted transmissibility of each variant, per axis.

    Simulated: the H1 estimate (:func:`activecab.comfort.spectra.transmissibility`, Welch
    segments of ``segment_s``) from the lower frame's heave, roll and pitch to the upper
    frame's, with its ordinary coherence, at :data:`TRANSMISSIBILITY_HZ` (nearest bin),
    and its maximum over the bins of :data:`TRANSMISSIBILITY_BAND_HZ` (those nearest its
    ends included) whose coherence is at least :data:`COHERENCE_MIN`. Predicted: the law's linear model
    (:attr:`activecab.control.interface.Law.transmissibility`), where the law has one.

    Parameters
    ----------
    params : ParameterSet
    runs : dict of str to TimeSeries
        Variant name (``locked``, ``passive``, ``active:<law>``) to its series.
    segment_s : float

    Returns
    -------
    dict
        ``{"f_hz": [...], "band_hz": [lo, hi], "coherence_min": c, "variants": {variant:
        {axis: {"simulated": [...], "coherence": [...], "simulated_max_band": x or None
        (no coherent bin), "coherent_fraction_band": x, "predicted": [...] or None,
        "predicted_max_band": x or None}}}}`` (magnitudes, upper over lower).
    """
    from activecab.comfort.spectra import transmissibility
    from activecab.control.laws import get_law

    lo, hi = TRANSMISSIBILITY_BAND_HZ
    f_band = np.linspace(lo, hi, 141)
    out = {"f_hz": list(TRANSMISSIBILITY_HZ), "band_hz": [lo, hi],
           "coherence_min": COHERENCE_MIN, "variants": {}}
    for variant, ts in runs.items():
        fs = 1.0 / float(ts.t[1] - ts.t[0])
        hw, _, law_name = variant.partition(":")
        predict = get_law(law_name).transmissibility if law_name else None
        rows = {}
        for axis, (lower, upper) in _AXIS_SERIES.items():
            tr = transmissibility(ts[lower], ts[upper], fs, segment_s)
            mag = tr.magnitude
            nearest = [int(np.argmin(np.abs(tr.f - f))) for f in TRANSMISSIBILITY_HZ]
            half = 0.5 * float(tr.f[1] - tr.f[0])  # the bins nearest the band's ends in
            band = (tr.f >= lo - half) & (tr.f <= hi + half)
            coherent = band & (tr.coherence >= COHERENCE_MIN)
            row = {"simulated": [float(mag[i]) for i in nearest],
                   "coherence": [float(tr.coherence[i]) for i in nearest],
                   "simulated_max_band": float(mag[coherent].max()) if coherent.any()
                   else None,
                   "coherent_fraction_band": float(coherent.sum() / band.sum()),
                   "predicted": None, "predicted_max_band": None}
            if predict is not None:
                row["predicted"] = [float(v) for v in np.abs(predict(
                    params, axis, np.array(TRANSMISSIBILITY_HZ)))]
                row["predicted_max_band"] = float(np.abs(predict(params, axis, f_band)).max())
            rows[axis] = row
        out["variants"][variant] = rows
    return out


def compare_controllers(params: ParameterSet, laws: Sequence[str] | None = None,
                        speeds: Sequence[float] = (1.0,), seeds: Sequence[int] = (0,),
                        duration: float | None = None,
                        scenario: Scenario | str | None = None, settings=None,
                        progress: Callable[[dict], None] | None = None,
                        params_source: str | None = None,
                        options: dict[str, str] | None = None) -> Comparison:
    """Run locked, passive and each law (active) on the same drives.

    Each drive (every speed with every seed) is one synthetic excitation of the scenario;
    all variants run on it with that seed as the sensor seed too, as ``activecab simulate
    --speed V --seed N`` does.

    Parameters
    ----------
    params : ParameterSet
    laws : sequence of str, optional
        Registered law names; default every registered law.
    speeds : sequence of float
        m/s.
    seeds : sequence of int
    duration : float, optional
        s; default the scenario's (the forest scenario: 60 s).
    scenario : Scenario or str, optional
        Default the built-in ``forest``; a measured excitation is refused.
    settings : Settings, optional
    progress : callable, optional
        Called after each run with ``{"index", "total", "variant", "speed", "seed",
        "wall_time_s"}``.
    params_source : str, optional
        The parameter file, for the provenance.
    options : dict, optional
        Option names as typed, for the messages (:func:`check_options`).

    Returns
    -------
    Comparison

    Raises
    ------
    InputError
        Before anything runs: an unknown law, a bad speed, seed or duration.
    """
    from activecab.studies.main_job import run_main_job

    start = time.perf_counter()
    laws = check_options(params, laws, speeds, seeds, duration, options)
    scenario = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    if scenario.excitation is not None:
        raise InputError("scenario", scenario.name, "a synthetic scenario (the drives are "
                         "speeds and seeds of the synthetic track)")
    drives, runs, rows, default_runs, model = [], [], [], {}, ""
    total = len(speeds) * len(seeds) * (2 + len(laws))
    index = 0
    for speed in speeds:
        for seed in seeds:
            motion = build_excitation(params, scenario, duration=duration, speed=speed,
                                      seed=seed)
            drives.append({"speed": float(speed), "seed": int(seed),
                           "duration": float(motion.t[-1]), "label": motion.label})
            jobs = [(("locked", "passive"), "thesis", None)]
            jobs += [(("active",), law, law) for law in laws]
            for variants, law, law_name in jobs:
                for ctrl in variants:
                    t0 = time.perf_counter()
                    job = run_main_job(params, motion, (ctrl,), seed=seed, settings=settings,
                                       params_source=params_source, law=law)
                    model = job.summary["model"]
                    variant = ctrl if law_name is None else f"{ctrl}:{law_name}"
                    summary = job.summary[ctrl]
                    runs.append({"variant": variant, "hardware": ctrl, "law": law_name,
                                 "speed": float(speed), "seed": int(seed),
                                 "summary": summary})
                    rows.append(comparison_row(summary, variant, law_name, speed, seed))
                    if len(drives) == 1:
                        default_runs[variant] = job.runs[ctrl]
                    index += 1
                    if progress is not None:
                        progress({"index": index, "total": total, "variant": variant,
                                  "speed": float(speed), "seed": int(seed),
                                  "wall_time_s": time.perf_counter() - t0})
    return Comparison(params=params, params_source=params_source, laws=laws, drives=drives,
                      runs=runs, rows=rows, default_runs=default_runs, model=model,
                      wall_time_s=time.perf_counter() - start,
                      transmissibility=transmissibility_table(params, default_runs))
