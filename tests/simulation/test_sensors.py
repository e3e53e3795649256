"""Sensor models: bandwidth, noise, resolution, range, determinism, and the off switch."""

import math

import numpy as np
import pytest

from activecab.params import default, from_mapping
from activecab.sensors.models import (SensorKind, SensorNoise, channel_bank, sensors_init,
                                          sensors_measure)


def run(bank, truth, seed=1):
    n, k = truth.shape
    _, noise = SensorNoise(seed, 1, k, 1).block(0, n)
    state, out, y = np.empty(k), np.empty(k), np.empty((n, k))
    sensors_init(bank, truth[0], state)
    for i in range(n):
        y[i] = sensors_measure(bank, truth[i], state, noise[i], out)
    return y


def quiet(**overrides):
    keys = {f"{s}_noise_rms": 0.0 for s in ("gyro", "accel", "incl", "position", "pressure")}
    keys.update({f"{s}_resolution": 0.0 for s in ("gyro", "accel", "incl", "position",
                                                   "pressure")})
    keys.update(overrides)
    return from_mapping({"sensors": keys})


def test_low_pass_bandwidth_is_the_sensors():
    """Inclinometer at 18 Hz (7.2): gain at f_c is 1/sqrt(2) in continuous time."""
    ts = 1e-4
    bank = channel_bank(quiet(), [SensorKind.INCLINATION], ts)
    t = np.arange(0, 1.0, ts)
    truth = 0.1 * np.sin(2 * np.pi * 18.0 * t)[:, None]
    y = run(bank, truth)[t > 0.5, 0]
    assert np.abs(y).max() / 0.1 == pytest.approx(1 / math.sqrt(2), rel=0.01)


def test_noise_rms_and_determinism():
    p = default("cabin")
    bank = channel_bank(p, [SensorKind.GYRO] * 2, 0.002)
    truth = np.zeros((20000, 2))
    y1, y2, y3 = run(bank, truth, 7), run(bank, truth, 7), run(bank, truth, 8)
    assert np.array_equal(y1, y2) and not np.array_equal(y1, y3)
    assert y1.std() == pytest.approx(p.sensors.gyro_noise_rms, rel=0.05)


def test_quantisation_and_range():
    p = from_mapping({"sensors": {"pressure_noise_rms": 0.0}})
    bank = channel_bank(p, [SensorKind.PRESSURE], 0.002)
    res = p.sensors.pressure_resolution
    truth = np.array([[123.4e5], [500e5], [-3e5]])
    bank[0, 0] = 0.0  # no filter lag for this check
    y = run(bank, truth)[:, 0]
    assert y[0] == pytest.approx(round(123.4e5 / res) * res)
    assert y[1] == p.sensors.pressure_range and y[2] == 0.0


def test_disabled_sensors_pass_the_truth():
    p = from_mapping({"sensors": {"enabled": False}})
    bank = channel_bank(p, list(SensorKind), 0.002)
    truth = np.random.default_rng(0).normal(size=(50, len(SensorKind)))
    assert np.array_equal(run(bank, truth), truth)


def test_noise_blocks_do_not_depend_on_how_the_run_is_cut():
    """Drawn at once or in uneven segments, every sample gets the same noise."""
    whole = SensorNoise(5, 9, 8, 10).block(0, 1000)
    parts = [SensorNoise(5, 9, 8, 10)]
    cuts = [0, 3, 10, 11, 257, 600, 1000]
    outer, inner = zip(*(parts[0].block(a, b) for a, b in zip(cuts[:-1], cuts[1:])))
    assert np.array_equal(np.vstack(inner), whole[1])
    assert np.array_equal(np.vstack(outer), whole[0]) and whole[0].shape == (100, 9)
    other = SensorNoise(6, 9, 8, 10).block(0, 1000)
    assert not np.array_equal(other[1], whole[1])
