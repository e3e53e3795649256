"""A run's series as a MATLAB file (``--format mat``), through ``scipy.io.savemat``.

:class:`MatFile` takes the chunks of a run (:mod:`activecab.simulation.stream`) and writes
one MAT-file (level 5, compressed) when the run is complete: ``time`` (N x 1, s), each
series by name (N x 1, or N x 4 for the four cylinders), ``cylinder`` (1-4) and
``corner`` (FL FR RL RR), and structs ``units`` and ``long_name`` (series name to text)
and ``attrs`` (the provenance, nested values as JSON text). MATLAB reads it with
``load``. A MAT-file cannot be appended to, so this one holds the run's stored series in
memory until it is written: for long runs read the NetCDF file in MATLAB (``ncread``), or
lower ``--log-rate``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["MatFile", "read_mat"]


class MatFile:
    """A MAT-file sink (see the module doc).

    Parameters
    ----------
    path : str or Path
    corners : sequence of str
        The cylinders' corner names.
    """

    def __init__(self, path, corners):
        self.path, self.corners = Path(path), tuple(corners)
        self._parts: list = []

    def write(self, chunk) -> None:
        """Keep a chunk (a :class:`~activecab.simulation.results.TimeSeries`)."""
        self._parts.append(chunk)

    def close(self) -> None:
        """Write the file atomically."""
        from scipy.io import savemat

        from activecab.outputs import atomic_path
        from activecab.simulation.netcdf import flat_attrs

        first = self._parts[0]
        data = {"time": np.concatenate([p.t for p in self._parts])[:, None],
                "cylinder": np.arange(1, len(self.corners) + 1, dtype=float)[:, None],
                "corner": np.array(self.corners, dtype=object)[:, None]}
        units, names = {}, {}
        for name, s in first.series.items():
            values = np.concatenate([p.series[name].values for p in self._parts])
            data[name] = values[:, None] if values.ndim == 1 else values
            units[name], names[name] = s.unit, s.description or name
        data["units"], data["long_name"] = units, names
        data["attrs"] = flat_attrs(first.attrs)
        self._parts = []
        with atomic_path(self.path) as tmp:
            savemat(tmp, data, do_compression=True, oned_as="column")

    def abort(self) -> None:
        """Drop the chunks (nothing was written)."""
        self._parts = []


def read_mat(path) -> dict:
    """A MAT-file of :class:`MatFile` as plain arrays and dicts (for checks and scripts).

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    dict
        ``time`` (N,), each series (N,) or (N, 4), ``units``, ``long_name``, ``attrs``
        (dicts of text), ``corner`` (list of text).
    """
    from scipy.io import loadmat

    raw = loadmat(path, squeeze_me=True, chars_as_strings=True)
    out = {}
    for key, value in raw.items():
        if key.startswith("__"):
            continue
        if key in ("units", "long_name", "attrs"):
            out[key] = {n: str(value[n].item()) if hasattr(value[n], "item") else
                        str(value[n]) for n in value.dtype.names}
        elif key == "corner":
            out[key] = [str(c) for c in value]
        else:
            out[key] = np.asarray(value, dtype=float)
    return out
