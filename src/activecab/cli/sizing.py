"""``activecab sizing``: pump, accumulator, valve and sensors; ``sizing accumulator``.

``activecab sizing [--from DIR] [--params FILE] [--catalogue FILE] [--json] [--out DIR]``
sizes everything from the flows in ``DIR/flows.parquet`` or ``DIR/flows.csv`` (format in
:mod:`activecab.sizing.flow`) or, without ``--from``, from the thesis' flow demand (5.5.3,
8.3). ``activecab sizing accumulator --delta-volume-l V [--p-min-bar P1] [--p-max-bar P2]
[--precharge-ratio R] [--margin M] [--exponent N] [--efficiency E] [--json]`` sizes one
bladder accumulator. JSON keys name their unit (``_l_min``, ``_bar``, ``_l``, ``_kw``,
``_hz``); pressures are gauge.
"""

from __future__ import annotations

from activecab.cli._common import add_json_option, add_overwrite_option, add_params_options, dumps, params_from
from activecab.names import CONFIGURATIONS

_LPM, _BAR, _L = 60000.0, 1e-5, 1e3


def register(sub) -> None:
    parser = sub.add_parser(
        "sizing", help="size pump, accumulator, valve and sensors (5.5.3, 7, 8)",
        description="Size the hardware from a flow record (--from DIR: DIR/flows.parquet or flows.csv "
        "with columns time_s,q1_m3_s,...,q4_m3_s[,f1_n,...,f4_n]; optional "
        "DIR/summary.json) or, without --from, from the thesis' flow demand. "
        "'sizing accumulator' sizes one accumulator.")
    add_params_options(parser)
    parser.add_argument("--from", dest="from_dir", metavar="DIR", default=None,
                        help="directory holding flows.parquet or flows.csv (default: the thesis' inputs)")
    parser.add_argument("--catalogue", metavar="FILE", default=None,
                        help="TOML with [[valve]] and/or [[sensor]] entries (default: the "
                             "shipped example numbers)")
    parser.add_argument("--thesis-steps", action="store_true",
                        help="also print the thesis' accumulator walk-through (8.3, its "
                             "numbers beside ours; default: only without --from, where the "
                             "sizing is the thesis' own)")
    add_json_option(parser, "the sizing as JSON")
    parser.add_argument("--out", metavar="DIR", default=None,
                        help="also write DIR/sizing.json and DIR/sizing.txt (default: print only)")
    add_overwrite_option(parser)
    parser.set_defaults(run=_run)
    verbs = parser.add_subparsers(dest="verb", parser_class=type(parser),
                                  metavar="{accumulator}")
    acc = verbs.add_parser("accumulator", help="size one bladder accumulator "
                           "(ideal and real gas)")
    # own destinations, so that options given before 'accumulator' are not reset
    acc.add_argument("--config", dest="acc_config", choices=CONFIGURATIONS, default=None,
                     help="named default configuration (default: cabin)")
    acc.add_argument("--params", dest="acc_params", metavar="FILE", default=None,
                     help="TOML file overriding the defaults (default: none)")
    acc.add_argument("--delta-volume-l", type=float, required=True, metavar="V",
                     help="oil volume to deliver in l (required, no default)")
    acc.add_argument("--p-min-bar", type=float, default=None, metavar="P1",
                     help="minimum working pressure, gauge (default hydraulics.p_min_work)")
    acc.add_argument("--p-max-bar", type=float, default=None, metavar="P2",
                     help="maximum working pressure, gauge (default hydraulics.P_s)")
    acc.add_argument("--precharge-ratio", type=float, default=None, metavar="R",
                     help="precharge / p_min (default sizing.precharge_ratio)")
    acc.add_argument("--margin", type=float, default=None, metavar="M",
                     help="design margin, 0.2 = 20 %% (default sizing.design_margin)")
    acc.add_argument("--exponent", type=float, default=None, metavar="N",
                     help="polytropic exponent (default sizing.polytropic_exponent)")
    acc.add_argument("--efficiency", type=float, default=None, metavar="E",
                     help="efficiency factor in (0, 1] (default sizing.efficiency)")
    add_json_option(acc, "the accumulator's sizing as JSON", dest="acc_json")
    acc.set_defaults(run=_run_accumulator)


