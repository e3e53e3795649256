"""Long lines are drawn as their min/max envelope: every extreme kept, few points."""

import numpy as np

from activecab.report import figures
from activecab.report.figures import envelope, plot_line, plt


def test_a_short_series_is_kept_whole():
    t = np.arange(100.0)
    tt, yy = envelope(t, np.sin(t), 4000)
    assert tt is t or np.array_equal(tt, t)
    assert yy.size == 100


def test_a_long_series_keeps_its_extremes_in_order():
    rng = np.random.default_rng(0)
    t = np.arange(150_001) / 250.0
    y = np.cumsum(rng.standard_normal(t.size))
    y[77_777] = 1e6   # a spike survives
    tt, yy = envelope(t, y, 4000)
    assert yy.size <= 4000
    assert np.all(np.diff(tt) > 0)                # in time order, no repeats
    assert yy.max() == y.max() and yy.min() == y.min()
    assert np.isin(tt, t).all()                   # the samples' own times and values
    np.testing.assert_array_equal(yy, y[np.searchsorted(t, tt)])
    # each of the 2000 bins keeps its own min and max
    edges = np.linspace(0, y.size, 2001).astype(int)
    for a, b in zip(edges[:-1:97], edges[1::97]):
        inside = (tt >= t[a]) & (tt <= t[b - 1])
        assert yy[inside].max() == y[a:b].max() and yy[inside].min() == y[a:b].min()


def test_nan_bins_are_dropped_and_the_switch_draws_everything():
    t = np.arange(10_000.0)
    y = np.sin(t / 50)
    y[:3000] = np.nan
    tt, yy = envelope(t, y, 1000)
    assert np.isfinite(yy).all() and yy.size <= 1000 and tt[0] >= 3000
    fig, ax = plt.subplots()
    saved = figures.MAX_POINTS
    try:
        figures.MAX_POINTS = None
        (line,) = plot_line(ax, t, y)
        assert line.get_xdata().size == t.size
        figures.MAX_POINTS = 4000
        (line,) = plot_line(ax, t, y)
        assert line.get_xdata().size <= 4000
    finally:
        figures.MAX_POINTS = saved
        plt.close(fig)
