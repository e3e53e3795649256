"""The model comparison of thesis 3.10: the detailed multibody model against the 3-DOF one.

:func:`compare_models` runs, on the ``frame`` configuration as the thesis does,

- the sine cases of 3.10.3 (15 N m roll and pitch, 10 N heave, gravity compensated, at
  0.5, 1, 2, 3 Hz) on both models: amplitude ratio and phase difference (figs. 3.8-3.10);
- the valve-closed behaviour (figs. 3.6-3.7): cylinders locked, lower frame in a roll and
  a heave sine, for the lower frame driven with the right acceleration and by overwriting
  qpos/qvel alone;
- the drive check (:func:`~activecab.mechanics.multibody.compare.drive_check`);
- the time-step convergence: one case again at half the MuJoCo step;
- the motions the 3-DOF model neglects, next to eqs. 3.1-3.4;
- 3.10.3 repeated with the base moving (with ``base_params``, the ``cabin``
  configuration): the lower frame in a lateral and a longitudinal sine acceleration of
  0.5 m/s^2 at the same frequencies, the cylinders without force, gravity off; the
  upper frame's roll and pitch on both models and by hand
  (:func:`~activecab.mechanics.multibody.compare.base_sine_response`).

It returns a :class:`ModelComparison`; :func:`summary` turns it into the JSON the CLI
prints. Nothing here prints or writes files.
"""

from __future__ import annotations

import cmath
import math
import time
from dataclasses import dataclass, field, replace

from activecab import __version__
from activecab.mechanics.multibody.compare import (BASE_ACCELERATION, BASE_AXES,
                                                   THESIS_AMPLITUDES, THESIS_FREQUENCIES_HZ,
                                                   BaseSineResponse, DriveCheck, Neglected,
                                                   SineResponse, ValveClosed,
                                                   base_sine_response, drive_check,
                                                   neglected_motions, sine_response,
                                                   valve_closed)
from activecab.mechanics.multibody.linkage import BushingRates, bushing_rates
from activecab.mechanics.multibody.model import Numerics
from activecab.params import provenance
from activecab.params.schema import ParameterSet

__all__ = ["ModelComparison", "compare_models", "summary", "VALVE_CLOSED_CASES"]

AXES = ("roll", "pitch", "heave")
# lower-frame sines for the valve-closed runs (figs. 3.6-3.7 print no amplitude): a roll
# of 5 deg and a heave of 50 mm at 1 Hz, inside the forwarder's measured range (chapter 6)
VALVE_CLOSED_CASES = (("roll", math.radians(5.0), 1.0), ("heave", 0.05, 1.0))


@dataclass(frozen=True)
class ModelComparison:
    """Everything :func:`compare_models` computed (SI units)."""

    params: ParameterSet
    numerics: Numerics
    duration_s: float
    cases: list[SineResponse]
    valve: list[ValveClosed]
    drive: DriveCheck
    convergence: dict
    neglected: Neglected
    bushings: BushingRates
    wall_s: float
    base: list[BaseSineResponse] = field(default_factory=list)
    base_params: ParameterSet | None = None