# ---- JSON presenters ------------------------------------------------------------------

def accumulator_json(res) -> dict:
    """The JSON of an :class:`~activecab.sizing.accumulator.AccumulatorResult`."""
    s = res.spec
    out = {
        "delta_volume_l": s.delta_volume * _L, "p_min_bar": s.p_min * _BAR,
        "p_max_bar": s.p_max * _BAR, "precharge_ratio": s.precharge_ratio,
        "precharge_bar": res.precharge_pa * _BAR,
        "polytropic_exponent": s.polytropic_exponent, "efficiency": s.efficiency,
        "margin": s.margin, "p_atm_bar": s.p_atm * _BAR,
        "gas_temperature_k": s.gas_temperature, "pressures": "gauge",
        "pressure_ratio_absolute": res.pressure_ratio, "f": res.f,
        "precharge_factor": res.precharge_factor,
        "volume_l": res.volume_m3 * _L,
        "volume_with_margin_l": res.volume_with_margin_m3 * _L,
        "gas_volume_at_p_min_l": res.gas_volume_min_m3 * _L,
        "gas_volume_at_p_max_l": res.gas_volume_max_m3 * _L,
        "limits_ok": res.limits_ok,
        "limits": [{"name": c.name, "value": c.value, "limit": c.limit, "ok": c.ok,
                    "reason": c.reason} for c in res.limits],
        "model": "ideal gas p V^n = const through precharge, p_max, p_min (thesis 8.3)",
        "real_gas": {},
    }
    for proc, r in res.real_gas.items():
        out["real_gas"][proc] = {
            "volume_l": r.volume_m3 * _L,
            "volume_with_margin_l": r.volume_with_margin_m3 * _L,
            "effective_exponent": r.effective_exponent,
            "density_kg_m3": {"precharge": r.density_kg_m3[0], "p_min": r.density_kg_m3[1],
                              "p_max": r.density_kg_m3[2]},
            "temperature_k": {"precharge": r.temperature_k[0], "p_min": r.temperature_k[1],
                              "p_max": r.temperature_k[2]},
            "compressibility": {"precharge": r.compressibility[0],
                                "p_min": r.compressibility[1],
                                "p_max": r.compressibility[2]},
            "isentropic_exponent_at_mean_pressure": r.mean_isentropic_exponent,
            "model": "nitrogen, Span et al. 2000 equation of state (CoolProp)"}
    return out


def _per_cyl(a) -> list:
    return [float(v) * _LPM for v in a]


