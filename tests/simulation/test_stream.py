"""Runs consumed as they come: chunked metrics equal the whole record's, files equal memory."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from activecab.cli import main
from activecab.comfort.accumulate import ComfortAccumulator
from activecab.comfort.evaluate import evaluate_seat
from activecab.comfort.seat import SeatMotion
from activecab.params import default
from activecab.simulation.digest import digest_of
from activecab.simulation.matfile import read_mat
from activecab.simulation.results import read_netcdf
from activecab.simulation.scenario import load_scenario
from activecab.simulation.statistics import RunStatistics
from activecab.simulation.summary import comfort_of, summarize
from activecab.studies.main_job import build_excitation, run_main_job

FS = 250.0
PARAMS = default("cabin")


def _split(x, borders):
    return np.split(x, sorted(set(b for b in borders if 0 < b < x.shape[0])))


def _close(ref, new, path=""):
    """Every number of ``new`` within 1e-9 relative of ``ref``, text equal."""
    if isinstance(ref, dict):
        assert set(ref) == set(new), path
        for k in ref:
            _close(ref[k], new[k], f"{path}.{k}")
    elif isinstance(ref, (list, tuple)):
        for i, (a, b) in enumerate(zip(ref, new, strict=True)):
            _close(a, b, f"{path}[{i}]")
    elif isinstance(ref, (int, float)) and not isinstance(ref, bool):
        assert new == pytest.approx(ref, rel=1e-9, abs=1e-300), path
    else:
        assert new == ref, path


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31), seconds=st.floats(2.5, 40.0),
       borders=st.lists(st.integers(0, 10_000), max_size=12))
def test_chunked_comfort_equals_the_whole_record(seed, seconds, borders):
    """Random signals with shocks, cut at random borders (one-sample chunks included)."""
    rng = np.random.default_rng(seed)
    n = int(seconds * FS)
    t = np.arange(n) / FS
    acc = rng.standard_normal((n, 6)) * [0.4, 0.3, 0.6, 0.2, 0.2, 0.1] + 0.1
    acc[rng.integers(0, n, 5), 2] += 6.0  # shocks for the MTVV and the crest factor
    seat = SeatMotion(t, *(acc[:, j].copy() for j in range(6)), point=(0.1, 0.2, 0.5))
    whole = evaluate_seat(seat)
    acc_c = ComfortAccumulator(seat.fs, seat.point, 8 * 3600.0)
    for part in _split(acc, borders + [1, 2]):
        acc_c.weighted(part)
    _close(whole.to_dict(), acc_c.result().to_dict())


@pytest.fixture(scope="module")
def runs():
    motion = build_excitation(PARAMS, load_scenario(None), duration=25.0)
    return motion, run_main_job(PARAMS, motion, ("passive", "active"))


@pytest.mark.parametrize("ctrl", ["passive", "active"])
def test_the_streamed_summary_equals_the_whole_record_one(runs, ctrl):
    _, job = runs
    ts = job.runs[ctrl]
    whole = summarize(ts, PARAMS, ctrl, comfort_of(ts, PARAMS))
    streamed = dict(job.summary[ctrl])
    streamed.pop("wall_time_s")
    _close(whole, streamed)


@given(borders=st.lists(st.integers(0, 6250), max_size=8))
@settings(max_examples=10, deadline=None)
def test_run_statistics_do_not_depend_on_the_chunks(runs, borders):
    _, job = runs
    ts = _copy(job.runs["active"], np.arange(job.runs["active"].t.size))
    u = ts.series["u_valve"].values
    u[: u.shape[0] // 3, 1] = PARAMS.hydraulics.U_max  # one valve saturated a third of the time
    stats = RunStatistics(PARAMS, "active")
    for idx in _split(np.arange(ts.t.size), borders):
        stats.feed(_copy(ts, idx))
    whole = summarize(ts, PARAMS, "active")
    _close({k: whole[k] for k in stats.summary()}, stats.summary())
    # a fraction of valve-samples, as the whole-record summary counts it (1/3 of one of 4)
    assert stats.summary()["force"]["valve_saturated_fraction"] == pytest.approx(1 / 12,
                                                                                   abs=2e-3)


def _copy(ts, idx):
    """The samples ``idx`` of ``ts``, copied."""
    part = type(ts)(ts.t[idx])
    for name, s in ts.series.items():
        part.series[name] = type(s)(s.values[idx].copy(), s.unit, s.description)
    return part


def test_the_digest_spectra_are_scipys_on_the_whole_record(runs):
    from activecab.comfort.spectra import frame_transmissibility, psd
    from activecab.simulation.summary import lower_motion, upper_motion

    _, job = runs
    ts, d = job.runs["active"], job.digest("active")
    f, p = psd(upper_motion(ts)[2][:, 0], FS, 10.0)
    np.testing.assert_allclose(d.psd_upper[:, 0], p, rtol=1e-9, atol=1e-300)
    tr = frame_transmissibility(lower_motion(ts)[0], upper_motion(ts)[0], FS, 10.0)
    band = tr["roll"].f <= 10.0  # what the figure shows (above, H1 of rounding noise)
    np.testing.assert_allclose(np.abs(d.transmissibility["roll"].h)[band],
                               tr["roll"].magnitude[band], rtol=1e-9)
    assert d.window.t[-1] <= 45.0 and d.strokes[0][0].size <= 4000


@pytest.fixture(scope="module")
def streamed(runs, tmp_path_factory):
    motion, _ = runs
    out = tmp_path_factory.mktemp("streamed")
    job = run_main_job(PARAMS, motion, ("passive", "active"), out=out)
    return out, job


def test_the_streamed_files_hold_the_in_memory_run(runs, streamed):
    _, mem = runs
    out, job = streamed
    assert job.runs == {} and {p.name for p in out.iterdir()} == {
        "passive.nc", "active.nc", "flows.parquet"}
    for ctrl in ("passive", "active"):
        ref, back = mem.runs[ctrl], read_netcdf(out / f"{ctrl}.nc")
        np.testing.assert_array_equal(back.t, ref.t)
        assert set(back.series) == set(ref.series)
        for name, s in ref.series.items():
            np.testing.assert_array_equal(back[name], s.values, err_msg=name)
            assert back.series[name].unit == s.unit
        assert back.attrs == json.loads(json.dumps(ref.attrs, default=str))
        a, b = dict(mem.summary[ctrl]), dict(job.summary[ctrl])
        a.pop("wall_time_s"), b.pop("wall_time_s")
        assert a == b  # the same chunks, the same arithmetic: bit for bit


def test_the_files_open_in_xarray_with_a_cylinder_dimension_and_cf_attributes(streamed):
    import xarray as xr

    out, _ = streamed
    with xr.open_dataset(out / "active.nc", engine="h5netcdf") as ds:
        assert ds.attrs["Conventions"].startswith("CF-")
        assert ds["x_cyl"].dims == ("time", "cylinder")
        assert list(ds["corner"].values) == ["FL", "FR", "RL", "RR"]
        assert list(ds["cylinder"].values) == [1, 2, 3, 4]
        assert ds["x_cyl"].attrs["units"] == "m" and ds["x_cyl"].attrs["long_name"]
        assert ds["seat_acc_z_w"].attrs["units"] == "m/s^2"
        assert "Wk" in ds["seat_acc_z_w"].attrs["long_name"]
        assert ds["q_supply"].encoding.get("zlib") or ds["q_supply"].encoding.get(
            "compression") == "gzip"


def test_the_weighted_seat_acceleration_gives_the_summary_aw(streamed):
    out, job = streamed
    ts = read_netcdf(out / "active.nc")
    aw = float(np.sqrt(np.mean(ts["seat_acc_z_w"] ** 2)))
    assert aw == pytest.approx(job.summary["active"]["comfort"]["aw_z"], rel=1e-12)


def test_format_mat_round_trip_and_log_rate(tmp_path, capsys):
    out = tmp_path / "m"
    assert main(["simulate", "--duration", "3", "--hardware", "active", "--format", "mat",
                 "--log-rate", "50", "--no-report", "--json", "--out", str(out)]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert {p.name for p in out.iterdir()} == {"summary.json", "active.mat", "flows.parquet"}
    m = read_mat(out / "active.mat")
    assert m["time"].size == 151 and np.allclose(np.diff(m["time"]), 0.02)
    assert m["x_cyl"].shape == (151, 4) and m["units"]["x_cyl"] == "m"
    assert m["corner"] == ["FL", "FR", "RL", "RR"]
    assert json.loads(m["attrs"]["settings"])["log_every"] == 2

    full = tmp_path / "f"
    assert main(["simulate", "--duration", "3", "--hardware", "active", "--no-report",
                 "--json", "--out", str(full)]) == 0
    same = json.loads(capsys.readouterr().out)
    ts = read_netcdf(full / "active.nc")
    assert ts.t.size == 751  # 250 Hz: the default stored rate
    # the stored rate changes the files, not the numbers: every fifth row of the log
    np.testing.assert_array_equal(m["x_cyl"], ts["x_cyl"][::5])
    np.testing.assert_array_equal(m["seat_acc_z_w"], ts["seat_acc_z_w"][::5])
    assert summary["active"]["comfort"] == same["active"]["comfort"]


def test_the_report_of_a_run_draws_from_its_digest(runs):
    _, job = runs
    d = digest_of(job.runs["active"])
    assert d.flows[4][0].size <= 4000 and d.mean_total_lpm == pytest.approx(
        job.summary["active"]["flow"]["mean_total_lpm"], rel=1e-12)