def compare_models(params: ParameterSet, numerics: Numerics = Numerics(),
                   freqs=THESIS_FREQUENCIES_HZ, axes=AXES, duration: float = 16.0,
                   convergence_case: tuple[str, float] = ("roll", 1.0),
                   progress=None, base_params: ParameterSet | None = None,
                   base_excitations=tuple(BASE_AXES)) -> ModelComparison:
    """Run the comparison of 3.10 (see the module docstring).

    Parameters
    ----------
    params : ParameterSet
        Normally the ``frame`` configuration (3.10.3 compares the frame alone).
    numerics : Numerics
        The MuJoCo settings; the convergence case reruns with half the step.
    freqs, axes : sequence
        The cases; default the thesis' four frequencies on the three axes.
    duration : float
        Simulated time per case (s); the fit uses the last >= 4 s.
    convergence_case : (axis, freq_hz)
    progress : callable, optional
        Called as ``progress(done, total, label)`` after each case (``label`` names it).
    base_params : ParameterSet, optional
        A set with a cabin for the base-excitation cases (the frame alone has its CG at O,
        so no moment arises); none run without it.
    base_excitations : sequence
        Their excitations (``"lateral"``, ``"longitudinal"``), each at every frequency.
    """
    t0 = time.perf_counter()
    axis, freq = convergence_case
    n_sine = len(axes) * len(freqs)
    n_valve = 2 * len(VALVE_CLOSED_CASES)
    extra = not any(a == axis and f == freq for a in axes for f in freqs)
    n_base = 0 if base_params is None else len(base_excitations) * len(freqs)
    total = n_sine + n_valve + 2 + int(extra) + n_base
    done = 0

    def tick(label: str) -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, total, label)

    cases = []
    for a in axes:
        for f in freqs:
            cases.append(sine_response(params, a, f, duration=duration, numerics=numerics))
            tick(f"{a} sine {f:g} Hz")
    valve = []
    for a, amp, f in VALVE_CLOSED_CASES:
        for d in ("feedforward", "overwrite"):
            valve.append(valve_closed(params, a, amp, f, drive=d, numerics=numerics))
            tick(f"valve closed, {a} {f:g} Hz ({d})")
    drive = drive_check(params, numerics=numerics)
    tick("drive check")
    base = next((c for c in cases if c.axis == axis and c.freq_hz == freq), None)
    if base is None:
        base = sine_response(params, axis, freq, duration=duration, numerics=numerics)
        tick(f"{axis} sine {freq:g} Hz")
    half = sine_response(params, axis, freq, duration=duration,
                         numerics=replace(numerics, timestep=numerics.timestep / 2))
    tick(f"{axis} sine {freq:g} Hz at half the time step (convergence)")
    conv = {"axis": axis, "freq_hz": freq, "timestep_s": numerics.timestep,
            "half_timestep_s": numerics.timestep / 2,
            "amplitude": base.detailed.amplitude, "amplitude_half": half.detailed.amplitude,
            "amplitude_change_rel": abs(half.detailed.amplitude / base.detailed.amplitude
                                        - 1.0),
            "phase_change_deg": abs(math.degrees(half.detailed.phase
                                                 - base.detailed.phase)),
            "closure_pos_m": base.closure_pos_m, "closure_pos_half_m": half.closure_pos_m}
    base = []
    if base_params is not None:
        for e in base_excitations:
            for f in freqs:
                base.append(base_sine_response(base_params, e, f, duration=duration,
                                               numerics=numerics))
                tick(f"{e} base sine {f:g} Hz")
    return ModelComparison(params, numerics, duration, cases, valve, drive, conv,
                           neglected_motions(params), bushing_rates(params),
                           time.perf_counter() - t0, base, base_params)


def _units(axis: str) -> str:
    return "m" if axis == "heave" else "rad"


def _base_summary(result: ModelComparison) -> dict | None:
    """The base-excitation cases, or None when none ran."""
    if result.base_params is None:
        return None
    rows = []
    for c in result.base:
        s, ref = c.simplified, c.reference
        rows.append({
            "excitation": c.excitation, "response": c.response, "freq_hz": c.freq_hz,
            "acceleration_amplitude_m_s2": c.acceleration_amplitude,
            "amplitude_simplified_rad": s.amplitude,
            "phase_simplified_deg": math.degrees(s.phase),
            "amplitude_detailed_rad": c.detailed.amplitude,
            "phase_detailed_deg": math.degrees(c.detailed.phase),
            "amplitude_by_hand_rad": abs(ref),
            "phase_by_hand_deg": math.degrees(cmath.phase(ref)),
            "amplitude_ratio": c.amplitude_ratio, "phase_diff_deg": c.phase_diff_deg,
            "detailed_over_by_hand": c.detailed.amplitude / abs(ref) if ref else None,
            "cross_amplitude_detailed_rad": c.cross_detailed,
            "max_relative_displacement_mm": c.max_relative_mm,
            "max_relative_yaw_deg": c.max_yaw_deg,
            "fit_rms_residual_rel_detailed": c.detailed.rms_residual / c.detailed.amplitude,
            "closure_max_position_m": c.closure_pos_m,
            "closure_max_orientation_rad": c.closure_ang_rad,
            "sim_s_per_wall_s": c.sim_s_per_wall_s})
    bp = result.base_params
    return {"cases": rows, "params": bp.name, "base": bp.base,
            "overrides": provenance(bp),
            "excitation": "synthetic: the lower frame translating in a lateral (y, right) "
                          "or longitudinal (x, backward) sine acceleration of "
                          f"{result.base[0].acceleration_amplitude if result.base else BASE_ACCELERATION:g}"
                          " m/s^2, faded in over 3 s, held over 1 ms on both models; no "
                          "rotation",
            "conditions": "cabin configuration, gravity off (environment.g = 0: with it "
                          "the cab on its bushings alone tips), cylinders without force: "
                          "roll and pitch held by the bushings alone",
            "phase": "of the angle against sin(w t) of the base acceleration",
            "by_hand": "+/- m_cab h_cab a / (k - I_O w^2 + i d w): the cabin's inertial "
                       "moment about O on the lumped bushings (base_reference)",
            "models": {"simplified": "3-DOF nonlinear model with the base's horizontal "
                                     "acceleration (Dist.A_X, A_Y), RK4 1 ms",
                       "detailed": f"MuJoCo {_mujoco_version()} multibody linkage, lower "
                                   "frame driven in six axes"}}