def study_json(st) -> dict:
    """The JSON of a :class:`~activecab.studies.sizing.SizingStudy`."""
    f, p = st.flows, st.power
    pump = {}
    for key, d in st.pump.items():
        w = d.worst_event
        pump[key] = {
            "pump_flow_l_min": d.pump_flow_m3_s * _LPM,
            "pump_power_kw": st.pump_power_w[key] / 1e3,
            "peak_deficit_l_min": d.peak_deficit_m3_s * _LPM,
            "time_fraction_in_deficit": d.time_fraction,
            "events": len(d.events),
            "worst_event": None if w is None else {
                "start_s": w.start_s, "duration_s": w.duration_s,
                "volume_l": w.volume_m3 * _L, "peak_deficit_l_min": w.peak_deficit_m3_s
                * _LPM},
            "storage_volume_l": d.storage_m3 * _L,
            "suffices": d.peak_deficit_m3_s == 0.0,
        }
    return {
        "provenance": st.provenance,
        "inputs": st.inputs,
        "flows": {
            "duration_s": f.duration_s,
            "per_cylinder": {
                "peak_extension_l_min": _per_cyl(f.peak_extension),
                "peak_retraction_l_min": _per_cyl(f.peak_retraction),
                "mean_while_extending_l_min": _per_cyl(f.mean_extension_while),
                "mean_while_retracting_l_min": _per_cyl(f.mean_retraction_while),
                "mean_abs_l_min": _per_cyl(f.mean_abs)},
            "total": {
                "supply_mean_l_min": f.supply_mean * _LPM,
                "supply_peak_l_min": f.supply_peak * _LPM,
                "extension_mean_l_min": f.extension_total_mean * _LPM,
                "extension_peak_l_min": f.extension_total_peak * _LPM,
                "retraction_mean_l_min": f.retraction_total_mean * _LPM,
                "retraction_peak_l_min": f.retraction_total_peak * _LPM},
        },
        "power": {
            "supply_pressure_bar": p.supply_pressure_pa * _BAR,
            "supply_mean_kw": p.supply_mean / 1e3, "supply_peak_kw": p.supply_peak / 1e3,
            "delivered_mean_kw": None if p.delivered_mean is None else p.delivered_mean
            / 1e3,
            "delivered_peak_kw": None if p.delivered_peak is None else p.delivered_peak
            / 1e3,
            "efficiency": p.efficiency},
        "pump": pump,
        "accumulator": {
            "delta_volume_l": st.accumulator_delta_volume_m3 * _L,
            "basis": st.accumulator_basis,
            "result": None if st.accumulator is None else accumulator_json(st.accumulator),
        },
        "thesis_accumulator_steps": [
            {"step": s.step, "formula": s.formula, "thesis": s.thesis,
             "computed": s.computed, "unit": s.unit, "note": s.note}
            for s in st.thesis_steps],
        "valve": _valve_json(st.valve_requirement, st.valves),
        "valve_at_max_supply": _valve_json(st.valve_requirement_max_supply,
                                           st.valves_max_supply),
        "sensors": {
            "requirements": {k: {"loop": r.loop, "unit": r.unit,
                                 "bandwidth_hz": r.bandwidth_hz,
                                 "bandwidth_basis": r.bandwidth_basis,
                                 "loop_sample_rate_hz": r.sample_rate_hz,
                                 "resolution": r.resolution,
                                 "resolution_basis": r.resolution_basis,
                                 "accuracy": r.accuracy, "range_max": r.range_max}
                             for k, r in st.sensor_requirements.items()},
            "verdicts": [{"name": v.name, "kind": v.kind, "verdict": v.verdict,
                          "checks": [{"name": c.name, "required": c.required,
                                      "available": c.available, "unit": c.unit,
                                      "ok": c.ok, "reason": c.reason} for c in v.checks],
                          "notes": list(v.notes)} for v in st.sensors],
        },
    }


def _valve_json(req, verdicts) -> dict:
    return {
        "requirement": {
            "loop_bandwidth_hz": req.loop_bandwidth_hz,
            "bandwidth_multiple": req.bandwidth_multiple,
            "frequency_hz": req.frequency_hz,
            "supply_pressure_bar": req.supply_pressure_pa * _BAR,
            "spool_fraction_max": req.spool_fraction_max,
            "static_force_n": req.static_force_n,
            "static_load_pressure_bar": req.static_load_pressure_pa * _BAR,
            "demands": [{"direction": d.direction, "flow_l_min": d.flow_m3_s * _LPM,
                         "force_n": d.force_n, "drop_bar_per_landing": d.drop_pa * _BAR}
                        for d in req.demands]},
        "passing": [v.name for v in verdicts if v.passes],
        "verdicts": [{"name": v.name, "source": v.source, "passes": v.passes,
                      "failures": list(v.failures),
                      "checks": [{"name": c.name, "required": c.required,
                                  "available": c.available, "unit": c.unit, "ok": c.ok,
                                  "margin": c.margin, "reason": c.reason}
                                 for c in v.checks]}
                     for v in verdicts],
    }


