"""Bladder accumulator sizing: ideal polytropic gas and real nitrogen (thesis 8.3).

Notation (absolute pressures inside the gas laws; the user gives gauge pressures, as the
thesis and data sheets do, and ``p_atm`` is added):

* p_0 precharge (gas alone, accumulator empty, temperature ``T_0``), gas volume V_0 = the
  accumulator's nominal size;
* p_1 minimum working pressure (the accumulator has delivered its volume), gas volume V_1;
* p_2 maximum working pressure (charged), gas volume V_2;
* ΔV = V_1 - V_2 the oil volume delivered between p_2 and p_1.

**Ideal gas, polytropic** p V^n = const through all three states (the thesis' path,
"adiabatic due to the faster work cycles")::

    ΔV = η V_0 [(p_0/p_1)^(1/n) - (p_0/p_2)^(1/n)]
    V_0 = ΔV (p_1/p_0)^(1/n) / (η f),   f = 1 - (p_1/p_2)^(1/n) = 1 - (1/a)^(1/n)

with a = p_2/p_1, the thesis' ``f``; η <= 1 is an efficiency factor (the fraction of the
gas law's volume actually delivered). ``process="slow_charge"`` takes the charge to p_2 as
isothermal (the gas back at T_0) and only the delivery as polytropic:
V_0 = ΔV (p_2/p_0) / (η [(p_2/p_1)^(1/n) - 1]).

**Real gas**: nitrogen's density from its reference equation of state (Span et al. 2000,
through CoolProp), the gas mass m = ρ(p_0, T_0) V_0 fixed; along the isentrope of the
precharge state (``"adiabatic"``), the isotherm T_0 (``"isothermal"``) or the isotherm to
p_2 then the isentrope to p_1 (``"slow_charge"``)::

    ΔV = η m [1/ρ_1 - 1/ρ_2],   V_0 = ΔV / (η ρ_0 [1/ρ_1 - 1/ρ_2])

At 120-240 bar nitrogen is far from ideal (Z ≈ 1.0-1.1 and an isentropic exponent
κ_s = -(v/p)(∂p/∂v)_s near 1.6-2.0 at 20 °C, against 1.4 ideal), so the real accumulator
must be larger than the ideal n = 1.4 answer. ``effective_exponent`` is the n that makes
the ideal formula give the real-gas volume.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from scipy.optimize import brentq, minimize_scalar

from activecab.errors import InputError
from activecab.params.schema import ParameterSet

__all__ = ["AccumulatorSpec", "LimitCheck", "RealGasResult", "AccumulatorResult",
           "ideal_volume", "real_gas_volume", "size_accumulator", "bladder_limits",
           "f_factor", "implied_exponent", "isentropic_exponent", "Process", "GAL_US"]

Process = Literal["adiabatic", "isothermal", "slow_charge"]
GAL_US = 3.785411784e-3  # m^3 per US gallon (the thesis quotes gallons)
_FLUID = "Nitrogen"


@dataclass(frozen=True)
class AccumulatorSpec:
    """What an accumulator must do and the rules it is sized by.

    Pressures are gauge (Pa); volumes m^3; ``gas_temperature`` K.
    """

    delta_volume: float
    p_min: float
    p_max: float
    precharge_ratio: float = 0.9
    polytropic_exponent: float = 1.4
    efficiency: float = 1.0
    margin: float = 0.2
    p_atm: float = 101325.0
    gas_temperature: float = 293.15
    bladder_max_ratio: float = 4.0
    precharge_ratio_max: float = 0.9

    def __post_init__(self):
        for name, value in (("delta_volume", self.delta_volume), ("p_min", self.p_min),
                            ("p_max", self.p_max)):
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise InputError(f"accumulator {name}", value, "a finite number")
        bar = 1e5
        checks = (
            ("delta volume (l)", self.delta_volume * 1e3, self.delta_volume > 0,
             "a volume > 0"),
            ("p_min (bar, gauge)", self.p_min / bar, self.p_min > 0, "a pressure > 0"),
            ("p_max (bar, gauge)", self.p_max / bar, self.p_max > self.p_min,
             f"a pressure > p_min = {self.p_min / bar:g} bar"),
            ("precharge ratio", self.precharge_ratio, 0 < self.precharge_ratio < 1,
             "a fraction of p_min in (0, 1)"),
            ("polytropic exponent", self.polytropic_exponent,
             1.0 <= self.polytropic_exponent <= 5.0, "a number in [1, 5] (1 isothermal, "
             "1.4 ideal adiabatic)"),
            ("efficiency", self.efficiency, 0 < self.efficiency <= 1, "a number in (0, 1]"),
            ("margin", self.margin, self.margin >= 0, "a fraction >= 0 (0.2 = 20 %)"),
            ("p_atm (Pa)", self.p_atm, self.p_atm >= 0, "a pressure >= 0"),
            ("gas temperature (K)", self.gas_temperature,
             63.2 < self.gas_temperature < 2000,
             "a temperature within nitrogen's equation of state (63.2-2000 K)"),
        )
        for name, value, ok, allowed in checks:
            if not (math.isfinite(value) and ok):
                raise InputError(f"accumulator {name}", value, allowed)

    @classmethod
    def from_params(cls, params: ParameterSet, delta_volume: float,
                    p_min: float | None = None, p_max: float | None = None,
                    **overrides) -> AccumulatorSpec:
        """A spec with the rules of ``params.sizing`` and the pressures of 8.3.

        ``p_min`` and ``p_max`` default to ``hydraulics.p_min_work`` and
        ``hydraulics.P_s`` (130 and 240 bar); keyword overrides replace any field.
        """
        z, h = params.sizing, params.hydraulics
        values = dict(delta_volume=delta_volume,
                      p_min=h.p_min_work if p_min is None else p_min,
                      p_max=h.P_s if p_max is None else p_max,
                      precharge_ratio=z.precharge_ratio,
                      polytropic_exponent=z.polytropic_exponent,
                      efficiency=z.efficiency, margin=z.design_margin, p_atm=z.p_atm,
                      gas_temperature=z.gas_temperature,
                      bladder_max_ratio=z.bladder_max_ratio,
                      precharge_ratio_max=z.precharge_ratio_max)
        values.update({k: v for k, v in overrides.items() if v is not None})
        return cls(**values)

    @property
    def precharge(self) -> float:
        """Precharge pressure p_0, gauge (Pa)."""
        return self.precharge_ratio * self.p_min

    def absolute(self) -> tuple[float, float, float]:
        """(p_0, p_1, p_2) absolute (Pa)."""
        return (self.precharge + self.p_atm, self.p_min + self.p_atm,
                self.p_max + self.p_atm)


def f_factor(a: float, n: float) -> float:
    """The thesis' f = 1 - (1/a)^(1/n), a = p_max / p_min (8.3).

    Parameters
    ----------
    a : float
        Pressure ratio p_max / p_min.
    n : float
        Polytropic exponent.
    """
    return 1.0 - (1.0 / a) ** (1.0 / n)


def implied_exponent(a: float, f: float) -> float:
    """The exponent n for which f = 1 - (1/a)^(1/n): n = ln a / -ln(1 - f).

    Parameters
    ----------
    a : float
        Pressure ratio p_max / p_min.
    f : float
        The factor of 8.3.
    """
    return math.log(a) / -math.log(1.0 - f)


def ideal_volume(delta_volume: float, p0: float, p1: float, p2: float, n: float,
                 efficiency: float = 1.0, process: Process = "adiabatic") -> float:
    """Nominal (precharge gas) volume V_0 (m^3) of an ideal-gas accumulator.

    Parameters
    ----------
    delta_volume : float
        Oil volume to deliver between p2 and p1 (m^3).
    p0, p1, p2 : float
        Precharge, minimum and maximum working pressure, **absolute** (Pa), p0 < p1 < p2.
    n : float
        Polytropic exponent of the delivery (1 isothermal, 1.4 ideal adiabatic).
    efficiency : float
        η in (0, 1].
    process : {"adiabatic", "isothermal", "slow_charge"}
        Polytropic n through all states; n = 1 throughout; isothermal charge to p2 then
        polytropic delivery (see the module doc).
    """
    if process == "isothermal":
        n = 1.0
    if process == "slow_charge":
        return delta_volume * (p2 / p0) / (efficiency * ((p2 / p1) ** (1.0 / n) - 1.0))
    if process not in ("adiabatic", "isothermal"):
        raise InputError("process", process, "one of adiabatic, isothermal, slow_charge")
    return delta_volume / (efficiency * ((p0 / p1) ** (1.0 / n) - (p0 / p2) ** (1.0 / n)))


def _props():
    try:
        from CoolProp.CoolProp import PropsSI
    except ImportError as err:  # pragma: no cover - CoolProp is a dependency
        raise RuntimeError("the real-gas answer needs CoolProp (pip install CoolProp)") \
            from err
    return PropsSI


def isentropic_exponent(p: float, T: float) -> float:
    """Nitrogen's isentropic exponent κ_s = -(v/p)(∂p/∂v)_s at ``p`` (Pa abs), ``T`` (K).

    The local n of p v^n = const along an isentrope; 1.4 for the ideal gas.

    Parameters
    ----------
    p : float
        Absolute pressure (Pa).
    T : float
        Temperature (K).
    """
    return float(_props()("isentropic_expansion_coefficient", "P", p, "T", T, _FLUID))


@dataclass(frozen=True)
class RealGasResult:
    """The real-nitrogen accumulator for one process (SI; pressures absolute)."""

    process: str
    volume_m3: float
    volume_with_margin_m3: float
    effective_exponent: float
    density_kg_m3: tuple[float, float, float]
    temperature_k: tuple[float, float, float]
    compressibility: tuple[float, float, float]
    mean_isentropic_exponent: float


def real_gas_volume(spec: AccumulatorSpec, process: Process = "adiabatic") -> RealGasResult:
    """V_0 of a nitrogen accumulator from nitrogen's real equation of state (CoolProp).

    The gas mass is fixed by the precharge state (p_0, T_0); the states at p_1 and p_2 lie
    on the isentrope through it (``"adiabatic"``), on the isotherm T_0 (``"isothermal"``)
    or, for ``"slow_charge"``, p_2 on the isotherm and p_1 on the isentrope through
    (p_2, T_0). ``effective_exponent`` solves :func:`ideal_volume` (same process) for n.

    Parameters
    ----------
    spec : AccumulatorSpec
    process : {"adiabatic", "isothermal", "slow_charge"}
    """
    PropsSI = _props()
    p0, p1, p2 = spec.absolute()
    T0 = spec.gas_temperature

    def state(p, **kw):
        (k, v), = kw.items()
        key = "T" if k == "T" else "S"
        return (PropsSI("D", "P", p, key, v, _FLUID), PropsSI("T", "P", p, key, v, _FLUID),
                PropsSI("Z", "P", p, key, v, _FLUID))

    d0, t0, z0 = state(p0, T=T0)
    if process == "adiabatic":
        s0 = PropsSI("S", "P", p0, "T", T0, _FLUID)
        (d1, t1, z1), (d2, t2, z2) = state(p1, S=s0), state(p2, S=s0)
    elif process == "isothermal":
        (d1, t1, z1), (d2, t2, z2) = state(p1, T=T0), state(p2, T=T0)
    elif process == "slow_charge":
        d2, t2, z2 = state(p2, T=T0)
        d1, t1, z1 = state(p1, S=PropsSI("S", "P", p2, "T", T0, _FLUID))
    else:
        raise InputError("process", process, "one of adiabatic, isothermal, slow_charge")
    v0 = spec.delta_volume / (spec.efficiency * d0 * (1.0 / d1 - 1.0 / d2))
    proc = "slow_charge" if process == "slow_charge" else "adiabatic"

    def gap(n: float) -> float:
        return ideal_volume(spec.delta_volume, p0, p1, p2, n, spec.efficiency, proc) - v0

    # V_0(n) of the ideal formula is not monotonic for wide pressure ratios (both
    # terms vanish as n -> 0): take the root above the volume's minimum, the branch a
    # stiffer-than-ideal gas lies on
    n_hi = 8.0
    n_min = minimize_scalar(gap, bounds=(0.3, n_hi), method="bounded").x
    n_eff = brentq(gap, n_min, n_hi) if gap(n_min) < 0 < gap(n_hi) else math.nan
    kappa = isentropic_exponent(0.5 * (p1 + p2), T0)
    return RealGasResult(process, float(v0), float(v0 * (1.0 + spec.margin)), float(n_eff),
                         (float(d0), float(d1), float(d2)), (float(t0), float(t1),
                                                             float(t2)),
                         (float(z0), float(z1), float(z2)), kappa)


@dataclass(frozen=True)
class LimitCheck:
    """One bladder limit: the value, the limit, pass or fail, and why."""

    name: str
    value: float
    limit: float
    ok: bool
    reason: str


def bladder_limits(spec: AccumulatorSpec) -> tuple[LimitCheck, ...]:
    """Bladder limits on gauge pressures: p_max/p_0 <= ratio limit, p_0 <= k p_min."""
    ratio = spec.p_max / spec.precharge
    r_ok = ratio <= spec.bladder_max_ratio
    pre_ok = spec.precharge_ratio <= spec.precharge_ratio_max + 1e-12
    return (
        LimitCheck("max_to_precharge_ratio", ratio, spec.bladder_max_ratio, r_ok,
                   f"p_max/p_0 = {ratio:.3g} {'<=' if r_ok else '>'} "
                   f"{spec.bladder_max_ratio:g}" + ("" if r_ok else ": the bladder "
                                                    "would be over-compressed")),
        LimitCheck("precharge_to_min_ratio", spec.precharge_ratio,
                   spec.precharge_ratio_max, pre_ok,
                   f"p_0/p_min = {spec.precharge_ratio:.3g} "
                   f"{'<=' if pre_ok else '>'} {spec.precharge_ratio_max:g}"
                   + ("" if pre_ok else ": the bladder would seat on the poppet at "
                      "p_min")),
    )


@dataclass(frozen=True)
class AccumulatorResult:
    """An accumulator sized by the ideal polytropic gas law, with real-gas answers.

    ``volume_m3`` is the ideal-gas nominal volume for the spec's exponent (the thesis'
    method); ``real_gas`` holds nitrogen's answers for the adiabatic (same path) and the
    slow-charge processes.
    """

    spec: AccumulatorSpec
    precharge_pa: float
    pressure_ratio: float
    f: float
    precharge_factor: float
    volume_m3: float
    volume_with_margin_m3: float
    gas_volume_min_m3: float
    gas_volume_max_m3: float
    limits: tuple[LimitCheck, ...]
    real_gas: dict[str, RealGasResult] = field(default_factory=dict)

    @property
    def limits_ok(self) -> bool:
        """All bladder limits met."""
        return all(c.ok for c in self.limits)


def size_accumulator(spec: AccumulatorSpec, real_gas: bool = True) -> AccumulatorResult:
    """Size a bladder accumulator: the ideal-gas answer, the limits and the real-gas answer.

    Parameters
    ----------
    spec : AccumulatorSpec
    real_gas : bool
        Also compute the real-gas (CoolProp) answers.

    Examples
    --------
    >>> spec = AccumulatorSpec(delta_volume=1e-3, p_min=100e5, p_max=200e5,
    ...                        polytropic_exponent=1.0, p_atm=0.0)
    >>> round(size_accumulator(spec, real_gas=False).volume_m3 * 1e3, 4)   # 1/(0.9-0.45)
    2.2222
    """
    p0, p1, p2 = spec.absolute()
    n = spec.polytropic_exponent
    v0 = ideal_volume(spec.delta_volume, p0, p1, p2, n, spec.efficiency)
    a = p2 / p1
    reals = {}
    if real_gas:
        reals = {proc: real_gas_volume(spec, proc) for proc in ("adiabatic", "slow_charge")}
    return AccumulatorResult(spec, spec.precharge, a, f_factor(a, n), (p1 / p0) ** (1 / n),
                             v0, v0 * (1.0 + spec.margin), v0 * (p0 / p1) ** (1 / n),
                             v0 * (p0 / p2) ** (1 / n), bladder_limits(spec), reals)
