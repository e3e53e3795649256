"""The hardware sizing study (thesis 5.5.3, 7, 8): pump, accumulator, valve and sensors.

:func:`sizing_study` takes a flow record (:class:`~activecab.sizing.flow.FlowSeries`, e.g.
read from a simulation directory) or, without one, the thesis' own flow demand, and
returns a :class:`SizingStudy`: flows and power, the deficit against the pump, the
accumulator for the worst deficit, the valve requirement with the catalogue's verdicts, the
sensor requirements with theirs, and the thesis' accumulator steps recomputed
(:func:`thesis_accumulator_steps`).
"""

from __future__ import annotations

from dataclasses import dataclass

from activecab import __version__
from activecab.params import ParameterSet
from activecab.sizing.accumulator import (GAL_US, AccumulatorResult, AccumulatorSpec,
                                          f_factor, ideal_volume, implied_exponent,
                                          isentropic_exponent, size_accumulator)
from activecab.sizing.catalogue import Catalogue, load_catalogue
from activecab.sizing.flow import (FlowSeries, FlowStats, PowerStats, PumpDeficit,
                                   flow_stats, power_stats, pump_deficit, thesis_demand)
from activecab.sizing.sensors import (SensorRequirement, SensorVerdict, check_sensor,
                                      sensor_requirements)
from activecab.sizing.valve import (ValveRequirement, ValveVerdict, check_valve,
                                    model_valve, valve_requirement)

__all__ = ["THESIS_8_3", "ThesisStep", "SizingStudy", "sizing_study",
           "thesis_accumulator_steps"]

#: the numbers section 8.3 prints, for comparison only (never used as inputs)
THESIS_8_3 = {"precharge_bar": 117.0, "delta_volume_l": 1.33, "delta_volume_gal": 0.352,
              "f": 0.2629, "volume_gal": 1.663, "volume_l": 6.3,
              "volume_with_margin_l": 7.5, "shortage_l_min": 320.0,
              "accumulator_flow_actual_l_min": 380.0}

_LPM = 60000.0


@dataclass(frozen=True)
class ThesisStep:
    """One step of 8.3's accumulator sizing: the thesis' number next to ours."""

    step: str
    formula: str
    thesis: float | None
    computed: float
    unit: str
    note: str


