"""Writing outputs atomically: a temporary name in the same folder, then a rename.

Nothing is ever left half-written: a reader sees the old file or the new one. A command's
``--out`` folder is one unit the same way (:class:`OutputFolder`): written into a
temporary folder beside it and renamed into place when complete.
"""

from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

__all__ = ["atomic_path", "write_text", "write_bytes", "out_folder", "OutputFolder"]


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it onto ``path`` on success.

    The temporary keeps the suffix of ``path`` so that writers choosing a format by
    extension (e.g. matplotlib's ``savefig``) still do.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=f".tmp{path.suffix}",
                               dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o644)  # mkstemp creates 0600; outputs are ordinary readable files
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically; returns the path.

    Parameters
    ----------
    path : str or Path
    text : str
    """
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; returns the path.

    Parameters
    ----------
    path : str or Path
    data : bytes
    """
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def out_folder(out: str | Path | None, overwrite: bool = False,
               option: str = "--out") -> Path:
    """Check an output folder option before anything is computed; returns its path.

    Refused (one :class:`~activecab.errors.InputError` naming ``option``): an empty name,
    a path that is a file, and an existing folder that is not empty unless ``overwrite``
    (then :class:`OutputFolder` replaces it as a whole).

    Parameters
    ----------
    out : str or Path
    overwrite : bool
    option : str
        The option as typed, for the message.
    """
    from activecab.errors import InputError

    if out is None or not str(out).strip():
        raise InputError(option, "" if out is None else str(out), "a folder name (an "
                         "empty name would write into the current folder)")
    path = Path(out)
    if path.exists() or path.is_symlink():
        if not path.is_dir():
            raise InputError(option, str(out), "a folder; this is a file")
        if not overwrite and any(path.iterdir()):
            raise InputError(option, str(out), "a new or empty folder; it holds files "
                             "already: pass --overwrite to replace it, or another folder")
    return path


class OutputFolder:
    """A run's outputs as a unit: written into a temporary folder beside ``out`` and
    renamed into place when everything is written (:meth:`commit`).

    Nothing is created at ``out`` before the commit: a refusal or an interruption leaves
    an earlier ``out`` untouched and no empty folder behind. An existing ``out`` (allowed
    by :func:`out_folder`: empty, or ``overwrite``) is replaced as a whole. Use it as a
    context manager::

        with OutputFolder(args.out, args.overwrite) as tmp:
            write_text(tmp / "summary.json", text)
        # here args.out holds summary.json, and only the files of this run
    """

    def __init__(self, out: str | Path, overwrite: bool = False, option: str = "--out"):
        self.final = out_folder(out, overwrite, option)
        self.overwrite = overwrite
        self.option = option
        self.tmp: Path | None = None

    def __enter__(self) -> Path:
        from activecab.errors import InputError

        anchor = self.final.absolute().parent
        while not anchor.exists():
            anchor = anchor.parent
        try:
            self.tmp = Path(tempfile.mkdtemp(prefix=f".{self.final.name}.tmp-", dir=anchor))
        except OSError as err:
            raise InputError(self.option, str(self.final), f"a folder that can be written "
                             f"({err.strerror or err})") from None
        return self.tmp

    def path(self, p: str | Path) -> Path:
        """Where ``p`` (a path inside the temporary folder) will be after the commit."""
        p = Path(p)
        try:
            return self.final / p.relative_to(self.tmp)
        except ValueError:
            return p

    def __exit__(self, kind, err, tb) -> bool:
        import shutil

        if kind is not None:
            shutil.rmtree(self.tmp, ignore_errors=True)
            return False
        self.commit()
        return False

    def commit(self) -> Path:
        """Rename the temporary folder onto ``out`` (replacing an earlier one whole)."""
        import shutil

        from activecab.errors import InputError

        final = self.final
        os.chmod(self.tmp, 0o755)
        old = None
        try:
            final.absolute().parent.mkdir(parents=True, exist_ok=True)
            if final.exists():
                out_folder(final, self.overwrite, self.option)  # still allowed?
                old = Path(tempfile.mkdtemp(prefix=f".{final.name}.old-",
                                            dir=final.absolute().parent))
                os.replace(final, old / final.name)
            os.replace(self.tmp, final)
        except OSError as err:
            shutil.rmtree(self.tmp, ignore_errors=True)
            if old is not None and not final.exists():
                os.replace(old / final.name, final)
            raise InputError(self.option, str(final), f"a folder that can be written "
                             f"({err.strerror or err})") from None
        except BaseException:
            shutil.rmtree(self.tmp, ignore_errors=True)
            raise
        finally:
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
        return final
