"""Result files as NetCDF-4 (HDF5), written as the run goes and read back.

:class:`NetCDFWriter` writes a run's series into one file through ``h5netcdf`` (imported
when a file is written): a ``time`` dimension, one ``cylinder`` dimension for every
four-column series (coordinate ``cylinder`` = 1-4 and ``corner`` = FL, FR, RL, RR), other
second dimensions as ``<name>_index``; CF-style attributes (``Conventions``, ``title``,
``source``, and per variable ``units`` and ``long_name``), the provenance as global
attributes (nested values as JSON text). Rows arrive in any number of pieces; they are
buffered to whole HDF5 chunks of :data:`CHUNK_ROWS` rows, written gzip-compressed (level
1, byte shuffle), so memory stays one chunk whatever the duration. The files open in
xarray, netCDF4, h5py, MATLAB (``ncread``) and ``ncdump``.

:func:`read_arrays` reads such a file back (and the NetCDF-3 files earlier versions
wrote, through SciPy).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from activecab import __version__
from activecab.errors import InputError

__all__ = ["CHUNK_ROWS", "CONVENTIONS", "Variable", "NetCDFWriter", "read_arrays",
           "flat_attrs"]

CHUNK_ROWS = 12500
"""Rows per HDF5 chunk (50 s at 250 Hz): the writer's buffer."""
CONVENTIONS = "CF-1.8"
_COMPRESSION = {"compression": "gzip", "compression_opts": 1, "shuffle": True}
_CYLINDER_NAME = ("cylinder (1 front-left, 2 front-right, 3 rear-left, 4 rear-right)")


@dataclass(frozen=True)
class Variable:
    """One variable of a result file: name, columns (0: one per time), unit, long name."""

    name: str
    width: int
    units: str
    long_name: str


def flat_attrs(attrs: dict) -> dict:
    """Provenance as storable attributes: text and numbers kept, the rest JSON."""
    return {k: v if isinstance(v, (str, int, float)) and not isinstance(v, bool)
            else json.dumps(v, default=_plain) for k, v in attrs.items()}


def _plain(obj):
    return obj.tolist() if hasattr(obj, "tolist") else str(obj)


