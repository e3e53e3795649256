"""Measured-data import: round trip through a CSV of known sines, and every refusal."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from activecab.errors import InputError
from activecab.excitation import build
from activecab.excitation.measured import DEFAULT_HEADER, load_csv
from activecab.excitation.signals import sine, superpose

FS = 100.0
T = 60.0
HEAVE = (0.02, 1.3, 0.3)    # amplitude m, Hz, phase
ROLL = (0.03, 0.7, 1.0)     # rad
PITCH = (0.02, 2.1, 0.0)    # rad


def _sine(spec, t, order=0):
    a, f, ph = spec
    w = 2 * np.pi * f
    return [a * np.sin(w * t + ph), a * w * np.cos(w * t + ph),
            -a * w**2 * np.sin(w * t + ph)][order]


def _write(path, header, rows):
    lines = [",".join(header)] + [",".join(str(v) for v in r) for r in rows]
    path.write_text("\n".join(lines) + "\n")
    return path


def _good_rows(t=None):
    t = np.arange(0, T, 1 / FS) if t is None else t
    # gravity and sensor biases on top: drift removal must take them out
    az = _sine(HEAVE, t, 2) + 9.81 + 0.05
    rr = _sine(ROLL, t, 1) + 0.002
    pr = _sine(PITCH, t, 1) - 0.001
    return t, np.column_stack([t, az, rr, pr])


@pytest.mark.parametrize("rate", [None, 200.0, 50.0])
def test_round_trip_known_sines(tmp_path, rate):
    """Integrated heave and angles equal the known sines within 0.5 % in the interior."""
    _, rows = _good_rows()
    f = _write(tmp_path / "run.csv", DEFAULT_HEADER, rows)
    m = load_csv(f, rate_hz=rate)
    assert m.label == "measured run.csv" and m.meta["kind"] == "measured"
    assert not m.has_horizontal and not np.any(m.horizontal_acceleration)  # no columns
    assert m.dt == pytest.approx(1 / (rate or FS))
    inner = (m.t > 10) & (m.t < m.t[-1] - 10)
    for j, spec in enumerate((HEAVE, ROLL, PITCH)):
        for order, arr in enumerate((m.position, m.velocity, m.acceleration)):
            ref = _sine(spec, m.t, order)
            scale = np.max(np.abs(ref))
            err = np.max(np.abs(arr[inner, j] - ref[inner])) / scale
            assert err < 5e-3, (j, order, err)
            # near the ends the error stays bounded (the first samples of a
            # differentiated, down-sampled rate are the worst, about 30 %)
            assert np.max(np.abs(arr[:, j] - ref)) / scale < (0.1 if order < 2 else 0.4)


def test_angles_heave_and_mapped_columns(tmp_path):
    """Positions are kept as given (the heave's mean removed), differentiated spectrally."""
    t = np.arange(0, 30, 1 / FS)
    rows = np.column_stack([t, _sine(HEAVE, t) + 3.0, _sine(ROLL, t) + 0.05,
                            _sine(PITCH, t), np.ones_like(t)])
    f = _write(tmp_path / "imu.csv", ["t", "z", "phi", "theta", "other"], rows)
    m = load_csv(f, columns={"time_s": "t", "heave_m": "z", "roll_rad": "phi",
                             "pitch_rad": "theta"})
    inner = (m.t > 2) & (m.t < 28)
    np.testing.assert_allclose(m.position[:, 1], _sine(ROLL, t) + 0.05, atol=1e-12)
    np.testing.assert_allclose(m.position[:, 0], _sine(HEAVE, t) - np.mean(_sine(HEAVE, t)),
                               atol=1e-12)
    for j, spec in enumerate((HEAVE, ROLL, PITCH)):
        ref = _sine(spec, m.t, 2)
        assert np.max(np.abs(m.acceleration[inner, j] - ref[inner])) < 5e-3 * np.max(ref)
    assert m.meta["columns"] == {"heave": "z", "roll": "phi", "pitch": "theta"}


def test_jittered_time_is_uniformised(tmp_path):
    rng = np.random.default_rng(0)
    t = np.arange(0, T, 1 / FS) + rng.uniform(-0.1, 0.1, int(T * FS)) / FS
    _, rows = _good_rows(t)
    m = load_csv(_write(tmp_path / "jitter.csv", DEFAULT_HEADER, rows))
    assert m.meta["uniformised"]
    assert np.allclose(np.diff(m.t), 1 / FS, rtol=1e-3)
    inner = (m.t > 10) & (m.t < m.t[-1] - 10)
    ref = _sine(ROLL, m.t)
    assert np.max(np.abs(m.position[inner, 1] - ref[inner])) < 0.01 * ROLL[0]


def test_build_reads_a_file_and_crops(tmp_path):
    _, rows = _good_rows()
    f = _write(tmp_path / "run.csv", DEFAULT_HEADER, rows)
    m = build(csv=f, duration=30.0, dt=0.01)
    assert m.t[-1] == pytest.approx(30.0) and m.meta["file"] == str(f)


def _one_line(err):
    text = str(err.value)
    assert "\n" not in text
    return text


def test_refuses_non_monotonic_time(tmp_path):
    _, rows = _good_rows()
    rows[500, 0] = rows[498, 0]
    f = _write(tmp_path / "bad.csv", DEFAULT_HEADER, rows)
    with pytest.raises(InputError) as err:
        load_csv(f)
    assert _one_line(err).startswith(f"{f}: column 'time_s' line 502 = 4.98: time must "
                                     f"increase strictly")


def test_refuses_nan_and_empty(tmp_path):
    _, rows = _good_rows()
    rows = rows.astype(object)
    rows[100, 2] = "nan"
    with pytest.raises(InputError) as err:
        load_csv(_write(tmp_path / "nan.csv", DEFAULT_HEADER, rows))
    assert "column 'roll_rate_rad_s' line 102 = 'nan': a finite number" in _one_line(err)
    rows[100, 2] = ""
    with pytest.raises(InputError, match="line 102 = '': a number"):
        load_csv(_write(tmp_path / "empty.csv", DEFAULT_HEADER, rows))


def test_refuses_gap(tmp_path):
    t, rows = _good_rows()
    rows = np.delete(rows, range(1000, 1010), axis=0)
    with pytest.raises(InputError) as err:
        load_csv(_write(tmp_path / "gap.csv", DEFAULT_HEADER, rows))
    assert "line 1002 = 10.1: a gap of 0.11 s after 9.99 s" in _one_line(err)


def test_refuses_absurd_value(tmp_path):
    _, rows = _good_rows()
    rows[3000, 1] = 981.0  # cm/s^2 by mistake
    with pytest.raises(InputError) as err:
        load_csv(_write(tmp_path / "units.csv", DEFAULT_HEADER, rows))
    assert ("column 'heave_acc_m_s2' line 3002 = 981.0: |value| <= 50 m/s^2"
            in _one_line(err))
    _, rows = _good_rows()
    rows[10, 3] = 57.3  # deg/s
    with pytest.raises(InputError, match=r"'pitch_rate_rad_s' line 12 = 57.3: \|value\| <= 5"):
        load_csv(_write(tmp_path / "deg.csv", DEFAULT_HEADER, rows))


def test_refuses_missing_column(tmp_path):
    _, rows = _good_rows()
    f = _write(tmp_path / "cols.csv", ["time_s", "heave_acc_m_s2", "roll_rate_rad_s", "x"],
               rows)
    with pytest.raises(InputError) as err:
        load_csv(f)
    assert "no pitch column ('pitch_rate_rad_s' or 'pitch_rad')" in _one_line(err)
    with pytest.raises(InputError, match="columns = 'yaw_rate'"):
        load_csv(f, columns={"yaw_rate": "x"})


def test_refuses_too_short(tmp_path):
    _, rows = _good_rows()
    with pytest.raises(InputError) as err:
        load_csv(_write(tmp_path / "short.csv", DEFAULT_HEADER, rows[:1500]))
    assert "= '14.99 s': too short: at least 20 s" in _one_line(err)
    with pytest.raises(InputError, match="'10 samples': too short"):
        load_csv(_write(tmp_path / "tiny.csv", DEFAULT_HEADER, rows[:10]))


def test_refuses_ragged_rows_and_non_csv(tmp_path):
    _, rows = _good_rows()
    f = _write(tmp_path / "ragged.csv", DEFAULT_HEADER, rows)
    lines = f.read_text().splitlines()
    lines[7] += ",1.0"
    f.write_text("\n".join(lines))
    with pytest.raises(InputError, match="line 8 = .*: 4 comma-separated fields"):
        load_csv(f)
    binary = tmp_path / "data.xlsx"
    binary.write_bytes(b"PK\x03\x04\x00\x00binary")
    with pytest.raises(InputError, match="not a CSV file: binary content"):
        load_csv(binary)
    text = tmp_path / "notes.txt"
    text.write_text("just some words\nno table here\n")
    with pytest.raises(InputError, match="not a CSV file: no comma-separated header"):
        load_csv(text)
    with pytest.raises(InputError, match="cannot read the CSV file"):
        load_csv(tmp_path / "missing.csv")


def test_refuses_too_slow_sampling(tmp_path):
    t = np.arange(0, 60, 0.1)
    _, rows = _good_rows(t)
    with pytest.raises(InputError, match="= '10 Hz': a sampling rate between 20"):
        load_csv(_write(tmp_path / "slow.csv", DEFAULT_HEADER, rows))


@settings(max_examples=12)
@given(f=st.floats(0.5, 8.0), phase=st.floats(0.0, 6.283), rate=st.sampled_from([50.0,
                                                                                  100.0]))
def test_round_trip_property(tmp_path_factory, f, phase, rate):
    """Any roll sine in the comfort band comes back within 1 % after integration."""
    t = np.arange(0, 30, 1 / rate)
    spec = (0.01, f, phase)
    rows = np.column_stack([t, _sine(HEAVE, t, 2), _sine(spec, t, 1), _sine(PITCH, t, 1)])
    path = tmp_path_factory.mktemp("prop") / "p.csv"
    m = load_csv(_write(path, DEFAULT_HEADER, rows))
    inner = (m.t > 8) & (m.t < m.t[-1] - 8)
    ref = _sine(spec, m.t)
    assert np.max(np.abs(m.position[inner, 1] - ref[inner])) < 0.01 * spec[0]


SIX_HEADER = DEFAULT_HEADER + ("longitudinal_acc_m_s2", "lateral_acc_m_s2", "yaw_rate_rad_s")


def _six_axis_motion():
    """A known motion on all six axes, each a sine in the band H passes (> 10 f_c)."""
    return superpose(sine("heave", 0.02, 1.3, T, 1 / FS), sine("roll", 0.03, 1.1, T, 1 / FS),
                     sine("pitch", 0.02, 2.1, T, 1 / FS),
                     sine("longitudinal", 0.01, 1.2, T, 1 / FS),
                     sine("lateral", 0.03, 1.7, T, 1 / FS), sine("yaw", 0.005, 1.4, T, 1 / FS))


def _six_rows(motion):
    """The file's columns of ``motion``: accelerations and rates, with gravity and biases."""
    a, v = motion.acceleration, motion.velocity
    ha, hv = motion.horizontal_acceleration, motion.horizontal_velocity
    return np.column_stack([motion.t, a[:, 0] + 9.81, v[:, 1] + 0.002, v[:, 2] - 0.001,
                            ha[:, 0] + 0.3, ha[:, 1] - 0.2, hv[:, 2] + 0.001])


@pytest.mark.parametrize("rate", [None, 200.0])
def test_six_axis_round_trip(tmp_path, rate):
    """All six columns from a known six-axis motion: every axis's position, velocity and
    acceleration come back within 0.5 % of its peak in the interior (the band 1-2.1 Hz
    lies above 10 f_c, where H is within 1e-4 of 1); the biases go with the drift."""
    motion = _six_axis_motion()
    f = _write(tmp_path / "six.csv", SIX_HEADER, _six_rows(motion))
    m = load_csv(f, rate_hz=rate)
    assert m.has_horizontal
    assert m.meta["columns"] == {"heave": "heave_acc_m_s2", "roll": "roll_rate_rad_s",
                                 "pitch": "pitch_rate_rad_s",
                                 "longitudinal": "longitudinal_acc_m_s2",
                                 "lateral": "lateral_acc_m_s2", "yaw": "yaw_rate_rad_s"}
    inner = (m.t > 10) & (m.t < m.t[-1] - 10)
    for got, ref in zip(m.six_axis(), motion.six_axis()):
        for j in range(6):
            expected = np.interp(m.t, motion.t, ref[:, j])
            scale = np.max(np.abs(ref[:, j]))
            assert np.max(np.abs(got[inner, j] - expected[inner])) < 5e-3 * scale, j


def test_optional_columns_alone_and_mapped(tmp_path):
    """Only the lateral acceleration, under another name: that axis moves, the others of
    the horizontal motion stay at rest."""
    motion = _six_axis_motion()
    rows = _six_rows(motion)[:, [0, 1, 2, 3, 5]]
    f = _write(tmp_path / "lat.csv", list(DEFAULT_HEADER) + ["ay"], rows)
    m = load_csv(f, columns={"lateral_acc_m_s2": "ay"})
    assert m.meta["columns"]["lateral"] == "ay" and "yaw" not in m.meta["columns"]
    inner = (m.t > 10) & (m.t < m.t[-1] - 10)
    ref = motion.horizontal_position[:, 1]
    assert np.max(np.abs(m.horizontal_position[inner, 1] - ref[inner])) < 5e-3 * 0.03
    assert not np.any(m.horizontal_position[:, [0, 2]])
    cropped = build(csv=f, duration=30.0, dt=0.01, columns={"lateral_acc_m_s2": "ay"})
    np.testing.assert_array_equal(cropped.horizontal_position,
                                  m.horizontal_position[:cropped.n_samples])


def test_refuses_bad_optional_columns(tmp_path):
    """NaN, a lateral acceleration in cm/s^2 and a yaw rate in deg/s: one line each, the
    file, column and line, the value and what is allowed; a mapped column not in the file."""
    rows = _six_rows(_six_axis_motion()).astype(object)
    rows[200, 5] = "nan"
    f = _write(tmp_path / "nan.csv", SIX_HEADER, rows)
    with pytest.raises(InputError) as err:
        load_csv(f)
    assert _one_line(err) == (f"{f}: column 'lateral_acc_m_s2' line 202 = 'nan': a finite "
                              f"number (NaN values are not allowed)")
    rows = _six_rows(_six_axis_motion())
    rows[3000, 4] = 981.0   # cm/s^2 by mistake
    f = _write(tmp_path / "units.csv", SIX_HEADER, rows)
    with pytest.raises(InputError) as err:
        load_csv(f)
    assert _one_line(err) == (f"{f}: column 'longitudinal_acc_m_s2' line 3002 = 981.0: "
                              f"|value| <= 50 m/s^2; larger is a unit mistake or a sensor "
                              f"fault")
    rows = _six_rows(_six_axis_motion())
    rows[10, 6] = 57.3      # deg/s
    with pytest.raises(InputError, match=r"'yaw_rate_rad_s' line 12 = 57.3: \|value\| <= 5 "
                                         r"rad/s"):
        load_csv(_write(tmp_path / "deg.csv", SIX_HEADER, rows))
    _, rows = _good_rows()
    f = _write(tmp_path / "three.csv", DEFAULT_HEADER, rows)
    with pytest.raises(InputError) as err:
        load_csv(f, columns={"yaw_rate_rad_s": "gz"})
    assert "no column 'gz', which columns= names as yaw_rate_rad_s" in _one_line(err)
