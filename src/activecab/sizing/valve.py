"""The valve requirement (thesis 8.2) and the check of valves against it.

**Frequency response** (8.2.1, 5.6): the valve must be ``valve_bandwidth_multiple`` (5)
times faster than the force loop it serves (``control.inner_bandwidth_hz``, 15 Hz), both
at -3 dB amplitude and at 90 deg phase lag: 75 Hz by default.

**Pressure-flow** (8.2.2): each cylinder's peak flow must pass at the pressure drop left
at the peak load. For a symmetric four-way valve (equal landings, same opening) on the
asymmetric cylinder, in steady motion with cylinder force F (+ pushing), supply p_s, tank
p_t, α = A_B/A_A, the flows through the two landings in series give:

* extension, metering edge P→A: Δp_PA = (p_s A_A - F - p_t A_B) / (A_A + α² A_B)
  (and Δp_BT = α² Δp_PA);
* retraction, metering edge P→B: Δp_PB = (F + p_s A_B - p_t A_A) / (A_B + A_A/α²)
  (and Δp_AT = Δp_PB / α²).

(from Q_A = K sqrt(Δp_PA), Q_B = K sqrt(Δp_BT), Q_B = α Q_A and p_A A_A - p_B A_B = F).
The valve passes Q_N sqrt(Δp/Δp_N) per landing (orifice law scaled from its rated flow
Q_N at the rated drop Δp_N per landing, capped at its maximum flow), and must do so using
at most ``valve_spool_fraction_max`` (80 %, 8.2.1's 20-80 % of the spool stroke) of its
opening. The peak load is the static share of the suspended weight, m g / 4, plus (in
extension) or minus (in retraction) the dynamic force amplitude of 5.5.3 (7500 N); the
supply is the minimum working pressure (``hydraulics.p_min_work``, 130 bar: the
accumulator at the end of its delivery), the worst case the thesis designs for (8.3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from activecab.errors import InputError
from activecab.params.schema import ParameterSet
from activecab.sizing.catalogue import ValveEntry

__all__ = ["LandingDemand", "ValveRequirement", "ValveCheck", "ValveVerdict",
           "landing_drops", "valve_requirement", "check_valve", "model_valve",
           "second_order_corners"]

_LPM = 60000.0  # l/min per m^3/s
_BAR = 1e5


def landing_drops(force: float, p_s: float, p_t: float, A_A: float,
                  A_B: float) -> tuple[float, float]:
    """Drops (Pa) across the supply landing, (extension P→A, retraction P→B).

    ``force`` (N, + pushing) is the cylinder force during the motion; see the module
    docstring for the derivation. A drop <= 0 means the supply cannot move that load.

    Parameters
    ----------
    force : float
        Cylinder force during the motion (N, + pushing).
    p_s, p_t : float
        Supply and tank pressure (Pa).
    A_A, A_B : float
        Piston and annulus areas (m^2).
    """
    alpha = A_B / A_A
    d_ext = (p_s * A_A - force - p_t * A_B) / (A_A + alpha**2 * A_B)
    d_ret = (force + p_s * A_B - p_t * A_A) / (A_B + A_A / alpha**2)
    return d_ext, d_ret


@dataclass(frozen=True)
class LandingDemand:
    """One direction's demand on the valve: flow through the supply landing at a drop."""

    direction: str
    flow_m3_s: float
    force_n: float
    drop_pa: float


@dataclass(frozen=True)
class ValveRequirement:
    """What a valve must do (SI units)."""

    loop_bandwidth_hz: float
    bandwidth_multiple: float
    frequency_hz: float
    supply_pressure_pa: float
    spool_fraction_max: float
    demands: tuple[LandingDemand, ...]
    max_pressure_pa: float
    static_force_n: float
    static_load_pressure_pa: float


def valve_requirement(params: ParameterSet, peak_extension_flow: float | None = None,
                      peak_retraction_flow: float | None = None,
                      supply_pressure: float | None = None) -> ValveRequirement:
    """The valve requirement of 8.2 for a parameter set and a cylinder's peak flows.

    Parameters
    ----------
    peak_extension_flow, peak_retraction_flow : float, optional
        Peak supply flow of one cylinder (m^3/s, both positive). Default: the thesis'
        150 l/min of 5.5.3 in extension and, at the same peak speed, alpha times it in
        retraction (5.5.3: less flow "due to reduction in area").
    supply_pressure : float, optional
        Supply at the peak demand (Pa); default ``hydraulics.p_min_work``.
    """
    h, z = params.hydraulics, params.sizing
    q_ext = z.thesis_peak_flow_cylinder if peak_extension_flow is None \
        else peak_extension_flow
    q_ret = h.alpha * q_ext if peak_retraction_flow is None else peak_retraction_flow
    for name, q in (("peak extension flow", q_ext), ("peak retraction flow", q_ret)):
        if not (math.isfinite(q) and q >= 0):
            raise InputError(name, q, "a flow >= 0 (m^3/s)")
    p_s = h.p_min_work if supply_pressure is None else supply_pressure
    static = params.mass * params.environment.g / 4.0
    f_ext = static + z.peak_force_dynamic
    f_ret = static - z.peak_force_dynamic
    d_ext, _ = landing_drops(f_ext, p_s, h.P_t, h.A_A, h.A_B)
    _, d_ret = landing_drops(f_ret, p_s, h.P_t, h.A_A, h.A_B)
    demands = (LandingDemand("extension", q_ext, f_ext, d_ext),
               LandingDemand("retraction", q_ret, f_ret, d_ret))
    loop = params.control.inner_bandwidth_hz
    return ValveRequirement(loop, z.valve_bandwidth_multiple,
                            z.valve_bandwidth_multiple * loop, p_s,
                            z.valve_spool_fraction_max, demands, h.P_s, static,
                            static / h.A_A)