# ---- text presenters ------------------------------------------------------------------

def accumulator_text(res) -> list[str]:
    """Lines describing an accumulator result."""
    s = res.spec
    lines = [f"  delivers {s.delta_volume * _L:.4g} l between {s.p_max * _BAR:g} and "
             f"{s.p_min * _BAR:g} bar (gauge), precharge {res.precharge_pa * _BAR:.4g} bar",
             f"  ideal gas, n = {s.polytropic_exponent:g}: a = {res.pressure_ratio:.4g} "
             f"(absolute), "
             f"f = {res.f:.4g}, V_0 = {res.volume_m3 * _L:.3f} l, with "
             f"{s.margin * 100:g} % margin {res.volume_with_margin_m3 * _L:.3f} l"]
    for proc, r in res.real_gas.items():
        lines.append(f"  real nitrogen, {proc}: V_0 = {r.volume_m3 * _L:.3f} l, with "
                     f"margin {r.volume_with_margin_m3 * _L:.3f} l (effective n "
                     f"{r.effective_exponent:.3g}, Z at p_max {r.compressibility[2]:.3f})")
    lines += [f"  bladder: {c.reason} [{'ok' if c.ok else 'FAIL'}]" for c in res.limits]
    return lines


def study_text(st, thesis_steps: bool = True) -> str:
    """The human-readable report of a sizing study.

    Parameters
    ----------
    st : SizingStudy
    thesis_steps : bool
        Include the thesis' accumulator walk-through (8.3), step by step.
    """
    f, p, pv = st.flows, st.power, st.provenance
    out = [f"hardware sizing, parameter set {pv['params']!r}; flows: {pv['flows']}",
           "", "flows (l/min, per cylinder 1 FL, 2 FR, 3 RL, 4 RR)"]
    fmt = lambda a: " ".join(f"{v * _LPM:7.1f}" for v in a)  # noqa: E731
    out += [f"  peak extension      {fmt(f.peak_extension)}",
            f"  peak retraction     {fmt(f.peak_retraction)}",
            f"  mean while extending{fmt(f.mean_extension_while)}",
            f"  mean |q|            {fmt(f.mean_abs)}",
            f"  total supply: mean {f.supply_mean * _LPM:.1f}, peak "
            f"{f.supply_peak * _LPM:.1f} l/min",
            f"power at {p.supply_pressure_pa * _BAR:g} bar: supply mean "
            f"{p.supply_mean / 1e3:.1f} kW, peak {p.supply_peak / 1e3:.1f} kW"
            + ("" if p.delivered_mean is None else
               f"; delivered mean {p.delivered_mean / 1e3:.2f} kW, peak "
               f"{p.delivered_peak / 1e3:.2f} kW"), "", "pump"]
    for key, d in st.pump.items():
        w = d.worst_event
        verdict = "suffices" if w is None else (
            f"short by up to {d.peak_deficit_m3_s * _LPM:.1f} l/min, "
            f"{d.time_fraction * 100:.0f} % of the time; worst event "
            f"{w.volume_m3 * _L:.3f} l in {w.duration_s:.3g} s; storage needed "
            f"{d.storage_m3 * _L:.3f} l")
        out.append(f"  {d.pump_flow_m3_s * _LPM:g} l/min "
                   f"({st.pump_power_w[key] / 1e3:.0f} kW at {p.supply_pressure_pa * _BAR:g}"
                   f" bar): {verdict}")
    out += ["", f"accumulator ({st.accumulator_basis})"]
    out += accumulator_text(st.accumulator) if st.accumulator else \
        ["  none needed: the pump covers the demand"]
    if thesis_steps:
        out += ["", "thesis 8.3 accumulator steps (thesis | computed)"]
    for s in (st.thesis_steps if thesis_steps else ()):
        th = "-" if s.thesis is None else f"{s.thesis:g}"
        out.append(f"  {s.step:<24} {s.formula:<44} {th:>7} | {s.computed:9.4g} {s.unit}")
        out.append(f"      {s.note}")
    req = st.valve_requirement
    out += ["", f"valve: >= {req.frequency_hz:g} Hz at -3 dB and 90 deg "
            f"({req.bandwidth_multiple:g} x {req.loop_bandwidth_hz:g} Hz force loop); "
            f"supply {req.supply_pressure_pa * _BAR:g} bar; static load "
            f"{req.static_force_n:.0f} N = {req.static_load_pressure_pa * _BAR:.1f} bar "
            "on A_A"]
    for d in req.demands:
        out.append(f"  {d.direction}: {d.flow_m3_s * _LPM:.1f} l/min at "
                   f"{d.drop_pa * _BAR:.1f} bar per landing (force {d.force_n:.0f} N)")
    for v in st.valves:
        out.append(f"  {'PASS' if v.passes else 'FAIL'}  {v.name}")
        out += [f"        {c.reason}" for c in v.checks]
    r2 = st.valve_requirement_max_supply
    passing = [v.name for v in st.valves_max_supply if v.passes]
    out.append(f"  at the full supply {r2.supply_pressure_pa * _BAR:g} bar "
               f"({r2.demands[0].drop_pa * _BAR:.1f} / {r2.demands[1].drop_pa * _BAR:.1f} "
               f"bar per landing): passing {', '.join(passing) if passing else 'none'}")
    out += ["", "sensors"]
    for v in st.sensors:
        out.append(f"  {v.verdict.upper():<7} {v.name} ({v.kind})")
        out += [f"        {c.reason}" for c in v.checks]
        out += [f"        note: {n}" for n in v.notes]
    out += ["", f"catalogues: {pv['valves_catalogue']}; {pv['sensors_catalogue']}"]
    return "\n".join(out)


