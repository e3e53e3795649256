"""Figures a reader understands: readable footer, every series its own colour and line
style, per-panel units, spectra over a few decades, unreliable transmissibility greyed."""

from types import SimpleNamespace

import numpy as np
import pytest

from activecab.comfort.spectra import Transmissibility
from activecab.report import simulation_figures as sf
from activecab.report.figures import plt, stamp
from activecab.report.styles import (LIMIT, LOW_COHERENCE, REFERENCE, cylinder_style,
                                     series_style)
from activecab.simulation.results import TimeSeries

NAMES = ("lower frame", "locked", "passive", "active", "active (MuJoCo)")


def test_the_footer_is_at_least_8_points():
    fig = plt.figure()
    stamp(fig, "cabin", "forest seed 0", "3-DOF")
    assert [t.get_fontsize() >= 8 for t in fig.texts] == [True]
    plt.close(fig)


def test_every_series_has_its_own_colour_and_line_style():
    styles = [series_style(n, i) for i, n in enumerate(NAMES)]
    assert len({str(s["color"]) for s in styles}) == len(NAMES)
    assert len({str(s["ls"]) for s in styles}) == len(NAMES)
    cylinders = [cylinder_style(i) for i in range(4)]
    assert len({c["color"] for c in cylinders}) == 4 and len({str(c["ls"]) for c in cylinders}) == 4
    # reference lines are neutral: no series' or cylinder's colour
    used = {str(s["color"]) for s in styles[1:]} | {c["color"] for c in cylinders}
    assert not used & {REFERENCE["color"], LIMIT["color"], LOW_COHERENCE["color"]}
    # the laws of compare-controllers differ from one another too
    laws = [series_style(f"active:{n}", i) for i, n in enumerate(("thesis", "skyhook", "lqg"))]
    assert len({(str(s["color"]), str(s["ls"])) for s in laws}) == 3


def _digest(seed=0):
    rng = np.random.default_rng(seed)
    f = np.linspace(0, 20, 201)
    psd = np.exp(-f)[:, None] * np.array([1.0, 0.1, 0.01]) + 1e-18
    coh = np.where(f < 5, 0.95, 0.2)
    tr = {ax: Transmissibility(f=f, h=(1 + 0.1 * rng.standard_normal(f.size)) / (1 + f),
                               coherence=coh) for ax in ("heave", "roll", "pitch")}
    t = np.linspace(0, 10, 2501)
    window = TimeSeries(t, attrs={"params": "cabin", "excitation": "test", "model": "m",
                                  "controller": "active"})
    return SimpleNamespace(f=f, psd_upper=psd, psd_lower=psd * 2, transmissibility=tr,
                           window=window)


def test_spectra_have_a_unit_per_panel_and_span_a_few_decades():
    fig = sf.psd_figure({"active": _digest()})
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert "(m/s^2)^2/Hz" in labels[0] and "(rad/s^2)^2/Hz" in labels[1]
    for ax in fig.axes:
        lo, hi = ax.get_ylim()
        assert np.log10(hi / lo) <= sf.SPECTRUM_DECADES + 0.01  # not 16 decades
    plt.close(fig)


def test_transmissibility_greys_low_coherence_and_shows_coherence_and_prediction():
    d = _digest()
    f = np.linspace(0.2, 10, 50)
    fig = sf.transmissibility_figure({"active": d},
                                     {"linear model": {"heave": (f, 1 / (1 + f))}})
    top, coherence = fig.axes[0], fig.axes[3]
    styled = [ln for ln in top.get_lines() if ln.get_label() == "active"][0]
    y, x = np.asarray(styled.get_ydata(), float), np.asarray(styled.get_xdata(), float)
    assert np.all(np.isnan(y[x >= 5])) and np.all(np.isfinite(y[x < 5]))
    assert any(ln.get_color() == LOW_COHERENCE["color"] for ln in top.get_lines())
    assert any(ln.get_label() == "linear model" for ln in top.get_lines())
    assert "coherence" in coherence.get_ylabel()
    assert [ln.get_label() for ln in coherence.get_lines()][0] == "active"
    plt.close(fig)


def test_motion_is_in_rad_per_s2_like_the_tables():
    assert dict(sf.AXES) == {"heave": "m/s^2", "roll": "rad/s^2", "pitch": "rad/s^2"}


def test_third_octave_figure_puts_a_sine_in_its_band():
    from activecab.report.comfort_figures import third_octave_figure
    fs = 250.0
    t = np.arange(0, 40, 1 / fs)
    z = np.sin(2 * np.pi * 2.0 * t)
    fig = third_octave_figure({"active": {"x": 0.01 * z, "y": 0.01 * z, "z": z}}, fs,
                              ("cabin", "sine", "none"))
    line = fig.axes[2].get_lines()[0]
    centre = line.get_xdata()[int(np.argmax(line.get_ydata()))]
    assert centre == pytest.approx(1.995, abs=0.01)
    assert "m/s^2" in fig.axes[0].get_ylabel()
    plt.close(fig)