def thesis_accumulator_steps(params: ParameterSet) -> tuple[ThesisStep, ...]:
    """Recompute 8.3's accumulator sizing step by step and explain where it differs.

    The thesis' inputs: ``sizing.thesis_accumulator_flow`` (400 l/min) for
    ``sizing.thesis_event_duration`` (0.2 s), p_min = ``hydraulics.p_min_work`` (130 bar),
    p_max = ``hydraulics.P_s`` (240 bar), precharge ``sizing.precharge_ratio`` (0.9)
    p_min. 8.3 works in gauge bar (a = 240/130) and reads n "from graph based on average
    pressure"; the steps show the exponent its f implies, the factor its volume implies,
    and the answers of the ideal gas (n = 1.4) and of real nitrogen.
    """
    h, z = params.hydraulics, params.sizing
    T = THESIS_8_3
    p1, p2 = h.p_min_work, h.P_s
    p0 = z.precharge_ratio * p1
    dv = z.thesis_accumulator_flow * z.thesis_event_duration
    a = p2 / p1
    n_ideal = z.polytropic_exponent
    f_ideal = f_factor(a, n_ideal)
    n_gauge = implied_exponent(a, T["f"])
    atm = z.p_atm
    n_abs = implied_exponent((p2 + atm) / (p1 + atm), T["f"])
    kappa = isentropic_exponent(0.5 * (p1 + p2) + atm, z.gas_temperature)
    e_phys = (p1 / p0) ** (1.0 / n_gauge)
    v_phys = dv * e_phys / T["f"]
    e_implied = T["volume_l"] * 1e-3 * T["f"] / dv
    eta_implied = e_phys / e_implied
    spec = AccumulatorSpec.from_params(params, dv)
    acc = size_accumulator(spec)
    rg_ad, rg_sc = acc.real_gas["adiabatic"], acc.real_gas["slow_charge"]
    kin = pump_deficit(thesis_demand(params, "kinematic"), h.pump_flow_min)
    rect = pump_deficit(thesis_demand(params, "rectangular"), h.pump_flow_min)
    v_kin = ideal_volume(kin.storage_m3, *spec.absolute(), n_ideal)
    cyl_vol = h.A_A * params.geometry.stroke
    q_acc, t_ev = z.thesis_accumulator_flow * _LPM, z.thesis_event_duration
    q_cyl = z.thesis_peak_flow_cylinder * _LPM
    q_cyl_vol = z.thesis_peak_flow_cylinder * t_ev
    q_tot, q_pmin, q_pmax = 4 * q_cyl, h.pump_flow_min * _LPM, h.pump_flow_max * _LPM
    return (
        ThesisStep("precharge", f"p_0 = {z.precharge_ratio:g} p_min", T["precharge_bar"],
                   p0 / 1e5, "bar", "8.3 then also prints 'precharge ... 0.9 * 150 = 135 "
                   "bar', a leftover with p_min = 150 bar; 130 bar is used throughout"),
        ThesisStep("delta_volume", f"dV = Q t = {q_acc:g} l/min x {t_ev:g} s",
                   T["delta_volume_l"], dv * 1e3, "l",
                   f"= {dv / GAL_US:.4g} US gal (thesis 0.352); 'volume per second' in 8.3 "
                   f"is the volume in the {t_ev:g} s event"),
        ThesisStep("delta_volume_flow_used", f"pump deficit {q_tot:g} - {q_pmin:g} l/min",
                   T["accumulator_flow_actual_l_min"], q_tot - q_pmin, "l/min",
                   f"8.3 rounds 380 up to 400 l/min; with {q_tot - q_pmin:g} l/min dV = "
                   f"{rect.storage_m3 * 1e3:.4g} l. 8.3's 'shortage of 320 l/min' is "
                   f"against the pump's {q_pmax:g} l/min, the 400 l/min against its "
                   f"{q_pmin:g}"),
        ThesisStep("delta_volume_kinematic", "dV of the stated motion (uniform "
                   f"acceleration over the stroke in {t_ev:g} s)", None,
                   kin.storage_m3 * 1e3, "l",
                   f"the motion 8.3 states has mean flow half its peak: each cylinder "
                   f"takes A_A x stroke = {cyl_vol * 1e3:.3g} l, {4 * cyl_vol * 1e3:.3g} l "
                   f"in total, of which {kin.storage_m3 * 1e3:.3g} l exceeds the "
                   f"{q_pmin:g} l/min pump; Q t = {q_cyl:g} l/min x {t_ev:g} s = "
                   f"{q_cyl_vol * 1e3:.3g} l per cylinder would need "
                   f"{q_cyl_vol / cyl_vol:.2g} strokes; the ideal n = {n_ideal:g} "
                   f"accumulator for it is V_0 = {v_kin * 1e3:.3g} l"),
        ThesisStep("pressure_ratio", "a = p_max / p_min", None, a, "1",
                   "gauge pressures, as 8.3; absolute "
                   f"{(p2 + atm) / (p1 + atm):.4g}"),
        ThesisStep("f_ideal_adiabatic", f"f = 1 - (1/a)^(1/n), n = {n_ideal:g}", T["f"],
                   f_ideal, "1", "the ideal-gas adiabatic f is not the thesis' f"),
        ThesisStep("n_implied", "n = ln a / -ln(1 - f)", None, n_gauge, "1",
                   f"the thesis' f = {T['f']:g} needs n = {n_gauge:.3g} (gauge a) or "
                   f"{n_abs:.3g} (absolute a): 8.3's 'n from graph based on average "
                   f"pressure' is a real-gas exponent; nitrogen's isentropic exponent at "
                   f"the mean {0.5 * (p1 + p2) / 1e5:g} bar and "
                   f"{z.gas_temperature - 273.15:g} degC is {kappa:.3g} (CoolProp)"),
        ThesisStep("precharge_factor", "E = (p_min/p_0)^(1/n)", None, e_phys, "1",
                   "V_0 = dV (p_1/p_0)^(1/n) / f follows from p V^n = const through the "
                   "three states; 8.3's garbled 'Va = Vw * E/f' has this form"),
        ThesisStep("volume", "V_0 = dV E / f", T["volume_l"], v_phys * 1e3, "l",
                   f"thesis 6.3 l (1.663 gal) implies E = {e_implied:.4g}, not "
                   f"{e_phys:.4g}: an unstated extra factor {e_implied / e_phys:.3g} "
                   f"(an efficiency {eta_implied:.3g} in V_0 = dV E / (eta f))"),
        ThesisStep("volume_with_margin", f"{1 + z.design_margin:g} V_0",
                   T["volume_with_margin_l"], v_phys * (1 + z.design_margin) * 1e3, "l",
                   f"the thesis' {1 + z.design_margin:g} x {T['volume_l']:g} = "
                   f"{(1 + z.design_margin) * T['volume_l']:.3g} l is printed as "
                   f"{T['volume_with_margin_l']:g} l"),
        ThesisStep("ideal_gas_volume", f"ideal gas, n = {n_ideal:g}, absolute pressures",
                   None, acc.volume_m3 * 1e3, "l",
                   f"with margin {acc.volume_with_margin_m3 * 1e3:.3g} l"),
        ThesisStep("real_gas_adiabatic", "nitrogen, isentropic from the precharge",
                   None, rg_ad.volume_m3 * 1e3, "l",
                   f"with margin {rg_ad.volume_with_margin_m3 * 1e3:.3g} l; effective n "
                   f"{rg_ad.effective_exponent:.3g}"),
        ThesisStep("real_gas_slow_charge", "nitrogen, isothermal charge to p_max, "
                   "isentropic delivery", None, rg_sc.volume_m3 * 1e3, "l",
                   f"with margin {rg_sc.volume_with_margin_m3 * 1e3:.3g} l; the usual "
                   "duty (the pump recharges slowly between events)"),
    )