@dataclass(frozen=True)
class ValveCheck:
    """One criterion: what is required, what the valve has, the margin, and why."""

    name: str
    required: float
    available: float
    unit: str
    ok: bool
    margin: float
    reason: str


@dataclass(frozen=True)
class ValveVerdict:
    """A valve against the requirement: pass only if every check passes."""

    name: str
    source: str
    passes: bool
    checks: tuple[ValveCheck, ...]

    @property
    def failures(self) -> tuple[str, ...]:
        """The reasons of the failed checks."""
        return tuple(c.reason for c in self.checks if not c.ok)


def _check(name, required, available, unit, what) -> ValveCheck:
    ok = available >= required
    margin = available / required - 1.0 if required > 0 else math.inf
    rel = f"{abs(margin) * 100:.0f} % {'above' if ok else 'below'}"
    return ValveCheck(name, required, available, unit, ok, margin,
                      f"{what}: {available:.4g} {unit} vs {required:.4g} {unit} needed "
                      f"({rel})")


def check_valve(valve: ValveEntry, req: ValveRequirement,
                source: str = "catalogue") -> ValveVerdict:
    """Check one valve against the requirement; every failing check carries its reason.

    Parameters
    ----------
    valve : ValveEntry
        A catalogue entry.
    req : ValveRequirement
    source : str
        Where the entry came from, for the verdict.
    """
    checks = [
        _check("f_3db", req.frequency_hz, valve.f_3db_hz, "Hz", "-3 dB frequency"),
        _check("f_90deg", req.frequency_hz, valve.f_90deg_hz, "Hz", "90 deg frequency"),
    ]
    q_n = valve.rated_flow_l_min / _LPM
    dp_n = valve.rated_drop_bar_per_landing * _BAR
    for d in req.demands:
        req_lpm = d.flow_m3_s * _LPM
        if d.drop_pa <= 0:
            checks.append(ValveCheck(
                f"flow_{d.direction}", req_lpm, 0.0, "l/min", False, -1.0,
                f"{d.direction}: no pressure drop left: the load {d.force_n:.0f} N needs "
                f"more than the supply {req.supply_pressure_pa / _BAR:g} bar"))
            continue
        full = q_n * math.sqrt(d.drop_pa / dp_n)
        if valve.max_flow_l_min is not None:
            full = min(full, valve.max_flow_l_min / _LPM)
        usable = req.spool_fraction_max * full
        checks.append(_check(
            f"flow_{d.direction}", req_lpm, usable * _LPM, "l/min",
            f"{d.direction} flow at {d.drop_pa / _BAR:.3g} bar per landing and "
            f"{req.spool_fraction_max * 100:.0f} % spool"))
    if valve.max_pressure_bar is not None:
        checks.append(_check("max_pressure", req.max_pressure_pa / _BAR,
                             valve.max_pressure_bar, "bar", "pressure rating"))
    return ValveVerdict(valve.name, source, all(c.ok for c in checks), tuple(checks))


def second_order_corners(freq_hz: float, zeta: float) -> tuple[float, float]:
    """(-3 dB, 90 deg) frequencies (Hz) of ω_n²/(s² + 2ζω_n s + ω_n²), ω_n = 2π freq_hz.

    The phase is -90 deg at ω_n; |G|² = 1/2 at r² = 1 - 2ζ² + sqrt((1 - 2ζ²)² + 1).

    Parameters
    ----------
    freq_hz : float
        Natural frequency (Hz).
    zeta : float
        Damping ratio.
    """
    c = 1.0 - 2.0 * zeta**2
    return freq_hz * math.sqrt(c + math.sqrt(c * c + 1.0)), freq_hz


def model_valve(params: ParameterSet, rated_drop: float = 35e5) -> ValveEntry:
    """The valve the thesis' model describes (5.2.2, 5.3.4) as a data-sheet entry.

    Second-order dynamics at ``valve_freq_hz`` with ``valve_zeta``; rated flow
    R_va x_vmax sqrt(rated_drop) per landing.

    Parameters
    ----------
    rated_drop : float
        Pressure drop per landing of the rating (Pa).
    """
    h = params.hydraulics
    f3, f90 = second_order_corners(h.valve_freq_hz, h.valve_zeta)
    q_n = h.R_va * h.x_v_max * math.sqrt(rated_drop)
    return ValveEntry(name="model valve (5.2.2, 5.3.4: schema hydraulics)",
                      rated_flow_l_min=q_n * _LPM, rated_drop_bar_per_landing=rated_drop
                      / _BAR, f_3db_hz=f3, f_90deg_hz=f90,
                      note=f"omega_v = {h.valve_freq_hz:g} Hz, zeta = {h.valve_zeta:g}, "
                           f"R_va x_vmax = {h.R_va * h.x_v_max:.4g} m^3/(s sqrt(Pa))")
