"""Atomic file replacement for the small index files of a run.

``summary.json``, ``particles.xdmf`` and ``particles.pvd`` are read by other tools
while a run is going (ParaView, sweep scripts) and must survive a kill at any
moment.  Each is therefore written to a temporary file in the *same directory*
(so ``os.replace`` is a rename on one file system, atomic on POSIX and Windows),
fsync'ed, and renamed over the old file: a reader sees either the old or the new
content, never half of one.
"""
from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["write_text_atomic", "write_bytes_atomic", "write_json_atomic", "json_safe"]


def default_file_mode() -> int:
    # mkstemp creates files 0600; give the final file the mode a plain open() would.
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def write_bytes_atomic(path: str | os.PathLike, data: bytes, *, fsync: bool = True) -> None:
    """Replace ``path`` with ``data`` atomically (temp file + fsync + ``os.replace``).

    On any exception the previous content of ``path`` (if any) is left untouched
    and the temporary file is removed.
    """
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    directory.mkdir(parents=True, exist_ok=True)
    try:
        mode = path.stat().st_mode & 0o777
    except FileNotFoundError:
        mode = default_file_mode()
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            if fsync:
                os.fsync(fh.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    if fsync:
        _fsync_dir(directory)


def _fsync_dir(directory: Path) -> None:
    # Makes the rename itself durable on POSIX; not possible (nor needed) on Windows.
    try:
        dfd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dfd)
    except OSError:
        pass
    finally:
        os.close(dfd)


def write_text_atomic(path: str | os.PathLike, text: str, *, fsync: bool = True) -> None:
    """Replace ``path`` with UTF-8 ``text`` atomically (see :func:`write_bytes_atomic`)."""
    write_bytes_atomic(path, text.encode("utf-8"), fsync=fsync)


def json_safe(obj: Any) -> Any:
    """Return ``obj`` with numpy types made plain and non-finite floats made ``None``.

    JSON has no NaN/Infinity; ``json.dump`` would otherwise emit tokens that strict
    parsers (``jq``, JavaScript, ``json.loads(..., parse_constant=...)``) reject.
    """
    if isinstance(obj, dict):
        return {str(k): json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_safe(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return json_safe(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        f = float(obj)
        return f if math.isfinite(f) else None
    if isinstance(obj, os.PathLike):
        return os.fspath(obj)
    return obj


def write_json_atomic(path: str | os.PathLike, obj: Any, *, indent: int | None = 2) -> None:
    """Write ``obj`` as strict JSON (NaN/inf -> null) to ``path`` atomically.

    The object is serialised completely before the file system is touched, so an
    unserialisable object raises without creating a temp file.
    """
    text = json.dumps(json_safe(obj), indent=indent, allow_nan=False) + "\n"
    write_text_atomic(path, text)