@dataclass(frozen=True)
class SizingStudy:
    """Everything ``activecab sizing`` reports (SI units)."""

    provenance: dict
    inputs: str
    flows: FlowStats
    power: PowerStats
    pump: dict[str, PumpDeficit]
    pump_power_w: dict[str, float]
    accumulator_delta_volume_m3: float
    accumulator_basis: str
    accumulator: AccumulatorResult | None
    thesis_steps: tuple[ThesisStep, ...]
    valve_requirement: ValveRequirement
    valves: tuple[ValveVerdict, ...]
    valve_requirement_max_supply: ValveRequirement
    valves_max_supply: tuple[ValveVerdict, ...]
    sensor_requirements: dict[str, SensorRequirement]
    sensors: tuple[SensorVerdict, ...]


def sizing_study(params: ParameterSet, flows: FlowSeries | None = None,
                 catalogue: Catalogue | None = None) -> SizingStudy:
    """Size pump, accumulator, valve and sensors for ``flows`` (default: the thesis').

    Parameters
    ----------
    params : ParameterSet
    flows : FlowSeries, optional
        A flow record; without one, the thesis' demand (:func:`thesis_demand`, 4 x 150
        l/min for 0.2 s) is analysed and the accumulator is sized from the thesis' own
        step, 400 l/min for 0.2 s.
    catalogue : Catalogue, optional
        Valves and sensors to check; default the shipped examples.

    The valves are checked at the minimum working pressure (the design case, the
    accumulator at the end of its delivery) and, for comparison, at the supply P_s.
    """
    h, z = params.hydraulics, params.sizing
    catalogue = catalogue or load_catalogue()
    thesis = flows is None
    series = thesis_demand(params, "rectangular") if thesis else flows
    stats = flow_stats(series)
    pump = {"min": pump_deficit(series, h.pump_flow_min),
            "max": pump_deficit(series, h.pump_flow_max)}
    if thesis:
        dv = z.thesis_accumulator_flow * z.thesis_event_duration
        basis = (f"thesis 8.3: {z.thesis_accumulator_flow * _LPM:g} l/min for "
                 f"{z.thesis_event_duration:g} s")
    else:
        dv = pump["min"].storage_m3
        basis = (f"storage needed against the {h.pump_flow_min * _LPM:g} l/min pump "
                 "(worst deficit with recharge between events)")
    acc = size_accumulator(AccumulatorSpec.from_params(params, dv)) if dv > 0 else None
    if thesis:
        q_ext, q_ret = None, None
    else:
        q_ext = float(stats.peak_extension.max())
        q_ret = float(stats.peak_retraction.max())
    req = valve_requirement(params, q_ext, q_ret)
    req_ps = valve_requirement(params, q_ext, q_ret, supply_pressure=h.P_s)
    candidates = [(v, catalogue.valves_source) for v in catalogue.valves]
    candidates.append((model_valve(params), "schema hydraulics"))
    valves = tuple(check_valve(v, req, src) for v, src in candidates)
    valves_ps = tuple(check_valve(v, req_ps, src) for v, src in candidates)
    s_req = sensor_requirements(params)
    sensors = tuple(check_sensor(s, s_req[s.kind]) for s in catalogue.sensors)
    provenance = {"params": params.name, "base": params.base,
                  "flows": series.label, "flows_meta": dict(series.meta),
                  "valves_catalogue": catalogue.valves_source,
                  "sensors_catalogue": catalogue.sensors_source,
                  "model": "sizing rules of activecab.sizing (thesis 5.5.3, 7, 8)",
                  "activecab": __version__}
    return SizingStudy(
        provenance=provenance, inputs="thesis" if thesis else "flows", flows=stats,
        power=power_stats(series, h.P_s, h.A_A, h.A_B), pump=pump,
        pump_power_w={"min": h.P_s * h.pump_flow_min, "max": h.P_s * h.pump_flow_max},
        accumulator_delta_volume_m3=dv, accumulator_basis=basis, accumulator=acc,
        thesis_steps=thesis_accumulator_steps(params), valve_requirement=req,
        valves=valves, valve_requirement_max_supply=req_ps, valves_max_supply=valves_ps,
        sensor_requirements=s_req, sensors=sensors)

