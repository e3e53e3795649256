"""Band r.m.s., PSD and transmissibility against signals with known answers."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import signal

from activecab.comfort import spectra
from activecab.errors import InputError

FS = 200.0


@given(amp=st.floats(0.01, 5.0), f=st.sampled_from([0.5, 0.7, 1.6, 2.0, 2.5, 3.5, 4.2]))
def test_sine_lands_in_its_band(amp, f):
    t = np.arange(0, 120.0, 1 / FS)
    x = amp * np.sin(2 * np.pi * f * t)
    lo, mid, hi = spectra.band_rms(x, FS)
    inside = {0: lo, 1: mid, 2: hi}[0 if f < 1 else 1 if f < 3 else 2]
    assert inside == pytest.approx(amp / math.sqrt(2), rel=0.01)
    assert sum(v**2 for v in (lo, mid, hi)) == pytest.approx(amp**2 / 2, rel=0.01)


def test_bands_tiling_the_axis_give_the_variance():
    rng = np.random.default_rng(7)
    x = rng.normal(size=int(300 * FS))
    edges = np.arange(0.0, FS / 2 + 1e-9, 5.0)
    bands = list(zip(edges[:-1], edges[1:]))
    total = sum(v**2 for v in spectra.band_rms(x, FS, bands))
    assert total == pytest.approx(np.var(x), rel=0.01)


def test_band_keys():
    assert spectra.band_key("z", (1.0, 3.0)) == "z_1_3hz"
    assert spectra.band_key("roll", (0.0, 0.5)) == "roll_0_0p5hz"
    with pytest.raises(InputError):
        spectra.band_rms(np.ones(100), FS, [(3.0, 1.0)])


def test_h1_transmissibility_recovers_a_known_system_despite_output_noise():
    rng = np.random.default_rng(11)
    n = int(2400 * FS)
    x = rng.normal(size=n)
    # a lightly damped 2 Hz oscillator with the base-excitation form (1 + 2 zeta s/w)/(...)
    wn, zeta = 2 * np.pi * 2.0, 0.2
    sys = signal.cont2discrete(([2 * zeta * wn, wn**2], [1, 2 * zeta * wn, wn**2]),
                               1 / FS, method="bilinear")
    b, a = np.squeeze(sys[0]), sys[1]
    y = signal.lfilter(b, a, x)
    noisy = y + 0.15 * rng.normal(size=n)
    tr = spectra.transmissibility(x, noisy, FS)
    _, h_true = signal.freqz(b, a, worN=tr.f, fs=FS)
    band = (tr.f > 0.3) & (tr.f < 5.0)
    np.testing.assert_allclose(np.abs(tr.h[band]), np.abs(h_true[band]), rtol=0.05)
    np.testing.assert_allclose(np.angle(tr.h[band] / h_true[band]), 0.0, atol=0.05)
    # coherence drops where the output noise dominates, and is 1 without noise
    clean = spectra.transmissibility(x, y, FS)
    assert np.min(clean.coherence[band]) > 0.97  # window bias at the resonance
    expect_coh = np.abs(h_true) ** 2 / (np.abs(h_true) ** 2 + 0.15**2)
    np.testing.assert_allclose(tr.coherence[band], expect_coh[band], atol=0.05)


def test_frame_transmissibility_per_axis():
    rng = np.random.default_rng(3)
    lower = rng.normal(size=(int(100 * FS), 3))
    upper = lower * np.array([1.0, 0.5, 2.0])
    tr = spectra.frame_transmissibility(lower, upper, FS)
    for ax, gain in zip(("heave", "roll", "pitch"), (1.0, 0.5, 2.0)):
        np.testing.assert_allclose(np.abs(tr[ax].h[1:]), gain, rtol=1e-9)
    with pytest.raises(InputError):
        spectra.frame_transmissibility(lower, upper[:, :2], FS)
