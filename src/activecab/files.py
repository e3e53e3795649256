"""Reading input files, the one way every command does it.

Parameter files, scenario files, sweep files, catalogues and CSV files are all read by
:func:`read_text` (and TOML by :func:`read_toml`): a regular file only (never a FIFO, a
device or a folder, so nothing blocks or reads without end), at most ``limit`` bytes,
UTF-8 with or without a byte-order mark, no NUL byte. Every problem is one
:class:`~activecab.errors.InputError` naming the file (and the line and column where
known). This module imports nothing of the package but :mod:`activecab.errors`, so any
layer may use it.
"""

from __future__ import annotations

import csv
import io
import os
import re
import stat
import tomllib
from pathlib import Path
from typing import Any, Iterator

from activecab.errors import InputError

__all__ = ["read_text", "read_toml", "parse_toml", "csv_rows", "MAX_TOML_BYTES", "MAX_CSV_BYTES", "position"]

MAX_TOML_BYTES = 1 << 20
"""Largest TOML file accepted (1 MiB): parameter, scenario, sweep and catalogue files."""
MAX_CSV_BYTES = 1 << 30
"""Largest CSV file accepted (1 GiB): hours of measurements at kHz rates."""


def position(text: str, index: int) -> tuple[int, int]:
    """Line and column (both from 1) of character ``index`` of ``text``.

    Parameters
    ----------
    text : str
    index : int
    """
    line = text.count("\n", 0, index) + 1
    return line, index - (text.rfind("\n", 0, index) + 1) + 1


def read_text(path: str | Path, what: str = "file", limit: int = MAX_TOML_BYTES) -> str:
    """The text of a user's file, or one :class:`InputError` line saying why not.

    Parameters
    ----------
    path : str or Path
    what : str
        What the file is, for the message (e.g. ``"parameter file"``).
    limit : int
        Largest size accepted (bytes).
    """
    path = Path(path)
    where = str(path)
    if not where.strip():
        raise InputError(repr(where), None, f"an empty name is not a {what}")
    try:
        st = os.stat(path)
    except OSError as err:
        raise InputError(where, None, f"cannot read the {what} "
                         f"({err.strerror or err})") from None
    if stat.S_ISDIR(st.st_mode):
        raise InputError(where, None, f"is a folder, not a {what}")
    if not stat.S_ISREG(st.st_mode):
        raise InputError(where, None, f"not a regular file (a pipe, socket or device); "
                         f"the {what} must be an ordinary file")
    if st.st_size > limit:
        raise InputError(where, None, f"{st.st_size} bytes; a {what} of at most "
                         f"{limit} bytes")
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        with os.fdopen(fd, "rb") as fh:
            if not stat.S_ISREG(os.fstat(fh.fileno()).st_mode):  # replaced meanwhile
                raise InputError(where, None, f"not a regular file; the {what} must be "
                                 "an ordinary file")
            raw = fh.read(limit + 1)
    except OSError as err:
        raise InputError(where, None, f"cannot read the {what} "
                         f"({err.strerror or err})") from None
    if len(raw) > limit:
        raise InputError(where, None, f"over {limit} bytes; a {what} of at most {limit} "
                         "bytes")
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise InputError(where, None, f"not a {what}: UTF-16 text, not UTF-8 "
                         "(save it as UTF-8)")
    nul = raw.find(b"\x00")
    if nul >= 0:
        line = raw.count(b"\n", 0, nul) + 1
        raise InputError(f"{where}: line {line}", None, f"not a {what}: binary content "
                         "(a NUL byte); UTF-8 text expected")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = raw.count(b"\n", 0, err.start) + 1
        col = err.start - (raw.rfind(b"\n", 0, err.start) + 1) + 1
        raise InputError(f"{where}: line {line}, column {col}", None,
                         f"not a {what}: not UTF-8 text (byte 0x{raw[err.start]:02x})"
                         ) from None
    return text


_AT = re.compile(r"\s*\(at line (\d+), column (\d+)\)\s*$")


def read_toml(path: str | Path, what: str = "TOML file",
              limit: int = MAX_TOML_BYTES) -> dict[str, Any]:
    """The parsed content of a user's TOML file (see :func:`read_text`).

    Syntax errors are one line naming the file, line and column.

    Parameters
    ----------
    path : str or Path
    what : str
        What the file is, for the message.
    limit : int
        Largest size accepted (bytes).
    """
    text = read_text(path, what, limit)
    return parse_toml(text, str(path), what)


def parse_toml(text: str, origin: str, what: str = "TOML file") -> dict[str, Any]:
    """Parse TOML ``text`` from ``origin``; errors name the line and column.

    Parameters
    ----------
    text : str
    origin : str
        The file, for the message.
    what : str
        What the file is, for the message.
    """
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        msg = str(err)
        m = _AT.search(msg)
        if m:
            msg = msg[:m.start()]
            raise InputError(f"{origin}: line {m.group(1)}, column {m.group(2)}", None,
                             f"not valid TOML ({msg}); a {what}") from None
        raise InputError(origin, None, f"not valid TOML ({msg}); a {what}") from None
    except RecursionError:
        raise InputError(origin, None, f"nested too deeply; a {what}") from None


def csv_rows(text: str, origin: str) -> Iterator[tuple[int, list[str]]]:
    """The rows of CSV ``text`` as ``(line number, fields)``; a malformed row (an
    unterminated quote, a field over the csv module's limit) is one :class:`InputError`
    naming the file and line.

    Parameters
    ----------
    text : str
    origin : str
        The file, for the message.
    """
    reader = csv.reader(io.StringIO(text))
    while True:
        try:
            row = next(reader)
        except StopIteration:
            return
        except csv.Error as err:
            raise InputError(f"{origin}: line {reader.line_num}", None,
                             f"not a readable CSV row ({err})") from None
        yield reader.line_num, row
