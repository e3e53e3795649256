"""``activecab hydraulics``: the chapter-5 studies (actuator models, force loop, flow)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from activecab.cli._common import add_json_option, add_overwrite_option, add_params_options, dumps, params_from

if TYPE_CHECKING:
    from activecab.studies.hydraulics import ForceLoop, HydraulicsReport


def register(sub) -> None:
    parser = sub.add_parser("hydraulics", help="hydraulic actuator models, IMC force loop "
                            "and flow demand (thesis chapter 5)")
    add_params_options(parser)
    add_json_option(parser, "the studies' results as JSON")
    parser.add_argument("--out", metavar="DIR", default=None,
                        help="write the figures (PNG) into DIR (default: no figures)")
    add_overwrite_option(parser)
    parser.set_defaults(run=_run)


def _loop(fl: ForceLoop) -> dict:
    return {"lambda_s": fl.lam, "order": fl.order, "ts_s": fl.ts,
            "bandwidth_hz": fl.bandwidth_hz, "bandwidth_model_only_hz": fl.bandwidth_model_hz,
            "filter_bandwidth_hz": fl.filter_bandwidth_hz,
            "gain_at_bandwidth_nonlinear": fl.gain_at_bandwidth_nonlinear, "stable": fl.stable,
            "max_pole_radius": fl.max_pole_radius,
            "tracking": [{"freq_hz": t.freq_hz, "amplitude_n": t.amplitude_n, "gain": t.gain,
                          "phase_deg": t.phase_deg, "max_abs_voltage_v": t.max_abs_voltage_v}
                         for t in fl.tracking]}


def summary(rep: HydraulicsReport) -> dict:
    """The JSON summary of a :class:`HydraulicsReport` (SI unless the key names a unit)."""
    lin = rep.linearisation
    return {
        "params": rep.params, "base": rep.base, "model": rep.model,
        "excitation": "synthetic: valve steps and sines, force sines (no measured data)",
        "mass_per_cylinder_kg": rep.mass_kg,
        "valve": {"corner_hz": rep.valve.corner_hz},
        "end_stop": {"max_overshoot_m": rep.end_stop.max_overshoot_m,
                     "max_abs_velocity_at_stop_m_s": rep.end_stop.v_at_stop_max,
                     "leave_delay_s": rep.end_stop.leave_delay_s},
        "bulk_modulus": {"resonance_hz": rep.bulk.resonance_hz},
        "linearisation": {"point": lin.point, "coefficients": lin.coefficients,
                          "fd_max_rel_error": lin.fd_max_rel_error,
                          "step_small_v": lin.small.step_v, "step_large_v": lin.large.step_v,
                          "step_error_small": lin.small.error_p_l,
                          "step_error_small_velocity": lin.small.error_v,
                          "step_error_large": lin.large.error_p_l,
                          "step_error_large_velocity": lin.large.error_v},
        "real_valve": {"cd": rep.real_valve.cd, "rated_flow_lpm": rep.real_valve.rated_flow_lpm,
                       "open_loop_max_diff": {
                           "x_m": rep.real_valve.max_diff["x"],
                           "v_m_s": rep.real_valve.max_diff["v"],
                           "pa_pa": rep.real_valve.max_diff["pa"],
                           "pb_pa": rep.real_valve.max_diff["pb"],
                           "force_n": rep.real_valve.max_diff["force"]}},
        "force_loop": _loop(rep.force_loop),
        "force_loop_thesis": _loop(rep.force_loop_thesis),
        "flow_demand": [{"freq_hz": r.freq_hz, "peak_extend_lpm": r.peak_extend_lpm,
                         "peak_retract_lpm": r.peak_retract_lpm,
                         "kinematic_extend_lpm": r.kinematic_extend_lpm,
                         "hit_end_stop": r.hit_end_stop,
                         "saturated_fraction": r.saturated_fraction}
                        for r in rep.flow_demand],
        "flow_total_four_cylinders_lpm": rep.flow_total_peak_lpm,
        "pump_lpm": list(rep.pump_lpm),
        "integrator": {"method": "ROS2 (Rosenbrock, order 2, L-stable)",
                       "dt_s": rep.convergence.dt, "dt_ref_s": rep.convergence.dt_ref,
                       "max_force_diff_rel": rep.convergence.max_force_diff_rel,
                       "max_x_diff_m": rep.convergence.max_x_diff_m},
        "notes": rep.notes,
    }


def _hz(value: float) -> str:
    """A frequency with at most 4 significant digits and one decimal (``32.0``, ``1013``)."""
    return f"{value:.0f}" if abs(value) >= 1000 else f"{value:.1f}"


_ORDER_NAMES = {"order1": "first-order", "order2": "second-order"}


def _print(rep: HydraulicsReport, s: dict) -> None:
    lin = s["linearisation"]
    print(f"hydraulics of parameter set {rep.params!r} (base {rep.base}); one cylinder "
          f"carrying {rep.mass_kg:g} kg")
    print("  valve corner (-3 dB, unit-gain spool model): " + ", ".join(
        f"{_ORDER_NAMES.get(k, k)} {v:.1f} Hz" for k, v in s["valve"]["corner_hz"].items()))
    print(f"  end stop: overshoot {rep.end_stop.max_overshoot_m * 1e3:.3g} mm, leaves the stop "
          f"{rep.end_stop.leave_delay_s * 1e3:.1f} ms after the command reverses")
    print("  oil-column resonance: " + ", ".join(
        f"{_hz(v)} Hz at bulk modulus {float(k.partition('=')[2]):.3g} Pa"
        if k.startswith("beta=") else f"{k} {_hz(v)} Hz" for k, v in rep.bulk.resonance_hz.items()))
    print(f"  linearisation (U_q {lin['point']['u_v']:.4f} V, P_Lq "
          f"{lin['point']['p_l_pa'] / 1e5:.2f} bar): finite-difference Jacobian relative error "
          f"{lin['fd_max_rel_error']:.1e}; "
          f"step {lin['step_small_v']:g} V error {lin['step_error_small'] * 100:.2g} % (P_L), "
          f"step {lin['step_large_v']:g} V error {lin['step_error_large'] * 100:.3g} %")
    rv = rep.real_valve
    print(f"  5.5.1 valve: C_d {rv.cd:.4f}, rated {rv.rated_flow_lpm:.1f} l/min; open loop "
          f"max |dP_A| {rv.max_diff['pa'] / 1e5:.2f} bar, |dx| {rv.max_diff['x'] * 1e3:.2f} mm")
    for key, label in (("force_loop", "default"), ("force_loop_thesis", "thesis")):
        fl = s[key]
        tr = "; ".join(f"{t['freq_hz']:g} Hz gain {t['gain']:.3f} phase "
                       f"{t['phase_deg']:.1f} deg |U| <= {t['max_abs_voltage_v']:.2f} V"
                       for t in fl["tracking"])
        print(f"  force loop ({label}, lambda {fl['lambda_s'] * 1e3:.2f} ms): bandwidth "
              f"{fl['bandwidth_hz']:.2f} Hz (filter alone {fl['filter_bandwidth_hz']:.2f} Hz, "
              f"nonlinear gain there {fl['gain_at_bandwidth_nonlinear']:.3f}); {tr}")
    print("  flow demand at 7500 N (l/min per cylinder):  freq  extend  retract")
    for r in rep.flow_demand:
        print(f"    {r.freq_hz:4.1f} Hz  {r.peak_extend_lpm:6.1f}  {r.peak_retract_lpm:6.1f}"
              f"{'  (end stop)' if r.hit_end_stop else ''}")
    print(f"  four cylinders: {rep.flow_total_peak_lpm:.0f} l/min (thesis ~600) vs pump "
          f"{rep.pump_lpm[0]:.0f}-{rep.pump_lpm[1]:.0f} l/min")
    print(f"  integrator: dt {rep.convergence.dt:g} s vs {rep.convergence.dt_ref:g} s: "
          f"max force difference {rep.convergence.max_force_diff_rel:.2%} of the amplitude")


def _run(args) -> int:
    from activecab.outputs import OutputFolder
    from activecab.studies.hydraulics import run_all

    params = params_from(args)
    folder = None if args.out is None else OutputFolder(args.out, args.overwrite)
    rep = run_all(params)
    s = summary(rep)
    if folder is not None:
        from activecab.report.hydraulics_figures import hydraulics_figures

        with folder as out:
            s["figures"] = [str(folder.path(p)) for p in hydraulics_figures(rep, out)]
    if args.json:
        print(dumps(s))
    else:
        _print(rep, s)
        if folder is not None:
            print(f"  figures written to {args.out}")
    return 0
