"""Shared helpers of the sizing tests, as fixtures: a sine flow record and its directory."""

import json

import numpy as np
import pytest

from activecab.sizing.flow import FlowSeries


def _sine_series(amp=2e-3, freq=2.0, periods=3, n=6001, phase=(0, 1, 2, 3)):
    t = np.linspace(0, periods / freq, n)
    q = np.column_stack([amp * np.sin(2 * np.pi * freq * t + k * np.pi / 4) for k in phase])
    return FlowSeries(t, q, label="sine")


def _write_dir(path, series, summary=None):
    cols = ["time_s", "q1_m3_s", "q2_m3_s", "q3_m3_s", "q4_m3_s"]
    data = np.column_stack([series.t, series.q])
    if series.force is not None:
        cols += ["f1_n", "f2_n", "f3_n", "f4_n"]
        data = np.column_stack([data, series.force])
    lines = [",".join(cols)] + [",".join(repr(float(v)) for v in row) for row in data]
    (path / "flows.csv").write_text("\n".join(lines) + "\n")
    if summary is not None:
        (path / "summary.json").write_text(json.dumps(summary))
    return path


@pytest.fixture
def sine_series():
    """Factory: four phase-shifted sine flows (m^3/s)."""
    return _sine_series


@pytest.fixture
def write_dir():
    """Factory: write a FlowSeries as DIR/flows.csv (and DIR/summary.json)."""
    return _write_dir