def summary(result: ModelComparison) -> dict:
    """The JSON-ready summary: cases, neglected motions, closure, time step, provenance,
    and the base-excitation cases (``base_excitation``, None when none ran)."""
    p = result.params
    cases = [{"axis": c.axis, "freq_hz": c.freq_hz,
              "input_amplitude": c.input_amplitude,
              "input_unit": "N" if c.axis == "heave" else "N m",
              "amplitude_simplified": c.simplified.amplitude,
              "amplitude_detailed": c.detailed.amplitude,
              "amplitude_unit": _units(c.axis),
              "amplitude_ratio": c.amplitude_ratio, "phase_diff_deg": c.phase_diff_deg,
              "max_longitudinal_mm": c.max_x_mm, "max_lateral_mm": c.max_y_mm,
              "max_yaw_deg": c.max_yaw_deg,
              "max_cylinder_inclination_deg": c.max_inclination_deg,
              "fit_rms_residual_rel_detailed": c.detailed.rms_residual / c.detailed.amplitude,
              "closure_max_position_m": c.closure_pos_m,
              "closure_max_orientation_rad": c.closure_ang_rad}
             for c in result.cases]
    n = result.neglected
    valve = [{"axis": v.axis, "freq_hz": v.freq_hz, "lower_amplitude": v.amplitude,
              "unit": _units(v.axis), "drive": v.drive,
              "max_follow_error": v.max_follow_error,
              "max_follow_error_rel": v.max_follow_error_rel} for v in result.valve]
    d = result.drive
    b = result.bushings
    speeds = [c.sim_s_per_wall_s for c in result.cases]
    return {
        "cases": cases,
        "neglected": {"max_longitudinal_mm": n.max_longitudinal_mm,
                      "max_lateral_mm": n.max_lateral_mm, "max_yaw_deg": n.max_yaw_deg,
                      "max_cylinder_inclination_deg": n.max_cylinder_inclination_deg,
                      "workspace": "all poses with every cylinder within +/- stroke/2 "
                                   "(+1 mm), roll and pitch within their limits, "
                                   f"{n.grid_points} grid points",
                      "worst_poses": n.worst_poses,
                      "at_roll_limit": n.at_roll_limit, "at_pitch_limit": n.at_pitch_limit,
                      "at_heave_limits": n.at_heave_limits,
                      "thesis_formulas_on_this_geometry": n.thesis_formulas,
                      "thesis_printed": n.thesis_printed},
        "valve_closed": valve,
        "drive_check": {"lower_roll_amplitude_rad": d.amplitude_rad, "freq_hz": d.freq_hz,
                        "upper_roll_simplified_rad": d.simplified_amplitude_rad,
                        "upper_roll_detailed_rad": {k: {f"{ts:g}": a for ts, a in v.items()}
                                                    for k, v in d.detailed_amplitude_rad.items()},
                        "ratio_to_simplified": d.ratio_to_simplified},
        "loop_closure": {"max_position_m": max(c.closure_pos_m for c in result.cases),
                         "max_orientation_rad": max(c.closure_ang_rad for c in result.cases)},
        "timestep": result.convergence,
        "bushings": {"k_lateral_N_m_per_rad": b.k_lateral,
                     "k_longitudinal_N_m_per_rad": b.k_longitudinal,
                     "d_lateral_N_m_s_per_rad": b.d_lateral,
                     "d_longitudinal_N_m_s_per_rad": b.d_longitudinal,
                     "lumped_stiffness_z_phi_theta": b.stiffness,
                     "lumped_damping_z_phi_theta": b.damping,
                     "units": "row/col z (N/m), phi, theta (N m/rad); damping per s"},
        "speed_sim_s_per_wall_s": {"min": min(speeds), "max": max(speeds),
                                   "note": "stepping with 1 ms force updates and 5 ms "
                                           "sampling of state, closure and extras"},
        "base_excitation": _base_summary(result),
        "wall_s": result.wall_s,
        "provenance": {"params": p.name, "base": p.base, "overrides": provenance(p),
                       "models": {"simplified": "3-DOF nonlinear model (3.15-3.36), RK4 "
                                                "1 ms, gravity compensated by the static "
                                                "forces",
                                  "detailed": f"MuJoCo {_mujoco_version()} multibody "
                                              "linkage, gravity compensated (gravcomp)"},
                       "excitation": "synthetic: virtual-input sines of 3.10.3 "
                                     f"({THESIS_AMPLITUDES}), faded in over 3 s, "
                                     "allocated by A_eq^+ (4.2), lower frame at rest",
                       "numerics": {k: v for k, v in result.numerics.__dict__.items()},
                       "duration_s": result.duration_s,
                       "activecab": __version__},
    }


def _mujoco_version() -> str:
    import mujoco

    return mujoco.__version__
