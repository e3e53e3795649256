"""The result of a simulation: named time series with units, and its provenance.

Written as NetCDF-4 (:mod:`activecab.simulation.netcdf`: HDF5 through h5netcdf, chunked
and compressed, CF attributes), which keeps each variable's unit and long name and the
run's provenance as attributes and opens in xarray, netCDF4, MATLAB or ncdump. Files are
written to a temporary name and renamed. In memory,
:meth:`TimeSeries.to_xarray` and :meth:`TimeSeries.to_pandas` give the same data as an
``xarray.Dataset`` (a ``cylinder`` dimension) or a ``pandas.DataFrame`` (xarray and pandas
are imported only then).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from activecab.outputs import atomic_path

__all__ = ["CORNERS", "Series", "TimeSeries", "read_netcdf"]

CORNERS = ("FL", "FR", "RL", "RR")
"""The corners of cylinders 1-4: front-left, front-right, rear-left, rear-right."""


@dataclass(frozen=True)
class Series:
    """One variable: values over time (first axis), its unit and what it is."""

    values: np.ndarray
    unit: str
    description: str = ""


@dataclass
class TimeSeries:
    """Named series sampled at the times ``t`` (s), with provenance ``attrs``.

    Attributes
    ----------
    t : ndarray, shape (N,)
    series : dict of str to Series
        Each with first dimension N; a second dimension (e.g. the four cylinders) is kept.
    attrs : dict
        Provenance: parameter set, excitation (kind, seed, file), model, controller,
        package version. Nested values are stored as JSON.
    """

    t: np.ndarray
    series: dict[str, Series] = field(default_factory=dict)
    attrs: dict = field(default_factory=dict)

    def add(self, name: str, values, unit: str, description: str = "") -> None:
        """Add a series.

        Parameters
        ----------
        name : str
            Variable name (letters, digits, underscores).
        values : array_like
            Shape (N,) or (N, M), N the number of time samples.
        unit : str
        description : str
        """
        values = np.asarray(values, dtype=float)
        if values.shape[0] != self.t.shape[0]:
            raise ValueError(f"{name}: {values.shape[0]} samples, expected {self.t.shape[0]}")
        self.series[name] = Series(values, unit, description)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.series[name].values

    def to_xarray(self):
        """The series as an ``xarray.Dataset``.

        One ``time`` coordinate (s); series of four columns share a ``cylinder`` dimension
        labelled 1-4 with the corners ``FL``, ``FR``, ``RL``, ``RR`` as the coordinate
        ``corner``; other second dimensions are ``<name>_index``. Every variable has
        ``units`` and ``long_name`` attributes; the provenance is in ``Dataset.attrs``
        (nested values as JSON text, as in the NetCDF file, so that ``to_netcdf`` works).

        Returns
        -------
        xarray.Dataset
        """
        import xarray as xr

        data, cylinders = {}, False
        for name, s in self.series.items():
            attrs = {"units": s.unit, "long_name": s.description or name}
            if s.values.ndim == 1:
                dims = ("time",)
            elif s.values.shape[1] == len(CORNERS):
                dims, cylinders = ("time", "cylinder"), True
            else:
                dims = ("time", f"{name}_index")
            data[name] = (dims, s.values, attrs)
        coords = {"time": ("time", self.t, {"units": "s", "long_name": "time"})}
        if cylinders:
            coords["cylinder"] = ("cylinder", np.arange(1, len(CORNERS) + 1),
                                  {"units": "1", "long_name": "cylinder (1 front-left, "
                                   "2 front-right, 3 rear-left, 4 rear-right)"})
            coords["corner"] = ("cylinder", np.array(CORNERS),
                                {"long_name": "corner of the cylinder"})
        return xr.Dataset(data, coords=coords, attrs=_flat_attrs(self.attrs))

    def to_pandas(self):
        """The series as a ``pandas.DataFrame`` indexed by time (s).

        One column per scalar series (``phi``) and per cylinder of the four-column ones
        (``x_cyl_1`` ... ``x_cyl_4``, cylinders 1 FL, 2 FR, 3 RL, 4 RR); other second
        dimensions likewise by index from 1. ``DataFrame.attrs`` holds ``units`` (column
        to unit) and ``provenance`` (the run's attributes).

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        columns, units = {}, {}
        for name, s in self.series.items():
            if s.values.ndim == 1:
                columns[name], units[name] = s.values, s.unit
                continue
            for j in range(s.values.shape[1]):
                key = f"{name}_{j + 1}"
                columns[key], units[key] = s.values[:, j], s.unit
        df = pd.DataFrame(columns, index=pd.Index(self.t, name="time"))
        df.attrs = {"units": units, "provenance": dict(self.attrs)}
        return df

    def variables(self):
        """The series as :class:`~activecab.simulation.netcdf.Variable` records."""
        from activecab.simulation.netcdf import Variable

        return [Variable(name, 0 if v.values.ndim == 1 else v.values.shape[1], v.unit,
                         v.description or name) for name, v in self.series.items()]

    def write_netcdf(self, path: str | Path) -> Path:
        """Write the dataset as NetCDF-4 (HDF5, compressed) atomically.

        The layout of :mod:`activecab.simulation.netcdf`: a ``cylinder`` dimension with
        the corners, CF attributes (``units``, ``long_name``), the provenance.

        Parameters
        ----------
        path : str or Path
        """
        from activecab.simulation.netcdf import NetCDFWriter

        with atomic_path(path) as tmp:
            w = NetCDFWriter(tmp, self.t.size, self.variables(), self.attrs, CORNERS)
            try:
                w.write(self.t, {name: s.values for name, s in self.series.items()})
                w.close()
            except BaseException:
                w.abort()
                raise
        return Path(path)


def _flat_attrs(attrs: dict) -> dict:
    """Provenance as NetCDF-storable attributes (:func:`activecab.simulation.netcdf.flat_attrs`)."""
    from activecab.simulation.netcdf import flat_attrs

    return flat_attrs(attrs)


def read_netcdf(path: str | Path) -> TimeSeries:
    """Read a dataset written by :meth:`TimeSeries.write_netcdf` or ``activecab simulate``.

    NetCDF-4 files of this version and the NetCDF-3 files of earlier ones.

    Parameters
    ----------
    path : str or Path
    """
    from activecab.simulation.netcdf import read_arrays

    attrs, t, variables = read_arrays(path)
    ts = TimeSeries(t, attrs=attrs)
    for name, (values, unit, description) in variables.items():
        ts.series[name] = Series(values, unit, description)
    return ts