# ---- commands -------------------------------------------------------------------------

def _run(args) -> int:
    from activecab.outputs import OutputFolder, write_text
    from activecab.sizing.catalogue import load_catalogue
    from activecab.sizing.flow import read_flow_dir
    from activecab.studies.sizing import sizing_study

    params = params_from(args)
    folder = None if args.out is None else OutputFolder(args.out, args.overwrite)
    flows = read_flow_dir(args.from_dir) if args.from_dir is not None else None
    study = sizing_study(params, flows, load_catalogue(args.catalogue))
    text = study_text(study, thesis_steps=args.thesis_steps or args.from_dir is None)
    data = dumps(study_json(study))
    if folder is not None:
        with folder as out:
            write_text(out / "sizing.json", data + "\n")
            write_text(out / "sizing.txt", text + "\n")
    print(data if args.json else text)
    return 0


def _run_accumulator(args) -> int:
    import math

    from activecab.errors import InputError
    from activecab.params import resolve
    from activecab.sizing.accumulator import AccumulatorSpec, size_accumulator

    params = resolve(args.acc_config or args.config, args.acc_params or args.params)
    for flag, value in (("--delta-volume-l", args.delta_volume_l),
                        ("--p-min-bar", args.p_min_bar), ("--p-max-bar", args.p_max_bar)):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise InputError(flag, value, "a finite number > 0 (" + flag.rsplit("-", 1)[1]
                             + (", gauge)" if "bar" in flag else ")"))
    scale = lambda v, k: None if v is None else v * k  # noqa: E731
    spec = AccumulatorSpec.from_params(
        params, args.delta_volume_l / _L, p_min=scale(args.p_min_bar, 1e5),
        p_max=scale(args.p_max_bar, 1e5), precharge_ratio=args.precharge_ratio,
        margin=args.margin, polytropic_exponent=args.exponent, efficiency=args.efficiency)
    res = size_accumulator(spec)
    if args.json or args.acc_json:
        out = accumulator_json(res)
        out["provenance"] = {"params": params.name, "base": params.base}
        print(dumps(out))
    else:
        print("bladder accumulator")
        print("\n".join(accumulator_text(res)))
    return 0
