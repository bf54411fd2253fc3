"""Atomic file output: every file uavtraj writes goes through here.

A file is written to a temporary file in the directory of its destination, flushed to
disk and then moved over the destination with :func:`os.replace`, which is atomic on
POSIX file systems.  A write that fails part-way (a full disk, ``ulimit -f``, a signal,
a bug in a serialiser) removes the temporary file and leaves the destination exactly as
it was.  Destinations that are not regular files (``/dev/full``, a directory, a FIFO)
are refused: replacing them would destroy a device node or lose data.

>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> _ = atomic_write(d / "a.txt", "first\\n")
>>> try:
...     with atomic_open(d / "a.txt") as fh:
...         _ = fh.write("half a line")
...         raise RuntimeError("the serialiser failed")
... except RuntimeError:
...     pass
>>> (d / "a.txt").read_text(), sorted(p.name for p in d.iterdir())
('first\\n', ['a.txt'])
"""

from __future__ import annotations

import json
import math
import os
import stat
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any, Iterator, Mapping

import numpy as np

from .errors import ScenarioError

__all__ = ["atomic_open", "atomic_write", "atomic_savefig", "check_destination", "probe", "jsonable", "write_json"]


def check_destination(path: str | os.PathLike) -> Path:
    """``path`` as a Path, or ScenarioError when it exists and is not a regular file."""
    p = Path(path)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        return p
    except NotADirectoryError:
        raise ScenarioError("a parent of this path is a file, not a directory", str(p)) from None
    except OSError:
        return p  # unreadable: the write itself will say why
    if not stat.S_ISREG(st.st_mode):
        kind = "a directory" if stat.S_ISDIR(st.st_mode) else "not a regular file"
        raise ScenarioError(f"cannot write here: {kind}", str(p))
    return p


def probe(path: str | os.PathLike) -> None:
    """Check, before any work, that a temporary file can be created beside ``path``.

    Raises
    ------
    OSError
        It cannot (a read-only or virtual file system, no permission); the message names ``path``.
    """
    dest = Path(path)
    try:
        fd, tmp = tempfile.mkstemp(dir=dest.parent if str(dest.parent) else ".", prefix=f".{dest.name}.",
                                   suffix=".tmp")
    except OSError as e:
        raise OSError(e.errno, f"cannot write: {e.strerror}", str(dest)) from None
    os.close(fd)
    os.unlink(tmp)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextmanager
def atomic_open(path: str | os.PathLike, mode: str = "w", *, encoding: str | None = "utf-8") -> Iterator[IO[Any]]:
    """Open a temporary file beside ``path``; on a clean exit it replaces ``path``.

    Parameters
    ----------
    path : path-like
        Destination; its directory must exist.
    mode : {"w", "wb"}
        Text or binary.
    encoding : str, optional
        Text encoding (ignored in binary mode).

    Raises
    ------
    ScenarioError
        ``path`` exists and is not a regular file.
    OSError
        The temporary file cannot be created or written; ``path`` is unchanged.
    """
    if mode not in ("w", "wb"):
        raise ValueError(f"mode must be 'w' or 'wb', got {mode!r}")
    dest = check_destination(path)
    try:
        fd, tmp = tempfile.mkstemp(dir=dest.parent if str(dest.parent) else ".", prefix=f".{dest.name}.",
                                   suffix=".tmp")
    except OSError as e:  # name the destination, not the temporary file
        raise OSError(e.errno, f"cannot write: {e.strerror}", str(dest)) from None
    try:
        try:  # the permissions a plain open() would give, or the old file's
            os.fchmod(fd, stat.S_IMODE(os.stat(dest).st_mode))
        except OSError:
            os.fchmod(fd, 0o666 & ~_umask())
        if "b" in mode:
            fh = os.fdopen(fd, mode)
        else:
            fh = os.fdopen(fd, mode, encoding=encoding, newline="")
        try:
            with fh:
                yield fh
                fh.flush()
                os.fsync(fh.fileno())
            os.replace(tmp, dest)
        except OSError as e:
            if e.filename in (None, tmp):  # name the destination, not the temporary file
                raise OSError(e.errno, f"cannot write: {e.strerror}", str(dest)) from None
            raise
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def atomic_write(path: str | os.PathLike, data: str | bytes, *, encoding: str = "utf-8") -> Path:
    """Write ``data`` (text or bytes) to ``path`` atomically; returns ``path`` as a Path."""
    with atomic_open(path, "wb" if isinstance(data, bytes) else "w", encoding=encoding) as fh:
        fh.write(data)
    return Path(path)


def atomic_savefig(fig: Any, path: str | os.PathLike, **kwargs: Any) -> Path:
    """``fig.savefig`` to ``path`` atomically, the format taken from the suffix (.png, .pdf, .svg)."""
    p = Path(path)
    fmt = kwargs.pop("format", None) or (p.suffix[1:].lower() or "png")
    with atomic_open(p, "wb") as fh:
        fig.savefig(fh, format=fmt, **kwargs)
    return p


def jsonable(v: Any) -> Any:
    """``v`` with NumPy scalars and arrays as Python values and non-finite floats as ``None``.

    >>> jsonable({"a": np.float64("nan"), "b": np.arange(2), "c": (np.True_, 1.5)})
    {'a': None, 'b': [0, 1], 'c': [True, 1.5]}
    """
    if isinstance(v, (np.bool_, bool)):
        return bool(v)
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, (float, np.floating)):
        v = float(v)
        return v if math.isfinite(v) else None
    if isinstance(v, np.ndarray):
        return [jsonable(x) for x in v.tolist()]
    if isinstance(v, (list, tuple)):
        return [jsonable(x) for x in v]
    if isinstance(v, Mapping):
        return {str(k): jsonable(x) for k, x in v.items()}
    return v


def write_json(path: str | os.PathLike, obj: Any, *, indent: int | None = 1) -> Path:
    """Write ``obj`` as strict JSON (non-finite numbers as ``null``) to ``path`` atomically."""
    return atomic_write(path, json.dumps(jsonable(obj), indent=indent, allow_nan=False) + "\n")
