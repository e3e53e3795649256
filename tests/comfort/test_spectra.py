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


def test_mimo_transmissibility_separates_correlated_inputs():
    """Three correlated inputs through known filters into three outputs, with output noise:
    the multi-input H1 gives each direct path, the single-input one does not."""
    from activecab.comfort.spectra import mimo_transmissibility, transmissibility

    fs, n = 200.0, 200 * 400
    rng = np.random.default_rng(7)
    common = rng.standard_normal(n)
    x = np.column_stack([common + 0.5 * rng.standard_normal(n),      # heave
                         0.8 * common + 0.6 * rng.standard_normal(n),  # roll, coherent
                         rng.standard_normal(n)])                      # pitch
    direct = [signal.butter(2, 5.0, fs=fs), signal.butter(1, 20.0, fs=fs),
              signal.butter(2, 10.0, fs=fs)]
    cross = signal.butter(2, 3.0, fs=fs)     # heave drives the upper roll too
    y = np.column_stack([signal.lfilter(*direct[i], x[:, i]) for i in range(3)])
    y[:, 1] += 4.0 * signal.lfilter(*cross, x[:, 0])
    y += 0.05 * rng.standard_normal(y.shape)
    est = mimo_transmissibility(x, y, fs, segment_s=5.0)
    for i, name in enumerate(("heave", "roll", "pitch")):
        tr = est[name]
        keep = (tr.f > 0.5) & (tr.f < 15.0)
        _, exact = signal.freqz(*direct[i], worN=tr.f[keep], fs=fs)
        assert np.allclose(tr.h[keep], exact, atol=0.06), name
        assert np.all(tr.coherence[(tr.f > 0.5) & (tr.f < 4.0)] > 0.9)  # output >> noise
    # the single-input estimate of roll credits it with the heave's path
    single = transmissibility(x[:, 1], y[:, 1], fs, 5.0)
    keep = (single.f > 0.5) & (single.f < 2.0)
    _, exact = signal.freqz(*direct[1], worN=single.f[keep], fs=fs)
    assert np.min(np.abs(single.h[keep]) - np.abs(exact)) > 1.0


def test_third_octave_bands_of_iec_61260():
    from activecab.comfort.spectra import band_rms, third_octave_bands
    centres, bands = third_octave_bands(0.5, 80.0)
    assert centres.size == 23 and centres[0] == pytest.approx(0.501, abs=1e-3)
    assert centres[10] == pytest.approx(5.012, abs=1e-3) and centres[-1] == pytest.approx(79.43, abs=0.01)
    assert all(b[1] == pytest.approx(n[0]) for b, n in zip(bands, bands[1:]))  # they tile
    # a 5 Hz sine falls in the 5 Hz band, with its whole r.m.s.
    fs = 500.0
    t = np.arange(0, 60, 1 / fs)
    rms = band_rms(np.sin(2 * np.pi * 5.0 * t), fs, bands)
    assert int(np.argmax(rms)) == 10
    assert float(np.sqrt(np.sum(np.square(rms)))) == pytest.approx(1 / np.sqrt(2), rel=0.02)