class NetCDFWriter:
    """A NetCDF-4 result file written row block by row block.

    Parameters
    ----------
    path : str or Path
        The file (write it to a temporary name: :func:`activecab.outputs.atomic_path`).
    n_time : int
        Rows the file will hold.
    variables : sequence of Variable
        Besides ``time``.
    attrs : dict
        Global attributes (the provenance).
    corners : sequence of str
        Names of the four cylinders' corners (coordinate ``corner``).
    title : str
        The file's ``title`` attribute.
    """

    def __init__(self, path, n_time: int, variables, attrs: dict, corners,
                 title: str = "activecab simulation"):
        import h5netcdf
        import h5py

        self.n_time, self.variables = int(n_time), list(variables)
        self._file = f = h5netcdf.File(str(path), "w")
        f.attrs.update({"Conventions": CONVENTIONS, "title": title,
                        "source": f"activecab {__version__}"})
        for key, value in flat_attrs(attrs).items():
            f.attrs[key] = value
        dims = {"time": self.n_time}
        if any(v.width == len(corners) for v in self.variables):
            dims["cylinder"] = len(corners)
        for v in self.variables:
            if v.width and v.width != len(corners):
                dims[f"{v.name}_index"] = v.width
        f.dimensions = dims
        rows = max(1, min(CHUNK_ROWS, self.n_time))
        t = f.create_variable("time", ("time",), "f8", chunks=(rows,), **_COMPRESSION)
        t.attrs.update({"units": "s", "long_name": "time from the start of the record",
                        "axis": "T"})
        if "cylinder" in dims:
            c = f.create_variable("cylinder", ("cylinder",), "i4")
            c[:] = np.arange(1, len(corners) + 1, dtype=np.int32)
            c.attrs.update({"units": "1", "long_name": _CYLINDER_NAME})
            k = f.create_variable("corner", ("cylinder",), dtype=h5py.string_dtype())
            k[:] = np.array(list(corners), dtype=object)
            k.attrs["long_name"] = "corner of the cylinder"
        self._vars = {"time": t}
        for v in self.variables:
            vdims = ("time",) if not v.width else (
                "time", "cylinder" if v.width == len(corners) else f"{v.name}_index")
            chunks = (rows,) if not v.width else (rows, v.width)
            var = f.create_variable(v.name, vdims, "f8", chunks=chunks, **_COMPRESSION)
            var.attrs.update({"units": v.units, "long_name": v.long_name or v.name})
            self._vars[v.name] = var
        self._rows = rows
        self._buf = {name: [] for name in self._vars}
        self._buffered = 0
        self.written = 0

    def write(self, t: np.ndarray, arrays: dict) -> None:
        """Append rows: their times and every variable's values.

        Parameters
        ----------
        t : ndarray, shape (n,)
        arrays : dict of str to ndarray
            One array of n rows per variable.
        """
        if t.size == 0:
            return
        if self.written + self._buffered + t.size > self.n_time:
            raise ValueError(f"more than the {self.n_time} rows the file was made for")
        self._buf["time"].append(np.asarray(t, dtype=float))
        for v in self.variables:
            self._buf[v.name].append(np.asarray(arrays[v.name], dtype=float))
        self._buffered += t.size
        if self._buffered >= self._rows:
            self._flush(whole_chunks=True)

    def _flush(self, whole_chunks: bool = False) -> None:
        if not self._buffered:
            return
        data = {name: np.concatenate(parts) for name, parts in self._buf.items()}
        n = (self._buffered // self._rows) * self._rows if whole_chunks else self._buffered
        i0 = self.written
        for name, var in self._vars.items():
            var[i0:i0 + n] = data[name][:n]
            self._buf[name] = [data[name][n:]] if n < self._buffered else []
        self.written += n
        self._buffered -= n

    def close(self) -> None:
        """Write what is buffered and close; the file must hold all ``n_time`` rows."""
        try:
            self._flush()
            if self.written != self.n_time:
                raise ValueError(f"{self.written} rows written of the {self.n_time} "
                                 "the file was made for")
        finally:
            self._file.close()

    def abort(self) -> None:
        """Close without the checks (the file is discarded by its caller)."""
        try:
            self._file.close()
        except Exception:  # noqa: BLE001 - already failing; the caller removes the file
            pass


def _text(v) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


def read_arrays(path: str | Path) -> tuple[dict, np.ndarray, dict]:
    """A result file's global attributes, time, and variables.

    Parameters
    ----------
    path : str or Path
        NetCDF-4 (this module) or NetCDF-3 (earlier versions).

    Returns
    -------
    attrs : dict
        Global attributes, JSON text decoded; ``Conventions``, ``title`` and ``source``
        left out.
    t : ndarray
    variables : dict of str to (ndarray, units, long_name)
        The coordinates ``cylinder`` and ``corner`` left out.
    """
    path = Path(path)
    try:
        head = path.read_bytes()[:8]
    except OSError as err:
        raise InputError(str(path), None, f"not a readable NetCDF result file ({err})") from None
    if head.startswith(b"\x89HDF"):
        raw_attrs, t, variables = _read_hdf5(path)
    else:
        raw_attrs, t, variables = _read_classic(path)
    attrs = {}
    for key, value in raw_attrs.items():
        if key in ("Conventions", "title", "source"):
            continue
        value = _text(value)
        try:
            attrs[key] = json.loads(value)
        except ValueError:
            attrs[key] = value
    if t is None:
        raise InputError(str(path), None, "has no 'time' variable")
    return attrs, t, variables


def _read_hdf5(path):
    import h5netcdf

    try:
        f = h5netcdf.File(str(path), "r")
    except (OSError, ValueError) as err:
        raise InputError(str(path), None, f"not a readable NetCDF result file ({err})") from None
    with f:
        attrs = {k: (v.item() if isinstance(v, np.generic) else v)
                 for k, v in f.attrs.items()}
        t = np.array(f.variables["time"][:]) if "time" in f.variables else None
        variables = {}
        for name, v in f.variables.items():
            if name in ("time", "cylinder", "corner"):
                continue
            a = v.attrs
            variables[name] = (np.array(v[:]), _text(a.get("units", "")),
                               _text(a.get("long_name", a.get("description", ""))))
    return attrs, t, variables


def _read_classic(path):
    from scipy.io import netcdf_file

    try:
        f = netcdf_file(path, "r", mmap=False)
    except (OSError, TypeError, ValueError) as err:
        raise InputError(str(path), None, f"not a readable NetCDF result file ({err})") from None
    try:
        attrs = dict(f._attributes)
        t = np.array(f.variables["time"][:]) if "time" in f.variables else None
        variables = {name: (np.array(v[:]), _text(getattr(v, "units", "")),
                            _text(getattr(v, "description", "")))
                     for name, v in f.variables.items() if name != "time"}
    finally:
        f.close()
    return attrs, t, variables


class NetCDFFile:
    """A run's result file as a sink of chunks (:mod:`activecab.simulation.stream`).

    Written to a temporary name beside ``path`` and renamed onto it by :meth:`close`
    (:func:`activecab.outputs.atomic_path`); :meth:`abort` removes it. The variables are
    those of the first chunk, its ``attrs`` the file's provenance.

    Parameters
    ----------
    path : str or Path
    n_time : int
        Rows the file will hold.
    corners : sequence of str
        The cylinders' corner names.
    """

    def __init__(self, path, n_time: int, corners):
        from contextlib import ExitStack

        from activecab.outputs import atomic_path

        self.path, self.n_time, self.corners = Path(path), int(n_time), tuple(corners)
        self._stack = ExitStack()
        self._tmp = self._stack.enter_context(atomic_path(self.path))
        self._writer: NetCDFWriter | None = None

    def write(self, chunk) -> None:
        """Append a chunk (a :class:`~activecab.simulation.results.TimeSeries`)."""
        if self._writer is None:
            self._writer = NetCDFWriter(self._tmp, self.n_time, chunk.variables(),
                                        chunk.attrs, self.corners)
        self._writer.write(chunk.t, {n: s.values for n, s in chunk.series.items()})

    def close(self) -> None:
        """Complete the file and rename it into place."""
        try:
            if self._writer is None:
                raise ValueError(f"{self.path}: no rows were written")
            self._writer.close()
        except BaseException as err:
            self._stack.__exit__(type(err), err, err.__traceback__)
            raise
        self._stack.close()

    def abort(self) -> None:
        """Remove the unfinished file."""
        if self._writer is not None:
            self._writer.abort()
        err = RuntimeError("aborted")
        self._stack.__exit__(RuntimeError, err, None)
