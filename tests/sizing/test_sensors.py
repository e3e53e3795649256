"""Sensor requirements per loop (chapter 7) and the check of catalogue sensors."""

import math

import pytest

from activecab.params import default
from activecab.sizing.catalogue import SensorEntry, load_catalogue
from activecab.sizing.sensors import check_sensor, sensor_requirements


def test_requirements_follow_the_rules():
    p = default()
    req = sensor_requirements(p)
    # 10 x the 5 Hz top of the vibration band (above the 15 rad/s = 2.39 Hz outer loop)
    assert req["rate"].bandwidth_hz == pytest.approx(50.0)
    assert req["pressure"].bandwidth_hz == pytest.approx(150.0)     # 10 x 15 Hz
    assert req["pressure"].sample_rate_hz == pytest.approx(500.0)
    assert req["angle"].bandwidth_hz == pytest.approx(5.0)          # 10 x 0.5 Hz
    # rate: 0.1 x 2 pi x 1 Hz x 0.2 deg
    assert req["rate"].resolution == pytest.approx(0.1 * 2 * math.pi * 0.2)
    # pressure: 75 N over two independent sensors on A_A and A_B
    h = p.hydraulics
    assert req["pressure"].resolution == pytest.approx(
        75.0 / math.hypot(h.A_A, h.A_B) / 1e5)
    assert req["pressure"].range_max == pytest.approx(240.0)


def test_pass_fail_unknown_with_reasons():
    req = sensor_requirements(default())["rate"]
    good = check_sensor(SensorEntry(name="g", kind="rate", bandwidth_hz=330.0,
                                    resolution=0.05, output_rate_hz=800.0), req)
    assert good.verdict == "pass"
    assert any("Nyquist" in n for n in good.notes)      # 330 Hz > 25 Hz: filter first
    slow = check_sensor(SensorEntry(name="s", kind="rate", bandwidth_hz=30.0,
                                    resolution=0.05), req)
    assert slow.verdict == "fail"
    bad = [c for c in slow.checks if c.ok is False]
    assert len(bad) == 1 and "30 Hz < 50 Hz needed" in bad[0].reason
    open_ = check_sensor(SensorEntry(name="u", kind="rate", resolution=0.05), req)
    assert open_.verdict == "unknown"
    coarse = check_sensor(SensorEntry(name="c", kind="rate", bandwidth_hz=330.0,
                                      resolution=0.5), req)
    assert coarse.verdict == "fail"


def test_thesis_sensors():
    p = default()
    req = sensor_requirements(p)
    verdicts = {s.name: check_sensor(s, req[s.kind]) for s in load_catalogue().sensors}
    assert verdicts["ADIS16362 gyroscope"].verdict == "pass"
    assert verdicts["ADIS16362 accelerometer"].verdict == "pass"
    incl = verdicts["GEMAC IS2A 33P18 inclinometer"]
    by = {c.name: c for c in incl.checks}
    assert by["bandwidth"].ok and by["accuracy"].ok and by["range"].ok
    assert by["resolution"].ok is None                  # the thesis prints none
    press = verdicts["Pressure transmitter 0-400 bar, 0-10 V"]
    assert press.verdict == "unknown"                   # no bandwidth printed
    assert {c.name: c for c in press.checks}["range"].ok
