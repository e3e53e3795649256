"""Accumulator sizing: hand-worked gas-law cases, the thesis' 8.3 case, real nitrogen."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from activecab.errors import InputError
from activecab.params import default
from activecab.sizing.accumulator import (AccumulatorSpec, bladder_limits, f_factor,
                                          ideal_volume, implied_exponent,
                                          isentropic_exponent, real_gas_volume,
                                          size_accumulator)
from activecab.studies.sizing import THESIS_8_3, thesis_accumulator_steps

BAR = 1e5


def test_isothermal_hand_worked():
    # 1 l between 200 and 100 bar, precharge 90 bar, absolute, n = 1 (Boyle):
    # V_0 = 1 / (90/100 - 90/200) = 1 / 0.45 = 2.2222 l
    spec = AccumulatorSpec(1e-3, 100 * BAR, 200 * BAR, polytropic_exponent=1.0, p_atm=0.0)
    res = size_accumulator(spec, real_gas=False)
    assert res.volume_m3 == pytest.approx(2.2222e-3, rel=1e-4)
    assert res.volume_with_margin_m3 == pytest.approx(1.2 * 2.2222e-3, rel=1e-4)
    # Boyle: gas volumes at p_min and p_max are p_0 V_0 / p
    assert res.gas_volume_min_m3 == pytest.approx(2.2222e-3 * 0.9, rel=1e-4)
    assert res.gas_volume_max_m3 == pytest.approx(2.2222e-3 * 0.45, rel=1e-4)


def test_adiabatic_hand_worked():
    # same with n = 1.4: 0.9^(1/1.4) = 0.927505, 0.45^(1/1.4) = 0.565320,
    # V_0 = 1 l / 0.362184 = 2.76103 l
    spec = AccumulatorSpec(1e-3, 100 * BAR, 200 * BAR, polytropic_exponent=1.4,
                           p_atm=0.0)
    res = size_accumulator(spec, real_gas=False)
    assert res.volume_m3 == pytest.approx(2.76103e-3, rel=1e-5)
    # the thesis' form: V_0 = dV (p1/p0)^(1/n) / f, f = 1 - (1/a)^(1/n), a = 2
    assert res.f == pytest.approx(1 - 0.5 ** (1 / 1.4), rel=1e-12)
    assert res.volume_m3 == pytest.approx(1e-3 * (1 / 0.9) ** (1 / 1.4) / res.f)


def test_gauge_pressures_become_absolute():
    spec = AccumulatorSpec(1e-3, 100 * BAR, 200 * BAR, polytropic_exponent=1.0)
    p0, p1, p2 = spec.absolute()
    assert (p0, p1, p2) == pytest.approx((90 * BAR + 101325, 100 * BAR + 101325,
                                          200 * BAR + 101325))
    assert size_accumulator(spec, False).volume_m3 == pytest.approx(
        1e-3 / (p0 / p1 - p0 / p2))


@given(dv=st.floats(1e-4, 1e-2), p1=st.floats(10e5, 200e5), ratio=st.floats(1.1, 3.9),
       r=st.floats(0.3, 0.9), n=st.floats(1.0, 1.66), eta=st.floats(0.5, 1.0))
def test_sized_accumulator_delivers_its_volume(dv, p1, ratio, r, n, eta):
    spec = AccumulatorSpec(dv, p1, ratio * p1, precharge_ratio=r, polytropic_exponent=n,
                           efficiency=eta)
    res = size_accumulator(spec, real_gas=False)
    p0a, p1a, p2a = spec.absolute()
    # p V^n = const: gas volumes at p1 and p2, delivered oil = eta (V1 - V2)
    v1 = res.volume_m3 * (p0a / p1a) ** (1 / n)
    v2 = res.volume_m3 * (p0a / p2a) ** (1 / n)
    assert eta * (v1 - v2) == pytest.approx(dv, rel=1e-9)
    # the margin scales the answer, nothing else
    assert res.volume_with_margin_m3 == pytest.approx(1.2 * res.volume_m3)


def test_slow_charge_formula():
    # isothermal to p2 from the precharge, then n-polytropic delivery to p1
    v0 = ideal_volume(1e-3, 90e5, 100e5, 200e5, 1.4, 1.0, "slow_charge")
    v2 = v0 * 90 / 200
    v1 = v2 * 2 ** (1 / 1.4)
    assert v1 - v2 == pytest.approx(1e-3)


def test_thesis_case_steps():
    p = default()
    steps = {s.step: s for s in thesis_accumulator_steps(p)}
    assert steps["precharge"].computed == pytest.approx(117.0)
    assert steps["delta_volume"].computed == pytest.approx(1.3333, rel=1e-4)
    assert steps["delta_volume"].computed == pytest.approx(THESIS_8_3["delta_volume_l"],
                                                           abs=0.005)
    # the thesis' f is not the ideal adiabatic one ...
    a = 240 / 130
    assert steps["f_ideal_adiabatic"].computed == pytest.approx(f_factor(a, 1.4))
    assert abs(steps["f_ideal_adiabatic"].computed - 0.2629) > 0.08
    # ... it is reproduced by n ~ 2.0, close to nitrogen's real isentropic exponent
    n = steps["n_implied"].computed
    assert n == pytest.approx(2.01, abs=0.005)
    assert f_factor(a, n) == pytest.approx(0.2629, abs=1e-6)
    assert 1.7 < isentropic_exponent(185e5 + 101325, 293.15) < 2.1
    # the physical precharge factor gives 5.34 l; 6.3 l needs an extra factor 1.18
    assert steps["volume"].computed == pytest.approx(1.3333 * (1 / 0.9) ** (1 / n)
                                                     / 0.2629, rel=1e-3)
    dv = 400 / 60000 * 0.2
    e_implied = 6.3e-3 * 0.2629 / dv
    assert e_implied == pytest.approx(1.242, abs=0.001)
    # with that factor read as an efficiency, the gas law gives the thesis' 6.3 l
    eta = (1 / 0.9) ** (1 / n) / e_implied
    v = ideal_volume(dv, 117e5, 130e5, 240e5, n, eta)
    assert v == pytest.approx(6.3e-3, rel=1e-3)
    assert 1.2 * v == pytest.approx(7.56e-3, rel=1e-3)   # printed as 7.5 l


def test_bladder_limits():
    ok = bladder_limits(AccumulatorSpec(1e-3, 130e5, 240e5))
    assert all(c.ok for c in ok)
    over = bladder_limits(AccumulatorSpec(1e-3, 40e5, 240e5, precharge_ratio=0.5))
    assert not over[0].ok and "over-compressed" in over[0].reason
    assert over[0].value == pytest.approx(12.0)
    high = bladder_limits(AccumulatorSpec(1e-3, 130e5, 240e5, precharge_ratio=0.95))
    assert not high[1].ok and "poppet" in high[1].reason


def test_real_gas_approaches_ideal_at_low_pressure():
    # 0.9 / 1 / 2 bar absolute at 20 degC: nitrogen is nearly ideal, gamma = 1.40
    spec = AccumulatorSpec(1e-3, 1e5, 2e5, p_atm=0.0)
    p0, p1, p2 = spec.absolute()
    ad = real_gas_volume(spec, "adiabatic")
    assert ad.volume_m3 == pytest.approx(ideal_volume(1e-3, p0, p1, p2, 1.4), rel=3e-3)
    assert ad.effective_exponent == pytest.approx(1.40, abs=0.01)
    iso = real_gas_volume(spec, "isothermal")
    assert iso.volume_m3 == pytest.approx(ideal_volume(1e-3, p0, p1, p2, 1.0), rel=3e-3)
    assert max(abs(z - 1) for z in iso.compressibility) < 1e-3


def test_real_gas_is_stiffer_at_working_pressures():
    spec = AccumulatorSpec.from_params(default(), 1.3333e-3)
    res = size_accumulator(spec)
    ad = res.real_gas["adiabatic"]
    assert ad.volume_m3 > 1.1 * res.volume_m3      # 4.9 l against 4.07 l ideal
    assert ad.effective_exponent > 1.6
    assert ad.compressibility[2] > 1.05
    # mass conservation: delivered volume from the densities
    d0, d1, d2 = ad.density_kg_m3
    assert d0 * ad.volume_m3 * (1 / d1 - 1 / d2) == pytest.approx(1.3333e-3)
    # adiabatic compression heats the gas
    assert ad.temperature_k[2] > ad.temperature_k[1] > ad.temperature_k[0] - 1e-9


@pytest.mark.parametrize("kw", [dict(delta_volume=0.0), dict(p_max=100e5),
                                dict(precharge_ratio=1.0), dict(polytropic_exponent=0.5),
                                dict(efficiency=0.0), dict(margin=-0.1),
                                dict(delta_volume=math.nan)])
def test_bad_spec_refused(kw):
    base = dict(delta_volume=1e-3, p_min=130e5, p_max=240e5)
    base.update(kw)
    with pytest.raises(InputError) as err:
        AccumulatorSpec(**base)
    assert "\n" not in str(err.value)


def test_implied_exponent_inverts_f():
    for a, n in ((1.5, 1.0), (2.0, 1.4), (3.0, 2.2)):
        assert implied_exponent(a, f_factor(a, n)) == pytest.approx(n)
