"""Result datasets: NetCDF round trip with units and provenance; atomic writes."""

import numpy as np
import pytest

from activecab.errors import InputError
from activecab.simulation.results import TimeSeries, read_netcdf


def test_round_trip_keeps_values_units_and_provenance(tmp_path):
    t = np.linspace(0, 1, 11)
    ts = TimeSeries(t, attrs={"params": "cabin", "excitation": {"kind": "synthetic",
                                                                 "seed": 3}})
    ts.add("phi", np.sin(t), "rad", "upper-frame roll")
    ts.add("stroke", np.column_stack([t, 2 * t, 3 * t, 4 * t]), "m", "cylinder positions")
    path = ts.write_netcdf(tmp_path / "run.nc")
    back = read_netcdf(path)
    assert np.array_equal(back.t, t)
    assert np.array_equal(back["phi"], np.sin(t)) and back.series["phi"].unit == "rad"
    assert back["stroke"].shape == (11, 4)
    assert back.attrs == {"params": "cabin", "excitation": {"kind": "synthetic", "seed": 3}}
    assert [p.name for p in tmp_path.iterdir()] == ["run.nc"]


def test_wrong_length_is_refused():
    ts = TimeSeries(np.arange(3.0))
    with pytest.raises(ValueError, match="2 samples, expected 3"):
        ts.add("x", [1.0, 2.0], "m")


def test_unreadable_file(tmp_path):
    bad = tmp_path / "bad.nc"
    bad.write_text("not netcdf")
    with pytest.raises(InputError, match="not a readable NetCDF"):
        read_netcdf(bad)
